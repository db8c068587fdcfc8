"""Ways out: an agent does not fill the one way out of a nook (a table set in the gap, stone mined
where it leaves diamond), and a walk stops short of ground it has learnt to keep off."""

from __future__ import annotations

import random

from test_mars_support import fresh, front, give, put, stage

from walle_asp.agents.runner import AgentRun, AgentSpec
from walle_asp.envs.mars.scene import Beliefs, Scene
from walle_asp.envs.mars.skills import Skills

NOOK = [(0, 0), (1, 0), (0, 1), (1, 1)]
GAP = (-1, 0)
ALCOVE = (1, -1)
WALLS = [(0, -1), (1, -2), (2, -1), (2, 0), (2, 1), (0, 2), (1, 2), (-1, 1), (-1, -1)]


def _nook(env, ground="grass", wall="tree", gap="grass", alcove="grass") -> dict[str, tuple[int, int]]:
    """A 2x2 nook walled by ``wall`` in a field of ``ground`` that runs out of view, left by one
    gap, with a dead-end alcove above its right half; the player stands in it facing the gap."""
    stage(env, ground=ground, radius=9, facing=(-1, 0))
    for cell in WALLS:
        put(env, cell, wall)
    return {"gap": put(env, GAP, gap), "alcove": put(env, ALCOVE, alcove)}


def _skills(env, keep_ways_open: bool, beliefs: Beliefs | None = None) -> Skills:
    skills = Skills(env, Scene(env.engine.area, beliefs=beliefs), run_seed=5, keep_ways_open=keep_ways_open)
    skills.scene.observe(env)
    return skills


def test_filling_the_one_way_out_of_a_nook_shuts_the_player_in():
    env = fresh("default")
    cells = _nook(env)
    scene = _skills(env, keep_ways_open=False).scene
    assert scene.shuts_in(cells["gap"])
    assert not scene.shuts_in(cells["alcove"]), "a dead end filled takes nothing else"
    assert not scene.shuts_in(put(env, (1, 0), "grass")), "the gap stays open"
    outside = (cells["gap"][0] - 1, cells["gap"][1])
    assert scene.shuts_in(outside, stand=cells["gap"])
    assert not scene.shuts_in(cells["gap"], stand=outside), "standing outside, the field is left"


def test_a_nook_next_to_ground_never_seen_is_no_trap():
    env = fresh("default")
    cells = _nook(env)
    scene = _skills(env, keep_ways_open=False).scene
    scene.seen[cells["alcove"][0], cells["alcove"][1] - 1] = False
    assert not scene.shuts_in(cells["gap"]), "what lies beyond the alcove is not known"


def test_go_to_ground_faces_a_cell_that_leaves_a_way_out():
    env = fresh("default")
    cells = _nook(env)
    plain = _skills(env, keep_ways_open=False).run("go_to(grass)")
    assert plain.steps == 0 and front(env) == cells["gap"], "without the option it stays facing the gap"
    skills = _skills(env, keep_ways_open=True)
    result = skills.run("go_to(grass)")
    assert result.transition.success and 0 < result.steps <= 3, result.transition.feedback
    assert "facing(grass)" in result.transition.after
    assert front(env) != cells["gap"] and not skills.scene.shuts_in(front(env))


def test_mining_stone_that_leaves_diamond_starts_on_the_stone_that_is_no_way_out():
    env = fresh("terrain_task")
    assert env.world.collect["stone"].leaves.material == "diamond"
    cells = _nook(env, ground="path", gap="stone", alcove="stone")
    beliefs = Beliefs(walkable={"grass", "sand", "path", "stone"})
    result = _skills(env, keep_ways_open=True, beliefs=beliefs).run("collect(stone)")
    assert result.transition.success
    assert env.engine.world[cells["alcove"]][0] == "diamond" and env.engine.world[cells["gap"]][0] == "stone"


def _agent_in_nook(world: str = "default") -> AgentRun:
    run = AgentRun(AgentSpec(kind="walle"), world, steps=200, seed=0)
    run.skills.begin_episode(0, 0)
    return run


def test_before_a_place_the_agent_turns_from_the_one_way_out():
    run = _agent_in_nook()
    cells = _nook(run.env)
    run.scene.reset()
    run.scene.observe(run.env)
    run._keep_a_way_out()
    assert front(run.env) != cells["gap"] and run.env.engine.world[front(run.env)][0] == "grass"
    assert not run.scene.shuts_in(front(run.env))


def test_a_random_walk_stops_before_ground_kept_off():
    run = _agent_in_nook()
    env = run.env
    stage(env, ground="grass", radius=5, facing=(-1, 0))
    for dx in range(-5, 6):
        for dy in range(-5, 6):
            put(env, (dx, dy), "tree")
    put(env, (0, 0), "grass")
    put(env, (-1, 0), "grass")
    for offset in [(1, 0), (0, -1), (0, 1), (-2, 0)]:
        put(env, offset, "lava")
    run.scene.reset()
    run.scene.observe(env)
    start = tuple(int(v) for v in env.player.pos)
    assert not run.scene.frontier() and run._open_ways() == ["left"]
    run._explore(random.Random(0))
    assert not env.done, "the second step of the walk would have entered lava"
    assert tuple(int(v) for v in env.player.pos) == (start[0] - 1, start[1])


def test_hemmed_in_by_ground_kept_off_a_walk_still_takes_its_steps():
    run = _agent_in_nook()
    env = run.env
    stage(env, ground="sand", radius=5, facing=(-1, 0))
    put(env, (0, 0), "grass")
    run.scene.beliefs.avoid.add("sand")
    run.scene.beliefs.walkable.discard("sand")
    run.scene.reset()
    run.scene.observe(env)
    assert run._open_ways() == [] and not run.scene.frontier()
    before = env.step_count
    run._explore(random.Random(0))
    assert env.step_count > before, "an exploring walk that takes no step loops the agent forever"
    assert env.engine.world[run.scene.pos][0] == "sand"


def _pocket(run: AgentRun, beyond: str | None = None) -> None:
    """The player on one cell of path walled in by stone as far as it sees (a shelter's nook in the
    morning: no cell in reach borders ground never seen); with ``beyond``, a column of it two
    cells to the right, seen and not reached."""
    env = run.env
    stage(env, ground="stone", radius=6, facing=(-1, 0))
    put(env, (0, 0), "path")
    if beyond is not None:
        for dy in range(-6, 7):
            put(env, (2, dy), beyond)
    run.scene.reset()
    run.scene.observe(env)


def test_the_way_out_of_a_pocket_digs_the_fewest_cells_to_open_ground():
    run = _agent_in_nook()
    _pocket(run, beyond="grass")
    assert not run.scene.frontier()
    moves, cell = run.scene.dig_route({"stone"})
    here = run.scene.pos
    assert moves == ("right",) and cell == (here[0] + 1, here[1]), "one stone to the right opens on grass"
    assert run.scene.dig_route({"diamond"}) is None, "no way out through what cannot be dug"


def test_shut_in_the_agent_strikes_a_stone_a_collect_of_the_run_worked_on():
    run = _agent_in_nook()
    _pocket(run)
    give(run.env, wood_pickaxe=1)
    run.succeeded.add("collect(stone)")
    run._explore(random.Random(0))
    assert run.env.player.inventory["stone"] == 1, "the wall was struck"
    assert run.env.engine.world[front(run.env)][0] == "path"
    assert not run.undiggable


def test_shut_in_the_agent_does_not_strike_what_no_collect_of_the_run_worked_on():
    run = _agent_in_nook()
    _pocket(run)
    give(run.env, wood_pickaxe=1)
    for _ in range(3):
        run._explore(random.Random(0))
    assert run.env.player.inventory["stone"] == 0
    assert run.env.engine.world[run.scene.pos][0] == "path" and not run.scene.frontier()


def test_a_strike_that_leaves_the_wall_standing_is_not_tried_again_this_episode():
    run = _agent_in_nook()
    _pocket(run)
    run.succeeded.add("collect(stone)")  # with a pickaxe, once; none is held now
    run._explore(random.Random(0))
    assert run.undiggable == {"stone"}
    before = run.env.step_count
    run._explore(random.Random(0))
    assert run.env.step_count > before and run.env.player.inventory["stone"] == 0
