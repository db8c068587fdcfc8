"""``walle-asp verify``: exit codes, the JSON report, and bad input located by file and line."""

from __future__ import annotations

import json

import pytest

RULES = """\
% r_table_wood: a table needs 2 wood
fails(r_table_wood,T) :- occurs(T,place(table)), count(T,wood,N), N < 2.
% r_pickaxe_table: a pickaxe is made near a table
fails(r_pickaxe_table,T) :- occurs(T,make(wood_pickaxe)), not holds(T,near(table)).
effect(r_tree_wood,T,gained(wood,1)) :- occurs(T,collect(tree)), not failed(T).
effect(r_table_cost,T,lost(wood,2)) :- occurs(T,place(table)), not failed(T).
effect(r_table_near,T,becomes(near(table))) :- occurs(T,place(table)), not failed(T).
"""


@pytest.fixture
def files(write):
    def _files(state: str, plan: str, rules: str = RULES):
        return write("rules.lp", rules), write("state.json", state), write("plan.txt", plan)

    return _files


def test_valid_plan_exits_0_with_the_final_state(cli, files):
    rules, state, plan = files('["has(wood,1)"]', "collect(tree)\n# a comment\nplace(table)  # then a table\n")
    code, out, err = cli("verify", "--rules", rules, "--state", state, "--plan", plan)
    assert code == 0, err
    assert out.splitlines() == ["plan ok: 2 step(s) predicted to succeed", "predicted final state: near(table)"]


def test_invalid_plan_exits_1_naming_step_rule_and_missing(cli, files):
    rules, state, plan = files('{"facts": ["has(wood,1)"]}', "place(table)\nmake(wood_pickaxe)\n")
    code, out, _ = cli("verify", "--rules", rules, "--state", state, "--plan", plan)
    assert code == 1
    lines = out.splitlines()
    assert lines[0] == "step 1 (place(table)) is predicted to fail: r_table_wood"
    assert "  missing: 2 wood (have 1)" in lines
    assert "  hint: wood: collect(tree) produces it here" in lines


def test_json_report_keys(cli, files):
    rules, state, plan = files('["has(wood,2)"]', "place(table)\nmake(wood_pickaxe)\nplace(table)\n")
    code, out, _ = cli("verify", "--rules", rules, "--state", state, "--plan", plan, "--json")
    assert code == 1
    data = json.loads(out)
    assert {"ok", "failed_step", "rule", "missing"} <= set(data)
    assert data["ok"] is False and data["failed_step"] == 3 and data["rule"] == "r_table_wood"
    assert data["missing"] == ["has(wood,2)"]
    assert data["plan"] == ["place(table)", "make(wood_pickaxe)", "place(table)"]
    assert data["states"][-1] == ["near(table)"]


def test_json_ok(cli, files):
    rules, state, plan = files("[]", "collect(tree)\n")
    code, out, _ = cli("verify", "--rules", rules, "--state", state, "--plan", plan, "--json")
    data = json.loads(out)
    assert code == 0 and data["ok"] is True and data["failed_step"] is None and data["rule"] is None and data["missing"] == []


@pytest.mark.parametrize(
    "state, plan, message",
    [
        ('["has(wood,1)",\n "near(table)"\n', "collect(tree)\n", "state.json:3: invalid JSON: Expecting ',' delimiter"),
        ('["has(wood,1)", "near(table"]', "collect(tree)\n", "state.json: fact 2: expected a ground ASP term such as has(wood,2), got 'near(table'"),
        ('{"fluents": []}', "collect(tree)\n", 'state.json: expected a JSON list of facts or an object with "facts", got dict'),
        ("[]", "collect(tree)\n\nplace(table\n", "plan.txt:3: expected a ground ASP term such as has(wood,2), got 'place(table'"),
    ],
)
def test_bad_state_or_plan_exits_2_with_file_and_line(cli, files, state, plan, message):
    rules, state_path, plan_path = files(state, plan)
    code, out, err = cli("verify", "--rules", rules, "--state", state_path, "--plan", plan_path)
    assert code == 2 and out == ""
    assert err.strip().endswith(message), err


def test_missing_files_and_bad_rules_exit_2(cli, files, tmp_path):
    rules, state, plan = files("[]", "collect(tree)\n")
    code, _, err = cli("verify", "--rules", rules, "--state", tmp_path / "nope.json", "--plan", plan)
    assert code == 2 and err.strip().endswith("nope.json: no such file")
    code, _, err = cli("verify", "--rules", rules, "--state", state, "--plan", tmp_path / "nope.txt")
    assert code == 2 and err.strip().endswith("nope.txt: no such file")
    bad_rules, _, _ = files("[]", "collect(tree)\n", rules="fails(r_x,T) :- occurs(T,sleep), foo(T).\n")
    code, _, err = cli("verify", "--rules", bad_rules, "--state", state, "--plan", plan)
    assert code == 2 and "rules.lp:1:" in err and "atom used but defined nowhere: foo/1" in err
