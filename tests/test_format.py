"""Canonical form: golden output, and load -> write -> load is the identity."""

from hypothesis import given, settings
from hypothesis import strategies as st

from walle_asp.records import Provenance, Rule, RuleFileHeader, RuleSet
from walle_asp.rulefile import format_ruleset, gate_text, load_rules, write_ruleset

GOLDEN = """% title: golden
% env: mars
% world: task
% learner: symbolic
% source: a.jsonl, b.jsonl
% date: 2026-12-13

% station/1: the crafting stations
station(furnace).
station(table).

% r_make_near: making needs every station nearby [support 4, contradicts 0, covers 3]
fails(r_make_near,T) :- occurs(T,make(X)), station(S), not holds(T,near(S)).

% r_table_cost: a table costs 2 diamonds
effect(r_table_cost,T,lost(diamond,2)) :- occurs(T,place(table)), not failed(T).
"""


def test_golden_file_is_canonical_and_round_trips(write, tmp_path):
    messy = write("m.lp", """% title: golden
% env: mars
% world: task
% learner: symbolic
% source: a.jsonl,b.jsonl
% date: 2026-12-13

% r_table_cost: a table costs 2 diamonds
effect(r_table_cost, T, lost(diamond, 2)) :- occurs(T, place(table)),
    not failed(T).
% station/1: the crafting stations
station(table). station(furnace).
% r_make_near: making needs every station nearby [support 4, contradicts 0, covers 3]
fails(r_make_near, T) :- occurs(T, make(X)), station(S), not holds(T, near(S)).
""")
    rs = load_rules(messy)
    assert format_ruleset(rs) == GOLDEN
    out = tmp_path / "out.lp"
    write_ruleset(out, rs)
    again = load_rules(out)
    assert again.model_copy(update={"path": None}) == rs.model_copy(update={"path": None})
    assert rs.by_id("r_make_near").provenance.covers == 3
    assert rs.header.source == ("a.jsonl", "b.jsonl")


def test_write_refuses_a_rule_set_that_does_not_pass_the_gate(tmp_path):
    bad = RuleSet(rules=(Rule(id="r_a", clause="fails(r_a,T) :- occurs(T,x), outcome(T,fail)."),))
    out = tmp_path / "x.lp"
    try:
        write_ruleset(out, bad)
    except Exception as exc:
        assert "must not read outcome/2" in str(exc)
    else:
        raise AssertionError("write_ruleset wrote a rule set the gate rejects")
    assert not out.exists()


ids = st.from_regex(r"r_[a-z][a-z0-9_]{0,8}", fullmatch=True)
glosses = st.text(alphabet=st.characters(whitelist_categories=("Ll", "Lu", "Nd"), whitelist_characters=" ,-"), max_size=30).map(str.strip)
bodies = st.lists(
    st.sampled_from(["count(T,wood,N), N < 2", "holds(T,near(table))", "not holds(T,facing(water))", "count(T,stone,M), M >= 1", "holds(T,on(sand))"]),
    min_size=0,
    max_size=3,
    unique=True,
)
actions = st.sampled_from(["place(table)", "make(wood_pickaxe)", "collect(M)", "sleep"])


def _rule(rule_id, action, body, gloss, support):
    literals = ", ".join([f"occurs(T,{action})"] + body)
    return Rule(id=rule_id, clause=f"fails({rule_id},T) :- {literals}.", gloss=gloss, provenance=Provenance(learner="test", support=support))


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(ids, actions, bodies, glosses, st.one_of(st.none(), st.integers(0, 99))), max_size=5, unique_by=lambda x: x[0]))
def test_text_format_parse_round_trip(specs):
    rules = tuple(_rule(*s) for s in specs)
    rs = RuleSet(header=RuleFileHeader(env="mars", learner="test"), rules=rules)
    text = format_ruleset(rs)
    parsed = gate_text(text, "rt.lp")
    assert format_ruleset(parsed) == text
    assert gate_text(format_ruleset(parsed), "rt.lp").rules == parsed.rules
    assert sorted(r.id for r in parsed.rules) == sorted(r.id for r in rules)
