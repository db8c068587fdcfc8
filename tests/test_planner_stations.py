"""Two stations a make needs, standing apart: the planner places one by the other instead of walking
between them for ever."""

from __future__ import annotations

from walle_asp.agents.planner import Planner
from walle_asp.agents.runner import AgentRun, AgentSpec

VITALS = ["has(food,9)", "has(drink,9)", "has(energy,9)", "has(health,9)"]
READY = VITALS + ["has(wood,1)", "has(coal,1)", "has(iron,1)", "has(stone,9)", "has(wood_pickaxe,1)", "has(stone_pickaxe,1)"]
AROUND = ["reachable(table)", "reachable(furnace)", "reachable(grass)", "reachable(stone)", "facing(grass)"]


def _planner() -> Planner:
    planner = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)._proposer()
    assert isinstance(planner, Planner)
    planner.achievements = ["make_iron_pickaxe"]
    return planner


def test_by_the_table_with_the_furnace_far_the_planner_places_a_furnace_here():
    step = _planner().propose(READY + AROUND + ["near(table)", "near(grass)"], set(), set())
    assert step.action == "place(furnace)", step


def test_by_the_furnace_with_the_table_far_the_planner_places_a_table_here():
    facts = READY + ["has(wood,2)"] + AROUND + ["near(furnace)", "near(grass)"]
    step = _planner().propose([f for f in facts if f != "has(wood,1)"], set(), set())
    assert step.action == "place(table)", step


def test_by_neither_station_the_planner_walks_to_one():
    step = _planner().propose(READY + AROUND + ["near(grass)"], set(), set())
    assert step.action in ("go_to(table)", "go_to(furnace)"), step


def test_a_station_that_cannot_be_placed_here_is_walked_to():
    poor = [f for f in READY if not f.startswith("has(stone,")]
    step = _planner().propose(poor + ["reachable(table)", "reachable(furnace)", "facing(grass)", "near(table)"], set(), set())
    assert step.action == "go_to(furnace)", "no stone for a furnace and none in reach: the far one is the way"
