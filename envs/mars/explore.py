"""An informative exploration policy: transitions for learning a world's rules.

Each episode interleaves six kinds of choice, all drawn from a seeded generator:

* **goals**: a place, make or collect achievement, pursued through the world's tech tree
  (which material yields a missing item, which station must be near), so that actions are also
  seen to *succeed*; progress toward a goal is itself recorded (collect, go_to, place, make);
* **probes**: a random action of a random kind (make, place, collect, drink, go_to a material or a
  plant, attack, eat, sleep) in whatever state the player is in, favouring the action terms seen
  least, so that actions are seen to *fail* where they should;
* **survival**: drink, eat or sleep when a vital runs low, with sources the world says help (with
  no food in reach, a plant of its own: see ``Explorer._farm``); at dusk, a walk to where the
  shelter can dig in;
* **experiments**: a collect whose outcome with the tools now held what was seen leaves open
  (see ``Explorer._open``), tried while it is near, and farther afield before a tool is made.
* **the last episode's dues**: in the run's last episode, a place or make the run has never seen
  fail is tried where the world's rules say it fails (one step); while no make (or place) was seen
  to succeed, every choice not spent on survival pursues one, and one within CLOSE steps comes
  before topping up a vital that is not pressing;
* **tunnels**: a few per episode, mining through stone to a material seen but out of reach whose
  collect or drink no episode has tried (lava and diamonds lie inside mountains), then trying it;
  and whenever a goal needs a material seen only behind stone (the eight coal of a furnace).

The policy is the recorder, not a learner: it reads the world's rules to steer (what gives an
item, which materials kill or hurt when walked on, which it then avoids); the records hold only
facts, actions and outcomes. Its go_to beliefs start as common sense and learn from its moves
(a material entered is walkable, one that refuses a move is not). ``steps`` bounds the primitive
steps of each episode; steps spent uncovering the map (walking to the edge of the seen map when
a goal needs something not yet seen, or wandering) are not recorded; a walk to the edge keeps
its goal until it is reached or seen around, and a search for a material picks the edge cell
nearest by the walk there and its distance to what the material lies next to. The same
arguments give the same transitions: every draw comes from the seed, never from the clock.
"""

from __future__ import annotations

import heapq
import logging
import random
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from walle_asp.errors import EnvError
from walle_asp.records import Transition

from . import recipes
from .engine import DIRECTIONS
from .env import MarsEnv
from .scene import MOVE_ORDER, Beliefs, Scene
from .skills import CREATURES, LEAVE_AT, Skills
from .state import NIGHT_BELOW, facing_of, steps_to_night
from .world import MAKEABLE, MATERIALS, PLACEABLE, World, load_world

log = logging.getLogger(__name__)

WANDER_STEPS = 6
FRONTIER_POOL = 60
HEADING = 1.0
"""Exploring, a frontier cell one step farther along the heading is worth this many steps."""
ORES = ("coal", "iron", "diamond", "lava")
PURSUE = 0.65
"""The share of choices that pursue the current goal (the rest probe or survive)."""
CAMPAIGN_PURSUE = 0.9
"""The same share while the run has not yet seen a make (or a place) succeed."""
PLACE_FIRST = 2.5
"""The campaign makes first (a make places its stations on the way) unless its cheapest make is
estimated this many times dearer than its cheapest place (a table of four coal, a furnace of eight)."""
UNSEEN_SUCCESS = 2.0
"""The weight of a goal whose action was seen to fail and never to succeed: collecting a material,
making or placing a thing (any other drawn goal weighs 1 at most)."""
GOAL_PATIENCE = 40
"""Choices spent on one drawn goal before another is drawn (campaign goals are kept)."""
RECONSIDER = 10
SWITCH = 0.6
"""Every RECONSIDER choices a campaign goal gives way to one estimated this much cheaper."""
MAX_DEPTH = 6
LOW = 4
WEAK = 4
"""At or below this health the explorer steps away from threats rather than fight them."""
THIRSTY = 2
"""At or below this drink, a source that hurts is drunk when none that does not is known."""
TIRED = 3
"""At or below this energy the explorer sleeps where nothing hostile is in view (before looking
for food or water when energy is the lowest vital)."""
DUSK = 30
DUSK_DRINK = 7
DUSK_FOOD = 6
"""Drink and food are topped up when at or below LOW, and in the DUSK steps before night up to
these (a night in a shelter costs about five of each)."""
PREPARE = 60
NIGHT_STONES = 4
"""In the PREPARE steps before night the explorer stocks the stones a shelter walls up with."""
PLACE_MOVES = 4
ANCHOR_TRIES = 2
"""Tries at placing a station beside the ones standing before it is placed anywhere."""
COLLECT_STEPS = 3.0
KNOWN_STEPS = 15.0
UNSEEN_STEPS = 40.0
"""Estimated steps of a collect, and to first reach a material seen but out of reach, or unseen."""
FRONTIER_STEPS = 8
CHASE = 6
"""Creatures farther than this many moves are not chased: they move while the player walks."""
COOLDOWN = 40
"""Steps during which a target a navigation failed to reach is not chosen again."""
NOVEL_OUTCOME = 4.0
"""A probe whose outcome here, by the world's rules, is one the run has not yet recorded for that
action weighs this many times more (so that a drink seen only to succeed is also tried without
what it needs, and a collect seen only to fail is tried once the tool is held)."""
CLOSE = 30
"""Estimated steps within which the run's last episode puts a first make (or place) before a vital
that is not pressing (see Explorer._close_to_a_first_success)."""
SWORDS = ("wood_sword", "stone_sword", "iron_sword")
EVADE = "evade"
WAIT = "wait"
"""What the survival rules answer at dusk by the shelter's site: an unrecorded noop."""
EXPLORE = "explore"
"""What the goal planner answers when what it needs is not on the map seen so far."""
RESERVE = 4
"""Steps kept back at the end of an episode, so that no skill is cut short by the budget."""
APPROACH_KEEP = 2
"""Moves of a collect's walk left to the skill itself (see Explorer._approach)."""
APPROACH_REPLANS = 4
"""Plans of a collect's walk, when a creature stops one (see Explorer._approach)."""
MAX_IDLE = 8
"""Choices in a row that moved nothing before a noop lets time pass (so every episode ends)."""
SITE_RADIUS = 40
"""How far (in moves) a shelter site is sought at dusk."""
DUSK_WAIT = 6
"""Steps before dark at which the walk to the shelter site is to arrive."""
EXPERIMENT = 0.6
"""Chance, per choice, of trying a collect within reach whose outcome what was seen leaves open."""
EXPERIMENT_MOVES = 8
"""How far (in moves) an experiment's material may lie."""
EXPERIMENT_FAR = 20
"""How far, when the next step makes a tool (the last chance to try without it)."""
DIGS = 2
DIG = 0.5
DIG_STONES = 8
DIG_REACH = 40
"""Tunnels per episode through stone (each mined stone a recorded collect) to a material seen but
out of reach whose collect or drink no episode has tried: lava and diamonds lie inside mountains,
and common sense about them is what a run that never reaches them leaves untested. Taken with
chance DIG per choice while one is open, at most DIG_STONES stones and DIG_REACH steps long."""
CLEAR_COLLECTS = 3
"""Collects a tunnel makes at most in one cell after its stone (see Explorer._clear)."""
UNSEEN_SEEKS = 5
"""Frontier walks per episode, before a tool is made, toward materials not yet seen whose collect
holding the tools now held was never tried (once the tool is made, it never will be)."""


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
        avoid = world.harmful_ground() & set(world.walkable)
        self.beliefs = Beliefs(walkable={"grass", "sand", "path"}, avoid=avoid)
        self.scene = Scene(self.env.engine.area, beliefs=self.beliefs, learn_materials=True)
        self.skills = Skills(self.env, self.scene, run_seed=seed)
        self.seen: Counter = Counter()
        # per collect or drink action: the tools held at each success and at each certain failure
        self.outcomes: dict[str, list[tuple[frozenset[str], bool]]] = {}
        self.experimented: set[tuple[str, frozenset[str]]] = set()
        self.required = tuple(sorted({i for r in world.collect.values() for i in r.require} - set(MAKEABLE)))
        self.stations = frozenset(s for r in world.make.values() for s in r.nearby)
        # per make done holding its items: the stations near it (see _short_of_a_station)
        self.made_near: set[tuple[str, frozenset[str]]] = set()
        self.transitions: list[Transition] = []
        # per episode run: the primitive steps it reached, and whether it ended in death
        self.episode_ends: list[tuple[int, bool]] = []
        self.last = False
        self.can_exist = _can_exist(world)
        self.gains = _collect_gains(world)
        self.habitats = _habitats(world)
        # darkness spawns zombies: when they can hurt, the night is waited out in a shelter
        zombie = world.npc_objects.get("zombie")
        self.night_danger = zombie is not None and (
            (zombie.attackable and zombie.closable_health_damage_func < 0 and (zombie.closable or zombie.can_walk))
            or zombie.shoots)

    def run(self, episodes: int) -> list[Transition]:
        for _ in self.episodes(episodes):
            pass
        return self.transitions

    def episodes(self, count: int) -> Iterator[list[Transition]]:
        """Run ``count`` episodes one at a time, the last one marked (see run_episode), yielding
        each one's transitions."""
        for episode in range(count):
            yield self.run_episode(episode, last=episode == count - 1)

    # ------------------------------------------------------------------ one episode

    def run_episode(self, episode: int, last: bool = False) -> list[Transition]:
        """Run one episode (seeded by the run seed and ``episode``); return its transitions.
        ``last``: the run's last episode, which owes what the run has not yet shown (see
        _owed_failure)."""
        start = len(self.transitions)
        self._begin(episode)
        self.last = last
        idle = 0
        while not self.env.done and self.left() > RESERVE:
            used = self.used
            self._act()
            idle = idle + 1 if self.used == used else 0
            if idle >= MAX_IDLE and not self.env.done:
                self.skills.primitive("noop")  # nothing chosen could move: let time pass
                self.used += 1
                idle = 0
        self.episode_ends.append((self.env.step_count, self.env.player.inventory["health"] <= 0))
        return self.transitions[start:]

    def _begin(self, episode: int) -> None:
        self.rng = random.Random(episode_seed(self.seed, episode))
        self.skills.begin_episode(episode_seed(self.seed, episode), episode)
        self.used = 0
        self.shelter_failed_at = -1
        self.campaign_first: str | None = None
        self.cooling: dict[str, int] = {}
        self.dig_cooling: dict[str, int] = {}
        self.goal: tuple | None = None
        self.goal_age = 0
        self.anchor_failures: dict[str, int] = {}
        self.heading = self.rng.choice(sorted(DIRECTIONS.values()))
        self.lost_sites = 0
        self.unseen_seeks = 0
        self.digs = 0
        self._dist_key = None
        self.queued: tuple[str, tuple[str, ...], list[str]] | None = None
        self.frontier_goal: tuple[str | None, tuple[int, int]] | None = None

    def _act(self) -> None:
        action = self._choose()
        if isinstance(action, Walk):
            self._walk(action.moves)
            if self.env.done:
                return
            action = action.then
            if _fleeting(action, self.scene):
                return  # what was walked toward is out of sight: going on would fail by chance
        if action == WAIT:
            self.skills.primitive("noop")
            self.used += 1
        elif isinstance(action, Seek):
            self._explore_frontier(action.material)
        elif isinstance(action, Dig):
            recorded = len(self.transitions)
            self._tunnel(action)
            if len(self.transitions) == recorded:  # the way was not as mapped: not again for a while
                self.dig_cooling[action.material] = self.used + COOLDOWN
        elif action == EXPLORE:
            self._explore_frontier()
        elif action == EVADE:
            self._evade()
        elif action is None or not self._affordable(action):
            self._wander()
        else:
            if not self._approach(action) or self.env.done:
                return
            self._run(action)

    def _run(self, action: str) -> None:
        """Run ``action``'s skill from here and record its transition."""
        held = self._held()
        if action.startswith("make(") and self._holds_for(_target_of(action)):
            self.made_near.add((_target_of(action), self._stations_near()))
        try:
            result = self.skills.run(action, max_steps=self.left() - 1)
        except EnvError:
            if not self.env.done:
                raise
            # a skill that stepped on after the episode ended (skills._unwall): no record
            log.warning("%s: the episode ended inside %s", self.world.name, action)
            self.used = self.steps
            return
        self.used += result.steps
        t = result.transition
        if action == "shelter" and not t.success:
            self.shelter_failed_at = self.env.engine.step_count // 50
        self.transitions.append(t)
        self.seen[(t.action, t.success)] += 1
        if t.action.startswith(("collect(", "drink(")) and (t.success or not t.stochastic):
            self.outcomes.setdefault(t.action, []).append((held, t.success))
        if t.action.startswith("go_to(") and not t.success and t.stochastic:
            self.cooling[t.action[len("go_to("):-1]] = self.used + COOLDOWN
        if result.steps == 0 and not t.success:
            self._wander()

    def _approach(self, action: str) -> bool:
        """Unrecorded moves along the plan to a collect's (or a drink's) material, all but the last
        APPROACH_KEEP: what a long walk meets (a creature in the way, a fall) is no part of what
        collecting needs, and the record is kept to the collect itself. A creature or a plant only
        remembered is walked toward until it is in view; False when it is not there any more (the
        action is then not done: it would fail by chance)."""
        if _fleeting(action, self.scene):
            walked = False
            for _ in range(APPROACH_REPLANS):
                plan = self.scene.plan(_nav_target(action, self.scene))
                if plan is None or not plan.moves or self.env.done:
                    break
                used = self.used
                self._walk(plan.moves[: max(1, len(plan.moves) - APPROACH_KEEP)])
                if self.used == used:
                    break
                walked = True
                if not _fleeting(action, self.scene):
                    return True
            # never in reach, it fails for certain (and is recorded); walked to and gone, by chance
            return not (walked and _fleeting(action, self.scene))
        if not action.startswith(("collect(", "drink(")):
            return True
        for _ in range(APPROACH_REPLANS):  # a walk stopped by a creature in the way plans around it
            plan = self.scene.plan(_target_of(action))
            if plan is None or len(plan.moves) <= APPROACH_KEEP or self.env.done:
                return True
            used = self.used
            self._walk(plan.moves[:-APPROACH_KEEP])
            if self.used == used:
                return True
        return True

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
        self._move_on((direction,) * WANDER_STEPS)

    def _move_on(self, moves) -> None:
        """Unrecorded moves, stopped by a move that is not safe, one that leaves the player where
        it stood, or the budget."""
        for direction in moves:
            if self.env.done or self.left() <= RESERVE or not self._safe_move(direction):
                return
            start = self.scene.pos
            self.skills.primitive(f"move_{direction}")
            self.used += 1
            if self.scene.pos == start:
                return

    def _walk(self, moves: tuple[str, ...]) -> None:
        """Unrecorded moves, stopped by a move that is not safe or by the budget."""
        for direction in moves:
            if self.env.done or self.left() <= RESERVE + 1 or not self._safe_move(direction):
                return
            self.skills.primitive(f"move_{direction}")
            self.used += 1

    def _dig(self) -> "Dig | None":
        """A tunnel to the nearest material seen but out of reach whose collect (or drink) was
        never tried, when stone can be mined now (see DIGS)."""
        if self.digs >= DIGS or not self._expected("collect(stone)"):
            return None
        reachable = self._reachable()
        targets = [m for m in sorted(self.world.collect) if m in self.scene.known and m not in reachable
                   and not self.seen[(self._collect_action(m), True)] and not self.seen[(self._collect_action(m), False)]]
        return self._tunnel_to(targets) if targets else None

    def _tunnel_to(self, targets: list[str]) -> "Dig | None":
        """The tunnel of :meth:`_tunnel_path` to one of ``targets``, when stone can be mined now."""
        found = self._tunnel_path(targets) if self._expected("collect(stone)") else None
        return Dig(found[1], found[0]) if found is not None else None

    def _tunnel_path(self, targets: list[str]) -> tuple[tuple[tuple[int, int], ...], str] | None:
        """The cheapest cells (a step each, a mined stone three) from here to a cell beside one of
        ``targets``, over cells believed enterable or of stone (seen, no creature on it). A target
        a move would enter (lava where it is walked on) is faced only by walking toward it: its
        cell must be the one ahead of the last move."""
        scene = self.scene
        enter = scene.enterable()
        mineable = scene.holding("stone")
        for cell in scene.objects:
            mineable[cell] = False
        spots = {m: scene.holding(m) for m in targets}
        straight = [m for m in targets if m in self.beliefs.walkable or m in self.beliefs.avoid]
        near = {m: _dilate4(spots[m]) & ~spots[m] & (enter | mineable) for m in targets if m not in straight}

        def arrived(cell: tuple[int, int], heading: int) -> str | None:
            for m in targets:
                if m in near:
                    if near[m][cell]:
                        return m
                elif heading >= 0:
                    dx, dy = DIRECTIONS[MOVE_ORDER[heading]]
                    ahead = (cell[0] + dx, cell[1] + dy)
                    if scene.inside(ahead) and spots[m][ahead]:
                        return m
            return None

        start = (scene.pos, -1)
        best = {start: 0}
        back: dict[tuple[tuple[int, int], int], tuple[tuple[int, int], int]] = {}
        queue = [(0, 0, scene.pos, -1)]
        while queue:
            cost, stones, cell, heading = heapq.heappop(queue)
            state = (cell, heading)
            if best.get(state) != cost:
                continue
            found = arrived(cell, heading) if cell != scene.pos else None
            if found is not None:
                path = [state]
                while path[-1] in back:
                    path.append(back[path[-1]])
                return tuple(c for c, _ in reversed(path[:-1])), found
            if cost >= DIG_REACH:
                continue
            for index, name in enumerate(MOVE_ORDER):
                dx, dy = DIRECTIONS[name]
                nxt = (cell[0] + dx, cell[1] + dy)
                if not scene.inside(nxt):
                    continue
                mined = bool(mineable[nxt])
                if not (enter[nxt] or mined) or stones + mined > DIG_STONES:
                    continue
                step = cost + (3 if mined else 1)
                key = (nxt, index)
                if key not in best or step < best[key]:
                    best[key] = step
                    back[key] = state
                    heapq.heappush(queue, (step, stones + mined, nxt, index))
        return None

    def _tunnel(self, dig: "Dig") -> None:
        """Follow the dig's cells, mining (recorded collects) the stone on the way, then try the
        material's collect or drink if it is now in reach."""
        for cell in dig.cells:
            here = self.scene.pos
            direction = next((n for n, (dx, dy) in DIRECTIONS.items() if (here[0] + dx, here[1] + dy) == cell), None)
            if direction is None or self.env.done or self.left() <= RESERVE + 4:
                return
            if self.env.engine.world[cell][0] == "stone":
                if tuple(int(v) for v in self.env.player.facing) != DIRECTIONS[direction]:
                    self.skills.primitive(f"move_{direction}")  # refused by the stone: turns to face it
                    self.used += 1
                if self.env.done or tuple(int(v) for v in self.env.player.facing) != DIRECTIONS[direction]:
                    return
                self._run("collect(stone)")
                if self.env.done or self.env.engine.world[cell][0] == "stone" or not self._clear(cell):
                    return
            if not self._safe_move(direction):
                return
            self.skills.primitive(f"move_{direction}")
            self.used += 1
            if self.scene.pos == here:
                return
        action = self._collect_action(dig.material)
        if not self.env.done and dig.material in self._reachable() and self._affordable(action):
            if self._approach(action) and not self.env.done:
                self._run(action)

    def _clear(self, cell: tuple[int, int]) -> bool:
        """Collect, from where the player stands facing it, what mining a tunnel's stone left in
        ``cell`` until it can be walked on (at most CLEAR_COLLECTS collects, each one the world lets
        succeed and each changing the cell): where mined stone leaves a tree, a tunnel that stopped
        at the tree mined one stone a time, the whole episode long (w3003, whose table costs eight
        coal from diamonds inside the mountain). False when the cell stays in the way."""
        for _ in range(CLEAR_COLLECTS):
            left = self.env.engine.world[cell][0]
            if left in self.beliefs.walkable or left in self.beliefs.avoid:
                return True
            action = self._collect_action(left)
            if not self._expected(action):
                return False
            self._run(action)
            if self.env.done or self.env.engine.world[cell][0] == left:
                return False
        return self.env.engine.world[cell][0] in self.beliefs.walkable

    def _explore_frontier(self, seek: str | None = None) -> None:
        """Walk (unrecorded) toward a cell at the edge of the seen map: when seeking a material,
        one near what it lies next to (if any such is seen), else one along the episode's heading
        (turned when nothing lies ahead), so that the walk uncovers new ground."""
        edge = self.scene.frontier()
        frontier = edge[:FRONTIER_POOL]
        if not frontier:
            blocker = self._blocker()
            if blocker is not None and self._affordable(f"attack({blocker})"):
                self._run(f"attack({blocker})")
            else:
                self._wander()
            return
        if self.frontier_goal is not None and self.frontier_goal[0] == seek and self.frontier_goal[1] in edge:
            cell = self.frontier_goal[1]  # kept until it is reached or seen around: no walking to and fro
        else:
            around = self.habitats.get(seek, frozenset()) if seek else frozenset()
            spots = np.argwhere(self.scene.seen & np.isin(self.scene.material, self._ids(sorted(around)))) if around else ()
            if len(spots):
                dist = self._distances()
                ranked = sorted(frontier, key=lambda c: (int(np.abs(spots - np.array(c)).sum(axis=1).min()) + int(dist[c]), c))
            else:
                ranked = self._ahead(frontier)
            cell = self.rng.choice(ranked[:3])
            self.frontier_goal = (seek, cell)
        self._move_on((self.scene.path_to(cell) or ())[:FRONTIER_STEPS])

    def _blocker(self) -> str | None:
        """A creature next to the player that can be killed without harm, when no edge of the
        seen map can be reached: one standing in the only way out of a tunnel or a nook."""
        px, py = self.scene.pos
        for (x, y), kind in sorted(self.scene.visible.items()):
            spec = self.world.npc_objects.get(kind)
            if abs(x - px) + abs(y - py) == 1 and kind in CREATURES and spec is not None and spec.defeatable and not spec.killing_hurts:
                return kind
        return None

    def _ahead(self, frontier: list[tuple[int, int]]) -> list[tuple[int, int]]:
        """Frontier cells ranked by how far they lie along the heading, for their distance."""
        px, py = self.scene.pos
        dist = self._distances()
        for _ in range(4):
            hx, hy = self.heading
            ahead = [c for c in frontier if (c[0] - px) * hx + (c[1] - py) * hy > 0]
            if ahead:
                return sorted(ahead, key=lambda c: (int(dist[c]) - HEADING * ((c[0] - px) * hx + (c[1] - py) * hy), c))
            self.heading = (-hy, hx) if self.rng.random() < 0.5 else (hy, -hx)
        return frontier

    def _safe_move(self, direction: str) -> bool:
        """The cell that way is on the map, free of creatures, and not of a material to avoid."""
        dx, dy = DIRECTIONS[direction]
        x, y = self.scene.pos[0] + dx, self.scene.pos[1] + dy
        material, obj = self.env.engine.world[(x, y)]
        return material is not None and obj is None and material not in self.beliefs.avoid

    def _affordable(self, action: str) -> bool:
        target = _target_of(action)
        if action.startswith(("attack(", "eat(")) and self._fatal_kill(target):
            return False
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

    def _choose(self) -> str | Walk | None:
        close = self._close_to_a_first_success()
        if close is not None:
            return close
        urgent = self._survival()
        if urgent is not None:
            return urgent
        owed = self._owed_failure()
        if owed is not None:
            return owed
        if self.last and self._campaign() is not None:
            action = self._pursue()  # the run's last chance to see a make (or a place) succeed
            if action is not None:
                return action
        queued = self._queued_trial()
        if queued is not None:
            return queued
        if self.rng.random() < EXPERIMENT:
            trial = self._experiment(EXPERIMENT_MOVES)
            if trial is not None:
                return trial
        dig = self._dig()
        if dig is not None and self.rng.random() < DIG:
            self.digs += 1
            return dig
        if self.rng.random() < (PURSUE if self._campaign() is None else CAMPAIGN_PURSUE):
            action = self._pursue()
            if _exploring(action):
                if self._campaign() is not None or self.rng.random() < 0.5:
                    return action
            elif action is not None:
                return self._last_chance(action)
        return self._last_chance(self._probe())

    def _last_chance(self, action: str | Walk | None) -> str | Walk | None:
        """Before a tool is made, the collects whose outcome without it is still open, farther
        afield (EXPERIMENT_FAR), else a few walks to find materials not yet seen (UNSEEN_SEEKS):
        once made, a tool is never lost."""
        make = action.then if isinstance(action, Walk) else action
        if isinstance(make, str) and make.startswith("make(") and _target_of(make) in MAKEABLE and not self._have(_target_of(make)):
            trial = self._experiment(EXPERIMENT_FAR)
            if trial is not None:
                return trial
            if self.unseen_seeks < UNSEEN_SEEKS:
                held = self._held()
                unseen = [m for m in sorted(self.world.collect) if m not in self.scene.known and self._open(self._collect_action(m), held)]
                if unseen:
                    self.unseen_seeks += 1
                    return Seek(self.rng.choice(unseen))
        return action

    def _survival(self) -> str | None:
        inv = self.env.player.inventory
        night = self.env.engine.daylight < NIGHT_BELOW
        shelter = night and self.night_danger and self.shelter_failed_at != self.env.engine.step_count // 50
        if shelter and min(inv["drink"], inv["food"]) > LEAVE_AT:
            return "shelter"
        reachable = self._reachable()
        threats = self._threats_close()
        if threats and inv["health"] <= WEAK and self._evade_direction():
            return EVADE
        for kind in threats:
            spec = self.world.npc_objects[kind]
            hurts = spec.killing_hurts
            chases = spec.closable and spec.can_walk
            if hurts and not chases and self._evade_direction():
                return EVADE  # killing it would hurt too, and it can be left behind
            if kind in reachable and not self._fatal_kill(kind):
                return f"attack({kind})"
        sword = self._sword_now()
        if sword is not None:
            return f"make({sword})"
        to_night = steps_to_night(self.env.engine.step_count, PREPARE) if self.night_danger else PREPARE + 1
        dusk = 0 < to_night <= DUSK
        seek = None
        if inv["drink"] <= (DUSK_DRINK if dusk else LOW):
            sources = self._drink_sources() or (self._drink_sources(harmful=True) if inv["drink"] <= THIRSTY and inv["health"] > WEAK else [])
            for material in sources:
                if material in reachable and not self._short_for(material):
                    return self._collect_action(material)
            for kind in self._food_sources(thirst=True):
                if _aim(kind) in reachable:
                    return self._eat(kind)
            for material in sources:
                short = self._short_for(material)
                if short and inv["drink"] <= LOW:
                    step = self._gather(short, depth=0)
                    if step is not None and not _exploring(step):
                        return step
            seen = [m for m in sources if m in self.scene.known and not self._short_for(m)]
            if inv["drink"] <= LOW and seen and not set(seen) & reachable:
                dig = self._tunnel_to(seen)  # seen behind stone (lava in a cave)
                if dig is not None:
                    return dig
            if inv["drink"] <= LOW and sources and not set(sources) & self.scene.known:
                seek = Seek(sources[0])  # nothing that gives drink seen yet: food in reach first
        if inv["food"] <= (DUSK_FOOD if dusk else LOW):
            for target in self._food_sources():
                if _aim(target) in reachable:
                    return self._eat(target)
            for material in self._feeding_materials(inv["drink"]):
                if material in reachable and not self._short_for(material):
                    return self._collect_action(material)
        if self._tired_most():
            return "sleep"  # before a search: out of energy, health drains as it does without food
        if inv["food"] <= LOW:
            farm = self._farm(reachable)
            if farm is not None:
                return farm
        if seek is not None:
            return seek
        if shelter:
            return "shelter"  # a vital at its end and nothing to mend it: the night is waited out
        if inv["energy"] <= TIRED and not self._hostile_in_view():
            return "sleep"
        if 0 < to_night <= PREPARE:
            stones = self._stones_for_the_night(to_night)
            if stones is not None:
                return stones
            return self._to_shelter(to_night)
        return None

    def _fatal_kill(self, kind: str | None) -> bool:
        """Killing ``kind`` costs health, and the kill with one blow of its own would leave none."""
        spec = self.world.npc_objects.get(kind) if kind in CREATURES else None
        return spec is not None and spec.kill_loss > 0 and self.env.player.health <= spec.kill_loss + spec.bite_loss

    def _tired_most(self) -> bool:
        """Energy is low and no higher than food or drink, and sleep is safe: no zombie or skeleton
        in view (none close enough to hurt, once energy is at its last point)."""
        inv = self.env.player.inventory
        if inv["energy"] > min(TIRED, inv["food"], inv["drink"]):
            return False
        if inv["energy"] <= 1:
            return not self._threats_close()
        return not self._hostile_in_view()

    def _hostile_in_view(self) -> bool:
        return bool(set(self.scene.visible.values()) & {"zombie", "skeleton"})

    def _to_shelter(self, to_night: int) -> Walk | str | None:
        """At dusk, a walk to where the night's shelter can dig in, timed to arrive DUSK_WAIT steps
        before dark, and a wait there: digging in takes a few steps, and in the dark zombies come."""
        entrance = self.skills.shelter_site(SITE_RADIUS)
        if entrance is None:
            return None
        moves = self.scene.path_to(entrance)
        if moves is None or to_night > len(moves) + DUSK_WAIT:
            return None
        return Walk(tuple(moves), WAIT) if moves else WAIT

    def _stones_for_the_night(self, to_night: int) -> str | None:
        """A step toward the stones a shelter walls itself in with, when they can be had in time."""
        rule = self.world.place.get("stone")
        if rule is None or len(rule.uses) != 1:
            return None
        (item, each), = rule.uses.items()
        want = min(NIGHT_STONES * each, self.world.max_of(item))
        if self._have(item) >= want:
            return None
        best = recipes.item_cost(self.world, item, want - self._have(item), self._collect_cost, self._inventory(), self._standing())
        if best is None or best[0] > to_night:
            return None
        action = self._acquire(item, want, depth=0)
        return None if _exploring(action) else action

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
            shooter = spec.shoots and distance <= 5
            if melee or shooter:
                out.add((distance, kind))
        return [kind for _, kind in sorted(out)]

    def _drink_sources(self, harmful: bool = False) -> list[str]:
        """Materials whose collecting or drinking gives drink (those that hurt only if ``harmful``),
        the ones needing nothing first."""
        out = [m for m, (drink, _food, harm) in self.gains.items() if drink > 0 and (harm >= 0) != harmful]
        return sorted(out, key=lambda m: (bool(self.world.collect[m].require), m))

    def _feeding_materials(self, drink: int) -> list[str]:
        """Materials whose collecting or drinking gives food without harm (in some worlds water
        feeds), less those that cost drink while drink is at LOW or below."""
        out = [m for m, (thirst, food, harm) in self.gains.items() if food > 0 and harm >= 0 and (thirst >= 0 or drink > LOW)]
        return sorted(out, key=lambda m: (bool(self.world.collect[m].require), m))

    def _short_for(self, material: str) -> dict[str, int]:
        """What collecting ``material`` requires that is not held."""
        return {i: n for i, n in self.world.collect[material].require.items() if self._have(i) < n}

    def _farm(self, reachable: set[str]) -> str | None:
        """With no food in reach, a plant of one's own where the world's plants feed (one grows
        back after it is eaten): one in view not yet ripe is waited for, one remembered out of
        view walked back to, a sapling held is planted, else one is collected where the world
        gives it."""
        if "plant" not in self._food_sources() or "plant" not in self.world.place:
            return None
        if "plant" in reachable:
            return WAIT if "plant" in self.scene.visible.values() else "go_to(plant)"
        rule = self.world.place["plant"]
        if all(self._have(i) >= n for i, n in rule.uses.items()):
            if facing_of(self.env) in rule.where and not self._walls_in(self.scene.front()):
                return "place(plant)"
            ground = [m for m in sorted(rule.where) if m in reachable and m not in self.world.harmful_ground()]
            return f"go_to({ground[0]})" if ground else None
        for material, collect in sorted(self.world.collect.items()):
            if "sapling" in collect.receive and material in reachable and not self._short_for(material):
                return self._collect_action(material)
        return None

    def _food_sources(self, thirst: bool = False) -> list[str]:
        """What can be eaten for food (for drink, if ``thirst``: in some worlds a cow quenches)
        without harm."""
        out = []
        for kind, spec in self.world.npc_objects.items():
            gain = spec.inc_thirst_func if thirst else spec.inc_food_func
            if spec.eatable and gain > 0 and spec.eat_health_damage_func >= 0:
                out.append(kind)
        return sorted(out)

    def _eat(self, target: str) -> str | Walk:
        """Eat ``target`` (in reach): a creature too far to chase is walked near first."""
        plan = self.scene.plan(target) if target in CREATURES else None
        if plan is not None and len(plan.moves) > CHASE:
            return Walk(plan.moves[: len(plan.moves) - CHASE // 2], f"eat({target})")
        return f"eat({target})"

    def _probe(self) -> str:
        reachable = sorted(self._reachable())
        known = sorted(self.scene.known)
        seen_kinds = sorted(set(self.scene.visible.values()))
        options: list[tuple[str, float]] = []
        for tool in MAKEABLE:
            options.append((f"make({tool})", 1.0))
        walls_in = self._walls_in(self.scene.front())
        for thing in PLACEABLE:
            if not (walls_in and self._expected(f"place({thing})")):
                options.append((f"place({thing})", 1.0))
        for material in MATERIALS:
            weight = 0.9 if material in reachable else (0.15 if material in known else 0.05)
            options.append((self._collect_action(material), weight))
        for target in MATERIALS + ("plant", "ripe_plant"):  # not a creature: a chase ends where it walks
            options.append((f"go_to({target})", 0.12 if target in reachable else 0.04))
        for kind in seen_kinds:
            if kind in CREATURES and kind in reachable:
                options.append((f"attack({kind})", 0.5))
                options.append((f"eat({kind})", 0.4))
            elif kind in ("plant", "ripe_plant") and kind in reachable:  # never an arrow: it flies on
                options.append((f"attack({kind})", 0.15))
        if "plant" in known or "ripe_plant" in known:
            options.append(("eat(plant)", 0.4))
        options.append(("sleep", 0.25))
        weights = [w * self._novelty(a) / (1 + self.seen[(a, True)] + self.seen[(a, False)]) ** 0.5 for a, w in options]
        return self.rng.choices([a for a, _ in options], weights=weights)[0]

    def _held(self) -> frozenset[str]:
        """The tools held, and any other item some collect of this world requires (a sapling to
        drink water): what a collect needs is told apart by what is held when it is tried."""
        return frozenset(t for t in MAKEABLE + self.required if self._have(t) > 0)

    def _open(self, action: str, held: frozenset[str]) -> bool:
        """Whether the outcome of ``action`` holding ``held`` is left open by what was seen, if
        an action needs some set of items: not when every item held at all its successes is held
        (it succeeds), nor when all that is held was held at a failure (it fails)."""
        outcomes = self.outcomes.get(action, ())
        successes = [h for h, ok in outcomes if ok]
        if successes and frozenset.intersection(*successes) <= held:
            return False
        return not any(held <= h for h, ok in outcomes if not ok)

    def _experiment(self, reach: int) -> str | None:
        """The nearest collect within ``reach`` moves whose outcome holding what is held now
        was never seen and is left open (see _open): tools are never lost, so the only time to
        learn what a material does *not* need is before the tools are made."""
        held = self._held()
        best = None
        for material in sorted(self._reachable()):
            if material not in self.world.collect:
                continue
            action = self._collect_action(material)
            if (action, held) in self.experimented or not self._open(action, held):
                continue
            length = self.skills.plan_length(_nav_target(action, self.scene))
            if length is not None and length <= reach and (best is None or length < best[0]):
                best = (length, action)
        if best is None or not self._affordable(best[1]):
            return None
        self.experimented.add((best[1], held))
        return best[1]

    def _novelty(self, action: str) -> float:
        expected = self._expected(action)
        return NOVEL_OUTCOME if expected is not None and not self.seen[(action, expected)] else 1.0

    def _walls_in(self, cell: tuple[int, int], stand: tuple[int, int] | None = None) -> bool:
        """Whether filling ``cell`` would shut the player in (see ``Scene.shuts_in``) while it
        cannot mine stone to dig its way out: a table set in the one gap of a nook, with no
        pickaxe, walls it in for the rest of the episode."""
        return not self._expected("collect(stone)") and self.scene.shuts_in(cell, stand)

    def _expected(self, action: str) -> bool | None:
        """Whether ``action`` would succeed from here by what the world asks of the inventory and
        the stations nearby (None for actions whose outcome turns on more than that)."""
        kind, target = action.split("(")[0], _target_of(action)
        if kind in ("collect", "drink"):
            rule = self.world.collect.get(target)
            return rule is not None and all(self._have(i) >= n for i, n in rule.require.items())
        if kind == "place":
            rule = self.world.place.get(target)
            return rule is not None and all(self._have(i) >= n for i, n in rule.uses.items())
        if kind == "make":
            rule = self.world.make.get(target)
            if rule is None:
                return False
            near = set(self.env.engine.world.nearby(self.env.player.pos, 1)[0])
            return all(s in near for s in rule.nearby) and all(self._have(i) >= n for i, n in rule.uses.items())
        return None

    # ------------------------------------------------------------------ goals through the tech tree

    def _pursue(self) -> str | Walk | None:
        """The next step toward the current goal: the run's campaign first, then drawn goals."""
        for _ in range(4):
            if self.goal is None or self._stale(self.goal):
                self.goal = self._new_goal()
                self.goal_age = 0
            if self.goal is None:
                return None
            self.goal_age += 1
            action = self._advance(self.goal, depth=0)
            if action is not None:
                return action
            self.goal = None
        return None

    def _campaign(self) -> str | None:
        """The kind of goal the run has not yet seen succeed: make first, then place, unless the
        episode's first look found making far dearer than placing (see PLACE_FIRST)."""
        unseen = [k for k in ("make", "place") if not any(ok and a.startswith(f"{k}(") for (a, ok) in self.seen)]
        if len(unseen) < 2:
            return unseen[0] if unseen else None
        if self.campaign_first is None:
            make, place = self._cheapest("make"), self._cheapest("place")
            dear = place is not None and (make is None or make.cost > PLACE_FIRST * place.cost)
            self.campaign_first = "place" if dear else "make"
        return self.campaign_first

    def _stale(self, goal: tuple) -> bool:
        if self._reached(goal):
            return True
        if self._campaign() is None:
            return self.goal_age > GOAL_PATIENCE
        if goal[0] != self._campaign():
            return True
        if self.goal_age % RECONSIDER:
            return False
        now = recipes.estimate(self.world, goal, self._collect_cost, self._inventory(), self._standing())
        best = self._cheapest(goal[0])
        return now is None or (best is not None and best.goal != goal and best.cost < SWITCH * now.cost)

    def _reached(self, goal: tuple) -> bool:
        if goal[0] == "item":
            return self._have(goal[1]) >= goal[2]
        last = self.transitions[-1] if self.transitions else None
        action = self._collect_action(goal[1]) if goal[0] == "collect" else f"{goal[0]}({goal[1]})"
        return last is not None and last.action == action and last.success

    def _new_goal(self) -> tuple | None:
        campaign = self._campaign()
        if campaign is not None:
            best = self._cheapest(campaign)
            if best is not None:
                return best.goal
        goals = [("make", t) for t in self.world.make] + [("place", p) for p in self.world.place]
        goals += [("item", i, 1) for i in sorted({i for r in self.world.collect.values() for i in r.receive if i != "drink"})]
        weights = []
        for goal in goals:
            action = f"{goal[0]}({goal[1]})"
            done = self.seen[(action, True)] if goal[0] != "item" else 0
            failed_only = goal[0] != "item" and not done and self.seen[(action, False)]
            weights.append(UNSEEN_SUCCESS if failed_only else 1.0 / (1 + done))
        for material in self._never_collected():
            goals.append(("collect", material))
            weights.append(UNSEEN_SUCCESS)
        return self.rng.choices(goals, weights=weights)[0] if goals else None

    def _collect_action(self, material: str) -> str:
        return f"drink({material})" if material in self.world.drink else f"collect({material})"

    def _never_collected(self) -> list[str]:
        """Materials whose collecting (or drinking) was seen to fail and never to succeed: what the
        run has not yet shown about them is what they need."""
        return [m for m in self.world.collect if self.seen[(self._collect_action(m), False)] and not self.seen[(self._collect_action(m), True)]]

    def _cheapest(self, kind: str) -> recipes.Estimate | None:
        return recipes.cheapest(self.world, kind, self._collect_cost, self._inventory(), self._standing())

    def _have(self, item: str) -> int:
        return self.env.player.inventory.get(item, 0)

    def _inventory(self) -> dict[str, int]:
        return dict(self.env.player.inventory)

    def _advance(self, goal: tuple, depth: int) -> str | Walk | None:
        """The next action toward ``goal``: stock every item it needs (its stations' too), then
        place the stations side by side, then act; EXPLORE when what it needs is not in reach;
        None when it cannot be reached from here."""
        if depth > MAX_DEPTH:
            return None
        kind, name = goal[0], goal[1]
        if kind == "item":
            return self._acquire(goal[1], goal[2], depth)
        if kind == "collect":
            need = self._short_for(name)
            if need:
                return self._gather(need, depth)
            return self._collect_action(name) if name in self._reachable() else self._mine_to(name) or Seek(name)
        if kind == "place":
            demand, missing = recipes.demand_of(self.world, goal)
        else:
            standing = self._standing(self.world.make[name].nearby)
            demand, missing = recipes.demand_of(self.world, goal, standing)
        need = {i: min(n, self.world.max_of(i)) for i, n in demand.items() if self._have(i) < min(n, self.world.max_of(i))}
        if need:
            return self._gather(need, depth)
        if kind == "place":
            return self._place(name, anchors=())
        rule = self.world.make[name]
        if missing:
            station = missing[0]
            short = {i: n for i, n in self.world.place[station].uses.items() if self._have(i) < n}
            if short:
                return self._gather(short, depth)
            anchors = tuple(s for s in rule.nearby if s not in missing)
            return self._short_of_a_station(station, anchors, self._place(station, anchors=anchors))
        near = set(self.env.engine.world.nearby(self.env.player.pos, 1)[0])
        if all(s in near for s in rule.nearby) and 0 not in self.scene.pos:
            return f"make({name})"
        site = self._site(rule.nearby)
        if site is None:
            self.lost_sites += 1
            return None
        return Walk(self.scene.path_to(site) or (), f"make({name})")

    def _short_of_a_station(self, station: str, anchors: tuple[str, ...], step: str | Walk | None) -> str | Walk | None:
        """Before ``station`` is placed beside ``anchors``: each make that needs exactly those
        stations and was never done with ``anchors`` alone near, its items held, tried where the
        player is about to stand (the first at the walk's end, the others right after it).
        Otherwise stations are only ever seen all together or not at all, and nothing tells which
        of them a make needs (a stone sword that needs a furnace besides the table)."""
        beside = anchors and self.anchor_failures.get(station, 0) < ANCHOR_TRIES  # the walk ends by them
        if not beside or not isinstance(step, Walk) or not step.then.startswith("place("):
            return step
        trials = self._station_trials(station, anchors)
        if not trials:
            return step
        self.queued = (station, anchors, trials[1:])
        return Walk(step.moves, trials[0])

    def _station_trials(self, station: str, anchors: tuple[str, ...]) -> list[str]:
        out = []
        for name, rule in sorted(self.world.make.items()):
            if station in rule.nearby and set(rule.nearby) - {station} == set(anchors) and (name, frozenset(anchors)) not in self.made_near:
                if self._holds_for(name):
                    out.append(f"make({name})")
        return out

    def _holds_for(self, tool: str) -> bool:
        rule = self.world.make.get(tool)
        return rule is not None and all(self._have(i) >= n for i, n in rule.uses.items())

    def _close_to_a_first_success(self) -> str | Walk | None:
        """In the run's last episode, the next step toward a make (or a place) the run has never
        seen succeed, before topping up a vital, when it is within CLOSE steps and nothing is
        pressing (no threat near, health above WEAK, drink above THIRSTY, daylight)."""
        campaign = self._campaign() if self.last else None
        if campaign is None:
            return None
        inv = self.env.player.inventory
        if inv["health"] <= WEAK or inv["drink"] <= THIRSTY or self.env.engine.daylight < NIGHT_BELOW or self._threats_close():
            return None
        best = self._cheapest(campaign)
        if best is None or best.cost > CLOSE:
            return None
        action = self._pursue()
        return None if action is None or _exploring(action) else action

    def _owed_failure(self) -> str | None:
        """In the run's last episode, a place or make that fails here by the world's rules, when
        the run has recorded no failure of that kind yet (one step; what an action needs is seen
        in its failures, and a run with none would show nothing of it)."""
        if not self.last:
            return None
        for kind, targets in (("place", PLACEABLE), ("make", MAKEABLE)):
            if any(not ok and a.startswith(f"{kind}(") for (a, ok) in self.seen):
                continue
            for target in targets:
                action = f"{kind}({target})"
                if self._expected(action) is False and self._affordable(action):
                    return action
        return None

    def _queued_trial(self) -> str | None:
        """The next make queued by _short_of_a_station, while only its ``anchors`` are near."""
        if self.queued is None:
            return None
        station, anchors, trials = self.queued
        near = self._stations_near()
        if not trials or near != frozenset(anchors):
            self.queued = None
            return None
        self.queued = (station, anchors, trials[1:])
        return trials[0] if trials[0] in self._station_trials(station, anchors) else self._queued_trial()

    def _stations_near(self) -> frozenset[str]:
        return self.stations & set(self.env.engine.world.nearby(self.env.player.pos, 1)[0])

    def _gather(self, need: dict[str, int], depth: int) -> str | Walk | None:
        """A step toward holding ``need``: the first item whose source is in reach, else a tool
        that collecting needs, else EXPLORE; None if some item cannot be had at all."""
        steps = []
        for item in sorted(need):
            step = self._acquire(item, need[item], depth)
            if step is None:
                return None
            steps.append(step)
        for step in steps:
            if isinstance(step, str) and step.startswith(("collect(", "drink(")):
                return step
        for step in steps:
            if not _exploring(step):
                return step
        return steps[0] if steps else EXPLORE

    def _acquire(self, item: str, amount: int, depth: int) -> str | Walk | None:
        if self._have(item) >= amount:
            return None
        best = recipes.item_cost(self.world, item, amount - self._have(item), self._collect_cost, self._inventory(), self._standing())
        if best is None:
            return None
        _, _, source = best
        if source is None:
            return self._advance(("make", item), depth + 1)
        for needed, count in source.requires:
            if self._have(needed) < count:
                if needed in self.world.make:
                    return self._advance(("make", needed), depth + 1)
                return self._acquire(needed, count, depth + 1)
        material = source.material
        if material in self._reachable():
            return self._collect_action(material)
        return self._mine_to(material) or Seek(material)

    def _mine_to(self, material: str) -> "Dig | None":
        """A tunnel through stone to ``material`` seen but out of reach, when stone can be mined
        now: ores lie inside mountains, and a search of the map's edge walks away from them."""
        if (material == "stone" or material not in self.scene.known or "stone" in self.beliefs.walkable
                or self.dig_cooling.get(material, 0) > self.used):
            return None
        return self._tunnel_to([material])

    def _place(self, thing: str, anchors: tuple[str, ...]) -> str | Walk | None:
        """Place ``thing`` in front of a spot a few moves away from which every ``anchors`` station
        stands within the 3x3 square; walk to one of the anchors (or where the rule allows) first
        when no such spot is close."""
        rule = self.world.place[thing]
        if self.anchor_failures.get(thing, 0) >= ANCHOR_TRIES:
            anchors = ()
        moves = self._placement(rule.where, anchors)
        if moves is not None:
            return Walk(moves, f"place({thing})")
        reachable = self._reachable()
        if anchors:
            room = self._room(rule.where, anchors)
            if room is not None:
                return room
            self.anchor_failures[thing] = self.anchor_failures.get(thing, 0) + 1
            if anchors[0] in reachable:
                return f"go_to({anchors[0]})"
            return None
        for material in rule.where:
            if material in reachable and material != facing_of(self.env):
                return f"go_to({material})"
        return EXPLORE

    # ------------------------------------------------------------------ the map for goals

    def _ids(self, names) -> list[int]:
        ids = self.env.engine.world._mat_ids
        return [ids[n] for n in names if n in ids]

    def _standing(self, needed=None) -> frozenset[str]:
        """The stations (of ``needed``, else all) that can be used together where they stand: all
        of them when some reachable spot has each within its 3x3 square, else the nearest one."""
        needed = tuple(needed) if needed is not None else tuple(s for s in ("table", "furnace") if s in self.world.place)
        present = [s for s in needed if s in self.scene.known]
        if not present:
            return frozenset()
        if self._site(present) is not None:
            return frozenset(present)
        dist = self._distances()
        best = None
        for station in present:
            near = _dilate(self.scene.seen & np.isin(self.scene.material, self._ids([station])), 1) & (dist >= 0)
            if near.any():
                d = int(dist[near].min())
                if best is None or d < best[0]:
                    best = (d, station)
        return frozenset([best[1]]) if best else frozenset()

    def _site(self, stations) -> tuple[int, int] | None:
        """The nearest reachable cell with every station in ``stations`` in its 3x3 square
        (never on map row or column 0, where every make fails)."""
        dist = self._distances()
        mask = dist >= 0
        mask[0, :] = mask[:, 0] = False
        for station in stations:
            mask &= _dilate(self.scene.seen & np.isin(self.scene.material, self._ids([station])), 1)
        if not mask.any():
            return None
        cells = np.argwhere(mask)
        values = dist[mask]
        i = int(np.argmin(values))
        return int(cells[i][0]), int(cells[i][1])

    def _placement(self, where, anchors) -> tuple[str, ...] | None:
        """The fewest moves (at most :data:`PLACE_MOVES`) after which the player faces a free
        cell of a ``where`` material, standing with every ``anchors`` station in its 3x3 square."""
        plan = self._facing_plan(np.isin(self.scene.material, self._ids(where)) & self.scene.seen, anchors, walls=True)
        return None if plan is None else plan[0]

    def _room(self, where, anchors) -> Walk | None:
        """Where no free cell by ``anchors`` can be faced (a station at the end of a tunnel): the
        moves to face, from beside them, a cell whose collect succeeds now and leaves a ``where``
        material, and that collect; the station is placed there next."""
        makes_room = [m for m, rule in sorted(self.world.collect.items())
                      if rule.leaves.material in where and m not in where and self._expected(self._collect_action(m))]
        if not makes_room:
            return None
        plan = self._facing_plan(np.isin(self.scene.material, self._ids(makes_room)) & self.scene.seen, anchors, walls=False)
        if plan is None:
            return None
        moves, front = plan
        return Walk(moves, self._collect_action(self.scene.label(int(self.scene.material[front]))))

    def _facing_plan(self, allowed: np.ndarray, anchors, walls: bool) -> tuple[tuple[str, ...], tuple[int, int]] | None:
        """The fewest moves (at most PLACE_MOVES) after which the player faces an ``allowed`` cell
        free of objects, standing with every ``anchors`` station in its 3x3 square (and, with
        ``walls``, filling that cell would not shut it in); the moves and that cell."""
        scene = self.scene
        enter, turn = scene.enterable(), scene.turnable()
        allowed = allowed.copy()
        for cell in scene.objects:
            allowed[cell] = False
        stand = np.ones(scene.area, bool)
        stand[0, :] = stand[:, 0] = False
        for station in anchors:
            stand &= _dilate(scene.seen & np.isin(scene.material, self._ids([station])), 1)
        start = (scene.pos, scene.facing)
        frontier = [(start, ())]
        visited = {start}
        for depth in range(PLACE_MOVES + 1):
            following = []
            for (pos, facing), moves in frontier:
                front = (pos[0] + facing[0], pos[1] + facing[1])
                if scene.inside(front) and allowed[front] and stand[pos] and not (walls and self._walls_in(front, stand=pos)):
                    return moves, front
                if depth == PLACE_MOVES:
                    continue
                for name in MOVE_ORDER:
                    dx, dy = DIRECTIONS[name]
                    cell = (pos[0] + dx, pos[1] + dy)
                    if not scene.inside(cell) or cell in scene.objects:
                        continue
                    if enter[cell]:
                        state = (cell, (dx, dy))
                    elif turn[cell]:
                        state = (pos, (dx, dy))
                    else:
                        continue
                    if state not in visited:
                        visited.add(state)
                        following.append((state, moves + (name,)))
            frontier = following
        return None

    def _distances(self) -> np.ndarray:
        key = (self.env.step_count, self.scene.pos)
        if self._dist_key != key:
            self._dist_key, self._dist = key, self.scene.distances()
            self._costs = {}
        return self._dist

    def _collect_cost(self, material: str) -> tuple[float, float] | None:
        """Steps to first reach ``material`` from here and steps per collect, from the map memory."""
        dist = self._distances()
        if material in self._costs:
            return self._costs[material]
        if material not in self.world.collect:
            cost = None
        else:
            cells = self.scene.seen & np.isin(self.scene.material, self._ids([material]))
            beside = _dilate4(cells) & (dist >= 0)
            if beside.any():
                cost = (float(dist[beside].min()) + 1.0, COLLECT_STEPS)
            elif material in self.scene.known:
                cost = (KNOWN_STEPS, COLLECT_STEPS)
            elif material in self.can_exist:
                cost = (UNSEEN_STEPS, COLLECT_STEPS + 1)
            else:
                cost = None
        self._costs[material] = cost
        return cost


def _aim(target: str) -> str:
    """What must be in reach to eat ``target``: a plant is eaten ripe."""
    return "ripe_plant" if target == "plant" else target


def _exploring(action) -> bool:
    return action == EXPLORE or isinstance(action, Seek)


def _collect_gains(world: World) -> dict[str, tuple[int, int, int]]:
    """Per collectable material: the drink, food and health its collecting (or drinking) gives."""
    out = {}
    for material, rule in world.collect.items():
        effect = world.drink.get(material)
        out[material] = (rule.fixed.get("drink", 0) + (effect.inc_drink_func if effect else 0),
                         rule.fixed.get("food", 0) + (effect.inc_food_func if effect else 0),
                         effect.inc_damage_func if effect else 0)
    return out


def _habitats(world: World) -> dict[str, frozenset[str]]:
    """Per material, what worldgen lays around it (its terrain neighbour; the mountain's stone
    for ores), or the material that collecting turns into it; never the ground of the spawn or
    of the grassland, which is everywhere."""
    rename = lambda m: world.name2name.get(m, m)  # noqa: E731
    common = {rename(world.terrain_neighbour.get("player", "grass")), rename(world.terrain_neighbour.get("tree", "grass"))}
    out: dict[str, set[str]] = {}
    for key, neighbour in world.terrain_neighbour.items():
        if key == "player":
            continue
        around = {rename(neighbour)} | ({"stone"} if key in ORES else set())
        out.setdefault(rename(key), set()).update(around - common - {rename(key)})
    for source, rule in world.collect.items():
        if rule.leaves.material != source and rule.leaves.material not in out:
            out.setdefault(rule.leaves.material, set()).add(source)
    return {m: frozenset(v) for m, v in out.items() if v}


def _can_exist(world: World) -> frozenset[str]:
    """Materials a map can hold: what worldgen places and what collecting leaves behind."""
    names = {"water", "grass", "stone", "path", "sand", "tree", "lava", "coal", "iron", "diamond"}
    names |= {world.name2name.get(m, m) for m in world.terrain_neighbour.values()}
    names |= {r.leaves.material for r in world.collect.values()}
    return frozenset(names)


@dataclass(frozen=True)
class Seek:
    """Explore the edge of the seen map nearest to where ``material`` is likely to lie."""

    material: str


@dataclass(frozen=True)
class Dig:
    """A tunnel: cells to walk, mining the stone among them, to stand beside ``material``."""

    material: str
    cells: tuple[tuple[int, int], ...]


@dataclass(frozen=True)
class Walk:
    """Unrecorded moves (to face the right cell, or to stand by the stations), then ``then``."""

    moves: tuple[str, ...]
    then: str


def _dilate(mask: np.ndarray, radius: int) -> np.ndarray:
    """Cells within Chebyshev distance ``radius`` of a cell of ``mask``."""
    out = mask.copy()
    for _ in range(radius):
        grown = out.copy()
        grown[1:, :] |= out[:-1, :]
        grown[:-1, :] |= out[1:, :]
        out = grown.copy()
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out


def _dilate4(mask: np.ndarray) -> np.ndarray:
    """Cells next to (4-neighbour) a cell of ``mask``."""
    out = np.zeros_like(mask)
    out[1:, :] |= mask[:-1, :]
    out[:-1, :] |= mask[1:, :]
    out[:, 1:] |= mask[:, :-1]
    out[:, :-1] |= mask[:, 1:]
    return out


def _target_of(action: str) -> str | None:
    if "(" not in action:
        return None
    return action[action.index("(") + 1: -1]


def _fleeting(action: str, scene: Scene) -> bool:
    """An action on a creature or a plant that is only remembered, not in view now: creatures
    move, and zombies trample plants, so a walk to where it was fails by chance."""
    target = _target_of(action)
    if target is None or target not in CREATURES + ("plant", "ripe_plant"):
        return False
    return _nav_target(action, scene) not in scene.visible.values()


def _nav_target(action: str, scene: Scene) -> str:
    target = _target_of(action)
    if action == "eat(plant)":
        return "ripe_plant" if "ripe_plant" in scene.reachable() else "plant"
    return target
