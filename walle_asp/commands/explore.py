"""``walle-asp explore --world NAME|PATH --episodes N --steps S --seed K --out T.jsonl``."""

from __future__ import annotations

import argparse
import json
from collections import Counter

HELP = "record informative transitions in a Mars world (JSONL); the same arguments give the same bytes"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--world", required=True, metavar="NAME|PATH", help="a preset (default, terrain, survival, task, ...) or a world.yaml")
    p.add_argument("--episodes", type=int, default=3, help="episodes to run (default 3)")
    p.add_argument("--steps", type=int, default=400, help="primitive steps per episode (default 400)")
    p.add_argument("--seed", type=int, default=0, help="seed of the maps and of the policy (default 0)")
    p.add_argument("--out", required=True, metavar="T.jsonl", help="where to write the transitions")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")


def _summary(transitions, reached: list[int], died: int) -> dict:
    kinds = Counter()
    for t in transitions:
        kinds[(t.action.split("(", 1)[0], "ok" if t.success else "fail")] += 1
    by_kind: dict[str, dict[str, int]] = {}
    for (kind, outcome), n in sorted(kinds.items()):
        by_kind.setdefault(kind, {"ok": 0, "fail": 0})[outcome] = n
    return {
        "transitions": len(transitions),
        "stochastic": sum(t.stochastic for t in transitions),
        "episodes": len(reached),
        "steps_reached": reached,
        "died": died,
        "actions": by_kind,
    }


def run(args: argparse.Namespace) -> int:
    from ..errors import BadInputError
    from ..envs.mars.explore import Explorer
    from ..envs.mars.world import load_world
    from ..records import write_transitions

    if args.episodes < 1 or args.steps < 1:
        raise BadInputError("--episodes and --steps must be at least 1")
    world = load_world(args.world)
    explorer = Explorer(world, seed=args.seed, steps=args.steps)
    transitions = explorer.run(args.episodes)
    reached = [steps for steps, _ in explorer.episode_ends]
    died = sum(dead for _, dead in explorer.episode_ends)
    write_transitions(args.out, transitions)
    summary = {"world": world.name, "out": args.out, **_summary(transitions, reached, died)}
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    print(f"{summary['transitions']} transitions ({summary['stochastic']} stochastic) in {summary['episodes']} episode(s) of {world.name} -> {args.out}")
    print(f"  steps reached {' '.join(map(str, reached))} of {args.steps}; {died} episode(s) ended in death")
    for kind, counts in summary["actions"].items():
        print(f"  {kind:8} ok {counts['ok']:4}  fail {counts['fail']:4}")
    return 0
