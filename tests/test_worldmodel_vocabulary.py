"""The Mars vocabulary: every fluent and action of play, so a seeded world model grounds each action once."""

from __future__ import annotations

import pytest

from walle_asp.agents.runner import action_universe
from walle_asp.envs.mars import explore, load_world
from walle_asp.envs.mars.vocabulary import mars_vocabulary
from walle_asp.learning import default_prior
from walle_asp.worldmodel import WorldModel


@pytest.fixture(scope="module")
def play():
    world = load_world("default")
    return world, explore(world, episodes=1, steps=60, seed=0)


def test_the_vocabulary_covers_play_and_the_agents_actions(play):
    world, transitions = play
    fluents, actions = mars_vocabulary(world)
    assert transitions
    for t in transitions:
        assert set(t.before) <= fluents and set(t.after) <= fluents, t.id
        assert t.action in actions
    assert set(action_universe(world)) <= actions
    assert {"has(wood,9)", "near(table)", "facing(boundary)", "known(zombie)", "reachable(cow)", "sees(arrow)", "night"} <= fluents
    assert {"go_to(tree)", "move(left)", "noop", "do", "shelter", "sleep"} <= actions


def test_a_world_model_seeded_with_it_grounds_each_action_once(play):
    world, transitions = play
    fluents, actions = mars_vocabulary(world)
    model = WorldModel([default_prior()], fluents=fluents, actions=actions)
    universe = set(model.fluents)
    for t in transitions:
        model.check(t.before, t.action)
        model.predict(t.before, t.action)
    model.verify(transitions[0].before, [t.action for t in transitions])
    assert model.fluents == universe and model.actions == actions
    assert model.groundings == len({t.action for t in transitions})
