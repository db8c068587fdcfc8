"""WALL-E parched: with drink (or food) at 1 and every source in reach believed impossible, it tries
what it has not, whatever its health, rather than pursue an achievement."""

from __future__ import annotations

import random
from collections import Counter

from walle_asp.agents.planner import Planner
from walle_asp.agents.runner import AgentRun, AgentSpec, _parched_overrides

BY_WATER = ["has(food,9)", "has(energy,9)", "has(health,3)", "reachable(water)", "reachable(sand)", "near(water)"]


def _run() -> tuple[AgentRun, Planner]:
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    planner = run._proposer()
    assert isinstance(planner, Planner)
    planner.book.impossible |= {"collect(water)", "drink(water)"}
    return run, planner


def test_parched_only_when_the_sources_in_reach_are_given_up():
    run, planner = _run()
    assert run._parched(BY_WATER + ["has(drink,1)"], planner, set()) == ["drink"]
    assert run._parched(BY_WATER + ["has(drink,2)"], planner, set()) == [], "drink 2 is not yet parched"
    far = [f for f in BY_WATER if "water" not in f] + ["has(drink,0)"]
    assert run._parched(far, planner, set()) == [], "with no source in reach, exploring is what helps"
    planner.book.impossible.discard("collect(water)")
    assert run._parched(BY_WATER + ["has(drink,1)"], planner, set()) == []
    assert run._parched(BY_WATER + ["has(drink,1)"], planner, {"collect(water)"}) == ["drink"], "blocked counts as given up"


def test_a_parched_player_first_tries_what_it_never_tried_here():
    run, planner = _run()
    run.tried |= {"collect(water)", "drink(water)"}
    trial = run._parched_trial(BY_WATER + ["has(drink,0)"], random.Random(0), set(), ["drink"], planner)
    assert trial == "collect(sand)"


def _failed_without_a_sapling() -> tuple[AgentRun, Planner, list[str]]:
    run, planner = _run()
    run.tried |= {"collect(water)", "drink(water)"}
    run.richest_failure["collect(water)"] = Counter({"wood": 2})
    run.stock_since["collect(water)"] = run.env.step_count
    run.ever_held |= {"wood", "sapling", "iron"}  # iron held once, not now: the stock is not complete
    return run, planner, BY_WATER + ["has(drink,0)", "has(sapling,1)", "has(wood,2)"]


def test_holding_something_new_a_parched_player_tries_the_failed_source_again():
    run, planner, facts = _failed_without_a_sapling()
    assert run._parched_trial(facts, random.Random(0), set(), ["drink"], planner) == "collect(water)"
    assert run.richest_failure["collect(water)"]["sapling"] == 1, "the retry is counted as held"


def test_a_parched_player_does_not_wait_for_a_failed_source_s_whole_stock():
    run, planner, facts = _failed_without_a_sapling()
    assert run._achievement_retry(facts, planner) is None, "not parched, it waits"
    assert run._achievement_retry(facts, planner, ["drink"]) == "collect(water)"


def test_a_parched_trial_waits_out_the_night_in_the_shelter():
    assert _parched_overrides("do(make(wood_pickaxe))", ["drink"])
    assert _parched_overrides("survive: food", ["drink"]), "another vital's top-up gives way"
    assert not _parched_overrides("survive: drink", ["drink"]), "already after the vital"
    assert not _parched_overrides("survive: defend", ["drink"])
    assert not _parched_overrides("survive: the night", ["drink"]), "the shelter comes first"
    assert not _parched_overrides("do(make(wood_pickaxe))", [])
