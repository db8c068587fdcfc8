"""benchmarks/learn.py's bar: issue 5's thresholds over deterministic transitions (DESIGN.md)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _bench():
    spec = importlib.util.spec_from_file_location("learn_bench", ROOT / "benchmarks" / "learn.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _row(**changes):
    row = {"accuracy": 1.0, "accuracy_deterministic": 1.0, "cover_rate": 1.0, "contradicting": []}
    row.update(changes)
    return row


def test_misses_on_outcomes_the_world_draws_at_random_leave_a_world_at_the_bar():
    assert _bench().at_bar(_row(accuracy=0.975, accuracy_deterministic=1.0))


def test_a_world_is_below_the_bar_on_deterministic_accuracy_cover_or_a_contradicted_rule():
    bench = _bench()
    assert not bench.at_bar(_row(accuracy_deterministic=0.989))
    assert not bench.at_bar(_row(cover_rate=0.94))
    assert not bench.at_bar(_row(contradicting=["r_cs_place_furnace_needs_stone"]))
    assert bench.at_bar(_row(cover_rate=None))  # the prior mispredicted nothing fresh
    assert bench.at_bar(_row(accuracy_deterministic=0.99, cover_rate=0.95))
