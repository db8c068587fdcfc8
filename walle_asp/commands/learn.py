"""``walle-asp learn``: align a rule set with a world (offline by default, or with any LLM)."""

from __future__ import annotations

import argparse
import json

HELP = "learn a world's rules: explore it (or read transitions) and align the common-sense prior"


def add_arguments(p: argparse.ArgumentParser) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--world", help="a Mars preset name or a world.yaml path")
    src.add_argument("--transitions", nargs="+", metavar="T.jsonl", help="learn from recorded transitions instead")
    p.add_argument("--episodes", type=int, default=5, help="episodes to explore, one iteration each (default 5)")
    p.add_argument("--steps", type=int, default=1000, help="primitive steps per episode (default 1000, as in Mars)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--iterations", type=int, default=None, help="stop after this many iterations")
    p.add_argument("--patience", type=int, default=None, help="stop when the cover rate has not risen for this many iterations")
    p.add_argument("--budget", type=int, default=None, help="at most this many new failure rules (default: no limit)")
    p.add_argument("--min-precision", type=float, default=1.0)
    p.add_argument("--prior", default=None, help="prior rule file (default: the shipped rules/mars/commonsense.lp)")
    p.add_argument("--modes", default=None, help="mode bias YAML for the symbolic inducer")
    p.add_argument("--llm", default=None, help="also propose rules with this litellm model (e.g. openai/gpt-4o-mini)")
    p.add_argument("--llm-api-base", default=None, help="OpenAI-compatible endpoint for --llm")
    p.add_argument("--llm-cache", default="readwrite", choices=["readwrite", "replay", "off"])
    p.add_argument("--llm-prior", action="store_true", help="with --llm: the prior is the model asked whether each action succeeds (from the text observation), and learning starts from no rules")
    p.add_argument("--out", required=True, metavar="RULES.lp", help="the learnt rule file; .kg.lp, .graphml and .report.json beside it")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--no-progress", action="store_true")


def _llm(args):
    """The proposers and the prior predictor the LLM options ask for (the client's preflight runs
    here, before any work: a missing key or an unreachable endpoint stops the run at once)."""
    if not args.llm:
        if args.llm_prior:
            from ..errors import BadInputError

            raise BadInputError("--llm-prior needs --llm MODEL")
        return (), None
    from ..llm.config import LLMConfig
    from ..llm.learner_bridge import llm_proposer

    config = LLMConfig(model=args.llm, api_base=args.llm_api_base, cache_mode=args.llm_cache)
    proposer = llm_proposer(config)
    predictor = None
    if args.llm_prior:
        from ..llm.prior import predict_outcomes

        def predictor(batch):
            return {p.transition: p.success for p in predict_outcomes(batch, config, client=proposer.client)}

    return (("llm", proposer),), predictor


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..align import AlignConfig
    from ..induce.literals import ModeBias
    from ..learning import learn_transitions, learn_world, untested_rules, write_outputs
    from ..rulefile import load_rules

    from ..records import RuleFileHeader, RuleSet

    proposers, predictor = _llm(args)
    prior = load_rules(args.prior) if args.prior else None
    if predictor is not None:
        prior = RuleSet(header=RuleFileHeader(title="no rules: the prior is an LLM"))
    config = AlignConfig(
        budget=args.budget,
        min_precision=args.min_precision,
        bias=ModeBias.from_file(args.modes) if args.modes else ModeBias(),
        patience=args.patience,
        proposers=proposers,
        prior_predictor=predictor,
    )
    episodes = args.episodes if args.iterations is None else min(args.episodes, args.iterations)
    console = Console(stderr=True)
    progress = Progress(TextColumn("[bold]learn[/]"), BarColumn(), TextColumn("{task.completed}/{task.total} {task.description}"), TimeElapsedColumn(), console=console, disable=args.no_progress or args.json)
    with progress:
        task = progress.add_task("iterations", total=episodes if args.world else len(args.transitions))

        def on_iteration(entry) -> None:
            cover = "n/a" if entry.cover_rate_new is None else f"{entry.cover_rate_new:.2f}"
            progress.update(task, advance=1, description=f"cover {cover}, {entry.rules_kept} rules")

        if args.world:
            result = learn_world(args.world, episodes=episodes, seed=args.seed, steps=args.steps, prior=prior, config=config, on_iteration=on_iteration)
        else:
            result = learn_transitions(args.transitions, prior=prior, config=config, on_iteration=on_iteration)
    untested = untested_rules(result)
    paths = write_outputs(result, args.out, untested=untested)
    final = result.iterations[-1] if result.iterations else None
    if args.json:
        print(json.dumps({"rules": str(paths["rules"]), "kg": str(paths["kg"]), "report": str(paths["report"]), "iterations": [i.model_dump() for i in result.iterations], "untested": untested}, indent=2))
        return 0
    print(f"wrote {paths['rules']} ({sum(1 for r in result.ruleset.rules if r.kind != 'aux')} rules), {paths['kg']}, {paths['graphml']}, {paths['report']}")
    print("iter  new  cover(new)  accuracy(new)  rules  selected  seconds")
    for i in result.iterations:
        cover = "   n/a" if i.cover_rate_new is None else f"{i.cover_rate_new:6.3f}"
        acc = "   n/a" if i.accuracy_new is None else f"{i.accuracy_new:6.3f}"
        print(f"{i.iteration:4} {i.new_transitions:4}  {cover}      {acc}        {i.rules_kept:5}  {i.selected:8}  {i.seconds:7.2f}")
    if final is not None:
        learned = [r for r in result.ruleset.rules if r.kind == "fail" and not r.id.startswith("r_cs_")]
        if learned:
            print("learned failure rules:")
            for r in learned:
                print(f"  {r.id}: {r.gloss}")
    if untested:
        print(f"untested: {len(untested)} rule(s) fire on no transition learnt from (kept on the prior's word): {', '.join(untested)}")
    return 0
