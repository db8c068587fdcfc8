"""Symbolic state, map memory and skills: what the records say, and when they say it."""

from __future__ import annotations

import pytest
from test_mars_support import fresh, front, give, put, spawn, stage

from walle_asp.envs.mars.scene import Beliefs, Scene
from walle_asp.envs.mars.skills import Skills
from walle_asp.envs.mars.state import facts
from walle_asp.errors import EnvError


def _skills(name="default", **stage_args):
    env = fresh(name)
    stage(env, **stage_args)
    skills = Skills(env, run_seed=5)
    skills.episode = 2
    skills.scene.reset()
    skills.scene.observe(env)
    return env, skills


def test_state_facts_follow_the_vocabulary():
    env, skills = _skills(vitals=9)
    put(env, (-1, -1), "table")
    put(env, (2, 0), "stone")
    spawn(env, "cow", (1, 0))
    give(env, wood=2)
    skills.scene.observe(env)
    state = facts(env, skills.scene)
    assert {"has(wood,2)", "has(health,9)", "has(energy,9)", "facing(cow)", "on(grass)", "near(table)", "near(grass)", "sees(cow)"} <= set(state)
    assert "near(stone)" not in state, "near is the 3x3 square only"
    assert not any(f.startswith("has(sapling") for f in state), "absent items are not listed"
    assert {"known(cow)", "known(stone)", "known(table)", "reachable(stone)", "reachable(table)", "reachable(cow)"} <= set(state)
    assert state == sorted(state)
    env.player.sleeping = True
    env.engine.world.daylight = 0.1
    assert {"sleeping", "night"} <= set(facts(env))


def test_facing_the_boundary():
    env, _ = _skills()
    env.engine.world.move(env.player, (63, 20))
    env.player.facing = (1, 0)
    assert "facing(boundary)" in facts(env)


def test_go_to_walks_up_to_a_walkable_target_without_entering_it():
    env, skills = _skills(ground="sand", radius=5)
    target = put(env, (0, -3), "grass")
    skills.scene.observe(env)
    assert "reachable(grass)" in skills.state()
    result = skills.run("go_to(grass)")
    t = result.transition
    assert t.success and t.action == "go_to(grass)" and result.steps == 2
    assert "facing(grass)" in t.after and tuple(int(v) for v in env.player.pos) == (target[0], target[1] + 1)


def test_go_to_fails_at_once_when_unknown_or_unreachable():
    env, skills = _skills(ground="grass", radius=5)
    result = skills.run("go_to(diamond)")
    assert not result.transition.success and result.steps == 0 and not result.transition.stochastic
    assert result.transition.feedback == "go_to(diamond): nothing of that kind is known"
    for offset in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        put(env, offset, "water")
    put(env, (3, 0), "stone")
    skills.scene.observe(env)
    assert "reachable(stone)" not in skills.state()
    result = skills.run("go_to(stone)")
    assert not result.transition.success and result.transition.feedback == "go_to(stone): not reachable over the map seen so far"


def test_a_refused_move_marks_the_cell_and_the_plan_goes_around():
    env, skills = _skills(name="terrain_survival", ground="path", radius=5)
    put(env, (0, -1), "grass")  # believed walkable, not walkable in this world
    put(env, (0, -3), "tree")
    skills.scene.observe(env)
    result = skills.run("collect(tree)")
    assert result.transition.success and result.transition.action == "collect(tree)"
    assert skills.scene.blocked[32, 31], "the grass that refused the move is marked"


def test_collect_records_the_state_before_the_final_primitive():
    env, skills = _skills(radius=5)
    put(env, (2, 0), "tree")
    skills.scene.observe(env)
    result = skills.run("collect(tree)")
    t = result.transition
    assert t.id == "default-s5-e2-t0" and t.env == "mars" and t.world == "default" and t.episode == 2
    assert t.success and "facing(tree)" in t.before and "has(wood,1)" in t.after and "has(wood,1)" not in t.before
    assert t.steps == result.steps == 2 and t.step == 0 and not t.stochastic
    assert t.feedback.startswith("I successfully mined tree block in front of me.")
    assert t.observation.splitlines()[2] == "tree is in front of you."
    assert skills.run("noop").transition.id == "default-s5-e2-t1"


def test_failed_navigation_becomes_a_go_to_record():
    _, skills = _skills()
    t = skills.run("collect(diamond)").transition
    assert t.action == "go_to(diamond)" and not t.success and not t.stochastic


def test_place_and_make_act_without_navigation():
    env, skills = _skills()
    put(env, (1, 0), "grass")
    give(env, wood=3)
    t = skills.run("place(table)").transition
    assert t.success and t.steps == 1 and "facing(table)" in t.after and "has(wood,1)" in t.after
    t = skills.run("make(wood_pickaxe)").transition
    assert t.success and "near(table)" in t.before and "has(wood_pickaxe,1)" in t.after
    t = skills.run("make(iron_pickaxe)").transition
    assert not t.success and t.feedback == "I failed to make iron_pickaxe. "


def test_sleep_runs_until_woken_and_counts_its_steps():
    env, skills = _skills(vitals=9)
    t = skills.run("sleep").transition
    assert not t.success and t.steps == 1
    env.player.inventory["energy"] = 8
    result = skills.run("sleep", max_steps=40)
    assert result.transition.success and result.steps > 5 and not env.player.sleeping
    assert "has(energy,9)" in result.transition.after


def test_eating_a_plant_needs_it_ripe_and_a_creature_is_chance_until_it_is_dead():
    env, skills = _skills()
    plant = spawn(env, "plant", (1, 0))
    skills.scene.observe(env)
    t = skills.run("eat(plant)").transition
    assert not t.success and "facing(plant)" in t.before and not t.stochastic
    plant.grown = 40
    skills.scene.observe(env)
    t = skills.run("eat(plant)").transition
    assert t.success and "facing(ripe_plant)" in t.before
    cow = spawn(env, "cow", (0, 1))
    cow.health = 1
    skills.scene.observe(env)
    t = skills.run("eat(cow)").transition
    assert t.success and not t.stochastic and "facing(cow)" in t.before, "it died: eating it is the world's rule"
    cow = spawn(env, "cow", (0, 1))
    cow.health = 9
    skills.scene.observe(env)
    t = skills.run("eat(cow)", max_steps=1).transition
    assert not t.success and t.stochastic, "the blows did not kill it: that was chance"


def test_killing_a_defeatable_creature_is_not_eating_it():
    env, skills = _skills()
    zombie = spawn(env, "zombie", (1, 0))
    zombie.health = 1
    skills.scene.observe(env)
    t = skills.run("eat(zombie)").transition
    assert not t.success and t.feedback.endswith("zombie died. ")
    assert not t.stochastic, "dead and not eaten: a certain failure a rule can predict"


def test_bad_actions_are_refused_with_the_expected_form():
    _, skills = _skills()
    with pytest.raises(EnvError, match=r"place\(X\) with X one of stone, table, furnace, plant"):
        skills.run("place(gold)")
    with pytest.raises(EnvError, match="unknown action 'fly'"):
        skills.run("fly")


def test_beliefs_are_the_callers():
    env = fresh("default")
    stage(env, ground="grass", radius=5)
    put(env, (1, 0), "water")
    put(env, (2, 0), "tree")
    scene = Scene(beliefs=Beliefs(walkable={"grass", "water"}, avoid=set()))
    scene.observe(env)
    plan = scene.plan("tree")
    assert plan is not None and plan.moves == ("right",) and plan.positions == ((33, 32),), "into the water, facing the tree"
    common = Scene()
    common.observe(env)
    assert len(common.plan("tree").moves) == 4, "around the water: up, right, right, then turn down"
    assert common.plan("lava") is None


def test_the_compiled_search_counts_the_moves_of_a_plain_breadth_first_search():
    from collections import deque

    import numpy as np

    from walle_asp.envs.mars.scene import _breadth_first

    def plain(enter, start):
        dist = np.full(enter.shape, -1, np.int32)
        dist[start] = 0
        queue = deque([start])
        while queue:
            x, y = queue.popleft()
            for nx, ny in ((x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)):
                if 0 <= nx < enter.shape[0] and 0 <= ny < enter.shape[1] and enter[nx, ny] and dist[nx, ny] < 0:
                    dist[nx, ny] = dist[x, y] + 1
                    queue.append((nx, ny))
        return dist

    rng = np.random.default_rng(12)
    for _ in range(30):
        enter = rng.random((int(rng.integers(1, 20)), int(rng.integers(1, 20)))) < rng.uniform(0.2, 0.95)
        start = (int(rng.integers(enter.shape[0])), int(rng.integers(enter.shape[1])))
        assert (_breadth_first(enter, *start) == plain(enter, start)).all()
    walled = np.ones((3, 3), bool)
    walled[1, :] = False
    assert _breadth_first(walled, 1, 1).tolist() == [[2, 1, 2], [-1, 0, -1], [2, 1, 2]], "the start counts, whatever it is"


def test_the_scene_searches_again_when_its_memory_or_the_beliefs_change():
    env = fresh("default")
    stage(env, ground="grass", radius=5)
    put(env, (1, 0), "water")
    put(env, (2, 0), "tree")
    scene = Scene()
    scene.observe(env)
    around = scene.plan("tree")
    assert len(around.moves) == 4 and scene.plan("tree") is around, "the same scene: the search is kept"
    scene.beliefs.walkable.add("water")
    assert scene.plan("tree").moves == ("right",), "beliefs changed: searched again"
    with pytest.raises(ValueError):
        scene.distances()[0, 0] = 5  # kept results are read-only
    scene.note_move("right", scene.pos, moved=False, material="water", occupied=False)
    assert len(scene.plan("tree").moves) == 4, "the water refused a move: searched again"
    put(env, (1, 0), "grass")
    scene.observe(env)
    assert scene.plan("tree").moves == ("right",), "the water is gone"
    assert "tree" in scene.reachable() and scene.reachable() is not scene.reachable()


def _water_below(cautious: bool):
    """terrain_survival_task: water can be walked into, and kills. It lies just below the player."""
    env = fresh("terrain_survival_task")
    stage(env, ground="grass", radius=4, vitals=9)
    put(env, (0, 1), "water")
    skills = Skills(env, Scene(env.engine.area, beliefs=Beliefs(cautious=cautious), learn_materials=True), run_seed=5)
    skills.scene.observe(env)
    return env, skills


def test_a_cautious_go_to_faces_ground_never_seen_to_refuse_a_move_by_walking_up_to_it_not_into_it():
    env, skills = _water_below(cautious=False)
    assert skills.scene.plan("water").moves == ("down",), "common sense: water refuses the move, which turns the player"
    t = skills.run("go_to(water)").transition
    assert env.engine.world[tuple(int(v) for v in env.player.pos)][0] == "water" and not any(f.startswith("has(health") for f in t.after)

    env, skills = _water_below(cautious=True)
    plan = skills.scene.plan("water")
    assert len(plan.moves) == 2 and plan.moves[-1] == "down", "a step away and back, arriving facing the water"
    t = skills.run("go_to(water)").transition
    assert t.success and "facing(water)" in t.after and "has(health,9)" in t.after

    put(env, (1, 0), "tree")
    skills.primitive("move_right")  # refused by the tree: trees are now known to refuse moves
    assert "tree" in skills.scene.beliefs.solid
    put(env, (1, 0), "grass")
    put(env, (0, -1), "tree")
    skills.scene.observe(env)
    assert skills.scene.plan("tree").moves == ("up",), "ground known to refuse a move is faced by bumping into it"


def _corridor_to_a_table(env, skills) -> None:
    """Stone all round but for a corridor two cells long to the right, a table at its end."""
    for offset in ((-1, 0), (0, -1), (0, 1), (1, -1), (1, 1), (2, -1), (2, 1)):
        put(env, offset, "stone")
    put(env, (3, 0), "table")
    skills.scene.observe(env)


def test_go_to_fights_aside_a_creature_that_alone_blocks_the_way():
    env, skills = _skills(ground="sand", radius=5, vitals=9)
    _corridor_to_a_table(env, skills)
    assert skills.state().count("reachable(table)") == 1
    zombie = spawn(env, "zombie", (1, 0))  # steps in once the way was planned: it will not move off
    t = skills.run("go_to(table)").transition
    assert t.success, t.feedback
    assert zombie not in env.engine.world.objects
    assert "facing(table)" in t.after


def test_go_to_waits_out_a_creature_it_may_not_fight_that_alone_blocks_the_way():
    from walle_asp.envs.mars.skills import CREATURE_WAITS, MAX_WAITS

    env, skills = _skills("survival", ground="sand", radius=5, vitals=9)  # eating a skeleton there costs health
    _corridor_to_a_table(env, skills)
    skeleton = spawn(env, "skeleton", (1, 0))
    assert skills._blocker("table") is None
    updates = []

    def linger():  # stands in the corridor, then wanders off past the first waits
        updates.append(env.step_count)
        if len(updates) == MAX_WAITS + 4:
            env.engine.world.remove(skeleton)

    skeleton.update = linger
    t = skills.run("go_to(table)").transition
    assert t.success, t.feedback
    assert "facing(table)" in t.after
    assert MAX_WAITS + 4 <= len(updates) < CREATURE_WAITS + 4


def test_go_to_gives_up_on_a_creature_that_never_moves_off():
    from walle_asp.envs.mars.skills import CREATURE_WAITS

    env, skills = _skills("survival", ground="sand", radius=5, vitals=9)
    _corridor_to_a_table(env, skills)
    skeleton = spawn(env, "skeleton", (1, 0))
    skeleton.update = lambda: None
    result = skills.run("go_to(table)")
    assert not result.transition.success
    assert result.transition.feedback == f"go_to(table): no path left after {result.steps} moves"
    assert CREATURE_WAITS <= result.steps <= CREATURE_WAITS + 1 and result.transition.stochastic  # one bump first


def test_shelter_and_navigation_leave_be_a_creature_whose_killing_hurts_and_that_does_not():
    env, skills = _skills("survival", vitals=9)  # skeletons there neither shoot nor bite; eating one costs health
    spawn(env, "skeleton", (1, 0))
    assert skills._adjacent_creature() is None
    zombie = spawn(env, "zombie", (0, 1))
    assert skills._adjacent_creature() == "down"
    env.engine.world.remove(zombie)
    env, skills = _skills("default", vitals=9)
    spawn(env, "cow", (-1, 0))
    assert skills._adjacent_creature() == "left", "a cow that feeds is fought aside"


def _stone_block(env) -> None:
    """Four columns of stone, five high, from two cells right of the player."""
    for x in range(2, 6):
        for y in range(-2, 3):
            put(env, (x, y), "stone")


def _nightfall(env) -> None:
    env.engine.step_count = 170  # crafter's first night: daylight below NIGHT_BELOW from step 161
    env.engine._update_time()


def _watch_night(env, skills) -> tuple[list[bool], list[str]]:
    """Two lists that fill as the skills run: for each primitive after which the player sleeps at
    night, whether it is sealed in; and every primitive's name."""
    sealed_asleep: list[bool] = []
    done: list[str] = []
    primitive = skills.primitive

    def watch(name):
        info = primitive(name)
        done.append(name)
        if skills._is_night() and env.player.sleeping:
            sealed_asleep.append(skills._sealed())
        return info

    skills.primitive = watch
    return sealed_asleep, done


def test_shelter_digs_a_pocket_into_stone_closes_it_and_sleeps_sealed():
    env, skills = _skills(ground="sand", radius=6, vitals=9)
    _stone_block(env)
    give(env, wood_pickaxe=1, energy=5)
    _nightfall(env)
    skills.scene.observe(env)
    start = tuple(int(v) for v in env.player.pos)
    sealed_at_night, _ = _watch_night(env, skills)
    t = skills.run("shelter").transition
    assert t.success, t.feedback
    assert sealed_at_night and all(sealed_at_night), "slept, and only inside a closed pocket"
    assert "wake_up" in env.engine.unlocked
    world = env.engine.world
    dug = [(start[0] + dx, start[1]) for dx in (2, 3)]
    assert [world[c][0] for c in dug] == ["path", "path"], "two stones mined into the block"
    assert not skills._sealed(), "in the morning the way out is open again"


def test_where_mining_stone_gives_no_stone_the_dug_pocket_is_shut_with_a_table():
    # Mars's task world: stone gives a diamond, a table costs two: the pocket's two stones pay for its door
    env, skills = _skills("task", ground="sand", radius=6, vitals=9)
    _stone_block(env)
    give(env, energy=5)
    _nightfall(env)
    skills.scene.observe(env)
    slept_sealed, done = _watch_night(env, skills)
    t = skills.run("shelter").transition
    assert t.success, t.feedback
    assert slept_sealed and all(slept_sealed), "the table shut the pocket, and the player slept in it"
    assert "place_table" in done[:12] and "noop" not in done[: done.index("place_table")], "shut as soon as dug, not once something came"


def test_a_nook_left_open_is_left_when_drink_runs_out_in_it():
    env, skills = _skills(ground="sand", radius=6, vitals=9)
    give(env, drink=2, energy=9)
    _nightfall(env)
    skills.scene.observe(env)
    assert not skills._sealed() and skills._burrow_site() is None, "open sand: nothing to dig or build"
    t = skills.run("shelter").transition
    assert t.success and t.feedback == "shelter: left the open nook for drink", t.feedback
    assert env.player.inventory["drink"] == 1 and skills._is_night(), "left at night, at one drink"
    t = skills.run("shelter", max_steps=60).transition
    assert "left" not in t.feedback, "already that low when it began: the nook is kept"


def test_with_no_stone_to_place_a_pocket_is_shut_with_a_table_only_when_the_player_can_mine_its_way_out():
    env, skills = _skills(ground="path", radius=4, vitals=9, facing=(1, 0))
    for offset in ((-1, 0), (0, -1), (0, 1)):
        put(env, offset, "stone")  # a dead end, open to the right only
    give(env, wood=5)
    skills.scene.observe(env)
    assert skills._door("right") is None, "no pickaxe: a table would shut the player in for good"
    give(env, wood=5, wood_pickaxe=1)
    assert skills._door("right") == "place_table"
    assert skills._door("up") is None, "stone is not placed on stone"
    skills._wall_up()
    assert env.engine.world[front(env)][0] == "table"
    assert skills._sealed()


def test_sealed_in_and_starving_the_player_goes_back_to_sleep_each_time_hunger_wakes_it():
    env, skills = _skills(ground="sand", radius=4, vitals=9)
    for offset in ((-1, 0), (0, -1), (0, 1), (1, -1), (1, 1), (2, 0)):
        put(env, offset, "stone")
    give(env, energy=3, drink=0, health=9)
    _nightfall(env)
    skills.scene.observe(env)
    assert skills._sealed()
    sleeps, losses = [], []
    primitive = skills.primitive

    def watch(name):
        health = env.player.health
        info = primitive(name)
        if name == "sleep":
            sleeps.append(env.engine.step_count)
        if env.player.health < health:
            losses.append(env.engine.step_count)
        return info

    skills.primitive = watch
    t = skills.run("shelter", max_steps=150).transition
    assert len(losses) >= 2, "thirst costs health through the night"
    assert len(sleeps) >= 2 and any(s > losses[0] for s in sleeps), "woken by a loss of health, it sleeps again"
    assert t.success, t.feedback


def test_sealed_means_no_open_way_out():
    env, skills = _skills(ground="sand", radius=4, vitals=9)
    for offset in ((-1, 0), (0, -1), (0, 1), (1, -1), (1, 1), (2, 0)):
        put(env, offset, "stone")
    skills.scene.observe(env)
    assert skills._sealed(), "a pocket of two cells, walled all round"
    spawn(env, "zombie", (1, 0))
    assert not skills._sealed(), "not with a creature inside"
    env.engine.world.remove(env.engine.world[(int(env.player.pos[0]) + 1, int(env.player.pos[1]))][1])
    put(env, (2, 0), "sand")
    assert not skills._sealed(), "a way leads out"


def test_shelter_does_not_dig_where_creatures_walk_on_stone():
    env, skills = _skills(name="terrain_survival", radius=6, vitals=9)
    _stone_block(env)
    skills.scene.observe(env)
    assert "stone" in env.world.walkable
    assert skills._burrow_site() is None


def test_sleep_is_recorded_from_where_it_sleeps_after_taking_cover():
    env, skills = _skills(ground="sand", radius=6, vitals=9)
    _stone_block(env)
    give(env, wood_pickaxe=1, energy=3)
    skills.scene.observe(env)
    t = skills.run("sleep").transition
    assert t.success and t.steps > 5
    assert "has(stone,1)" in t.before, "the pocket's two stones, less the one that closed it, are held before sleeping"


def test_shelter_builds_a_pocket_of_placed_stones_where_none_can_be_dug():
    env, skills = _skills(ground="sand", radius=6, vitals=9)
    give(env, wood_pickaxe=1, stone=6, energy=5)
    _nightfall(env)
    skills.scene.observe(env)
    assert skills._burrow_site() is None, "open sand all round: nothing to dig into"
    t = skills.run("shelter").transition
    assert t.success, t.feedback
    assert env.player.inventory["stone"] < 6, "stones were placed"
    assert "wake_up" in env.engine.unlocked, "it slept, which it does only sealed in"


def test_no_pocket_is_built_that_the_player_could_not_mine_its_way_out_of():
    env, skills = _skills(ground="sand", radius=6, vitals=9)
    give(env, stone=6)
    skills.scene.observe(env)
    assert not skills._build_pocket(), "without a pickaxe the stones would be a prison"
    assert env.player.inventory["stone"] == 6
    give(env, wood_pickaxe=1, stone=5)
    assert not skills._build_pocket(), "six open cells around two need six stones"
    give(env, stone=6)
    assert skills._build_pocket() and skills._sealed()


def test_each_cover_taken_is_logged_sealed_or_with_what_kept_it_open():
    def covers(name="default", skill="sleep", **items):
        env, skills = _skills(name=name, ground=None if name != "default" else "sand", radius=6, vitals=9)
        give(env, energy=5, **items)
        if skill == "shelter":
            _nightfall(env)
        skills.scene.observe(env)
        skills.run(skill, max_steps=80)
        return skills.covers

    assert covers(skill="shelter") == [("shelter", "no stones")]
    assert covers(stone=6) == [("sleep", "no way to mine out")]
    assert covers(stone=6, wood_pickaxe=1) == [("sleep", "sealed")]
    assert covers("terrain_survival", stone=6, wood_pickaxe=1) == [("sleep", "stone walked on")]


def test_a_pocket_uses_what_already_walls_it():
    env, skills = _skills(ground="sand", radius=6, vitals=9)
    for offset in ((-1, -1), (0, -1), (1, -1), (-1, 0)):
        put(env, offset, "tree")
    give(env, wood_pickaxe=1, stone=3)
    skills.scene.observe(env)
    assert skills._build_pocket() and skills._sealed()
    assert env.player.inventory["stone"] == 0, "trees on four sides leave three cells to wall"


def test_a_shelter_goes_for_a_skeleton_that_shoots_along_its_row():
    env, skills = _skills(ground="path", radius=6, vitals=9)
    skeleton = spawn(env, "skeleton", (4, 0))
    skills.scene.observe(env)
    assert skills._engage_shooter()
    assert skeleton.health <= 0 or skeleton not in env.engine.world.objects


def test_a_walk_to_fight_a_creature_goes_on_when_hurt_with_it_close_and_stops_when_it_is_far():
    env, skills = _skills(ground="sand", radius=6, vitals=9, facing=(0, 1))
    skills.stop_when_hurt = True
    zombie = spawn(env, "zombie", (0, -2))
    zombie.health = 1

    def strike():  # it stands its ground and hits as the player comes
        env.player.health -= 2

    zombie.update = strike
    skills.scene.observe(env)
    t = skills.run("attack(zombie)").transition
    assert t.success, t.feedback
    assert zombie.health <= 0

    env, skills = _skills(ground="sand", radius=6, vitals=9, facing=(0, 1))
    skills.stop_when_hurt = True
    cow = spawn(env, "cow", (-4, 0))
    cow.update = strike  # hurt by something while the cow is far off
    skills.scene.observe(env)
    t = skills.run("attack(cow)").transition
    assert not t.success
    assert "under attack" in t.feedback


def _grass_far_and_by_the_furnace():
    """Sand around; a furnace above the player; the nearest grass (two moves to face) away from
    it; another grass (three moves) faced from a cell beside it."""
    env, skills = _skills(ground="sand", radius=6)
    furnace = put(env, (0, -1), "furnace")
    near_grass, by_furnace = put(env, (-3, 0), "grass"), put(env, (1, -3), "grass")
    skills.scene.reset()
    skills.scene.observe(env)
    return env, skills, furnace, near_grass, by_furnace


def test_a_go_to_beside_a_station_ends_where_the_station_is_near():
    env, skills, _furnace, near_grass, by_furnace = _grass_far_and_by_the_furnace()
    result = skills.run("go_to(grass)", beside=("furnace",))
    assert result.transition.success and front(env) == by_furnace, (result.transition.feedback, front(env))
    assert "near(furnace)" in result.transition.after


def test_a_go_to_without_beside_takes_the_nearest():
    env, skills, _furnace, near_grass, _by = _grass_far_and_by_the_furnace()
    result = skills.run("go_to(grass)")
    assert result.transition.success and front(env) == near_grass
    assert "near(furnace)" not in result.transition.after


def test_a_go_to_beside_a_station_never_seen_takes_the_nearest():
    env, skills, _furnace, near_grass, _by = _grass_far_and_by_the_furnace()
    result = skills.run("go_to(grass)", beside=("table",))
    assert result.transition.success and front(env) == near_grass, "no table known: any grass will do"
