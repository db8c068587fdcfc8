"""The symbolic state of a Mars episode as ground facts in the shared vocabulary.

* ``has(I,N)``: every inventory entry with ``N >= 1``, vitals included;
* ``near(M)``: each material in the 3x3 square around the player, exactly the area crafter's
  crafting reads (``World.nearby(pos, 1)``; objects ignored; on map row or column 0 it is empty,
  as crafter's slice is, and every ``make`` fails there);
* ``facing(X)``: the creature in front (cow, zombie, skeleton, arrow, plant, ripe_plant), else the
  material, else ``boundary`` off the map;
* ``on(M)``: the material underfoot; ``sees(C)``: a creature kind in the 9x7 local view;
* ``sleeping``; ``night`` when daylight is below :data:`NIGHT_BELOW`;
* ``known(X)`` and ``reachable(X)`` from the :class:`~walle_asp.envs.mars.scene.Scene`.

Facts are returned sorted, so equal states give equal lists.
"""

from __future__ import annotations

import math

from .scene import CREATURE_KINDS, VIEW_HALF, Scene

NIGHT_BELOW = 0.35
DAY = 300
"""Crafter's day length in steps (daylight as the engine computes it)."""


def steps_to_night(step: int, horizon: int) -> int:
    """Steps from ``step`` until daylight falls below NIGHT_BELOW: 0 at night, ``horizon + 1`` when
    not within ``horizon`` steps (the clock the engine's ``_update_time`` follows)."""
    for ahead in range(horizon + 1):
        progress = ((step + ahead) / DAY) % 1 + 0.3
        if 1 - abs(math.cos(math.pi * progress)) ** 3 < NIGHT_BELOW:
            return ahead
    return horizon + 1


def facing_of(env) -> str:
    player = env.player
    target = (int(player.pos[0] + player.facing[0]), int(player.pos[1] + player.facing[1]))
    material, obj = env.engine.world[target]
    if obj is not None:
        return obj.semantic_kind
    return material if material is not None else "boundary"


def objects_in_view(env):
    """The objects other than the player in its 9x7 local view."""
    player = env.player
    px, py = int(player.pos[0]), int(player.pos[1])
    for obj in env.engine.world.objects:
        if obj is not player and abs(int(obj.pos[0]) - px) <= VIEW_HALF[0] and abs(int(obj.pos[1]) - py) <= VIEW_HALF[1]:
            yield obj


def seen_creatures(env) -> set[str]:
    return {obj.semantic_kind for obj in objects_in_view(env)}


def world_facts(env) -> list[str]:
    """The facts that do not depend on the map memory."""
    player = env.player
    world = env.engine.world
    facts = [f"has({item},{count})" for item, count in player.inventory.items() if count >= 1]
    nearby, _ = world.nearby(player.pos, 1)
    facts += [f"near({m})" for m in set(nearby) if m is not None]
    facts.append(f"facing({facing_of(env)})")
    facts.append(f"on({world[player.pos][0]})")
    facts += [f"sees({kind})" for kind in seen_creatures(env) if kind in CREATURE_KINDS]
    if player.sleeping:
        facts.append("sleeping")
    if env.engine.daylight < NIGHT_BELOW:
        facts.append("night")
    return facts


def facts(env, scene: Scene | None = None) -> list[str]:
    """All facts of the current state, sorted; ``scene`` adds ``known`` and ``reachable``."""
    out = world_facts(env)
    if scene is not None:
        out += scene.facts()
    return sorted(set(out))
