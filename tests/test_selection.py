"""Rule selection: exact (clingo) against greedy and against brute force on small instances."""

from __future__ import annotations

import importlib.util
import itertools
import json
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from walle_asp.errors import BadInputError
from walle_asp.resources import encoding
from walle_asp.selection import (
    Candidate,
    SelectionProblem,
    components,
    greedy,
    precision_threshold,
    reduce_problem,
    select,
    selection_facts,
)

ROOT = Path(__file__).resolve().parents[1]


def problem(rules: dict[str, tuple[set[str], int]], failed: set[str], succeeded: set[str], mispredicted: set[str] | None = None) -> SelectionProblem:
    return SelectionProblem(
        candidates=tuple(Candidate(name, frozenset(fires), size) for name, (fires, size) in rules.items()),
        failed=frozenset(failed),
        succeeded=frozenset(succeeded),
        mispredicted=frozenset(failed if mispredicted is None else mispredicted),
    )


def greedy_trap() -> SelectionProblem:
    """Two disjoint rules cover all six failures; greedy first takes the wider rule across them."""
    return problem(
        {"r_left": ({"t1", "t2", "t3"}, 2), "r_right": ({"t4", "t5", "t6"}, 2), "r_middle": ({"t2", "t3", "t4", "t5"}, 2)},
        failed={f"t{i}" for i in range(1, 7)},
        succeeded={"t7"},
    )


def brute_force(p: SelectionProblem, budget: int | None, min_precision: float) -> tuple[int, int, int]:
    """The best (coverage, -rules, -literals) over every subset of the candidates."""
    threshold = precision_threshold(min_precision)
    allowed = [c for c in p.candidates if c.fires and p.precision(c) >= threshold]
    best = (0, 0, 0)
    limit = len(allowed) if budget is None else min(budget, len(allowed))
    for n in range(1, limit + 1):
        for chosen in itertools.combinations(allowed, n):
            covered = len(frozenset().union(*(c.fires for c in chosen)) & p.mispredicted)
            best = max(best, (covered, -n, -sum(c.size for c in chosen)))
    return best


def key(p: SelectionProblem, selected: tuple[str, ...]) -> tuple[int, int, int]:
    chosen = [c for c in p.candidates if c.id in selected]
    covered = len(frozenset().union(*(c.fires for c in chosen)) & p.mispredicted) if chosen else 0
    return covered, -len(chosen), -sum(c.size for c in chosen)


# ---------------------------------------------------------------- exact against greedy


def test_exact_beats_greedy_when_greedy_takes_the_overlapping_rule():
    result = select(greedy_trap(), budget=2)
    assert result.greedy_selected == ("r_left", "r_middle")
    assert result.greedy_covered == 5
    assert result.selected == ("r_left", "r_right")
    assert result.covered == 6 and result.optimal and result.bound == 6


def test_greedy_alone_is_the_paper_baseline():
    result = greedy(greedy_trap(), budget=2)
    assert "r_middle" in result.selected and result.covered == 5
    assert result.method == "greedy" and not result.optimal


def test_loose_budget_prefers_fewer_then_smaller_rules():
    p = problem(
        {"r_big": ({"t1", "t2", "t3"}, 3), "r_small": ({"t1", "t2", "t3"} - {"t3"}, 1), "r_rest": ({"t3"}, 1), "r_all_small": ({"t1", "t2", "t3"}, 2)},
        failed={"t1", "t2", "t3"},
        succeeded=set(),
    )
    result = select(p, budget=None)
    assert result.selected == ("r_all_small",)
    assert result.optimal and result.covered == 3


# ---------------------------------------------------------------- hard constraints


def test_budget_holds():
    p = problem({f"r_{i}": ({f"t{i}"}, 1) for i in range(6)}, failed={f"t{i}" for i in range(6)}, succeeded=set())
    for budget in range(0, 7):
        result = select(p, budget=budget)
        assert len(result.selected) == budget
        assert result.covered == budget and result.optimal


def test_a_contradicting_rule_is_never_chosen_at_full_precision():
    p = problem(
        {"r_everything": ({"t1", "t2", "t3", "t4", "ok1"}, 1), "r_one": ({"t1"}, 1)},
        failed={"t1", "t2", "t3", "t4"},
        succeeded={"ok1"},
    )
    result = select(p, budget=1)
    assert result.selected == ("r_one",)
    assert [(r.id, r.reason) for r in result.removed] == [("r_everything", "imprecise")]


def test_precision_threshold_admits_a_rule_only_at_or_below_its_precision():
    # r_three_quarters fires on 3 failures and 1 success: precision 0.75.
    p = problem(
        {"r_three_quarters": ({"t1", "t2", "t3", "ok1"}, 2), "r_exact": ({"t1"}, 1)},
        failed={"t1", "t2", "t3"},
        succeeded={"ok1", "ok2"},
    )
    assert select(p, budget=1, min_precision=0.75).selected == ("r_three_quarters",)
    assert select(p, budget=1, min_precision=0.7).selected == ("r_three_quarters",)
    assert select(p, budget=1, min_precision=0.8).selected == ("r_exact",)


# ---------------------------------------------------------------- removal and grouping


def test_duplicates_keep_the_smallest_then_the_first_id():
    p = problem(
        {"r_b": ({"t1", "t2"}, 2), "r_a": ({"t1", "t2"}, 2), "r_c": ({"t1", "t2"}, 3), "r_d": ({"t1", "t2"}, 1)},
        failed={"t1", "t2"},
        succeeded=set(),
    )
    reduced = reduce_problem(p, precision_threshold(1.0))
    assert [c.id for c in reduced.kept] == ["r_d"]
    assert {(r.id, r.reason, r.by) for r in reduced.removed} == {("r_a", "duplicate", "r_d"), ("r_b", "duplicate", "r_d"), ("r_c", "duplicate", "r_d")}


def test_a_dominated_rule_names_the_kept_rule_that_stands_for_it():
    # r_part covers a subset of r_whole's failures and is no smaller; r_sharp is smaller, so kept.
    p = problem(
        {"r_whole": ({"t1", "t2", "t3"}, 2), "r_part": ({"t1", "t2"}, 2), "r_sharp": ({"t1"}, 1), "r_useless": ({"t9"}, 1)},
        failed={"t1", "t2", "t3", "t9"},
        succeeded=set(),
        mispredicted={"t1", "t2", "t3"},
    )
    reduced = reduce_problem(p, precision_threshold(1.0))
    assert sorted(c.id for c in reduced.kept) == ["r_sharp", "r_whole"]
    assert {(r.id, r.reason, r.by) for r in reduced.removed} == {("r_part", "dominated", "r_whole"), ("r_useless", "useless", None)}


def test_of_two_rules_alike_on_the_mispredicted_the_one_firing_on_more_failures_is_kept():
    # both explain t3 alone and are as small; r_facing_table also fires on t1 (explained already),
    # r_not_near_furnace on t1 and t2: it is the better told cause, though its id sorts later
    p = problem(
        {"r_facing_table": ({"t1", "t3"}, 1), "r_not_near_furnace": ({"t1", "t2", "t3"}, 1)},
        failed={"t1", "t2", "t3"},
        succeeded=set(),
        mispredicted={"t3"},
    )
    reduced = reduce_problem(p, precision_threshold(1.0))
    assert [c.id for c in reduced.kept] == ["r_not_near_furnace"]
    assert {(r.id, r.reason, r.by) for r in reduced.removed} == {("r_facing_table", "dominated", "r_not_near_furnace")}
    assert select(p, budget=1).selected == ("r_not_near_furnace",)


def test_a_smaller_rule_inside_a_wider_one_is_kept_when_it_can_be_cheaper():
    # {r_small, r_other} covers all three with 2 literals; {r_wide, r_other} needs 4.
    p = problem(
        {"r_small": ({"t1"}, 1), "r_wide": ({"t1", "t2"}, 3), "r_other": ({"t2", "t3"}, 1)},
        failed={"t1", "t2", "t3"},
        succeeded=set(),
    )
    assert sorted(c.id for c in reduce_problem(p, precision_threshold(1.0)).kept) == ["r_other", "r_small", "r_wide"]
    assert select(p, budget=2).selected == ("r_other", "r_small")


def test_dominance_is_judged_after_the_precision_filter():
    # r_wide would dominate r_narrow, but it fires on a success: r_narrow must survive.
    p = problem({"r_wide": ({"t1", "t2", "ok"}, 1), "r_narrow": ({"t1"}, 2)}, failed={"t1", "t2"}, succeeded={"ok"})
    result = select(p, budget=1)
    assert result.selected == ("r_narrow",) and result.covered == 1


def test_groups_merge_transitions_the_same_rules_fire_on():
    p = problem(
        {"r_x": ({"t1", "t2", "t3", "t4"}, 1), "r_y": ({"t3", "t4", "t5"}, 1)},
        failed={"t1", "t2", "t3", "t4", "t5"},
        succeeded=set(),
    )
    reduced = reduce_problem(p, precision_threshold(1.0))
    assert sorted(reduced.group_weights) == [1, 2, 2]
    facts = selection_facts(reduced)
    assert "candidate(r_x,1). fires_on(r_x,4,0)." in facts
    assert facts.count("group(") == 3


def test_rules_sharing_no_transition_are_separate_parts():
    p = problem(
        {"r_a": ({"t1", "t2"}, 1), "r_b": ({"t2", "t3"}, 1), "r_c": ({"t7"}, 1)},
        failed={"t1", "t2", "t3", "t7"},
        succeeded=set(),
    )
    parts = components(reduce_problem(p, precision_threshold(1.0)))
    assert [[c.id for c in part] for part in parts] == [["r_c"], ["r_a", "r_b"]]


# ---------------------------------------------------------------- against brute force


@st.composite
def small_problems(draw):
    """Up to 9 transitions and 7 rules; some rules specialise an earlier one (fire on a subset)."""
    transitions = [f"t{i}" for i in range(draw(st.integers(1, 9)))]
    failed = {t for t in transitions if draw(st.integers(0, 3)) > 0}
    mispredicted = {t for t in failed if draw(st.integers(0, 4)) > 0}
    rules: dict[str, tuple[set[str], int]] = {}
    for i in range(draw(st.integers(0, 7))):
        if rules and draw(st.booleans()):
            parent = sorted(rules[draw(st.sampled_from(sorted(rules)))][0])
            fires = draw(st.sets(st.sampled_from(parent), max_size=len(parent))) if parent else set()
        else:
            fires = draw(st.sets(st.sampled_from(transitions), max_size=5))
        rules[f"r_{i}"] = (fires, draw(st.integers(1, 4)))
    return problem(rules, failed, set(transitions) - failed, mispredicted)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_problems(), st.one_of(st.none(), st.integers(0, 4)), st.sampled_from([1.0, 0.5, 0.0]))
@example(greedy_trap(), 2, 1.0)
@example(problem({"r_small": ({"t1"}, 1), "r_wide": ({"t1", "t2"}, 3), "r_other": ({"t2", "t3"}, 1)}, {"t1", "t2", "t3"}, set()), 2, 1.0)
def test_exact_matches_brute_force_and_removal_keeps_the_optimum(p, budget, min_precision):
    best = brute_force(p, budget, min_precision)
    reduced = reduce_problem(p, precision_threshold(min_precision))
    kept = SelectionProblem(tuple(reduced.kept), p.failed, p.succeeded, p.mispredicted)
    assert brute_force(kept, budget, min_precision) == best
    for decompose in (True, False):
        result = select(p, budget, min_precision, decompose=decompose)
        assert key(p, result.selected) == best
        assert result.optimal and result.covered == best[0] == result.bound
        assert result.covered >= result.greedy_covered
        assert budget is None or len(result.selected) <= budget


@settings(max_examples=60, deadline=None)
@given(small_problems(), st.integers(0, 4))
def test_greedy_never_exceeds_exact_and_respects_the_budget(p, budget):
    exact = select(p, budget)
    baseline = greedy(p, budget)
    assert baseline.covered == exact.greedy_covered <= exact.covered
    assert len(baseline.selected) <= budget


# ---------------------------------------------------------------- time limit and determinism


def synthetic_instance(transitions: int, rules: int, seed: int):
    """benchmarks/synthetic.py's instance (loaded by path: benchmarks/ is not a package)."""
    name = "benchmarks_synthetic"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / "synthetic.py")
        sys.modules[name] = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(sys.modules[name])
    return sys.modules[name].generate(transitions, rules, seed)


def test_parts_and_priced_search_prove_the_same_optimum():
    p = synthetic_instance(10000, 300, 0).problem
    by_parts = select(p, budget=30)
    priced = select(p, budget=30, decompose=False)
    assert by_parts.optimal and priced.optimal and by_parts.parts > 1 and priced.parts == 1
    assert by_parts.covered == priced.covered > by_parts.greedy_covered
    assert len(by_parts.selected) == len(priced.selected) == 30


def test_out_of_time_still_returns_at_least_greedy_and_a_sound_bound():
    # At precision 0.5 rules that name no action join every part into one, and proving the
    # fewest literals among 30-rule answers takes far longer than the one second given here.
    p = synthetic_instance(10000, 300, 0).problem
    hurried = select(p, budget=30, min_precision=0.5, timeout=1.0)
    assert hurried.parts == 1 and not hurried.optimal
    assert hurried.bound >= hurried.covered >= hurried.greedy_covered
    assert len(hurried.selected) <= 30


def test_same_problem_same_answer():
    p = synthetic_instance(3000, 120, 5).problem
    first, second = select(p, budget=10), select(p, budget=10)
    assert (first.selected, first.covered, first.removed) == (second.selected, second.covered, second.removed)


# ---------------------------------------------------------------- the encoding on its own


def test_the_encoding_runs_with_bare_clingo(tmp_path):
    reduced = reduce_problem(greedy_trap(), precision_threshold(1.0))
    facts = tmp_path / "facts.lp"
    facts.write_text(selection_facts(reduced))
    run = subprocess.run(
        [sys.executable, "-m", "clingo", str(encoding("select.lp")), str(facts), "--opt-strategy=usc", "-c", "budget=2", "--outf=0", "-V0", "--quiet=1"],
        capture_output=True, text=True, timeout=60,
    )
    lines = run.stdout.splitlines()
    assert sorted(lines[0].split()) == ["selected(r_left)", "selected(r_right)"]
    assert lines[-1] == "OPTIMUM FOUND"
    assert "warning" not in run.stderr.lower(), run.stderr


# ---------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: problem({"r_a": ({"t1"}, 1)}, failed={"t1"}, succeeded={"t1"}), "transition 't1' is both failed and succeeded"),
        (lambda: problem({"r_a": ({"t1"}, 1)}, failed={"t1"}, succeeded={"t2"}, mispredicted={"t2"}), "mispredicted transition 't2' is not a failed transition"),
        (lambda: problem({"r_a": ({"t1", "t9"}, 1)}, failed={"t1"}, succeeded=set()), "candidate 'r_a' fires on 't9', which is neither a failed nor a succeeded transition"),
        (lambda: problem({"r_a": ({"t1"}, -1)}, failed={"t1"}, succeeded=set()), "candidate 'r_a': size must be a whole number >= 0"),
    ],
)
def test_a_bad_problem_is_named(build, message):
    with pytest.raises(BadInputError) as error:
        build()
    assert message in str(error.value)


def test_duplicate_candidate_ids_are_rejected():
    with pytest.raises(BadInputError, match="candidate id 'r_a' appears more than once"):
        SelectionProblem((Candidate("r_a", frozenset(), 1), Candidate("r_a", frozenset(), 2)), frozenset(), frozenset(), frozenset())


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"budget": -1}, "budget: expected a whole number >= 0 or None (no limit), got -1"),
        ({"budget": 2, "min_precision": 1.5}, "min_precision: expected a number from 0 to 1, got 1.5"),
        ({"budget": 2, "timeout": 0}, "timeout: expected a number of seconds > 0, got 0"),
    ],
)
def test_bad_parameters_are_named(kwargs, message):
    with pytest.raises(BadInputError) as error:
        select(greedy_trap(), **kwargs)
    assert str(error.value) == message


# ---------------------------------------------------------------- the benchmark script


def test_the_benchmark_prints_json_with_its_figures():
    run = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "select.py"), "--transitions", "2000", "--rules", "60", "--budget", "5", "--json"],
        capture_output=True, text=True, timeout=120,
    )
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["optimal"] is True and data["budget"] == 5 and data["selected"] <= 5
    assert data["covered"] >= data["greedy_covered"] and data["seconds"] > 0


def test_a_script_beside_the_benchmark_still_gets_the_standard_select_module(tmp_path):
    # benchmarks/select.py is named like the standard library's module; a sibling script has
    # benchmarks/ first on sys.path, and must still get the real one.
    probe = ROOT / "benchmarks" / "select.py"
    run = subprocess.run(
        [sys.executable, "-c", "import sys; sys.path.insert(0, sys.argv[1]); import select; print(hasattr(select, 'select'), select.__name__)", str(probe.parent)],
        capture_output=True, text=True, timeout=60,
    )
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["True", "select"]
