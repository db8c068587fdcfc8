"""Benchmark: how long the explorer stays alive, per world.

An exploration is only as informative as the steps it gets to use: an episode cut short by death
records nothing more (in the learning battery's worlds the five training episodes of 1000 steps
used about 60% of their steps in session 31, and task worlds ended near step 370). For each world:
the explorer's episodes, the primitive steps each reached, those that ended with health at 0, and in those, each vital
(food, drink, energy) that fell to 0 and the skill it fell in (``walk``: between two records,
while the explorer walked unrecorded; ``hurt``: a death with every vital above 0). And the cover
taken for each night's shelter and each sleep: sealed, or why it stayed open (``Skills.covers``):
in a cover left open zombies come, and a sleeper is hit for 7.

    python benchmarks/explore_survival.py [--worlds all|NAME,PATH,draw:START..END,...] [--changes C1;C2;...]
        [--seed 1] [--episodes 5] [--steps 1000] [--jobs 2] [--json]

Deterministic for the same arguments, as ``explore`` is.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from pathlib import Path
from typing import Sequence

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
sys.path.insert(0, str(Path(__file__).resolve().parent))

import drawn  # noqa: E402

from walle_asp.envs.mars.explore import Explorer  # noqa: E402
from walle_asp.envs.mars.world import load_world  # noqa: E402
from walle_asp.records import Transition  # noqa: E402

VITALS = ("food", "drink", "energy")


def _level(facts: Sequence[str] | None, vital: str) -> int | None:
    """The vital's level in ``facts`` (absent: 0); None when there are no facts."""
    if facts is None:
        return None
    prefix = f"has({vital},"
    return next((int(f[len(prefix):-1]) for f in facts if f.startswith(prefix)), 0)


def ran_out(records: Sequence[Transition]) -> dict[str, str]:
    """Per vital that fell to 0 in an episode's records: the kind of skill it fell in (the
    action's name), or ``walk`` when it fell between two records."""
    out: dict[str, str] = {}
    previous_after: Sequence[str] | None = None
    for t in records:
        for vital in VITALS:
            if vital in out:
                continue
            if previous_after is not None and _level(previous_after, vital) > 0 and _level(t.before, vital) == 0:
                out[vital] = "walk"
            elif _level(t.before, vital) > 0 and _level(t.after, vital) == 0:
                out[vital] = t.action.split("(", 1)[0]
        previous_after = t.after if t.after is not None else previous_after
    return out


def measure(world: str, seed: int, episodes: int, steps: int) -> dict:
    explorer = Explorer(load_world(world), seed=seed, steps=steps)
    causes = Counter()
    for records in explorer.episodes(episodes):
        if explorer.episode_ends[-1][1]:
            fell = ran_out(records)
            causes.update(f"{vital}:{skill}" for vital, skill in fell.items())
            if not fell:
                causes["hurt"] += 1
    covers = Counter(f"{skill}:{how}" for skill, how in explorer.skills.covers)
    reached = [n for n, _ in explorer.episode_ends]
    died = sum(dead for _, dead in explorer.episode_ends)
    return {
        "world": world,
        "episodes": episodes,
        "steps": steps,
        "reached": reached,
        "share_of_steps": round(sum(reached) / (episodes * steps), 4),
        "died": died,
        "ran_out": dict(sorted(causes.items())),
        "covers": dict(sorted(covers.items())),
    }


def _sealed(covers: dict[str, int], skill: str) -> str:
    taken = sum(n for k, n in covers.items() if k.startswith(f"{skill}:"))
    return f"{covers.get(f'{skill}:sealed', 0)}/{taken}"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    drawn.add_arguments(p)
    p.add_argument("--seed", type=int, default=1, help="explore seed (default 1, as learn's battery)")
    p.add_argument("--episodes", type=int, default=5)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    rows = drawn.measure_all(p, a, measure, a.seed, a.episodes, a.steps)
    if a.json:
        print(json.dumps(rows, indent=2))
        return 0
    print("| world | steps reached | share | died | in the episodes that died: vital fallen to 0, in what skill | sealed: shelters, sleeps |")
    print("|---|---|---:|---:|---|---|")
    for r in rows:
        causes = ", ".join(f"{k} {n}" for k, n in sorted(r["ran_out"].items(), key=lambda kv: (-kv[1], kv[0]))) or "-"
        print(f"| {Path(r['world']).stem} | {' '.join(map(str, r['reached']))} | {r['share_of_steps']:.2f} | {r['died']} of {r['episodes']} | {causes} "
              f"| {_sealed(r['covers'], 'shelter')}, {_sealed(r['covers'], 'sleep')} |")
    total, covers = Counter(), Counter()
    for r in rows:
        total.update(r["ran_out"])
        covers.update(r["covers"])
    episodes = sum(r["episodes"] for r in rows)
    share = sum(sum(r["reached"]) for r in rows) / max(1, sum(r["episodes"] * r["steps"] for r in rows))
    print(f"\n{len(rows)} worlds, {episodes} episodes: {share:.2f} of the steps used, {sum(r['died'] for r in rows)} episodes died; "
          f"fallen to 0 in them: {', '.join(f'{k} {n}' for k, n in total.most_common()) or 'nothing'}")
    print(f"covers sealed: shelters {_sealed(covers, 'shelter')}, sleeps {_sealed(covers, 'sleep')}; left open: "
          f"{', '.join(f'{k} {n}' for k, n in covers.most_common() if not k.endswith(':sealed')) or 'none'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
