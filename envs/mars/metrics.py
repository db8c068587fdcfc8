"""Mars's and Crafter's metrics (SEMANTICS §6), one definition each.

* reward of a step = health change / 10, plus 1.0 if any achievement was unlocked for the first
  time in the episode during that step (the engine computes it; :func:`episode_reward` sums it);
* Crafter's score over episodes: with ``s_i`` the percentage of episodes that unlocked
  achievement ``i`` (of ``N``), ``S = exp(mean(ln(1 + s_i))) - 1`` (a percentage);
* Mars's per-episode ``info["score"]``: the same formula on one episode, divided by 100, i.e.
  ``(101 ** (k / N) - 1) / 100`` for ``k`` achievements unlocked.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

from pydantic import BaseModel, ConfigDict


def episode_score(unlocked: int, total: int) -> float:
    """Mars's ``info['score']`` for one episode with ``unlocked`` of ``total`` achievements."""
    if total <= 0:
        return 0.0
    return (101 ** (unlocked / total) - 1) / 100


def success_rates(episodes: Sequence[Iterable[str]], achievements: Sequence[str]) -> dict[str, float]:
    """Percentage of episodes that unlocked each achievement (0-100)."""
    unlocked = [set(e) for e in episodes]
    if not unlocked:
        return {a: 0.0 for a in achievements}
    return {a: 100.0 * sum(a in e for e in unlocked) / len(unlocked) for a in achievements}


def crafter_score(rates: dict[str, float] | Sequence[float]) -> float:
    """Crafter's geometric-mean score (a percentage) from success rates in percent."""
    values = list(rates.values()) if isinstance(rates, dict) else list(rates)
    if not values:
        return 0.0
    return math.exp(sum(math.log(1 + s) for s in values) / len(values)) - 1


def episode_reward(step_rewards: Iterable[float]) -> float:
    return float(sum(step_rewards))


class EpisodeMetrics(BaseModel):
    """The metrics of a set of episodes in one world."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    episodes: int
    score: float
    rewards: tuple[float, ...]
    success_rates: dict[str, float]
    unlocked: tuple[tuple[str, ...], ...]

    @property
    def mean_reward(self) -> float:
        return sum(self.rewards) / len(self.rewards) if self.rewards else 0.0


def summarize(unlocked_per_episode: Sequence[Iterable[str]], rewards: Sequence[float], achievements: Sequence[str]) -> EpisodeMetrics:
    episodes = [tuple(sorted(set(e))) for e in unlocked_per_episode]
    rates = success_rates(episodes, achievements)
    return EpisodeMetrics(
        episodes=len(episodes),
        score=crafter_score(rates),
        rewards=tuple(float(r) for r in rewards),
        success_rates=rates,
        unlocked=tuple(episodes),
    )
