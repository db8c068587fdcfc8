"""Benchmark: the world model's per-action check and 20-step plan verification, multi-shot against
grounding from scratch.

The workload is Mars play: ``explore`` records transitions in each world (fixed seed); a check is
the state before a transition with its own action or, as often, another action of the world's
action universe (what the MPC loop asks); a plan is ``--horizon`` consecutive actions of one
episode from the state before the first. Each rule set (the shipped common-sense prior and
each world's ground truth, or ``--rules``) is timed two ways on the same workload:

* ``multishot``: :class:`walle_asp.worldmodel.WorldModel`, one grounded one-step program reused by
  assumptions. ``cold`` is the first pass (the universe of fluents grows and the program is
  grounded again); ``warm`` repeats the workload once the universe has grown.
Plans are made per rule set: from recorded states, a seeded random walk over the actions the model
predicts to succeed (in the states it predicts); a third of them end, after a random number of
steps, in an action predicted to fail, so that verification stops early as well as late.

* ``seeded_universe``: the world model built with every Mars fluent and action up front, so
  that it grounds once (the first pass, cold, without the regroundings).
* ``scratch``: a fresh :class:`walle_asp.solver.Session` per call with the state and the plan as
  facts (``encodings/plan.lp`` grounded for the whole plan at once), without the explanation rules
  the world model adds, so it does less work per call than the world model.

Both must agree on every verdict and on the failing step (the exit code is 1 otherwise).

    python benchmarks/worldmodel.py [--rules R.lp ...] [--worlds default,terrain_survival_task]
        [--episodes 2] [--steps 400] [--seed 0] [--checks 400] [--plans 60] [--horizon 20] [--json]
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import time
from dataclasses import dataclass
from pathlib import Path

sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from walle_asp.agents.runner import action_universe  # noqa: E402
from walle_asp.envs.mars.explore import explore  # noqa: E402
from walle_asp.envs.mars.truth import ground_truth  # noqa: E402
from walle_asp.envs.mars.scene import CREATURE_KINDS  # noqa: E402
from walle_asp.envs.mars.world import ITEMS, MATERIALS, load_world  # noqa: E402
from walle_asp.kg import build  # noqa: E402
from walle_asp.learning import default_prior  # noqa: E402
from walle_asp.records import RuleSet, Transition  # noqa: E402
from walle_asp.resources import encoding  # noqa: E402
from walle_asp.rulefile import load_rule_files, program_text, referenced_items  # noqa: E402
from walle_asp.solver import Session, Source  # noqa: E402
from walle_asp.worldmodel import WorldModel  # noqa: E402

TARGET_CHECK_MS = 1.0
TARGET_VERIFY_MS = 5.0
FUNCTIONAL = ("facing", "on")


@dataclass(frozen=True)
class Workload:
    checks: list[tuple[tuple[str, ...], str]]
    states: list[tuple[str, ...]]
    actions: list[str]


def make_workload(worlds: list[str], episodes: int, steps: int, seed: int, n_checks: int) -> Workload:
    rng = random.Random(seed)
    checks, states, actions = [], [], set()
    for name in worlds:
        world = load_world(name)
        universe = action_universe(world) + ["go_to(tree)", "go_to(water)", "go_to(stone)", "go_to(cow)", "go_to(grass)"]
        actions |= set(universe)
        transitions: list[Transition] = explore(world, episodes=episodes, steps=steps, seed=seed)
        for t in transitions:
            checks.append((t.before, t.action))
            checks.append((t.before, rng.choice(universe)))
            states.append(t.before)
    rng.shuffle(checks)
    return Workload(checks[:n_checks], states, sorted(actions))


def make_plans(model: WorldModel, work: Workload, n_plans: int, horizon: int, seed: int) -> list[tuple[tuple[str, ...], list[str]]]:
    """Random walks over actions predicted to succeed; a third end early in a predicted failure."""
    rng = random.Random(seed)
    plans = []
    for _ in range(n_plans):
        start = state = rng.choice(work.states)
        length = horizon if rng.random() < 2 / 3 else rng.randint(1, horizon - 1)
        plan: list[str] = []
        while len(plan) < length:
            options = rng.sample(work.actions, len(work.actions))
            nxt = next(((a, s) for a in options if (s := model.predict(state, a)) is not None), None)
            if nxt is None:
                break
            plan.append(nxt[0])
            state = nxt[1]
        if len(plan) < horizon:
            failing = next((a for a in rng.sample(work.actions, len(work.actions)) if model.predict(state, a) is None), None)
            if failing:
                plan.append(failing)
        plans.append((start, plan))
    return plans


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    k = (len(ordered) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


def summary_ms(seconds: list[float]) -> dict:
    ms = [s * 1000 for s in seconds]
    return {"n": len(ms), "median_ms": round(statistics.median(ms), 3), "p95_ms": round(percentile(ms, 0.95), 3), "max_ms": round(max(ms), 3)}


# ---------------------------------------------------------------------- from scratch


class Scratch:
    """Every call: a new Control, the rules, the state and the plan as facts, ground, solve."""

    def __init__(self, rulesets: list[RuleSet], max_count: int = 9):
        self.rules = program_text(rulesets)
        named, _ = referenced_items(rulesets)
        self.items = set(named) | set(ITEMS)
        self.max_count = max_count
        self.base = Source.from_file(encoding("base.lp"))
        self.plan = Source.from_file(encoding("plan.lp"))

    def verify(self, state, plan) -> tuple[int | None, tuple[str, ...]]:
        """(first failing step or None, the state before it, or after the plan)."""
        items = self.items | {f[4:].split(",", 1)[0] for f in state if f.startswith("has(")}
        facts = [f"init({f})." for f in state] + [f"plan({a},{t})." for t, a in enumerate(plan, start=1)]
        facts += [f"item({i})." for i in sorted(items)]
        facts += [f"kind({k}(X),{k}) :- state({k}(X),_)." for k in FUNCTIONAL]
        session = Session(["-c", f"horizon={len(plan)}", "-c", f"max_count={self.max_count}", "-c", "show_states=1"])
        session.add(self.base)
        session.add(self.plan)
        session.add(Source("<rules>", self.rules))
        session.add(Source("<facts>", "\n".join(facts) + "\n"))
        session.ground()
        failed, states = None, {}
        for sym in session.solve().model:
            if sym.name == "first_failure":
                failed = sym.arguments[0].number
            elif sym.name == "state":
                states.setdefault(sym.arguments[1].number, []).append(str(sym.arguments[0]))
        last = max(states) if states else 1
        return failed, tuple(sorted(states.get(last, [])))


# ---------------------------------------------------------------------- timing


def time_calls(fn, calls) -> tuple[list[float], list]:
    seconds, answers = [], []
    for args in calls:
        start = time.perf_counter()
        answers.append(fn(*args))
        seconds.append(time.perf_counter() - start)
    return seconds, answers


def mars_vocabulary() -> set[str]:
    """Every fluent a Mars state can hold."""
    things = MATERIALS + CREATURE_KINDS
    out = {f"has({i},{n})" for i in ITEMS for n in range(1, 10)} | {"sleeping", "night"}
    out |= {f"near({m})" for m in MATERIALS} | {f"on({m})" for m in MATERIALS} | {f"sees({c})" for c in CREATURE_KINDS}
    out |= {f"{k}({x})" for k in ("facing", "known", "reachable") for x in things} | {"facing(boundary)"}
    return out


def _seeded(rulesets: list[RuleSet], kg, work: Workload) -> dict:
    """A world model whose universe is the Mars vocabulary and action universe from the start."""
    actions = set(work.actions) | {f"go_to({x})" for x in MATERIALS + CREATURE_KINDS} | {f"move({d})" for d in ("left", "right", "up", "down")}
    model = WorldModel(rulesets, kg=kg, fluents=mars_vocabulary(), actions=actions)
    start = time.perf_counter()
    model.check(work.checks[0][0], work.checks[0][1])
    first = time.perf_counter() - start
    before = model._grounded.get(1)
    cold, _ = time_calls(lambda s, a: model.check(s, a).ok, work.checks)
    lp = model._grounded[1].session.control.statistics["problem"]["lp"]
    return {
        "first_call_ms": round(1000 * first, 3),
        "cold": summary_ms(cold),
        "groundings_after_the_first": int(model._grounded.get(1) is not before),
        "program": {"fluents": len(model.fluents), "atoms": int(lp["atoms"]), "rules": int(lp["rules"])},
    }


def _is_count_of_known_item(fluent: str, model: WorldModel) -> bool:
    if not fluent.startswith("has("):
        return False
    item, _, n = fluent[4:-1].rpartition(",")
    known = {f[4:].split(",", 1)[0] for f in model.fluents if f.startswith("has(")}
    return item in known and n.isdigit() and 1 <= int(n) <= model.max_count


def _breakdown(model: WorldModel, checks, rulesets: list[RuleSet]) -> dict:
    """Where a warm check's time goes (reads the grounded program: this is profiling).

    ``solve``: clingo's solve with the assumptions already built, the shown symbols fetched;
    ``symbol_strings``: turning those symbols into strings; ``solve_one_action_universe``: the
    same solve in a program grounded for a single action (what per-action programs would cost)."""
    g = model._grounded[1]
    control = g.session.control
    total, solve, strings = [], [], []
    for state, action in checks:
        start = time.perf_counter()
        model.check(state, action)
        total.append(time.perf_counter() - start)
        true = {g.init[f] for f in state if f in g.init} | {g.plan[(action, 1)]}
        assumptions = [lit if lit in true else -lit for lit in g.externals]
        start = time.perf_counter()
        with control.solve(assumptions=assumptions, yield_=True) as handle:
            symbols = [m.symbols(shown=True) for m in handle][-1]
        solve.append(time.perf_counter() - start)
        start = time.perf_counter()
        [str(x) for x in symbols]
        strings.append(time.perf_counter() - start)
    action = max({a for _, a in checks}, key=[a for _, a in checks].count)
    single = WorldModel(rulesets)
    single.fluents |= model.fluents
    single.actions = {action}
    single.check(checks[0][0], action)
    g1 = single._grounded[1]
    one = []
    for state, _ in checks:
        true = {g1.init[f] for f in state if f in g1.init} | {g1.plan[(action, 1)]}
        assumptions = [lit if lit in true else -lit for lit in g1.externals]
        start = time.perf_counter()
        with g1.session.control.solve(assumptions=assumptions, yield_=True) as handle:
            [m.symbols(shown=True) for m in handle]
        one.append(time.perf_counter() - start)
    lp = control.statistics["problem"]["lp"]
    lp1 = g1.session.control.statistics["problem"]["lp"]
    med = lambda v: round(1000 * statistics.median(v), 3)  # noqa: E731
    return {
        "check_ms": med(total),
        "solve_ms": med(solve),
        "symbol_strings_ms": med(strings),
        "python_rest_ms": round(med(total) - med(solve) - med(strings), 3),
        "program": {"actions": len(model.actions), "fluents": len(model.fluents), "externals": len(g.externals), "atoms": int(lp["atoms"]), "rules": int(lp["rules"])},
        "solve_one_action_universe_ms": med(one),
        "program_one_action": {"action": action, "atoms": int(lp1["atoms"]), "rules": int(lp1["rules"])},
    }


def bench_ruleset(label: str, rulesets: list[RuleSet], work: Workload, n_plans: int, horizon: int, seed: int) -> dict:
    kg = build(rulesets, actions=work.actions)
    model = WorldModel(rulesets, kg=kg)
    groundings = {"total": 0, "count_only": 0}
    grounding_seconds: list[float] = []

    def check(state, action):
        # profiling: how often the universe grows, and how often only by a count of an item already known
        before = model._grounded.get(1)
        new = set(state) - model.fluents
        start = time.perf_counter()
        ok = model.check(state, action).ok
        if model._grounded.get(1) is not before:
            grounding_seconds.append(time.perf_counter() - start)
            groundings["total"] += 1
            groundings["count_only"] += bool(new) and action in model.actions and all(_is_count_of_known_item(f, model) for f in new)
        return ok

    cold, verdicts = time_calls(check, work.checks)
    cold_groundings = dict(groundings)
    groundings.update(total=0, count_only=0)
    warm, _ = time_calls(check, work.checks)
    warm_groundings = groundings["total"]

    plans = make_plans(WorldModel(rulesets), work, n_plans, horizon, seed)

    def verify_with(m: WorldModel):
        def verify(state, plan):
            report = m.verify(state, plan)
            return report.failed_step, report.states[-1], len(report.states) - (0 if report.ok else 1)
        return verify

    model_verify_cold, _ = time_calls(verify_with(WorldModel(rulesets, kg=kg)), plans)
    time_calls(verify_with(model), plans)  # grows the universe by the predicted states
    model_verify, reports = time_calls(verify_with(model), plans)

    scratch = Scratch(rulesets)
    scratch_check, scratch_verdicts = time_calls(lambda s, a: scratch.verify(s, [a])[0] is None, work.checks)
    scratch_verify, scratch_reports = time_calls(scratch.verify, plans)

    check_disagree = sum(a != b for a, b in zip(verdicts, scratch_verdicts))
    verify_disagree = sum(a[:2] != b for a, b in zip(reports, scratch_reports))
    steps_checked = [r[2] for r in reports]
    steps_solved = [min(len(p), r[2] + 1) for (_, p), r in zip(plans, reports)]
    return {
        "rules": label,
        "clauses": sum(len(rs.rules) for rs in rulesets),
        "check": {
            "multishot_warm": summary_ms(warm),
            "multishot_cold": {
                **summary_ms(cold),
                "groundings": cold_groundings["total"],
                "groundings_for_a_new_count_only": cold_groundings["count_only"],
                "grounding_call_ms_mean": round(1000 * statistics.mean(grounding_seconds), 3) if grounding_seconds else 0.0,
            },
            "multishot_warm_groundings": warm_groundings,
            "scratch": summary_ms(scratch_check),
            "predicted_fail": sum(not v for v in verdicts),
        },
        "verify": {
            "multishot_warm": summary_ms(model_verify),
            "multishot_cold": summary_ms(model_verify_cold),
            "scratch": summary_ms(scratch_verify),
            "plans": len(plans),
            "steps_checked_mean": round(statistics.mean(steps_checked), 2) if steps_checked else 0,
            "per_solved_step_ms": round(1000 * sum(model_verify) / max(1, sum(steps_solved)), 3),
            "full_plans": sum(r[0] is None for r in reports),
        },
        "breakdown": _breakdown(model, work.checks, rulesets),
        "seeded_universe": _seeded(rulesets, kg, work),
        "disagreements": {"check": check_disagree, "verify": verify_disagree},
    }


def rule_sets(args) -> list[tuple[str, list[RuleSet]]]:
    if args.rules:
        return [(", ".join(args.rules), load_rule_files(args.rules))]
    out = [("commonsense", [default_prior()])]
    for name in args.worlds:
        out.append((f"truth:{name}", [ground_truth(load_world(name))]))
    return out


def print_table(results: list[dict], work: Workload, horizon: int) -> None:
    print(f"workload: {len(work.checks)} checks from Mars play (explore); {results[0]['verify']['plans']} plans of up to {horizon} steps per rule set")
    print(f"{'rules':28} {'what':8} {'multi-shot warm':>22} {'multi-shot cold':>22} {'scratch':>22}   (median / p95 ms)")
    for r in results:
        for what in ("check", "verify"):
            row = r[what]
            cells = [f"{row[k]['median_ms']:9.3f} / {row[k]['p95_ms']:8.3f}" for k in ("multishot_warm", "multishot_cold", "scratch")]
            print(f"{r['rules']:28} {what:8} {cells[0]:>22} {cells[1]:>22} {cells[2]:>22}")
        c, v = r["check"], r["verify"]
        cold, b = c["multishot_cold"], r["breakdown"]
        print(f"{'':28} groundings: {cold['groundings']} in the cold pass ({cold['groundings_for_a_new_count_only']} only for a new count of a known item), "
              f"{cold['grounding_call_ms_mean']} ms a call that grounds; {c['multishot_warm_groundings']} warm")
        print(f"{'':28} verify: {v['steps_checked_mean']} steps a plan on average, {v['full_plans']} plans run through, {v['per_solved_step_ms']} ms a solved step")
        print(f"{'':28} a warm check: {b['check_ms']} ms = solve {b['solve_ms']} + symbol strings {b['symbol_strings_ms']} + other Python {b['python_rest_ms']}; "
              f"program {b['program']['atoms']} atoms / {b['program']['rules']} rules for {b['program']['actions']} actions; "
              f"grounded for {b['program_one_action']['action']} alone: {b['program_one_action']['atoms']} atoms, solve {b['solve_one_action_universe_ms']} ms")
        u = r["seeded_universe"]
        print(f"{'':28} universe seeded with the Mars vocabulary: first call {u['first_call_ms']} ms, then check {u['cold']['median_ms']} / "
              f"{u['cold']['p95_ms']} ms with {u['groundings_after_the_first']} more groundings ({u['program']['atoms']} atoms)")
        print(f"{'':28} disagreements with scratch: {r['disagreements']['check']} checks, {r['disagreements']['verify']} plans")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rules", nargs="+", metavar="R.lp", help="time these rule files instead of the prior and the ground truths")
    p.add_argument("--worlds", default="default,terrain_survival_task", type=lambda s: [w for w in s.split(",") if w])
    p.add_argument("--episodes", type=int, default=2)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--checks", type=int, default=400)
    p.add_argument("--plans", type=int, default=60)
    p.add_argument("--horizon", type=int, default=20)
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    work = make_workload(a.worlds, a.episodes, a.steps, a.seed, a.checks)
    results = [bench_ruleset(label, rulesets, work, a.plans, a.horizon, a.seed) for label, rulesets in rule_sets(a)]
    meets = all(r["check"]["multishot_warm"]["median_ms"] <= TARGET_CHECK_MS and r["verify"]["multishot_warm"]["median_ms"] <= TARGET_VERIFY_MS for r in results)
    agree = all(r["disagreements"] == {"check": 0, "verify": 0} for r in results)
    report = {
        "config": {"worlds": a.worlds, "episodes": a.episodes, "steps": a.steps, "seed": a.seed, "checks": len(work.checks), "plans": a.plans, "horizon": a.horizon},
        "targets": {"check_median_ms": TARGET_CHECK_MS, "verify_median_ms": TARGET_VERIFY_MS, "met": meets},
        "results": results,
        "agree": agree,
    }
    if a.json:
        print(json.dumps(report))
    else:
        print_table(results, work, a.horizon)
        print(f"targets (warm multi-shot): check median <= {TARGET_CHECK_MS} ms, {a.horizon}-step verify median <= {TARGET_VERIFY_MS} ms: {'met' if meets else 'NOT met'}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
