"""``walle-asp demo``: the main job on an embedded default, offline (no API key, no network)."""

from __future__ import annotations

import argparse

HELP = "run the offline demo on the shipped default data"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", default="out/demo", help="folder for the demo's files (default out/demo)")


def run(args: argparse.Namespace) -> int:
    from ..consistency import check
    from ..records import read_transitions
    from ..resources import shipped_rules
    from ..rulefile import load_rules

    rules_path = shipped_rules("mars/commonsense.lp")
    transitions_path = shipped_rules("examples/task_world.jsonl")
    prior = load_rules(rules_path)
    transitions = read_transitions(transitions_path)
    report = check([prior], transitions)
    print(f"Common-sense rules ({rules_path.name}) against {len(transitions)} transitions of Mars's 'task' world:")
    print(f"  accuracy {report.accuracy:.2f}, {len(report.mispredicted)} mispredicted: {', '.join(report.mispredicted)}")
    for e in report.explanations:
        print(f"  {e.rule} is contradicted by {e.transition}: it fired on {', '.join(e.facts)}")
    return 0
