"""Goal costs through a world's tech tree: demand with stations, chance yields, tools first."""

from __future__ import annotations

import yaml

from walle_asp.envs.mars import recipes
from walle_asp.envs.mars.world import load_world, parse_world, preset_path


def flat(_material):
    """Every material one step away, three steps a collect."""
    return (1.0, 3.0)


def _edited(preset="default", **sections):
    data = yaml.safe_load(preset_path(preset).read_text(encoding="utf-8"))
    for path, value in sections.items():
        node = data
        keys = path.split("__")
        for key in keys[:-1]:
            node = node[key]
        node[keys[-1]] = value
    return parse_world(yaml.safe_dump(data), "edited")


def test_a_make_demands_its_stations_items_unless_they_stand():
    world = load_world("default")
    demand, stations = recipes.demand_of(world, ("make", "wood_pickaxe"))
    assert dict(demand) == {"wood": 3} and stations == ("table",)  # one for the pickaxe, two for the table
    demand, stations = recipes.demand_of(world, ("make", "stone_pickaxe"), standing=frozenset({"table"}))
    assert dict(demand) == {"wood": 1, "stone": 1} and stations == ()


def test_the_estimate_counts_collects_stations_and_tools():
    world = load_world("default")
    found = recipes.estimate(world, ("make", "wood_pickaxe"), flat)
    # three wood from trees (1 + 3 * 3 steps), place the table, make: 12 steps
    assert found is not None and found.cost == 12.0 and found.stations == ("table",)
    stone = recipes.estimate(world, ("make", "stone_pickaxe"), flat)
    # three wood, and a stone, which needs a wood pickaxe first (a goal of its own: 12 steps)
    assert stone.cost == (1 + 3 * 3) + (1 + 3 + 12) + 2
    assert recipes.estimate(world, ("make", "stone_pickaxe"), flat, have={"wood_pickaxe": 1}).cost == stone.cost - 12


def test_chance_yields_count_at_their_expectation():
    world = _edited("terrain", place__plant__uses={"sapling": 2})
    found = recipes.estimate(world, ("place", "plant"), flat)
    assert found.cost == 1 + 3 * 20 + 1  # sapling at p 0.1 from grass: ten collects each


def test_unreachable_goals_and_the_cheapest_goal():
    world = _edited(collect__tree__require={"wood_pickaxe": 1})
    assert recipes.estimate(world, ("make", "wood_pickaxe"), flat) is None
    assert recipes.cheapest(world, "make", flat) is None
    assert recipes.estimate(load_world("default"), ("make", "wood_pickaxe"), lambda m: None) is None
    best = recipes.cheapest(load_world("task"), "make", flat)
    assert best is not None and best.goal[0] == "make"
    assert all(best.cost <= recipes.estimate(load_world("task"), ("make", t), flat).cost
               for t in load_world("task").make if recipes.estimate(load_world("task"), ("make", t), flat))
