"""Mars's text observation for LLM agents (SEMANTICS §7).

Seven lines: where the player stands, whether it sleeps or died, the header, what is in front,
the list of what it sees (the 8 neighbours, then the nearest cell of each other class in the 9x7
view, then every remaining creature cell), its vitals and its inventory. Coordinates are
``(dx, dy)`` with x east and y north, printed as plain integers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .engine import SEMANTIC_IDS
from .world import MATERIALS, VITALS

if TYPE_CHECKING:
    from .env import MarsEnv

VIEW = (9, 7)
NEIGHBOURS_NORTH_UP = ((-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (1, -1), (-1, 1), (1, 1))
NAMES = {0: "boundary", **{i + 1: m for i, m in enumerate(MATERIALS)}, **{v: k for k, v in SEMANTIC_IDS.items()}}
NAMES[SEMANTIC_IDS["ripe_plant"]] = "ripe-plant"
CREATURE_IDS = frozenset(SEMANTIC_IDS[k] for k in ("cow", "zombie", "skeleton", "arrow", "plant", "ripe_plant"))


def field_of_view(semantic: np.ndarray, pos) -> np.ndarray:
    """The 9x7 window of the semantic map around ``pos`` (indexed [x, y]); off-map cells are 0."""
    half = np.array(VIEW) // 2
    out = np.zeros(VIEW, dtype=semantic.dtype)
    x0, y0 = int(pos[0]) - half[0], int(pos[1]) - half[1]
    xs = slice(max(x0, 0), min(x0 + VIEW[0], semantic.shape[0]))
    ys = slice(max(y0, 0), min(y0 + VIEW[1], semantic.shape[1]))
    out[xs.start - x0: xs.stop - x0, ys.start - y0: ys.stop - y0] = semantic[xs, ys]
    return out


def _coord(dx: int, dy: int) -> str:
    return f"({int(dx)}, {int(-dy)})"


def describe_view(fov: np.ndarray, facing) -> tuple[str, str]:
    """The "in front" line and the "<...>" list of a field of view (player at its centre)."""
    cx, cy = VIEW[0] // 2, VIEW[1] // 2
    front = NAMES[int(fov[cx + facing[0], cy + facing[1]])]
    entries: list[str] = []
    listed_cells: set[tuple[str, int, tuple[int, int]]] = set()
    listed_names: set[str] = set()
    for east, north in NEIGHBOURS_NORTH_UP:
        dx, dy = east, -north
        name = NAMES[int(fov[cx + dx, cy + dy])]
        entries.append(f"{name}{_coord(dx, dy)}")
        listed_cells.add((name, 1, (dx, dy)))
        listed_names.add(name)
    xs, ys = np.meshgrid(np.arange(VIEW[0]), np.arange(VIEW[1]), indexing="ij")
    dist = np.abs(xs - cx) + np.abs(ys - cy)
    extra: list[str] = []
    for ident in np.unique(fov):
        ident = int(ident)
        name = NAMES[ident]
        if ident == SEMANTIC_IDS["player"] or name in listed_names:
            continue
        masked = np.where(fov == ident, dist, np.iinfo(np.int64).max)
        x, y = np.unravel_index(int(np.argmin(masked)), fov.shape)
        record = (name, int(dist[x, y]), (int(x - cx), int(y - cy)))
        listed_cells.add(record)
        extra.append(f"{name}{_coord(*record[2])}")
    for x in range(VIEW[0]):
        for y in range(VIEW[1]):
            ident = int(fov[x, y])
            if ident not in CREATURE_IDS:
                continue
            record = (NAMES[ident], int(dist[x, y]), (x - cx, y - cy))
            if record not in listed_cells:
                listed_cells.add(record)
                extra.append(f"{record[0]}{_coord(*record[2])}")
    return f"{front} is in front of you.", "<" + ", ".join(entries + extra) + ">"


def observation(env: "MarsEnv") -> str:
    player = env.player
    lines = [f"You are on the {env.engine.world[player.pos][0]}."]
    if player.sleeping:
        lines.append("You are sleeping, and will not be able take actions until energy is full.")
    elif player.health <= 0:
        lines.append("You died.")
    lines.append("You see: (object with coordinate)")
    fov = field_of_view(env.engine.semantic(), player.pos)
    front, seen = describe_view(fov, player.facing)
    lines += [front, seen]
    inventory = player.inventory
    lines.append("Your status: <" + ", ".join(f"{v}: {inventory.get(v, 0)}/9" for v in VITALS) + ">")
    held = [f"{k}: {n}" for k, n in inventory.items() if k not in VITALS and n != 0]
    lines.append(f"Your inventory: <{', '.join(held)}>" if held else "You have nothing in your inventory.")
    return "\n".join(lines)
