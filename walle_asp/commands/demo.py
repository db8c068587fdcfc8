"""``walle-asp demo``: the main job on an embedded default, offline (no API key, no network).

1. learn the rules of Mars's ``task`` world (a table costs diamonds, a tree needs an iron pickaxe,
   grass gives wood...) from five episodes of exploration, with the symbolic inducer;
2. show what was learnt and which common-sense rules the world refuted;
3. verify a plan with the common-sense rules and with the learnt ones, and a repaired plan;
4. play an episode with the common-sense agent and with the WALL-E agent that starts from the
   learnt rules.
"""

from __future__ import annotations

import argparse
from pathlib import Path

HELP = "run the offline demo: learn a Mars world's rules, show them, verify a plan, play"

PLAN = ["collect(grass)", "collect(grass)", "place(table)", "make(wood_pickaxe)"]
REPAIRED = ["collect(stone)", "collect(stone)", "collect(grass)", "place(table)", "make(wood_pickaxe)"]
START = ["facing(grass)", "has(drink,9)", "has(energy,9)", "has(food,9)", "has(health,9)", "near(grass)", "near(stone)", "on(grass)"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--world", default="task", help="Mars preset or world.yaml (default task)")
    p.add_argument("--episodes", type=int, default=5, help="episodes to learn from (default 5)")
    p.add_argument("--steps", type=int, default=600, help="primitive steps per episode (default 600)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", default="out/demo", help="folder for the demo's files (default out/demo)")
    p.add_argument("--no-play", action="store_true", help="skip the episodes played at the end")


def _show_plan(title: str, report, plan: list[str]) -> None:
    if report.ok:
        print(f"  {title}: all {len(plan)} steps predicted to succeed")
        return
    step = report.failed_step
    print(f"  {title}: step {step} ({plan[step - 1]}) predicted to fail by {', '.join(report.rules)}")
    for line in report.why_lines():
        print(f"      {line}")


def run(args: argparse.Namespace) -> int:
    from ..kg import build
    from ..learning import default_prior, learn_world, write_outputs
    from ..worldmodel import WorldModel

    out = Path(args.out)
    prior = default_prior()
    print(f"1. Learning the rules of Mars world {args.world!r} from {args.episodes} episodes of exploration (offline, symbolic inducer)")
    result = learn_world(args.world, episodes=args.episodes, seed=args.seed, steps=args.steps, prior=prior)
    paths = write_outputs(result, out / f"{Path(args.world).stem}.lp")
    for i in result.iterations:
        cover = "  n/a" if i.cover_rate_new is None else f"{i.cover_rate_new:5.2f}"
        print(f"   episode {i.iteration}: {i.new_transitions:3} transitions, cover rate before learning {cover}, {i.selected} rule(s) selected ({'proven optimal' if i.optimal else 'best found'}), {i.seconds:.1f} s")
    learnt = result.ruleset
    kept = set(learnt.ids())
    print(f"\n2. What the world taught ({paths['rules']}):")
    for r in learnt.rules:
        if r.kind == "fail" and not r.id.startswith("r_cs_"):
            print(f"   + {r.gloss}    [{r.id}, support {r.provenance.support}]")
    for r in learnt.rules:
        if r.kind == "effect" and not r.id.startswith("r_cs_") and r.id.startswith("r_collect"):
            print(f"   + {r.gloss}")
    refuted = [r for r in prior.rules if r.kind == "fail" and r.id not in kept]
    for r in refuted:
        print(f"   - refuted: {r.gloss}")
    print(f"   knowledge graph: {paths['kg']}, {paths['graphml']}")

    print("\n3. Verifying a plan from a fresh start:", ", ".join(PLAN))
    common = WorldModel([prior], kg=build(prior))
    aligned = WorldModel([learnt], kg=build(learnt, result.buffer))
    _show_plan("common sense", common.verify(START, PLAN), PLAN)
    _show_plan("learnt rules", aligned.verify(START, PLAN), PLAN)
    print("   repaired plan:", ", ".join(REPAIRED))
    _show_plan("learnt rules", aligned.verify(START, REPAIRED), REPAIRED)

    if args.no_play:
        return 0
    from ..agents.runner import AgentRun, AgentSpec

    print("\n4. Playing one episode of 1000 steps in the same world:")
    for label, spec, rules in (("common sense", AgentSpec(kind="prior"), None), ("WALL-E with the learnt rules", AgentSpec(kind="walle"), learnt)):
        episode = AgentRun(spec, args.world, steps=1000, seed=args.seed + 1, prior=prior, rules=rules).episode(0)
        print(f"   {label:28} reward {episode.reward:5.1f}, {len(episode.achievements)} achievements, {episode.steps} steps, {episode.predicted_failures} predicted failures avoided")
    return 0
