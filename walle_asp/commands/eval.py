"""``walle-asp eval --worlds all|NAME,PATH,... --agents prior,walle,oracle --episodes E --steps S
--seed K --out DIR [--jobs N] [--ablations paper] [--llm MODEL [--llm-api-base URL]] [--json]``."""

from __future__ import annotations

import argparse
import json
import sys
import time

from ..eval.agents import SYNTAX

HELP = "play Mars worlds with agents (and ablations); write results.json, results.md and reward plots"
DESCRIPTION = """\
Run every agent in every world over the same seeded episodes (a learning agent carries what it
learnt from one episode to the next) and write DIR/results.json, DIR/results.md, DIR/rewards.png
and DIR/learning_curve.png. Progress goes to stderr; the table (or --json) to stdout.

""" + SYNTAX


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return value


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    p.add_argument("--worlds", default="all", metavar="all|NAME,PATH,...", help="'all' (the 8 presets) or comma-separated presets and world.yaml paths")
    p.add_argument("--agents", default="prior,walle,oracle", metavar="AGENT,...", help="comma-separated agent strings (see above; default prior,walle,oracle)")
    p.add_argument("--ablations", choices=("paper",), help="add the paper's ablations of walle (see above)")
    p.add_argument("--episodes", type=_positive, default=5, help="episodes per world and agent (default 5)")
    p.add_argument("--steps", type=_positive, default=1000, help="primitive steps per episode (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the maps and the agents (default 0)")
    p.add_argument("--out", required=True, metavar="DIR", help="where to write the results")
    p.add_argument("--jobs", type=_positive, default=1, metavar="N", help="(world, agent) runs in N processes at once (default 1)")
    p.add_argument("--llm", metavar="MODEL", help="litellm model string for the llm and llm_walle agents, e.g. openai/gpt-4o-mini")
    p.add_argument("--llm-api-base", metavar="URL", help="endpoint of an OpenAI-compatible server, e.g. http://127.0.0.1:8080/v1")
    p.add_argument("--llm-cache", choices=("readwrite", "replay", "off"), default="readwrite", help="the LLM response cache (default readwrite)")
    p.add_argument("--json", action="store_true", help="print the results rows as JSON")


def _llm_config(args: argparse.Namespace):
    from pydantic import ValidationError

    from ..errors import LLMConfigError
    from ..llm import LLMClient, LLMConfig

    if not args.llm:
        if args.llm_api_base:
            raise LLMConfigError("--llm-api-base needs --llm MODEL")
        return None
    try:
        config = LLMConfig(model=args.llm, api_base=args.llm_api_base, cache_mode=args.llm_cache)
    except ValidationError as exc:
        raise LLMConfigError(f"--llm {args.llm!r}: {exc.errors()[0]['msg']}") from None
    LLMClient(config).preflight()
    return config


def _progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    from ..errors import BadInputError
    from ..eval import evaluate, write_results
    from ..eval.agents import agent_strings, needs_llm, parse_agent
    from ..eval.run import resolve_worlds

    labels = agent_strings(args.agents, args.ablations)
    llm = _llm_config(args) if needs_llm(labels) or args.llm else None
    agents = [parse_agent(label, llm=llm) for label in labels]
    worlds = resolve_worlds(args.worlds)
    if not worlds:
        raise BadInputError("--worlds names no world")
    total = len(worlds) * len(agents)
    finished = 0
    started = time.perf_counter()

    def on_episode(job, result) -> None:
        _progress(f"  {job.world.label} {job.agent.label} episode {result.episode + 1}/{job.episodes}: reward {result.reward:.2f}, "
                  f"{len(result.achievements)} achievements, {result.seconds:.1f} s")

    def on_job(job, results) -> None:
        nonlocal finished
        finished += 1
        mean = sum(r.reward for r in results) / len(results)
        _progress(f"[{finished}/{total}] {job.world.label} {job.agent.label}: mean reward {mean:.2f} over {len(results)} episode(s) "
                  f"({time.perf_counter() - started:.0f} s so far)")

    _progress(f"eval: {len(worlds)} world(s) x {len(agents)} agent(s), {args.episodes} episode(s) of {args.steps} steps, {args.jobs} job(s) at once")
    result = evaluate(worlds, agents, episodes=args.episodes, steps=args.steps, seed=args.seed, workers=args.jobs, on_episode=on_episode, on_job=on_job)
    paths = write_results(args.out, result.rows, result.episodes, result.config)
    if args.json:
        print(json.dumps({"results": result.rows, "files": {k: str(v) for k, v in paths.items()}}, indent=2))
        return 0
    from ..eval.report import markdown

    print(markdown(result.rows, result.config), end="")
    print("\n" + "\n".join(f"wrote {p}" for p in paths.values()))
    return 0
