"""``walle-asp check RULES.lp [MORE.lp ...] [--transitions T.jsonl ...] [--baseline BASE.lp ...] [--json]``.

With ``--baseline`` (the common-sense prior, ``rules/mars/commonsense.lp``), the baseline's rule
files are checked on the same transitions too, and the report adds the cover rate: of the
deterministic transitions the baseline mispredicts, the share the rules predict right (issue 5's
measure of what learning corrected).
"""

from __future__ import annotations

import argparse
import json
import sys

HELP = "gate rule files and check them against transitions (fires, support, contradictions, accuracy)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("rules", nargs="+", metavar="RULES.lp", help="rule files, loaded together")
    p.add_argument("--transitions", "-t", nargs="+", default=[], metavar="T.jsonl", help="transition files (JSONL)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--baseline", nargs="+", default=[], metavar="BASE.lp", help="rule files to compare with on the same transitions (e.g. rules/mars/commonsense.lp): adds the cover rate, the share of the deterministic transitions they mispredict that RULES predict right")
    p.add_argument("--all", action="store_true", help="list every rule, also those that never fire")
    p.add_argument("--timeout", type=float, default=120.0, help="solver time limit in seconds (default 120)")


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.4f}"


def _print_text(report, rulesets, verbose: bool = False, baseline: dict | None = None) -> None:
    n_rules = sum(1 for rs in rulesets for r in rs.rules if r.kind != "aux")
    print(f"{len(rulesets)} rule file(s), {n_rules} rule(s): gate passed")
    if not report.transitions:
        for rs in rulesets:
            for r in rs.rules:
                print(f"  {r.kind:6} {r.id}  {r.gloss}")
        return
    width = max((len(r.id) for r in report.rules), default=4)
    print(f"{'rule':{width}}  kind    fires  support  contradicts")
    silent = 0
    for r in report.rules:
        if r.fires == 0 and not verbose:
            silent += 1
            continue
        print(f"{r.id:{width}}  {r.kind:6} {r.fires:6} {r.support:8} {r.contradicts:12}" + ("  refuted (its effect never showed)" if r.refuted else ""))
    if silent:
        print(f"({silent} rule(s) fire on no transition; --all lists them)")
    print(f"transitions: {report.transitions} ({report.deterministic} deterministic)")
    print(f"accuracy: {_pct(report.accuracy)}  deterministic: {_pct(report.accuracy_deterministic)}  precision: {_pct(report.precision)}  recall: {_pct(report.recall)}")
    print(f"confusion (failure positive): tp {report.true_positive}  fp {report.false_positive}  tn {report.true_negative}  fn {report.false_negative}")
    if report.mispredicted:
        shown = ", ".join(report.mispredicted[:20]) + (" ..." if len(report.mispredicted) > 20 else "")
        print(f"mispredicted ({len(report.mispredicted)}): {shown}")
    for e in report.explanations:
        print(f"{e.rule} contradicts {e.transition}: fired on {', '.join(e.facts)}")
    if baseline is not None:
        files = ", ".join(baseline["files"])
        if baseline["mispredicted_deterministic"]:
            print(f"baseline ({files}): mispredicts {baseline['mispredicted_deterministic']} deterministic transition(s), deterministic accuracy {_pct(baseline['accuracy_deterministic'])}; "
                  f"these rules predict {baseline['covered']} of them right: cover rate {_pct(baseline['cover_rate'])}")
        else:
            print(f"baseline ({files}): mispredicts no deterministic transition (cover rate n/a)")
    print("ok" if report.ok else "FAILED: some rule contradicts a transition")


def _compare(base_report, report, transitions, paths) -> dict:
    """The baseline's figures on the same transitions, and the cover rate of the rules against it."""
    from ..align import cover_rate

    rate, wrong = cover_rate(base_report, report, transitions)
    return {
        "files": [str(p) for p in paths],
        "accuracy_deterministic": base_report.accuracy_deterministic,
        "mispredicted_deterministic": wrong,
        "covered": 0 if rate is None else round(rate * wrong),
        "cover_rate": rate,
    }


def run(args: argparse.Namespace) -> int:
    from ..consistency import check
    from ..errors import BadInputError, WalleError
    from ..records import CheckReport, read_transitions
    from ..rulefile import load_rule_files

    try:
        if args.baseline and not args.transitions:
            raise BadInputError("--baseline needs --transitions: a cover rate is measured on transitions")
        rulesets = load_rule_files(args.rules)
        base_rulesets = load_rule_files(args.baseline) if args.baseline else []
        transitions = read_transitions(args.transitions) if args.transitions else []
    except WalleError as exc:
        if args.json:
            errors = [d.as_dict() for d in exc.diagnostics] or [{"path": None, "line": None, "column": None, "message": str(exc)}]
            print(json.dumps(CheckReport(ok=False, errors=tuple(errors)).model_dump(mode="json"), indent=2))
        for d in exc.diagnostics or ():
            print(str(d), file=sys.stderr)
        if not exc.diagnostics:
            print(f"walle-asp check: {exc}", file=sys.stderr)
        return exc.exit_code
    baseline = None
    if transitions:
        report = check(rulesets, transitions, timeout=args.timeout)
        if base_rulesets:
            baseline = _compare(check(base_rulesets, transitions, timeout=args.timeout, explain=False), report, transitions, args.baseline)
    else:
        report = CheckReport(ok=True, files=tuple(rs.path for rs in rulesets if rs.path))
    if args.json:
        data = report.model_dump(mode="json")
        if not transitions:
            data["rules"] = [{"id": r.id, "kind": r.kind, "gloss": r.gloss, "path": rs.path} for rs in rulesets for r in rs.rules if r.kind != "aux"]
        if baseline is not None:
            data["baseline"] = baseline
        print(json.dumps(data, indent=2))
    else:
        _print_text(report, rulesets, args.all, baseline)
    return 0 if report.ok else 1
