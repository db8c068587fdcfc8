"""check's counts against hand counts, and situation classes against transition-by-transition checking."""

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from walle_asp.consistency import FireCache, check, fire_table
from walle_asp.facts import transition_facts
from walle_asp.records import Transition
from walle_asp.resources import encoding
from walle_asp.rulefile import gate_text, program_text
from walle_asp.solver import Session, Source

RULES = """
% r_table_wood: a table needs 2 wood
fails(r_table_wood, T) :- occurs(T, place(table)), count(T, wood, N), N < 2.
% r_pick_table: a pickaxe needs a table nearby
fails(r_pick_table, T) :- occurs(T, make(wood_pickaxe)), not holds(T, near(table)).
% r_never: never fires
fails(r_never, T) :- occurs(T, make(diamond_sword)).
% r_table_cost: a table costs 2 wood
effect(r_table_cost, T, lost(wood, 2)) :- occurs(T, place(table)), not failed(T).
"""


def T(i, before, action, success, after=(), stochastic=False):
    return Transition(id=f"t{i}", before=list(before), action=action, success=success, after=list(after), stochastic=stochastic)


TRANSITIONS = [
    T(1, ["has(wood,1)"], "place(table)", False, ["has(wood,1)"]),
    T(2, ["has(wood,3)"], "place(table)", True, ["has(wood,1)", "near(table)"]),
    T(3, ["has(wood,2)"], "place(table)", True, ["near(table)"]),
    T(4, [], "place(table)", False),
    T(5, ["has(wood,2)", "near(table)"], "make(wood_pickaxe)", True, ["has(wood,1)", "has(wood_pickaxe,1)", "near(table)"]),
    T(6, ["has(wood,2)"], "make(wood_pickaxe)", True, ["has(wood,2)"], stochastic=True),
    T(7, ["has(wood,2)"], "make(wood_pickaxe)", False, ["has(wood,2)"]),
    T(8, ["has(wood,5)"], "place(table)", False, ["has(wood,5)"]),
]


def test_counts_match_a_hand_count():
    report = check([gate_text(RULES, "r.lp")], TRANSITIONS)
    stats = {r.id: (r.fires, r.support, r.contradicts) for r in report.rules}
    # r_table_wood fires on t1, t4 (both failed). r_pick_table on t6 (ok) and t7 (failed).
    # r_table_cost fires on successful table placements t2, t3: t2 lost 2 wood, t3 lost 2 wood.
    assert stats == {"r_table_wood": (2, 2, 0), "r_pick_table": (2, 1, 1), "r_never": (0, 0, 0), "r_table_cost": (2, 2, 0)}
    # predicted fail: t1 t4 t6 t7; observed fail: t1 t4 t7 t8
    assert (report.true_positive, report.false_positive, report.true_negative, report.false_negative) == (3, 1, 3, 1)
    assert report.accuracy == pytest.approx(6 / 8)
    assert report.precision == pytest.approx(3 / 4)
    assert report.recall == pytest.approx(3 / 4)
    assert report.mispredicted == ("t6", "t8")
    assert report.deterministic == 7 and report.accuracy_deterministic == pytest.approx(6 / 7)
    assert not report.ok
    [e] = report.explanations
    assert (e.rule, e.transition) == ("r_pick_table", "t6")
    assert "action make(wood_pickaxe)" in e.facts and any("near(table)" in f for f in e.facts)


def test_effect_contradiction_is_counted():
    rules = gate_text("effect(r_cost, T, lost(wood, 1)) :- occurs(T, place(table)), not failed(T).\n")
    report = check([rules], TRANSITIONS)
    [r] = report.rules
    assert (r.fires, r.support, r.contradicts) == (2, 0, 2)
    assert not report.ok


def test_fire_table_lists_transitions():
    table = fire_table(gate_text(RULES), TRANSITIONS)
    assert table.fires == {"r_table_wood": frozenset({"t1", "t4"}), "r_pick_table": frozenset({"t6", "t7"}), "r_never": frozenset()}
    assert table.predicted_fail == frozenset({"t1", "t4", "t6", "t7"})


# ------------------------------------------------------------ classes agree with plain checking

ITEMS = ["wood", "stone", "coal"]
FLUENTS = ["near(table)", "near(furnace)", "facing(grass)", "facing(water)", "on(sand)"]
ACTIONS = ["place(table)", "make(wood_pickaxe)", "collect(stone)", "collect(grass)"]


def plain_stats(ruleset, transitions):
    """The consistency encoding on one situation per transition, without projection or classes."""
    session = Session()
    session.add(Source.from_file(encoding("base.lp")))
    session.add(Source.from_file(encoding("consistency.lp")))
    session.add(Source("r", program_text([ruleset]) + "".join(f"rule({r.id}).\n" for r in ruleset.rules if r.kind == "fail")))
    session.add(Source("f", transition_facts(transitions, items=ITEMS)))
    session.ground()
    return {s.arguments[0].name: tuple(a.number for a in s.arguments[1:]) for s in session.solve().model if s.name == "stat"}


rule_text = st.builds(
    lambda i, action, item, op, k, fluent, neg: (
        f"fails(r_{i}, T) :- occurs(T, {action}), count(T, {item}, N), N {op} {k}"
        + (f", {'not ' if neg else ''}holds(T, {fluent})" if fluent else "")
        + "."
    ),
    st.integers(0, 10**6),
    st.sampled_from(ACTIONS + ["collect(M)", "A"]),
    st.sampled_from(ITEMS),
    st.sampled_from(["<", "<=", ">", ">=", "=", "!="]),
    st.integers(0, 4),
    st.one_of(st.none(), st.sampled_from(FLUENTS + ["has(stone,2)", "facing(X)"])),
    st.booleans(),
)


@settings(max_examples=40, deadline=None)
@given(st.lists(rule_text, min_size=1, max_size=6, unique_by=lambda r: r.split(",")[0]), st.integers(0, 10**6))
def test_classes_agree_with_plain_checking(rules, seed):
    rules = [r.replace("holds(T, facing(X))", "holds(T, facing(grass))") for r in rules]
    ruleset = gate_text("\n".join(rules) + "\n")
    rng = random.Random(seed)
    transitions = [
        Transition(
            id=f"t{j}",
            before=[f"has({i},{rng.randint(1, 5)})" for i in ITEMS if rng.random() < 0.6] + [f for f in FLUENTS if rng.random() < 0.4],
            action=rng.choice(ACTIONS),
            success=rng.random() < 0.5,
        )
        for j in range(60)
    ]
    report = check([ruleset], transitions, explain=False)
    assert {r.id: (r.fires, r.support, r.contradicts) for r in report.rules} == plain_stats(ruleset, transitions)


def test_a_chance_rule_is_refuted_by_enough_successes_without_its_effect_and_contradicts_none():
    rules = gate_text("""
% r_sapling: grass sometimes gives a sapling (p 0.5)
may(r_sapling, T, gained(sapling, 1)) :- occurs(T, collect(grass)), not failed(T).
""")
    few = [T(i, [], "collect(grass)", True, []) for i in range(6)]
    [stat] = check([rules], few).rules
    assert (stat.fires, stat.support, stat.contradicts, stat.refuted) == (6, 0, 0, False)
    many = [T(i, [], "collect(grass)", True, []) for i in range(7)]
    [stat] = check([rules], many).rules
    assert stat.refuted and stat.contradicts == 0
    once = many + [T(99, [], "collect(grass)", True, ["has(sapling,1)"])]
    assert not check([rules], once).rules[0].refuted


# ------------------------------------------------------------ the fire cache of a growing buffer


@settings(max_examples=25, deadline=None)
@given(st.lists(rule_text, min_size=2, max_size=8, unique_by=lambda r: r.split(",")[0]), st.integers(0, 10**6))
def test_a_fire_cache_gives_the_tables_of_grounding_everything_as_the_buffer_grows(rules, seed):
    rules = [r.replace("holds(T, facing(X))", "holds(T, facing(grass))") for r in rules]
    rng = random.Random(seed)
    transitions = [
        Transition(id=f"t{j}", before=[f"has({i},{rng.randint(1, 5)})" for i in ITEMS if rng.random() < 0.6] + [f for f in FLUENTS if rng.random() < 0.4],
                   action=rng.choice(ACTIONS), success=rng.random() < 0.5)
        for j in range(45)
    ]
    cache = FireCache()
    for end in (15, 30, 45):
        some = gate_text("\n".join(r for r in rules if rng.random() < 0.7) + "\n")  # rules come and go between calls
        assert fire_table(some, transitions[:end], cache=cache) == fire_table(some, transitions[:end])


def test_a_fire_cache_grounds_a_known_rule_only_on_new_transitions_and_a_new_rule_on_all(monkeypatch):
    import walle_asp.consistency as consistency

    grounded: list[tuple[tuple[str, ...], int]] = []
    real = consistency._fire_table

    def counting(rulesets, transitions, timeout):
        grounded.append((tuple(r.id for rs in rulesets for r in rs.rules), len(transitions)))
        return real(rulesets, transitions, timeout)

    monkeypatch.setattr(consistency, "_fire_table", counting)
    cache = FireCache()
    first = gate_text("fails(r_table_wood, T) :- occurs(T, place(table)), count(T, wood, N), N < 2.\n")
    both = gate_text(RULES.split("% r_table_cost")[0])
    fire_table(first, TRANSITIONS[:5], cache=cache)
    table = fire_table(both, TRANSITIONS, cache=cache)
    assert grounded[0] == (("r_table_wood",), 5)
    assert sorted(grounded[1:]) == [(("r_never", "r_pick_table"), 8), (("r_table_wood",), 3)]
    assert fire_table(both, TRANSITIONS, cache=cache) == table
    assert len(grounded) == 3, "nothing new: nothing grounded"
    assert table == fire_table(both, TRANSITIONS)


def test_a_fire_cache_stands_aside_for_rules_that_read_other_rules_or_auxiliaries():
    from walle_asp.records import Rule, RuleSet

    cache = FireCache()
    with_aux = gate_text("% mines/2: the action mines M\nmines(T, M) :- occurs(T, collect(M)).\n"
                         "fails(r_stone, T) :- mines(T, stone), count(T, wood_pickaxe, 0).\n")
    assert not FireCache.applies([with_aux])
    stone = [T(1, [], "collect(stone)", False), T(2, ["has(wood_pickaxe,1)"], "collect(stone)", True)]
    assert fire_table(with_aux, stone, cache=cache).fires == {"r_stone": frozenset({"t1"})}
    with_effect = gate_text(RULES)
    assert not FireCache.applies([with_effect])
    assert fire_table(with_effect, TRANSITIONS, cache=cache) == fire_table(with_effect, TRANSITIONS)
    assert cache.done == {}
    # the gate refuses a failure rule that reads failed/1 or fails/2; the cache would stand aside too
    reads = Rule(id="r_after", clause="fails(r_after,T) :- occurs(T,sleep), not fails(r_other,T).")
    assert not FireCache.applies([RuleSet(rules=(reads,))])
