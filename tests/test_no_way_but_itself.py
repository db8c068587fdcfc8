"""Retries of a place or make that has only ever failed, with more of something than at any of
its failures. An achievement held back for want of what only it leads to: in
``terrain_survival_task`` a furnace was learnt to "fail lacking a wood pickaxe and a wood sword"
(every failure lacked both), where both are made only by a furnace. Every achievement of a Mars
world is reachable, so the agent retries it without waiting for its stock."""

from __future__ import annotations

from collections import Counter

from test_mars_support import give, stage

from walle_asp.agents.runner import AgentRun, AgentSpec, _prior_rules
from walle_asp.records import Rule

TOOLS_RULE = Rule(
    id="r_place_furnace_lacks_wood_pickaxe_1_lacks_wood_sword_1",
    clause="fails(r_place_furnace_lacks_wood_pickaxe_1_lacks_wood_sword_1,T) :- occurs(T,place(furnace)), "
           "count(T,wood_pickaxe,N0), N0 < 1, count(T,wood_sword,N1), N1 < 1.",
)
IRON_RULE = Rule(id="r_place_furnace_lacks_iron_4", clause="fails(r_place_furnace_lacks_iron_4,T) :- occurs(T,place(furnace)), count(T,iron,N), N < 4.")
BY_FURNACE = [
    Rule(id=f"r_make_{tool}_no_near_furnace", clause=f"fails(r_make_{tool}_no_near_furnace,T) :- occurs(T,make({tool})), not holds(T,near(furnace)).")
    for tool in ("wood_pickaxe", "wood_sword")
]


def _run(*learnt: Rule, iron: int = 3) -> tuple[AgentRun, list[str]]:
    """A WALL-E run whose model holds the prior and ``learnt``, a furnace failed once with two iron,
    the player facing grass with ``iron`` iron and five stone."""
    prior = _prior_rules()
    rules = prior.model_copy(update={"rules": prior.rules + tuple(learnt)})
    run = AgentRun(AgentSpec(kind="walle"), "terrain_survival_task", steps=200, seed=0, rules=rules)
    run.skills.begin_episode(0, 0)
    stage(run.env, ground="grass", radius=5, vitals=9)
    give(run.env, iron=iron, stone=5)
    run.scene.reset()
    run.scene.observe(run.env)
    run.richest_failure["place(furnace)"] = Counter(iron=2, stone=5)
    run.stock_since["place(furnace)"] = run.env.step_count
    return run, run.skills.state()


def _told(run: AgentRun, by_furnace: bool = True):
    """The run's planner, told by the MPC (as when it proposed them) that the wood tools need a furnace."""
    planner = run._proposer()
    if by_furnace:
        for tool in ("wood_pickaxe", "wood_sword"):
            planner.book.nearby[f"make({tool})"].add("furnace")
    return planner


def test_a_furnace_held_back_only_for_tools_a_furnace_makes_is_retried_at_once():
    run, facts = _run(TOOLS_RULE, *BY_FURNACE)
    assert run._achievement_retry(facts, _told(run)) == "place(furnace)"


def test_a_furnace_held_back_for_what_a_collect_gives_waits_for_its_stock():
    run, facts = _run(IRON_RULE, *BY_FURNACE)
    assert run._achievement_retry(facts, _told(run)) is None, "iron is collected: the stock is the way"


def test_a_tool_made_without_a_furnace_is_a_way():
    run, facts = _run(TOOLS_RULE)
    assert run._achievement_retry(facts, _told(run, by_furnace=False)) is None, "a wood pickaxe at a table: the rule can be put to the test"


def test_no_retry_without_more_than_at_every_failure():
    run, facts = _run(TOOLS_RULE, *BY_FURNACE, iron=2)
    assert run._achievement_retry(facts, _told(run)) is None, "the same holdings fail the same way"

