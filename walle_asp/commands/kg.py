"""``walle-asp kg show``: the knowledge graph of a rule set, as a picture, GraphML or ASP facts."""

from __future__ import annotations

import argparse

HELP = "show the knowledge graph (requires / consumes / produces / needs-nearby / collected-from)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="kg_command", metavar="show", required=True)
    show = sub.add_parser("show", help="draw the knowledge graph of learnt rules")
    src = show.add_mutually_exclusive_group(required=True)
    src.add_argument("--world", help="learn this world offline first (5 episodes), then draw")
    src.add_argument("--rules", nargs="+", metavar="RULES.lp", help="rule files to read the graph from")
    show.add_argument("--transitions", nargs="*", default=[], metavar="T.jsonl", help="with --rules: for provenance")
    show.add_argument("--seed", type=int, default=0)
    show.add_argument("--episodes", type=int, default=5)
    show.add_argument("--out", required=True, help="PNG picture (a .graphml or .lp path writes that format)")


def run(args: argparse.Namespace) -> int:
    from ..kg import build
    from ..records import atomic_write_text, read_transitions
    from ..rulefile import load_rule_files

    if args.world:
        from ..learning import learn_world

        result = learn_world(args.world, episodes=args.episodes, seed=args.seed)
        rulesets, transitions, title = [result.ruleset], result.buffer, f"knowledge graph learnt in Mars world {args.world!r}"
    else:
        rulesets = load_rule_files(args.rules)
        transitions = read_transitions(args.transitions) if args.transitions else []
        title = "knowledge graph of " + ", ".join(args.rules)
    kg = build(rulesets, transitions)
    out = str(args.out)
    if out.endswith(".graphml"):
        kg.write_graphml(out)
    elif out.endswith(".lp"):
        atomic_write_text(out, kg.to_facts())
    else:
        kg.draw(out, title)
    print(f"wrote {out}: {kg.graph.number_of_nodes()} nodes, {kg.graph.number_of_edges()} edges")
    for u, v, d in kg.edges():
        amount = f" {d['amount']}" if d["amount"] is not None else ""
        chance = f" (p {d['probability']:.2f})" if d["probability"] is not None else ""
        print(f"  {u} -{d['kind']}{amount}{chance}-> {v}  [{', '.join(d['rules'])}]")
    return 0
