"""``walle-asp world list|show|rules|new``: Mars worlds (presets, files, ground truth, new worlds)."""

from __future__ import annotations

import argparse
import json

HELP = "Mars worlds: list the presets, show a resolved world, write its ground truth, generate a new one"


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="world_command", metavar="SUBCOMMAND", required=True)
    sub.add_parser("list", help="the preset names and the Mars worlds they copy")
    show = sub.add_parser("show", help="print a world with every section resolved (YAML, or --json)")
    show.add_argument("world", metavar="NAME|PATH")
    show.add_argument("--json", action="store_true")
    rules = sub.add_parser("rules", help="write the world's ground-truth rule file (the evaluation oracle)")
    rules.add_argument("world", metavar="NAME|PATH")
    rules.add_argument("--out", required=True, metavar="W.lp")
    new = sub.add_parser("new", help="generate a new world that keeps every achievement reachable")
    new.add_argument("--seed", type=int, required=True)
    new.add_argument("--change", default="terrain,survival,task", help="comma-separated: terrain, survival, task (default all three)")
    new.add_argument("--out", required=True, metavar="W.yaml")
    new.add_argument("--json", action="store_true", help="print the check report as JSON")


def run(args: argparse.Namespace) -> int:
    from ..envs.mars.world import PRESETS, load_world

    if args.world_command == "list":
        for name, folder in PRESETS.items():
            print(f"{name:24} Mars final_world/{folder}")
        return 0
    if args.world_command == "show":
        world = load_world(args.world)
        if args.json:
            print(json.dumps({"name": world.name, "omitted": list(world.omitted), **world.to_data()}, indent=2))
        else:
            print(f"# {world.name}" + (f" (defaults for: {', '.join(world.omitted)})" if world.omitted else ""))
            print(world.to_yaml(), end="")
        return 0
    if args.world_command == "rules":
        from ..envs.mars.truth import write_truth

        world = load_world(args.world)
        ruleset = write_truth(world, args.out)
        n = sum(1 for r in ruleset.rules if r.kind != "aux")
        print(f"{n} rules of {world.name} -> {args.out}")
        return 0
    from ..envs.mars.generate import write_new_world

    report = write_new_world(args.seed, args.change, args.out)
    if args.json:
        print(json.dumps(report.model_dump(mode="json"), indent=2))
    else:
        print(f"world {report.name} (seed {args.seed}, changes {', '.join(report.changes)}) -> {args.out}: "
              f"solvable after {report.attempts} draw(s)")
    return 0
