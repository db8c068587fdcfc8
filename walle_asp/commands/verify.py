"""``walle-asp verify --rules R.lp --state S.json --plan P.txt [--json]``: judge a plan before it runs."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

HELP = "verify a plan against rule files: the first step that breaks a rule, and what is missing"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--rules", nargs="+", required=True, metavar="RULES.lp")
    p.add_argument("--state", required=True, metavar="S.json", help='the state: a JSON list of facts, or {"facts": [...]}')
    p.add_argument("--plan", required=True, metavar="P.txt", help="one action term per line (# starts a comment)")
    p.add_argument("--json", action="store_true")


def _read_state(path: str) -> list[str]:
    from ..errors import BadInputError, Diagnostic, RecordError
    from ..terms import TermError, canonical_term

    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BadInputError(f"{path}: no such file") from None
    except json.JSONDecodeError as exc:
        raise RecordError(f"{path}:{exc.lineno}: invalid JSON: {exc.msg}", [Diagnostic(path, exc.lineno, exc.colno, f"invalid JSON: {exc.msg}")]) from None
    facts = data.get("facts") if isinstance(data, dict) else data
    if not isinstance(facts, list):
        raise RecordError(f'{path}: expected a JSON list of facts or an object with "facts", got {type(data).__name__}')
    out = []
    for i, fact in enumerate(facts):
        try:
            out.append(canonical_term(fact))
        except TermError as exc:
            raise RecordError(f"{path}: fact {i + 1}: {exc}") from None
    return out


def _read_plan(path: str) -> list[str]:
    from ..errors import BadInputError, Diagnostic, RecordError
    from ..terms import TermError, canonical_term

    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise BadInputError(f"{path}: no such file") from None
    plan = []
    for number, line in enumerate(lines, start=1):
        text = line.split("#", 1)[0].strip()
        if not text:
            continue
        try:
            plan.append(canonical_term(text))
        except TermError as exc:
            raise RecordError(f"{path}:{number}: {exc}", [Diagnostic(path, number, None, str(exc))]) from None
    return plan


def run(args: argparse.Namespace) -> int:
    from ..kg import build
    from ..rulefile import load_rule_files
    from ..worldmodel import WorldModel

    rulesets = load_rule_files(args.rules)
    state = _read_state(args.state)
    plan = _read_plan(args.plan)
    model = WorldModel(rulesets, kg=build(rulesets))
    report = model.verify(state, plan)
    if args.json:
        data = report.as_dict()
        data["plan"] = plan
        print(json.dumps(data, indent=2))
    elif report.ok:
        print(f"plan ok: {len(plan)} step(s) predicted to succeed")
        print("predicted final state: " + ", ".join(report.states[-1]))
    else:
        step = report.failed_step
        print(f"step {step} ({plan[step - 1]}) is predicted to fail: {', '.join(report.rules)}")
        for line in report.why_lines():
            print(f"  {line}")
    return 0 if report.ok else 1
