"""The whole vocabulary of a Mars world: every fluent a state can hold, every high-level action.

    fluents, actions = mars_vocabulary(load_world("default"))
    model = WorldModel(rules, kg=kg, fluents=fluents, actions=actions)   # grounds each action once

A world model seeded with it never grows its universe on a Mars state, so it grounds each
action's program once instead of again whenever play shows it a new fluent. The fluents are
those :mod:`~walle_asp.envs.mars.state` produces; the actions those :class:`~walle_asp.envs.mars.skills.Skills`
accepts.
"""

from __future__ import annotations

from .engine import DIRECTIONS
from .scene import CREATURE_KINDS
from .skills import EATABLE_TARGETS
from .world import ITEMS, MAKEABLE, MATERIALS, PLACEABLE, World


def mars_fluents(world: World) -> set[str]:
    """``has(I,1..max)`` of every item, ``near``/``on`` of materials, ``facing``/``known``/``reachable``
    of materials and creatures, ``sees`` of creatures, ``sleeping``, ``night``."""
    things = MATERIALS + CREATURE_KINDS
    out = {"sleeping", "night", "facing(boundary)"}
    for item in sorted(set(ITEMS) | set(world.items)):
        out |= {f"has({item},{n})" for n in range(1, max(world.max_of(item), 1) + 1)}
    out |= {f"near({m})" for m in MATERIALS} | {f"on({m})" for m in MATERIALS}
    out |= {f"sees({c})" for c in CREATURE_KINDS}
    out |= {f"{kind}({x})" for kind in ("facing", "known", "reachable") for x in things}
    return out


def mars_actions(world: World) -> set[str]:
    """Every action term the skills accept (in every world the same)."""
    out = {f"collect({m})" for m in MATERIALS} | {f"drink({m})" for m in MATERIALS}
    out |= {f"place({x})" for x in PLACEABLE} | {f"make({x})" for x in MAKEABLE}
    out |= {f"attack({c})" for c in CREATURE_KINDS} | {f"eat({x})" for x in EATABLE_TARGETS}
    out |= {f"go_to({x})" for x in MATERIALS + CREATURE_KINDS} | {f"move({d})" for d in DIRECTIONS}
    out |= {"sleep", "do", "noop", "shelter"}
    return out


def mars_vocabulary(world: World) -> tuple[set[str], set[str]]:
    """(fluents, actions) of ``world``: the universe to seed a world model with."""
    return mars_fluents(world), mars_actions(world)
