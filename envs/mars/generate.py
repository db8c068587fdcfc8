"""New Mars worlds, and the solvability check that every world file must pass to be generated.

:func:`new_world` starts from Mars's base rules (``crafter_defaults.yaml``) and redraws, per
requested change, what Mars's generator redraws (SEMANTICS §9), within ``meta_constraints.yaml``:

* ``terrain``: the terrain neighbours (``materials_neighbour_1``), the leaves that follow them, and
  walkability: the spawn and grassland materials are safe, one other material is deadly, the rest
  are drawn (walkable or not, walking effect -1, 0 or +1); tree is never walkable;
* ``survival``: creature flags and effects in {-1, 0, 1} with one shooter, and the drink effects;
* ``task``: what collecting each material requires, gives and leaves (``collect_achievements_1``,
  every tool requirement and every item used at least once), what the table (an ignitable item)
  and the furnace (a non-ignitable one) cost, and which stations each tool tier needs.

A draw is kept only if :func:`check_world` passes, else the generator draws again (bounded); the
check is SEMANTICS §9's: an energy balance, an AND/OR tech tree in which every listed achievement
is derivable from requirement-free roots, reachability of every terrain key from the spawn over
safe ground (or ground made safe by mining or by placing stone), and an item budget on a sample map.
Generated worlds must also pass :func:`check_playable` (ours, not Mars's): drink is available with
no requirement and a table can be placed before any tool is made, so that short episodes see every
kind of action succeed. Mars's own worlds are not held to it.
"""

from __future__ import annotations

import copy
import random
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict

from walle_asp.errors import BadInputError, WorldError
from walle_asp.records import atomic_write_text

from . import recipes
from .world import CREATURES, NEIGHBOUR_KEYS, TERRAIN, World, parse_world

CHANGES = ("terrain", "survival", "task")
MAX_ATTEMPTS = 200_000
BUDGET_ITEMS = ("wood", "stone", "coal", "iron", "diamond")
SAMPLE_AREA = (64, 64)
SAMPLE_SPAWN = (32, 32)
EFFORT = 300
"""Estimated steps within which a generated world's cheapest make and cheapest place must be
done (an episode of 400 steps has about 160 of daylight before its night and 140 after)."""
DETOUR = 1.5
COLLECT_STEPS = 3.0
LONE_STEPS = 10.0
CLUSTER_RADIUS = 4
CLUSTER_CELLS = 4
"""A collect costs COLLECT_STEPS where CLUSTER_CELLS cells of the material lie within
CLUSTER_RADIUS of the nearest one, else LONE_STEPS (each found on its own)."""
TIERS = {"wood": ("wood_pickaxe", "wood_sword"), "stone": ("stone_pickaxe", "stone_sword"), "iron": ("iron_pickaxe", "iron_sword")}


class CheckResult(BaseModel):
    """The outcome of the solvability check: ``ok`` and, if not, every reason."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    ok: bool
    problems: tuple[str, ...] = ()


class GenerationReport(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str
    seed: int
    changes: tuple[str, ...]
    attempts: int
    check: CheckResult


@lru_cache(maxsize=1)
def meta_constraints() -> dict:
    return yaml.safe_load(resources.files(__package__).joinpath("meta_constraints.yaml").read_text(encoding="utf-8"))


@lru_cache(maxsize=1)
def _base_data() -> dict:
    return yaml.safe_load(resources.files(__package__).joinpath("crafter_defaults.yaml").read_text(encoding="utf-8"))


def parse_changes(spec: str | tuple[str, ...] | list[str]) -> tuple[str, ...]:
    names = [c.strip() for c in (spec.split(",") if isinstance(spec, str) else spec) if c.strip()]
    if not names:
        raise BadInputError(f"--change: expected some of {', '.join(CHANGES)}")
    for name in names:
        if name not in CHANGES:
            raise BadInputError(f"--change: unknown change {name!r} (expected {', '.join(CHANGES)})")
    return tuple(c for c in CHANGES if c in names)


# ----------------------------------------------------------------------------- the check


@dataclass(frozen=True)
class Rules:
    """What the check reads of a world, from a :class:`World` or from raw world-file data."""

    walkable: frozenset[str]
    effects: dict[str, tuple[bool, int]]
    neighbour: dict[str, str]
    collect: dict[str, tuple[tuple[str, ...], tuple[str, ...], str]]
    make: dict[str, tuple[tuple[str, ...], tuple[str, ...]]]
    place: dict[str, tuple[tuple[str, ...], tuple[str, ...], str]]
    initial_items: frozenset[str]
    achievements: tuple[str, ...]
    npc_values: tuple[tuple[int, int, int, int, int], ...]
    drink_values: tuple[tuple[int, int, int], ...]
    drink_gain: dict[str, int]
    """Per minable material, the drink it gives at once (receive plus drink effect)."""
    feeds: bool = False
    """Some creature or plant can be eaten for food at no cost in health."""

    @classmethod
    def of(cls, world: World) -> "Rules":
        rename = lambda m: world.name2name.get(m, m)  # noqa: E731
        return cls(
            walkable=frozenset(world.walkable),
            effects={m: (e.dieable, e.walk_health) for m, e in world.walkable_effect.items()},
            neighbour={k: rename(v) for k, v in world.terrain_neighbour.items()},
            collect={m: (tuple(r.require), tuple(r.receive), r.leaves.material) for m, r in world.collect.items()},
            make={t: (tuple(r.uses), tuple(r.nearby)) for t, r in world.make.items()},
            place={p: (tuple(r.uses), tuple(r.where), r.type) for p, r in world.place.items()},
            initial_items=frozenset(i for i, spec in world.items.items() if spec.initial > 0),
            achievements=tuple(world.achievements),
            npc_values=tuple((n.closable_health_damage_func, n.eat_health_damage_func, n.arrow_damage_func, n.inc_food_func, n.inc_thirst_func) for n in world.npc_objects.values()),
            drink_values=tuple((d.inc_drink_func, d.inc_damage_func, d.inc_food_func) for d in world.drink.values()),
            drink_gain={m: r.fixed.get("drink", 0) + (world.drink[m].inc_drink_func if m in world.drink else 0) for m, r in world.collect.items()},
            feeds=any(n.eatable and n.inc_food_func > 0 and n.eat_health_damage_func >= 0 for n in world.npc_objects.values()),
        )

    @classmethod
    def of_data(cls, data: dict) -> "Rules":
        """The same view of raw data (a draw not yet parsed); only for filtering draws quickly."""
        rename = data.get("name2name") or {}
        leaves = lambda r: r["leaves"]["material"] if isinstance(r["leaves"], dict) else r["leaves"]  # noqa: E731
        return cls(
            walkable=frozenset(data["walkable"]),
            effects={m: (e["dieable"], e["walk_health"]) for m, e in data["walkable_effect"].items()},
            neighbour={k: rename.get(v, v) for k, v in data["terrain_neighbour"].items()},
            collect={m: (tuple(r.get("require") or {}), tuple(r.get("receive") or {}), leaves(r)) for m, r in data["collect"].items()},
            make={t: (tuple(r["uses"]), tuple(r["nearby"])) for t, r in data["make"].items()},
            place={p: (tuple(r["uses"]), tuple(r["where"]), r["type"]) for p, r in data["place"].items()},
            initial_items=frozenset(i for i, spec in data["items"].items() if spec["initial"] > 0),
            achievements=tuple(data["achievements"]),
            npc_values=tuple((n["closable_health_damage_func"], n["eat_health_damage_func"], n["arrow_damage_func"], n["inc_food_func"], n["inc_thirst_func"]) for n in data["npc_objects"].values()),
            drink_values=tuple((d["inc_drink_func"], d["inc_damage_func"], d["inc_food_func"]) for d in (data.get("drink") or {}).values()),
            drink_gain={m: _raw_drink_gain(data, m, r) for m, r in data["collect"].items()},
            feeds=any(n["eatable"] and n["inc_food_func"] > 0 and n["eat_health_damage_func"] >= 0 for n in data["npc_objects"].values()),
        )


def _raw_drink_gain(data: dict, material: str, rule: dict) -> int:
    amount = (rule.get("receive") or {}).get("drink", 0)
    effect = (data.get("drink") or {}).get(material)
    return (amount if isinstance(amount, int) else 0) + (effect["inc_drink_func"] if effect else 0)


def _view(world: World | Rules) -> Rules:
    return world if isinstance(world, Rules) else Rules.of(world)


def _safe(rules: Rules, material: str) -> bool:
    dieable, walk_health = rules.effects.get(material, (False, 0))
    return material in rules.walkable and not dieable and walk_health >= 0


def _sign(value: int) -> int:
    return (value > 0) - (value < 0)


def check_energy(world: World | Rules) -> list[str]:
    rules = _view(world)
    health = sum(_sign(v[0]) + _sign(v[1]) + _sign(v[2]) for v in rules.npc_values)
    health += sum(_sign(d[1]) for d in rules.drink_values)
    health += sum(_sign(e[1]) for e in rules.effects.values())
    food_up = sum(v[3] > 0 for v in rules.npc_values) + sum(d[2] > 0 for d in rules.drink_values)
    drink_up = sum(v[4] > 0 for v in rules.npc_values) + sum(d[0] > 0 for d in rules.drink_values)
    problems = []
    if not -4 < health <= 0:
        problems.append(f"energy: health sources minus health sinks is {health}, expected -3..0")
    if food_up < 1:
        problems.append("energy: nothing raises food")
    if drink_up < 1:
        problems.append("energy: nothing raises drink")
    return problems


def _initial_materials(rules: Rules) -> set[str]:
    """What worldgen can place: the literal classes and every terrain neighbour."""
    return {"path", "water", "tree", "coal", "iron", "diamond", "lava", "stone"} | set(rules.neighbour.values())


def derivable(world: World | Rules, exclude: frozenset[str] = frozenset()) -> set[str]:
    """Nodes of the AND/OR tech tree derivable from its roots (least fixpoint, so no cycles).

    ``mine_M``, ``make_T``, ``place_P`` are AND nodes over ``has_I`` and ``exists_M`` nodes, which are
    ORs over their providers. Probabilities are ignored. Nodes in ``exclude`` are never derived.
    """
    rules = _view(world)
    have: set[str] = {f"exists_{m}" for m in _initial_materials(rules)} | {f"has_{i}" for i in rules.initial_items}
    changed = True
    while changed:
        before = len(have)
        for material, (require, receive, leaves) in rules.collect.items():
            node = f"mine_{material}"
            if node not in exclude and f"exists_{material}" in have and all(f"has_{i}" in have for i in require):
                have.update([node, f"exists_{leaves}"] + [f"has_{i}" for i in receive])
        for tool, (uses, nearby) in rules.make.items():
            if all(f"has_{i}" in have for i in uses) and all(f"exists_{s}" in have for s in nearby):
                have.update([f"make_{tool}", f"has_{tool}"])
        for thing, (uses, where, kind) in rules.place.items():
            if all(f"has_{i}" in have for i in uses) and any(f"exists_{m}" in have for m in where):
                have.add(f"place_{thing}")
                if kind == "material":
                    have.add(f"exists_{thing}")
        changed = len(have) != before
    return have


def check_tech_tree(world: World | Rules) -> list[str]:
    rules = _view(world)
    have = derivable(rules)
    problems = []
    for achievement in rules.achievements:
        kind, _, name = achievement.partition("_")
        if kind == "collect":
            node = f"has_{name}"
        elif kind in ("make", "place"):
            node = f"{kind}_{name}"
        elif achievement == "eat_plant":
            node = "place_plant"
        else:
            continue  # kills need only the creatures worldgen spawns; wake_up needs only sleep
        if node not in have:
            problems.append(f"tech tree: {achievement} is not reachable ({node} cannot be derived)")
    return problems


def _made_safe(rules: Rules, material: str, target: str) -> bool:
    """``material`` can be crossed on the way to ``target``: mined into safe ground, or bridged."""
    have = derivable(rules, exclude=frozenset({f"mine_{target}"}))
    seen = set()
    current = material
    while current not in seen:
        seen.add(current)
        entry = rules.collect.get(current)
        if entry is None or f"mine_{current}" not in have:
            break
        current = entry[2]
        if _safe(rules, current):
            return True
    stone = rules.place.get("stone")
    return bool(stone and material in stone[1] and "place_stone" in have and _safe(rules, "stone"))


def check_reachability(world: World | Rules) -> list[str]:
    rules = _view(world)
    near = rules.neighbour
    problems = []
    spawn = near["player"]
    if not _safe(rules, spawn):
        entry = rules.collect.get(spawn)
        if entry is None or entry[0]:
            problems.append(f"reachability: the spawn material {spawn} is unsafe and cannot be mined without tools")
    for key in NEIGHBOUR_KEYS:
        if key == "player":
            continue
        route = [spawn, near["tree"]] if key == "tree" else [spawn, near["tree"], near[key]]
        for material in dict.fromkeys(route):
            if not _safe(rules, material) and not _made_safe(rules, material, key):
                problems.append(f"reachability: {key} lies beyond {material}, which is unsafe and cannot be mined or bridged")
    return problems


def check_playable(world: World | Rules) -> list[str]:
    """Our addition to Mars's check, for generated worlds: an early game exists.

    Some material gives drink when mined with no tool or item, something can be eaten for food
    without losing health, and a table can be placed before any tool is made, so that a few hundred steps can see every kind of action succeed.
    """
    rules = _view(world)
    problems = []
    if not any(gain > 0 and not rules.collect[m][0] for m, gain in rules.drink_gain.items()):
        problems.append("playable: no material gives drink without a requirement")
    if not rules.feeds:
        problems.append("playable: nothing can be eaten for food without losing health")
    before_tools = derivable(rules, exclude=frozenset(f"make_{t}" for t in rules.make))
    if rules.place.get("table") and "place_table" not in before_tools:
        problems.append("playable: a table cannot be placed before some tool is made")
    return problems


def sample_counts(world: World, seed: int = 0) -> dict[str, int]:
    """How many cells of each material a sample map of ``world`` has (the layout of ``seed``)."""
    from .engine import LAYOUT_CLASSES, _class_material, _layout

    classes, _, _ = _layout(seed, SAMPLE_AREA, SAMPLE_SPAWN)
    counts: dict[str, int] = {}
    for index, name in enumerate(LAYOUT_CLASSES):
        material = _class_material(name, world)
        material = world.name2name.get(material, material)
        counts[material] = counts.get(material, 0) + int(np.sum(classes == index))
    return counts


def sample_masks(world: World, seed: int = 0) -> dict[str, np.ndarray]:
    """Where each material lies on a sample map of ``world`` (the layout of ``seed``)."""
    from .engine import LAYOUT_CLASSES, _class_material, _layout

    classes, _, _ = _layout(seed, SAMPLE_AREA, SAMPLE_SPAWN)
    masks: dict[str, np.ndarray] = {}
    for index, name in enumerate(LAYOUT_CLASSES):
        material = _class_material(name, world)
        material = world.name2name.get(material, material)
        cells = classes == index
        masks[material] = masks[material] | cells if material in masks else cells
    return masks


def sample_collect_cost(world: World, seed: int = 0) -> recipes.CollectCost:
    """What collecting each material costs from the spawn of a sample map: the way to the nearest
    cell (Manhattan, times DETOUR), then COLLECT_STEPS a collect where it lies in a cluster and
    LONE_STEPS where it does not; a material worldgen does not place costs what uncovering it
    does (mining a material that leaves it behind, with no tool), else it cannot be had."""
    masks = sample_masks(world, seed)
    spawn = np.array(SAMPLE_SPAWN)
    leaves_of = {}
    for source, rule in world.collect.items():
        if not rule.require:
            leaves_of.setdefault(rule.leaves.material, source)

    def cost(material: str, uncover: bool = True) -> tuple[float, float] | None:
        mask = masks.get(material)
        if mask is not None and mask.any():
            cells = np.argwhere(mask)
            far = np.abs(cells - spawn).sum(axis=1)
            nearest = cells[int(np.argmin(far))]
            cluster = int(np.sum(np.abs(cells - nearest).max(axis=1) <= CLUSTER_RADIUS))
            return float(far.min()) * DETOUR, COLLECT_STEPS if cluster >= CLUSTER_CELLS else LONE_STEPS
        source = leaves_of.get(material)
        if uncover and source is not None and source != material:
            found = cost(source, uncover=False)
            if found is not None:
                return found[0] + found[1], found[1] + COLLECT_STEPS
        return None

    return cost


def check_effort(world: World, seed: int = 0) -> list[str]:
    """Ours, for generated worlds: the cheapest make and the cheapest place (with every item,
    tool and station they need) take at most EFFORT steps from the spawn of a sample map."""
    cost = sample_collect_cost(world, seed)
    problems = []
    for kind in ("make", "place"):
        best = recipes.cheapest(world, kind, cost)
        if best is None:
            problems.append(f"effort: no {kind} can be done on a sample map")
        elif best.cost > EFFORT:
            problems.append(f"effort: the cheapest {kind}, {best.goal[1]}, takes about {best.cost:.0f} steps on a sample map (at most {EFFORT})")
    return problems


def check_budget(world: World, counts: dict[str, int]) -> list[str]:
    expected = {item: 0.0 for item in BUDGET_ITEMS}
    for material, rule in world.collect.items():
        cells = counts.get(material, 0)
        for item, amount in rule.receive.items():
            if item in expected:
                gain = amount if isinstance(amount, int) else amount.amount * amount.probability
                expected[item] += 0.5 * cells * gain
    for rule in list(world.place.values()) + list(world.make.values()):
        for item, amount in rule.uses.items():
            if item in expected:
                expected[item] -= amount
    return [f"budget: {item} runs short (about {value:.1f} on a sample map)" for item, value in expected.items() if value < 0]


def check_world(world: World | Rules, counts: dict[str, int] | None = None) -> CheckResult:
    """SEMANTICS §9's check; the budget part runs when ``counts`` (a sample map) is given."""
    rules = _view(world)
    problems = check_energy(rules) + check_tech_tree(rules) + check_reachability(rules)
    if counts is not None:
        if not isinstance(world, World):
            raise TypeError("the budget check needs a World")
        problems += check_budget(world, counts)
    return CheckResult(ok=not problems, problems=tuple(problems))


# ----------------------------------------------------------------------------- drawing


def _signed(rng: random.Random, zero: bool = True) -> int:
    return rng.choice([1, -1, 0] if zero else [1, -1])


def _draw_terrain(data: dict, rng: random.Random) -> None:
    allowed = meta_constraints()["materials_neighbour_1"]
    neighbour = dict(data["terrain_neighbour"])
    for key in NEIGHBOUR_KEYS:
        options = allowed.get(key) or [m for m in TERRAIN if m != key]
        neighbour[key] = rng.choice(sorted(options))
    data["terrain_neighbour"] = neighbour
    for key, value in neighbour.items():
        if key in data["collect"] and key not in ("water", "lava") and value not in ("coal", "iron", "diamond", "tree"):
            data["collect"][key]["leaves"]["material"] = value
    spawn, grassland = neighbour["player"], neighbour["tree"]
    others = [m for m in TERRAIN if m not in (spawn, grassland, "tree")]
    deadly = rng.choice(others)
    effects = {}
    for material in TERRAIN:
        if material == "tree":
            effects[material] = {"walkable": False, "walk_health": 0, "dieable": False}
        elif material in (spawn, grassland):
            effects[material] = {"walkable": True, "walk_health": 0, "dieable": False}
        elif material == deadly:
            effects[material] = {"walkable": True, "walk_health": 0, "dieable": True}
        else:
            walkable = rng.random() < 0.5
            effects[material] = {"walkable": walkable, "walk_health": _signed(rng) if walkable else 0, "dieable": False}
    data["walkable_effect"] = effects
    data["walkable"] = [m for m in TERRAIN if effects[m]["walkable"]]


def _draw_survival(data: dict, rng: random.Random) -> None:
    while True:
        shooter = rng.choice(list(CREATURES))
        npcs, nothing, harmful = {}, 0, 0
        for kind in CREATURES:
            spec = {}
            spec["arrowable"] = kind == shooter
            spec["arrow_damage_func"] = _signed(rng) if kind == shooter else 0
            spec["eatable"] = rng.random() < 0.5
            spec["defeatable"] = not spec["eatable"]
            spec["closable"] = rng.random() < 0.5
            spec["can_walk"] = spec["closable"] or rng.random() < 0.5
            spec["closable_health_damage_func"] = _signed(rng)
            spec["attackable"] = spec["closable_health_damage_func"] != 0
            for key in ("eat_health_damage_func", "inc_food_func", "inc_thirst_func"):
                spec[key] = _signed(rng) if spec["eatable"] else 0
            values = [spec[k] for k in ("closable_health_damage_func", "eat_health_damage_func", "arrow_damage_func", "inc_food_func", "inc_thirst_func")]
            nothing += all(v == 0 for v in values)
            harmful += all(v == -1 for v in values)
            npcs[kind] = {k: spec[k] for k in ("eatable", "defeatable", "attackable", "arrowable", "closable", "can_walk",
                                               "closable_health_damage_func", "eat_health_damage_func", "arrow_damage_func",
                                               "inc_food_func", "inc_thirst_func")}
        if nothing < 2 and harmful == 0:
            break
    data["npc_objects"] = npcs
    data["drink"] = {m: {"inc_drink_func": _signed(rng, zero=False), "inc_damage_func": _signed(rng), "inc_food_func": _signed(rng)} for m in ("lava", "water")}


def _draw_task(data: dict, rng: random.Random) -> None:
    meta = meta_constraints()["collect_achievements_1"]
    solid_key = next(k for k in meta if "tree" in k.split("/"))
    fluid_key = next(k for k in meta if "water" in k.split("/"))
    solid, fluid = meta[solid_key], meta[fluid_key]
    materials = solid_key.split("/")
    requires = [dict(r) for r in solid["require"]]
    while True:
        chosen = [rng.choice(requires) for _ in materials]
        if all(any(c == r for c in chosen) for r in requires):
            break
    receives = [dict(r) for r in solid["receive[all]"]]
    rng.shuffle(receives)
    leaves = solid["leaves"]["material"]
    collect = data["collect"]
    for material, require, receive in zip(materials, chosen, receives):
        collect[material] = {"require": require, "receive": receive, "leaves": {"material": rng.choice(leaves), "object": None}}
    for material in fluid_key.split("/"):
        spawn = rng.choice(fluid["leaves"]["object"])
        collect[material] = {
            "require": dict(rng.choice(fluid["require"])),
            "receive": dict(rng.choice(fluid["receive"])),
            "leaves": {"material": rng.choice(fluid["leaves"]["material"]), "object": dict(spawn) if spawn else None},
        }
    ignitable = {item: rng.random() < 0.5 for item in meta_constraints()["whether_ignitability"]}
    costs = meta_constraints()["place_achievements"]["table/furnace"]["uses"]
    hot = [c for c in costs if ignitable[next(iter(c))]]
    cold = [c for c in costs if not ignitable[next(iter(c))]]
    if not hot or not cold:
        first = next(iter(costs[rng.randrange(len(costs))]))
        ignitable = {item: item == first for item in ignitable}
        hot = [c for c in costs if ignitable[next(iter(c))]]
        cold = [c for c in costs if not ignitable[next(iter(c))]]
    data["ignitability"] = ignitable
    data["place"]["table"]["uses"] = dict(rng.choice(hot))
    data["place"]["furnace"]["uses"] = dict(rng.choice(cold))
    data["place"]["plant"]["where"] = list(meta_constraints()["place_achievements"]["plant"]["where"])
    for tier, tools in TIERS.items():
        stations = rng.choice([["table"], ["table", "furnace"]])
        for tool in tools:
            data["make"][tool]["nearby"] = list(stations)


def _draw(seed: int, changes: tuple[str, ...], attempt: int) -> dict:
    rng = random.Random(f"mars-world-{seed}-{attempt}")
    data = copy.deepcopy(_base_data())
    if "terrain" in changes:
        _draw_terrain(data, rng)
    if "survival" in changes:
        _draw_survival(data, rng)
    if "task" in changes:
        _draw_task(data, rng)
    return data


def new_world(seed: int, changes: str | tuple[str, ...] = CHANGES) -> tuple[World, GenerationReport]:
    """A new world for ``seed`` and ``changes`` that passes :func:`check_world` (with a budget)
    and :func:`check_playable`."""
    changes = parse_changes(changes)
    name = f"generated_s{seed}_{'_'.join(changes)}"
    last: CheckResult | None = None
    for attempt in range(1, MAX_ATTEMPTS + 1):
        data = _draw(seed, changes, attempt)
        view = Rules.of_data(data)
        quick = check_world(view)
        extra = check_playable(view)
        if not quick.ok or extra:
            last = CheckResult(ok=False, problems=quick.problems + tuple(extra))
            continue
        text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=120)
        world = parse_world(text, name, label=f"{name}.yaml", source=f"generated:seed={seed},changes={','.join(changes)}")
        quick = check_world(world)
        extra = check_playable(world)
        if not quick.ok or extra:
            last = CheckResult(ok=False, problems=quick.problems + tuple(extra))
            continue
        result = check_world(world, sample_counts(world))
        if result.ok:
            return world, GenerationReport(name=name, seed=seed, changes=changes, attempts=attempt, check=result)
        last = result
    raise WorldError(f"no solvable world for seed {seed} and changes {','.join(changes)} in {MAX_ATTEMPTS} draws; last problems: {'; '.join(last.problems if last else ())}")


def world_file_text(world: World, report: GenerationReport) -> str:
    header = (
        f"# A Mars world generated by walle-asp (seed {report.seed}, changes {', '.join(report.changes)}).\n"
        "# Format and base rules: Mars (github.com/XiaojuanTang/Mars, MIT, Copyright (c) 2024 Durian).\n"
    )
    return header + world.to_yaml()


def write_new_world(seed: int, changes: str | tuple[str, ...], out: str | Path) -> GenerationReport:
    world, report = new_world(seed, changes)
    text = world_file_text(world, report)
    parse_world(text, world.name, label=str(out))  # what is written must load back
    atomic_write_text(out, text)
    return report
