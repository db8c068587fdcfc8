"""Benchmark: check 100 rules against 100k transitions, and the original method's way beside it.

The original WALL-E code judges a rule by calling it, as a Python function, on every transition
of its buffer. Here both sides get the same synthetic data (seeded; ``--data mars``: states that
evolve like an agent's run, the default; ``--data uniform``: independent random states, the worst
case for situation classes): each rule is a
failure condition "action A fails when item I < k (and optionally fluent F absent)", once as an ASP
clause checked by ``walle_asp.consistency.check`` and once as a Python function called per
transition. Both produce per-rule fires / support / contradicts, and the benchmark asserts they agree.

    python benchmarks/check.py [--transitions 100000] [--rules 100] [--seed 0] [--data mars|uniform] [--json]
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from walle_asp.consistency import check  # noqa: E402
from walle_asp.records import Transition  # noqa: E402
from walle_asp.rulefile import gate_text  # noqa: E402

ITEMS = ["wood", "stone", "coal", "iron", "diamond", "sapling", "wood_pickaxe", "stone_pickaxe", "iron_pickaxe", "wood_sword"]
MATERIALS = ["grass", "sand", "path", "tree", "stone", "water", "table", "furnace", "coal", "iron"]
ACTIONS = [f"collect({m})" for m in MATERIALS[:6]] + ["place(table)", "place(stone)", "place(furnace)", "make(wood_pickaxe)", "make(stone_pickaxe)", "make(iron_pickaxe)", "sleep", "eat(cow)"]


def make_rules(n_rules: int, rng: random.Random):
    rules = []
    for i in range(n_rules):
        action = rng.choice(ACTIONS)
        item = rng.choice(ITEMS)
        k = rng.randint(1, 3)
        fluent = rng.choice(MATERIALS) if rng.random() < 0.5 else None
        rules.append((f"r_bench_{i}", action, item, k, fluent))
    return rules


def uniform_states(n: int, rng: random.Random):
    """Worst case: every transition an independent random state (nothing for classes to merge)."""
    for _ in range(n):
        inv = {i: rng.randint(0, 4) for i in ITEMS if rng.random() < 0.5}
        near = {m for m in MATERIALS if rng.random() < 0.3}
        yield inv, near, rng.choice(ACTIONS), rng.choice(MATERIALS)


def mars_states(n: int, rng: random.Random):
    """Like an agent's run: the inventory grows and is spent a few items at a time, what is near
    changes with where the player walks, and vitals drift; episodes of 200 skills."""
    inv: dict[str, int] = {}
    near: set[str] = set()
    for j in range(n):
        if j % 200 == 0:
            inv, near = {}, {"grass"}
        action = rng.choice(ACTIONS)
        if rng.random() < 0.3:
            near = {m for m in MATERIALS if rng.random() < 0.2} | {"grass"}
        item = rng.choice(ITEMS)
        if rng.random() < 0.6:
            inv[item] = min(9, inv.get(item, 0) + 1)
        elif inv.get(item):
            inv[item] -= 1
        yield dict(inv), set(near), action, rng.choice(sorted(near))


def make_data(n_transitions: int, n_rules: int, seed: int, data: str = "mars"):
    rng = random.Random(seed)
    rules = make_rules(n_rules, rng)
    true_rules = rules[: n_rules // 4]
    states = mars_states if data == "mars" else uniform_states
    transitions = []
    for j, (inv, near, action, facing) in enumerate(states(n_transitions, rng)):
        before = [f"has({i},{n})" for i, n in inv.items() if n > 0] + [f"near({m})" for m in near] + [f"has(health,{rng.randint(1, 9)})", f"facing({facing})"]
        fails = any(a == action and inv.get(i, 0) < k and (f is None or f not in near) for _, a, i, k, f in true_rules)
        transitions.append(Transition(id=f"t{j}", before=before, action=action, success=not fails))
    return rules, transitions


def asp_text(rules) -> str:
    out = []
    for rid, action, item, k, fluent in rules:
        extra = f", not holds(T, near({fluent}))" if fluent else ""
        out.append(f"% {rid}: {action} fails with fewer than {k} {item}\nfails({rid}, T) :- occurs(T, {action}), count(T, {item}, N), N < {k}{extra}.")
    return "\n".join(out) + "\n"


def python_functions(rules):
    """The original method's form: one Python predicate per rule, called on each transition."""
    functions = []
    for rid, action, item, k, fluent in rules:
        def rule(state: dict, act: str, action=action, item=item, k=k, fluent=fluent) -> bool:
            return act == action and state["inventory"].get(item, 0) < k and (fluent is None or fluent not in state["near"])
        functions.append((rid, rule))
    return functions


def python_check(functions, transitions):
    states = []
    for t in transitions:
        inv, near = {}, set()
        for f in t.before:
            if f.startswith("has("):
                name, n = f[4:-1].split(",")
                inv[name] = int(n)
            elif f.startswith("near("):
                near.add(f[5:-1])
        states.append(({"inventory": inv, "near": near}, t.action, t.success))
    stats = {}
    for rid, fn in functions:
        fires = support = contradicts = 0
        for state, act, success in states:
            if fn(state, act):
                fires += 1
                if success:
                    contradicts += 1
                else:
                    support += 1
        stats[rid] = (fires, support, contradicts)
    return stats


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--transitions", type=int, default=100_000)
    p.add_argument("--rules", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--data", choices=["mars", "uniform"], default="mars", help="mars: states like an agent's run (default); uniform: independent random states, the worst case")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    rules, transitions = make_data(a.transitions, a.rules, a.seed, a.data)

    start = time.perf_counter()
    ruleset = gate_text(asp_text(rules), "<bench>")
    report = check([ruleset], transitions, explain=False)
    asp_seconds = time.perf_counter() - start

    start = time.perf_counter()
    py_stats = python_check(python_functions(rules), transitions)
    py_seconds = time.perf_counter() - start

    asp_stats = {r.id: (r.fires, r.support, r.contradicts) for r in report.rules}
    agree = asp_stats == py_stats
    result = {
        "data": a.data,
        "transitions": a.transitions,
        "rules": a.rules,
        "asp_seconds": round(asp_seconds, 3),
        "python_seconds": round(py_seconds, 3),
        "agree": agree,
        "accuracy": report.accuracy,
    }
    if a.json:
        print(json.dumps(result))
    else:
        print(f"check, {a.rules} rules x {a.transitions} transitions ({a.data} states): clingo {asp_seconds:.2f} s, Python functions {py_seconds:.2f} s, counts agree: {agree}")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
