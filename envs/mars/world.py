"""A Mars world file (``world.yaml``) as a typed, validated model.

The format is Mars's (github.com/XiaojuanTang/Mars, MIT): top-level sections ``walkable``,
``walkable_effect``, ``items``, ``achievements``, ``terrain_neighbour``, ``name2name``,
``npc_objects``, ``drink``, ``ignitability``, ``collect``, ``place`` and ``make``. A section a file
omits takes its value from ``crafter_defaults.yaml`` (Mars's ``mars/data.yaml``: Crafter's rules
written in Mars's format); a section a file gives replaces the default whole, as in Mars.

A malformed file raises :class:`~walle_asp.errors.WorldError` naming the file, the line and the
key, e.g. ``world.yaml:112: collect.tree.require: expected a mapping item -> count, got a list``.

Decisions on the three defects of the shipped worlds (SEMANTICS.md §2, §3, §9):

* ``world_terr_ach`` (preset ``terrain_task``) gives sand ``leaves.object: None``, which YAML reads
  as the *string* ``"None"`` and Mars crashes on. We read the string ``None`` as "no spawn" (the
  evident intent) and log a warning; any other non-mapping object is an error.
* ``world_terr`` (preset ``terrain``) lacks ``walkable_effect.tree``. Every terrain material missing
  from ``walkable_effect`` takes the default entry (tree: not walkable, no health effect, not
  deadly). At run time this equals Mars (unlisted materials have no walking effect); it only
  matters to the solvability check, which crashes on it in Mars.
* Mars appends to the shared walkable list each time a cow or skeleton checks a move, so the list
  grows during play. This is not reproduced: every creature reads the world's ``walkable`` as
  loaded. In the eight shipped worlds the growth changed nothing.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict

from walle_asp.errors import Diagnostic, WorldError

log = logging.getLogger(__name__)

MATERIALS = ("water", "grass", "stone", "path", "sand", "tree", "lava", "coal", "iron", "diamond", "table", "furnace")
TERRAIN = MATERIALS[:10]
ITEMS = (
    "health", "food", "drink", "energy", "sapling", "wood", "stone", "coal", "iron", "diamond",
    "wood_pickaxe", "stone_pickaxe", "iron_pickaxe", "wood_sword", "stone_sword", "iron_sword",
)
VITALS = ("health", "food", "drink", "energy")
CREATURES = ("cow", "zombie", "skeleton", "plant")
SPAWNABLE = ("cow", "zombie", "skeleton")
PLACEABLE = ("stone", "table", "furnace", "plant")
MAKEABLE = ("wood_pickaxe", "stone_pickaxe", "iron_pickaxe", "wood_sword", "stone_sword", "iron_sword")
NEIGHBOUR_KEYS = ("coal", "iron", "diamond", "lava", "tree", "player", "water")
NPC_FLAGS = ("eatable", "defeatable", "attackable", "arrowable", "closable", "can_walk")
NPC_NUMBERS = ("closable_health_damage_func", "eat_health_damage_func", "arrow_damage_func", "inc_food_func", "inc_thirst_func")
DRINK_NUMBERS = ("inc_drink_func", "inc_damage_func", "inc_food_func")
SECTIONS = (
    "walkable", "walkable_effect", "items", "achievements", "terrain_neighbour", "name2name",
    "npc_objects", "drink", "ignitability", "collect", "place", "make",
)

PRESETS = {
    "default": "default",
    "terrain": "world_terr",
    "survival": "world_npc",
    "task": "world_ach",
    "terrain_survival": "world_terr_npc",
    "terrain_task": "world_terr_ach",
    "survival_task": "world_npc_ach",
    "terrain_survival_task": "world_terr_npc_ach",
}
"""Preset name -> the Mars folder it copies."""


class Model(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class WalkEffect(Model):
    walkable: bool = False
    walk_health: int = 0
    dieable: bool = False


class ItemSpec(Model):
    max: int
    initial: int


class NpcSpec(Model):
    eatable: bool
    defeatable: bool
    attackable: bool
    arrowable: bool
    closable: bool
    can_walk: bool
    closable_health_damage_func: int
    eat_health_damage_func: int
    arrow_damage_func: int
    inc_food_func: int
    inc_thirst_func: int

    @property
    def shoots(self) -> bool:
        """Its arrows cost health."""
        return self.arrowable and self.arrow_damage_func < 0

    @property
    def killing_hurts(self) -> bool:
        """Killing it (which eats it, when eatable) costs health."""
        return self.eatable and self.eat_health_damage_func < 0

    @property
    def kill_loss(self) -> int:
        """Health the kill itself costs: eating it, when eatable, adds twice its eat damage."""
        return max(0, -2 * self.eat_health_damage_func) if self.eatable else 0

    @property
    def bite_loss(self) -> int:
        """Health one of its blows costs the player awake, next to it (0 if it heals or never hits)."""
        return max(0, -2 * self.closable_health_damage_func) if self.attackable else 0


class DrinkEffect(Model):
    inc_drink_func: int
    inc_damage_func: int
    inc_food_func: int


class Chance(Model):
    """A receive entry drawn at random: ``amount`` with ``probability``."""

    amount: int
    probability: float


class Spawn(Model):
    creature: str
    probability: float


class Leaves(Model):
    material: str
    spawn: Spawn | None = None
    spawn_declared: bool = False
    """True when the file names a spawn map (even an empty one): Mars's feedback then differs."""


class CollectRule(Model):
    require: dict[str, int]
    receive: dict[str, int | Chance]
    leaves: Leaves

    @property
    def fixed(self) -> dict[str, int]:
        return {k: v for k, v in self.receive.items() if isinstance(v, int)}

    @property
    def chances(self) -> dict[str, Chance]:
        return {k: v for k, v in self.receive.items() if isinstance(v, Chance)}


class PlaceRule(Model):
    uses: dict[str, int]
    where: tuple[str, ...]
    type: Literal["material", "object"]


class MakeRule(Model):
    uses: dict[str, int]
    nearby: tuple[str, ...]
    gives: int


class World(Model):
    """The rules of one Mars world. ``name`` is the preset name or the file's name."""

    name: str
    source: str | None = None
    walkable: tuple[str, ...]
    walkable_effect: dict[str, WalkEffect]
    items: dict[str, ItemSpec]
    achievements: tuple[str, ...]
    terrain_neighbour: dict[str, str]
    name2name: dict[str, str]
    npc_objects: dict[str, NpcSpec]
    drink: dict[str, DrinkEffect]
    ignitability: dict[str, bool]
    collect: dict[str, CollectRule]
    place: dict[str, PlaceRule]
    make: dict[str, MakeRule]
    omitted: tuple[str, ...] = ()
    """The sections the file did not give (taken from the defaults)."""

    def max_of(self, item: str) -> int:
        spec = self.items.get(item)
        return spec.max if spec else 0

    def harmful_ground(self) -> set[str]:
        """Materials whose walking effect kills or costs health."""
        return {m for m, e in self.walkable_effect.items() if e.dieable or e.walk_health < 0}

    def drink_sources(self) -> tuple[str, ...]:
        return tuple(m for m in self.collect if m in self.drink)

    def to_data(self) -> dict[str, Any]:
        """The world as plain data in Mars's format (what ``world show`` and ``world new`` write)."""
        data: dict[str, Any] = {
            "walkable": list(self.walkable),
            "walkable_effect": {k: v.model_dump() for k, v in self.walkable_effect.items()},
            "items": {k: v.model_dump() for k, v in self.items.items()},
            "achievements": list(self.achievements),
            "terrain_neighbour": dict(self.terrain_neighbour),
            "name2name": dict(self.name2name),
            "npc_objects": {k: v.model_dump() for k, v in self.npc_objects.items()},
            "drink": {k: v.model_dump() for k, v in self.drink.items()},
            "ignitability": dict(self.ignitability),
            "collect": {},
            "place": {k: {"uses": dict(v.uses), "where": list(v.where), "type": v.type} for k, v in self.place.items()},
            "make": {k: {"uses": dict(v.uses), "nearby": list(v.nearby), "gives": v.gives} for k, v in self.make.items()},
        }
        for material, rule in self.collect.items():
            receive = {k: (v if isinstance(v, int) else v.model_dump()) for k, v in rule.receive.items()}
            spawn = {rule.leaves.spawn.creature: rule.leaves.spawn.probability} if rule.leaves.spawn else ({} if rule.leaves.spawn_declared else None)
            data["collect"][material] = {
                "require": dict(rule.require),
                "receive": receive,
                "leaves": {"material": rule.leaves.material, "object": spawn},
            }
        return data

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.to_data(), sort_keys=False, default_flow_style=None, width=120)


# ------------------------------------------------------------------------------------- reading


class _Reader:
    """Walks the raw YAML of one file; every complaint names the file, the line and the key."""

    def __init__(self, label: str, node: yaml.Node | None):
        self.label = label
        self._lines: dict[tuple, int] = {}
        if node is not None:
            self._index(node, ())

    def _index(self, node: yaml.Node, path: tuple) -> None:
        self._lines.setdefault(path, node.start_mark.line + 1)
        if isinstance(node, yaml.MappingNode):
            for key_node, value_node in node.value:
                key = getattr(key_node, "value", None)
                self._lines[path + (key,)] = key_node.start_mark.line + 1
                self._index(value_node, path + (key,))
        elif isinstance(node, yaml.SequenceNode):
            for index, child in enumerate(node.value):
                self._index(child, path + (index,))

    def fail(self, path: tuple, expected: str, value: Any = ...) -> WorldError:
        key = ".".join(str(p) for p in path) or "(file)"
        line = None
        for cut in range(len(path), -1, -1):
            if path[:cut] in self._lines:
                line = self._lines[path[:cut]]
                break
        text = f"{key}: {expected}"
        if value is not ...:
            text += f", got {_describe(value)}"
        where = f"{self.label}:{line}" if line else self.label
        return WorldError(f"{where}: {text}", [Diagnostic(self.label, line, None, text)])

    def mapping(self, value: Any, path: tuple, expected: str) -> dict:
        if not isinstance(value, Mapping):
            raise self.fail(path, expected, value)
        for key in value:
            if not isinstance(key, str):
                raise self.fail(path, f"{expected} (keys must be names)", key)
        return dict(value)

    def names(self, value: Any, path: tuple, allowed: tuple[str, ...], what: str) -> tuple[str, ...]:
        if not isinstance(value, list):
            raise self.fail(path, f"expected a list of {what}", value)
        for index, name in enumerate(value):
            self.name(name, path + (index,), allowed, what)
        return tuple(value)

    def name(self, value: Any, path: tuple, allowed: tuple[str, ...], what: str) -> str:
        if not isinstance(value, str) or value not in allowed:
            raise self.fail(path, f"expected {_singular(what)} ({', '.join(allowed)})", value)
        return value

    def integer(self, value: Any, path: tuple, minimum: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(path, "expected an integer", value)
        if minimum is not None and value < minimum:
            raise self.fail(path, f"expected an integer >= {minimum}", value)
        return value

    def boolean(self, value: Any, path: tuple) -> bool:
        if not isinstance(value, bool):
            raise self.fail(path, "expected true or false", value)
        return value

    def probability(self, value: Any, path: tuple) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not (0 <= value <= 1) or math.isnan(value):
            raise self.fail(path, "expected a probability between 0 and 1", value)
        return float(value)

    def counts(self, value: Any, path: tuple, allowed: tuple[str, ...] = ITEMS) -> dict[str, int]:
        data = self.mapping({} if value is None else value, path, "expected a mapping item -> count")
        return {self.name(k, path + (k,), allowed, "items"): self.integer(v, path + (k,), 1) for k, v in data.items()}

    def exact_keys(self, data: dict, path: tuple, keys: tuple[str, ...]) -> None:
        for key in data:
            if key not in keys:
                raise self.fail(path + (key,), f"unknown key (expected {', '.join(keys)})")
        for key in keys:
            if key not in data:
                raise self.fail(path, f"missing key {key!r}")


def _describe(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"{str(value).lower()}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return f"{value!r}"
    return f"{value!r}"


def _singular(what: str) -> str:
    return {"materials": "a material", "items": "an item", "terrain materials": "a terrain material", "creatures": "a creature"}.get(what, what)


def _walkable(r: _Reader, raw: Any) -> tuple[str, ...]:
    return r.names(raw, ("walkable",), MATERIALS, "materials")


def _walkable_effect(r: _Reader, raw: Any, default: dict[str, WalkEffect] | None) -> dict[str, WalkEffect]:
    data = r.mapping(raw, ("walkable_effect",), "expected a mapping material -> {walkable, walk_health, dieable}")
    out: dict[str, WalkEffect] = {}
    for material, entry in data.items():
        path = ("walkable_effect", material)
        r.name(material, path, MATERIALS, "materials")
        entry = r.mapping(entry, path, "expected a mapping {walkable, walk_health, dieable}")
        r.exact_keys(entry, path, ("walkable", "walk_health", "dieable"))
        out[material] = WalkEffect(
            walkable=r.boolean(entry["walkable"], path + ("walkable",)),
            walk_health=r.integer(entry["walk_health"], path + ("walk_health",)),
            dieable=r.boolean(entry["dieable"], path + ("dieable",)),
        )
    for material in TERRAIN:
        if material not in out and default is not None and material in default:
            log.info("%s: walkable_effect.%s missing; using the default entry", r.label, material)
            out[material] = default[material]
    return out


def _items(r: _Reader, raw: Any) -> dict[str, ItemSpec]:
    data = r.mapping(raw, ("items",), "expected a mapping item -> {max, initial}")
    out = {}
    for item, entry in data.items():
        path = ("items", item)
        r.name(item, path, ITEMS, "items")
        entry = r.mapping(entry, path, "expected a mapping {max, initial}")
        r.exact_keys(entry, path, ("max", "initial"))
        top = r.integer(entry["max"], path + ("max",), 1)
        initial = r.integer(entry["initial"], path + ("initial",), 0)
        if initial > top:
            raise r.fail(path + ("initial",), f"expected at most max ({top})", initial)
        out[item] = ItemSpec(max=top, initial=initial)
    for vital in VITALS:
        if vital not in out:
            raise r.fail(("items",), f"missing the vital {vital!r}")
    return out


def _achievements(r: _Reader, raw: Any) -> tuple[str, ...]:
    if not isinstance(raw, list) or not all(isinstance(a, str) and a for a in raw):
        raise r.fail(("achievements",), "expected a list of achievement names", raw)
    if len(set(raw)) != len(raw):
        raise r.fail(("achievements",), "expected each achievement once")
    return tuple(raw)


def _terrain_neighbour(r: _Reader, raw: Any) -> dict[str, str]:
    path = ("terrain_neighbour",)
    data = r.mapping(raw, path, "expected a mapping key -> terrain material")
    r.exact_keys(data, path, NEIGHBOUR_KEYS)
    return {k: r.name(data[k], path + (k,), TERRAIN, "terrain materials") for k in NEIGHBOUR_KEYS}


def _name2name(r: _Reader, raw: Any) -> dict[str, str]:
    path = ("name2name",)
    data = r.mapping(raw, path, "expected a mapping terrain material -> terrain material")
    out = {m: m for m in TERRAIN}
    for k, v in data.items():
        out[r.name(k, path + (k,), TERRAIN, "terrain materials")] = r.name(v, path + (k,), TERRAIN, "terrain materials")
    return out


def _npc_objects(r: _Reader, raw: Any) -> dict[str, NpcSpec]:
    path = ("npc_objects",)
    data = r.mapping(raw, path, "expected a mapping creature -> flags")
    out = {}
    for creature, entry in data.items():
        here = path + (creature,)
        r.name(creature, here, CREATURES, "creatures")
        entry = r.mapping(entry, here, "expected a mapping of flags and effects")
        r.exact_keys(entry, here, NPC_FLAGS + NPC_NUMBERS)
        values = {k: r.boolean(entry[k], here + (k,)) for k in NPC_FLAGS}
        values.update({k: r.integer(entry[k], here + (k,)) for k in NPC_NUMBERS})
        if values["eatable"] == values["defeatable"]:
            raise r.fail(here, "expected exactly one of eatable and defeatable to be true")
        out[creature] = NpcSpec(**values)
    for creature in CREATURES:
        if creature not in out:
            raise r.fail(path, f"missing the creature {creature!r}")
    return out


def _drink(r: _Reader, raw: Any) -> dict[str, DrinkEffect]:
    path = ("drink",)
    data = r.mapping({} if raw is None else raw, path, "expected a mapping material -> {inc_drink_func, inc_damage_func, inc_food_func}")
    out = {}
    for material, entry in data.items():
        here = path + (material,)
        r.name(material, here, MATERIALS, "materials")
        entry = r.mapping(entry, here, "expected a mapping {inc_drink_func, inc_damage_func, inc_food_func}")
        r.exact_keys(entry, here, DRINK_NUMBERS)
        out[material] = DrinkEffect(**{k: r.integer(entry[k], here + (k,)) for k in DRINK_NUMBERS})
    return out


def _ignitability(r: _Reader, raw: Any) -> dict[str, bool]:
    path = ("ignitability",)
    data = r.mapping({} if raw is None else raw, path, "expected a mapping item -> true/false")
    return {r.name(k, path + (k,), ITEMS, "items"): r.boolean(v, path + (k,)) for k, v in data.items()}


def _leaves(r: _Reader, raw: Any, path: tuple) -> Leaves:
    if isinstance(raw, str):  # Crafter's own format: leaves is the material
        return Leaves(material=r.name(raw, path, MATERIALS, "materials"))
    data = r.mapping(raw, path, "expected a mapping {material, object}")
    for key in data:
        if key not in ("material", "object"):
            raise r.fail(path + (key,), "unknown key (expected material, object)")
    if "material" not in data:
        raise r.fail(path, "missing key 'material'")
    material = r.name(data["material"], path + ("material",), MATERIALS, "materials")
    spawn_raw = data.get("object")
    if spawn_raw == "None":
        log.info("%s: %s: the string 'None' read as no spawn (a defect of Mars's world_terr_ach)", r.label, ".".join(path + ("object",)))
        spawn_raw = None
    if spawn_raw is None:
        return Leaves(material=material)
    spawn_map = r.mapping(spawn_raw, path + ("object",), "expected nothing or a mapping creature -> probability")
    if not spawn_map:
        return Leaves(material=material, spawn_declared=True)
    creature, probability = next(iter(spawn_map.items()))
    if len(spawn_map) > 1:
        log.warning("%s: %s: only the first creature spawns (as in Mars)", r.label, ".".join(path + ("object",)))
    here = path + ("object", creature)
    spawn = Spawn(creature=r.name(creature, here, SPAWNABLE, "creatures"), probability=r.probability(probability, here))
    return Leaves(material=material, spawn=spawn, spawn_declared=True)


def _collect(r: _Reader, raw: Any) -> dict[str, CollectRule]:
    path = ("collect",)
    data = r.mapping(raw, path, "expected a mapping material -> {require, receive, leaves}")
    out = {}
    for material, entry in data.items():
        here = path + (material,)
        r.name(material, here, MATERIALS, "materials")
        entry = r.mapping(entry, here, "expected a mapping {require, receive, leaves}")
        for key in entry:
            if key not in ("require", "receive", "leaves"):
                raise r.fail(here + (key,), "unknown key (expected require, receive, leaves)")
        if "leaves" not in entry:
            raise r.fail(here, "missing key 'leaves'")
        require = r.counts(entry.get("require"), here + ("require",))
        receive_raw = r.mapping({} if entry.get("receive") is None else entry["receive"], here + ("receive",), "expected a mapping item -> amount or {amount, probability}")
        receive: dict[str, int | Chance] = {}
        total = 0.0
        for item, amount in receive_raw.items():
            spot = here + ("receive", item)
            r.name(item, spot, ITEMS, "items")
            if isinstance(amount, Mapping):
                amount = dict(amount)
                r.exact_keys(amount, spot, ("amount", "probability"))
                chance = Chance(amount=r.integer(amount["amount"], spot + ("amount",), 1), probability=r.probability(amount["probability"], spot + ("probability",)))
                total += chance.probability
                receive[item] = chance
            else:
                receive[item] = r.integer(amount, spot, 1)
        if total > 1 + 1e-9:
            raise r.fail(here + ("receive",), "expected probabilities that sum to at most 1", round(total, 6))
        out[material] = CollectRule(require=require, receive=receive, leaves=_leaves(r, entry["leaves"], here + ("leaves",)))
    return out


def _place(r: _Reader, raw: Any) -> dict[str, PlaceRule]:
    path = ("place",)
    data = r.mapping(raw, path, "expected a mapping stone/table/furnace/plant -> {uses, where, type}")
    out = {}
    for name, entry in data.items():
        here = path + (name,)
        r.name(name, here, PLACEABLE, "a placeable thing")
        entry = r.mapping(entry, here, "expected a mapping {uses, where, type}")
        r.exact_keys(entry, here, ("uses", "where", "type"))
        uses = r.counts(entry["uses"], here + ("uses",))
        if not uses:
            raise r.fail(here + ("uses",), "expected at least one item (Mars's feedback names the last one)")
        kind = r.name(entry["type"], here + ("type",), ("material", "object"), "a type")
        expected_kind = "object" if name == "plant" else "material"
        if kind != expected_kind:
            raise r.fail(here + ("type",), f"expected {expected_kind!r} for {name}", kind)
        out[name] = PlaceRule(uses=uses, where=r.names(entry["where"], here + ("where",), MATERIALS, "materials"), type=kind)
    return out


def _make(r: _Reader, raw: Any) -> dict[str, MakeRule]:
    path = ("make",)
    data = r.mapping(raw, path, "expected a mapping tool -> {uses, nearby, gives}")
    out = {}
    for name, entry in data.items():
        here = path + (name,)
        r.name(name, here, MAKEABLE, "a tool")
        entry = r.mapping(entry, here, "expected a mapping {uses, nearby, gives}")
        r.exact_keys(entry, here, ("uses", "nearby", "gives"))
        out[name] = MakeRule(
            uses=r.counts(entry["uses"], here + ("uses",)),
            nearby=r.names(entry["nearby"], here + ("nearby",), MATERIALS, "materials"),
            gives=r.integer(entry["gives"], here + ("gives",), 1),
        )
    return out


def _firing_achievements(world: dict) -> dict[str, str]:
    """Achievement -> the key that can fire it (Mars raises KeyError when one is not listed)."""
    out = {}
    for material, rule in world["collect"].items():
        for item in rule.fixed:
            out.setdefault(f"collect_{item}", f"collect.{material}.receive.{item}")
    for name in world["place"]:
        out.setdefault(f"place_{name}", f"place.{name}")
    for name in world["make"]:
        out.setdefault(f"make_{name}", f"make.{name}")
    for creature in SPAWNABLE:
        out.setdefault(f"kill_{creature}", f"npc_objects.{creature}")
    out.setdefault("eat_plant", "npc_objects.plant")
    out.setdefault("wake_up", "items.energy")
    return out


def _check_references(r: _Reader, world: dict) -> None:
    items = world["items"]
    for material, rule in world["collect"].items():
        for part in ("require", "receive"):
            for item in getattr(rule, part):
                if item not in items:
                    raise r.fail(("collect", material, part, item), "expected an item listed in items")
    for section in ("place", "make"):
        for name, rule in world[section].items():
            for item in rule.uses:
                if item not in items:
                    raise r.fail((section, name, "uses", item), "expected an item listed in items")
    for name in world["make"]:
        if name not in items:
            raise r.fail(("make", name), "expected a tool listed in items")
    listed = set(world["achievements"])
    for achievement, key in _firing_achievements(world).items():
        if achievement not in listed:
            raise r.fail(("achievements",), f"missing {achievement!r}, which {key} can fire")


def _parse(text: str, label: str, defaults: tuple[dict, dict] | None) -> tuple[dict, tuple[str, ...], dict]:
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark else None
        problem = getattr(exc, "problem", None) or str(exc)
        where = f"{label}:{line}" if line else label
        raise WorldError(f"{where}: not valid YAML: {problem}", [Diagnostic(label, line, None, f"not valid YAML: {problem}")]) from None
    r = _Reader(label, node)
    if raw is None:
        raw = {}
    data = r.mapping(raw, (), "expected a mapping of sections")
    for key in data:
        if key not in SECTIONS:
            raise r.fail((key,), f"unknown section (expected one of {', '.join(SECTIONS)})")
    omitted = tuple(s for s in SECTIONS if s not in data)
    if omitted and defaults is None:
        raise r.fail((), f"missing sections {', '.join(omitted)}")
    raw_defaults, parsed_defaults = defaults if defaults else ({}, None)
    for section in omitted:
        data[section] = raw_defaults[section]
    world = {
        "walkable": _walkable(r, data["walkable"]),
        "walkable_effect": _walkable_effect(r, data["walkable_effect"], parsed_defaults["walkable_effect"] if parsed_defaults else None),
        "items": _items(r, data["items"]),
        "achievements": _achievements(r, data["achievements"]),
        "terrain_neighbour": _terrain_neighbour(r, data["terrain_neighbour"]),
        "name2name": _name2name(r, data["name2name"]),
        "npc_objects": _npc_objects(r, data["npc_objects"]),
        "drink": _drink(r, data["drink"]),
        "ignitability": _ignitability(r, data["ignitability"]),
        "collect": _collect(r, data["collect"]),
        "place": _place(r, data["place"]),
        "make": _make(r, data["make"]),
    }
    _check_references(r, world)
    return world, omitted, data


@lru_cache(maxsize=1)
def _defaults() -> tuple[dict, dict]:
    """The raw and the parsed default sections (``crafter_defaults.yaml``)."""
    text = resources.files(__package__).joinpath("crafter_defaults.yaml").read_text(encoding="utf-8")
    world, _, raw = _parse(text, "crafter_defaults.yaml", None)
    return raw, world


def parse_world(text: str, name: str, label: str = "world.yaml", source: str | None = None) -> World:
    """A world from YAML text; ``label`` names the file in error messages."""
    world, omitted, _ = _parse(text, label, _defaults())
    if omitted:
        log.info("%s: sections %s taken from the defaults", label, ", ".join(omitted))
    return World(name=name, source=source, omitted=omitted, **world)


def preset_names() -> tuple[str, ...]:
    return tuple(PRESETS)


def preset_path(name: str):
    """The packaged file of a preset (a Traversable)."""
    return resources.files(__package__).joinpath("presets", f"{name}.yaml")


def world_name_of(path: Path) -> str:
    """A world's name from its path: the stem, or the folder for Mars's ``<name>/world.yaml`` layout."""
    return path.parent.name if path.stem == "world" and path.parent.name else path.stem


@lru_cache(maxsize=64)
def _load_preset(name: str) -> World:
    text = preset_path(name).read_text(encoding="utf-8")
    return parse_world(text, name, label=f"{name}.yaml", source=f"preset:{name}")


def load_world(spec: str | Path) -> World:
    """A world by preset name (``default``, ``terrain``, ...) or by path to a ``world.yaml``."""
    if isinstance(spec, str) and spec in PRESETS:
        return _load_preset(spec)
    path = Path(spec)
    if not path.exists():
        names = ", ".join(PRESETS)
        raise WorldError(f"{spec}: no such preset or file (presets: {names})", [Diagnostic(str(spec), None, None, "no such preset or file")])
    if path.is_dir():
        path = path / "world.yaml"
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise WorldError(f"{path}: cannot read: {exc}") from None
    return parse_world(text, world_name_of(path), label=str(path), source=str(path))
