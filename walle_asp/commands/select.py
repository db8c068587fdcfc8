"""``walle-asp select CANDIDATES.lp --transitions T.jsonl [--prior PRIOR.lp] --budget L --out RULES.lp``.

Mispredicted transitions are the failures the prior does not predict (no prior: every action
succeeds); transitions whose outcome the world drew at random (``stochastic``) are never counted
as explained. The prior keeps the failure rules that are precise enough (at the default
``--min-precision 1``: that fire on no successful transition); the others are dropped, and the
failures only they predicted count as mispredicted. The output file holds the kept prior rules,
the selected candidates (with their support, contradictions and coverage), and the auxiliary
definitions those use.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HELP = "choose the candidate failure rules that explain the most mispredictions within a budget (clingo, proven optimal)"


def _budget(text: str) -> int | None:
    if text.lower() == "none":
        return None
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0 or 'none', got {text!r}")
    return value


def _precision(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not 0 <= value <= 1:
        raise argparse.ArgumentTypeError(f"expected a number from 0 to 1, got {text!r}")
    return value


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("candidates", metavar="CANDIDATES.lp", help="rule file with the candidate failure rules")
    p.add_argument("--transitions", "-t", nargs="+", required=True, metavar="T.jsonl", help="transition files (JSONL)")
    p.add_argument("--prior", metavar="PRIOR.lp", help="the current model's rules (default: none, every action succeeds)")
    p.add_argument("--budget", type=_budget, required=True, metavar="L", help="at most L selected rules ('none': no limit)")
    p.add_argument("--min-precision", type=_precision, default=1.0, metavar="P", help="each chosen rule's precision is at least P (default 1: it fires on no successful transition)")
    p.add_argument("--out", required=True, metavar="RULES.lp", help="where to write the selected rule file")
    p.add_argument("--timeout", type=float, default=10.0, help="solver time limit in seconds (default 10)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    from ..records import read_transitions
    from ..rulefile import load_rule_files, write_ruleset
    from ..selection import select_rules

    paths = [args.prior, args.candidates] if args.prior else [args.candidates]
    rulesets = load_rule_files(paths)
    prior, candidates = (rulesets[0], rulesets[1]) if args.prior else (None, rulesets[0])
    transitions = read_transitions(args.transitions)
    outcome = select_rules(
        candidates,
        transitions,
        prior=prior,
        budget=args.budget,
        min_precision=args.min_precision,
        timeout=args.timeout,
        sources=tuple(str(Path(p)) for p in args.transitions),
    )
    write_ruleset(args.out, outcome.ruleset)
    result = outcome.result
    if args.json:
        data = result.as_json()
        data.update(out=str(args.out), prior_kept=list(outcome.prior_kept), prior_dropped=list(outcome.prior_dropped), stochastic=outcome.stochastic)
        print(json.dumps(data, indent=2))
        return 0
    proof = "optimal (proven)" if result.optimal else f"not proven within {args.timeout:g} s; at most {result.bound} can be covered"
    failure_rules = sum(1 for r in candidates.rules if r.kind == "fail")
    print(f"selected {len(result.selected)} of {failure_rules} candidate rule(s): they cover {result.covered} of {result.mispredicted} mispredicted transition(s), {proof}, {result.seconds:.2f} s")
    print(f"greedy: {len(result.greedy_selected)} rule(s) cover {result.greedy_covered}")
    for rule in outcome.selected_rules:
        p = rule.provenance
        print(f"  {rule.id}  [support {p.support}, contradicts {p.contradicts}, covers {p.covers}]  {rule.gloss}".rstrip())
    if prior is not None:
        dropped = f"; dropped {len(outcome.prior_dropped)} imprecise: {', '.join(outcome.prior_dropped)}" if outcome.prior_dropped else ""
        print(f"prior: kept {len(outcome.prior_kept)} failure rule(s){dropped}")
    if outcome.stochastic:
        print(f"{outcome.stochastic} failure(s) drawn at random by the world are not counted as mispredicted")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0
