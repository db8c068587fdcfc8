"""The world model's per-action programs, its step cache and its seeded universe.

Per-action programs must answer exactly what one program over every action, grounded from scratch,
answers (the oracle below: ``plan.lp`` over the whole plan with the state and the plan as facts, all
rules and all explanations); the cache must never hand back an answer the universe has outgrown.
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pytest

from walle_asp.resources import encoding
from walle_asp.rulefile import gate_text, program_text
from walle_asp.solver import Session, Source
from walle_asp.worldmodel import _WHY_SHOW, WorldModel, _explanation, _requirement, _sorted_requirements

RULES = """\
% r_table_wood: a table needs 2 wood
fails(r_table_wood,T) :- occurs(T,place(table)), count(T,wood,N), N < 2.
% r_asleep: nothing but sleep while sleeping
fails(r_asleep,T) :- occurs(T,A), holds(T,sleeping), A != sleep.
% busy/1: making something
busy(T) :- occurs(T,make(_)).
% r_busy_night: nothing is made at night
fails(r_busy_night,T) :- busy(T), holds(T,night).
% r_only_water: only water is drunk
fails(r_only_water,T) :- occurs(T,drink(X)), not occurs(T,drink(water)).
% r_eat_none: nothing is eaten that is not held
fails(r_eat_none,T) :- occurs(T,eat(X)), count(T,X,0).
% r_go_lava: lava is not walked to
fails(r_go_lava,T) :- occurs(T,go_to(lava)).
% r_crowded: nothing is placed in sight of two kinds of creature
fails(r_crowded,T) :- occurs(T,place(X)), #count { C : holds(T,sees(C)) } >= 2.
% dark/1: night away from a table
dark(T) :- holds(T,night), not holds(T,near(table)).
% r_dark: nothing is collected in the dark
fails(r_dark,T) :- occurs(T,collect(X)), dark(T).
effect(r_go,T,becomes(facing(X))) :- occurs(T,go_to(X)), not failed(T).
effect(r_tree_wood,T,gained(wood,1)) :- occurs(T,collect(tree)), not failed(T).
effect(r_table_cost,T,lost(wood,2)) :- occurs(T,place(table)), not failed(T).
effect(r_table_near,T,becomes(near(table))) :- occurs(T,place(table)), not failed(T).
effect(r_sleep,T,becomes(sleeping)) :- occurs(T,sleep), not failed(T).
effect(r_wake,T,stops(sleeping)) :- occurs(T,noop), not failed(T).
may(r_sapling,T,gained(sapling,1)) :- occurs(T,collect(grass)), not failed(T).
% mines/2: what an action mines
mines(T,M) :- occurs(T,collect(M)).
mines(T,M) :- occurs(T,do), holds(T,facing(M)).
% r_coal_pickaxe: coal needs a wood pickaxe
fails(r_coal_pickaxe,T) :- mines(T,coal), count(T,wood_pickaxe,N), N < 1.
"""

ACTIONS = ["place(table)", "collect(tree)", "collect(grass)", "make(wood_pickaxe)", "drink(water)", "drink(lava)",
           "eat(apple)", "eat(cow)", "go_to(tree)", "go_to(lava)", "sleep", "noop",
           "collect(coal)", "do"]
FLAGS = ["sleeping", "night", "near(table)", "facing(grass)", "on(sand)", "sees(cow)", "sees(zombie)", "known(cow)", "facing(coal)"]


@pytest.fixture(scope="module")
def rules():
    return gate_text(RULES, "programs.lp")


def oracle(model: WorldModel, state, plan):
    """(ok, failed step, rules, missing, states) from one program over the whole plan, from scratch,
    over the model's current items."""
    rulesets = model.rulesets
    facts = [f"init({f})." for f in state] + [f"plan({a},{t})." for t, a in enumerate(plan, start=1)]
    facts += [f"item({i})." for i in sorted(model._items)]
    facts += [f"kind({k}(X),{k}) :- state({k}(X),_)." for k in model.functional]
    session = Session(["-c", f"horizon={len(plan)}", "-c", f"max_count={model.max_count}", "-c", "show_states=1"])
    session.add(Source.from_file(encoding("base.lp")))
    session.add(Source.from_file(encoding("plan.lp")))
    session.add(Source("<rules>", program_text(rulesets)))
    session.add(Source("<why>", "".join(_explanation(r) for rs in rulesets for r in rs.rules) + _WHY_SHOW))
    session.add(Source("<facts>", "\n".join(facts) + "\n"))
    session.ground()
    failed, rules, reasons, states = None, [], [], {}
    for sym in session.solve().model:
        if sym.name == "first_failure":
            failed = sym.arguments[0].number
        elif sym.name == "fail_at":
            rules.append(str(sym.arguments[0]))
        elif sym.name == "why":
            reasons.append(_requirement(str(sym.arguments[0]), sym.arguments[2]))
        elif sym.name == "state":
            states.setdefault(sym.arguments[1].number, []).append(str(sym.arguments[0]))
    rules.sort()
    missing = [r for rule in rules for r in _sorted_requirements(x for x in reasons if x is not None and x.rule == rule)]
    last = failed if failed is not None else len(plan) + 1
    return failed is None, failed, tuple(rules), tuple(missing), tuple(tuple(sorted(states.get(t, []))) for t in range(1, last + 1))


def answers(report):
    return report.ok, report.failed_step, report.rules, report.missing, report.states


states = st.builds(
    lambda wood, apple, flags: ([f"has(wood,{wood})"] if wood else []) + ([f"has(apple,{apple})"] if apple else []) + flags,
    st.integers(0, 4), st.integers(0, 2), st.lists(st.sampled_from(FLAGS), unique=True, max_size=4),
)
plans = st.lists(st.sampled_from(ACTIONS), min_size=1, max_size=5)


@settings(max_examples=40, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cases=st.lists(st.tuples(states, plans), min_size=1, max_size=4))
def test_per_action_programs_answer_what_one_program_from_scratch_answers(rules, cases):
    cached, uncached = WorldModel([rules]), WorldModel([rules], cache_size=0)
    for state, plan in cases:
        expected = oracle(cached, state, plan)
        assert answers(cached.verify(state, plan)) == expected
        assert answers(uncached.verify(state, plan)) == oracle(uncached, state, plan)


def test_each_action_is_grounded_once_and_only_the_rules_that_can_fire_on_it(rules):
    model = WorldModel([rules], fluents={"facing(tree)"})
    assert model.verify(["has(wood,3)"], ["place(table)", "go_to(tree)", "place(table)"]).failed_step == 3
    assert model.groundings == 2
    model.verify(["has(wood,3)"], ["go_to(tree)", "place(table)"])  # facing(tree) comes from the universe: no growth
    assert model.groundings == 2
    program = model._programs["go_to(tree)"].session.control
    heads = {sa.symbol.name for sa in program.symbolic_atoms if sa.symbol.name in ("fails", "effect", "may", "busy")}
    assert heads == {"fails", "effect"}  # r_asleep (any action) and r_go; no table, making or sapling rules
    assert {str(sa.symbol.arguments[0]) for sa in program.symbolic_atoms.by_signature("fails", 2)} == {"r_asleep"}
    # its state externals: what r_asleep and dark/1 (which may fire on any action) read, and what
    # r_go makes (a facing replaces a facing); counts, and fluents no rule reads, are carried over
    assert set(model._programs["go_to(tree)"].position) == {"sleeping", "near(table)", "facing(tree)"}
    assert model.predict(["known(cow)", "has(wood,2)"], "go_to(tree)") == ("facing(tree)", "has(wood,2)", "known(cow)")
    assert model.groundings == 2
    assert model.predict(["known(cow)", "facing(grass)"], "go_to(tree)") == ("facing(tree)", "known(cow)")
    assert model.groundings == 3


def test_an_atom_the_action_binds_keeps_out_the_rules_that_need_another(rules):
    model = WorldModel([rules])
    assert model.check([], "collect(tree)").ok
    program = model._programs["collect(tree)"]
    # mines(T,M) :- occurs(T,collect(M)) defines mines(_,tree) only: r_coal_pickaxe cannot fire,
    # so what it reads (the wood pickaxe's counts) stays out of the program's externals
    assert not any(f.startswith("has(wood_pickaxe,") for f in program.position)
    assert model.check([], "collect(coal)").rules == ("r_coal_pickaxe",)
    assert model.check(["has(wood_pickaxe,1)"], "collect(coal)").ok
    # on do, mines' second statement leaves the material unbound: the rule is in
    assert model.check(["facing(coal)"], "do").rules == ("r_coal_pickaxe",)
    assert model.check(["facing(grass)"], "do").ok


def test_a_repeated_pair_is_answered_from_the_cache(rules):
    model = WorldModel([rules])
    first = model.check(["has(wood,1)"], "place(table)")
    assert model.cache_hits == 0
    assert model.check(["has(wood,1)"], "place(table)") == first
    assert model.predict(["has(wood,3)"], "place(table)") == model.predict(["has(wood,3)"], "place(table)") == ("has(wood,1)", "near(table)")
    assert model.cache_hits == 2
    assert model.effects(["has(wood,3)"], "place(table)") == [("r_table_cost", "effect", "lost(wood,2)"), ("r_table_near", "effect", "becomes(near(table))")]
    assert model.cache_hits == 3


def test_the_cache_never_answers_for_a_universe_that_has_grown(rules):
    model = WorldModel([rules])
    # apple is no item yet, so no count of it is 0 and r_eat_none cannot fire
    assert model.check([], "eat(apple)").ok
    assert model.check([], "eat(apple)").ok and model.cache_hits == 1
    model.check(["has(apple,1)"], "eat(apple)")  # apple becomes an item: its absence counts as 0
    judgement = model.check([], "eat(apple)")
    assert (judgement.ok, judgement.rules) == (False, ("r_eat_none",))
    assert model.cache_hits == 1
    assert answers(model.verify([], ["eat(apple)"])) == oracle(model, [], ["eat(apple)"])


def test_bounded_programs_and_cache_stay_correct(rules):
    small = WorldModel([rules], max_programs=2, cache_size=2)
    reference = WorldModel([rules], cache_size=0)
    for _ in range(2):
        for action in ("collect(tree)", "place(table)", "go_to(lava)", "sleep"):
            for wood in (1, 2):
                assert small.check([f"has(wood,{wood})"], action) == reference.check([f"has(wood,{wood})"], action)
    assert len(small._programs) <= 2 and len(small._cache) <= 2
    assert small.groundings > reference.groundings == 4


def test_a_seeded_universe_never_grows(rules):
    fluents = {f"has({i},{n})" for i in ("wood", "apple", "sapling") for n in range(1, 10)} | set(FLAGS) | {"facing(tree)", "facing(lava)"}
    model = WorldModel([rules], fluents=fluents, actions=set(ACTIONS))
    universe = set(model.fluents)
    for action in ACTIONS:
        model.verify(["has(wood,2)", "sees(cow)"], [action, "collect(tree)", action])
    assert model.fluents == universe
    assert model.groundings == len(ACTIONS)
