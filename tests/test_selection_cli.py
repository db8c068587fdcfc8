"""``walle-asp select``: rule files and transitions in, the selected rule file out."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from walle_asp.cli import main
from walle_asp.rulefile import load_rules

CANDIDATES = """\
% lacks_pickaxe/1: no wood pickaxe in the inventory
lacks_pickaxe(T) :- count(T, wood_pickaxe, 0).

% r_table_wood_lt3: a table needs 3 wood
fails(r_table_wood_lt3, T) :- occurs(T, place(table)), count(T, wood, N), N < 3.
% r_table_wood_lt2: a table needs 2 wood
fails(r_table_wood_lt2, T) :- occurs(T, place(table)), count(T, wood, N), N < 2.
% r_table_wood_lt5: a table needs 5 wood
fails(r_table_wood_lt5, T) :- occurs(T, place(table)), count(T, wood, N), N < 5.
% r_stone_pickaxe: stone needs a wood pickaxe
fails(r_stone_pickaxe, T) :- occurs(T, collect(stone)), lacks_pickaxe(T).
"""

PRIOR = """\
% r_cs_table: a table needs wood
fails(r_cs_table, T) :- occurs(T, place(table)), count(T, wood, N), N < 1.
% r_cs_tree: trees cannot be collected
fails(r_cs_tree, T) :- occurs(T, collect(tree)).
"""

# (id, before, action, success, stochastic): tables need 3 wood, stone needs a wood pickaxe,
# and collecting a tree fails at random.
TRANSITIONS = [
    ("t01", ["has(health,9)"], "place(table)", False, False),
    ("t02", ["has(wood,1)"], "place(table)", False, False),
    ("t03", ["has(wood,2)"], "place(table)", False, False),
    ("t04", ["has(wood,3)"], "place(table)", True, False),
    ("t05", ["has(wood,4)"], "place(table)", True, False),
    ("t06", ["facing(stone)"], "collect(stone)", False, False),
    ("t07", ["facing(stone)", "has(wood_pickaxe,1)"], "collect(stone)", True, False),
    ("t08", ["facing(tree)"], "collect(tree)", True, False),
    ("t09", ["facing(tree)"], "collect(tree)", False, True),
    ("t10", ["facing(stone)", "has(wood,1)"], "collect(stone)", False, False),
]


@pytest.fixture
def files(tmp_path: Path) -> dict[str, Path]:
    (tmp_path / "candidates.lp").write_text(CANDIDATES)
    (tmp_path / "prior.lp").write_text(PRIOR)
    lines = [json.dumps({"id": i, "before": b, "action": a, "success": ok, "after": [], "stochastic": s}) for i, b, a, ok, s in TRANSITIONS]
    (tmp_path / "t.jsonl").write_text("\n".join(lines) + "\n")
    return {"candidates": tmp_path / "candidates.lp", "prior": tmp_path / "prior.lp", "transitions": tmp_path / "t.jsonl", "out": tmp_path / "out.lp"}


def run_json(capsys, *argv: str) -> dict:
    assert main(["select", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_with_a_prior_the_output_keeps_its_precise_rules_and_the_selected_ones(files, capsys):
    data = run_json(capsys, str(files["candidates"]), "--transitions", str(files["transitions"]), "--prior", str(files["prior"]), "--budget", "2", "--out", str(files["out"]))
    assert data["selected"] == ["r_stone_pickaxe", "r_table_wood_lt3"]
    # t01 the prior explains; t09 failed at random: t02, t03, t06, t10 remain.
    assert (data["covered"], data["mispredicted"], data["optimal"]) == (4, 4, True)
    assert data["greedy_covered"] == 4 and data["greedy_selected"] == ["r_stone_pickaxe", "r_table_wood_lt3"]
    assert data["prior_kept"] == ["r_cs_table"] and data["prior_dropped"] == ["r_cs_tree"]
    assert {(r["id"], r["reason"], r["by"]) for r in data["removed"]} == {("r_table_wood_lt2", "dominated", "r_table_wood_lt3"), ("r_table_wood_lt5", "imprecise", None)}
    written = load_rules(files["out"])
    assert written.ids() == ["lacks_pickaxe/1", "r_cs_table", "r_stone_pickaxe", "r_table_wood_lt3"]
    stats = written.by_id("r_table_wood_lt3").provenance
    assert (stats.support, stats.contradicts, stats.covers) == (3, 0, 2)
    assert "% r_stone_pickaxe: stone needs a wood pickaxe [support 2, contradicts 0, covers 2]" in files["out"].read_text()


def test_without_a_prior_every_failure_is_mispredicted_but_random_ones(files, capsys):
    data = run_json(capsys, str(files["candidates"]), "-t", str(files["transitions"]), "--budget", "none", "--out", str(files["out"]))
    assert (data["covered"], data["mispredicted"], data["optimal"]) == (5, 5, True)
    assert data["selected"] == ["r_stone_pickaxe", "r_table_wood_lt3"]
    assert load_rules(files["out"]).ids() == ["lacks_pickaxe/1", "r_stone_pickaxe", "r_table_wood_lt3"]


def test_a_budget_of_one_takes_the_rule_with_fewer_body_literals(files, capsys):
    # Both rules cover two mispredicted transitions; r_stone_pickaxe has 2 body literals, the other 3.
    data = run_json(capsys, str(files["candidates"]), "-t", str(files["transitions"]), "--prior", str(files["prior"]), "--budget", "1", "--out", str(files["out"]))
    assert data["selected"] == ["r_stone_pickaxe"] and data["covered"] == 2 and data["optimal"]


def test_a_lower_precision_admits_the_wider_rule_which_then_loses_on_precision(files, capsys):
    # r_table_wood_lt5 fires on t01-t05: 3 failures of 5, precision 0.6. Admitted at 0.6, it covers
    # what r_table_wood_lt3 covers with as many literals, so the more precise one stands for it.
    def reason(min_precision: str) -> tuple[str, str | None]:
        data = run_json(capsys, str(files["candidates"]), "-t", str(files["transitions"]), "--budget", "1", "--min-precision", min_precision, "--out", str(files["out"]))
        assert data["selected"] == ["r_table_wood_lt3"]
        return next((r["reason"], r["by"]) for r in data["removed"] if r["id"] == "r_table_wood_lt5")

    assert reason("1") == ("imprecise", None)
    assert reason("0.6") == ("dominated", "r_table_wood_lt3")


def test_text_output_names_the_rules_and_the_proof(files, capsys):
    assert main(["select", str(files["candidates"]), "-t", str(files["transitions"]), "--prior", str(files["prior"]), "--budget", "2", "--out", str(files["out"])]) == 0
    out = capsys.readouterr().out
    assert "selected 2 of 4 candidate rule(s): they cover 4 of 4 mispredicted transition(s), optimal (proven)" in out
    assert "prior: kept 1 failure rule(s); dropped 1 imprecise: r_cs_tree" in out


def test_a_missing_transition_file_is_bad_input(files, capsys):
    missing = files["transitions"].with_name("nope.jsonl")
    assert main(["select", str(files["candidates"]), "-t", str(missing), "--budget", "2", "--out", str(files["out"])]) == 2
    assert f"{missing}: no such file" in capsys.readouterr().err
    assert not files["out"].exists()


def test_a_rule_in_both_prior_and_candidates_is_bad_input(files, capsys):
    files["prior"].write_text(PRIOR + "fails(r_stone_pickaxe, T) :- occurs(T, collect(stone)).\n")
    assert main(["select", str(files["candidates"]), "-t", str(files["transitions"]), "--prior", str(files["prior"]), "--budget", "2", "--out", str(files["out"])]) == 2
    err = capsys.readouterr().err
    assert "rule id r_stone_pickaxe is already used in" in err


def test_a_negative_budget_is_refused_by_the_parser(files, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["select", str(files["candidates"]), "-t", str(files["transitions"]), "--budget", "-3", "--out", str(files["out"])])
    assert exit_.value.code == 2
    assert "expected a whole number >= 0 or 'none', got '-3'" in capsys.readouterr().err
