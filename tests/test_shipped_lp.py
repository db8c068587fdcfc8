"""Every shipped encoding and rule file parses and grounds; rule files pass the gate and are canonical."""

from pathlib import Path

import pytest

from walle_asp.resources import encodings_dir, rules_dir
from walle_asp.rulefile import format_ruleset, load_rules
from walle_asp.solver import Session, Source

ENCODINGS = sorted(encodings_dir().glob("*.lp"))
RULE_FILES = sorted(rules_dir().rglob("*.lp"))


def test_there_is_something_to_check():
    assert ENCODINGS and RULE_FILES


@pytest.mark.parametrize("path", ENCODINGS, ids=lambda p: p.name)
def test_encoding_parses_and_grounds(path: Path):
    session = Session()
    session.add(Source.from_file(encodings_dir() / "base.lp"))
    if path.name != "base.lp":
        session.add(Source.from_file(path))
    session.ground()
    assert session.solve(timeout=30).satisfiable


@pytest.mark.parametrize("path", RULE_FILES, ids=lambda p: str(p.relative_to(rules_dir())))
def test_rule_file_passes_the_gate_and_is_canonical(path: Path):
    rs = load_rules(path)
    assert rs.rules
    assert format_ruleset(rs) == path.read_text(encoding="utf-8"), f"{path} is not in canonical form: run walle-asp fmt {path}"
