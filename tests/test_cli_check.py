import json

from walle_asp.records import write_transitions

from test_consistency import RULES, TRANSITIONS


def test_check_json_has_the_promised_keys(write, cli, tmp_path):
    rules = write("r.lp", RULES)
    tr = tmp_path / "t.jsonl"
    write_transitions(tr, TRANSITIONS)
    code, out, err = cli("check", rules, "--transitions", tr, "--json")
    assert code == 1, err
    data = json.loads(out)
    for key in ("ok", "rules", "transitions", "accuracy", "precision", "recall", "mispredicted", "errors"):
        assert key in data
    assert data["ok"] is False and data["transitions"] == 8 and data["mispredicted"] == ["t6", "t8"]
    assert {r["id"]: (r["fires"], r["support"], r["contradicts"]) for r in data["rules"]}["r_pick_table"] == (2, 1, 1)


def test_check_consistent_exits_0(write, cli, tmp_path):
    rules = write("r.lp", "fails(r_table_wood, T) :- occurs(T, place(table)), count(T, wood, N), N < 2.\n")
    tr = tmp_path / "t.jsonl"
    write_transitions(tr, TRANSITIONS)
    code, out, _ = cli("check", rules, "-t", tr)
    assert code == 0
    assert "accuracy: 0.7500" in out and out.strip().endswith("ok")


def test_check_without_transitions_reports_the_gate(write, cli):
    rules = write("r.lp", RULES)
    code, out, _ = cli("check", rules)
    assert code == 0 and "gate passed" in out and "r_table_cost" in out


def test_syntax_error_exits_2_with_file_and_line(write, cli):
    rules = write("bad.lp", "% a comment\nfails(r_a, T) :- occurs(T, x).\nfails(r_b T) :- occurs(T, y).\n")
    code, out, err = cli("check", rules)
    assert code == 2
    assert f"{rules}:3:" in err and "syntax error" in err


def test_syntax_error_json_lists_errors(write, cli):
    rules = write("bad.lp", "fails(r_b T) :- occurs(T, y).\n")
    code, out, _ = cli("check", rules, "--json")
    data = json.loads(out)
    assert code == 2 and data["ok"] is False
    assert data["errors"][0]["line"] == 1 and data["errors"][0]["path"] == str(rules)
    assert "syntax error" in data["errors"][0]["message"]


def test_script_exits_2_and_never_runs(write, cli, tmp_path):
    marker = tmp_path / "ran"
    rules = write("evil.lp", f'#script (python)\nopen("{marker}", "w").write("x")\n#end.\nfails(r_a, T) :- occurs(T, x).\n')
    code, _, err = cli("check", rules)
    assert code == 2 and "'#script' is not allowed" in err and f"{rules}:1:" in err
    assert not marker.exists()


def test_bad_jsonl_and_missing_files_exit_2(write, cli, tmp_path):
    rules = write("r.lp", RULES)
    bad = write("t.jsonl", '{"id": "a", "before": [], "action": "x", "success": 3}\n')
    code, _, err = cli("check", rules, "-t", bad)
    assert code == 2 and f"{bad}:1:" in err and "field 'success'" in err
    code, _, err = cli("check", tmp_path / "nope.lp")
    assert code == 2 and "no such file" in err
    code, _, err = cli("check", rules, "-t", tmp_path / "nope.jsonl")
    assert code == 2 and "nope.jsonl: no such file" in err


def test_fmt_check_and_rewrite(write, cli):
    messy = write("m.lp", "fails(r_b,T):-occurs(T,x).\n\n\nfails(r_a, T) :- occurs(T,   y).\n")
    before = messy.read_text()
    code, out, _ = cli("fmt", "--check", messy)
    assert code == 1 and f"would reformat {messy}" in out and messy.read_text() == before
    code, out, _ = cli("fmt", messy)
    assert code == 0 and messy.read_text() == "% r_a:\nfails(r_a,T) :- occurs(T,y).\n\n% r_b:\nfails(r_b,T) :- occurs(T,x).\n"
    code, out, _ = cli("fmt", "--check", messy)
    assert code == 0 and out == ""


def test_fmt_refuses_a_bad_file_and_leaves_it(write, cli):
    bad = write("b.lp", "fails(r_b T) :- occurs(T, y).\n")
    code, _, err = cli("fmt", bad)
    assert code == 2 and f"{bad}:1:" in err and bad.read_text() == "fails(r_b T) :- occurs(T, y).\n"


NOTHING_FAILS = "fails(r_never, T) :- occurs(T, make(diamond_sword)).\n"
TABLE_WOOD = "fails(r_table_wood, T) :- occurs(T, place(table)), count(T, wood, N), N < 2.\n"


def test_baseline_gives_the_cover_rate_of_what_it_mispredicts(write, cli, tmp_path):
    rules, base = write("learnt.lp", TABLE_WOOD), write("prior.lp", NOTHING_FAILS)
    tr = tmp_path / "t.jsonl"
    write_transitions(tr, TRANSITIONS)
    code, out, err = cli("check", rules, "-t", tr, "--baseline", base, "--json")
    assert code == 0, err
    # the baseline predicts every action to work: it mispredicts the deterministic failures t1, t4,
    # t7 and t8; a table needs two wood predicts t1 and t4 (t7 is a make, t8 held five wood)
    assert json.loads(out)["baseline"] == {"files": [str(base)], "accuracy_deterministic": 3 / 7, "mispredicted_deterministic": 4, "covered": 2, "cover_rate": 0.5}
    code, out, _ = cli("check", rules, "-t", tr, "--baseline", base)
    assert code == 0 and f"baseline ({base}): mispredicts 4 deterministic transition(s)" in out and "predict 2 of them right: cover rate 0.5000" in out
    code, out, _ = cli("check", base, "-t", tr, "--baseline", base)
    assert "predict 0 of them right: cover rate 0.0000" in out


def test_baseline_needs_transitions_and_a_good_file(write, cli, tmp_path):
    rules = write("learnt.lp", TABLE_WOOD)
    code, _, err = cli("check", rules, "--baseline", write("prior.lp", NOTHING_FAILS))
    assert code == 2 and "--baseline needs --transitions" in err
    tr = tmp_path / "t.jsonl"
    write_transitions(tr, TRANSITIONS)
    bad = write("bad.lp", NOTHING_FAILS + "fails(r_b T) :- occurs(T, y).\n")
    code, _, err = cli("check", rules, "-t", tr, "--baseline", bad)
    assert code == 2 and f"{bad}:2:" in err and "syntax error" in err
