"""At dusk the planner tops up drink and food from a source near by: the night is spent in a nook,
awake where no stone walls it up."""

from __future__ import annotations

from walle_asp.agents.planner import DUSK_LOW, Planner
from walle_asp.agents.runner import AgentRun, AgentSpec


def _planner() -> Planner:
    planner = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)._proposer()
    assert isinstance(planner, Planner)
    planner.achievements = ["collect_diamond"]
    return planner


def _facts(drink: int, food: int = 9) -> list[str]:
    return [f"has(drink,{drink})", f"has(food,{food})", "has(energy,9)", "has(health,9)", "reachable(water)", "reachable(grass)", "facing(grass)"]


def test_at_dusk_a_vital_below_its_mark_is_topped_up():
    planner = _planner()
    assert not planner.propose(_facts(drink=DUSK_LOW["drink"]), set()).goal.startswith("survive"), "by day it waits"
    planner.dusk = True
    step = planner.propose(_facts(drink=DUSK_LOW["drink"]), set())
    assert step.action in ("drink(water)", "collect(water)") and step.goal == "survive: drink before the night", step
    assert not planner.propose(_facts(drink=DUSK_LOW["drink"] + 1), set()).goal.startswith("survive"), "above the mark"


def test_at_dusk_a_dear_source_is_left_for_the_morning():
    planner = _planner()
    planner.dusk = True
    fields = ["has(drink,9)", "has(energy,9)", "has(health,9)", "reachable(grass)", "facing(grass)"]
    step = planner.propose(fields + ["has(food,5)"], set())
    assert not step.goal.startswith("survive"), ("no cow: a sapling to find, a plant to grow", step)
    assert planner.propose(fields + ["has(food,5)", "reachable(cow)"], set()).goal == "survive: food before the night"
    planner.dusk = False
    step = planner.propose(fields + ["has(food,2)"], set())
    assert step.goal == "survive: food" and step.cost > 30, "a vital running low is topped up however dear"


def test_at_night_a_vital_at_its_end_is_topped_up_before_the_shelter():
    planner = _planner()
    night = _facts(drink=2) + ["night"]
    assert planner.propose(night, set()).action == "shelter"
    step = planner.propose(_facts(drink=1) + ["night"], set())
    assert step.action in ("drink(water)", "collect(water)") and step.goal == "survive: drink at night", step
    dry = [f for f in _facts(drink=1) if f != "reachable(water)"] + ["night"]
    assert planner.propose(dry, set()).action == "shelter", "no source in reach: the shelter"


def test_out_of_energy_the_player_sleeps_before_a_vital_that_is_not_at_its_end():
    planner = _planner()
    tired = [f for f in _facts(drink=3) if not f.startswith("has(energy,")] + ["has(energy,1)"]
    assert planner.propose(tired, set()).action == "sleep", "drink at 3 waits: asleep, thirst runs at half"
    parched = [f for f in tired if not f.startswith("has(drink,")] + ["has(drink,1)"]
    assert planner.propose(parched, set()).goal == "survive: drink", "a drink at hand, at its end, first"
    hungry = [f for f in tired if f != "has(food,9)"] + ["has(food,1)"]
    assert planner.propose(hungry, set()).action == "sleep", "no cow: food is dear, sleep first"
