"""The LLM proposer through the scripted fake provider: answers, mapping, re-asking, MPC feedback."""

from __future__ import annotations

import pytest

from walle_asp.agents.beliefs import RecipeBook
from walle_asp.agents.llm_agent import LLMProposer, describe_book, llm_proposer, parse_answer
from walle_asp.agents.mpc import MPC
from walle_asp.agents.planner import EXPLORE
from walle_asp.kg import build
from walle_asp.llm import LLMClient, LLMConfig, fake
from walle_asp.rulefile import gate_text
from walle_asp.worldmodel import WorldModel

OBSERVATION = "You are on the grass.\nYou see: (object with coordinate)\ntree is in front of you."
FACTS = ["facing(tree)", "has(health,9)", "on(grass)", "reachable(tree)"]
RULES = """\
% r_table_wood: a table needs 2 wood
fails(r_table_wood,T) :- occurs(T,place(table)), count(T,wood,N), N < 2.
effect(r_tree_wood,T,gained(wood,1)) :- occurs(T,collect(tree)), not failed(T).
"""


def proposer(tmp_path, name, steps, **kwargs):
    script = fake.script(name, steps)
    client = LLMClient(LLMConfig(model=script.model, cache_mode="off", cache_dir=tmp_path / "cache"))
    return script, LLMProposer(client, lambda: OBSERVATION, ["collect_wood", "place_table"], **kwargs)


@pytest.mark.parametrize(
    "answer, facts, action",
    [
        ("THINK: wood first.\nACTION: collect(tree)", [], "collect(tree)"),
        ("ACTION: move_left", [], "move(left)"),
        ("action: Place_Table", [], "place(table)"),
        ("ACTION: make_wood_pickaxe", [], "make(wood_pickaxe)"),
        ("ACTION: do", ["facing(tree)"], "collect(tree)"),
        ("ACTION: do", ["facing(water)"], "drink(water)"),
        ("ACTION: do", ["facing(zombie)"], "attack(zombie)"),
        ("ACTION: do", ["facing(cow)"], "eat(cow)"),
        ("ACTION: do", ["facing(ripe_plant)"], "eat(plant)"),
        ("ACTION: do", [], "do"),
        ("ACTION: **go_to( water )**", [], "go_to(water)"),
        ("I would sleep now.", [], "sleep"),
        ("ACTION: fly(moon)\nor maybe collect(stone)", [], "collect(stone)"),
        ("ACTION: collect(unicorn)", [], None),
        ("no idea", [], None),
    ],
)
def test_answers_map_onto_high_level_actions(answer, facts, action):
    assert parse_answer(answer, facts) == action


def test_do_drinks_what_the_world_lets_one_drink():
    assert parse_answer("ACTION: do", ["facing(lava)"], drinkable=("lava",)) == "drink(lava)"


def test_propose_sends_the_observation_and_the_goals(tmp_path):
    script, p = proposer(tmp_path, "agent-one", ["ACTION: collect(tree)"])
    step = p.propose(FACTS, {"collect_wood"}, set())
    assert (step.action, step.goal) == ("collect(tree)", "llm")
    (request,) = script.requests
    prompt = request[-1]["content"]
    assert "Achievements still to unlock: place_table." in prompt
    assert "Observation:\n" + OBSERVATION in prompt
    assert "ACTION: <action>" in request[0]["content"]


def test_a_blocked_or_unreadable_answer_is_asked_again_then_gives_up(tmp_path):
    script, p = proposer(tmp_path, "agent-blocked", ["ACTION: collect(tree)", "ACTION: collect(grass)"])
    step = p.propose(FACTS, set(), {"collect(tree)"})
    assert step.action == "collect(grass)"
    assert "Do not choose: collect(tree)." in script.requests[0][-1]["content"]
    assert script.requests[1][-1]["content"].startswith("That answer proposes collect(tree), which is ruled out now.")
    script, p = proposer(tmp_path, "agent-lost", ["I am not sure.", "Still not sure."])
    assert p.propose(FACTS, set(), set()) is None
    assert script.requests[1][-1]["content"].startswith("That answer names no action I can run.")


def test_world_model_feedback_reaches_the_next_prompt_inside_mpc(tmp_path):
    script, p = proposer(tmp_path, "agent-mpc", ["ACTION: place_table", "ACTION: collect(tree)"])
    model = WorldModel([gate_text(RULES, "r.lp")])
    decision = MPC(p, model, rounds=3, lookahead=1).decide(FACTS, set(), set())
    assert decision.action == "collect(tree)" and decision.predicted_ok is True
    assert decision.feedback == ["place(table) is predicted to fail (r_table_wood). missing: 2 wood (have 0)"]
    second = script.requests[1][-1]["content"]
    assert "The world model judged your proposals for this state:\n- place(table) is predicted to fail (r_table_wood). missing: 2 wood (have 0)" in second
    assert "Do not choose: place(table)." in second


def test_every_proposal_rejected_means_explore(tmp_path):
    script, p = proposer(tmp_path, "agent-stuck", ["ACTION: place_table", "ACTION: place_table", "ACTION: place_table"])
    decision = MPC(p, WorldModel([gate_text(RULES, "r.lp")]), rounds=1, lookahead=1).decide(FACTS, set(), set())
    assert decision.action == EXPLORE and decision.predicted_ok is False


def test_outcomes_enter_the_prompt_and_clear_the_feedback(tmp_path):
    script, p = proposer(tmp_path, "agent-history", ["ACTION: place_table", "ACTION: collect(tree)", "ACTION: place_table"])
    MPC(p, WorldModel([gate_text(RULES, "r.lp")]), rounds=2, lookahead=1).decide(FACTS, set(), set())
    p.observe("collect(tree)", True, {"wood"})
    p.observe("place(table)", False, set())
    p.propose(FACTS, set(), set(), True)
    prompt = script.requests[2][-1]["content"]
    assert "You just lost health." in prompt
    assert "Your last actions:\n- collect(tree): succeeded, gained wood\n- place(table): FAILED" in prompt
    assert "The world model judged" not in prompt


def test_knowledge_in_the_prompt_writes_out_the_beliefs(tmp_path):
    book = RecipeBook.from_kg(build(gate_text(RULES, "r.lp")))
    book.impossible.add("collect(lava)")
    assert describe_book(book) == ["collect(lava): always fails", "place(table) needs 2 wood", "wood comes from collect(tree)"]
    script, p = proposer(tmp_path, "agent-book", ["ACTION: collect(tree)"], book=book, show_book=True)
    p.propose(FACTS, set(), set())
    assert "What you know about this world:\n- collect(lava): always fails\n- place(table) needs 2 wood" in script.requests[0][-1]["content"]
    script, p = proposer(tmp_path, "agent-nobook", ["ACTION: collect(tree)"], book=book)
    p.propose(FACTS, set(), set())
    assert "What you know" not in script.requests[0][-1]["content"]


def test_a_new_book_keeps_the_feedback_heard(tmp_path):
    _, p = proposer(tmp_path, "agent-swap", [])
    p.book.heard.append("sleep is predicted to fail (r_x)")
    p.book = RecipeBook()
    assert p.book.heard == ["sleep is predicted to fail (r_x)"]


def test_a_mars_env_gives_the_text_observation_and_the_event(tmp_path):
    from walle_asp.envs.mars.env import MarsEnv

    env = MarsEnv("default")
    env.reset(3)
    script = fake.script("agent-env", ["ACTION: noop", "ACTION: move_right"])
    client = LLMClient(LLMConfig(model=script.model, cache_mode="off", cache_dir=tmp_path / "cache"))
    p = llm_proposer(client, env, RecipeBook(), show_book=False)
    assert p.propose([], set(), set()).action == "noop"
    assert env.text_observation() in script.requests[0][-1]["content"]
    assert "Achievements still to unlock: collect_coal" in script.requests[0][-1]["content"]
    env.step("move_right")
    p.observe("move(right)", True, set())
    p.propose([], set(), set())
    assert f"- move(right): succeeded ({' '.join(env.info['event'].split())})" in script.requests[1][-1]["content"]
