"""Benchmark: the world model's per-action check and 20-step plan verification, multi-shot against
grounding from scratch.

The workload is Mars play: ``explore`` records transitions in each world (fixed seed); a check is
the state before a transition with its own action or, as often, another action of the world's
action universe (what the MPC loop asks); a plan is ``--horizon`` consecutive actions of one
episode from the state before the first. Each rule set (the shipped common-sense prior and
each world's ground truth, or ``--rules``) is timed two ways on the same workload:

* ``multishot``: :class:`walle_asp.worldmodel.WorldModel`, one grounded one-step program per action
  reused by assumptions. ``warm`` times every call through a solve (the step cache off, each
  action's program grounded); ``cold`` is a fresh model's first pass with its defaults (the
  universe of fluents grows, programs are grounded, the step cache answers repeats).
  ``mpc`` is what the MPC loop does: check a pair, then predict the same pair (the cache's hit).
Plans are made per rule set: from recorded states, a seeded random walk over the actions the model
predicts to succeed (in the states it predicts); a third of them end, after a random number of
steps, in an action predicted to fail, so that verification stops early as well as late.

* ``seeded_universe``: the world model built with the worlds' whole vocabulary
  (:func:`walle_asp.envs.mars.vocabulary.mars_vocabulary`), so that it grounds each action once.
* ``scratch``: a fresh :class:`walle_asp.solver.Session` per call with the state and the plan as
  facts (``encodings/plan.lp`` grounded for the whole plan at once), without the explanation rules
  the world model adds, so it does less work per call than the world model.
* ``breakdown``: where a warm verification step's time goes (reads the model's internals).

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
from walle_asp.envs.mars.vocabulary import mars_vocabulary  # noqa: E402
from walle_asp.envs.mars.world import ITEMS, load_world  # noqa: E402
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
    fluents: frozenset[str]
    vocabulary: frozenset[str]


def make_workload(worlds: list[str], episodes: int, steps: int, seed: int, n_checks: int) -> Workload:
    rng = random.Random(seed)
    checks, states, actions, fluents, vocabulary = [], [], set(), set(), set()
    for name in worlds:
        world = load_world(name)
        world_fluents, world_actions = mars_vocabulary(world)
        fluents |= world_fluents
        vocabulary |= world_actions
        universe = action_universe(world) + ["go_to(tree)", "go_to(water)", "go_to(stone)", "go_to(cow)", "go_to(grass)"]
        actions |= set(universe)
        transitions: list[Transition] = explore(world, episodes=episodes, steps=steps, seed=seed)
        for t in transitions:
            checks.append((t.before, t.action))
            checks.append((t.before, rng.choice(universe)))
            states.append(t.before)
    rng.shuffle(checks)
    return Workload(checks[:n_checks], states, sorted(actions), frozenset(fluents), frozenset(vocabulary))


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


def _seeded(rulesets: list[RuleSet], kg, work: Workload) -> dict:
    """A world model whose universe is the worlds' whole vocabulary from the start: a fresh model's
    first pass, with its defaults."""
    model = WorldModel(rulesets, kg=kg, fluents=set(work.fluents), actions=set(work.vocabulary))
    start = time.perf_counter()
    model.check(work.checks[0][0], work.checks[0][1])
    first = time.perf_counter() - start
    cold, _ = time_calls(lambda s, a: model.check(s, a).ok, work.checks)
    used = {a for _, a in work.checks}
    return {
        "first_call_ms": round(1000 * first, 3),
        "cold": summary_ms(cold),
        "groundings": model.groundings,
        "groundings_after_the_first": model.groundings - len(used),
        "program": {"fluents": len(model.fluents), **_program_size(model)},
    }


def _program_size(model: WorldModel) -> dict:
    """Median and largest atoms, and median rules, over the model's grounded action programs."""
    sizes = [p.session.control.statistics["problem"]["lp"] for p in model._programs.values()]
    atoms, rules = [int(s["atoms"]) for s in sizes], [int(s["rules"]) for s in sizes]
    return {"programs": len(sizes), "atoms": int(statistics.median(atoms)), "atoms_max": max(atoms), "rules": int(statistics.median(rules))}


def _verify_steps(model: WorldModel, plans) -> list[tuple[tuple[str, ...], str]]:
    """The (state, action) pairs a verification of ``plans`` solves."""
    pairs = []
    for state, plan in plans:
        report = model.verify(state, plan)
        pairs += list(zip(report.states, plan))
    return pairs


def _breakdown(model: WorldModel, plans) -> dict:
    """Where a warm verification step's time goes (reads the model's internals: this is profiling).

    ``assumptions``: the assumption array for the state; ``solve``: clingo's solve, the shown
    symbols fetched; ``parse``: reading the shown symbols through the program's cache; the rest
    is the Python around them (the cache key, the program's universe check, the step record).
    Whole steps and their parts are timed in separate passes over the same steps, so that each
    solve finds the processor's caches as a verification leaves them."""
    steps = _verify_steps(model, plans)
    step, build, solve, parse = [], [], [], []
    for state, action in steps:
        start = time.perf_counter()
        model._step(state, action)
        step.append(time.perf_counter() - start)
    for state, action in steps:
        g = model._program(action, state)
        start = time.perf_counter()
        assumptions = g.assumptions(state)
        build.append(time.perf_counter() - start)
        start = time.perf_counter()
        symbols = g.session.solve(assumptions=assumptions).model
        solve.append(time.perf_counter() - start)
        start = time.perf_counter()
        [g.shown[s] for s in symbols]
        parse.append(time.perf_counter() - start)
    med = lambda v: round(1000 * statistics.median(v), 4)  # noqa: E731
    return {
        "step_ms": med(step),
        "assumptions_ms": med(build),
        "solve_ms": med(solve),
        "parse_ms": med(parse),
        "python_rest_ms": round(med(step) - med(build) - med(solve) - med(parse), 4),
        "steps": len(steps),
        "externals": int(statistics.median(len(p.position) for p in model._programs.values())),
        "fluents": len(model.fluents),
        "program": _program_size(model),
    }


def bench_ruleset(label: str, rulesets: list[RuleSet], work: Workload, n_plans: int, horizon: int, seed: int) -> dict:
    kg = build(rulesets, actions=work.actions)
    cold_model = WorldModel(rulesets, kg=kg)
    grounding_seconds: list[float] = []

    def cold_check(state, action):
        before = cold_model.groundings
        start = time.perf_counter()
        ok = cold_model.check(state, action).ok
        if cold_model.groundings != before:
            grounding_seconds.append(time.perf_counter() - start)
        return ok

    cold, verdicts = time_calls(cold_check, work.checks)
    cold_groundings, cold_hits = cold_model.groundings, cold_model.cache_hits
    used = {a for _, a in work.checks}

    warm_model = WorldModel(rulesets, kg=kg, cache_size=0)
    time_calls(lambda s, a: warm_model.check(s, a).ok, work.checks)
    before = warm_model.groundings
    warm, _ = time_calls(lambda s, a: warm_model.check(s, a).ok, work.checks)
    warm_groundings = warm_model.groundings - before

    mpc_model = WorldModel(rulesets, kg=kg)
    time_calls(lambda s, a: mpc_model.check(s, a).ok, work.checks)
    mpc_model._cache.clear()
    mpc_check, _ = time_calls(lambda s, a: mpc_model.check(s, a).ok, work.checks)
    mpc_predict, _ = time_calls(mpc_model.predict, work.checks)

    plans = make_plans(WorldModel(rulesets), work, n_plans, horizon, seed)

    def verify_with(m: WorldModel):
        def verify(state, plan):
            report = m.verify(state, plan)
            return report.failed_step, report.states[-1], len(report.states) - (0 if report.ok else 1)
        return verify

    model_verify_cold, _ = time_calls(verify_with(WorldModel(rulesets, kg=kg)), plans)
    time_calls(verify_with(warm_model), plans)  # grows the universe by the predicted states
    model_verify, reports = time_calls(verify_with(warm_model), plans)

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
                "groundings": cold_groundings,
                "regroundings": cold_groundings - len(used),
                "cache_hits": cold_hits,
                "grounding_call_ms_mean": round(1000 * statistics.mean(grounding_seconds), 3) if grounding_seconds else 0.0,
            },
            "multishot_warm_groundings": warm_groundings,
            "mpc": {"check": summary_ms(mpc_check), "predict_after_check": summary_ms(mpc_predict), "cache_hits": mpc_model.cache_hits},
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
        "breakdown": _breakdown(warm_model, plans),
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
        cold, b, mpc = c["multishot_cold"], r["breakdown"], c["mpc"]
        print(f"{'':28} cold pass: {cold['groundings']} groundings ({cold['regroundings']} again as the universe grew), "
              f"{cold['grounding_call_ms_mean']} ms a call that grounds, {cold['cache_hits']} cache hits; {c['multishot_warm_groundings']} groundings warm")
        print(f"{'':28} mpc: check {mpc['check']['median_ms']} ms, then predict of the same pair {mpc['predict_after_check']['median_ms']} ms (cached)")
        print(f"{'':28} verify: {v['steps_checked_mean']} steps a plan on average, {v['full_plans']} plans run through, {v['per_solved_step_ms']} ms a solved step")
        print(f"{'':28} a warm step: {b['step_ms']} ms = assumptions {b['assumptions_ms']} + solve {b['solve_ms']} + parse {b['parse_ms']} + other {b['python_rest_ms']}; "
              f"externals {b['externals']} of {b['fluents']} fluents; per action "
              f"{b['program']['atoms']} atoms (max {b['program']['atoms_max']}) / {b['program']['rules']} rules, {b['program']['programs']} programs")
        u = r["seeded_universe"]
        print(f"{'':28} universe seeded with the Mars vocabulary: first call {u['first_call_ms']} ms, then check {u['cold']['median_ms']} / "
              f"{u['cold']['p95_ms']} ms, {u['groundings']} groundings ({u['groundings_after_the_first']} again; {u['program']['atoms']} atoms)")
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
