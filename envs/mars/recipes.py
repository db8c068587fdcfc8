"""What a place or make goal needs through a world's tech tree, and what it is expected to cost.

A goal is ``("make", tool)`` or ``("place", thing)``. Its *demand* is the items its action uses
plus, for a make, what the stations it needs cost when they are not already standing. Each item
short of the demand comes from its cheapest source: a material whose collecting yields it (a
chance entry counts at its expectation, so a sapling at p 0.1 takes ten collects) together with the
tools that collecting requires, themselves goals; or, for a tool, making it. A tool's goal is
costed on its own, stations included, so an estimate can only err high when goals share stations.

Costs are in primitive steps. What one material costs to collect is the caller's: the explorer
reads it off its map memory, the generator off a sample map. A :data:`CollectCost` answers
``(once, each)`` for a material, the steps to first reach it and the steps of every collect, or
``None`` when the material cannot be had.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from .world import World

CollectCost = Callable[[str], "tuple[float, float] | None"]
Goal = tuple[str, str]
MAX_DEPTH = 4
ACTION_STEPS = 1


@dataclass(frozen=True)
class Source:
    """Collecting ``material`` gives the item, ``per_item`` collects per item on average."""

    material: str
    per_item: float
    requires: tuple[tuple[str, int], ...]


@dataclass(frozen=True)
class Estimate:
    goal: Goal
    cost: float
    demand: tuple[tuple[str, int], ...]
    """Items to hold before the goal's action (and its stations' placing), in a fixed order."""
    stations: tuple[str, ...]
    """Stations a make still has to place (in the order its rule lists them)."""


def sources(world: World, item: str) -> list[Source]:
    """Every material whose collecting can give ``item``, in the world's order."""
    out = []
    for material, rule in world.collect.items():
        amount = rule.receive.get(item)
        if amount is None:
            continue
        expected = amount if isinstance(amount, int) else amount.amount * amount.probability
        if expected > 0:
            out.append(Source(material, 1.0 / expected, tuple(sorted(rule.require.items()))))
    return out


def demand_of(world: World, goal: Goal, standing: frozenset[str] = frozenset()) -> tuple[Counter, tuple[str, ...]]:
    """The items ``goal`` uses, with those of the stations not in ``standing``, and those stations."""
    kind, name = goal
    rule = world.make[name] if kind == "make" else world.place[name]
    demand = Counter(rule.uses)
    stations: tuple[str, ...] = ()
    if kind == "make":
        stations = tuple(s for s in rule.nearby if s not in standing)
        for station in stations:
            place = world.place.get(station)
            if place is None:
                continue
            demand.update(place.uses)
    return demand, stations


def estimate(
    world: World,
    goal: Goal,
    collect_cost: CollectCost,
    have: Mapping[str, int] | None = None,
    standing: frozenset[str] = frozenset(),
    _visiting: frozenset[Goal] = frozenset(),
) -> Estimate | None:
    """The expected cost of ``goal`` from inventory ``have`` (None: it cannot be reached).

    ``standing``: stations that can be used where they stand. A make whose station cannot be
    placed (no place rule) and is not standing cannot be reached.
    """
    have = dict(have or {})
    if goal in _visiting or len(_visiting) > MAX_DEPTH:
        return None
    visiting = _visiting | {goal}
    demand, stations = demand_of(world, goal, standing)
    if any(s not in world.place for s in stations):
        return None
    cost = float(ACTION_STEPS * (1 + len(stations)))
    tools_planned: set[str] = set()
    for item, amount in sorted(demand.items()):
        short = amount - have.get(item, 0)
        if short <= 0:
            continue
        best = item_cost(world, item, short, collect_cost, have, standing, visiting, tools_planned)
        if best is None:
            return None
        cost += best[0]
        tools_planned.update(best[1])
    return Estimate(goal, cost, tuple(sorted(demand.items())), stations)


def item_cost(
    world: World,
    item: str,
    amount: int,
    collect_cost: CollectCost,
    have: Mapping[str, int],
    standing: frozenset[str] = frozenset(),
    visiting: frozenset[Goal] = frozenset(),
    tools_planned: set[str] | frozenset[str] = frozenset(),
) -> tuple[float, tuple[str, ...], Source | None] | None:
    """The cheapest way to gain ``amount`` of ``item``: (cost, tools it makes first, the source;
    None when the item is a tool made directly); None if there is none."""
    best: tuple[float, tuple[str, ...], Source | None] | None = None
    for source in sources(world, item):
        reach = collect_cost(source.material)
        if reach is None:
            continue
        once, each = reach
        cost = once + each * math.ceil(amount * source.per_item - 1e-9)
        tools: list[str] = []
        for needed, count in source.requires:
            if have.get(needed, 0) >= count or needed in tools_planned:
                continue
            if needed not in world.make:
                sub = item_cost(world, needed, count - have.get(needed, 0), collect_cost, have, standing, visiting, tools_planned)
                if sub is None:
                    cost = math.inf
                    break
                cost += sub[0]
                tools.extend(sub[1])
                continue
            sub_estimate = estimate(world, ("make", needed), collect_cost, have, standing, visiting)
            if sub_estimate is None:
                cost = math.inf
                break
            cost += sub_estimate.cost
            tools.append(needed)
        if cost < math.inf and (best is None or cost < best[0]):
            best = (cost, tuple(tools), source)
    if item in world.make:
        sub_estimate = estimate(world, ("make", item), collect_cost, have, standing, visiting)
        if sub_estimate is not None:
            cost = sub_estimate.cost * amount
            if best is None or cost < best[0]:
                best = (cost, (item,), None)
    return best


def cheapest(
    world: World,
    kind: str,
    collect_cost: CollectCost,
    have: Mapping[str, int] | None = None,
    standing: frozenset[str] = frozenset(),
) -> Estimate | None:
    """The cheapest reachable goal of ``kind`` ("make" or "place"); ties by the world's order."""
    names = world.make if kind == "make" else world.place
    best = None
    for name in names:
        found = estimate(world, (kind, name), collect_cost, have, standing)
        if found is not None and (best is None or found.cost < best.cost):
            best = found
    return best
