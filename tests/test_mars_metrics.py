"""Mars's reward and score, Crafter's score over episodes (SEMANTICS §6)."""

from __future__ import annotations

import math

import pytest

from walle_asp.envs.mars.metrics import crafter_score, episode_score, success_rates, summarize


def test_mars_episode_score():
    assert episode_score(2, 22) == pytest.approx(0.00521, abs=1e-5)
    assert episode_score(0, 22) == 0.0 and episode_score(22, 22) == pytest.approx(1.0)


def test_crafter_score_is_the_geometric_mean_of_success_rates():
    assert crafter_score([100.0, 0.0]) == pytest.approx(math.sqrt(101) - 1)
    assert crafter_score({"a": 0.0, "b": 0.0}) == 0.0
    rates = success_rates([["collect_wood"], ["collect_wood", "place_table"], []], ["collect_wood", "place_table"])
    assert rates == pytest.approx({"collect_wood": 200 / 3, "place_table": 100 / 3})
    summary = summarize([["collect_wood"], []], [1.2, -0.3], ["collect_wood", "place_table"])
    assert summary.episodes == 2 and summary.mean_reward == pytest.approx(0.45)
    assert summary.score == pytest.approx(math.sqrt(51) - 1)
