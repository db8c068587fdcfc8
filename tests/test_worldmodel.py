"""WorldModel on small hand-written rule files: check, predict, verify, effects."""

from __future__ import annotations

import pytest

from walle_asp.kg import build
from walle_asp.rulefile import gate_text
from walle_asp.worldmodel import WorldModel

RULES = """\
% r_table_wood: a table needs 2 wood
fails(r_table_wood,T) :- occurs(T,place(table)), count(T,wood,N), N < 2.
% r_pickaxe_table: a pickaxe is made near a table
fails(r_pickaxe_table,T) :- occurs(T,make(wood_pickaxe)), not holds(T,near(table)).
% r_lava: lava cannot be collected
fails(r_lava,T) :- occurs(T,collect(lava)).
% r_no_sleep_on_sand: nobody sleeps on sand
fails(r_no_sleep_on_sand,T) :- occurs(T,sleep), holds(T,on(sand)).
% r_sword_cap: at most 2 stone for a sword
fails(r_sword_cap,T) :- occurs(T,make(stone_sword)), count(T,stone,N), N > 2.
effect(r_tree_wood,T,gained(wood,1)) :- occurs(T,collect(tree)), not failed(T).
effect(r_table_cost,T,lost(wood,2)) :- occurs(T,place(table)), not failed(T).
effect(r_table_near,T,becomes(near(table))) :- occurs(T,place(table)), not failed(T).
effect(r_go,T,becomes(facing(X))) :- occurs(T,go_to(X)), not failed(T).
effect(r_pickaxe,T,gained(wood_pickaxe,1)) :- occurs(T,make(wood_pickaxe)), not failed(T).
effect(r_sleep,T,becomes(sleeping)) :- occurs(T,sleep), not failed(T).
"""


@pytest.fixture(scope="module")
def rules():
    return gate_text(RULES, "small.lp")


@pytest.fixture
def model(rules):
    return WorldModel([rules], kg=build(rules))


def test_check_names_the_rule_and_the_missing_count(model):
    judgement = model.check(["has(wood,1)"], "place(table)")
    assert not judgement.ok
    assert judgement.rules == ("r_table_wood",)
    (missing,) = judgement.missing
    assert (missing.kind, missing.subject, missing.amount, missing.have) == ("count", "wood", 2, 1)
    assert missing.fact() == "has(wood,2)"
    assert judgement.hints == ("wood: collect(tree) produces it here",)
    assert judgement.feedback("place(table)") == (
        "place(table) is predicted to fail (r_table_wood). missing: 2 wood (have 1). wood: collect(tree) produces it here"
    )


def test_check_ok_when_conditions_hold(model):
    judgement = model.check(["has(wood,2)"], "place(table)")
    assert judgement.ok and judgement.rules == () and judgement.missing == ()
    assert judgement.feedback("place(table)") == "place(table): predicted to succeed"


def test_missing_fluent_a_fluent_to_avoid_an_upper_bound_and_impossible(model):
    need = model.check([], "make(wood_pickaxe)")
    assert [(r.kind, r.subject) for r in need.missing] == [("need", "near(table)")]
    assert need.hints == ("table: place(table) makes one nearby",)
    avoid = model.check(["on(sand)"], "sleep")
    assert [(r.kind, r.subject, r.fact()) for r in avoid.missing] == [("avoid", "on(sand)", "not on(sand)")]
    cap = model.check(["has(stone,4)"], "make(stone_sword)")
    assert [(r.kind, r.amount, r.words()) for r in cap.missing] == [("at_most", 2, "at most 2 stone (have 4)")]
    never = model.check(["has(wood,9)"], "collect(lava)")
    assert [r.words() for r in never.missing] == ["nothing: r_lava says this action always fails"]


def test_predict_applies_effects_and_returns_none_on_failure(model):
    assert model.predict(["has(wood,3)", "facing(grass)"], "place(table)") == ("facing(grass)", "has(wood,1)", "near(table)")
    assert model.predict(["has(wood,1)"], "place(table)") is None
    assert model.predict(["has(wood,2)"], "place(table)") == ("near(table)",)


def test_verify_reports_first_failing_step_one_based_with_states(model):
    plan = ["collect(tree)", "collect(tree)", "place(table)", "make(wood_pickaxe)", "collect(lava)", "collect(tree)"]
    report = model.verify(["facing(tree)"], plan)
    assert not report.ok
    assert report.failed_step == 5
    assert report.rule == "r_lava"
    assert report.states == (
        ("facing(tree)",),
        ("facing(tree)", "has(wood,1)"),
        ("facing(tree)", "has(wood,2)"),
        ("facing(tree)", "near(table)"),
        ("facing(tree)", "has(wood_pickaxe,1)", "near(table)"),
    )
    data = report.as_dict()
    assert data["failed_step"] == 5 and data["missing"] == ["impossible"]


def test_verify_first_step_failure_is_step_one(model):
    report = model.verify([], ["make(wood_pickaxe)", "collect(tree)"])
    assert (report.ok, report.failed_step, report.rule) == (False, 1, "r_pickaxe_table")
    assert report.states == ((),)


def test_verify_valid_plan(model):
    report = model.verify(["has(wood,1)"], ["collect(tree)", "place(table)", "make(wood_pickaxe)"])
    assert report.ok and report.failed_step is None and report.rule is None
    assert report.states[-1] == ("has(wood_pickaxe,1)", "near(table)")
    assert len(report.states) == 4


def test_effects_are_clamped_at_max_count(rules):
    model = WorldModel([rules], max_count=3)
    report = model.verify(["has(wood,2)"], ["collect(tree)"] * 3)
    assert [s for s in report.states] == [("has(wood,2)",), ("has(wood,3)",), ("has(wood,3)",), ("has(wood,3)",)]
    nine = WorldModel([rules]).verify(["has(wood,8)"], ["collect(tree)", "collect(tree)"])
    assert nine.states[-1] == ("has(wood,9)",)


def test_functional_fluents_are_replaced_others_persist(model):
    report = model.verify(["facing(grass)", "on(grass)", "sees(cow)"], ["go_to(tree)", "go_to(water)"])
    assert report.states[1] == ("facing(tree)", "on(grass)", "sees(cow)")
    assert report.states[2] == ("facing(water)", "on(grass)", "sees(cow)")


def test_universe_grows_with_unseen_fluents_actions_and_items(model):
    assert "near(table)" in model.fluents  # an effect rule names it
    assert not model.check([], "make(wood_pickaxe)").ok
    assert "sees(zombie)" not in model.fluents
    kept = model.predict(["sees(zombie)", "has(sapling,2)", "near(table)"], "make(wood_pickaxe)")
    assert kept == ("has(sapling,2)", "has(wood_pickaxe,1)", "near(table)", "sees(zombie)")
    assert "sees(zombie)" in model.fluents and "make(wood_pickaxe)" in model.actions
    # an action no rule mentions is predicted to succeed and changes nothing
    assert model.predict(["has(sapling,2)"], "place(plant)") == ("has(sapling,2)",)
    assert "place(plant)" in model.actions


def test_effects_lists_rule_kind_and_term(model):
    assert model.effects(["has(wood,3)"], "place(table)") == [
        ("r_table_cost", "effect", "lost(wood,2)"),
        ("r_table_near", "effect", "becomes(near(table))"),
    ]
    assert model.effects(["has(wood,1)"], "place(table)") == []


def test_state_terms_are_canonicalised(model):
    assert model.predict(["has( wood , 2 )"], "place( table )") == ("near(table)",)


def test_a_fluent_outside_the_universe_grounds_again_where_the_rules_can_see_it(model):
    model.check(["has(wood,1)"], "place(table)")
    assert model.groundings == 1
    model.check(["has(wood,1)"], "place(table)")
    assert model.groundings == 1
    # no rule of place(table) reads or makes near(furnace): it is carried over, not grounded
    assert model.predict(["near(furnace)", "has(wood,2)"], "place(table)") == ("near(furnace)", "near(table)")
    assert model.groundings == 1
    model.check(["has(iron,1)"], "place(table)")  # a new item: its absence now counts as 0
    assert model.groundings == 2
    model.check(["on(sand)"], "sleep")  # r_no_sleep_on_sand reads it
    model.check(["on(grass)"], "sleep")
    assert model.groundings == 4


def test_a_new_count_of_a_known_item_reuses_the_grounding(model):
    model.check(["has(wood,1)"], "place(table)")
    for n in range(2, 6):
        model.check([f"has(wood,{n})"], "place(table)")
    assert model.groundings == 1
