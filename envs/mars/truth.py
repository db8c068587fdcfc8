"""The ground-truth rule file of a world: its true failure conditions and effects.

This is the evaluation oracle (``walle-asp world rules NAME|PATH --out W.lp``): nothing that learns
may read it. Every rule reads only the state before the action (``holds``, ``occurs``, ``count``)
and auxiliaries defined here. What the rules say follows the engine
(:mod:`walle_asp.envs.mars.engine`) and the skills (:mod:`walle_asp.envs.mars.skills`):

* failure: mining (``collect``, ``drink``, ``do`` on a material) needs an entry and the required
  items; ``place`` needs a free target of the right material and the items it uses; ``make`` needs
  every station in the 3x3 square and the items; ``sleep`` needs energy below max; ``eat(plant)``
  a ripe plant in front; eating a creature needs an eatable one; plants and arrows cannot be
  killed; ``go_to(X)`` needs ``reachable(X)``; a sleeping player (energy below max) can do nothing
  but sleep;
* effects of a successful action: ``effect`` for what nothing else in the world can change in the
  same step (the items used, made and mined, clamped at their maximum); ``may`` for the rest, with
  the probability in the gloss: random receives and spawns, and the changes to vitals and to what
  is faced, which are certain but can be masked in the same step by hidden counters (hunger,
  thirst, fatigue, recovery) or by creatures moving after the player.
"""

from __future__ import annotations

import datetime as _dt
from pathlib import Path

from walle_asp.records import Rule, RuleFileHeader, RuleSet

from .world import CREATURES as NPC_KINDS
from .world import MAKEABLE, MATERIALS, PLACEABLE, VITALS, World

VITAL_NOTE = "certain; a vital can also tick in the same step"
FACING_NOTE = "certain, unless a creature steps in front in the same step"


class _Rules:
    def __init__(self, world: World):
        self.world = world
        self.rules: list[Rule] = []

    def add(self, rule_id: str, kind: str, gloss: str, *clauses: str) -> None:
        self.rules.append(Rule(id=rule_id, kind=kind, gloss=gloss, clause="\n".join(clauses)))

    def aux(self, signature: str, gloss: str, *clauses: str) -> None:
        self.add(signature, "aux", gloss, *clauses)

    # an inventory change of +delta/-delta of item when `body` holds, clamped to [0, max]
    def change(self, rule_id: str, gloss: str, body: str, item: str, delta: int, chance: bool = False) -> None:
        kind = "may" if chance or item in VITALS else "effect"
        top = self.world.max_of(item)
        if delta > 0:
            clauses = [
                f"{_head(kind, rule_id, f'gained({item},{delta})')} :- {body}, count(T,{item},N), N + {delta} <= {top}.",
            ]
            if delta > 1:
                clauses.append(f"{_head(kind, rule_id, f'gained({item},{top}-N)')} :- {body}, count(T,{item},N), N + {delta} > {top}, N < {top}.")
        else:
            loss = -delta
            clauses = [f"{_head(kind, rule_id, f'lost({item},{loss})')} :- {body}, count(T,{item},N), N >= {loss}."]
            if loss > 1:
                clauses.append(f"{_head(kind, rule_id, f'lost({item},N)')} :- {body}, count(T,{item},N), N > 0, N < {loss}.")
        if kind == "may" and not chance:
            gloss = f"{gloss} ({VITAL_NOTE})"
        self.add(rule_id, kind, gloss, *clauses)


def _a(noun: str) -> str:
    return f"{'an' if noun[0] in 'aeiou' else 'a'} {noun}"


def _head(kind: str, rule_id: str, effect: str) -> str:
    return f"{kind}({rule_id},T,{effect})"


def ground_truth(world: World, *, date: str | None = None) -> RuleSet:
    """The world's true rules as a :class:`RuleSet` (write it with ``rulefile.write_ruleset``)."""
    r = _Rules(world)
    energy_max = world.max_of("energy")
    _auxiliaries(r, energy_max)
    _general(r, energy_max)
    _mining(r)
    _placing(r)
    _making(r)
    _creatures(r)
    header = RuleFileHeader(
        title=f"ground truth of the Mars world {world.name}",
        env="mars",
        world=world.name,
        learner="ground-truth",
        source=(world.source,) if world.source else (),
        date=date or _dt.date.today().isoformat(),
    )
    return RuleSet(header=header, rules=tuple(r.rules))


def _auxiliaries(r: _Rules, energy_max: int) -> None:
    r.aux("mars_material/1", "the materials of a Mars map", *(f"mars_material({m})." for m in MATERIALS))
    r.aux(
        "mines/2", "the action mines the material M in front (collect, drink, or do on a material)",
        "mines(T,M) :- occurs(T,collect(M)).",
        "mines(T,M) :- occurs(T,drink(M)).",
        "mines(T,M) :- occurs(T,do), holds(T,facing(M)), mars_material(M).",
    )
    r.aux("asleep/1", f"the player sleeps with energy below {energy_max}: its actions are replaced by sleep",
          f"asleep(T) :- holds(T,sleeping), count(T,energy,N), N < {energy_max}.")
    r.aux("faces_goal/1", "go_to(X) while already facing X", "faces_goal(T) :- occurs(T,go_to(X)), holds(T,facing(X)).")
    if r.world.place:
        r.aux(
            "place_target/2", "the cell in front is a material X may be placed on",
            *(f"place_target(T,{thing}) :- occurs(T,place({thing})), holds(T,facing({m}))." for thing, rule in r.world.place.items() for m in rule.where),
        )


def _general(r: _Rules, energy_max: int) -> None:
    r.add("r_asleep", "fail", "while asleep (energy below max) every action but sleep and noop is replaced by sleep",
          "fails(r_asleep,T) :- asleep(T), occurs(T,A), A != sleep, A != noop, not faces_goal(T).")
    r.add("r_sleep_energy_full", "fail", f"sleep is refused when energy is {energy_max} or more",
          f"fails(r_sleep_energy_full,T) :- occurs(T,sleep), count(T,energy,N), N >= {energy_max}.")
    r.add("r_go_to_unreachable", "fail", "go_to(X) fails when no believed path ends facing X",
          "fails(r_go_to_unreachable,T) :- occurs(T,go_to(X)), not holds(T,reachable(X)).")
    r.add("r_go_to_faces", "may", f"a successful go_to(X) ends facing X ({FACING_NOTE})",
          "may(r_go_to_faces,T,becomes(facing(X))) :- occurs(T,go_to(X)), not failed(T), not holds(T,facing(X)).")
    r.add("r_do_boundary", "fail", "there is nothing to mine beyond the map",
          "fails(r_do_boundary,T) :- occurs(T,do), holds(T,facing(boundary)).")
    r.add("r_shelter_day", "fail", "there is no night to shelter from in daylight",
          "fails(r_shelter_day,T) :- occurs(T,shelter), not holds(T,night).")


def _mining(r: _Rules) -> None:
    world = r.world
    for material in MATERIALS:
        rule = world.collect.get(material)
        body = f"mines(T,{material}), not failed(T)"
        if rule is None:
            r.add(f"r_collect_{material}_none", "fail", f"{material} cannot be collected (no entry)",
                  f"fails(r_collect_{material}_none,T) :- mines(T,{material}).")
            continue
        for item, amount in rule.require.items():
            r.add(f"r_collect_{material}_needs_{item}", "fail", f"collecting {material} needs {amount} {item}",
                  f"fails(r_collect_{material}_needs_{item},T) :- mines(T,{material}), count(T,{item},N), N < {amount}.")
        delta: dict[str, int] = {}
        for item, amount in rule.fixed.items():
            delta[item] = delta.get(item, 0) + amount
        drink = world.drink.get(material)
        if drink is not None:
            for item, amount in (("drink", drink.inc_drink_func), ("food", drink.inc_food_func), ("health", drink.inc_damage_func)):
                delta[item] = delta.get(item, 0) + amount
        for item, amount in delta.items():
            if amount:
                verb = "gives" if amount > 0 else "costs"
                r.change(f"r_collect_{material}_{verb}_{item}", f"collecting {material} {verb} {abs(amount)} {item}", body, item, amount)
        for item, chance in rule.chances.items():
            r.change(f"r_collect_{material}_chance_{item}", f"collecting {material} gives {chance.amount} {item} with probability {chance.probability:g}",
                     body, item, chance.amount, chance=True)
        leaves = rule.leaves
        spawn = leaves.spawn
        if leaves.material != material:
            note = f"probability {1 - spawn.probability:g}" if spawn else FACING_NOTE
            r.add(f"r_collect_{material}_leaves", "may", f"collecting {material} leaves {leaves.material} in front ({note})",
                  f"may(r_collect_{material}_leaves,T,becomes(facing({leaves.material}))) :- {body}.",
                  f"may(r_collect_{material}_leaves,T,stops(facing({material}))) :- {body}.")
        if spawn is not None:
            r.add(f"r_collect_{material}_spawns", "may", f"collecting {material} makes {_a(spawn.creature)} appear in front with probability {spawn.probability:g}",
                  f"may(r_collect_{material}_spawns,T,becomes(facing({spawn.creature}))) :- {body}.")


def _placing(r: _Rules) -> None:
    world = r.world
    for thing in PLACEABLE:
        rule = world.place.get(thing)
        if rule is None:
            r.add(f"r_place_{thing}_none", "fail", f"{thing} cannot be placed (no entry)", f"fails(r_place_{thing}_none,T) :- occurs(T,place({thing})).")
            continue
        where = ", ".join(rule.where) or "nothing"
        r.add(f"r_place_{thing}_where", "fail", f"{thing} can be placed only on a free cell of {where}",
              f"fails(r_place_{thing}_where,T) :- occurs(T,place({thing})), not place_target(T,{thing}).")
        body = f"occurs(T,place({thing})), not failed(T)"
        for item, amount in rule.uses.items():
            r.add(f"r_place_{thing}_needs_{item}", "fail", f"placing {thing} needs {amount} {item}",
                  f"fails(r_place_{thing}_needs_{item},T) :- occurs(T,place({thing})), count(T,{item},N), N < {amount}.")
            r.change(f"r_place_{thing}_uses_{item}", f"placing {thing} uses {amount} {item}", body, item, -amount)
        r.add(f"r_place_{thing}_in_front", "may", f"a placed {thing} is in front ({FACING_NOTE})",
              f"may(r_place_{thing}_in_front,T,becomes(facing({thing}))) :- {body}, not holds(T,facing({thing})).",
              f"may(r_place_{thing}_in_front,T,stops(facing(M))) :- {body}, holds(T,facing(M)), M != {thing}.")
        if rule.type == "material":
            r.add(f"r_place_{thing}_near", "may", f"a placed {thing} is near (certain, off the map's first row and column)",
                  f"may(r_place_{thing}_near,T,becomes(near({thing}))) :- {body}, not holds(T,near({thing})).")


def _making(r: _Rules) -> None:
    world = r.world
    for tool in MAKEABLE:
        rule = world.make.get(tool)
        if rule is None:
            r.add(f"r_make_{tool}_none", "fail", f"{tool} cannot be made (no entry)", f"fails(r_make_{tool}_none,T) :- occurs(T,make({tool})).")
            continue
        for station in rule.nearby:
            r.add(f"r_make_{tool}_near_{station}", "fail", f"making {tool} needs {_a(station)} nearby",
                  f"fails(r_make_{tool}_near_{station},T) :- occurs(T,make({tool})), not holds(T,near({station})).")
        body = f"occurs(T,make({tool})), not failed(T)"
        for item, amount in rule.uses.items():
            r.add(f"r_make_{tool}_needs_{item}", "fail", f"making {tool} needs {amount} {item}",
                  f"fails(r_make_{tool}_needs_{item},T) :- occurs(T,make({tool})), count(T,{item},N), N < {amount}.")
            r.change(f"r_make_{tool}_uses_{item}", f"making {tool} uses {amount} {item}", body, item, -amount)
        r.change(f"r_make_{tool}_gives", f"making {tool} gives {rule.gives} {tool}", body, tool, rule.gives)


def _creatures(r: _Rules) -> None:
    world = r.world
    plant = world.npc_objects["plant"]
    r.add("r_eat_plant_unripe", "fail", "only a ripe plant in front can be eaten",
          "fails(r_eat_plant_unripe,T) :- occurs(T,eat(plant)), not holds(T,facing(ripe_plant)).")
    body = "occurs(T,eat(plant)), not failed(T)"
    for item, amount in (("food", 4 * plant.inc_food_func), ("drink", 2 * plant.inc_thirst_func), ("health", plant.eat_health_damage_func)):
        if amount:
            verb = "gives" if amount > 0 else "costs"
            r.change(f"r_eat_plant_{verb}_{item}", f"eating a ripe plant {verb} {abs(amount)} {item}", body, item, amount)
    r.add("r_eat_plant_unripens", "may", f"an eaten plant is unripe again ({FACING_NOTE})",
          f"may(r_eat_plant_unripens,T,becomes(facing(plant))) :- {body}.")
    for kind in ("plant", "ripe_plant", "arrow"):
        r.add(f"r_attack_{kind}", "fail", f"{_a(kind.replace('_', ' '))} cannot be killed by the player",
              f"fails(r_attack_{kind},T) :- occurs(T,attack({kind})).")
    for kind in NPC_KINDS:
        if kind == "plant":
            continue
        spec = world.npc_objects[kind]
        if not spec.eatable:
            r.add(f"r_eat_{kind}_not_eatable", "fail", f"{_a(kind)} is not eatable here (killing it only defeats it)",
                  f"fails(r_eat_{kind}_not_eatable,T) :- occurs(T,eat({kind})).")
            continue
        for verb_action in ("eat", "attack"):
            body = f"occurs(T,{verb_action}({kind})), not failed(T)"
            for item, amount in (("food", 6 * spec.inc_food_func), ("drink", spec.inc_thirst_func), ("health", 2 * spec.eat_health_damage_func)):
                if amount:
                    verb = "gives" if amount > 0 else "costs"
                    r.change(f"r_{verb_action}_{kind}_{verb}_{item}", f"killing an eatable {kind} ({verb_action}) {verb} {abs(amount)} {item}", body, item, amount)


def write_truth(world: World, path: str | Path, *, date: str | None = None) -> RuleSet:
    """Write the ground truth of ``world`` to ``path`` (gated, canonical, atomic)."""
    from walle_asp.rulefile import write_ruleset

    ruleset = ground_truth(world, date=date)
    write_ruleset(path, ruleset)
    return ruleset
