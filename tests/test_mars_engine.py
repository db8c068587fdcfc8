"""Every section of every preset takes effect in the running env (SEMANTICS §2-§5, §8, §10).

The generic tests drive each collect, place and make entry, each material's walkability and each
creature's flags through the engine and compare with the loaded world; the table tests pin the
concrete changes SEMANTICS §10 lists per preset, so a misread world file cannot pass both.
"""

from __future__ import annotations

import pytest
from test_mars_support import calm, fresh, front, give, put, spawn, stage, step

from walle_asp.envs.mars.engine import MarsArrow
from walle_asp.envs.mars.env import MarsEnv
from walle_asp.envs.mars.world import MATERIALS, PRESETS, TERRAIN, VITALS, load_world

PRESET_NAMES = list(PRESETS)


# ------------------------------------------------------------------ collect, place, make


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_every_collect_entry_takes_effect(name):
    env = fresh(name)
    world = env.world
    for material in MATERIALS:
        rule = world.collect.get(material)
        stage(env)
        put(env, (1, 0), material)
        if rule is None:
            info = step(env, "do")
            assert info["event"] == f"I failed to mine {material} block in front of me. "
            assert env.engine.world[front(env)][0] == material
            continue
        give(env, **rule.require)
        before = dict(env.player.inventory)
        info = step(env, "do")
        assert info["outcome"].success, (name, material, info["event"])
        assert info["event"].startswith(f"I successfully mined {material} block in front of me. After mining, the remaining block is {rule.leaves.material} ")
        assert env.engine.world[front(env)][0] == rule.leaves.material
        drink = world.drink.get(material)
        for item, amount in rule.fixed.items():
            extra = {"drink": drink.inc_drink_func, "food": drink.inc_food_func, "health": drink.inc_damage_func}.get(item, 0) if drink else 0
            top = world.items[item].max
            assert env.player.inventory[item] == min(top, max(0, before[item] + amount + extra)), (name, material, item)
        if drink is not None:
            for item, delta in (("drink", drink.inc_drink_func), ("food", drink.inc_food_func), ("health", drink.inc_damage_func)):
                if item not in rule.fixed:
                    assert env.player.inventory[item] == before[item] + delta, (name, material, item)
        for item, amount in rule.require.items():
            stage(env)
            put(env, (1, 0), material)
            give(env, **{k: v for k, v in rule.require.items() if k != item}, **{item: amount - 1})
            info = step(env, "do")
            assert not info["outcome"].success
            assert info["event"] == f"I failed to mine {material} block in front of me. "
            assert env.engine.world[front(env)][0] == material


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_chance_receives_take_disjoint_intervals(name):
    env = fresh(name)
    for material, rule in env.world.collect.items():
        if not rule.chances:
            continue
        counts = {item: 0 for item in rule.chances}
        trials = 300
        for _ in range(trials):
            stage(env)
            put(env, (1, 0), material)
            give(env, **rule.require)
            info = step(env, "do")
            got = [item for item in rule.chances if info["outcome"].received.get(item)]
            assert len(got) <= 1, "one draw gives at most one chance entry"
            for item in got:
                counts[item] += 1
        for item, chance in rule.chances.items():
            assert abs(counts[item] / trials - chance.probability) < 0.08, (name, material, item, counts[item])


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_every_place_entry_takes_effect(name):
    env = fresh(name)
    for thing, rule in env.world.place.items():
        target = rule.where[0]
        stage(env)
        put(env, (1, 0), target)
        give(env, **rule.uses)
        info = step(env, f"place_{thing}")
        assert info["outcome"].success, (name, thing)
        last = list(rule.uses.values())[-1]
        assert info["event"] == f"I used {last} {dict(rule.uses)!r} to successfully place {thing} in front of me."
        material, obj = env.engine.world[front(env)]
        if rule.type == "material":
            assert material == thing
        else:
            assert obj is not None and obj.kind == "plant"
        assert all(env.player.inventory[i] == 0 for i in rule.uses)
        outside = [m for m in MATERIALS if m not in rule.where]
        if outside:
            stage(env)
            put(env, (1, 0), outside[0])
            give(env, **rule.uses)
            assert not step(env, f"place_{thing}")["outcome"].success
        for item, amount in rule.uses.items():
            stage(env)
            put(env, (1, 0), target)
            give(env, **{**rule.uses, item: amount - 1})
            info = step(env, f"place_{thing}")
            assert not info["outcome"].success and info["event"] == f"I failed to place {thing} in front of me. "
        stage(env)
        put(env, (1, 0), target)
        spawn(env, "cow", (1, 0))
        give(env, **rule.uses)
        assert not step(env, f"place_{thing}")["outcome"].success, "a creature in front blocks placing"


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_every_make_entry_takes_effect(name):
    env = fresh(name)
    corners = [(-1, -1), (1, -1), (-1, 1), (1, 1)]
    for tool, rule in env.world.make.items():
        stage(env)
        for station, corner in zip(rule.nearby, corners):
            put(env, corner, station)
        give(env, **rule.uses)
        info = step(env, f"make_{tool}")
        assert info["outcome"].success and info["event"] == f"I made {tool}. ", (name, tool)
        assert env.player.inventory[tool] == rule.gives
        for station in rule.nearby:
            stage(env)
            for other, corner in zip(rule.nearby, corners):
                if other != station:
                    put(env, corner, other)
            give(env, **rule.uses)
            info = step(env, f"make_{tool}")
            assert not info["outcome"].success and info["event"] == f"I failed to make {tool}. "
        for item, amount in rule.uses.items():
            stage(env)
            for station, corner in zip(rule.nearby, corners):
                put(env, corner, station)
            give(env, **{**rule.uses, item: amount - 1})
            assert not step(env, f"make_{tool}")["outcome"].success


# ------------------------------------------------------------------ walking


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_walkability_and_walking_effects(name):
    env = fresh(name)
    world = env.world
    for material in TERRAIN:
        stage(env)
        start = tuple(int(v) for v in env.player.pos)
        put(env, (1, 0), material)
        info = step(env, "move_right")
        moved = tuple(int(v) for v in env.player.pos) != start
        assert moved == (material in world.walkable), (name, material)
        assert info["event"] == ("I successfully moved." if moved else "I failed to move.")
        effect = world.walkable_effect.get(material)
        if moved and effect is not None:
            expected = 0 if effect.dieable else max(0, 5 + effect.walk_health)
            assert env.player.health == expected, (name, material)
        elif not moved:
            assert env.player.health == 5


# ------------------------------------------------------------------ creatures


def _only(env, creature):
    """Remove what crafter's balancing spawned, keeping the player, ``creature`` and arrows."""
    world = env.engine.world
    for obj in list(world.objects):
        if obj is not env.player and obj is not creature and not isinstance(obj, MarsArrow):
            world.remove(obj)


def _box(env, cell):
    """Surround ``cell`` with trees except toward the player, so a creature there cannot move."""
    px, py = int(env.player.pos[0]), int(env.player.pos[1])
    for dx, dy in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        spot = (cell[0] + dx, cell[1] + dy)
        if spot != (px, py):
            env.engine.world[spot] = "tree"


@pytest.mark.parametrize("name", PRESET_NAMES)
@pytest.mark.parametrize("kind", ["cow", "zombie", "skeleton"])
def test_killing_and_eating_follow_the_flags(name, kind):
    env = fresh(name)
    spec = env.world.npc_objects[kind]
    stage(env)
    _box(env, front(env))
    spawn(env, kind, (1, 0))
    give(env, iron_sword=1)
    info = step(env, "do")
    assert info["outcome"].killed == kind and info["achievements"][f"kill_{kind}"] == 1
    assert info["event"] == f"I interacted with {kind} in front of me. {kind} died. "
    inv = env.player.inventory
    if spec.eatable:
        assert inv["food"] == min(9, max(0, 5 + 6 * spec.inc_food_func))
        assert inv["drink"] == min(9, max(0, 5 + spec.inc_thirst_func))
    else:
        assert (inv["food"], inv["drink"]) == (5, 5)
    assert env.engine.world[front(env)][1] is None, "the dead creature is removed in the same step"


@pytest.mark.parametrize("name", PRESET_NAMES)
@pytest.mark.parametrize("kind", ["cow", "zombie", "skeleton"])
def test_melee_follows_attackable_and_its_damage(name, kind):
    env = fresh(name)
    spec = env.world.npc_objects[kind]
    stage(env)
    _box(env, front(env))
    creature = spawn(env, kind, (1, 0))
    creature.cooldown = 0
    if spec.arrowable:
        creature.reload = 10 ** 6  # keep its arrows out of this test
    step(env, "noop")
    expected = 5 + spec.closable_health_damage_func * 2 if spec.attackable else 5
    assert env.player.health == max(0, min(9, expected)), (name, kind)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_shooters_and_arrow_damage(name):
    env = fresh(name)
    for kind in ("cow", "zombie", "skeleton"):
        spec = env.world.npc_objects[kind]
        stage(env)
        creature = spawn(env, kind, (3, 0))
        creature.cooldown = 10 ** 6
        shots = 0
        health_changes = set()
        for _ in range(60):
            before = env.player.health
            step(env, "noop")
            shots += sum(isinstance(o, MarsArrow) for o in env.engine.world.objects)
            if env.player.health != before:
                health_changes.add(env.player.health - before)
            env.player.inventory["health"] = 5
            _only(env, creature)
        if spec.arrowable:
            assert shots > 0, (name, kind)
            if spec.arrow_damage_func:
                assert 2 * spec.arrow_damage_func in health_changes, (name, kind, health_changes)
        else:
            assert shots == 0, (name, kind)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_chasers_close_in_and_static_creatures_stay(name):
    env = fresh(name)
    for kind in ("cow", "zombie", "skeleton"):
        spec = env.world.npc_objects[kind]
        stage(env, radius=8)
        creature = spawn(env, kind, (6, 0))
        creature.cooldown = creature.reload = 10 ** 6
        start = tuple(int(v) for v in creature.pos)
        for _ in range(12):
            step(env, "noop")
            _only(env, creature)
        distance = env.player.distance(creature)
        if spec.closable and not spec.arrowable:
            assert distance < 5, (name, kind, distance)
        elif not spec.arrowable and not spec.can_walk:
            assert tuple(int(v) for v in creature.pos) == start, (name, kind)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_plants_ripen_after_30_steps_and_feed_by_the_flags(name):
    env = fresh(name)
    spec = env.world.npc_objects["plant"]
    stage(env)
    _box(env, front(env))
    plant = spawn(env, "plant", (1, 0))
    plant.cooldown = 10 ** 6
    for _ in range(30):
        step(env, "noop")
    assert not plant.ripe
    step(env, "noop")
    assert plant.ripe and plant.semantic_kind == "ripe_plant"
    env.player.inventory.update(food=5, drink=5, health=5)
    info = step(env, "do")
    assert info["event"] == "I interacted with plant in front of me. I ate a ripe plant. "
    inv = env.player.inventory
    assert inv["food"] == min(9, max(0, 5 + 4 * spec.inc_food_func))
    assert inv["drink"] == min(9, max(0, 5 + 2 * spec.inc_thirst_func))
    assert not plant.ripe and info["achievements"]["eat_plant"] == 1


# ------------------------------------------------------------------ worldgen and sleep


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_spawn_area_takes_the_player_neighbour(name):
    env = fresh(name)
    world = env.world
    spawn_material = world.name2name[world.terrain_neighbour["player"]]
    assert env.engine.world[env.player.pos][0] == spawn_material
    counts = {m: int((env.engine.world._mat_map == env.engine.world._mat_ids[m]).sum()) for m in TERRAIN}
    assert counts[spawn_material] > 20


def test_sleep_is_accepted_below_max_energy_and_wakes_when_full():
    env = fresh("default")
    stage(env, vitals=9)
    assert not step(env, "sleep")["outcome"].success and not env.player.sleeping
    env.player.inventory["energy"] = 8
    info = step(env, "sleep")
    assert info["outcome"].success and env.player.sleeping and info["task_complete"] == "success"
    info = step(env, "move_left")
    assert info["outcome"].kind == "asleep", "while asleep the action is replaced by sleep"
    env.player.inventory["energy"] = 9
    info = step(env, "noop")
    assert not env.player.sleeping and info["achievements"]["wake_up"] == 1


# ------------------------------------------------------------------ SEMANTICS §10, preset by preset


def _mine(name, material, **inventory):
    env = fresh(name)
    stage(env)
    put(env, (1, 0), material)
    give(env, **inventory)
    info = step(env, "do")
    return env, info


def _walk(name, material):
    env = fresh(name)
    stage(env)
    start = tuple(int(v) for v in env.player.pos)
    put(env, (1, 0), material)
    step(env, "move_right")
    return tuple(int(v) for v in env.player.pos) != start, env.player.health


def test_default_changes():
    env, info = _mine("default", "water")
    assert env.player.inventory["drink"] == 7, "water gives +2 drink (receive and drink effect)"
    assert _walk("default", "lava") == (True, 0), "lava is walkable and deadly"
    assert "kill_zombie" in env.world.achievements and "defeat_zombie" not in env.world.achievements
    assert env.world.collect["grass"].receive["sapling"].probability == 0.5


def test_terrain_changes():
    env = fresh("terrain")
    assert env.engine.world[env.player.pos][0] == "sand", "player -> sand"
    assert _mine("terrain", "tree")[0].engine.world[front(env)][0] == "path"
    assert _mine("terrain", "coal", wood_pickaxe=1)[0].engine.world[front(env)][0] == "grass"
    assert _mine("terrain", "iron", stone_pickaxe=1)[0].engine.world[front(env)][0] == "sand"


def test_survival_changes():
    env, _ = _mine("survival", "water")
    assert (env.player.inventory["drink"], env.player.inventory["health"]) == (7, 4), "water: +2 drink, -1 health"
    env, _ = _mine("survival", "lava")
    assert (env.player.inventory["drink"], env.player.inventory["health"], env.player.inventory["food"]) == (4, 4, 6)
    spec = load_world("survival").npc_objects
    assert spec["cow"].arrowable and spec["cow"].arrow_damage_func == -1 and spec["cow"].defeatable
    assert spec["zombie"].closable and spec["zombie"].closable_health_damage_func == 0


def test_task_changes():
    _, info = _mine("task", "tree")
    assert not info["outcome"].success, "tree needs an iron pickaxe"
    env, info = _mine("task", "tree", iron_pickaxe=1)
    assert info["outcome"].received == {"stone": 1}
    env, info = _mine("task", "stone")
    assert info["outcome"].received == {"diamond": 1} and env.engine.world[front(env)][0] == "grass"
    world = load_world("task")
    assert world.place["table"].uses == {"diamond": 2} and world.make["stone_pickaxe"].nearby == ("table", "furnace")
    assert world.make["iron_pickaxe"].nearby == ("table",)


def test_terrain_survival_changes():
    assert _walk("terrain_survival", "stone")[0]
    assert _walk("terrain_survival", "coal") == (True, 0), "coal is deadly"
    assert _walk("terrain_survival", "water") == (True, 6) and _walk("terrain_survival", "sand") == (True, 6)
    assert not _walk("terrain_survival", "grass")[0] and not _walk("terrain_survival", "lava")[0]
    env, _ = _mine("terrain_survival", "water")
    assert (env.player.inventory["drink"], env.player.inventory["health"], env.player.inventory["food"]) == (5, 4, 6)


def test_terrain_task_changes():
    assert _walk("terrain_task", "iron") == (True, 6) and _walk("terrain_task", "water") == (True, 4)
    assert not _walk("terrain_task", "lava")[0]
    env, info = _mine("terrain_task", "sand", iron_pickaxe=1)
    assert info["outcome"].received == {"coal": 1} and env.engine.world[front(env)][0] == "lava"
    assert "appeared" not in info["event"] and info["outcome"].spawned is None, "the string None spawns nothing"
    _, info = _mine("terrain_task", "lava")
    assert not info["outcome"].success, "lava needs a sapling"


def test_survival_task_changes():
    env, info = _mine("survival_task", "water", sapling=1)
    assert env.engine.world[front(env)][0] == "lava" and info["outcome"].received == {"drink": 1}
    env, info = _mine("survival_task", "sand")
    assert info["outcome"].received == {"sapling": 1} and env.engine.world[front(env)][0] == "coal"
    assert load_world("survival_task").place["table"].uses == {"coal": 4}


def test_terrain_survival_task_changes():
    env = fresh("terrain_survival_task")
    assert env.engine.world[env.player.pos][0] == "diamond", "player -> diamond"
    assert not _walk("terrain_survival_task", "path")[0]
    assert _walk("terrain_survival_task", "water") == (True, 0) and _walk("terrain_survival_task", "sand") == (True, 4)
    world = load_world("terrain_survival_task")
    assert world.make["wood_pickaxe"].nearby == ("table", "furnace") and world.place["furnace"].uses == {"iron": 4}


# ------------------------------------------------------------------ two worlds, text, info


def _trajectory(env: MarsEnv, actions) -> list:
    env.reset(3)
    out = []
    for action in actions:
        _, reward, done, info = env.step(action)
        out.append((info["event"], tuple(sorted(info["inventory"].items())), tuple(int(v) for v in info["player_pos"]), reward))
        if done:
            break
    return out


def test_two_worlds_in_one_process_do_not_interfere():
    actions = ["move_left", "do", "move_up", "do", "move_right", "do", "noop", "move_down", "do"] * 6
    alone_default = _trajectory(MarsEnv("default"), actions)
    alone_survival = _trajectory(MarsEnv("survival"), actions)
    a, b = MarsEnv("default"), MarsEnv("survival")
    a.reset(3)
    b.reset(3)
    mixed_a, mixed_b = [], []
    for action in actions:
        for env, out in ((a, mixed_a), (b, mixed_b)):
            if env.done:
                continue
            _, reward, _, info = env.step(action)
            out.append((info["event"], tuple(sorted(info["inventory"].items())), tuple(int(v) for v in info["player_pos"]), reward))
    assert mixed_a == alone_default[: len(mixed_a)] and mixed_b == alone_survival[: len(mixed_b)]
    stage(a)
    stage(b)
    put(a, (1, 0), "water")
    put(b, (1, 0), "water")
    calm(a)
    calm(b)
    a.step("do")
    b.step("do")
    assert a.player.health == 5 and b.player.health == 4, "survival's water hurts, default's does not"


def test_text_observation_follows_mars_format():
    env = fresh("default")
    stage(env, ground="grass", radius=5, facing=(0, 1))
    put(env, (-1, 0), "tree")
    put(env, (2, -2), "stone")
    spawn(env, "cow", (1, 1))
    env.player.inventory.update(health=9, food=9, drink=9, energy=9, wood=2, sapling=1)
    text = env.text_observation()
    assert text.splitlines() == [
        "You are on the grass.",
        "You see: (object with coordinate)",
        "grass is in front of you.",
        "<tree(-1, 0), grass(1, 0), grass(0, -1), grass(0, 1), grass(-1, -1), cow(1, -1), grass(-1, 1), grass(1, 1), stone(2, 2), cow(1, -1)>",
        "Your status: <health: 9/9, food: 9/9, drink: 9/9, energy: 9/9>",
        "Your inventory: <sapling: 1, wood: 2>",
    ]


def test_info_keys_reward_and_score():
    env = fresh("default")
    stage(env)
    put(env, (1, 0), "tree")
    _, reward, _, info = env.step("do")
    for key in ("inventory", "achievements", "sleeping", "dead", "discount", "semantic", "player_pos", "player_facing", "reward",
                "view", "task_complete", "done", "walk_in", "score", "all_reward", "event", "action", "action_result", "block_interact"):
        assert key in info
    assert reward == pytest.approx(1.0), "the first collect_wood unlocks an achievement"
    assert info["score"] == pytest.approx((101 ** (1 / 22) - 1) / 100)
    assert info["action_result"] == "I executed successfully. " and info["block_interact"] == "tree"
    assert info["semantic"][tuple(env.player.pos)] == 13
    for vital in VITALS:
        assert vital in info["inventory"]
