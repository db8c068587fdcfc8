"""benchmarks/worldmodel.py on a tiny workload: it runs, both ways agree, and it reports its figures."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_benchmark_prints_json_with_its_figures():
    run = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "worldmodel.py"), "--worlds", "default", "--episodes", "1", "--steps", "80",
         "--checks", "30", "--plans", "4", "--horizon", "5", "--json"],
        capture_output=True, text=True, timeout=180,
    )
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["agree"] is True
    assert [r["rules"] for r in data["results"]] == ["commonsense", "truth:default"]
    for r in data["results"]:
        assert r["disagreements"] == {"check": 0, "verify": 0}
        assert r["check"]["multishot_warm"]["n"] == data["config"]["checks"] > 0
        assert r["verify"]["plans"] == 4 and 0 < r["verify"]["steps_checked_mean"] <= 5
        for way in ("multishot_warm", "multishot_cold", "scratch"):
            assert 0 < r["check"][way]["median_ms"] <= r["check"][way]["p95_ms"] <= r["check"][way]["max_ms"]
        assert r["check"]["multishot_warm_groundings"] == 0
        b = r["breakdown"]
        assert b["program"]["programs"] >= 1 and 0 < b["program"]["atoms"] <= b["program"]["atoms_max"]
        assert b["solve_ms"] > 0 and b["step_ms"] > 0
        assert r["check"]["mpc"]["cache_hits"] >= r["check"]["multishot_warm"]["n"]
        assert r["seeded_universe"]["groundings_after_the_first"] == 0
    assert set(data["targets"]) == {"check_median_ms", "verify_median_ms", "met"}
