"""The last resort: a player dying of thirst with no source in reach bumps into ground kept off on
common sense alone. Where that ground refuses the move (lava in ``terrain_survival_task``), it is
a wall the player may face from then on; where it kills (lava in Crafter), the death was near."""

from __future__ import annotations

import random

from test_mars_support import front, give, put, stage

from walle_asp.agents.runner import LAST_RESORT_HEALTH, AgentRun, AgentSpec


def _dying_beside_lava(world: str, health: int = LAST_RESORT_HEALTH, drink: int = 0, walled: bool = True) -> tuple[AgentRun, tuple[int, int]]:
    """A WALL-E run in ``world``, the player on grass with a cell of lava three cells to its right;
    ``walled``: trees two cells off the lava in line, so that no walk ends facing it (a move
    toward it from beside it is a bump). Every collect in reach is tried already."""
    run = AgentRun(AgentSpec(kind="walle"), world, steps=200, seed=0)
    run.skills.begin_episode(0, 0)
    env = run.env
    stage(env, ground="grass", radius=6, facing=(-1, 0))
    lava = put(env, (3, 0), "lava")
    if walled:
        for offset in ((1, 0), (5, 0), (3, -2), (3, 2)):
            put(env, offset, "tree")
    give(env, health=health, drink=drink, food=5)
    run.scene.reset()
    run.scene.observe(env)
    run.tried.update({"collect(grass)", "collect(tree)"})
    return run, lava


def _trial(run: AgentRun) -> str | None:
    return run._last_resort(run.skills.state(), random.Random(0), set())


def test_lava_that_refuses_the_move_is_faced_and_its_collect_is_the_trial():
    run, lava = _dying_beside_lava("terrain_survival_task")
    assert run.scene.plan("lava") is None, "common sense keeps off lava: no walk faces it"
    trial = _trial(run)
    assert trial == "collect(lava)"
    assert front(run.env) == lava and run.scene.pos != lava and not run.env.done
    assert "lava" in run.scene.beliefs.solid and "lava" not in run.untested_ground
    assert run.scene.plan("lava") is not None, "a wall of lava may be faced from now on"
    assert run.skills.run(trial).transition.success, "lava quenches thirst in this world"


def test_lava_that_kills_ends_the_test_and_is_not_tried_again():
    run, _ = _dying_beside_lava("default")
    assert _trial(run) is None
    assert run.env.done, "Crafter's lava kills"
    assert "lava" not in run.untested_ground and "lava" in run.scene.beliefs.avoid


def test_lava_a_walk_faces_is_collected_first_with_no_bump():
    run, lava = _dying_beside_lava("default", walled=False)
    before = run.env.step_count
    assert _trial(run) == "collect(lava)", "an untried collect in reach is the safe test"
    assert run.env.step_count == before and "lava" in run.untested_ground
    result = run.skills.run("collect(lava)")
    assert not run.env.done and front(run.env) == lava, "facing lava is safe where stepping in kills"
    assert run.env.player.inventory["drink"] == 0, "Crafter's lava gives nothing"


def test_no_test_while_health_holds_or_nothing_runs_out():
    for health, drink in ((LAST_RESORT_HEALTH + 1, 0), (LAST_RESORT_HEALTH, 3)):
        run, _ = _dying_beside_lava("terrain_survival_task", health=health, drink=drink)
        before = run.env.step_count
        assert _trial(run) is None
        assert run.env.step_count == before and "lava" in run.untested_ground, (health, drink)


def test_lava_out_of_reach_is_not_walked_to():
    run, _ = _dying_beside_lava("terrain_survival_task")
    for offset in ((2, 0), (4, 0), (3, -1), (3, 1)):
        put(run.env, offset, "tree")
    run.scene.reset()
    run.scene.observe(run.env)
    before = run.env.step_count
    assert run.scene.bump_route({"lava"}, 99) is None
    assert _trial(run) is None and run.env.step_count == before
