"""One results row per (world, agent): reward mean and spread, Crafter score, achievements.

``reward_std`` is the population standard deviation over the episodes (0 for one episode).
``score`` is Crafter's score over the episodes (:func:`~walle_asp.envs.mars.metrics.crafter_score`
of the achievements' success rates). ``oracle_ratio`` is the agent's mean reward over the
oracle's in the same world (``None`` without an oracle, or when the oracle's is not positive).
"""

from __future__ import annotations

import statistics
from collections import Counter
from collections.abc import Sequence

from ..agents.runner import AgentSpec, EpisodeResult
from ..envs.mars.metrics import crafter_score, success_rates
from ..envs.mars.world import load_world

ORACLE = "oracle"


def _mean(values: Sequence[float]) -> float:
    return round(statistics.fmean(values), 4) if values else 0.0


def row(world_label: str, world_spec: str, spec: AgentSpec, episodes: Sequence[EpisodeResult]) -> dict:
    achievements = list(load_world(world_spec).achievements)
    rewards = [e.reward for e in episodes]
    rates = success_rates([e.achievements for e in episodes], achievements)
    return {
        "world": world_label,
        "agent": spec.label,
        "kind": spec.kind,
        "episodes": len(episodes),
        "reward_mean": _mean(rewards),
        "reward_std": round(statistics.pstdev(rewards), 4) if rewards else 0.0,
        "score": round(crafter_score(rates), 4),
        "achievements_mean": _mean([len(e.achievements) for e in episodes]),
        "achievements_total": len(achievements),
        "success_rates": {a: round(r, 2) for a, r in rates.items()},
        "rewards": rewards,
        "steps_mean": _mean([e.steps for e in episodes]),
        "actions_mean": _mean([e.actions for e in episodes]),
        "failures_mean": _mean([e.failures for e in episodes]),
        "predicted_failures_mean": _mean([e.predicted_failures for e in episodes]),
        "mispredictions_mean": _mean([e.mispredictions for e in episodes]),
        "rules_final": episodes[-1].rules if episodes else 0,
        "deaths": sum(e.died for e in episodes),
        "death_causes": dict(sorted(Counter(e.death for e in episodes if e.death).items())),
        "learn_seconds": round(sum(e.learn_seconds for e in episodes), 3),
        "seconds": round(sum(e.seconds for e in episodes), 3),
        "oracle_ratio": None,
    }


def add_oracle_ratios(rows: list[dict]) -> list[dict]:
    """The ceiling in each world is the agent labelled ``oracle``, else the first of kind oracle."""
    oracle: dict[str, float] = {}
    for r in sorted(rows, key=lambda r: r["agent"] != ORACLE):
        if r["kind"] == ORACLE:
            oracle.setdefault(r["world"], r["reward_mean"])
    out = []
    for r in rows:
        base = oracle.get(r["world"])
        out.append({**r, "oracle_ratio": round(r["reward_mean"] / base, 4) if base and base > 0 else None})
    return out


def means_over_worlds(rows: list[dict], worlds: Sequence[str]) -> list[dict]:
    """Per agent, the mean over ``worlds`` of reward, score and oracle ratio (agents run in all of them)."""
    out = []
    for agent in dict.fromkeys(r["agent"] for r in rows):
        mine = [r for r in rows if r["agent"] == agent and r["world"] in worlds]
        if len(mine) != len(worlds) or not mine:
            continue
        ratios = [r["oracle_ratio"] for r in mine if r["oracle_ratio"] is not None]
        out.append({
            "agent": agent,
            "worlds": len(mine),
            "reward_mean": _mean([r["reward_mean"] for r in mine]),
            "score_mean": _mean([r["score"] for r in mine]),
            "achievements_mean": _mean([r["achievements_mean"] for r in mine]),
            "oracle_ratio_mean": _mean(ratios) if len(ratios) == len(mine) else None,
        })
    return out
