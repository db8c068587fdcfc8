"""Learning runs: gather episodes from an environment (or read transition files) and align.

The library side of ``walle-asp learn``: :func:`learn_world` explores a Mars world episode by
episode, one alignment iteration per episode, and :func:`learn_transitions` aligns on recorded
files. Both return an :class:`~walle_asp.align.AlignmentResult`; :func:`write_outputs` writes the
rule file (which alone predicts outcomes: surviving prior rules plus learned ones), the knowledge
graph (ASP facts and GraphML) and a JSON report with the per-iteration curve.
"""

from __future__ import annotations

import datetime as _dt
import json
from collections.abc import Callable, Sequence
from pathlib import Path

from .align import AlignConfig, AlignmentResult, IterationLog, align
from .errors import RecordError
from .kg import build
from .records import RuleFileHeader, RuleSet, Transition, atomic_write_text, read_transitions, write_transitions
from .resources import shipped_rules
from .rulefile import load_rules, write_ruleset


def default_prior() -> RuleSet:
    return load_rules(shipped_rules("mars/commonsense.lp"))


def _header(world: str | None, sources: Sequence[str], learner: str) -> RuleFileHeader:
    return RuleFileHeader(
        title="rules learnt by walle-asp (world alignment)",
        env="mars",
        world=world,
        learner=learner,
        source=tuple(sources),
        date=_dt.date.today().isoformat(),
    )


def learn_world(
    world: str,
    *,
    episodes: int = 5,
    seed: int = 0,
    steps: int = 400,
    prior: RuleSet | None = None,
    config: AlignConfig | None = None,
    on_episode: Callable[[int, list[Transition]], None] | None = None,
    on_iteration: Callable[[IterationLog], None] | None = None,
    learner: str = "walle-asp symbolic",
) -> AlignmentResult:
    """Explore ``world`` for ``episodes`` episodes, one alignment iteration each."""
    from .envs.mars.explore import Explorer
    from .envs.mars.world import load_world

    loaded = load_world(world)
    explorer = Explorer(loaded, seed=seed, steps=steps)

    def batches():
        for episode, batch in enumerate(explorer.episodes(episodes)):  # as explore runs them
            if on_episode:
                on_episode(episode, batch)
            yield batch

    name = Path(world).stem if str(world).endswith((".yaml", ".yml")) else world
    header = _header(name, [f"explore --world {world} --episodes {episodes} --steps {steps} --seed {seed}"], learner)
    return align(batches(), prior or default_prior(), config, header, on_iteration)


def learn_transitions(paths: Sequence[str], *, prior: RuleSet | None = None, config: AlignConfig | None = None, on_iteration=None, learner: str = "walle-asp symbolic", world: str | None = None) -> AlignmentResult:
    """Align on recorded transitions: one iteration per episode when records name episodes, else per file."""
    batches: list[list[Transition]] = []
    first_in: dict[str, str] = {}
    for p in paths:
        ts = read_transitions(p)
        for t in ts:
            if first_in.setdefault(t.id, str(p)) != str(p):
                raise RecordError(f"{p}: transition id {t.id!r} also appears in {first_in[t.id]}")
        episodes = sorted({t.episode for t in ts if t.episode is not None})
        if episodes and all(t.episode is not None for t in ts):
            batches.extend([t for t in ts if t.episode == e] for e in episodes)
        else:
            batches.append(ts)
    header = _header(world, [str(p) for p in paths], learner)
    return align(batches, prior or default_prior(), config, header, on_iteration)


def outputs_for(rules_path: str | Path) -> dict[str, Path]:
    base = Path(rules_path)
    stem = base.with_suffix("")
    return {"rules": base, "kg": Path(f"{stem}.kg.lp"), "graphml": Path(f"{stem}.graphml"), "report": Path(f"{stem}.report.json"), "transitions": Path(f"{stem}.transitions.jsonl")}


def untested_rules(result: AlignmentResult) -> list[str]:
    """The failure and effect rules of the learnt file that fire on no transition it was learnt
    from: kept on the prior's word alone ("only water can be drunk" where no episode drank anything
    else), they are the ones fresh episodes may still contradict."""
    from .consistency import check

    report = check([result.ruleset], result.buffer, explain=False)
    return sorted(r.id for r in report.rules if r.kind in ("fail", "effect") and r.fires == 0)


def write_outputs(result: AlignmentResult, rules_path: str | Path, *, extra_report: dict | None = None, save_transitions: bool = True, untested: Sequence[str] | None = None) -> dict[str, Path]:
    """Write the rule file, the knowledge graph (facts and GraphML), the transitions and the JSON
    report (per-iteration curve; ``untested``: see :func:`untested_rules`, computed unless given)."""
    paths = outputs_for(rules_path)
    write_ruleset(paths["rules"], result.ruleset)
    kg = build(result.ruleset, result.buffer)
    atomic_write_text(paths["kg"], kg.to_facts(result.ruleset.header.model_copy(update={"title": "knowledge graph learnt by walle-asp"})))
    kg.write_graphml(paths["graphml"])
    if save_transitions:
        write_transitions(paths["transitions"], result.buffer)
    report = {
        "rules": str(paths["rules"]),
        "iterations": [i.model_dump() for i in result.iterations],
        "final": result.iterations[-1].model_dump() if result.iterations else None,
        "rules_kept": sum(1 for r in result.ruleset.rules if r.kind != "aux"),
        "transitions": len(result.buffer),
        "untested": list(untested) if untested is not None else untested_rules(result),
        **(extra_report or {}),
    }
    atomic_write_text(paths["report"], json.dumps(report, indent=2) + "\n")
    return paths
