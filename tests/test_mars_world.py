"""World files: presets load, omitted sections take the defaults, malformed files name the key."""

from __future__ import annotations

import pytest
import yaml

from walle_asp.envs.mars.world import PRESETS, load_world, parse_world, preset_path
from walle_asp.errors import WorldError


@pytest.mark.parametrize("name", list(PRESETS))
def test_every_preset_loads_and_round_trips(name):
    world = load_world(name)
    assert world.name == name and set(world.npc_objects) == {"cow", "zombie", "skeleton", "plant"}
    again = parse_world(world.to_yaml(), name)
    assert again.model_dump(exclude={"source", "omitted"}) == world.model_dump(exclude={"source", "omitted"})


def test_presets_are_mars_files_verbatim():
    text = preset_path("terrain_task").read_text(encoding="utf-8")
    assert "object: None" in text, "the shipped defect is kept in the file and handled by the loader"


def test_a_path_loads_and_takes_its_folder_name(tmp_path):
    folder = tmp_path / "world_x"
    folder.mkdir()
    (folder / "world.yaml").write_text(preset_path("task").read_text(encoding="utf-8"), encoding="utf-8")
    world = load_world(str(folder / "world.yaml"))
    assert world.name == "world_x" and world.collect["stone"].receive == {"diamond": 1}
    assert load_world(str(folder)).name == "world_x"


def test_omitted_sections_take_the_defaults():
    world = parse_world("walkable: [grass, sand]\n", "tiny")
    assert world.walkable == ("grass", "sand")
    assert set(world.omitted) >= {"collect", "place", "make", "items", "achievements", "npc_objects"}
    assert world.collect["tree"].receive == {"wood": 1} and world.place["table"].uses == {"wood": 2}
    assert load_world("default").omitted == ("items", "achievements")


def test_the_three_shipped_defects_are_decided():
    sand = load_world("terrain_task").collect["sand"]
    assert sand.leaves.material == "lava" and sand.leaves.spawn is None, "'None' reads as no spawn"
    tree = load_world("terrain").walkable_effect["tree"]
    assert (tree.walkable, tree.walk_health, tree.dieable) == (False, 0, False), "missing tree takes the default"


@pytest.mark.parametrize(
    "text, message",
    [
        ("collect:\n  tree: {require: [wood], receive: {}, leaves: grass}\n", "world.yaml:2: collect.tree.require: expected a mapping item -> count, got a list"),
        ("collect:\n  tree: {require: {wood: 0}, receive: {}, leaves: grass}\n", "collect.tree.require.wood: expected an integer >= 1, got 0"),
        ("collect:\n  tree: {require: {}, receive: {gold: 1}, leaves: grass}\n", "collect.tree.receive.gold: expected an item"),
        ("collect:\n  tree: {require: {}, receive: {wood: {amount: 1, probability: 1.5}}, leaves: grass}\n", "collect.tree.receive.wood.probability: expected a probability between 0 and 1, got 1.5"),
        ("collect:\n  tree: {require: {}, receive: {}}\n", "collect.tree: missing key 'leaves'"),
        ("collect:\n  tree: {require: {}, receive: {}, leaves: {material: grass, object: {dragon: 0.1}}}\n", "collect.tree.leaves.object.dragon: expected a creature"),
        ("walkable: [grass, mud]\n", "walkable.1: expected a material"),
        ("walkable: grass\n", "walkable: expected a list of materials, got 'grass'"),
        ("weather: sunny\n", "weather: unknown section"),
        ("place:\n  table: {uses: {wood: 2}, where: [grass], type: object}\n", "place.table.type: expected 'material' for table, got 'object'"),
        ("make:\n  wood_pickaxe: {uses: {wood: 1}, nearby: [table]}\n", "make.wood_pickaxe: missing key 'gives'"),
        ("items:\n  wood: {max: 9, initial: 0}\n", "items: missing the vital 'health'"),
        ("items:\n  health: {max: 9, initial: 10}\n", "items.health.initial: expected at most max (9), got 10"),
        ("npc_objects:\n  cow: {eatable: true}\n", "npc_objects.cow: missing key 'defeatable'"),
        ("terrain_neighbour: {coal: stone}\n", "terrain_neighbour: missing key 'iron'"),
        ("achievements: [collect_wood]\n", "achievements: missing 'collect_stone', which collect.stone.receive.stone can fire"),
        ("drink:\n  water: {inc_drink_func: one, inc_damage_func: 0, inc_food_func: 0}\n", "drink.water.inc_drink_func: expected an integer, got 'one'"),
        ("collect: [\n", "not valid YAML"),
    ],
)
def test_malformed_world_files_name_the_key(text, message):
    with pytest.raises(WorldError) as caught:
        parse_world(text, "bad")
    assert message in str(caught.value)
    assert caught.value.exit_code == 2


def test_npc_flags_must_choose_eatable_or_defeatable():
    data = yaml.safe_load(preset_path("default").read_text(encoding="utf-8"))
    data["npc_objects"]["cow"]["defeatable"] = True
    with pytest.raises(WorldError, match=r"npc_objects\.cow: expected exactly one of eatable and defeatable"):
        parse_world(yaml.safe_dump(data), "bad")


def test_unknown_world_names_list_the_presets(tmp_path):
    with pytest.raises(WorldError, match="no such preset or file .*terrain_survival_task"):
        load_world("nowhere")
    bad = tmp_path / "w.yaml"
    bad.write_text("collect: 3\n", encoding="utf-8")
    with pytest.raises(WorldError, match=r"w\.yaml:1: collect: expected a mapping"):
        load_world(str(bad))


def test_world_commands(cli, tmp_path):
    code, out, _ = cli("world", "list")
    assert code == 0 and "terrain_survival_task" in out and "world_terr_npc_ach" in out
    code, out, _ = cli("world", "show", "task")
    assert code == 0 and yaml.safe_load(out)["collect"]["stone"]["receive"] == {"diamond": 1}
    code, _, err = cli("world", "show", "nowhere")
    assert code == 2 and "no such preset or file" in err
    out_file = tmp_path / "task.lp"
    code, out, _ = cli("world", "rules", "task", "--out", str(out_file))
    assert code == 0 and out_file.exists()
    code, out, _ = cli("check", str(out_file))
    assert code == 0 and "gate passed" in out
