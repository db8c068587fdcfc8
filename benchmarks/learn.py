"""Benchmark: learn each world offline from five episodes, then judge the rules on fresh episodes.

For each world: ``learn_world`` (exploration + alignment, timed end to end), then ``explore`` with
another seed, then ``check`` of the learnt file and of the common-sense prior on those fresh
transitions. Printed per world: learning seconds, failure-prediction accuracy overall and on
deterministic transitions, the cover rate (of the deterministic transitions the prior mispredicts,
the share the learnt rules predict right), the rules that contradict a fresh transition, and
whether the world meets issue 5's bar: accuracy >= 0.99 and cover rate >= 0.95, both over
deterministic transitions (thresholds are, see DESIGN.md's metrics: an outcome the world draws at
random cannot be predicted from the state), and no contradicting rule.

    python benchmarks/learn.py [--worlds all|NAME,PATH,draw:START..END,...] [--changes C1;C2;...]
        [--episodes 5] [--seed 1] [--test-seed 99] [--jobs 1] [--json]

``draw:901..912`` learns worlds drawn with ``world new`` (see ``benchmarks/drawn.py``); ``--jobs``
learns that many worlds at a time (each world's figures are the same either way, its seconds not).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import drawn  # noqa: E402

from walle_asp.align import cover_rate  # noqa: E402
from walle_asp.consistency import check  # noqa: E402
from walle_asp.envs.mars.explore import explore  # noqa: E402
from walle_asp.learning import default_prior, learn_world, untested_rules  # noqa: E402

BAR_ACCURACY = 0.99
BAR_COVER = 0.95


def at_bar(row: dict) -> bool:
    """Issue 5's bar for one world: deterministic accuracy and cover rate (when the prior
    mispredicts anything) at their thresholds, and no learnt or kept rule contradicted."""
    cover = row["cover_rate"]
    return (row["accuracy_deterministic"] or 0.0) >= BAR_ACCURACY and (cover is None or cover >= BAR_COVER) and not row["contradicting"]


def measure(world: str, episodes: int, seed: int, test_seed: int, steps: int, test_steps: int) -> dict:
    prior = default_prior()
    start = time.perf_counter()
    result = learn_world(world, episodes=episodes, seed=seed, steps=steps, prior=prior)
    seconds = time.perf_counter() - start
    fresh = explore(world, episodes=3, steps=test_steps, seed=test_seed)
    learnt = check([result.ruleset], fresh, explain=False)
    common = check([prior], fresh, explain=False)
    rate, n = cover_rate(common, learnt, fresh)
    row = {
        "world": world,
        "learn_seconds": round(seconds, 2),
        "train_transitions": len(result.buffer),
        "test_transitions": len(fresh),
        "accuracy": learnt.accuracy,
        "accuracy_deterministic": learnt.accuracy_deterministic,
        "prior_accuracy_deterministic": common.accuracy_deterministic,
        "cover_rate": rate,
        "prior_mispredicted": n,
        "contradicting": [r.id for r in learnt.rules if r.contradicts],
        "rules": sum(1 for r in result.ruleset.rules if r.kind != "aux"),
        "untested": untested_rules(result),
    }
    row["at_bar"] = at_bar(row)
    return row


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    drawn.add_arguments(p)
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--test-seed", type=int, default=99)
    p.add_argument("--steps", type=int, default=1000, help="steps per learning episode (default 1000, learn's default)")
    p.add_argument("--test-steps", type=int, default=400)
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    rows = drawn.measure_all(p, a, measure, a.episodes, a.seed, a.test_seed, a.steps, a.test_steps)
    if a.json:
        print(json.dumps(rows, indent=2))
        return 0
    print("| world | learn s | train / test transitions | accuracy | deterministic | cover rate (n) | contradicting | at bar |")
    print("|---|---:|---:|---:|---:|---:|---|---|")
    for r in rows:
        cover = "n/a" if r["cover_rate"] is None else f"{r['cover_rate']:.3f}"
        print(f"| {Path(r['world']).stem} | {r['learn_seconds']:.1f} | {r['train_transitions']} / {r['test_transitions']} | {r['accuracy']:.4f} | {r['accuracy_deterministic']:.4f} | {cover} ({r['prior_mispredicted']}) | {', '.join(r['contradicting']) or '-'} | {'yes' if r['at_bar'] else 'no'} |")
    print(f"\nat the bar: {sum(r['at_bar'] for r in rows)} of {len(rows)} worlds (deterministic accuracy >= {BAR_ACCURACY}, cover rate >= {BAR_COVER}, no contradicting rule)")
    contradicted = [(c, c in r["untested"]) for r in rows for c in r["contradicting"]]
    if contradicted:
        print(f"contradicted rules that learn reported untested: {sum(u for _, u in contradicted)} of {len(contradicted)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
