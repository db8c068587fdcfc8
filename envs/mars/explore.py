"""An informative exploration policy: transitions for learning a world's rules.

Each episode interleaves three kinds of choice, all drawn from a seeded generator:

* **goals**: a place, make or collect achievement, pursued through the world's tech tree
  (which material yields a missing item, which station must be near), so that actions are also
  seen to *succeed*; progress toward a goal is itself recorded (collect, go_to, place, make);
* **probes**: a random action of a random kind (make, place, collect, drink, go_to, attack, eat,
  sleep) in whatever state the player is in, favouring the action terms seen least, so that
  actions are seen to *fail* where they should;
* **survival**: drink, eat or sleep when a vital runs low, with sources the world says help.

The policy is the recorder, not a learner: it reads the world's rules to steer (what gives an
item, which materials kill or hurt when walked on, which it then avoids); the records hold only
facts, actions and outcomes. Its go_to beliefs start as common sense and learn from its moves
(a material entered is walkable, one that refuses a move is not). ``steps`` bounds the primitive
steps of each episode; steps spent uncovering the map (walking to the edge of the seen map when
a goal needs something not yet seen, or wandering) are not recorded. The same
arguments give the same transitions: every draw comes from the seed, never from the clock.
"""

from __future__ import annotations

import logging
import random
from collections import Counter

from walle_asp.records import Transition

from .engine import DIRECTIONS
from .env import MarsEnv
from .scene import Beliefs, Scene
from .skills import CREATURES, Skills
from .state import NIGHT_BELOW, facing_of
from .world import MAKEABLE, MATERIALS, PLACEABLE, World, load_world

log = logging.getLogger(__name__)

WANDER_STEPS = 6
PURSUE = 0.65
"""The share of choices that pursue the current goal (the rest probe or survive)."""
GOAL_PATIENCE = 40
"""Choices spent on one goal before another is drawn."""
FRONTIER_STEPS = 8
CHASE = 6
"""Creatures farther than this many moves are not chased: they move while the player walks."""
COOLDOWN = 40
"""Steps during which a target a navigation failed to reach is not chosen again."""
SWORDS = ("wood_sword", "stone_sword", "iron_sword")
EVADE = "evade"
EXPLORE = "explore"
"""What the goal planner answers when what it needs is not on the map seen so far."""
RESERVE = 4
MAX_IDLE = 8
"""Choices in a row that moved nothing before a noop lets time pass (so every episode ends)."""
"""Steps kept back at the end of an episode, so that no skill is cut short by the budget."""


def episode_seed(seed: int, episode: int) -> int:
    """The reset seed of ``episode`` in a run seeded ``seed``."""
    return (seed * 1_000_003 + episode * 7_919 + 17) % (2 ** 31 - 1)


def explore(world: World | str, *, episodes: int = 3, steps: int = 400, seed: int = 0, render: bool = False) -> list[Transition]:
    """Run the policy and return every recorded transition, in order."""
    world = world if isinstance(world, World) else load_world(world)
    return Explorer(world, seed=seed, steps=steps, render=render).run(episodes)


class Explorer:
    def __init__(self, world: World, *, seed: int, steps: int, render: bool = False):
        self.world = world
        self.seed = seed
        self.steps = steps
        self.env = MarsEnv(world, render=render)
        avoid = {m for m, e in world.walkable_effect.items() if e.dieable or e.walk_health < 0}
        avoid &= set(world.walkable)
        self.beliefs = Beliefs(walkable={"grass", "sand", "path"}, avoid=avoid)
        self.scene = Scene(self.env.engine.area, beliefs=self.beliefs, learn_materials=True)
        self.skills = Skills(self.env, self.scene, run_seed=seed)
        self.seen: Counter = Counter()
        self.transitions: list[Transition] = []

    def run(self, episodes: int) -> list[Transition]:
        for episode in range(episodes):
            self.run_episode(episode)
        return self.transitions

    def run_episode(self, episode: int) -> list[Transition]:
        """Run episode number ``episode`` alone and return its transitions (also kept in order)."""
        start = len(self.transitions)
        self._episode(episode)
        return self.transitions[start:]

    # ------------------------------------------------------------------ one episode

    def run_episode(self, episode: int) -> list[Transition]:
        """Run one episode (seeded by the run seed and ``episode``); return its transitions."""
        start = len(self.transitions)
        self.rng = random.Random(episode_seed(self.seed, episode))
        self.skills.begin_episode(episode_seed(self.seed, episode), episode)
        self.used = 0
        self.shelter_failed_at = -1
        self.cooling: dict[str, int] = {}
        self.goal: tuple | None = None
        self.goal_age = 0
        idle = 0
        while not self.env.done and self.left() > RESERVE:
            used = self.used
            self._act()
            idle = idle + 1 if self.used == used else 0
            if idle >= MAX_IDLE and not self.env.done:
                self.skills.primitive("noop")  # nothing chosen could move: let time pass
                self.used += 1
                idle = 0
        return self.transitions[start:]

    def _act(self) -> None:
        action = self._choose()
        if action == EXPLORE:
            self._explore_frontier()
        elif action == EVADE:
            self._evade()
        elif action is None or not self._affordable(action):
            self._wander()
        else:
            result = self.skills.run(action, max_steps=self.left() - 1)
            self.used += result.steps
            t = result.transition
            if action == "shelter" and not t.success:
                self.shelter_failed_at = self.env.engine.step_count // 50
            self.transitions.append(t)
            self.seen[(t.action, t.success)] += 1
            if t.action.startswith("go_to(") and not t.success and t.stochastic:
                self.cooling[t.action[len("go_to("):-1]] = self.used + COOLDOWN
            if result.steps == 0 and not t.success:
                self._wander()

    def _reachable(self) -> set[str]:
        """What the map memory can reach, less the targets a navigation just failed to reach."""
        return {x for x in self.scene.reachable() if self.cooling.get(x, 0) <= self.used}

    def left(self) -> int:
        return self.steps - self.used

    def _wander(self) -> None:
        """A few unrecorded moves in one random direction, never into a material to avoid."""
        order = ["left", "right", "up", "down"]
        self.rng.shuffle(order)
        for direction in order:
            if self._safe_move(direction):
                break
        else:
            return
        for _ in range(WANDER_STEPS):
            if self.env.done or self.left() <= RESERVE or not self._safe_move(direction):
                break
            start = self.scene.pos
            self.skills.primitive(f"move_{direction}")
            self.used += 1
            if self.scene.pos == start:
                break

    def _explore_frontier(self) -> None:
        """Walk (unrecorded) toward one of the nearest cells at the edge of the seen map."""
        frontier = self.scene.frontier()
        if not frontier:
            self._wander()
            return
        cell = self.rng.choice(frontier[:3])
        for direction in (self.scene.path_to(cell) or ())[:FRONTIER_STEPS]:
            if self.env.done or self.left() <= RESERVE or not self._safe_move(direction):
                break
            start = self.scene.pos
            self.skills.primitive(f"move_{direction}")
            self.used += 1
            if self.scene.pos == start:
                break

    def _safe_move(self, direction: str) -> bool:
        """The cell that way is on the map, free of creatures, and not of a material to avoid."""
        dx, dy = DIRECTIONS[direction]
        x, y = self.scene.pos[0] + dx, self.scene.pos[1] + dy
        material, obj = self.env.engine.world[(x, y)]
        return material is not None and obj is None and material not in self.beliefs.avoid

    def _affordable(self, action: str) -> bool:
        target = _target_of(action)
        if target is None:
            return self.left() > RESERVE + 1 if action != "sleep" else self.left() > RESERVE + 20
        if action.startswith("go_to(") or action.split("(")[0] in ("collect", "drink", "eat", "attack"):
            length = self.skills.plan_length(_nav_target(action, self.scene))
            if length is None:
                return self.left() > RESERVE + 1
            if target in CREATURES and length > CHASE:
                return False
            extra = 14 if action.split("(")[0] in ("attack", "eat") and target in CREATURES else 3
            return 3 * length + extra < self.left() - RESERVE
        return self.left() > RESERVE + 1

    # ------------------------------------------------------------------ choosing

    def _choose(self) -> str | None:
        urgent = self._survival()
        if urgent is not None:
            return urgent
        if self.rng.random() < PURSUE:
            action = self._pursue()
            if action == EXPLORE and self.rng.random() < 0.5:
                return EXPLORE
            if action is not None and action != EXPLORE:
                return action
        return self._probe()

    def _survival(self) -> str | None:
        inv = self.env.player.inventory
        if self.env.engine.daylight < NIGHT_BELOW and self.shelter_failed_at != self.env.engine.step_count // 50:
            return "shelter"
        reachable = self._reachable()
        for kind in self._threats_close():
            spec = self.world.npc_objects[kind]
            if spec.eatable and spec.eat_health_damage_func < 0 and not spec.arrowable and self._evade_direction():
                return EVADE  # killing it would hurt too, and it does not shoot
            if kind in reachable:
                return f"attack({kind})"
        sword = self._sword_now()
        if sword is not None:
            return f"make({sword})"
        if inv["drink"] <= 4:
            for material in self._drink_sources():
                if material in reachable:
                    return f"drink({material})" if material in self.world.drink else f"collect({material})"
        if inv["food"] <= 4:
            for target in self._food_sources():
                aim = "ripe_plant" if target == "plant" else target
                if aim in reachable:
                    return f"eat({target})"
        if inv["energy"] <= 3 and not (set(self.scene.visible.values()) & {"zombie", "skeleton"}):
            return "sleep"
        return None

    def _sword_now(self) -> str | None:
        """A sword better than the best held that can be made right here, right now."""
        inv = self.env.player.inventory
        near = set(self.env.engine.world.nearby(self.env.player.pos, 1)[0])
        best = max((i for i, sword in enumerate(SWORDS) if inv.get(sword, 0) > 0), default=-1)
        for sword in reversed(SWORDS[best + 1:]):
            rule = self.world.make.get(sword)
            if rule and all(s in near for s in rule.nearby) and all(inv.get(i, 0) >= n for i, n in rule.uses.items()):
                return sword
        return None

    def _evade_direction(self) -> str | None:
        """The move that gets farthest from the closest threat onto a cell believed enterable."""
        threats = [cell for cell, kind in self.scene.visible.items() if kind in self._threats_close()]
        if not threats:
            return None
        px, py = self.scene.pos
        tx, ty = min(threats, key=lambda c: (abs(c[0] - px) + abs(c[1] - py), c))
        enter = self.scene.enterable()
        best = None
        for direction, (dx, dy) in DIRECTIONS.items():
            cell = (px + dx, py + dy)
            if self.scene.inside(cell) and enter[cell] and self._safe_move(direction):
                gain = abs(cell[0] - tx) + abs(cell[1] - ty)
                if best is None or gain > best[0]:
                    best = (gain, direction)
        return best[1] if best and best[0] > abs(px - tx) + abs(py - ty) else None

    def _evade(self) -> None:
        """Step (unrecorded) away from the closest threat, a few cells while the way is free."""
        direction = self._evade_direction()
        for _ in range(3):
            if direction is None or self.env.done or self.left() <= RESERVE or not self._safe_move(direction):
                return
            start = self.scene.pos
            self.skills.primitive(f"move_{direction}")
            self.used += 1
            if self.scene.pos == start:
                return

    def _threats_close(self) -> list[str]:
        """Creatures close enough to hurt: melee within 3 cells, arrows within 5 (per ``npc_objects``)."""
        px, py = self.scene.pos
        out = set()
        for (x, y), kind in self.scene.visible.items():
            spec = self.world.npc_objects.get(kind)
            if spec is None or kind not in CREATURES:
                continue
            distance = abs(x - px) + abs(y - py)
            melee = spec.attackable and spec.closable_health_damage_func < 0 and not spec.arrowable and distance <= 3
            shooter = spec.arrowable and spec.arrow_damage_func < 0 and distance <= 5
            if melee or shooter:
                out.add((distance, kind))
        return [kind for _, kind in sorted(out)]

    def _drink_sources(self) -> list[str]:
        out = []
        for material, rule in self.world.collect.items():
            effect = self.world.drink.get(material)
            gain = rule.fixed.get("drink", 0) + (effect.inc_drink_func if effect else 0)
            harm = effect.inc_damage_func if effect else 0
            if gain > 0 and harm >= 0 and not rule.require:
                out.append(material)
        return sorted(out)

    def _food_sources(self) -> list[str]:
        out = []
        for kind, spec in self.world.npc_objects.items():
            if spec.eatable and spec.inc_food_func > 0 and spec.eat_health_damage_func >= 0:
                out.append(kind)
        return sorted(out)

    def _probe(self) -> str:
        reachable = sorted(self._reachable())
        known = sorted(self.scene.known)
        seen_kinds = sorted(set(self.scene.visible.values()))
        options: list[tuple[str, float]] = []
        for tool in MAKEABLE:
            options.append((f"make({tool})", 1.0))
        for thing in PLACEABLE:
            options.append((f"place({thing})", 1.0))
        for material in MATERIALS:
            weight = 0.9 if material in reachable else (0.15 if material in known else 0.05)
            kind = "drink" if material in self.world.drink else "collect"
            options.append((f"{kind}({material})", weight))
        for target in MATERIALS + tuple(CREATURES) + ("plant", "ripe_plant"):
            options.append((f"go_to({target})", 0.12 if target in reachable else 0.04))
        for kind in seen_kinds:
            if kind in CREATURES and kind in reachable:
                options.append((f"attack({kind})", 0.5))
                options.append((f"eat({kind})", 0.4))
            elif kind in ("plant", "ripe_plant", "arrow") and kind in reachable:
                options.append((f"attack({kind})", 0.15))
        if "plant" in known or "ripe_plant" in known:
            options.append(("eat(plant)", 0.4))
        options.append(("sleep", 0.25))
        weights = [w / (1 + self.seen[(a, True)] + self.seen[(a, False)]) ** 0.5 for a, w in options]
        return self.rng.choices([a for a, _ in options], weights=weights)[0]

    # ------------------------------------------------------------------ goals through the tech tree

    def _pursue(self) -> str | None:
        for _ in range(4):
            if self.goal is None or self.goal_age > GOAL_PATIENCE or self._reached(self.goal):
                self.goal = self._new_goal()
                self.goal_age = 0
            if self.goal is None:
                return None
            self.goal_age += 1
            action = self._next(self.goal, depth=0, visiting=frozenset())
            if action is not None:
                return action
            self.goal = None
        return None

    def _reached(self, goal: tuple) -> bool:
        if goal[0] == "item":
            return self._have(goal[1]) >= goal[2]
        return bool(self.transitions) and self.transitions[-1].action == f"{goal[0]}({goal[1]})" and self.transitions[-1].success

    def _new_goal(self) -> tuple | None:
        goals = [("make", t) for t in self.world.make] + [("place", p) for p in self.world.place]
        goals += [("item", i, 1) for i in sorted({i for r in self.world.collect.values() for i in r.receive if i != "drink"})]
        made = sum(n for (a, ok), n in self.seen.items() if ok and a.startswith("make("))
        weights = []
        for goal in goals:
            done = self.seen[(f"{goal[0]}({goal[1]})", True)] if goal[0] != "item" else 0
            weights.append((3.0 if goal[0] == "make" and not made else 1.0) / (1 + done))
        return self.rng.choices(goals, weights=weights)[0] if goals else None

    def _have(self, item: str) -> int:
        return self.env.player.inventory.get(item, 0)

    def _next(self, goal: tuple, depth: int, visiting: frozenset) -> str | None:
        if depth > 6 or goal in visiting:
            return None
        visiting = visiting | {goal}
        kind = goal[0]
        if kind == "item":
            return self._next_item(goal[1], goal[2], depth, visiting)
        if kind == "make":
            return self._next_make(goal[1], depth, visiting)
        return self._next_place(goal[1], depth, visiting)

    def _next_item(self, item: str, amount: int, depth: int, visiting: frozenset) -> str | None:
        if self._have(item) >= amount:
            return None
        reachable = self._reachable()
        providers = [m for m, r in self.world.collect.items() if item in r.receive]
        providers.sort(key=lambda m: (m not in reachable, isinstance(self.world.collect[m].receive[item], int) is False, m))
        for material in providers:
            rule = self.world.collect[material]
            missing = [(i, n) for i, n in rule.require.items() if self._have(i) < n]
            if missing:
                sub = self._next(("item", missing[0][0], missing[0][1]), depth + 1, visiting)
                if sub is not None:
                    return sub
                continue
            if material in reachable:
                return f"drink({material})" if material in self.world.drink else f"collect({material})"
        for tool, rule in self.world.make.items():
            if tool == item:
                return self._next_make(tool, depth + 1, visiting)
        ready = [m for m in providers if all(self._have(i) >= n for i, n in self.world.collect[m].require.items())]
        return EXPLORE if ready else None

    def _next_make(self, tool: str, depth: int, visiting: frozenset) -> str | None:
        rule = self.world.make[tool]
        for item, amount in rule.uses.items():
            if self._have(item) < amount:
                return self._next(("item", item, amount), depth + 1, visiting)
        near = set(self.env.engine.world.nearby(self.env.player.pos, 1)[0])
        missing = [s for s in rule.nearby if s not in near]
        if not missing:
            return f"make({tool})"
        station = missing[0]
        others = [s for s in rule.nearby if s != station and s in near]
        if station in self._reachable() and not others:
            return f"go_to({station})"
        if station in self.world.place:
            return self._next_place(station, depth + 1, visiting)
        return None

    def _next_place(self, thing: str, depth: int, visiting: frozenset) -> str | None:
        rule = self.world.place[thing]
        for item, amount in rule.uses.items():
            if self._have(item) < amount:
                return self._next(("item", item, amount), depth + 1, visiting)
        if facing_of(self.env) in rule.where:
            return f"place({thing})"
        reachable = self._reachable()
        for material in rule.where:
            if material in reachable:
                return f"go_to({material})"
        return EXPLORE


def _target_of(action: str) -> str | None:
    if "(" not in action:
        return None
    return action[action.index("(") + 1: -1]


def _nav_target(action: str, scene: Scene) -> str:
    target = _target_of(action)
    if action == "eat(plant)":
        return "ripe_plant" if "ripe_plant" in scene.reachable() else "plant"
    return target
