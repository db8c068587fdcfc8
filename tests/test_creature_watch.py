"""What creatures are seen to do: crafter's zombie hunts the player, ``survival_task``'s wanders
and bites whoever stands next to it; a skeleton that shoots is no wanderer. An agent walks away
from a wanderer that bites rather than fighting it, and the planner does not defend against one."""

from __future__ import annotations

from test_mars_support import fresh, spawn, stage, step

from walle_asp.agents.planner import Planner
from walle_asp.agents.runner import AgentRun, AgentSpec
from walle_asp.envs.mars.watch import STILL_SIGHTINGS, WANDER_MOVES, CreatureWatch


def _watched(world: str, kind: str, steps: int = 120, distance: int = 3, keep_health: bool = True) -> CreatureWatch:
    """``kind`` kept ``distance`` cells east of the player (put back when it strays or comes
    next to it), watched for ``steps`` noops."""
    env = fresh(world)
    stage(env, radius=8)
    watch = CreatureWatch()
    creature = spawn(env, kind, (distance, 0))
    for _ in range(steps):
        seen = watch.before(env)
        step(env, "noop")
        watch.after(env, seen)
        if keep_health:
            env.player.inventory["health"] = 5
        px, py = int(env.player.pos[0]), int(env.player.pos[1])
        far = abs(int(creature.pos[0]) - px) + abs(int(creature.pos[1]) - py)
        if creature not in env.engine.world.objects or far <= 1 or far > 6:
            for obj in list(env.engine.world.objects):
                if obj is not env.player:
                    env.engine.world.remove(obj)
            creature = spawn(env, kind, (distance, 0))
    return watch


def test_crafters_zombie_comes_at_the_player_and_survival_tasks_wanders():
    hunter = _watched("default", "zombie")
    assert hunter.moves["zombie"] >= WANDER_MOVES and not hunter.wanders("zombie")
    assert hunter.approaches["zombie"] > 0.6 * hunter.moves["zombie"]
    wanderer = _watched("survival_task", "zombie")
    assert wanderer.moves["zombie"] >= WANDER_MOVES and wanderer.wanders("zombie")


def test_a_creature_that_never_moves_is_a_wanderer_once_seen_often():
    watch = _watched("terrain_survival_task", "zombie", steps=STILL_SIGHTINGS + 5)
    assert watch.moves["zombie"] == 0 and watch.sightings["zombie"] >= STILL_SIGHTINGS
    assert watch.wanders("zombie")


def test_a_skeleton_seen_shooting_is_no_wanderer():
    watch = _watched("default", "skeleton", distance=4)
    assert "skeleton" in watch.shooters
    assert not watch.wanders("skeleton")


def _touched_by_a_zombie(world: str) -> tuple[int, CreatureWatch]:
    """The player's health after one noop beside a zombie boxed in by trees, and the watch."""
    env = fresh(world)
    stage(env)
    px, py = int(env.player.pos[0]), int(env.player.pos[1])
    for spot in ((px + 2, py), (px + 1, py - 1), (px + 1, py + 1)):
        env.engine.world[spot] = "tree"
    spawn(env, "zombie", (1, 0)).cooldown = 0
    watch = CreatureWatch()
    seen = watch.before(env)
    step(env, "noop")
    watch.after(env, seen)
    return env.player.health, watch


def test_a_bite_with_one_kind_next_to_the_player_is_counted_against_it():
    health, watch = _touched_by_a_zombie("survival_task")
    assert health == 3 and watch.contact_hurts["zombie"] == 1
    assert not watch.hurts_at_contact("zombie"), "one bite is not enough"
    health, watch = _touched_by_a_zombie("terrain_survival")  # its zombie heals whom it touches
    assert health == 7 and not watch.contact_hurts


def _run_next_to_a_zombie(world: str) -> AgentRun:
    run = AgentRun(AgentSpec(kind="walle"), world, steps=50, seed=0)
    run.skills.begin_episode(0)
    stage(run.env, radius=6)
    run.scene.observe(run.env)
    spawn(run.env, "zombie", (1, 0))
    return run


def test_the_agent_steps_out_of_reach_of_a_wanderer_that_bites():
    run = _run_next_to_a_zombie("survival_task")
    assert run._step_away("collect(tree)") is None, "nothing known of zombies yet"
    run.watch.moves["zombie"], run.watch.approaches["zombie"] = 40, 12
    run.watch.contact_hurts["zombie"] = 2
    away = run._step_away("collect(tree)")
    assert away in ("left", "up", "down"), "a step out of its reach, not into it"
    assert run._step_away("attack(zombie)") is None, "an attack on it is not walked away from"
    run.watch.approaches["zombie"] = 36
    assert run._step_away("collect(tree)") is None, "a zombie that comes at the player is fought"


def test_the_oracle_watches_too_and_the_common_sense_agent_does_not():
    assert AgentRun(AgentSpec(kind="oracle"), "default", steps=50, seed=0).watch is not None
    prior = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)
    assert prior.watch is None and prior.skills.watch is None and prior._step_away("noop") is None


def test_the_planner_does_not_defend_against_a_wanderer():
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    planner = run._proposer()
    assert isinstance(planner, Planner)
    facts = ["has(health,6)", "has(food,7)", "has(drink,7)", "has(energy,7)", "sees(zombie)", "reachable(zombie)", "facing(grass)", "near(grass)"]
    step_ = planner.propose(facts, set())
    assert (step_.action, step_.goal) == ("attack(zombie)", "survive: defend")
    planner.wanderers = frozenset({"zombie"})
    assert planner.propose(facts, set()).goal != "survive: defend"


def test_only_a_wanderer_that_bites_is_left_undefended():
    run = AgentRun(AgentSpec(kind="walle"), "terrain_survival_task", steps=50, seed=0)
    run.watch.sightings["zombie"] = STILL_SIGHTINGS
    assert run.watch.wanders("zombie") and run._biting_wanderers() == frozenset(), \
        "a zombie that never moves nor hurts is still fought in view (the kill is an achievement)"
    run.watch.contact_hurts["zombie"] = 2
    assert run._biting_wanderers() == {"zombie"}
