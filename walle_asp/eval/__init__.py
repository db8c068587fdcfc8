"""Evaluating agents on Mars worlds: every (world, agent) pair over the same seeded episodes.

    worlds = resolve_worlds("all")                          # the 8 presets (or names and paths)
    agents = parse_agents("prior,walle,oracle", ablations="paper")
    result = evaluate(worlds, agents, episodes=5, steps=1000, seed=0, workers=2)
    write_results("out/", result.rows, result.episodes, result.config)

Modules: :mod:`.agents` (agent strings and ablation sets), :mod:`.run` (jobs, in a process pool),
:mod:`.summary` (rows: reward, score, achievements, ratio to the oracle), :mod:`.report`
(results.json, results.md), :mod:`.plots` (the PNGs).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ..agents.runner import AgentSpec, EpisodeResult
from ..errors import BadInputError
from .agents import AgentStringError, agent_strings, parse_agent, parse_agents
from .report import markdown, write_results
from .run import Job, WorldRef, resolve_worlds, run_jobs
from .summary import add_oracle_ratios, row

__all__ = [
    "AgentStringError",
    "Evaluation",
    "Job",
    "WorldRef",
    "agent_strings",
    "evaluate",
    "markdown",
    "parse_agent",
    "parse_agents",
    "resolve_worlds",
    "write_results",
]


@dataclass(frozen=True)
class Evaluation:
    rows: list[dict]
    episodes: list[EpisodeResult]
    config: dict


def _spec_config(spec: AgentSpec) -> dict:
    data = spec.model_dump(mode="json")
    if data.get("llm"):
        data["llm"] = {k: data["llm"][k] for k in ("model", "api_base", "cache_mode") if k in data["llm"]}
    return data


def evaluate(
    worlds: Sequence[WorldRef],
    agents: Sequence[AgentSpec],
    *,
    episodes: int,
    steps: int,
    seed: int = 0,
    workers: int = 1,
    on_episode: Callable[[Job, EpisodeResult], None] | None = None,
    on_job: Callable[[Job, list[EpisodeResult]], None] | None = None,
) -> Evaluation:
    """Run every agent in every world; rows in world order, then agent order."""
    if episodes < 1 or steps < 1:
        raise BadInputError(f"episodes and steps must be at least 1, got {episodes} and {steps}")
    if not worlds or not agents:
        raise BadInputError("an evaluation needs at least one world and one agent")
    jobs = [Job(world=w, agent=a, episodes=episodes, steps=steps, seed=seed) for w in worlds for a in agents]
    results = run_jobs(jobs, workers=workers, on_episode=on_episode, on_job=on_job)
    rows = add_oracle_ratios([row(j.world.label, j.world.spec, j.agent, r) for j, r in zip(jobs, results)])
    config = {
        "worlds": [w.model_dump() for w in worlds],
        "agents": [_spec_config(a) for a in agents],
        "episodes": episodes,
        "steps": steps,
        "seed": seed,
        "jobs": workers,
    }
    return Evaluation(rows, [e for r in results for e in r], config)
