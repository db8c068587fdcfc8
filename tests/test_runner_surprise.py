"""WALL-E learns when a success changed what its model did not predict, not only when an outcome
was mispredicted: water drunk for no drink leaves every outcome right and the player dying."""

from __future__ import annotations

from walle_asp.agents.runner import AgentRun, AgentSpec
from walle_asp.records import Transition

VITALS = ["has(food,5)", "has(energy,9)", "has(health,9)"]


def _success(action: str, before: list[str], after: list[str]) -> Transition:
    return Transition(id="t1", before=sorted(before), action=action, success=True, after=sorted(after))


def test_a_gain_the_model_expects_that_did_not_come_is_a_surprise():
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    facing = VITALS + ["facing(water)", "near(water)"]
    dry = _success("drink(water)", facing + ["has(drink,3)"], facing + ["has(drink,2)"])
    assert run._surprising_effects(dry) == {"drink"}
    wet = _success("drink(water)", facing + ["has(drink,3)"], facing + ["has(drink,4)"])
    assert run._surprising_effects(wet) == set(), "the prior believes water quenches: no surprise"
    grass = VITALS + ["facing(grass)", "near(grass)", "has(drink,3)", "has(wood_pickaxe,1)"]
    assert run._surprising_effects(_success("collect(grass)", grass, grass)) == set(), "a sapling one time in ten is not expected"


def test_a_tool_or_material_changed_that_no_rule_speaks_of_is_a_surprise_a_vital_drifting_is_not():
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    ground = VITALS + ["facing(grass)", "near(grass)", "has(drink,5)"]
    table = _success("place(table)", ground + ["has(wood,2)", "has(coal,4)"], ground + ["has(wood,2)", "near(table)"])
    assert run._surprising_effects(table) == {"wood", "coal"}, "the wood believed used stayed, the coal went"
    walked = _success("place(table)", ground + ["has(wood,2)"], [f for f in ground if f != "has(drink,5)"] + ["has(drink,4)", "near(table)"])
    assert run._surprising_effects(walked) == set(), "wood used as believed; a drink lost on the way is the hours"
    assert AgentRun(AgentSpec(kind="prior"), "survival_task", steps=50, seed=0)._surprising_effects(table) == set(), "no model, no surprise"


def test_a_surprising_success_sets_learning_off_like_a_misprediction(monkeypatch):
    batches: dict[bool, list[int]] = {}
    for surprised in (False, True):
        run = AgentRun(AgentSpec(kind="walle", learn_every=2), "survival_task", steps=40, seed=0)
        sizes = batches.setdefault(surprised, [])
        monkeypatch.setattr(run, "_surprising_effects", lambda t, surprised=surprised: {"drink"} if surprised else set())
        monkeypatch.setattr(run, "_learn", lambda batch, sizes=sizes: sizes.append(len(batch)))
        run.episode(0)
    assert len(batches[True]) > len(batches[False]), batches
    assert all(n >= 2 for n in batches[True][:-1]), "a batch still waits for learn_every transitions"
