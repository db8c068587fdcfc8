"""Optimal budgeted rule selection with clingo, and greedy as its baseline and its floor.

The problem: from candidate failure rules, each known by the transitions it fires on, choose at
most ``budget`` rules whose precision (failed transitions it fires on / transitions it fires on)
is at least ``min_precision``, so that the chosen rules fire on as many mispredicted transitions
as possible; among those, the fewest rules, then the fewest body literals.

Before solving, candidates that cannot change the optimum are removed, each with its reason:

- ``imprecise``: precision below the threshold (a per-rule hard constraint, so a filter);
- ``useless``: fires on no mispredicted transition (it could only add a rule);
- ``duplicate``: the same fire set as a kept rule with fewer body literals (ties: smaller id);
- ``dominated``: rule B *dominates* A when B covers every mispredicted transition A covers and
  has no more body literals; among rules covering the same transitions with the same size,
  the most precise, then the one firing on the most failures (explained or not: a make that
  failed without a furnace each time is better told by "no furnace near" than by the table it
  happened to face at one of those failures), then the smallest id, is kept. Swapping A for B
  in any answer keeps it feasible (precision was filtered first, so B meets it) and never
  worsens a priority, so an optimum survives. Precision and failures fired on are not criteria
  of the objective, so they only break ties here; requiring them would keep more candidates
  without changing the optimum.

The mispredicted transitions are then grouped by the set of kept rules that fire on them; a
group is one atom weighted by its size, which keeps grounding small. Every solve runs
``encodings/select.lp`` through the solver gateway, within one overall time limit:

1. Without the budget (``--opt-strategy=usc``: a set cover, proven at once). If that optimum
   fits the budget, it is the answer.
2. Otherwise, if the kept rules split into *parts* that share no transition (rules about
   different actions do), each part is solved for every budget it could use, from one
   grounding (the budget is an external atom), and dynamic programming shares the budget
   among the parts: exact, since every priority adds up over parts.
3. A single part: rules are *priced* instead of counted (a Lagrangian relaxation, solved like
   step 1); a priced optimum with exactly ``budget`` rules is the optimum, and every price gives
   an upper bound on coverage. If no price lands on the budget, the budgeted problem is solved
   from the best answer seen (domain heuristic towards it, its coverage as a floor).

The answer never covers less than greedy's (seeded with it, and it is the fallback), and says
whether it is proven optimal; if not, ``bound`` is the best proven upper bound on coverage.

:func:`select_rules` does the same from rule files: candidates and a prior as rule sets,
fire sets from :func:`walle_asp.consistency.fire_table`, a rule set to write back.
"""

from __future__ import annotations

import logging
import math
import re
import time
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property

import clingo
import clingo.ast

from .consistency import fire_table
from .errors import BadInputError, SolverError
from .greedy import greedy_cover
from .records import Rule, RuleSet, Transition
from .resources import encoding
from .solver import Session, Source, parse_ast

log = logging.getLogger(__name__)

ENCODING = "select.lp"
# Measured with benchmarks/select.py --compare: without a binding budget (and with rules priced)
# the problem is a set cover, which core-guided search proves at once; with a budget it is a
# maximum coverage problem, where core-guided search stalls (its cores span the budget) and
# model-improving search does best on the many small solves of a part.
LOOSE_ARGS = ("--opt-strategy=usc",)
BUDGETED_ARGS = ("--opt-strategy=bb,hier", "--heuristic=Domain")
PRECISION_DENOMINATOR = 1000  # min_precision is read to the nearest 1/1000: the encoding's tau/tau_scale

_CONSTANT = re.compile(r"^_*[a-z][A-Za-z0-9_']*$")


@dataclass(frozen=True)
class Candidate:
    """A candidate failure rule: its id, the transitions it fires on, its number of body literals."""

    id: str
    fires: frozenset[str]
    size: int


@dataclass(frozen=True)
class SelectionProblem:
    """Candidates and the observed outcomes; ``mispredicted`` are the failures to explain."""

    candidates: tuple[Candidate, ...]
    failed: frozenset[str]
    succeeded: frozenset[str]
    mispredicted: frozenset[str]

    def __post_init__(self) -> None:
        _validate(self)

    def precision(self, candidate: Candidate) -> Fraction | None:
        """Failed transitions it fires on over all it fires on; None if it fires on none."""
        if not candidate.fires:
            return None
        return Fraction(len(candidate.fires & self.failed), len(candidate.fires))


@dataclass(frozen=True)
class Removal:
    """A candidate left out before solving: why, and the kept rule that stands in for it."""

    id: str
    reason: str
    by: str | None = None


@dataclass(frozen=True)
class SelectionResult:
    selected: tuple[str, ...]
    covered: int
    mispredicted: int
    optimal: bool  # proven on every priority: coverage, then fewest rules, then fewest literals
    bound: int  # no selection within the budget covers more
    seconds: float
    greedy_selected: tuple[str, ...]
    greedy_covered: int
    removed: tuple[Removal, ...] = ()
    coverable: int = 0
    kept: int = 0
    groups: int = 0
    parts: int = 1
    method: str = "clingo"
    solve_seconds: float = 0.0
    ground_seconds: float = 0.0

    @property
    def coverage_optimal(self) -> bool:
        """The coverage is proven maximal (fewer rules or literals may still be possible)."""
        return self.optimal or self.covered >= self.bound

    def as_json(self) -> dict:
        return {
            "selected": list(self.selected),
            "covered": self.covered,
            "mispredicted": self.mispredicted,
            "optimal": self.optimal,
            "coverage_optimal": self.coverage_optimal,
            "bound": self.bound,
            "seconds": round(self.seconds, 4),
            "greedy_selected": list(self.greedy_selected),
            "greedy_covered": self.greedy_covered,
            "coverable": self.coverable,
            "candidates_kept": self.kept,
            "groups": self.groups,
            "parts": self.parts,
            "method": self.method,
            "removed": [{"id": r.id, "reason": r.reason, "by": r.by} for r in self.removed],
        }


# ---------------------------------------------------------------- input checks


def _validate(problem: SelectionProblem) -> None:
    where = "selection problem"
    both = problem.failed & problem.succeeded
    if both:
        raise BadInputError(f"{where}: transition {min(both)!r} is both failed and succeeded")
    stray = problem.mispredicted - problem.failed
    if stray:
        raise BadInputError(f"{where}: mispredicted transition {min(stray)!r} is not a failed transition (only failures can be explained by a failure rule)")
    known = problem.failed | problem.succeeded
    seen: set[str] = set()
    for candidate in problem.candidates:
        if not isinstance(candidate, Candidate):
            raise BadInputError(f"{where}: expected Candidate objects, got {type(candidate).__name__}")
        if candidate.id in seen:
            raise BadInputError(f"{where}: candidate id {candidate.id!r} appears more than once")
        seen.add(candidate.id)
        if not isinstance(candidate.size, int) or candidate.size < 0:
            raise BadInputError(f"{where}: candidate {candidate.id!r}: size must be a whole number >= 0 (body literals), got {candidate.size!r}")
        if not candidate.fires <= known:
            unknown = min(candidate.fires - known)
            raise BadInputError(f"{where}: candidate {candidate.id!r} fires on {unknown!r}, which is neither a failed nor a succeeded transition")


def _check_budget(budget: int | None) -> None:
    if budget is not None and (isinstance(budget, bool) or not isinstance(budget, int) or budget < 0):
        raise BadInputError(f"budget: expected a whole number >= 0 or None (no limit), got {budget!r}")


def precision_threshold(min_precision: float) -> Fraction:
    """``min_precision`` as the fraction the encoding uses (denominator at most 1000)."""
    if isinstance(min_precision, bool) or not isinstance(min_precision, (int, float, Fraction)) or not 0 <= min_precision <= 1:
        raise BadInputError(f"min_precision: expected a number from 0 to 1, got {min_precision!r}")
    return Fraction(str(min_precision)).limit_denominator(PRECISION_DENOMINATOR)


# ---------------------------------------------------------------- reduction and grouping


@dataclass
class Reduced:
    """The problem after removal and grouping, and the greedy baseline's input."""

    kept: list[Candidate]
    kept_groups: dict[str, list[int]]  # kept rule -> the coarse groups it covers
    group_weights: list[int]
    removed: list[Removal]
    stands_for: dict[str, str]  # removed duplicate / dominated rule -> the kept rule replacing it
    feasible: list[Candidate]  # every precise, useful candidate (greedy's input)
    feasible_groups: list[frozenset[int]]  # fine groups each feasible candidate covers
    fine_weights: list[int]
    precision: dict[str, Fraction] = field(default_factory=dict)
    failed_hits: dict[str, int] = field(default_factory=dict)

    @property
    def coverable(self) -> int:
        return sum(self.group_weights)

    @cached_property
    def sizes(self) -> dict[str, int]:
        return {c.id: c.size for c in self.kept}


def reduce_problem(problem: SelectionProblem, threshold: Fraction) -> Reduced:
    """Filter, deduplicate, remove dominated candidates and group the mispredicted transitions."""
    removed: list[Removal] = []
    precision: dict[str, Fraction] = {}
    failed_hits: dict[str, int] = {}
    feasible: list[Candidate] = []
    for candidate in sorted(problem.candidates, key=lambda c: c.id):
        value = problem.precision(candidate)
        if value is not None and value < threshold:
            removed.append(Removal(candidate.id, "imprecise"))
        elif value is None or not candidate.fires & problem.mispredicted:
            removed.append(Removal(candidate.id, "useless"))
        else:
            precision[candidate.id] = value
            failed_hits[candidate.id] = len(candidate.fires & problem.failed)
            feasible.append(candidate)

    by_fires: dict[frozenset[str], Candidate] = {}
    stands_for: dict[str, str] = {}
    for candidate in sorted(feasible, key=lambda c: (c.size, c.id)):
        first = by_fires.setdefault(candidate.fires, candidate)
        if first is not candidate:
            removed.append(Removal(candidate.id, "duplicate", first.id))
            stands_for[candidate.id] = first.id
    distinct = sorted(by_fires.values(), key=lambda c: c.id)

    signatures, fine_weights, fine_of = _group(distinct, problem.mispredicted)
    masks = {c.id: _mask(fine_of[c.id]) for c in distinct}
    order = sorted(distinct, key=lambda c: (-len(fine_of[c.id]), c.size, -precision[c.id], -failed_hits[c.id], c.id))
    kept: list[Candidate] = []
    kept_with_group: dict[int, list[Candidate]] = defaultdict(list)
    for candidate in order:
        mask = masks[candidate.id]
        rarest = min(fine_of[candidate.id], key=lambda g: len(kept_with_group[g]))
        beater = next((b for b in kept_with_group[rarest] if masks[b.id] & mask == mask and b.size <= candidate.size), None)
        if beater is not None:
            removed.append(Removal(candidate.id, "dominated", beater.id))
            stands_for[candidate.id] = beater.id
            continue
        kept.append(candidate)
        for g in fine_of[candidate.id]:
            kept_with_group[g].append(candidate)
    for name, target in stands_for.items():
        while target in stands_for:
            target = stands_for[target]
        stands_for[name] = target

    kept.sort(key=lambda c: c.id)
    kept_index = {c.id: i for i, c in enumerate(kept)}
    distinct_ids = [c.id for c in distinct]
    coarse: dict[tuple[int, ...], int] = {}
    group_weights: list[int] = []
    kept_groups: dict[str, list[int]] = {c.id: [] for c in kept}
    for signature, weight in zip(signatures, fine_weights):
        key = tuple(sorted(kept_index[distinct_ids[i]] for i in signature if distinct_ids[i] in kept_index))
        g = coarse.get(key)
        if g is None:
            g = coarse[key] = len(group_weights)
            group_weights.append(0)
            for i in key:
                kept_groups[kept[i].id].append(g)
        group_weights[g] += weight

    duplicate_of = {r.id: r.by for r in removed if r.reason == "duplicate"}
    feasible_groups = [frozenset(fine_of[duplicate_of.get(c.id, c.id)]) for c in feasible]
    removed.sort(key=lambda r: r.id)
    log.info(
        "selection: %d candidates, %d feasible, %d kept; %d mispredicted in %d groups (%d before removal)",
        len(problem.candidates), len(feasible), len(kept), len(problem.mispredicted), len(group_weights), len(fine_weights),
    )
    return Reduced(kept, kept_groups, group_weights, removed, stands_for, feasible, feasible_groups, fine_weights, precision, failed_hits)


def _group(candidates: Sequence[Candidate], mispredicted: frozenset[str]) -> tuple[list[tuple[int, ...]], list[int], dict[str, list[int]]]:
    """Group the mispredicted transitions by the candidates that fire on them."""
    firing: dict[str, list[int]] = defaultdict(list)
    for i, candidate in enumerate(candidates):
        for transition in candidate.fires & mispredicted:
            firing[transition].append(i)
    index: dict[tuple[int, ...], int] = {}
    signatures: list[tuple[int, ...]] = []
    weights: list[int] = []
    groups_of: dict[str, list[int]] = {c.id: [] for c in candidates}
    for transition in sorted(firing):
        signature = tuple(firing[transition])
        g = index.get(signature)
        if g is None:
            g = index[signature] = len(signatures)
            signatures.append(signature)
            weights.append(0)
            for i in signature:
                groups_of[candidates[i].id].append(g)
        weights[g] += 1
    return signatures, weights, groups_of


def _mask(groups: Sequence[int]) -> int:
    mask = 0
    for g in groups:
        mask |= 1 << g
    return mask


# ---------------------------------------------------------------- greedy


def _greedy_ids(reduced: Reduced, budget: int | None) -> tuple[list[str], int]:
    feasible = reduced.feasible
    taken = greedy_cover(reduced.feasible_groups, reduced.fine_weights, [c.size for c in feasible], [c.id for c in feasible], budget)
    covered = set().union(*(reduced.feasible_groups[i] for i in taken)) if taken else set()
    return sorted(feasible[i].id for i in taken), sum(reduced.fine_weights[g] for g in covered)


def greedy(problem: SelectionProblem, budget: int | None, min_precision: float = 1.0) -> SelectionResult:
    """WALL-E's greedy selection (maximum marginal coverage) on the precise candidates."""
    start = time.perf_counter()
    _check_budget(budget)
    reduced = reduce_problem(problem, precision_threshold(min_precision))
    ids, covered = _greedy_ids(reduced, budget)
    return SelectionResult(
        selected=tuple(ids),
        covered=covered,
        mispredicted=len(problem.mispredicted),
        optimal=False,
        bound=_coverage_bound(reduced, budget),
        seconds=time.perf_counter() - start,
        greedy_selected=tuple(ids),
        greedy_covered=covered,
        removed=tuple(reduced.removed),
        coverable=reduced.coverable,
        kept=len(reduced.kept),
        groups=len(reduced.group_weights),
        method="greedy",
    )


# ---------------------------------------------------------------- exact


@dataclass(frozen=True)
class _Answer:
    ids: tuple[str, ...]
    covered: int
    literals: int
    proven: bool

    @property
    def key(self) -> tuple[int, int, int]:
        """The objective, best largest: coverage, then fewer rules, then fewer body literals."""
        return (self.covered, -len(self.ids), -self.literals)


_NOTHING = _Answer((), 0, 0, True)


def _term(rule_id: str) -> str:
    return str(clingo.Function(rule_id) if _CONSTANT.match(rule_id) else clingo.String(rule_id))


def selection_facts(reduced: Reduced, rules: Sequence[Candidate] | None = None, seed: Sequence[str] = ()) -> str:
    """The facts ``encodings/select.lp`` reads, for ``rules`` (default: every kept rule), sorted."""
    rules = reduced.kept if rules is None else rules
    lines = []
    groups: set[int] = set()
    for candidate in rules:
        term = _term(candidate.id)
        failed = reduced.failed_hits[candidate.id]
        line = [f"candidate({term},{candidate.size}).", f"fires_on({term},{failed},{len(candidate.fires) - failed})."]
        line += [f"covers({term},{g})." for g in reduced.kept_groups[candidate.id]]
        lines.append(" ".join(line))
        groups.update(reduced.kept_groups[candidate.id])
    lines += [f"group({g},{reduced.group_weights[g]})." for g in sorted(groups)]
    lines += [f"seed({_term(rule_id)})." for rule_id in sorted(seed)]
    return "\n".join(lines) + "\n"


def _answer(reduced: Reduced, ids: Sequence[str], proven: bool) -> _Answer:
    return _Answer(tuple(sorted(ids)), _covered(reduced, ids), sum(reduced.sizes[i] for i in ids), proven)


def _covered(reduced: Reduced, ids: Sequence[str]) -> int:
    groups = set().union(*(reduced.kept_groups[i] for i in ids)) if ids else set()
    return sum(reduced.group_weights[g] for g in groups)


def _weight(reduced: Reduced, rules: Sequence[Candidate]) -> int:
    return _covered(reduced, [c.id for c in rules])


class _Search:
    """One grounded clingo session of ``select.lp`` on some kept rules.

    With ``limits`` > 0 the budget is an external atom ``limit(K)`` (K in 1..limits), switched on
    for one K before each solve, so that one grounding answers every budget of a part.
    """

    def __init__(self, reduced: Reduced, rules: Sequence[Candidate], threshold: Fraction, args: Sequence[str], *, budget: int | None = None, seed: Sequence[str] = (), floor: int = 0, limits: int = 0, price: Fraction = Fraction(0)):
        self.reduced = reduced
        self.limits = limits
        self.weight = _weight(reduced, rules)
        self.names = {_term(c.id): c.id for c in rules}
        self.session = Session(
            [
                *args,
                "-c", f"budget={-1 if budget is None else budget}",
                "-c", f"tau={threshold.numerator}",
                "-c", f"tau_scale={threshold.denominator}",
                "-c", f"at_least={floor}",
                "-c", f"rule_cost={price.numerator}",
                "-c", f"cost_scale={price.denominator}",
            ]
        )
        self.session.add(Source.from_file(encoding(ENCODING)))
        self.session.add(Source("<selection facts>", selection_facts(reduced, rules, seed)))
        if limits:
            self.session.add(Source("<budget limits>", f"#external limit(1..{limits})."))
        self.session.ground()
        self.ground_seconds = self.session.ground_seconds
        self.solve_seconds = 0.0

    def solve(self, timeout: float, limit: int | None = None) -> tuple[_Answer | None, int]:
        """The best answer found within ``timeout`` (None if none) and an upper bound on its coverage."""
        for k in range(1, self.limits + 1):
            self.session.control.assign_external(clingo.Function("limit", [clingo.Number(k)]), k == limit)
        outcome = self.session.solve(timeout=max(timeout, 1e-3), partial_ok=True)
        self.solve_seconds += outcome.seconds
        if outcome.satisfiable is False:
            raise SolverError("selection: select.lp found no answer, not even the empty or greedy one; its facts or parameters are inconsistent")
        if not outcome.models:
            return None, self._solver_bound()
        ids = [self.names[str(atom.arguments[0])] for atom in outcome.models[-1] if atom.name == "selected"]
        # Optimisation stops on its own only once the optimum is proven (an empty objective included).
        proven = bool(outcome.satisfiable) and not outcome.timed_out
        answer = _answer(self.reduced, ids, proven)
        return answer, answer.covered if proven else self._solver_bound()

    def _solver_bound(self) -> int:
        """Coverage the solver has not ruled out: the weight minus its lower bound on the uncovered."""
        try:
            lower = self.session.control.statistics["summary"]["lower"]
        except (KeyError, RuntimeError):
            return self.weight
        return self.weight - int(lower[0]) if lower else self.weight


def components(reduced: Reduced) -> list[list[Candidate]]:
    """The kept rules split into parts that share no group (so no transition), each sorted by id."""
    parent = {c.id: c.id for c in reduced.kept}

    def root(name: str) -> str:
        while parent[name] != name:
            parent[name] = parent[parent[name]]
            name = parent[name]
        return name

    first_of_group: dict[int, str] = {}
    for candidate in reduced.kept:
        for g in reduced.kept_groups[candidate.id]:
            other = first_of_group.setdefault(g, candidate.id)
            parent[root(candidate.id)] = root(other)
    parts: dict[str, list[Candidate]] = defaultdict(list)
    for candidate in reduced.kept:
        parts[root(candidate.id)].append(candidate)
    return sorted(parts.values(), key=lambda part: (len(part), part[0].id))


def _best_split(values: Sequence[Sequence[int]], budget: int) -> tuple[list[int], int]:
    """How many rules each part gets: maximise the summed value with at most ``budget`` in all.

    ``values[p][k]`` is part ``p``'s best value with at most ``k`` rules (k from 0).
    """
    best = [0] * (budget + 1)
    choices: list[list[int]] = []
    for table in values:
        merged, chosen = [], []
        for b in range(budget + 1):
            top, top_k = best[b] + table[0], 0
            for k in range(1, min(b, len(table) - 1) + 1):
                total = best[b - k] + table[k]
                if total > top:
                    top, top_k = total, k
            merged.append(top)
            chosen.append(top_k)
        best = merged
        choices.append(chosen)
    split, b = [0] * len(values), budget
    for p in range(len(values) - 1, -1, -1):
        split[p] = choices[p][b]
        b -= split[p]
    return split, best[budget]


def _packed(answer: _Answer, scale: int) -> int:
    """The objective as one number, ordered as ``answer.key`` while sums stay below ``scale``."""
    covered, rules, literals = answer.key
    return (covered * scale + rules) * scale + literals


@dataclass
class _Outcome:
    answer: _Answer | None
    bound: int
    ground_seconds: float = 0.0
    solve_seconds: float = 0.0
    parts: int = 1

    def add_times(self, search: "_Search | _Outcome") -> None:
        self.ground_seconds += search.ground_seconds
        self.solve_seconds += search.solve_seconds


def _solve_whole(reduced: Reduced, threshold: Fraction, budget: int | None, seed: Sequence[str], floor: int, deadline: float, args: Sequence[str]) -> _Outcome:
    search = _Search(reduced, reduced.kept, threshold, args, budget=budget, seed=seed, floor=floor)
    answer, bound = search.solve(deadline - time.perf_counter())
    outcome = _Outcome(answer, bound)
    outcome.add_times(search)
    return outcome


def _part_profile(reduced: Reduced, part: list[Candidate], threshold: Fraction, most: int, unlimited: _Answer | None, deadline: float, args: Sequence[str], outcome: _Outcome) -> tuple[list[_Answer], list[int]]:
    """The part's best answer and a coverage bound for each budget 0..``most``.

    ``unlimited`` is the part's proven optimum without a budget, if known: a budget of its size
    or more cannot do better, so those budgets are not solved.
    """
    weight = _weight(reduced, part)
    lower, upper = [_NOTHING], [0]
    search: _Search | None = None
    for k in range(1, most + 1):
        previous = lower[-1]
        if unlimited is not None and k >= len(unlimited.ids):
            lower.append(unlimited)
            upper.append(unlimited.covered)
            continue
        if previous.proven and previous.covered == weight:
            lower.append(previous)
            upper.append(weight)
            continue
        remaining = deadline - time.perf_counter()
        if remaining <= 0:
            lower.append(_Answer(previous.ids, previous.covered, previous.literals, False))
            upper.append(weight)
            continue
        if search is None:
            search = _Search(reduced, part, threshold, args, limits=most)
        found, bound = search.solve(remaining, limit=k)
        if found is not None and found.proven:
            lower.append(found)
        else:
            better = found if found is not None and found.key > previous.key else previous
            lower.append(_Answer(better.ids, better.covered, better.literals, False))
        upper.append(bound)
    if search is not None:
        outcome.add_times(search)
    return lower, upper


def _solve_by_parts(reduced: Reduced, parts: list[list[Candidate]], threshold: Fraction, budget: int, unlimited: _Answer | None, deadline: float, args: Sequence[str]) -> _Outcome:
    """Each part's best answer for every budget up to ``budget`` (clingo), then the best split."""
    outcome = _Outcome(None, 0, parts=len(parts))
    lowers: list[list[_Answer]] = []
    uppers: list[list[int]] = []
    for part in parts:
        ids = {c.id for c in part}
        own = _answer(reduced, [i for i in unlimited.ids if i in ids], True) if unlimited is not None else None
        lower, upper = _part_profile(reduced, part, threshold, min(budget, len(part)), own, deadline, args, outcome)
        lowers.append(lower)
        uppers.append(upper)
    scale = 1 + len(reduced.kept) + sum(c.size for c in reduced.kept)
    split, _ = _best_split([[_packed(a, scale) for a in lower] for lower in lowers], budget)
    chosen = [lowers[p][k] for p, k in enumerate(split)]
    outcome.answer = _answer(reduced, [i for a in chosen for i in a.ids], all(a.proven for lower in lowers for a in lower))
    outcome.bound = _best_split(uppers, budget)[1]
    return outcome


def _priced_bound(answer: _Answer, price: Fraction, budget: int) -> int:
    """The Lagrangian bound: no answer with at most ``budget`` rules covers more.

    ``answer`` maximises coverage minus ``price`` per rule; any answer S within the budget has
    cov(S) <= cov(S) - price * |S| + price * budget <= that maximum + price * budget.
    """
    return math.floor(answer.covered - price * len(answer.ids) + price * budget)


def _solve_priced(reduced: Reduced, threshold: Fraction, budget: int, unlimited: _Answer, deadline: float, args: Sequence[str]) -> _Outcome:
    """Price rules instead of counting them: the best answer within the budget seen, and a bound.

    Between an answer over the budget and one within it, the next price makes both equally
    good; a priced optimum with exactly ``budget`` rules is the budget's optimum. Stops when no
    answer beats the two at their price: the bound is then the best this method proves.
    """
    outcome = _Outcome(None, reduced.coverable)
    over, under = unlimited, _NOTHING
    while time.perf_counter() < deadline:
        price = Fraction(over.covered - under.covered, len(over.ids) - len(under.ids))
        search = _Search(reduced, reduced.kept, threshold, args, price=price)
        found, _ = search.solve(deadline - time.perf_counter())
        outcome.add_times(search)
        if found is None or not found.proven:
            break
        outcome.bound = min(outcome.bound, _priced_bound(found, price, budget))
        if len(found.ids) <= budget and (outcome.answer is None or found.key > outcome.answer.key):
            outcome.answer = _Answer(found.ids, found.covered, found.literals, len(found.ids) == budget)
        if len(found.ids) == budget or found.covered - price * len(found.ids) <= under.covered - price * len(under.ids):
            break
        if len(found.ids) > budget:
            over = found
        else:
            under = found
    return outcome


def _solve_budgeted(reduced: Reduced, threshold: Fraction, budget: int, unlimited: _Answer | None, seed: Sequence[str], floor: int, deadline: float, loose_args: Sequence[str], budgeted_args: Sequence[str]) -> _Outcome:
    """One part with a binding budget: priced solves first, then the budget itself from the best seen."""
    priced = _solve_priced(reduced, threshold, budget, unlimited, deadline, loose_args) if unlimited is not None else _Outcome(None, reduced.coverable)
    if priced.answer is not None and priced.answer.proven:
        return priced
    if priced.answer is not None and priced.answer.covered > floor:
        floor, seed = priced.answer.covered, priced.answer.ids
    exact = _solve_whole(reduced, threshold, budget, seed, floor, deadline, budgeted_args)
    exact.add_times(priced)
    if exact.answer is None or (priced.answer is not None and priced.answer.key > exact.answer.key):
        exact.answer = priced.answer
    exact.bound = min(exact.bound, priced.bound)
    return exact


def _coverage_bound(reduced: Reduced, budget: int | None) -> int:
    """An upper bound on coverage: every coverable transition, or the ``budget`` largest rules."""
    if budget is None or budget >= len(reduced.kept):
        return reduced.coverable
    sizes = sorted((sum(reduced.group_weights[g] for g in reduced.kept_groups[c.id]) for c in reduced.kept), reverse=True)
    return min(reduced.coverable, sum(sizes[:budget]))


def select(
    problem: SelectionProblem,
    budget: int | None,
    min_precision: float = 1.0,
    timeout: float = 10.0,
    *,
    loose_args: Sequence[str] = LOOSE_ARGS,
    budgeted_args: Sequence[str] = BUDGETED_ARGS,
    decompose: bool = True,
) -> SelectionResult:
    """The optimal selection, or (after ``timeout`` seconds of search) the best found and a bound.

    ``budget`` None means no limit on the number of rules. Never covers less than :func:`greedy`.

    ``timeout`` bounds all solving together. The steps are the module's: the problem without the
    budget (``loose_args``); then by parts (``budgeted_args`` for each part's solves); or, for
    one part (or ``decompose=False``), priced rules (``loose_args``) and then the budgeted
    problem itself (``budgeted_args``).
    """
    start = time.perf_counter()
    _check_budget(budget)
    if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not timeout > 0:
        raise BadInputError(f"timeout: expected a number of seconds > 0, got {timeout!r}")
    threshold = precision_threshold(min_precision)
    reduced = reduce_problem(problem, threshold)
    greedy_ids, greedy_covered = _greedy_ids(reduced, budget)
    seed = sorted({reduced.stands_for.get(i, i) for i in greedy_ids})
    deadline = time.perf_counter() + timeout

    outcome = _solve_whole(reduced, threshold, None, seed, greedy_covered if budget is None else 0, deadline, loose_args)
    unlimited = outcome.answer if outcome.answer is not None and outcome.answer.proven else None
    if budget is not None and (unlimited is None or len(unlimited.ids) > budget):
        loose = outcome
        parts = components(reduced) if decompose else []
        if len(parts) > 1:
            outcome = _solve_by_parts(reduced, parts, threshold, budget, unlimited, deadline, budgeted_args)
        else:
            outcome = _solve_budgeted(reduced, threshold, budget, unlimited, seed, greedy_covered, deadline, loose_args, budgeted_args)
        outcome.ground_seconds += loose.ground_seconds
        outcome.solve_seconds += loose.solve_seconds

    answer, method = outcome.answer, "clingo"
    fallback = _answer(reduced, seed, False)
    if answer is None or answer.key < fallback.key:
        answer, method = fallback, "greedy"
    optimal = answer.proven and method == "clingo"
    bound = answer.covered if optimal else min(_coverage_bound(reduced, budget), outcome.bound)
    seconds = time.perf_counter() - start
    log.info(
        "selection: %d rules cover %d of %d (greedy %d); %s in %.3f s",
        len(answer.ids), answer.covered, len(problem.mispredicted), greedy_covered, "optimal" if optimal else f"bound {bound}", seconds,
    )
    return SelectionResult(
        selected=answer.ids,
        covered=answer.covered,
        mispredicted=len(problem.mispredicted),
        optimal=optimal,
        bound=bound,
        seconds=seconds,
        greedy_selected=tuple(greedy_ids),
        greedy_covered=greedy_covered,
        removed=tuple(reduced.removed),
        coverable=reduced.coverable,
        kept=len(reduced.kept),
        groups=len(reduced.group_weights),
        parts=outcome.parts,
        method=method,
        solve_seconds=outcome.solve_seconds,
        ground_seconds=outcome.ground_seconds,
    )


# ---------------------------------------------------------------- rule files in, rule set out


@dataclass(frozen=True)
class RuleSelection:
    """A selection made from rule sets: the result, and the rule set to write."""

    result: SelectionResult
    ruleset: RuleSet
    selected_rules: tuple[Rule, ...]
    prior_kept: tuple[str, ...]
    prior_dropped: tuple[str, ...]
    stochastic: int  # failures the world drew at random, never counted as mispredicted


def _body_predicates(clause: str, name: str) -> tuple[int, set[tuple[str, int]]]:
    """The number of body literals of ``clause`` (all its rules) and the predicates they read."""
    literals = 0
    used: set[tuple[str, int]] = set()

    def walk(node: clingo.ast.AST) -> None:
        if node.ast_type == clingo.ast.ASTType.SymbolicAtom and node.symbol.ast_type == clingo.ast.ASTType.Function:
            used.add((node.symbol.name, len(node.symbol.arguments)))
        for key in node.child_keys:
            child = getattr(node, key)
            for item in child if isinstance(child, Sequence) else [child]:
                if isinstance(item, clingo.ast.AST):
                    walk(item)

    def visit(statement: clingo.ast.AST) -> None:
        nonlocal literals
        if statement.ast_type == clingo.ast.ASTType.Rule:
            literals += len(statement.body)
            for element in statement.body:
                walk(element)

    parse_ast(Source(name, clause), visit)
    return literals, used


def _auxiliaries_used(rules: Sequence[Rule], available: Sequence[Rule]) -> list[Rule]:
    """The auxiliary definitions in ``available`` that ``rules`` read, directly or through others."""
    by_signature = {}
    for rule in available:
        if rule.kind == "aux":
            predicate, arity = rule.id.rsplit("/", 1)
            by_signature[(predicate, int(arity))] = rule
    needed: dict[str, Rule] = {}
    pending = list(rules)
    while pending:
        rule = pending.pop()
        for signature in _body_predicates(rule.clause, rule.id)[1]:
            aux = by_signature.get(signature)
            if aux is not None and aux.id not in needed:
                needed[aux.id] = aux
                pending.append(aux)
    return sorted(needed.values(), key=lambda r: r.id)


def select_rules(
    candidates: RuleSet,
    transitions: Sequence[Transition],
    *,
    prior: RuleSet | None = None,
    budget: int | None,
    min_precision: float = 1.0,
    timeout: float = 10.0,
    sources: Sequence[str] = (),
) -> RuleSelection:
    """Select among the failure rules of ``candidates`` on ``transitions``, given the ``prior``.

    The prior keeps its failure rules whose precision reaches ``min_precision``; the failures it
    then misses, except those the world drew at random, are the mispredicted transitions.
    """
    threshold = precision_threshold(min_precision)
    prior_rules = list(prior.rules) if prior is not None else []
    clash = sorted({r.id for r in prior_rules if r.kind != "aux"} & {r.id for r in candidates.rules if r.kind != "aux"})
    if clash:
        raise BadInputError(f"{candidates.path or 'candidates'}: rule {clash[0]!r} is also in the prior {prior.path or ''}".rstrip())
    table = fire_table([prior, candidates] if prior is not None else [candidates], transitions)
    failed = frozenset(t.id for t in transitions if not t.success)
    succeeded = frozenset(t.id for t in transitions if t.success)

    def precise(rule_id: str) -> bool:
        fires = table.fires.get(rule_id, frozenset())
        return not fires or Fraction(len(fires & failed), len(fires)) >= threshold

    prior_failure = [r.id for r in prior_rules if r.kind == "fail"]
    prior_kept = tuple(sorted(i for i in prior_failure if precise(i)))
    prior_dropped = tuple(sorted(i for i in prior_failure if not precise(i)))
    explained = frozenset().union(*(table.fires.get(i, frozenset()) for i in prior_kept))
    random_failures = {t.id for t in transitions if not t.success and t.stochastic}
    mispredicted = failed - explained - random_failures

    failure_rules = [r for r in candidates.rules if r.kind == "fail"]
    skipped = [r.id for r in candidates.rules if r.kind in ("effect", "may")]
    if skipped:
        log.warning("select: %d effect rule(s) in %s are not failure rules and are left out: %s", len(skipped), candidates.path or "the candidates", ", ".join(skipped))
    problem = SelectionProblem(
        candidates=tuple(Candidate(r.id, table.fires.get(r.id, frozenset()), _body_predicates(r.clause, r.id)[0]) for r in failure_rules),
        failed=failed,
        succeeded=succeeded,
        mispredicted=frozenset(mispredicted),
    )
    result = select(problem, budget, min_precision, timeout)

    chosen = set(result.selected)
    selected_rules = []
    for rule in failure_rules:
        if rule.id in chosen:
            fires = table.fires.get(rule.id, frozenset())
            stats = {"support": len(fires & failed), "contradicts": len(fires & succeeded), "covers": len(fires & mispredicted)}
            selected_rules.append(rule.model_copy(update={"provenance": rule.provenance.model_copy(update=stats)}))
    kept_prior = [r for r in prior_rules if r.id not in prior_dropped]
    kept_ids = {r.id for r in kept_prior}
    auxiliaries = [r for r in _auxiliaries_used(selected_rules, candidates.rules) if r.id not in kept_ids]
    precision_text = "" if threshold == 1 else f", min precision {min_precision:g}"
    header = candidates.header.model_copy(
        update={
            "title": f"{len(selected_rules)} of {len(failure_rules)} candidate rules selected by walle-asp select (budget {'none' if budget is None else budget}{precision_text}), covering {result.covered} of {result.mispredicted} mispredicted transitions{'' if result.optimal else ' (optimum not proven)'}",
            "source": tuple(sources) or candidates.header.source,
        }
    )
    ruleset = RuleSet(header=header, rules=tuple(kept_prior + auxiliaries + selected_rules))
    return RuleSelection(result, ruleset, tuple(selected_rules), prior_kept, prior_dropped, len(random_failures))
