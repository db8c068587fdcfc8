"""A synthetic rule-selection instance shaped like real rule induction.

A hidden world: ``N`` transitions, each an action (from ``actions``, drawn with uneven
frequencies) taken in a state of ``fluents`` boolean fluents (fluent ``j`` true with its own
probability in [0.25, 0.75]). Each action has 1 to 3 hidden *causes* of failure, each a
conjunction of 1 to 3 literals (a fluent or its negation); a transition fails iff one of its
action's causes holds. The prior (the current model) already knows ``known_share`` of the causes,
so the mispredicted transitions are the failures no known cause explains.

The candidates are what an inducer proposes for those failures, ``rules`` in all; every
candidate is a conjunction of the action and literals, and its fire set is computed honestly by
evaluating it on the transitions, so each property below is a consequence, not a label:

- *exact* rules: a cause itself (proposed for only some causes, as an inducer misses some);
- *specialisations*: a cause plus one or two further literals; a family of them per cause, with
  overlapping fire sets, sometimes as a complementary pair (cause and x, cause and not x), which
  together cover the cause with two rules where the largest single specialisation covers less;
- *generalisations*: a cause minus a literal: fire on successes too (noise rules);
- *laterals*: a cause with one literal swapped for another: some failures, some successes;
- *merges*: two causes of one action joined (fires where both hold);
- *noise*: an action and one or two random literals; and a few action-free rules.

The ids read as the rule: ``r_a03_f01_n05`` is ``occurs(T, a3), holds(T, f1), not holds(T, f5)``;
``size`` counts the body literals (the action literal included).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from walle_asp.selection import Candidate, SelectionProblem  # noqa: E402

Literal = tuple[int, bool]  # (fluent index, required value)
Body = tuple[int | None, tuple[Literal, ...]]  # (action index or None for any action, literals)


@dataclass(frozen=True)
class Instance:
    problem: SelectionProblem
    causes: tuple[Body, ...]
    known_causes: int
    description: str


def _rule_id(body: Body) -> str:
    action, literals = body
    parts = ["r", "any" if action is None else f"a{action:02d}"]
    parts += [f"{'f' if value else 'n'}{fluent:02d}" for fluent, value in sorted(literals)]
    return "_".join(parts)


def _normal(body: Body) -> Body | None:
    """Sorted literals; None if the body is contradictory (a fluent required both ways)."""
    action, literals = body
    literals = tuple(sorted(set(literals)))
    fluents = [f for f, _ in literals]
    if len(fluents) != len(set(fluents)):
        return None
    return action, literals


def _random_literal(rng: np.random.Generator, fluents: int, avoid: set[int]) -> Literal:
    free = [f for f in range(fluents) if f not in avoid]
    return int(rng.choice(free)), bool(rng.integers(2))


def _family(rng: np.random.Generator, cause: Body, siblings: list[Body], fluents: int, size: int) -> list[Body]:
    """About ``size`` candidate bodies an inducer would propose for the failures of ``cause``."""
    action, literals = cause
    used = {f for f, _ in literals}
    out: list[Body] = []
    if rng.random() < 0.35:
        out.append(cause)
    while len(out) < size:
        kind = rng.choice(["special", "pair", "general", "lateral", "merge"], p=[0.35, 0.2, 0.15, 0.2, 0.1])
        if kind == "special":
            extra = [_random_literal(rng, fluents, used)]
            if rng.random() < 0.3:
                extra.append(_random_literal(rng, fluents, used | {extra[0][0]}))
            out.append((action, literals + tuple(extra)))
        elif kind == "pair":
            fluent, _ = _random_literal(rng, fluents, used)
            out += [(action, literals + ((fluent, True),)), (action, literals + ((fluent, False),))]
        elif kind == "general" and len(literals) > 1:
            drop = int(rng.integers(len(literals)))
            out.append((action, literals[:drop] + literals[drop + 1 :]))
        elif kind == "lateral":
            swap = int(rng.integers(len(literals)))
            out.append((action, literals[:swap] + (_random_literal(rng, fluents, used),) + literals[swap + 1 :]))
        elif kind == "merge" and siblings:
            other = siblings[int(rng.integers(len(siblings)))]
            out.append((action, literals + other[1]))
    return out


def _noise(rng: np.random.Generator, actions: int, fluents: int) -> Body:
    action = None if rng.random() < 0.1 else int(rng.integers(actions))
    first = _random_literal(rng, fluents, set())
    literals = [first]
    if rng.random() < 0.6:
        literals.append(_random_literal(rng, fluents, {first[0]}))
    return action, tuple(literals)


def generate(
    transitions: int,
    rules: int,
    seed: int = 0,
    *,
    fluents: int = 32,
    actions: int | None = None,
    known_share: float = 0.2,
    noise_share: float = 0.25,
) -> Instance:
    """The instance for ``seed``: the same arguments always give the same problem."""
    rng = np.random.default_rng(seed)
    actions = actions or max(4, rules // 12)
    state = rng.random((transitions, fluents)) < rng.uniform(0.25, 0.75, fluents)
    action_of = rng.choice(actions, size=transitions, p=rng.dirichlet(np.full(actions, 2.0)))

    causes: list[Body] = []
    causes_of: dict[int, list[Body]] = {}
    for action in range(actions):
        for _ in range(1 + int(rng.binomial(2, 0.5))):
            width = int(rng.choice([1, 2, 3], p=[0.3, 0.5, 0.2]))
            chosen = rng.choice(fluents, size=width, replace=False)
            cause = _normal((action, tuple((int(f), bool(rng.integers(2))) for f in chosen)))
            causes.append(cause)
            causes_of.setdefault(action, []).append(cause)

    def fires(body: Body) -> np.ndarray:
        action, literals = body
        mask = np.ones(transitions, dtype=bool) if action is None else action_of == action
        for fluent, value in literals:
            mask &= state[:, fluent] == value
        return mask

    failed_mask = np.zeros(transitions, dtype=bool)
    for cause in causes:
        failed_mask |= fires(cause)
    known = [causes[i] for i in rng.permutation(len(causes))[: int(round(known_share * len(causes)))]]
    explained = np.zeros(transitions, dtype=bool)
    for cause in known:
        explained |= fires(cause)
    unknown = [c for c in causes if c not in known]

    bodies: dict[Body, None] = {}
    per_cause = max(1, int(round(rules * (1 - noise_share) / max(1, len(unknown)))))
    for cause in unknown:
        siblings = [c for c in causes_of[cause[0]] if c != cause]
        for body in _family(rng, cause, siblings, fluents, per_cause):
            if (body := _normal(body)) is not None:
                bodies.setdefault(body)
    while len(bodies) < rules:
        if (body := _normal(_noise(rng, actions, fluents))) is not None:
            bodies.setdefault(body)
    chosen_bodies = list(bodies)[:rules]

    ids = np.array([f"t{i:06d}" for i in range(transitions)], dtype=object)
    candidates = tuple(
        Candidate(_rule_id(body), frozenset(ids[fires(body)].tolist()), 1 + len(body[1])) for body in chosen_bodies
    )
    problem = SelectionProblem(
        candidates=candidates,
        failed=frozenset(ids[failed_mask].tolist()),
        succeeded=frozenset(ids[~failed_mask].tolist()),
        mispredicted=frozenset(ids[failed_mask & ~explained].tolist()),
    )
    description = (
        f"{transitions} transitions, {len(candidates)} candidates, {actions} actions, {fluents} fluents, "
        f"{len(causes)} causes ({len(known)} known to the prior), seed {seed}"
    )
    return Instance(problem, tuple(causes), len(known), description)
