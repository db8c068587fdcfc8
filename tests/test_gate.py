"""The gate: every rejection says where and why; nothing a rule file smuggles in runs."""

import pytest

from walle_asp.errors import ForbiddenConstructError, RuleFileError, RuleSyntaxError, UndefinedAtomError, UnsafeVariableError
from walle_asp.rulefile import gate_text, load_rule_files, load_rules

GOOD = "fails(r_a, T) :- occurs(T, place(table)), count(T, wood, N), N < 2.\n"


def messages(err) -> list[str]:
    return [str(d) for d in err.value.diagnostics]


@pytest.mark.parametrize(
    "text, needle",
    [
        ('#script (python)\nimport os\n#end.\n', "'#script' is not allowed in a rule file (it would run code)"),
        ('#include "/etc/passwd".\n', "'#include' is not allowed in a rule file (it would read another file)"),
        ("#external occurs(1, a).\n", "'#external' is not allowed"),
        ("#program step(t).\n", "'#program' is not allowed"),
        ("#const k = 2.\n", "'#const' is not allowed"),
        ("#show fails/2.\n", "'#show' is not allowed"),
        ("#minimize { 1, T : occurs(T, a) }.\n", "'#minimize' is not allowed"),
        ("fails(r_a, T) :- occurs(T, A), X = @evil(A).\n", "'@evil' calls are not allowed in a rule file (they would run code)"),
    ],
)
def test_forbidden_constructs_name_the_line(write, text, needle):
    path = write("bad.lp", GOOD + text)
    with pytest.raises(ForbiddenConstructError) as err:
        load_rules(path)
    assert any(m.startswith(f"{path}:2:") and needle in m for m in messages(err)), messages(err)


def test_forbidden_words_in_comments_and_strings_are_fine():
    rs = gate_text('% #script and @x in a comment\nfails(r_a, T) :- occurs(T, say("#include @x")).\n')
    assert rs.ids() == ["r_a"]


def test_script_never_runs(write, tmp_path):
    marker = tmp_path / "PWNED"
    path = write("evil.lp", f'#script (python)\nimport pathlib\npathlib.Path("{marker}").write_text("x")\n#end.\n' + GOOD)
    with pytest.raises(ForbiddenConstructError):
        load_rules(path)
    assert not marker.exists()


def test_syntax_error_carries_path_line_and_clingo_message(write):
    path = write("syn.lp", GOOD + "\nfails(r_b T) :- occurs(T, x).\n")
    with pytest.raises(RuleSyntaxError) as err:
        load_rules(path)
    assert str(err.value).startswith(f"{path}:3:")
    assert "syntax error, unexpected" in str(err.value)
    d = err.value.diagnostics[0]
    assert (d.path, d.line, d.column) == (str(path), 3, 11)


def test_unsafe_variable_is_named(write):
    path = write("u.lp", "fails(r_a, X) :- occurs(T, x).\n")
    with pytest.raises(UnsafeVariableError) as err:
        load_rules(path)
    assert f"{path}:1:" in str(err.value) and "unsafe variable X" in str(err.value)


def test_undefined_predicate_is_an_error(write):
    path = write("d.lp", "fails(r_a, T) :- occurs(T, x), hungry(T).\n")
    with pytest.raises(UndefinedAtomError) as err:
        load_rules(path)
    assert f"{path}:1:" in str(err.value)
    assert "atom used but defined nowhere: hungry/1" in str(err.value)


def test_auxiliary_predicates_defined_in_the_file_are_allowed():
    rs = gate_text("station(table).\nstation(furnace).\nfails(r_a, T) :- occurs(T, make(X)), station(S), not holds(T, near(S)).\n")
    assert [(r.id, r.kind) for r in rs.rules] == [("station/1", "aux"), ("r_a", "fail")]


def test_auxiliary_defined_in_another_loaded_file(write):
    a = write("a.lp", "station(table).\n")
    b = write("b.lp", "fails(r_a, T) :- occurs(T, make(X)), station(S), not holds(T, near(S)).\n")
    assert [rs.ids() for rs in load_rule_files([a, b])] == [["station/1"], ["r_a"]]
    with pytest.raises(UndefinedAtomError, match="station/1"):
        load_rules(b)


@pytest.mark.parametrize(
    "text, needle",
    [
        ("fails(r_a, T) :- occurs(T, x), outcome(T, fail).\n", "must not read outcome/2 (the observed outcome)"),
        ("fails(r_a, T) :- occurs(T, x), after(T, near(table)).\n", "must not read after/2"),
        ("fails(r_a, T) :- occurs(T, x), gained(T, wood, 1).\n", "must not read gained/3"),
        ("fails(r_a, T) :- occurs(T, x), not failed(T).\n", "failed/1 may only be read by effect rules"),
        (":- occurs(T, x).\n", "an integrity constraint is not allowed in a rule file"),
        ("{ fails(r_a, T) } :- occurs(T, x).\n", "unsupported head"),
        ("holds(T, near(table)) :- occurs(T, x).\n", "must not define holds/2"),
        ("count(T, wood, 3) :- occurs(T, x).\n", "must not define count/3"),
        ("sit_holds(T, 1) :- occurs(T, x).\n", "must not define sit_holds/2"),
        ("fails(R, T) :- occurs(T, x), R = r_a.\n", "the rule id 'R' in fails/2 must be a constant"),
        ("fails(r_A, T) :- occurs(T, x).\n", "the rule id 'r_A'"),
        ("fails(r_a, T) :- occurs(T, x).\neffect(r_a, T, lost(wood, 1)) :- occurs(T, x), not failed(T).\n", "names a fail rule on line 1 and a effect rule here"),
    ],
)
def test_rule_shape_rejections(text, needle):
    with pytest.raises(RuleFileError) as err:
        gate_text(text, "x.lp")
    assert any(needle in m for m in messages(err)), messages(err)


def test_duplicate_rule_id_across_files(write):
    a = write("a.lp", GOOD)
    b = write("b.lp", GOOD)
    with pytest.raises(RuleFileError, match=rf"rule id r_a is already used in {a}:1"):
        load_rule_files([a, b])


def test_every_problem_is_reported_at_once():
    with pytest.raises(RuleFileError) as err:
        gate_text("fails(r_a, T) :- occurs(T, x), outcome(T, ok).\n:- occurs(T, y).\nfails(r_b, T) :- occurs(T, z), nope(T).\n", "m.lp")
    lines = sorted(d.line for d in err.value.diagnostics)
    assert lines == [1, 2, 3]


def test_effect_rules_may_read_failed():
    rs = gate_text("effect(r_cost, T, lost(wood, 2)) :- occurs(T, place(table)), not failed(T).\nmay(r_sap, T, gained(sapling, 1)) :- occurs(T, collect(grass)), not failed(T).\n")
    assert [(r.id, r.kind) for r in rs.rules] == [("r_cost", "effect"), ("r_sap", "may")]
