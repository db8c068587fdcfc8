"""Benchmark: exact budgeted rule selection (clingo) against WALL-E's greedy selection.

The instances come from ``benchmarks/synthetic.py`` (its docstring says how they are made).
``seconds`` is end to end: removal of duplicate and dominated rules, grouping, the greedy
baseline, grounding and solving; generating the instance is timed apart.

    python benchmarks/select.py --transitions 50000 --rules 1000 [--budget L] [--seed S] [--json]
    python benchmarks/select.py --sweep [--seeds 20]          # budget 30 on 10k x 300, a Markdown table
    python benchmarks/select.py --compare --transitions 10000 --rules 300 --budget 30
                                                               # solver configurations side by side
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

if __name__ == "select":
    # This file has the standard library's name, and a script run from this folder has the
    # folder first on sys.path: whoever imports ``select`` then gets the real module.
    import importlib.machinery
    import importlib.util

    _spec = importlib.machinery.PathFinder.find_spec("select", [p for p in sys.path if Path(p or ".").resolve() != HERE])
    _real = importlib.util.module_from_spec(_spec)
    _spec.loader.exec_module(_real)
    sys.modules["select"] = _real
else:
    sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != HERE]
    sys.path.insert(0, str(HERE.parent))

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402

# The library is imported inside the functions: imported as ``select``, this file must not.

USC, BB = ("--opt-strategy=usc",), ("--opt-strategy=bb,hier",)
HEURISTIC = ("--heuristic=Domain",)
CONFIGURATIONS = {  # name: (decompose, arguments for the budgeted solves)
    "parts (each part for every budget), bb,hier + greedy heuristic: the default": (True, BB + HEURISTIC),
    "parts, usc": (True, USC),
    "one part (priced rules, then the budget), bb,hier + greedy heuristic": (False, BB + HEURISTIC),
    "one part, bb,hier": (False, BB),
    "one part, usc + greedy heuristic": (False, USC + HEURISTIC),
    "one part, usc": (False, USC),
}


def budget_arg(text: str) -> int | None:
    if text.lower() in ("none", "inf", "loose"):
        return None
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError("a budget is a whole number >= 0, or 'none'")
    return value


def run_one(transitions: int, rules: int, budget: int | None, seed: int, min_precision: float, timeout: float) -> dict:
    from benchmarks.synthetic import generate
    from walle_asp.selection import greedy, select

    started = time.perf_counter()
    instance = generate(transitions, rules, seed)
    generated = time.perf_counter() - started
    result = select(instance.problem, budget, min_precision, timeout=timeout)
    baseline = greedy(instance.problem, budget, min_precision)
    return {
        "transitions": transitions,
        "rules": rules,
        "budget": budget,
        "seed": seed,
        "min_precision": min_precision,
        "seconds": round(result.seconds, 4),
        "greedy_seconds": round(baseline.seconds, 4),
        "generate_seconds": round(generated, 4),
        "ground_seconds": round(result.ground_seconds, 4),
        "solve_seconds": round(result.solve_seconds, 4),
        "optimal": result.optimal,
        "covered": result.covered,
        "bound": result.bound,
        "greedy_covered": result.greedy_covered,
        "mispredicted": result.mispredicted,
        "coverable": result.coverable,
        "selected": len(result.selected),
        "greedy_selected": len(result.greedy_selected),
        "candidates_kept": result.kept,
        "groups": result.groups,
        "parts": result.parts,
        "method": result.method,
        "instance": instance.description,
    }


def print_one(row: dict) -> None:
    print(row["instance"])
    print(f"budget {row['budget'] if row['budget'] is not None else 'none'}, min precision {row['min_precision']}")
    print(f"mispredicted {row['mispredicted']}, coverable {row['coverable']}; {row['candidates_kept']} candidates kept, {row['groups']} groups, {row['parts']} part(s)")
    print(f"exact:  {row['covered']} covered with {row['selected']} rules, {'optimal (proven)' if row['optimal'] else 'not proven, bound ' + str(row['bound'])}, {row['seconds']:.3f} s end to end (ground {row['ground_seconds']:.3f} s, solve {row['solve_seconds']:.3f} s)")
    print(f"greedy: {row['greedy_covered']} covered with {row['greedy_selected']} rules, {row['greedy_seconds']:.3f} s")


def sweep(seeds: int, transitions: int, rules: int, budget: int, min_precision: float, timeout: float, as_json: bool) -> int:
    rows = [run_one(transitions, rules, budget, seed, min_precision, timeout) for seed in range(seeds)]
    never_worse = all(r["covered"] >= r["greedy_covered"] for r in rows)
    better = sum(r["covered"] > r["greedy_covered"] for r in rows)
    proven = sum(r["optimal"] for r in rows)
    if as_json:
        print(json.dumps({"rows": rows, "never_worse": never_worse, "strictly_better": better, "proven": proven}, indent=2))
        return 0 if never_worse else 1
    print(f"Budget {budget} on {transitions} transitions x {rules} candidates (benchmarks/synthetic.py), min precision {min_precision}\n")
    print("| seed | mispredicted | greedy | exact | gain | optimal | seconds |")
    print("|---:|---:|---:|---:|---:|:---:|---:|")
    for r in rows:
        print(f"| {r['seed']} | {r['mispredicted']} | {r['greedy_covered']} | {r['covered']} | {r['covered'] - r['greedy_covered']:+d} | {'yes' if r['optimal'] else 'no'} | {r['seconds']:.2f} |")
    gain = sum(r["covered"] - r["greedy_covered"] for r in rows) / len(rows)
    slowest = max(r["seconds"] for r in rows)
    print(f"\nexact >= greedy on {sum(r['covered'] >= r['greedy_covered'] for r in rows)}/{len(rows)} seeds, strictly greater on {better}/{len(rows)}, "
          f"proven optimal on {proven}/{len(rows)}; mean gain {gain:.1f} transitions; slowest {slowest:.2f} s")
    return 0 if never_worse else 1


def compare(transitions: int, rules: int, budget: int | None, seed: int, min_precision: float, timeout: float, as_json: bool) -> int:
    from benchmarks.synthetic import generate
    from walle_asp.selection import select

    problem = generate(transitions, rules, seed).problem
    rows = []
    for name, (decompose, args) in CONFIGURATIONS.items():
        result = select(problem, budget, min_precision, timeout=timeout, budgeted_args=args, decompose=decompose)
        rows.append({"configuration": name, "seconds": round(result.seconds, 3), "optimal": result.optimal, "covered": result.covered, "bound": result.bound, "greedy_covered": result.greedy_covered, "method": result.method})
    if as_json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{transitions} x {rules}, budget {budget if budget is not None else 'none'}, seed {seed}, time limit {timeout:g} s\n")
    print("| configuration | seconds | optimal | covered | bound | greedy |")
    print("|---|---:|:---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['configuration']} | {r['seconds']:.2f} | {'yes' if r['optimal'] else 'no'} | {r['covered']} | {r['bound']} | {r['greedy_covered']} |")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--transitions", type=int, default=None, help="transitions (default 50000; 10000 with --sweep)")
    parser.add_argument("--rules", type=int, default=None, help="candidate rules (default 1000; 300 with --sweep)")
    parser.add_argument("--budget", type=budget_arg, default=None, help="at most this many rules, or 'none' (default none; 30 with --sweep)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--min-precision", type=float, default=1.0)
    parser.add_argument("--timeout", type=float, default=10.0, help="solver time limit in seconds (default 10)")
    parser.add_argument("--sweep", action="store_true", help="one row per seed, a Markdown table")
    parser.add_argument("--seeds", type=int, default=20, help="seeds for --sweep (default 20)")
    parser.add_argument("--compare", action="store_true", help="solver configurations side by side")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args(argv)
    if args.sweep:
        return sweep(args.seeds, args.transitions or 10000, args.rules or 300, 30 if args.budget is None else args.budget, args.min_precision, args.timeout, args.json)
    transitions, rules = args.transitions or 50000, args.rules or 1000
    if args.compare:
        return compare(transitions, rules, args.budget, args.seed, args.min_precision, args.timeout, args.json)
    row = run_one(transitions, rules, args.budget, args.seed, args.min_precision, args.timeout)
    if args.json:
        print(json.dumps(row, indent=2))
    else:
        print_one(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
