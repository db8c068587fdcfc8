"""Mars's rules applied to PyPI ``crafter==1.8.3``: the player, the creatures and the world generator.

Crafter reads its rules from module globals (``crafter.constants``) at call time. Nothing here reads
or writes those globals: every class below takes the rules from the :class:`World` it was built
with, so two environments with different worlds run side by side in one process without
interfering. What crafter's data cannot express (Mars's mining, eating, walking effects, creature
flags, feedback strings) lives in the :class:`MarsPlayer`, :class:`Creature`, :class:`MarsPlant`
and :class:`MarsArrow` subclasses; worldgen follows SEMANTICS.md §5. The semantics are Mars's
(SEMANTICS.md §2-§6) unless a docstring says otherwise.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
import opensimplex
from crafter import constants as crafter_constants
from crafter import engine as crafter_engine
from crafter import objects as crafter_objects

from .world import MATERIALS, World

DIRECTIONS = {"left": (-1, 0), "right": (1, 0), "up": (0, -1), "down": (0, 1)}
ACTIONS = (
    "noop", "move_left", "move_right", "move_up", "move_down", "do", "sleep",
    "place_stone", "place_table", "place_furnace", "place_plant",
    "make_wood_pickaxe", "make_stone_pickaxe", "make_iron_pickaxe",
    "make_wood_sword", "make_stone_sword", "make_iron_sword",
)
UPDATE_DISTANCE = 18
"""Objects within this Manhattan distance of the player update each step (crafter: 2 * view)."""


@dataclass
class Outcome:
    """What the player's action of the last step did, as the engine decided it.

    ``kind`` is one of noop, move, do_object, collect, place, make, sleep, asleep (the action was
    overridden because the player sleeps); ``success`` is Mars's notion (``action_result``).
    """

    kind: str = "noop"
    action: str = "noop"
    success: bool = True
    target: str | None = None
    received: dict[str, int] = field(default_factory=dict)
    spawned: str | None = None
    killed: str | None = None
    ate: bool = False
    drew: bool = False
    """A random draw decided part of the result (a probabilistic receive or a spawn)."""


class MarsPlayer(crafter_objects.Player):
    """Crafter's player with Mars's actions, feedback strings and walking effects (SEMANTICS §3)."""

    def __init__(self, world, pos, rules: World):
        crafter_objects.Object.__init__(self, world, pos)
        self.rules = rules
        self.facing = (0, 1)
        self.inventory = {name: spec.initial for name, spec in rules.items.items()}
        self.achievements = {name: 0 for name in rules.achievements}
        self.action = "noop"
        self.sleeping = False
        self._last_health = self.health
        self._hunger = 0
        self._thirst = 0
        self._fatigue = 0
        self._recover = 0
        self.event = "Nothing happened. "
        self.action_result = ""
        self.task_completed = ""
        self.block_interact = ""
        self.outcome = Outcome()

    @property
    def walkable(self):
        return self.rules.walkable

    def _energy_below_max(self) -> bool:
        return self.inventory["energy"] < self.rules.max_of("energy")

    def update(self):
        target = (self.pos[0] + self.facing[0], self.pos[1] + self.facing[1])
        material, obj = self.world[target]
        action = self.action
        self.outcome = Outcome(kind="noop", action=action)
        if self.sleeping:
            if self._energy_below_max():
                action = "sleep"
            else:
                self.sleeping = False
                self.task_completed = "success"
                self.achievements["wake_up"] += 1
        if action == "noop":
            pass
        elif action.startswith("move_"):
            self._move(action[len("move_"):])
        elif action == "do" and obj:
            self._do_object(obj)
        elif action == "do":
            self._do_material(target, material)
        elif action == "sleep":
            self.outcome = Outcome(kind="asleep" if self.action != "sleep" else "sleep", action=self.action, success=self._energy_below_max())
            if self._energy_below_max():
                self.sleeping = True
                self.task_completed = "success"
        elif action.startswith("place_"):
            self._place(action[len("place_"):], target, material)
        elif action.startswith("make_"):
            self._make(action[len("make_"):])
        self._update_life_stats()
        self._degen_or_regen_health()
        self.clamp()
        self._wake_up_when_hurt()

    def clamp(self):
        for name, amount in self.inventory.items():
            self.inventory[name] = max(0, min(amount, self.rules.items[name].max))

    def _wake_up_when_hurt(self):
        if self.health < self._last_health:
            if self.sleeping:
                self.task_completed = "failed"
            self.sleeping = False
        self._last_health = self.health

    def move(self, direction):
        moved = crafter_objects.Object.move(self, direction)
        self.event = "I successfully moved." if moved else "I failed to move."
        self.action_result = "I executed successfully. " if moved else "I failed to execute. "
        return moved

    def _move(self, direction):
        self.facing = DIRECTIONS[direction]
        moved = self.move(self.facing)
        self.outcome = Outcome(kind="move", action=self.action, success=moved)
        effect = self.rules.walkable_effect.get(self.world[self.pos][0])
        if effect is not None:
            if effect.dieable:
                self.health = 0
            else:
                self.health += effect.walk_health

    def _damage(self) -> int:
        inv = self.inventory
        return max(1, inv.get("wood_sword", 0) and 2, inv.get("stone_sword", 0) and 3, inv.get("iron_sword", 0) and 5)

    def _do_object(self, obj):
        kind = obj.kind
        self.action_result = "I executed successfully. "
        self.block_interact = kind
        self.event = f"I interacted with {kind} in front of me. "
        self.outcome = Outcome(kind="do_object", action="do", success=True, target=obj.semantic_kind)
        if isinstance(obj, MarsPlant):
            if obj.ripe:
                spec = obj.spec
                obj.grown = 0
                self.inventory["food"] += 4 * spec.inc_food_func
                self.inventory["drink"] += 2 * spec.inc_thirst_func
                self.inventory["health"] += spec.eat_health_damage_func
                self.achievements["eat_plant"] += 1
                self.event += "I ate a ripe plant. "
                self.outcome.ate = True
        elif isinstance(obj, Creature):
            obj.health -= self._damage()
            if obj.health <= 0:
                spec = obj.spec
                self.task_completed = "success"
                self.achievements[f"kill_{kind}"] += 1
                self.event += f"{kind} died. "
                self.outcome.killed = kind
                if spec.eatable:
                    self.inventory["food"] += 6 * spec.inc_food_func
                    self.inventory["drink"] += spec.inc_thirst_func
                    self.inventory["health"] += 2 * spec.eat_health_damage_func
                    self.outcome.ate = True
            else:
                self.task_completed = "failed"
                self.event += f"{kind} is not dead yet. "

    def _do_material(self, target, material):
        self.action_result = "I failed to execute. "
        self.block_interact = material
        self.event = f"I failed to mine {material} block in front of me. "
        self.outcome = Outcome(kind="collect", action="do", success=False, target=material)
        rule = self.rules.collect.get(material)
        if rule is None or any(self.inventory.get(k, 0) < v for k, v in rule.require.items()):
            self.task_completed = "failed"
            return
        self.event = f"I successfully mined {material} block in front of me. "
        self.action_result = "I executed successfully. "
        self.outcome.success = True
        drink = self.rules.drink.get(material)
        if drink is not None:
            self.inventory["drink"] += drink.inc_drink_func
            self.inventory["food"] += drink.inc_food_func
            self.inventory["health"] += drink.inc_damage_func
        leaves = rule.leaves
        self.world[target] = leaves.material
        self.event += f"After mining, the remaining block is {leaves.material} "
        if leaves.spawn is not None:
            self.outcome.drew = True
            if self.random.uniform() <= leaves.spawn.probability:
                self.world.add(make_creature(leaves.spawn.creature, self.world, target, self))
                self.event += f"and a {leaves.spawn.creature} appeared. "
                self.outcome.spawned = leaves.spawn.creature
            else:
                self.event += ". "
        elif leaves.spawn_declared:
            self.event += ". "
        draw = self.random.uniform()
        low = 0.0
        for item, amount in rule.receive.items():
            if isinstance(amount, int):
                got = amount
                self.achievements[f"collect_{item}"] += 1
            else:
                self.outcome.drew = True
                high = low + amount.probability
                got = amount.amount if low < draw <= high else 0
                low = high
                if got and f"collect_{item}" in self.achievements:
                    self.achievements[f"collect_{item}"] += 1
            if got:
                self.inventory[item] += got
                self.outcome.received[item] = self.outcome.received.get(item, 0) + got
                self.event += f"I collected {got} {item}. "
        self.task_completed = "success"

    def _place(self, name, target, material):
        self.event = f"I failed to place {name} in front of me. "
        self.action_result = "I failed to execute. "
        self.task_completed = "failed"
        self.outcome = Outcome(kind="place", action=self.action, success=False, target=name)
        rule = self.rules.place.get(name)
        if rule is None or self.world[target][1] or material not in rule.where:
            return
        if any(self.inventory.get(k, 0) < v for k, v in rule.uses.items()):
            return
        for item, amount in rule.uses.items():
            self.inventory[item] -= amount
        if rule.type == "material":
            self.world[target] = name
        else:
            self.world.add(MarsPlant(self.world, target, self))
        self.achievements[f"place_{name}"] += 1
        last_amount = list(rule.uses.values())[-1]
        self.event = f"I used {last_amount} {dict(rule.uses)!r} to successfully place {name} in front of me."
        self.task_completed = "success"
        self.action_result = "I executed successfully. "
        self.outcome.success = True

    def _make(self, name):
        nearby, _ = self.world.nearby(self.pos, 1)
        self.event = f"I failed to make {name}. "
        self.action_result = "I failed to execute. "
        self.task_completed = "failed"
        self.outcome = Outcome(kind="make", action=self.action, success=False, target=name)
        rule = self.rules.make.get(name)
        if rule is None or not all(station in nearby for station in rule.nearby):
            return
        if any(self.inventory.get(k, 0) < v for k, v in rule.uses.items()):
            return
        for item, amount in rule.uses.items():
            self.inventory[item] -= amount
        self.inventory[name] += rule.gives
        self.achievements[f"make_{name}"] += 1
        self.event = f"I made {name}. "
        self.task_completed = "success"
        self.action_result = "I executed successfully. "
        self.outcome.success = True


class _Npc(crafter_objects.Object):
    """What creatures and plants share: Mars's flags (``npc_objects``) and behaviours (SEMANTICS §4)."""

    kind = "npc"
    start_health = 1
    start_cooldown = 5

    def __init__(self, world, pos, player: MarsPlayer):
        super().__init__(world, pos)
        self.player = player
        self.rules = player.rules
        self.spec = self.rules.npc_objects[self.kind]
        self.health = self.start_health
        self.cooldown = self.start_cooldown
        self.reload = 0

    @property
    def semantic_kind(self) -> str:
        return self.kind

    @property
    def walkable(self):
        return self.rules.walkable

    @property
    def texture(self):
        return self.kind

    def arrowable(self):
        if not self.spec.arrowable:
            return
        self.reload = max(0, self.reload - 1)
        dist = self.distance(self.player.pos)
        if dist <= 5 and self.random.uniform() < 0.5:
            self._shoot(self.toward(self.player))
        elif dist <= 8 and self.random.uniform() < 0.3:
            self.move(self.toward(self.player, self.random.uniform() < 0.6))
        elif self.random.uniform() < 0.2:
            self.move(self.random_dir())

    def closable(self):
        if self.spec.arrowable:
            return
        if self.spec.closable:
            if self.distance(self.player) <= 8 and self.random.uniform() < 0.9:
                self.move(self.toward(self.player, self.random.uniform() < 0.8))
            else:
                self.move(self.random_dir())
        elif self.spec.can_walk:
            if self.random.uniform() < 0.5:
                self.move(self.random_dir())

    def attack(self, hit: int):
        if self.spec.attackable and self.distance(self.player) <= 1:
            if self.cooldown:
                self.cooldown -= 1
            else:
                self.player.health += self.spec.closable_health_damage_func * hit
                self.cooldown = 5

    def _shoot(self, direction):
        if self.reload > 0 or (direction[0] == 0 and direction[1] == 0):
            return
        pos = self.pos + direction
        if self.is_free(pos, MarsArrow.walkable_for(self.rules)):
            self.world.add(MarsArrow(self.world, pos, direction, self.spec.arrow_damage_func, self.rules))
            self.reload = 4


class Creature(_Npc):
    """A cow, zombie or skeleton. A dead one is removed, then (as in Mars) still runs its behaviours."""

    def update(self):
        if self.health <= 0:
            self.world.remove(self)
        self.arrowable()
        self.closable()
        self.attack(7 if self.player.sleeping else 2)


class MarsCow(Creature):
    kind = "cow"
    start_health = 3


class MarsZombie(Creature):
    kind = "zombie"
    start_health = 5
    start_cooldown = 0


class MarsSkeleton(Creature):
    kind = "skeleton"
    start_health = 3


class MarsPlant(_Npc):
    """A sapling: ripe after 30 steps (crafter: 300); a ripe one runs its flags, hitting ×1."""

    kind = "plant"
    start_health = 1

    def __init__(self, world, pos, player):
        super().__init__(world, pos, player)
        self.grown = 0

    @property
    def ripe(self):
        return self.grown > 30

    @property
    def semantic_kind(self) -> str:
        return "ripe_plant" if self.ripe else "plant"

    @property
    def texture(self):
        return "plant-ripe" if self.ripe else "plant"

    def update(self):
        self.grown += 1
        neighbours = [self.world[self.pos + d][1] for d in self.all_dirs]
        if any(isinstance(obj, Creature) for obj in neighbours):
            self.health -= 1
        if self.health <= 0:
            self.world.remove(self)
        elif self.ripe:
            self.arrowable()
            self.closable()
            self.attack(1)


class MarsArrow(crafter_objects.Object):
    """An arrow: hits the player for 2 x its shooter's ``arrow_damage_func``, other objects for -2."""

    kind = "arrow"
    semantic_kind = "arrow"

    def __init__(self, world, pos, facing, damage_func: int, rules: World):
        super().__init__(world, pos)
        self.facing = tuple(int(v) for v in facing)
        self.damage_func = damage_func
        self.rules = rules

    @staticmethod
    def walkable_for(rules: World):
        return tuple(rules.walkable) + ("water", "lava")

    @property
    def walkable(self):
        return self.walkable_for(self.rules)

    @property
    def texture(self):
        return {(-1, 0): "arrow-left", (1, 0): "arrow-right", (0, -1): "arrow-up", (0, 1): "arrow-down"}[self.facing]

    def update(self):
        target = self.pos + self.facing
        material, obj = self.world[target]
        if obj:
            if isinstance(obj, MarsPlayer):
                obj.health += 2 * self.damage_func
            else:
                obj.health -= 2
            self.world.remove(self)
        elif material not in self.walkable:
            self.world.remove(self)
            if material in ("table", "furnace"):
                self.world[target] = "path"
        else:
            self.move(self.facing)


CREATURE_CLASSES = {"cow": MarsCow, "zombie": MarsZombie, "skeleton": MarsSkeleton}
SEMANTIC_IDS = {"player": 13, "cow": 14, "zombie": 15, "skeleton": 16, "arrow": 17, "plant": 18, "ripe_plant": 19}


def make_creature(kind: str, world, pos, player: MarsPlayer) -> Creature:
    return CREATURE_CLASSES[kind](world, pos, player)


# --------------------------------------------------------------------------------- worldgen


LAYOUT_CLASSES = (
    "spawn", "path", "tunnel", "coal", "iron", "diamond", "lava", "stone",
    "stone/diamond", "stone/iron", "stone/coal", "stone/lava", "shore", "water", "tree", "grassland",
)
"""What the noise decides for a cell before the world's rules name its material."""


def generate_world(world, player: MarsPlayer, rules: World, seed: int) -> None:
    """Crafter's noise fields with Mars's materials and probabilities (SEMANTICS §5).

    Every material placed passes through ``name2name``; the spawn area, the shore band and the
    treeless grassland take ``terrain_neighbour.player``, ``.water`` and ``.tree``; a mountain cell
    that would be stone takes the neighbour of the last ore field that holds there. The layout
    (which class each cell is, and the random state after drawing it) does not depend on the rules,
    so it is computed once per seed and area and shared by every world.
    """
    classes, tunnels, state = _layout(seed, tuple(world.area), tuple(int(v) for v in player.pos))
    world.random.set_state(state)
    names = [_class_material(name, rules) for name in LAYOUT_CLASSES]
    ids = np.array([world._mat_ids[rules.name2name.get(m, m)] for m in names], dtype=np.uint8)
    world._mat_map[:, :] = ids[classes]
    for x in range(world.area[0]):
        for y in range(world.area[1]):
            _set_object(world, (x, y), player, tunnels, rules)


def _class_material(name: str, rules: World) -> str:
    near = rules.terrain_neighbour
    if name.startswith("stone/"):
        return near[name.split("/")[1]]
    return {"spawn": near["player"], "tunnel": "path", "shore": near["water"], "grassland": near["tree"]}.get(name, name)


@functools.lru_cache(maxsize=16)
def _layout(seed: int, area: tuple[int, int], spawn: tuple[int, int]):
    random = np.random.RandomState(seed)
    simplex = opensimplex.OpenSimplex(seed=random.randint(0, 2 ** 31 - 1))
    classes = np.zeros(area, np.uint8)
    tunnels = np.zeros(area, bool)
    index = {name: i for i, name in enumerate(LAYOUT_CLASSES)}
    for x in range(area[0]):
        for y in range(area[1]):
            classes[x, y] = index[_cell_class(x, y, spawn, simplex, random.uniform)]
            tunnels[x, y] = LAYOUT_CLASSES[classes[x, y]] == "tunnel"
    classes.setflags(write=False)
    tunnels.setflags(write=False)
    return classes, tunnels, random.get_state()


def _cell_class(x, y, spawn, simplex, uniform) -> str:
    noise = functools.partial(_simplex, simplex)
    start = 4 - np.sqrt((x - spawn[0]) ** 2 + (y - spawn[1]) ** 2)
    start += 2 * noise(x, y, 8, 3)
    start = 1 / (1 + np.exp(-start))
    water = noise(x, y, 3, {15: 1, 5: 0.15}, False) + 0.1
    water -= 2 * start
    mountain = noise(x, y, 0, {15: 1, 5: 0.3})
    mountain -= 4 * start + 0.3 * water
    if start > 0.5:
        return "spawn"
    if mountain > 0.15:
        if noise(x, y, 6, 7) > 0.15 and mountain > 0.3:
            return "path"
        if noise(2 * x, y / 5, 7, 3) > 0.4 or noise(x / 5, 2 * y, 7, 3) > 0.4:
            return "tunnel"
        if noise(x, y, 1, 8) > 0 and uniform() > 0.85:
            return "coal"
        if noise(x, y, 2, 6) > 0.4 and uniform() > 0.70:
            return "iron"
        if mountain > 0.18 and uniform() > 0.884:
            return "diamond"
        if mountain > 0.3 and noise(x, y, 6, 5) > 0.35:
            return "lava"
        override = "stone"
        if mountain > 0.18:
            override = "stone/diamond"
        if noise(x, y, 2, 6) > 0.2:
            override = "stone/iron"
        if noise(x, y, 1, 8) > 0:
            override = "stone/coal"
        if mountain > 0.3 and noise(x, y, 6, 5) > 0.15:
            override = "stone/lava"
        return override
    if 0.25 < water <= 0.35 and noise(x, y, 4, 9) > -0.2:
        return "shore"
    if 0.3 < water:
        return "water"
    if noise(x, y, 5, 7) > 0 and uniform() > 0.8:
        return "tree"
    return "grassland"


def _set_object(world, pos, player, tunnels, rules: World):
    x, y = pos
    uniform = world.random.uniform
    dist = np.sqrt((x - player.pos[0]) ** 2 + (y - player.pos[1]) ** 2)
    material, _ = world[x, y]
    if dist > 3 and material == "grass" and uniform() > 0.985:
        world.add(MarsCow(world, (x, y), player))
    elif dist > 10 and material in rules.walkable and uniform() > 0.998:
        world.add(MarsZombie(world, (x, y), player))
    elif material == "path" and tunnels[x, y] and uniform() > 0.95:
        world.add(MarsSkeleton(world, (x, y), player))


def _simplex(simplex, x, y, z, sizes, normalize=True):
    if not isinstance(sizes, dict):
        sizes = {sizes: 1}
    value = 0
    for size, weight in sizes.items():
        value += weight * simplex.noise3(x / size, y / size, z)
    if normalize:
        value /= sum(sizes.values())
    return value


# ------------------------------------------------------------------------------ the step loop


class Engine:
    """One crafter world run by Mars's rules: reset, step, balance, reward, info.

    It uses crafter's ``World``, textures and views; only the objects and the loop are Mars's.
    ``render=False`` skips the image (the observation is then ``None``).
    """

    def __init__(self, rules: World, area=(64, 64), view=(9, 9), size=(64, 64), length=1000, render=True):
        self.rules = rules
        self.area = tuple(area)
        self.view = np.array(view)
        self.size = np.array(size)
        self.length = length
        self.render_images = render
        self.world = crafter_engine.World(self.area, list(MATERIALS), (12, 12))
        self._textures = None
        self._local_view = None
        self._item_view = None
        self.step_count = 0
        self.player: MarsPlayer | None = None
        self._last_health = 0
        self.unlocked: set[str] = set()
        self.all_reward = 0.0

    # crafter's textures load ~60 PNG files; only rendering needs them
    def _views(self):
        if self._textures is None:
            self._textures = crafter_engine.Textures(crafter_constants.root / "assets")
            item_rows = int(np.ceil(len(self.rules.items) / self.view[0]))
            self._local_view = crafter_engine.LocalView(self.world, self._textures, [self.view[0], self.view[1] - item_rows])
            self._item_view = crafter_engine.ItemView(self._textures, [self.view[0], item_rows])
        return self._local_view, self._item_view

    def reset(self, seed: int):
        center = (self.world.area[0] // 2, self.world.area[1] // 2)
        self.step_count = 0
        self.world.reset(seed=seed)
        self._update_time()
        self.player = MarsPlayer(self.world, center, self.rules)
        self._last_health = self.player.health
        self.world.add(self.player)
        self.unlocked = set()
        self.all_reward = 0.0
        generate_world(self.world, self.player, self.rules, seed)
        return self.render() if self.render_images else None

    def step(self, action: str):
        player = self.player
        self.step_count += 1
        self._update_time()
        player.action = action
        for obj in self.world.objects:
            if player.distance(obj) < UPDATE_DISTANCE:
                obj.update()
        player.clamp()
        if self.step_count % 10 == 0:
            for chunk, objs in self.world.chunks.items():
                self._balance_chunk(chunk, objs)
        reward = (player.health - self._last_health) / 10
        self._last_health = player.health
        unlocked = {name for name, count in player.achievements.items() if count > 0 and name not in self.unlocked}
        if unlocked:
            self.unlocked |= unlocked
            reward += 1.0
        self.all_reward += reward
        dead = player.health <= 0
        over = bool(self.length) and self.step_count >= self.length
        obs = self.render() if self.render_images else None
        return obs, reward, dead or over, {"dead": dead, "unlocked": sorted(unlocked)}

    @property
    def daylight(self) -> float:
        return float(self.world.daylight)

    def _update_time(self):
        progress = (self.step_count / 300) % 1 + 0.3
        self.world.daylight = 1 - np.abs(np.cos(np.pi * progress)) ** 3

    def render(self, size=None):
        local_view, item_view = self._views()
        size = np.array(size) if size is not None else self.size
        unit = size // self.view
        canvas = np.zeros(tuple(size) + (3,), np.uint8)
        view = np.concatenate([local_view(self.player, unit), item_view(self.player.inventory, unit)], 1)
        border = (size - (size // self.view) * self.view) // 2
        (x, y), (w, h) = border, view.shape[:2]
        canvas[x: x + w, y: y + h] = view
        return canvas.transpose((1, 0, 2))

    def semantic(self) -> np.ndarray:
        """Mars's semantic map: materials 1-12, player 13, cow 14 ... ripe plant 19."""
        canvas = self.world._mat_map.copy()
        for obj in self.world.objects:
            canvas[tuple(obj.pos)] = SEMANTIC_IDS["player"] if obj is self.player else SEMANTIC_IDS[obj.semantic_kind]
        return canvas

    # crafter's balancing, with Mars's classes; creatures sorted so the draw is reproducible
    def _balance_chunk(self, chunk, objs):
        light = self.world.daylight
        player = self.player
        self._balance_object(
            chunk, objs, MarsZombie, "grass", 6, 0, 0.3, 0.4,
            lambda pos: MarsZombie(self.world, pos, player),
            lambda num, space: (0 if space < 50 else 3.5 - 3 * light, 3.5 - 3 * light))
        self._balance_object(
            chunk, objs, MarsSkeleton, "path", 7, 7, 0.1, 0.1,
            lambda pos: MarsSkeleton(self.world, pos, player),
            lambda num, space: (0 if space < 6 else 1, 2))
        self._balance_object(
            chunk, objs, MarsCow, "grass", 5, 5, 0.01, 0.1,
            lambda pos: MarsCow(self.world, pos, player),
            lambda num, space: (0 if space < 30 else 1, 1.5 + light))

    def _balance_object(self, chunk, objs, cls, material, span_dist, despan_dist, spawn_prob, despawn_prob, ctor, target_fn):
        xmin, xmax, ymin, ymax = chunk
        random = self.world.random
        creatures = sorted((obj for obj in objs if type(obj) is cls), key=lambda o: (int(o.pos[0]), int(o.pos[1])))
        mask = self.world.mask(*chunk, material)
        target_min, target_max = target_fn(len(creatures), mask.sum())
        if len(creatures) < int(target_min) and random.uniform() < spawn_prob:
            xs = np.tile(np.arange(xmin, xmax)[:, None], [1, ymax - ymin])
            ys = np.tile(np.arange(ymin, ymax)[None, :], [xmax - xmin, 1])
            xs, ys = xs[mask], ys[mask]
            i = random.randint(0, len(xs))
            pos = np.array((xs[i], ys[i]))
            if self.world[pos][1] is None and self.player.distance(pos) >= span_dist:
                self.world.add(ctor(pos))
        elif len(creatures) > int(target_max) and random.uniform() < despawn_prob:
            obj = creatures[random.randint(0, len(creatures))]
            if self.player.distance(obj.pos) >= despan_dist:
                self.world.remove(obj)
