"""The planner farms: with no other food in reach it plants a sapling, waits for it, eats it."""

from __future__ import annotations

from walle_asp.agents.mpc import MPC
from walle_asp.agents.planner import WAIT, Planner, Step
from walle_asp.agents.runner import AgentRun, AgentSpec

HUNGRY = ["has(food,2)", "has(drink,9)", "has(energy,9)", "has(health,9)"]


def _planner(kind: str = "prior", world: str = "default") -> Planner:
    planner = AgentRun(AgentSpec(kind=kind), world, steps=50, seed=0)._proposer()
    assert isinstance(planner, Planner)
    return planner


def _propose(planner: Planner, facts: list[str]) -> Step:
    return planner.propose(facts, set(), set())


def test_common_sense_says_a_ripe_plant_is_food():
    assert _planner().book.produces["food"]["eat(plant)"][0] == 4


def test_hungry_with_no_cow_in_reach_the_planner_collects_grass_for_a_sapling():
    step = _propose(_planner(), HUNGRY + ["facing(grass)", "reachable(grass)"])
    assert (step.action, step.goal) == ("collect(grass)", "survive: food")
    step = _propose(_planner(), HUNGRY + ["facing(grass)", "reachable(grass)", "reachable(cow)"])
    assert step.action == "eat(cow)", "a cow in reach is the quicker meal"


def test_a_sapling_goes_on_grass_only():
    planner = _planner()
    step = _propose(planner, HUNGRY + ["has(sapling,1)", "facing(grass)", "reachable(grass)"])
    assert step.action == "place(plant)"
    step = _propose(planner, HUNGRY + ["has(sapling,1)", "facing(sand)", "reachable(sand)", "reachable(grass)"])
    assert step.action == "go_to(grass)", "common sense puts a table on sand, never a sapling"


def test_a_planted_sapling_is_waited_for_walked_back_to_and_eaten_when_ripe():
    planner = _planner()
    in_view = _propose(planner, HUNGRY + ["reachable(plant)", "sees(plant)", "reachable(grass)"])
    assert (in_view.action, in_view.goal) == (WAIT, "survive: food"), "it ripens by itself"
    away = _propose(planner, HUNGRY + ["reachable(plant)", "reachable(grass)"])
    assert away.action == "go_to(plant)", "out of view it may have ripened"
    ripe = _propose(planner, HUNGRY + ["reachable(plant)", "reachable(ripe_plant)", "sees(ripe_plant)"])
    assert ripe.action == "eat(plant)"


def test_a_producer_by_chance_keeps_its_trust_until_it_should_have_given_three_times():
    facts = HUNGRY + ["facing(grass)", "reachable(grass)"]
    planner = _planner()
    for _ in range(5):
        planner.observe("collect(grass)", True, set())
    assert _propose(planner, facts).action == "collect(grass)", "five tries at one in ten prove nothing"
    for _ in range(25):
        planner.observe("collect(grass)", True, set())
    assert _propose(planner, facts).action != "collect(grass)"
    certain = _planner()
    for _ in range(5):
        certain.observe("collect(tree)", True, set())
    assert certain.chance("collect(tree)", "wood", 1.0) < 1 / 3 and "collect(tree)" in certain.book.produces["wood"]
    view_facts = HUNGRY + ["reachable(tree)", "facing(tree)"]
    certain._facts, certain._judged, certain._blocked, certain._hurt = frozenset(view_facts), {}, set(), False
    from walle_asp.agents.planner import View

    assert certain._have(View.of(view_facts), "wood", 1, frozenset(), 0) is None, "a sure producer is distrusted after five"


def test_the_world_model_does_not_turn_down_a_means_to_food_that_gives_none_itself():
    run = AgentRun(AgentSpec(kind="oracle"), "default", steps=50, seed=0)
    planner = run._proposer()
    mpc = MPC(planner, run.model, rounds=4, lookahead=1)
    facts = HUNGRY + ["facing(grass)", "reachable(grass)", "near(grass)", "on(grass)"]
    assert mpc.futile(facts, Step("collect(grass)", 1, "survive: food")) is None
    assert mpc.futile(facts, Step("eat(cow)", 1, "survive: food")) is None
    decision = mpc.decide(facts, set(), set())
    assert (decision.action, decision.goal) == ("collect(grass)", "survive: food")
