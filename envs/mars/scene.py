"""The map memory of one episode, the scene graph facts drawn from it, and path planning.

:class:`Scene` remembers every cell the player has seen (crafter's 9x7 local view): its material
and the creature last seen on it. It knows ``known(X)`` (X seen somewhere this episode) and
``reachable(X)``: some sequence of moves over cells *believed* walkable ends with the player
facing a cell that holds X. Beliefs are the caller's (:class:`Beliefs`; common sense by default:
grass, sand and path are walkable, lava is to be avoided). Per cell, the scene also keeps what
moves taught it: a cell a move was blocked by is marked blocked, a cell the player entered is
marked walked, and both marks are dropped when the cell's material changes.

Facing matters: a move turns the player, and enters the cell in front if it can. So a cell that
is believed walkable can only be faced by walking toward it; one that is not can be faced by a
blocked move. Planning is a breadth-first search over cells (numpy flood fill), exact for that
model of moves; :meth:`Scene.reachable` and :meth:`Scene.plan` use the same model, so go_to
fails at once exactly when ``reachable(X)`` does not hold.
"""

from __future__ import annotations

import heapq
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field

import numba
import numpy as np

from .engine import DIRECTIONS
from .world import MATERIALS

VIEW_HALF = (4, 3)
"""The local view is 9 cells wide and 7 tall (crafter's 9x9 minus two inventory rows)."""

MOVE_ORDER = ("left", "right", "up", "down")
UNTESTED_BUMP = 1000
"""The cost, in moves, a cautious plan adds to facing a cell by a bump its material was never
seen to refuse: more than any walk on the map, so such a bump is the last resort."""
ENCLOSED_CELLS = 30
"""Fewer believed-enterable cells than this, none next to ground never seen, shut the player in:
filling the one way out of such a nook (a table set in the gap between diamonds and water) is a
trap it cannot leave."""
OPEN_TRIES = 8
"""Cells :meth:`Scene.plan_open` puts to the test before it gives up."""
DIG_COST = 4
"""What a cell to dig costs on a way out of a pocket (see :meth:`Scene.dig_route`), in moves: a
turn, a strike, the step in, and what the strike may fail to do."""
MEMO_STATES = 4
"""Scene states whose search results are kept (a plan through creatures looks at a second one)."""
CREATURE_KINDS = ("cow", "zombie", "skeleton", "arrow", "plant", "ripe_plant")
_MAT_INDEX = {m: i + 1 for i, m in enumerate(MATERIALS)}


@dataclass
class Beliefs:
    """What the planner believes about materials: which can be walked on, which must be avoided.

    ``solid``: materials a move was seen to be refused by. With ``cautious``, the planner faces
    a cell by bumping into it only when its material (or the cell itself) is known to refuse
    moves, or when no walk ends facing it: a bump into ground believed solid that is not enters
    it, and Mars can make such ground deadly.
    """

    walkable: set[str] = field(default_factory=lambda: {"grass", "sand", "path"})
    avoid: set[str] = field(default_factory=lambda: {"lava"})
    solid: set[str] = field(default_factory=set)
    cautious: bool = False

    def copy(self) -> "Beliefs":
        return Beliefs(set(self.walkable), set(self.avoid), set(self.solid), self.cautious)


@dataclass(frozen=True)
class Plan:
    """Moves (direction names) that end facing ``cell``, which held ``target`` when planned.

    ``positions[i]`` is where the player should stand after ``moves[i]``.
    """

    target: str
    moves: tuple[str, ...]
    cell: tuple[int, int]
    positions: tuple[tuple[int, int], ...] = ()


class Scene:
    """Map memory for one episode of one env. Call :meth:`observe` after every step."""

    def __init__(self, area=(64, 64), beliefs: Beliefs | None = None, learn_materials: bool = False):
        self.area = tuple(area)
        self.beliefs = beliefs or Beliefs()
        self.learn_materials = learn_materials
        self.reset()

    def reset(self) -> None:
        self.seen = np.zeros(self.area, bool)
        self.material = np.zeros(self.area, np.uint8)
        self.blocked = np.zeros(self.area, bool)
        self.walked = np.zeros(self.area, bool)
        self.objects: dict[tuple[int, int], str] = {}
        self.visible: dict[tuple[int, int], str] = {}
        self.known: set[str] = set()
        self.pos = (0, 0)
        self.facing = (0, 1)
        self._mat_ids: dict[str, int] | None = None
        self._names: dict[int, str] = {}
        self._version = 0
        self._memos: OrderedDict[tuple, dict[str, object]] = OrderedDict()

    def _memoised(self, name: str, compute):
        """``compute()``, kept until what the searches read changes: the memory (every
        :meth:`observe`, :meth:`note_move` and :meth:`reset`), the player's place and facing, the
        creatures in view and the beliefs. Arrays are handed out read-only."""
        b = self.beliefs
        key = (self._version, self.pos, self.facing, tuple(self.visible.items()),
               frozenset(b.walkable), frozenset(b.avoid), frozenset(b.solid), b.cautious)
        memo = self._memos.get(key)
        if memo is None:
            memo = self._memos[key] = {}
            while len(self._memos) > MEMO_STATES:
                self._memos.popitem(last=False)
        if name not in memo:
            value = compute()
            for array in (value if isinstance(value, tuple) else (value,)):
                if isinstance(array, np.ndarray):
                    array.flags.writeable = False
            memo[name] = value
        return memo[name]

    # ------------------------------------------------------------------ memory

    def observe(self, env) -> None:
        """Remember what the player sees now (materials and creatures in its 9x7 view)."""
        self._version += 1
        world = env.engine.world
        player = env.player
        if self._mat_ids is None:
            self._mat_ids = dict(world._mat_ids)
            self._names = {i: m for m, i in self._mat_ids.items() if m is not None}
        px, py = int(player.pos[0]), int(player.pos[1])
        self.pos = (px, py)
        self.facing = (int(player.facing[0]), int(player.facing[1]))
        x0, x1 = max(px - VIEW_HALF[0], 0), min(px + VIEW_HALF[0] + 1, self.area[0])
        y0, y1 = max(py - VIEW_HALF[1], 0), min(py + VIEW_HALF[1] + 1, self.area[1])
        now = world._mat_map[x0:x1, y0:y1]
        before = self.material[x0:x1, y0:y1]
        changed = self.seen[x0:x1, y0:y1] & (before != now)
        if changed.any():
            self.blocked[x0:x1, y0:y1][changed] = False
            self.walked[x0:x1, y0:y1][changed] = False
        self.material[x0:x1, y0:y1] = now
        self.seen[x0:x1, y0:y1] = True
        for ident in np.unique(now):
            self.known.add(self._names[int(ident)])
        for cell in [c for c in self.objects if x0 <= c[0] < x1 and y0 <= c[1] < y1]:
            del self.objects[cell]
        self.visible = {}
        for obj in world.objects:
            if obj is player:
                continue
            x, y = int(obj.pos[0]), int(obj.pos[1])
            if x0 <= x < x1 and y0 <= y < y1:
                kind = obj.semantic_kind
                self.objects[(x, y)] = kind
                self.visible[(x, y)] = kind
                self.known.add(kind)

    def note_move(self, direction: str, start: tuple[int, int], moved: bool, material: str | None, occupied: bool) -> None:
        """Learn from a move toward ``start + direction``: mark the cell walked or blocked."""
        self._version += 1
        dx, dy = DIRECTIONS[direction]
        cell = (start[0] + dx, start[1] + dy)
        if not (0 <= cell[0] < self.area[0] and 0 <= cell[1] < self.area[1]):
            return
        if moved:
            self.walked[cell] = True
            self.blocked[cell] = False
            if self.learn_materials and material is not None and material not in self.beliefs.avoid:
                self.beliefs.walkable.add(material)
        elif not occupied:
            self.blocked[cell] = True
            self.walked[cell] = False
            if self.learn_materials and material is not None:
                self.beliefs.walkable.discard(material)
                self.beliefs.solid.add(material)

    # ------------------------------------------------------------------ what a cell holds

    def content(self) -> np.ndarray:
        """Per cell: the name index of what facing it shows (creature if one is remembered there)."""
        return self._memoised("content", self._content)

    def _content(self) -> np.ndarray:
        out = np.where(self.seen, self.material.astype(np.int16), -1)
        for (x, y), kind in self.objects.items():
            out[x, y] = 100 + CREATURE_KINDS.index(kind)
        return out

    def holding(self, material: str) -> np.ndarray:
        """Per cell: seen, and of ``material`` when last seen (a new array)."""
        code = self._code_of(material)
        if code is None or code >= 100:
            return np.zeros(self.area, bool)
        return self.seen & (self.material == code)

    def together(self, materials) -> bool:
        """Some cell of each of ``materials`` seen within two cells (either axis) of one of each
        other: one place to stand has them all in its 3x3 square (exactly so for two)."""
        cells = [np.argwhere(self.holding(m)) for m in materials]
        if any(len(c) == 0 for c in cells):
            return False
        return all(
            bool((np.abs(a[:, None, :] - b[None, :, :]).max(axis=2) <= 2).any())
            for i, a in enumerate(cells) for b in cells[i + 1:]
        )

    def _code_of(self, target: str) -> int | None:
        if target in CREATURE_KINDS:
            return 100 + CREATURE_KINDS.index(target)
        if self._mat_ids is None:
            return _MAT_INDEX.get(target)
        return self._mat_ids.get(target)

    def _ids(self, names) -> list[int]:
        if self._mat_ids is None:
            return [_MAT_INDEX[n] for n in names if n in _MAT_INDEX]
        return [self._mat_ids[n] for n in names if n in self._mat_ids]

    def enterable(self) -> np.ndarray:
        """Cells a move is believed to enter: seen, believed walkable (or walked), free, not avoided."""
        return self._memoised("enterable", self._enterable)

    def _enterable(self) -> np.ndarray:
        walk = np.isin(self.material, self._ids(self.beliefs.walkable))
        avoid = np.isin(self.material, self._ids(self.beliefs.avoid))
        ok = self.seen & ((walk & ~self.blocked) | self.walked) & ~avoid
        for (x, y) in self.visible:
            ok[x, y] = False
        return ok

    def turnable(self) -> np.ndarray:
        """Cells a move toward is believed to be refused: seen and not enterable, not avoided
        unless of a material a move was seen to be refused by (lava that is a wall, not a death)."""
        return self._memoised("turnable", self._turnable)

    def _turnable(self) -> np.ndarray:
        avoid = np.isin(self.material, self._ids(self.beliefs.avoid - self.beliefs.solid))
        occupied = np.zeros(self.area, bool)
        for (x, y) in self.visible:
            occupied[x, y] = True
        return self.seen & (~self.enterable()) & (~avoid | occupied)

    # ------------------------------------------------------------------ search

    def distances(self) -> np.ndarray:
        """Moves from the player's cell to each cell over enterable cells (-1: not reachable)."""
        return self._memoised("distances", self._distances)

    def _distances(self) -> np.ndarray:
        return _breadth_first(self.enterable(), self.pos[0], self.pos[1])

    def _facings(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """For each direction d: per cell, the cost of standing there facing d (-1: impossible)
        and whether the cheapest way ends with a bump (a move refused by the cell ahead)."""
        return self._memoised("facings", self._facing_costs)

    def _facing_costs(self) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        dist = self.distances()
        enter = self.enterable()
        turn = self.turnable()
        untested = np.zeros(self.area, bool)
        if self.beliefs.cautious:
            refuses = self.blocked | np.isin(self.material, self._ids(self.beliefs.solid))
            for (x, y) in self.visible:
                refuses[x, y] = True
            untested = turn & ~refuses
        out = {}
        for name in MOVE_ORDER:
            dx, dy = DIRECTIONS[name]
            cost = np.full(self.area, -1, np.int32)
            ahead = _shift(turn, -dx, -dy)  # the cell c + d refuses the move
            by_turn = (dist >= 0) & ahead
            cost[by_turn] = dist[by_turn] + 1 + UNTESTED_BUMP * _shift(untested, -dx, -dy)[by_turn]
            behind = _shift(dist, dx, dy, fill=-1)  # distance of c - d
            by_walk = (behind >= 0) & enter
            walk_cost = behind + 1
            better = by_walk & ((cost < 0) | (walk_cost < cost))
            cost[better] = walk_cost[better]
            bump = by_turn & ~better
            if (dx, dy) == self.facing:
                cost[self.pos] = 0
                bump[self.pos] = False
            out[name] = (cost, bump)
        return out

    def reachable(self) -> set[str]:
        """Every X that some believed sequence of moves ends facing."""
        return set(self._memoised("reachable", self._reachable))

    def _reachable(self) -> frozenset[str]:
        content = self.content()
        found: set[str] = set()
        for name, (cost, _) in self._facings().items():
            dx, dy = DIRECTIONS[name]
            faced = _shift(content, -dx, -dy, fill=-1)
            for code in np.unique(faced[cost >= 0]):
                label = self.label(int(code))
                if label is not None:
                    found.add(label)
        return frozenset(found)

    def label(self, code: int) -> str | None:
        if code < 0:
            return None
        if code >= 100:
            return CREATURE_KINDS[code - 100]
        return self._names.get(code) if self._names else MATERIALS[code - 1]

    def plan(self, target: str) -> Plan | None:
        """The cheapest believed moves that end facing a cell holding ``target`` (None if none)."""
        return self._memoised(f"plan {target}", lambda: self._plan(target))

    def _plan(self, target: str, exclude: np.ndarray | None = None, stand: np.ndarray | None = None) -> Plan | None:
        """``stand``: the cells the player may end on (all when None)."""
        code = self._code_of(target)
        if code is None:
            return None
        content = self.content()
        dist = self.distances()
        facings = self._facings()
        best = None
        for name in MOVE_ORDER:
            dx, dy = DIRECTIONS[name]
            faced = _shift(content, -dx, -dy, fill=-1) == code
            if exclude is not None:
                faced &= ~_shift(exclude, -dx, -dy)
            if stand is not None:
                faced &= stand
            cost = facings[name][0]
            options = faced & (cost >= 0)
            if not options.any():
                continue
            xs, ys = np.nonzero(options)
            values = cost[xs, ys]
            i = int(np.argmin(values))
            candidate = (int(values[i]), MOVE_ORDER.index(name), int(xs[i]), int(ys[i]))
            if best is None or candidate < best:
                best = candidate
        if best is None:
            return None
        total, order, x, y = best
        name = MOVE_ORDER[order]
        dx, dy = DIRECTIONS[name]
        goal = (x + dx, y + dy)
        if total == 0:
            return Plan(target, (), goal)
        via_turn = bool(facings[name][1][x, y])
        stand = (x, y) if via_turn else (x - dx, y - dy)
        moves = self._path_to(dist, stand) + (name,)
        positions = []
        here = self.pos
        for move in moves[:-1]:
            mx, my = DIRECTIONS[move]
            here = (here[0] + mx, here[1] + my)
            positions.append(here)
        positions.append(stand if via_turn else (x, y))
        return Plan(target, moves, goal, tuple(positions))

    def plan_open(self, target: str, stand: np.ndarray | None = None) -> Plan | None:
        """:meth:`plan`, ending facing a cell whose filling would not shut the player in (see
        :meth:`shuts_in`), on one of the cells ``stand`` allows (all when None); None when the
        OPEN_TRIES cheapest cells all would."""
        exclude = np.zeros(self.area, bool)
        for _ in range(OPEN_TRIES):
            plan = self._plan(target, exclude, stand)
            if plan is None:
                return None
            if not self.shuts_in(plan.cell, plan.positions[-1] if plan.positions else self.pos):
                return plan
            exclude[plan.cell] = True
        return None

    def plan_beside(self, target: str, stations: Sequence[str]) -> Plan | None:
        """:meth:`plan_open`, ending on a cell whose 3x3 square holds every one of ``stations``
        (a table placed for a make that needs it and the furnace the player stands by); None when
        no such cell is known to face ``target``."""
        stand = np.ones(self.area, bool)
        for station in stations:
            at = self.holding(station)
            square = np.zeros(self.area, bool)
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    square |= _shift(at, dx, dy)
            stand &= square
        return self.plan_open(target, stand)

    def shuts_in(self, cell: tuple[int, int], stand: tuple[int, int] | None = None) -> bool:
        """Whether filling ``cell`` would leave the player, standing at ``stand`` (here by
        default), fewer than ENCLOSED_CELLS enterable cells, none next to ground never seen, where
        it had more."""
        stand = self.pos if stand is None else stand
        if not (self.inside(cell) and self.inside(stand)) or cell == stand:
            return False
        enter = self.enterable()
        before = (self.distances() if stand == self.pos else _breadth_first(enter, stand[0], stand[1])) >= 0
        if not before[cell]:
            return False
        filled = enter.copy()
        filled[cell] = False
        after = _breadth_first(filled, stand[0], stand[1]) >= 0
        left = int(after.sum())
        if left >= ENCLOSED_CELLS or left >= int(before.sum()) - 1:
            return False
        for name in MOVE_ORDER:
            dx, dy = DIRECTIONS[name]
            if (after & _shift(~self.seen, -dx, -dy)).any():
                return False
        return True

    def front(self) -> tuple[int, int]:
        """The cell the player faces."""
        return (self.pos[0] + self.facing[0], self.pos[1] + self.facing[1])

    def plan_through_creatures(self, target: str) -> Plan | None:
        """:meth:`plan` as if no creature stood anywhere (creatures move, or can be fought aside)."""
        visible, self.visible = self.visible, {}
        try:
            return self.plan(target)
        finally:
            self.visible = visible

    def path_to(self, cell: tuple[int, int]) -> tuple[str, ...] | None:
        """Moves that walk to ``cell`` over enterable cells (None if it cannot be reached)."""
        dist = self.distances()
        if not self.inside(cell) or dist[cell] < 0:
            return None
        return self._path_to(dist, cell)

    def bump_route(self, materials: set[str], limit: int) -> tuple[tuple[str, ...], tuple[int, int]] | None:
        """The moves of the shortest walk, at most ``limit`` of them, that end with a move toward
        a seen cell of one of ``materials`` (the last move is that bump), and that cell; None when
        no such cell borders ground in reach. Ground kept off is faced this way to learn whether it
        refuses the move."""
        target = self.seen & np.isin(self.material, self._ids(materials))
        for cell in self.visible:
            target[cell] = False
        if not target.any():
            return None
        dist = self.distances()
        best = None
        for x, y in np.argwhere(target):
            for name in MOVE_ORDER:
                dx, dy = DIRECTIONS[name]
                stand = (int(x) - dx, int(y) - dy)
                if not self.inside(stand) or dist[stand] < 0 or dist[stand] + 1 > limit:
                    continue
                key = (int(dist[stand]), stand, name)
                if best is None or key < best[0]:
                    best = (key, (int(x), int(y)))
        if best is None:
            return None
        (_, stand, name), cell = best
        walk = self._path_to(dist, stand) if stand != self.pos else ()
        return tuple(walk) + (name,), cell

    def dig_route(self, diggable: set[str]) -> tuple[tuple[str, ...], tuple[int, int]] | None:
        """Out of a pocket that holds no frontier: the moves that end facing the first cell to dig,
        and that cell, on the cheapest way to ground outside (a cell never seen, or one believed
        enterable that no walk reaches) over enterable cells (one each) and cells of ``diggable``
        materials (DIG_COST each). None when no such way is known. A shelter's night can leave
        the player in a nook of five cells walled by stone and diamonds, where every walk ends
        where it began."""
        enter = self.enterable()
        dig = self.seen & ~enter & np.isin(self.material, self._ids(diggable))
        for cell in self.visible:
            dig[cell] = False
        reached = self.distances() >= 0
        outside = ~self.seen | (enter & ~reached)
        start = self.pos
        best: dict[tuple[int, int], int] = {start: 0}
        back: dict[tuple[int, int], tuple[tuple[int, int], str]] = {}  # cell -> (came from, move)
        queue = [(0, start)]
        end = None
        while queue:
            cost, cell = heapq.heappop(queue)
            if cost > best.get(cell, cost):
                continue
            if outside[cell]:
                end = cell
                break
            for name in MOVE_ORDER:
                dx, dy = DIRECTIONS[name]
                nxt = (cell[0] + dx, cell[1] + dy)
                if not self.inside(nxt) or not (enter[nxt] or dig[nxt] or outside[nxt]):
                    continue
                step = DIG_COST if dig[nxt] else 1
                if cost + step < best.get(nxt, 1 << 30):
                    best[nxt] = cost + step
                    back[nxt] = (cell, name)
                    heapq.heappush(queue, (cost + step, nxt))
        if end is None:
            return None
        steps = []  # (move, the cell it enters), from the end back
        cell = end
        while cell != start:
            came_from, name = back[cell]
            steps.append((name, cell))
            cell = came_from
        moves = []
        for name, entered in reversed(steps):
            moves.append(name)
            if dig[entered]:
                return tuple(moves), entered
        return None

    def frontier(self) -> list[tuple[int, int]]:
        """Reachable cells next to a cell never seen, nearest first (ties by position)."""
        dist = self.distances()
        unseen_next = np.zeros(self.area, bool)
        for name in MOVE_ORDER:
            dx, dy = DIRECTIONS[name]
            unseen_next |= _shift(~self.seen, -dx, -dy)
        cells = np.argwhere((dist > 0) & unseen_next)
        return sorted(((int(x), int(y)) for x, y in cells), key=lambda c: (int(dist[c]), c))

    def inside(self, cell) -> bool:
        return 0 <= cell[0] < self.area[0] and 0 <= cell[1] < self.area[1]

    def _path_to(self, dist: np.ndarray, cell: tuple[int, int]) -> tuple[str, ...]:
        moves: list[str] = []
        x, y = cell
        while dist[x, y] > 0:
            for name in MOVE_ORDER:
                dx, dy = DIRECTIONS[name]
                px, py = x - dx, y - dy
                if self.inside((px, py)) and dist[px, py] == dist[x, y] - 1:
                    moves.append(name)
                    x, y = px, py
                    break
            else:  # pragma: no cover - a distance field always has a predecessor
                raise AssertionError("broken distance field")
        return tuple(reversed(moves))

    def facts(self) -> list[str]:
        """``known(X)`` and ``reachable(X)`` facts."""
        out = [f"known({x})" for x in sorted(self.known)]
        out += [f"reachable({x})" for x in sorted(self.reachable())]
        return out


def _shift(array: np.ndarray, dx: int, dy: int, fill=False) -> np.ndarray:
    """``out[c] = array[c - (dx, dy)]``: the value at the cell ``(dx, dy)`` behind each cell."""
    out = np.full_like(array, fill)
    w, h = array.shape
    xs_out = slice(max(dx, 0), w + min(dx, 0))
    xs_in = slice(max(-dx, 0), w + min(-dx, 0))
    ys_out = slice(max(dy, 0), h + min(dy, 0))
    ys_in = slice(max(-dy, 0), h + min(-dy, 0))
    out[xs_out, ys_out] = array[xs_in, ys_in]
    return out


@numba.njit(cache=True)
def _breadth_first(enter: np.ndarray, x0: int, y0: int) -> np.ndarray:
    """Moves from (x0, y0) to each cell over cells where ``enter`` holds (-1: not reachable); the
    start counts whatever it is. Compiled: the explorer and the agents ask this thousands of times
    an episode, and a search over numpy arrays of the whole map took a millisecond each."""
    width, height = enter.shape
    dist = np.full((width, height), -1, np.int32)
    queue_x = np.empty(width * height, np.int32)
    queue_y = np.empty(width * height, np.int32)
    dist[x0, y0] = 0
    queue_x[0], queue_y[0] = x0, y0
    head, tail = 0, 1
    while head < tail:
        x, y = queue_x[head], queue_y[head]
        head += 1
        for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            nx, ny = x + dx, y + dy
            if 0 <= nx < width and 0 <= ny < height and enter[nx, ny] and dist[nx, ny] < 0:
                dist[nx, ny] = dist[x, y] + 1
                queue_x[tail], queue_y[tail] = nx, ny
                tail += 1
    return dist
