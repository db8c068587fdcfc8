"""High-level actions over a MarsEnv; each call yields one transition record.

    skills = Skills(MarsEnv("terrain"), run_seed=0)
    skills.begin_episode(seed=7, episode=0)
    result = skills.run("collect(tree)")      # SkillResult(transition, steps, reward, done)

Actions (terms, as in the shared vocabulary) and what success means:

* ``collect(M)``, ``drink(M)``: navigate until facing M, then ``do``; success = Mars's mine
  succeeded (an entry for M exists and every ``require`` item is held), even if nothing was
  received. ``drink`` is the same mechanics, named for a drinkable material.
* ``place(X)`` (stone, table, furnace, plant): ``place_X`` on the cell in front, no navigation.
* ``make(X)``: ``make_X`` where the player stands.
* ``sleep``: accepted when energy is below its maximum; the skill then sleeps until woken.
* ``eat(plant)``: navigate to a ripe plant (else any plant) and ``do``; success = ate a ripe plant.
* ``attack(C)``, ``eat(C)`` for a creature: navigate, then hit until it dies (re-navigating if it
  moves, at most :data:`MAX_HITS` hits); success = killed it (and, for ``eat``, it was eatable).
  These are marked ``stochastic``: creatures move at random and their health is hidden.
* ``go_to(X)``: plan over the map seen so far (:class:`~walle_asp.envs.mars.scene.Scene`), follow
  the plan, mark cells that refuse a move, replan; success = now facing X. It fails at once,
  deterministically, when X is not ``reachable``; a failure after that is marked ``stochastic``
  (the creatures or the map that defeated it are not in the facts).
* ``shelter``: at night, wait it out in a pocket dug into stone or built of placed stones, else
  in a nook (see :meth:`Skills._do_shelter`); marked
  ``stochastic``: what the night brings is not in the facts.
* primitives ``move(D)``, ``do``, ``noop``. A move's outcome depends on a cell the facts do not
  show, so it is marked ``stochastic``.

A skill that must reach its target and cannot is recorded as the failed ``go_to(X)`` instead.
Otherwise ``before`` is the state right before the final primitive(s) and ``steps`` counts every
primitive the skill used. While the player sleeps (energy below max) every action is replaced by
sleep: a skill whose first primitive is replaced stops there and fails.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence

import logging
from dataclasses import dataclass

import clingo

from walle_asp.errors import EnvError
from walle_asp.records import Transition

from . import state as state_facts
from .engine import DIRECTIONS
from .scene import CREATURE_KINDS, Plan, Scene
from .watch import CreatureWatch
from .world import MATERIALS, MAKEABLE, PLACEABLE

log = logging.getLogger(__name__)

MAX_HITS = 12
UNDER_ATTACK = 2
"""Health lost on the way that makes navigation stop, so that whoever drives it can fight back."""
FIGHT_RANGE = 2
"""Steps from the player within which the creature a walk goes to fight is the one to blame for
the health it costs (see Skills._navigate)."""
NOOK_RADIUS = 12
POCKET = 4
"""A shelter is sealed when the open cells linked to the player's number at most this, none held."""
MORNING_WAIT = 60
LEAVE_AT = 1
"""A shelter that could not be shut is left when drink or food falls to this during the night:
awake, the night costs some four of each, and the agent may drink and come back."""
SHOOTER_RANGE = 5
"""How far along its row or column a skeleton is gone for while the shelter is not sealed."""
BUILD_RADIUS = 3
"""How far (each way) from the player a pocket of placed stones may be built."""
BUILD_CANDIDATES = 6
"""Pockets (fewest stones, then nearest) searched for a plan before giving up on building."""
BUILD_REPLANS = 4
"""Plans a build may start when the world does not do what the last one expected."""
MAX_WAITS = 8
MAX_PUSHES = 2
"""Creatures a navigation fights aside when they stand in its way and will not move."""
CREATURE_WAITS = 30
"""Waits in all before a navigation that only creatures stand in the way of gives up, when they
cannot be fought aside (a cow whose eating hurts wanders off in its own time)."""
CREATURES = ("cow", "zombie", "skeleton")
OPPOSITE = {"left": "right", "right": "left", "up": "down", "down": "up"}
EATABLE_TARGETS = CREATURES + ("plant",)


@dataclass(frozen=True)
class SkillResult:
    transition: Transition
    steps: int
    reward: float
    done: bool


@dataclass
class _Nav:
    ok: bool
    reason: str
    stochastic: bool


class Skills:
    """Runs high-level actions on ``env`` with map memory ``scene`` and records transitions."""

    def __init__(self, env, scene: Scene | None = None, *, run_seed: int = 0, stop_when_hurt: bool = False,
                 keep_ways_open: bool = False, watch: CreatureWatch | None = None):
        """``stop_when_hurt``: navigation gives up when the player loses ``UNDER_ATTACK`` health on
        the way, so that an agent can fight back (a stochastic go_to failure). ``keep_ways_open``:
        navigation to a material ends facing a cell whose change (stone mined where it leaves
        diamond, a table set on path) would not shut the player in, when such a cell is in reach
        (see :meth:`Scene.plan_open`). ``watch``: told of every primitive step (what the creatures
        in view did)."""
        self.watch = watch
        self.stop_when_hurt = stop_when_hurt
        self.keep_ways_open = keep_ways_open
        self.on_enter: Callable[[str | None, int, int], None] | None = None
        """Called after a move that entered a cell: its material, health before and after."""
        self.env = env
        self.scene = scene or Scene(env.engine.area)
        self.run_seed = run_seed
        self.episode = 0
        self.index = 0
        self._steps = 0
        self._reward = 0.0
        self._budget: int | None = None
        self._beside: tuple[str, ...] = ()
        self.covers: list[tuple[str, str]] = []
        """Per cover taken for a night's shelter or a sleep, over the run: the skill and "sealed",
        or why it stayed open (see :meth:`_cover_obstacle`)."""

    # ------------------------------------------------------------------ episode and state

    def begin_episode(self, seed: int, episode: int = 0) -> list[str]:
        """Reset the env with ``seed`` and the map memory; return the first state's facts."""
        self.env.reset(seed)
        self.episode = episode
        self.index = 0
        self.scene.reset()
        self.scene.observe(self.env)
        return self.state()

    def state(self) -> list[str]:
        return state_facts.facts(self.env, self.scene)

    @property
    def done(self) -> bool:
        return self.env.done

    def primitive(self, name: str) -> dict:
        """One env step by crafter action name, keeping the map memory current."""
        start = self.scene.pos
        direction = name[len("move_"):] if name.startswith("move_") else None
        if direction:
            dx, dy = DIRECTIONS[direction]
            material, obj = self.env.engine.world[(start[0] + dx, start[1] + dy)]
        health = self.env.player.health
        seen = self.watch.before(self.env) if self.watch is not None else None
        _, reward, _, info = self.env.step(name)
        if seen is not None:
            self.watch.after(self.env, seen)
        self._steps += 1
        self._reward += reward
        self.scene.observe(self.env)
        if direction and info["outcome"].kind == "move":
            self.scene.note_move(direction, start, self.scene.pos != start, material, obj is not None)
            if self.on_enter is not None and self.scene.pos != start:
                self.on_enter(material, health, self.env.player.health)
        return info

    # ------------------------------------------------------------------ running one action

    def run(self, action: str, max_steps: int | None = None, beside: Sequence[str] = ()) -> SkillResult:
        """Run ``action`` (a term string) using at most ``max_steps`` primitive steps. ``beside``:
        stations a ``go_to`` should end within the 3x3 square of, where it can (a walk to ground
        for a table, by the furnace the make needs as well)."""
        if self.env.done:
            raise EnvError("the episode is over; call begin_episode()")
        if max_steps is not None and max_steps < 1:
            raise EnvError(f"{action}: max_steps must be at least 1, got {max_steps}")
        name, arg = _parse_action(action)
        self._steps = 0
        self._reward = 0.0
        self._budget = max_steps
        self._beside = tuple(beside)
        start_step = self.env.step_count
        handler = getattr(self, f"_do_{name}")
        before, observation, term, success, feedback, stochastic = handler(arg)
        transition = Transition(
            id=f"{self.env.world.name}-s{self.run_seed}-e{self.episode}-t{self.index}",
            before=before,
            action=term,
            success=success,
            after=self.state(),
            feedback=feedback,
            env="mars",
            world=self.env.world.name,
            episode=self.episode,
            step=start_step,
            steps=self._steps,
            stochastic=stochastic,
            observation=observation,
        )
        self.index += 1
        return SkillResult(transition, self._steps, self._reward, self.env.done)

    def _left(self) -> int:
        return 10 ** 9 if self._budget is None else self._budget - self._steps

    def _snapshot(self) -> tuple[list[str], str]:
        return self.state(), self.env.text_observation()

    def _single(self, term: str, primitive: str):
        before, observation = self._snapshot()
        info = self.primitive(primitive)
        outcome = info["outcome"]
        if outcome.kind == "asleep":
            return before, observation, term, False, "I am sleeping. ", False
        return before, observation, term, outcome.success, info["event"], False

    def _do_place(self, item: str):
        return self._single(f"place({item})", f"place_{item}")

    def _do_make(self, item: str):
        return self._single(f"make({item})", f"make_{item}")

    def _do_noop(self, _):
        before, observation = self._snapshot()
        info = self.primitive("noop")
        return before, observation, "noop", True, info["event"], False

    def _do_do(self, _):
        return self._single("do", "do")

    def _do_move(self, direction: str):
        before, observation = self._snapshot()
        info = self.primitive(f"move_{direction}")
        outcome = info["outcome"]
        if outcome.kind == "asleep":
            return before, observation, f"move({direction})", False, "I am sleeping. ", False
        return before, observation, f"move({direction})", outcome.success, info["event"], True

    def _do_sleep(self, _):
        if self.env.player.inventory["energy"] < self.env.world.items["energy"].max:
            self._take_cover_noted("sleep")
        before, observation = self._snapshot()  # after the way to cover (a pocket dug gives stone)
        info = self.primitive("sleep")
        accepted = info["outcome"].success
        while accepted and self.env.player.sleeping and not self.env.done and self._left() > 0:
            self.primitive("noop")
        return before, observation, "sleep", accepted, f"task_complete: {'success' if accepted else 'failed'}", False

    def _do_go_to(self, target: str):
        before, observation = self._snapshot()
        nav = self._navigate(target, keep=0, beside=self._beside)
        feedback = f"go_to({target}): {nav.reason}"
        return before, observation, f"go_to({target})", nav.ok, feedback, (not nav.ok) and nav.stochastic

    def _reached(self, start, start_obs, target: str, nav: _Nav):
        """The go_to record of a skill that could not go on after navigating (None if it can)."""
        if not nav.ok:
            return start, start_obs, f"go_to({target})", False, f"go_to({target}): {nav.reason}", nav.stochastic
        if self.env.done:
            return start, start_obs, f"go_to({target})", True, f"go_to({target}): {nav.reason}; the episode ended", False
        return None

    def _mine(self, term: str, material: str):
        start, start_obs = self._snapshot()
        stopped = self._reached(start, start_obs, material, self._navigate(material))
        return stopped or self._single(term, "do")

    def _do_collect(self, material: str):
        return self._mine(f"collect({material})", material)

    def _do_drink(self, material: str):
        return self._mine(f"drink({material})", material)

    def _do_eat(self, target: str):
        if target == "plant":
            aim = "ripe_plant" if "ripe_plant" in self.scene.reachable() else "plant"
            start, start_obs = self._snapshot()
            stopped = self._reached(start, start_obs, aim, self._navigate(aim))
            if stopped:
                return stopped
            before, observation = self._snapshot()
            info = self.primitive("do")
            ate = info["outcome"].kind == "do_object" and info["outcome"].ate
            return before, observation, "eat(plant)", ate, info["event"], False
        return self._hit(f"eat({target})", target, need_eatable=True)

    def _do_attack(self, target: str):
        return self._hit(f"attack({target})", target, need_eatable=False)

    def _hit(self, term: str, target: str, need_eatable: bool):
        start, start_obs = self._snapshot()
        stopped = self._reached(start, start_obs, target, self._navigate(target))
        if stopped:
            return stopped
        before, observation = self._snapshot()
        hits_allowed = MAX_HITS if target in CREATURES else 1
        feedback = ""
        killed = ate = False
        hits = 0
        while hits < hits_allowed and not self.env.done and self._left() > 0:
            if state_facts.facing_of(self.env) != target:
                if not self._navigate(target).ok:
                    break
                if self.env.done or self._left() <= 0:
                    break
            info = self.primitive("do")
            hits += 1
            outcome = info["outcome"]
            feedback = info["event"]
            if outcome.kind == "asleep":
                break
            if outcome.killed == target:
                killed, ate = True, outcome.ate
                break
        success = killed and (ate or not need_eatable)
        # chance decides whether the blows kill (the creature may flee); once it is dead, whether
        # it was eaten is the world's rule
        return before, observation, term, success, feedback or "no steps left", not killed

    # ------------------------------------------------------------------ the night

    def _do_shelter(self, _):
        """Wait out the night in a nook (or where the player stands when none can be reached): dig a
        pocket into stone and close it behind (:meth:`_burrow`), or else walk to the known cell with
        the fewest open sides, wall up what stones (or a table, see :meth:`_door`) and the trick of
        stepping out and back allow (a move turns the player), fight what comes through the last
        opening, and wall that too once its attacker is dead. Sleep only when sealed in, and again
        whenever woken there (asleep, hunger and thirst cost half as much health). A nook left open
        is left when drink or food falls to LEAVE_AT in it. Success: alive when the night is over
        (or the nook is left)."""
        before, observation = self._snapshot()
        if not self._is_night():
            return before, observation, "shelter", False, "shelter: it is not night", False
        self._take_cover_noted("shelter")
        waited = 0
        inv = self.env.player.inventory
        start = {v: inv[v] for v in ("drink", "food")}
        left_for = None
        while (self._is_night() or (self._creatures_near() and waited < MORNING_WAIT)) and not self.env.done and self._left() > 0:
            running_out = next((v for v, n in start.items() if inv[v] <= LEAVE_AT < n), None)
            if running_out is not None and not self._sealed():
                left_for = running_out
                break
            waited += 0 if self._is_night() else 1
            enemy = self._adjacent_creature()
            if enemy is not None:
                self._fight(enemy)
                self._wall_up()
            elif not self._sealed() and self._engage_shooter():
                self._wall_up()
            elif self._sealed() and self.env.player.inventory["energy"] < self.env.world.items["energy"].max:
                self.primitive("sleep")  # again after each wake: asleep, hunger and thirst cost half
                while self.env.player.sleeping and not self.env.done and self._left() > 0:
                    self.primitive("noop")
            else:
                steps = self.env.step_count
                if not self._sealed():
                    self._wall_up()  # what mining the pocket gave may shut it (a table of diamonds)
                if self.env.step_count == steps:
                    self.primitive("noop")
        self._unwall()
        alive = not self.env.done or self.env.step_count >= self.env.engine.length
        outcome = "died" if not alive else f"left the open nook for {left_for}" if left_for else "survived the night"
        return before, observation, "shelter", alive and not self.env.player.health <= 0, f"shelter: {outcome}", True

    def _take_cover_noted(self, skill: str) -> None:
        obstacle = self._cover_obstacle()
        self._take_cover()
        self.covers.append((skill, "sealed" if self._sealed() else obstacle))

    def _cover_obstacle(self) -> str:
        """Before cover is taken, what would keep it open if it is: zombies walk where the player
        does, so stone that is walked on walls nothing; a pocket of placed stones needs stones
        held and a way to mine out in the morning; a burrow a site in stone seen nearby."""
        place = self.env.world.place.get("stone")
        if "stone" in self.env.world.walkable:
            return "stone walked on"
        if self._burrow_site() is not None:
            return "burrow failed"
        if place is None or set(place.uses) != {"stone"}:
            return "no stone to place"
        if self.env.player.inventory.get("stone", 0) < max(place.uses["stone"], 1):
            return "no stones"
        if not self._can_dig_out():
            return "no way to mine out"
        return "no pocket" if self._pocket_plan() is None else "pocket failed"

    def _take_cover(self) -> None:
        """Dig in where stone allows (:meth:`_burrow`), else build a pocket of placed stones
        (:meth:`_build_pocket`), else walk to the nearest known nook and wall up what can be walled
        (sleeping in the open is how players die: a zombie hits a sleeper for 7)."""
        site = self._burrow_site()
        if site is not None and self._burrow(*site):
            return
        if self._build_pocket():
            return
        cell = self._nook()
        for move in (self.scene.path_to(cell) or ()) if cell is not None else ():
            if self.env.done or self._left() <= 2:
                break
            self.primitive(f"move_{move}")
        self._wall_up()

    def _build_pocket(self) -> bool:
        """Wall in two cells with placed stones and end inside them, sealed: the six cells around
        the pair that are open get a stone, the last one from inside (step to the far cell, step
        back, which turns the player to the entrance, place). Planned by breadth-first search over
        (position, facing, stones placed) near the player, replanned when the world does not do
        what the plan expects (a creature in the way). Only where the player can mine its way out
        in the morning. True when sealed in."""
        for _ in range(BUILD_REPLANS):
            if self.env.done or self._left() <= 2:
                return False
            enemy = self._adjacent_creature()
            if enemy is not None:
                self._fight(enemy)
                continue
            plan = self._pocket_plan()
            if plan is None:
                return False
            for action, expect in plan:
                if self.env.done or self._left() <= 1:
                    return False
                self.primitive(action)
                if (self.scene.pos, self._facing()) != expect or (action == "place_stone" and self._open(self._cell(expect[1]))):
                    break
            else:
                return self._sealed()
        return False

    def _engage_shooter(self) -> bool:
        """Go for a creature whose arrows hurt that stands in line with the player within
        SHOOTER_RANGE: waiting in an open nook is being shot. True when it was fought."""
        px, py = self.scene.pos
        shooters = {k for k, spec in self.env.world.npc_objects.items() if spec.shoots}
        in_line = [
            obj for obj in self.env.engine.world.objects
            if getattr(obj, "semantic_kind", None) in shooters
            and (int(obj.pos[0]) == px or int(obj.pos[1]) == py)
            and abs(int(obj.pos[0]) - px) + abs(int(obj.pos[1]) - py) <= SHOOTER_RANGE
        ]
        if not in_line:
            return False
        kind = in_line[0].semantic_kind
        for _ in range(2 * SHOOTER_RANGE):
            if self.env.done or self._left() <= 1 or self._adjacent_creature() is not None:
                break
            plan = self.scene.plan(kind)
            if plan is None or not plan.moves or len(plan.moves) > 2 * SHOOTER_RANGE:
                break
            self.primitive(f"move_{plan.moves[0]}")
        enemy = self._adjacent_creature()
        if enemy is None:
            return False
        self._fight(enemy)
        return True

    def _can_dig_out(self) -> bool:
        """Whether mining a stone works now and leaves ground the player can step on."""
        rule = self.env.world.collect.get("stone")
        inv = self.env.player.inventory
        return (rule is not None and all(inv.get(i, 0) >= n for i, n in rule.require.items())
                and rule.leaves.material in self.env.world.walkable)

    def _pocket_plan(self) -> list[tuple[str, tuple[tuple[int, int], str]]] | None:
        """The fewest primitives that seal the player into a two-cell pocket near it, each with the
        (position, facing) it should leave; None when no pocket within BUILD_RADIUS can be built
        with the stones held."""
        world = self.env.engine.world
        place = self.env.world.place.get("stone")
        stones = self.env.player.inventory.get("stone", 0)
        if place is None or stones <= 0 or "stone" in self.env.world.walkable or not self._can_dig_out():
            return None
        if set(place.uses) != {"stone"}:
            return None
        stones //= max(place.uses["stone"], 1)
        harmful = self.env.world.harmful_ground()

        def enterable(cell) -> bool:
            if not self._inside(cell) or not self.scene.seen[cell]:
                return False
            material, obj = world[cell]
            return material in self.env.world.walkable and material not in harmful and (obj is None or obj is self.env.player)

        def placeable(cell) -> bool:
            if not self._inside(cell):
                return False
            material, obj = world[cell]
            return material in place.where and obj is None

        px, py = self.scene.pos
        candidates = []
        for hx in range(px - BUILD_RADIUS, px + BUILD_RADIUS + 1):
            for hy in range(py - BUILD_RADIUS, py + BUILD_RADIUS + 1):
                for dx, dy in DIRECTIONS.values():
                    pair = ((hx, hy), (hx + dx, hy + dy))
                    if not all(enterable(c) for c in pair):
                        continue
                    ring = {(c[0] + ox, c[1] + oy) for c in pair for ox, oy in DIRECTIONS.values()} - set(pair)
                    if not all(self._inside(c) and self.scene.seen[c] for c in ring):
                        continue
                    holes = sorted(c for c in ring if self._open(c) or world[c][1] is not None)
                    if not holes or len(holes) > stones or not all(placeable(c) for c in holes):
                        continue
                    candidates.append((len(holes), abs(hx - px) + abs(hy - py), pair, tuple(holes)))
        candidates.sort()
        for _, _, pair, holes in candidates[:BUILD_CANDIDATES]:
            plan = self._search_pocket(pair, holes, enterable)
            if plan is not None:
                return plan
        return None

    def _search_pocket(self, pair, holes, enterable) -> list[tuple[str, tuple[tuple[int, int], str]]] | None:
        """Breadth-first search over (position, facing, holes placed), moves kept within two cells
        of the pocket, its holes and the player: the shortest plan that fills every hole and ends
        in the pocket (None if there is none)."""
        index = {c: i for i, c in enumerate(holes)}
        full = (1 << len(holes)) - 1
        xs = [c[0] for c in pair + holes] + [self.scene.pos[0]]
        ys = [c[1] for c in pair + holes] + [self.scene.pos[1]]
        box = (min(xs) - 2, max(xs) + 2, min(ys) - 2, max(ys) + 2)
        start = (self.scene.pos, self._facing(), 0)
        back = {start: None}
        todo = deque([start])
        while todo:
            state = todo.popleft()
            pos, facing, placed = state
            if placed == full and pos in pair:
                plan = []
                while back[state] is not None:
                    state, action = back[state]
                    plan.append(action)
                plan.reverse()
                return plan
            for name, (dx, dy) in DIRECTIONS.items():
                cell = (pos[0] + dx, pos[1] + dy)
                blocked = cell in index and placed >> index[cell] & 1
                moved = cell if (box[0] <= cell[0] <= box[1] and box[2] <= cell[1] <= box[3] and not blocked and enterable(cell)) else pos
                following = (moved, name, placed)
                if following not in back:
                    back[following] = (state, (f"move_{name}", (moved, name)))
                    todo.append(following)
            dx, dy = DIRECTIONS[facing]
            front = (pos[0] + dx, pos[1] + dy)
            if front in index and not placed >> index[front] & 1:
                following = (pos, facing, placed | 1 << index[front])
                if following not in back:
                    back[following] = (state, ("place_stone", (pos, facing)))
                    todo.append(following)
        return None

    def within(self, kind: str, radius: int) -> bool:
        """A creature of ``kind`` at most ``radius`` steps from the player."""
        px, py = self.scene.pos
        return any(
            getattr(obj, "semantic_kind", None) == kind and abs(int(obj.pos[0]) - px) + abs(int(obj.pos[1]) - py) <= radius
            for obj in self.env.engine.world.objects
        )

    def _creatures_near(self, radius: int = 4) -> bool:
        """Zombies linger after a night: wait for them to thin out before leaving a shelter."""
        return self.within("zombie", radius)

    def _is_night(self) -> bool:
        return self.env.engine.daylight < state_facts.NIGHT_BELOW

    def _open(self, cell) -> bool:
        """A cell a creature could come from: ground creatures walk on (the world's, which the
        player's beliefs about its own footing need not match), not held by a plant."""
        material, obj = self.env.engine.world[cell]
        return material in self.env.world.walkable and getattr(obj, "semantic_kind", None) not in ("plant", "ripe_plant")

    def _open_sides(self, at=None) -> list[str]:
        x, y = at or self.scene.pos
        return [d for d, (dx, dy) in DIRECTIONS.items() if self._open((x + dx, y + dy))]

    def _nook(self) -> tuple[int, int] | None:
        """The reachable seen cell with the fewest sides open to creatures (ties: the nearest);
        a side never seen counts as open."""
        import numpy as np

        dist = self.scene.distances()
        width, height = self.scene.area
        best = None
        for x, y in np.argwhere((dist >= 0) & (dist <= NOOK_RADIUS)):
            cell = (int(x), int(y))
            if not (0 < cell[0] < width - 1 and 0 < cell[1] < height - 1):
                continue
            sides = 0
            for dx, dy in DIRECTIONS.values():
                side = (cell[0] + dx, cell[1] + dy)
                sides += (not self.scene.seen[side]) or self._open(side)
            key = (sides, int(dist[cell]), cell)
            if best is None or key < best:
                best = key
        return None if best is None else best[2]

    def _facing(self) -> str:
        fx, fy = self.env.player.facing
        return next(d for d, v in DIRECTIONS.items() if v == (fx, fy))

    def _wall_up(self) -> None:
        """Wall up open sides (see :meth:`_door`): the one faced, and any whose opposite side lets
        the player step out and back to face it."""
        for _ in range(4):
            if self.env.done or self._left() <= 0:
                return
            doors = {d: door for d in self._open_sides() if self.env.engine.world[self._cell(d)][1] is None and (door := self._door(d))}
            if not doors:
                return
            home = self.scene.pos
            if self._facing() in doors:
                self.primitive(doors[self._facing()])
                continue
            for d in doors:
                back = OPPOSITE[d]
                if back in self._open_sides():
                    self.primitive(f"move_{back}")
                    if self.scene.pos != home and not self.env.done:
                        self.primitive(f"move_{d}")
                    if self.scene.pos == home and self._facing() == d and (door := self._door(d)):
                        self.primitive(door)  # asked again: the steps out and back took time
                    break
            else:
                return

    def _door(self, direction: str) -> str | None:
        """The place action that shuts the side ``direction`` now: a stone, or else a table when
        the player can mine its way out through a stone beside it in the morning (no table is
        mined); None when neither can be placed there, or creatures walk over it."""
        world = self.env.world
        material = self.env.engine.world[self._cell(direction)][0]
        inv = self.env.player.inventory
        for name in ("stone", "table"):
            rule = world.place.get(name)
            if rule is None or rule.type != "material" or name in world.walkable or material not in rule.where:
                continue
            if name == "table" and not (self._can_dig_out() and any(self.env.engine.world[self._cell(d)][0] == "stone" for d in DIRECTIONS)):
                continue
            if all(inv.get(i, 0) >= n for i, n in rule.uses.items()):
                return f"place_{name}"
        return None

    def _cell(self, direction: str) -> tuple[int, int]:
        dx, dy = DIRECTIONS[direction]
        return (self.scene.pos[0] + dx, self.scene.pos[1] + dy)

    def _adjacent_creature(self) -> str | None:
        """The direction of a creature next to the player worth fighting: one that hurts (up close
        or with arrows), or one whose killing costs no health (a cow that poisons whoever eats it
        is left be)."""
        for d in DIRECTIONS:
            obj = self.env.engine.world[self._cell(d)][1]
            kind = getattr(obj, "semantic_kind", None)
            if obj is not None and kind in CREATURES and self._worth_fighting(kind):
                return d
        return None

    def _worth_fighting(self, kind: str) -> bool:
        spec = self.env.world.npc_objects.get(kind)
        if spec is None:
            return True
        bites = spec.closable and spec.closable_health_damage_func < 0
        return bites or spec.shoots or not spec.killing_hurts

    def _fight(self, direction: str) -> None:
        self.primitive(f"move_{direction}")
        for _ in range(MAX_HITS):
            if self.env.done or self._left() <= 0 or self.env.engine.world[self._cell(direction)][1] is None:
                return
            self.primitive("do")

    def _unwall(self) -> None:
        """In the morning, open the way out again by mining a stone around (if the player can), one
        with open ground behind it first."""
        if self.env.done or self._left() <= 0 or not self._sealed():
            return
        x, y = self.scene.pos
        beyond = {d: self._inside((x + 2 * dx, y + 2 * dy)) and self._open((x + 2 * dx, y + 2 * dy)) for d, (dx, dy) in DIRECTIONS.items()}
        for d in sorted(DIRECTIONS, key=lambda d: not beyond[d]):
            if self.env.done or self._left() <= 1:
                return
            if self.env.engine.world[self._cell(d)][0] == "stone":
                self.primitive(f"move_{d}")
                self.primitive("do")
                if not self._sealed():
                    return

    def _inside(self, cell) -> bool:
        width, height = self.scene.area
        return 0 <= cell[0] < width and 0 <= cell[1] < height

    def _sealed(self) -> bool:
        """No way leads out: the open cells linked to the player's (see :meth:`_open`) are at most
        POCKET and hold nothing (a creature, an arrow)."""
        start = self.scene.pos
        reached, todo = {start}, [start]
        while todo:
            x, y = todo.pop()
            for dx, dy in DIRECTIONS.values():
                cell = (x + dx, y + dy)
                if cell in reached or not self._inside(cell) or not self._open(cell):
                    continue
                if self.env.engine.world[cell][1] is not None or len(reached) >= POCKET:
                    return False
                reached.add(cell)
                todo.append(cell)
        return True

    def shelter_site(self, radius: int) -> tuple[int, int] | None:
        """The entrance of the nearest place within ``radius`` moves where a shelter can dig in
        (see :meth:`_burrow_site`): where to be when the night falls."""
        site = self._burrow_site(radius)
        return None if site is None else site[0]

    def _burrow_site(self, radius: int = NOOK_RADIUS) -> tuple[tuple[int, int], str] | None:
        """The nearest reachable cell E (at most ``radius`` moves away) and direction d such that
        the two cells beyond E are seen stone, walled in by seen cells creatures cannot enter:
        mined, they make a pocket that one stone placed on E closes."""
        import numpy as np

        if "stone" in self.env.world.walkable:
            return None
        world = self.env.engine.world
        dist = self.scene.distances()

        def solid(cell) -> bool:
            return self._inside(cell) and bool(self.scene.seen[cell]) and not self._open(cell)

        def stone(cell) -> bool:
            return self._inside(cell) and bool(self.scene.seen[cell]) and world[cell][0] == "stone" and world[cell][1] is None

        best = None
        for x, y in np.argwhere((dist >= 0) & (dist <= radius)):
            x, y = int(x), int(y)
            for d, (dx, dy) in DIRECTIONS.items():
                first, second = (x + dx, y + dy), (x + 2 * dx, y + 2 * dy)
                if not (stone(first) and stone(second)):
                    continue
                walls = [(c[0] + px, c[1] + py) for c in (first, second) for px, py in ((dy, dx), (-dy, -dx))]
                walls.append((x + 3 * dx, y + 3 * dy))
                if all(solid(w) for w in walls):
                    key = (int(dist[x, y]), (x, y), d)
                    if best is None or key < best:
                        best = key
        return None if best is None else (best[1], best[2])

    def _burrow(self, entrance: tuple[int, int], direction: str) -> bool:
        """Walk to ``entrance`` (fighting a creature in the way), mine two stones in ``direction``
        stepping in after each, step back one (a move turns the player toward the entrance) and
        shut it (a stone, else a table: see :meth:`_door`). True when in the pocket, even if not
        yet closed (the night's watch fights what comes and walls it up); False when the world does
        not let it happen."""
        back = OPPOSITE[direction]
        dx, dy = DIRECTIONS[direction]
        pocket = ((entrance[0] + dx, entrance[1] + dy), (entrance[0] + 2 * dx, entrance[1] + 2 * dy))
        for _ in range(3 * NOOK_RADIUS):
            if self.scene.pos == entrance or self.env.done or self._left() <= 8:
                break
            enemy = self._adjacent_creature()
            if enemy is not None:
                self._fight(enemy)
                continue
            moves = self.scene.path_to(entrance)
            if not moves:
                break
            self.primitive(f"move_{moves[0]}")
        if self.scene.pos != entrance:
            return False
        for cell in pocket:
            if self.env.done or self._left() <= 4:
                break
            enemy = self._adjacent_creature()
            if enemy is not None and enemy != direction:
                self._fight(enemy)
            start = self.scene.pos
            if self._facing() != direction:
                self.primitive(f"move_{direction}")  # turns toward the stone
            self.primitive("do")
            if not self._open(cell):
                break
            self.primitive(f"move_{direction}")
            if self.scene.pos == start:
                break
        if self.scene.pos == pocket[1] and not self.env.done and self._left() > 2:
            self.primitive(f"move_{back}")
            door = self._door(back) if self._facing() == back and self.scene.pos == pocket[0] else None
            if door is not None:
                self.primitive(door)
        return self.scene.pos in pocket

    # ------------------------------------------------------------------ navigation

    def plan_length(self, target: str) -> int | None:
        """The number of moves the current plan to ``target`` needs (None if not reachable)."""
        plan = self.scene.plan(target)
        return None if plan is None else len(plan.moves)

    def _navigate(self, target: str, keep: int = 1, beside: Sequence[str] = ()) -> _Nav:
        """Follow the current best plan, replanning after every move (the map memory grows).

        ``keep`` steps of the budget are left for what the skill does once there. With
        ``stop_when_hurt``, a walk to a creature it goes to fight stops only when hurt while that
        creature is not within FIGHT_RANGE: a zombie that hits the player on the way to it is the
        fight itself (stopping there, the player walked on to its next goal with the zombie at
        its back, and died of it).
        """
        by = self.scene.plan_beside(target, beside) if beside and target not in CREATURES else None
        beside = beside if by is not None else ()
        plan = by or (self.scene.plan_open(target) if self.keep_ways_open and target not in CREATURES else None)
        open_only = plan is not None
        if state_facts.facing_of(self.env) == target and not (open_only and self.scene.shuts_in(self.scene.front())) and self._stands_by(beside):
            return _Nav(True, "already facing it", False)

        def replan() -> Plan | None:
            nonlocal open_only, beside
            plan = self.scene.plan_beside(target, beside) if beside else None
            if plan is None:
                beside = ()  # no such cell left in reach: the others will do
                plan = self.scene.plan_open(target) if open_only else None
            if plan is None:
                open_only = False  # no such cell left in reach: any will do
                plan = self.scene.plan(target)
            return plan

        plan = plan or replan()
        if plan is None:
            reason = "nothing of that kind is known" if target not in self.scene.known else "not reachable over the map seen so far"
            return _Nav(False, reason, False)
        budget, limit = self._left() - keep, 3 * len(plan.moves) + 20
        used = waits = pushes = 0
        health = self.env.player.health
        while True:
            if self.stop_when_hurt and self.env.player.health <= health - UNDER_ATTACK:
                if not (target in CREATURES and self.within(target, FIGHT_RANGE)):
                    return _Nav(False, f"under attack after {used} moves", True)
                health = self.env.player.health
            if state_facts.facing_of(self.env) == target and not (open_only and self.scene.shuts_in(self.scene.front())) and self._stands_by(beside):
                return _Nav(True, f"reached in {used} moves", False)
            if self.env.done:
                return _Nav(False, "the episode ended", True)
            if used >= budget or used - waits >= limit:  # waiting on creatures is bounded apart
                return _Nav(False, f"gave up after {used} moves", True)
            if plan is None or not plan.moves:
                if waits < MAX_WAITS and self.scene.visible:
                    self.primitive("noop")  # a creature may stand in the way or on the target: let it move
                    used += 1
                    waits += 1
                    plan = replan()
                    continue
                blocker = self._blocker(target)
                if blocker is not None and pushes < MAX_PUSHES:
                    pushes += 1
                    start = self.env.step_count
                    self._fight(blocker)  # it would not move: fight it aside
                    used += self.env.step_count - start
                    plan = replan()
                    continue
                if waits < CREATURE_WAITS and self.scene.visible and self.scene.plan_through_creatures(target) is not None:
                    self.primitive("noop")
                    used += 1
                    waits += 1
                    plan = replan()
                    continue
                return _Nav(False, f"no path left after {used} moves", True)
            info = self.primitive(f"move_{plan.moves[0]}")
            used += 1
            if info["outcome"].kind == "asleep":
                return _Nav(False, "I am sleeping", used > 1)
            plan = replan()

    def _stands_by(self, stations: Sequence[str]) -> bool:
        """Whether every one of ``stations`` is in the 3x3 square around the player."""
        if not stations:
            return True
        nearby, _ = self.env.engine.world.nearby(self.env.player.pos, 1)
        return set(stations) <= set(nearby)

    def _blocker(self, target: str) -> str | None:
        """The direction of a creature next to the player that alone stands in the way to
        ``target``, when fighting it costs no health (a creature whose killing hurts is left be)."""
        plan = self.scene.plan_through_creatures(target)
        if plan is None or not plan.moves:
            return None
        obj = self.env.engine.world[self._cell(plan.moves[0])][1]
        kind = getattr(obj, "semantic_kind", None)
        spec = self.env.world.npc_objects.get(kind)
        if kind not in CREATURES or spec is None or spec.killing_hurts:
            return None
        return plan.moves[0]


def _parse_action(action: str) -> tuple[str, str | None]:
    try:
        symbol = clingo.parse_term(action)
    except (RuntimeError, ValueError):
        raise EnvError(f"not an action term: {action!r}") from None
    if symbol.type != clingo.SymbolType.Function:
        raise EnvError(f"not an action term: {action!r}")
    name, args = symbol.name, [str(a) for a in symbol.arguments]
    allowed = {
        "collect": MATERIALS, "drink": MATERIALS, "place": PLACEABLE, "make": MAKEABLE,
        "attack": CREATURE_KINDS, "eat": EATABLE_TARGETS, "go_to": MATERIALS + CREATURE_KINDS,
        "move": tuple(DIRECTIONS),
    }
    if name in ("sleep", "do", "noop", "shelter") and not args:
        return name, None
    if name in allowed and len(args) == 1:
        if args[0] not in allowed[name]:
            raise EnvError(f"{action}: expected {name}(X) with X one of {', '.join(allowed[name])}")
        return name, args[0]
    raise EnvError(f"unknown action {action!r}; expected collect(M), drink(M), place(X), make(X), attack(C), eat(X), sleep, go_to(X), move(D), do or noop")
