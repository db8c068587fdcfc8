"""WALL-E keeps a creature kind that cost health, with nothing else near that hurts, as one that
bites, and fights it while it is in view: in ``survival_task`` cows bite, and a player that fought
back only right after a bite walked on among them and died of it."""

from __future__ import annotations

from types import SimpleNamespace

from walle_asp.agents.planner import Planner
from walle_asp.agents.runner import AgentRun, AgentSpec


def _at(run: AgentRun, creatures: dict[str, tuple[int, int]], **inventory: int) -> None:
    player = SimpleNamespace(pos=(10, 10), inventory={"food": 5, "drink": 5, "energy": 5, "health": 6, **inventory})
    objects = [player] + [SimpleNamespace(pos=pos, semantic_kind=kind.rstrip("0123456789")) for kind, pos in creatures.items()]
    run.env = run.skills.env = SimpleNamespace(player=player, engine=SimpleNamespace(world=SimpleNamespace(objects=objects)))
    run.scene.pos = player.pos


def test_a_cow_next_to_the_player_when_health_fell_is_kept_as_a_biter():
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    _at(run, {"cow": (10, 11), "cow2": (14, 10)})
    run._note_bite()
    assert run.biters == {"cow"}


def test_no_biter_when_a_zombie_is_near_a_vital_is_at_zero_or_the_cow_is_not_next_to_the_player():
    for creatures, inventory in (({"cow": (10, 11), "zombie": (12, 10)}, {}), ({"cow": (10, 11)}, {"drink": 0}), ({"cow": (10, 12)}, {})):
        run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
        _at(run, creatures, **inventory)
        run._note_bite()
        assert run.biters == set(), (creatures, inventory)


def test_the_planner_fights_a_biter_in_view_while_health_is_below_full():
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    planner = run._proposer()
    assert isinstance(planner, Planner)
    facts = ["has(health,6)", "has(food,7)", "has(drink,7)", "has(energy,7)", "sees(cow)", "reachable(cow)", "facing(grass)", "near(grass)"]
    assert planner.propose(facts, set()).goal != "survive: defend"
    planner.biters = frozenset({"cow"})
    step = planner.propose(facts, set())
    assert (step.action, step.goal) == ("attack(cow)", "survive: defend")
    full = [f if f != "has(health,6)" else "has(health,9)" for f in facts]
    assert planner.propose(full, set()).goal != "survive: defend", "at full health a biter is left alone"


def test_a_fall_in_health_during_a_learning_episode_is_looked_into(monkeypatch):
    calls: list[int] = []
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=60, seed=0)
    monkeypatch.setattr(run, "_note_bite", lambda: calls.append(run.env.step_count))
    run.episode(0)
    assert calls, "survival_task's cows bite within sixty steps at seed 0"
