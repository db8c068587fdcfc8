"""Helpers for the Mars tests: envs per preset and a staged patch of map around the player.

Staging clears every creature, sets a patch of one safe material around the player, empties the
inventory (vitals at 5 unless told) and zeroes the hidden counters, so that one step shows one
rule and nothing else.
"""

from __future__ import annotations

from functools import lru_cache

from walle_asp.envs.mars.engine import MarsPlant, make_creature
from walle_asp.envs.mars.env import MarsEnv
from walle_asp.envs.mars.world import TERRAIN, VITALS

SEED = 0


@lru_cache(maxsize=None)
def _env(name: str) -> MarsEnv:
    return MarsEnv(name, render=False)


def fresh(name: str) -> MarsEnv:
    """The preset's env, reset with the shared seed (the map layout is cached across presets)."""
    env = _env(name)
    env.reset(SEED)
    return env


def ground_of(world) -> str:
    """A material the player can stand and move on with no walking effect."""
    for material in ("grass", "sand", "path") + TERRAIN:
        effect = world.walkable_effect.get(material)
        if material in world.walkable and (effect is None or (not effect.dieable and effect.walk_health == 0)):
            return material
    raise AssertionError(f"{world.name}: no neutral walkable material")


def stage(env: MarsEnv, ground: str | None = None, radius: int = 4, vitals: int = 5, facing=(1, 0)) -> None:
    world = env.engine.world
    player = env.player
    for obj in list(world.objects):
        if obj is not player:
            world.remove(obj)
    ground = ground or ground_of(env.world)
    px, py = int(player.pos[0]), int(player.pos[1])
    for x in range(px - radius, px + radius + 1):
        for y in range(py - radius, py + radius + 1):
            world[(x, y)] = ground
    for item in player.inventory:
        player.inventory[item] = vitals if item in VITALS else 0
    player.sleeping = False
    player.facing = facing
    env._done = False  # a staged situation starts alive, whatever the last one did
    calm(env)


def calm(env: MarsEnv) -> None:
    player = env.player
    player._hunger = player._thirst = player._fatigue = player._recover = 0
    player._last_health = player.health
    env.engine._last_health = player.health


def put(env: MarsEnv, offset, material: str) -> tuple[int, int]:
    player = env.player
    cell = (int(player.pos[0]) + offset[0], int(player.pos[1]) + offset[1])
    env.engine.world[cell] = material
    return cell


def front(env: MarsEnv) -> tuple[int, int]:
    player = env.player
    return (int(player.pos[0] + player.facing[0]), int(player.pos[1] + player.facing[1]))


def spawn(env: MarsEnv, kind: str, offset):
    player = env.player
    cell = (int(player.pos[0]) + offset[0], int(player.pos[1]) + offset[1])
    if kind == "plant":
        obj = MarsPlant(env.engine.world, cell, player)
    else:
        obj = make_creature(kind, env.engine.world, cell, player)
    env.engine.world.add(obj)
    return obj


def give(env: MarsEnv, **items: int) -> None:
    for item, amount in items.items():
        env.player.inventory[item] = amount


def step(env: MarsEnv, action: str) -> dict:
    calm(env)
    _, _, _, info = env.step(action)
    return info
