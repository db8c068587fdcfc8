"""New worlds keep every achievement reachable; the solvability check catches worlds that do not."""

from __future__ import annotations

import pytest
import yaml

from walle_asp.envs.mars.generate import check_world, new_world, parse_changes, sample_counts
from walle_asp.envs.mars.world import PRESETS, load_world, parse_world, preset_path
from walle_asp.errors import BadInputError


def _default_data() -> dict:
    return yaml.safe_load(preset_path("default").read_text(encoding="utf-8"))


def _world(data: dict):
    return parse_world(yaml.safe_dump(data), "edited")


@pytest.mark.parametrize("name", list(PRESETS))
def test_the_presets_pass_except_the_one_mars_flags(name):
    result = check_world(load_world(name), sample_counts(load_world(name)))
    if name == "survival_task":
        assert result.problems == ("energy: health sources minus health sinks is 1, expected -3..0",)
    else:
        assert result.ok, result.problems


def test_a_cycle_in_the_tech_tree_is_caught():
    data = _default_data()
    data["collect"]["tree"]["require"] = {"wood_pickaxe": 1}
    problems = check_world(_world(data)).problems
    assert "tech tree: collect_wood is not reachable (has_wood cannot be derived)" in problems
    assert "tech tree: make_wood_pickaxe is not reachable (make_wood_pickaxe cannot be derived)" in problems


def test_an_unsafe_spawn_and_an_unreachable_key_are_caught():
    data = _default_data()
    data["terrain_neighbour"]["player"] = "water"
    data["collect"]["water"]["require"] = {"sapling": 1}
    problems = check_world(_world(data)).problems
    assert "reachability: the spawn material water is unsafe and cannot be mined without tools" in problems
    data = _default_data()
    data["terrain_neighbour"]["coal"] = "lava"
    problems = check_world(_world(data)).problems
    assert any(p.startswith("reachability: coal lies beyond lava") for p in problems)


def test_the_energy_balance_and_the_budget():
    data = _default_data()
    data["drink"]["water"]["inc_drink_func"] = 0
    assert "energy: nothing raises drink" in check_world(_world(data)).problems
    data = _default_data()
    data["place"]["table"]["uses"] = {"diamond": 9}
    data["make"]["wood_pickaxe"]["uses"] = {"diamond": 9, "wood": 1}
    world = _world(data)
    assert any(p.startswith("budget: diamond runs short") for p in check_world(world, sample_counts(world)).problems)


@pytest.mark.parametrize("changes", ["terrain", "survival", "task", "terrain,survival,task"])
def test_new_worlds_pass_the_check_and_change_only_what_was_asked(changes):
    world, report = new_world(21, changes)
    assert report.check.ok and check_world(world, sample_counts(world)).ok
    base = load_world("default")
    asked = set(parse_changes(changes))
    assert (world.terrain_neighbour != base.terrain_neighbour) or "terrain" not in asked or world.walkable != base.walkable
    if "survival" not in asked:
        assert world.npc_objects == parse_world("", "base").npc_objects
    if "task" not in asked:
        assert world.make == parse_world("", "base").make
    again, _ = new_world(21, changes)
    assert again.to_yaml() == world.to_yaml(), "the same seed gives the same world"


def test_world_new_writes_a_loadable_file(cli, tmp_path):
    out = tmp_path / "w.yaml"
    code, text, _ = cli("world", "new", "--seed", "3", "--change", "survival,task", "--out", str(out))
    assert code == 0 and "solvable after" in text
    world = load_world(str(out))
    assert world.name == "w" and "Mars (github.com/XiaojuanTang/Mars, MIT" in out.read_text(encoding="utf-8")
    assert check_world(world).ok
    code, _, err = cli("world", "new", "--seed", "3", "--change", "weather", "--out", str(out))
    assert code == 2 and "unknown change 'weather'" in err


def test_changes_are_named():
    assert parse_changes("task, terrain") == ("terrain", "task")
    with pytest.raises(BadInputError, match="expected some of terrain, survival, task"):
        parse_changes("")


def test_a_world_where_nothing_feeds_without_hurting_is_not_playable():
    from walle_asp.envs.mars.generate import check_playable

    data = yaml.safe_load(preset_path("default").read_text())
    assert check_playable(parse_world(yaml.safe_dump(data), "ok")) == []
    for spec in data["npc_objects"].values():
        if spec.get("eatable") and spec.get("inc_food_func", 0) > 0:
            spec["eat_health_damage_func"] = -1
    problems = check_playable(parse_world(yaml.safe_dump(data), "starving"))
    assert problems == ["playable: nothing can be eaten for food without losing health"]
    world, _ = new_world(223, "terrain,survival,task")
    assert check_playable(world) == []
