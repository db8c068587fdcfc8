"""What the creatures of a world are seen to do, step by step, in the player's local view: which
come at the player, which shoot, which hurt at contact.

Mars changes creature behaviour (``npc_objects``: ``closable``, ``can_walk``, ``arrowable``): in
``survival_task`` a zombie wanders and bites whoever stands next to it, where crafter's zombie
hunts the player. A fight is the way out of a hunter's bite; from a wanderer's, a step away is.
"""

from __future__ import annotations

from collections import Counter

from .state import objects_in_view
from .world import VITALS

WATCHED = ("cow", "zombie", "skeleton")
APPROACH_RANGE = (2, 6)
"""Distances (Manhattan, after the player's own step) at which a creature's move is counted."""
WANDER_MOVES = 12
WANDER_SHARE = 0.6
"""A kind is a wanderer once seen to move WANDER_MOVES times in APPROACH_RANGE with fewer than this
share of the moves toward the player (crafter's zombie: seven in ten here; a
random walk: half at most)."""
STILL_SIGHTINGS = 30
STILL_SHARE = 0.05
"""Or once seen STILL_SIGHTINGS times there and moving at fewer than this share of them."""
CONTACT_HURTS = 2
"""Losses of health with this kind alone next to the player that mark it as hurting at contact."""


def _distance(a, b) -> int:
    return abs(int(a[0]) - int(b[0])) + abs(int(a[1]) - int(b[1]))


class CreatureWatch:
    """Counts, over a run, what each creature kind does around the player."""

    def __init__(self) -> None:
        self.sightings: Counter = Counter()
        self.moves: Counter = Counter()
        self.approaches: Counter = Counter()
        self.shooters: set[str] = set()
        self.contact_hurts: Counter = Counter()

    def before(self, env) -> tuple:
        """What the step about to be taken is compared against."""
        near, arrows = [], set()
        for obj in objects_in_view(env):
            if obj.kind in WATCHED:
                near.append((obj, obj.kind, (int(obj.pos[0]), int(obj.pos[1]))))
            elif obj.kind == "arrow":
                arrows.add(id(obj))
        return near, arrows, env.player.health

    def after(self, env, snapshot: tuple) -> None:
        near, arrows, health = snapshot
        player = env.player
        here = (int(player.pos[0]), int(player.pos[1]))
        alive = set(map(id, env.engine.world.objects))
        low, high = APPROACH_RANGE
        for obj, kind, pos in near:
            if id(obj) not in alive:
                continue
            was = _distance(pos, here)
            if low <= was <= high:
                self.sightings[kind] += 1
                if (int(obj.pos[0]), int(obj.pos[1])) != pos:
                    self.moves[kind] += 1
                    self.approaches[kind] += _distance(obj.pos, here) < was
        objects = list(objects_in_view(env))
        for arrow in objects:
            if arrow.kind == "arrow" and id(arrow) not in arrows:
                self.shooters.update(self._shooter(env, arrow))
        if player.health < health and not any(player.inventory[v] <= 0 for v in VITALS if v != "health"):
            if any(obj.kind == "arrow" and _distance(obj.pos, here) <= 2 for obj in objects):
                return
            close = {obj.kind for obj in objects if _distance(obj.pos, here) <= 1}
            if len(close) == 1 and (kind := next(iter(close))) in WATCHED:
                self.contact_hurts[kind] += 1

    def wanders(self, kind: str) -> bool:
        """Seen to move often enough near the player, and seldom toward it (or seen often and
        hardly ever moving), and never shooting."""
        if kind in self.shooters:
            return False
        moves = self.moves[kind]
        if moves >= WANDER_MOVES and self.approaches[kind] < WANDER_SHARE * moves:
            return True
        seen = self.sightings[kind]
        return seen >= STILL_SIGHTINGS and moves < STILL_SHARE * seen

    def hurts_at_contact(self, kind: str) -> bool:
        return self.contact_hurts[kind] >= CONTACT_HURTS

    @staticmethod
    def _shooter(env, arrow) -> set[str]:
        """The kinds of creature behind a new arrow (it is made next to its shooter, and may have
        flown one cell since)."""
        dx, dy = arrow.facing
        out = set()
        for back in (1, 2):
            cell = (int(arrow.pos[0]) - back * dx, int(arrow.pos[1]) - back * dy)
            obj = env.engine.world[cell][1]
            if obj is not None and getattr(obj, "kind", None) in WATCHED:
                out.add(obj.kind)
        return out
