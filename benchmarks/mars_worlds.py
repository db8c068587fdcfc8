"""Benchmark: issue 3's bar on Mars worlds, the presets and worlds drawn for the run.

For each world: ``explore`` (three episodes of 400 steps by default), then ``check`` of the
world's ground truth (``world rules``) on those transitions. Printed per world: records, accuracy
overall and on deterministic transitions, the stochastic records mispredicted, which of collect,
place and make were recorded both succeeding and failing, whether a second exploration with the
same arguments gave the same bytes (``--twice``), and whether the world meets the bar: accuracy >=
0.97 overall and 1.0 on deterministic actions, and collect, place and make each seen both ways.

    python benchmarks/mars_worlds.py [--worlds all|NAME,PATH,draw:START..END,...] [--changes C1;C2;...]
        [--seed 3] [--episodes 3] [--steps 400] [--jobs 2] [--twice] [--json]

``draw:2001..2028`` draws worlds with ``world new`` (see ``benchmarks/drawn.py``), so the same
command measures worlds no change was tuned on.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import drawn  # noqa: E402

from walle_asp.consistency import check  # noqa: E402
from walle_asp.envs.mars.explore import explore  # noqa: E402
from walle_asp.envs.mars.truth import ground_truth  # noqa: E402
from walle_asp.envs.mars.world import load_world  # noqa: E402

BAR_ACCURACY = 0.97
KINDS = ("collect", "place", "make")


def _digest(transitions) -> str:
    return hashlib.sha256("".join(t.to_json() + "\n" for t in transitions).encode()).hexdigest()


def measure(world: str, seed: int, episodes: int, steps: int, twice: bool) -> dict:
    loaded = load_world(world)
    transitions = explore(loaded, episodes=episodes, steps=steps, seed=seed)
    report = check([ground_truth(loaded)], transitions, explain=False)
    outcomes = {k: set() for k in KINDS}
    for t in transitions:
        kind = t.action.split("(", 1)[0]
        if kind in outcomes:
            outcomes[kind].add(t.success)
    row = {
        "world": world,
        "records": len(transitions),
        "stochastic": sum(t.stochastic for t in transitions),
        "accuracy": report.accuracy,
        "accuracy_deterministic": report.accuracy_deterministic,
        "mispredicted": report.false_positive + report.false_negative,
        "both_ways": [k for k in KINDS if len(outcomes[k]) == 2],
        "digest": _digest(transitions),
    }
    if twice:
        row["same_bytes"] = _digest(explore(loaded, episodes=episodes, steps=steps, seed=seed)) == row["digest"]
    row["at_bar"] = ((row["accuracy"] or 0.0) >= BAR_ACCURACY and row["accuracy_deterministic"] == 1.0
                     and len(row["both_ways"]) == len(KINDS) and row.get("same_bytes", True))
    return row


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    drawn.add_arguments(p)
    p.add_argument("--seed", type=int, default=3, help="explore seed (default 3)")
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--twice", action="store_true", help="explore each world twice and compare the bytes")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    rows = drawn.measure_all(p, a, measure, a.seed, a.episodes, a.steps, a.twice)
    if a.json:
        print(json.dumps(rows, indent=2))
        return 0
    print("| world | records (stochastic) | accuracy | deterministic | mispredicted | both ways | at bar |")
    print("|---|---:|---:|---:|---:|---|---|")
    for r in rows:
        same = "" if "same_bytes" not in r else ("" if r["same_bytes"] else " (bytes differ)")
        print(f"| {Path(r['world']).stem} | {r['records']} ({r['stochastic']}) | {r['accuracy']:.4f} | {r['accuracy_deterministic']:.4f} | "
              f"{r['mispredicted']} | {', '.join(r['both_ways']) or '-'} | {'yes' if r['at_bar'] else 'no'}{same} |")
    print(f"\nat the bar: {sum(r['at_bar'] for r in rows)} of {len(rows)} worlds (accuracy >= {BAR_ACCURACY}, deterministic 1.0, "
          f"collect, place and make both ways); records {sum(r['records'] for r in rows)}, mispredicted {sum(r['mispredicted'] for r in rows)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
