"""MarsEnv: a Mars world over crafter, stepped by primitive actions.

``reset(seed)`` starts an episode and returns the observation; ``step(action)`` takes one of
crafter's 17 action names (``move_left``, ``do``, ``place_table``, ...) or its index and returns
``(obs, reward, done, info)`` with Mars's info keys (SEMANTICS §6, §8): ``event`` holds Mars's
feedback strings, ``action_result`` and ``task_complete`` its verdicts, ``walk_in`` the material
underfoot. ``info["outcome"]`` is the engine's structured account of the player's action
(:class:`~walle_asp.envs.mars.engine.Outcome`). The observation is the rendered image, or ``None``
when the env is built with ``render=False``. ``text_observation()`` is Mars's text for LLM agents.

Two MarsEnv objects never share rules: each reads only its own :class:`World`.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from walle_asp.errors import EnvError

from . import text
from .engine import ACTIONS, Engine, MarsPlayer
from .metrics import episode_score
from .world import World, load_world

log = logging.getLogger(__name__)

DEFAULT_LENGTH = 1000
"""Mars's episode length (crafter's is 10000)."""


class MarsEnv:
    """A Mars world as an environment. ``world`` is a :class:`World`, a preset name or a path."""

    def __init__(self, world: World | str | Path = "default", *, seed: int = 0, length: int = DEFAULT_LENGTH,
                 render: bool = False, area=(64, 64), size=(64, 64)):
        self.world = world if isinstance(world, World) else load_world(world)
        self.seed = seed
        self.engine = Engine(self.world, area=area, size=size, length=length, render=render)
        self.episode = 0
        self.episode_seed: int | None = None
        self._info: dict | None = None
        self._done = True

    @property
    def action_names(self) -> tuple[str, ...]:
        return ACTIONS

    @property
    def player(self) -> MarsPlayer:
        if self.engine.player is None:
            raise EnvError("the environment has not been reset")
        return self.engine.player

    @property
    def step_count(self) -> int:
        return self.engine.step_count

    @property
    def done(self) -> bool:
        return self._done

    def reset(self, seed: int | None = None):
        """Start an episode; ``seed`` fixes its map and every random draw in it."""
        self.episode += 1
        if seed is None:
            seed = hash((self.seed, self.episode)) % (2 ** 31 - 1)
        self.episode_seed = seed
        obs = self.engine.reset(seed)
        self._done = False
        self._info = self._make_info(0.0, False)
        self.player.task_completed = ""
        return obs

    def step(self, action: str | int):
        if self._done:
            raise EnvError("the episode is over; call reset()")
        name = self._action_name(action)
        obs, reward, done, extra = self.engine.step(name)
        self._done = done
        info = self._make_info(reward, done, name)
        info["unlocked"] = extra["unlocked"]
        self._info = info
        self.player.task_completed = "failed"
        return obs, reward, done, info

    @property
    def info(self) -> dict:
        """The info of the last step (or of the reset)."""
        if self._info is None:
            raise EnvError("the environment has not been reset")
        return self._info

    def text_observation(self) -> str:
        return text.observation(self)

    def render(self, size=None):
        return self.engine.render(size)

    def _action_name(self, action: str | int) -> str:
        if isinstance(action, (int, np.integer)) and not isinstance(action, bool):
            if not 0 <= int(action) < len(ACTIONS):
                raise EnvError(f"action index {action} out of range 0..{len(ACTIONS) - 1}")
            return ACTIONS[int(action)]
        if action not in ACTIONS:
            raise EnvError(f"unknown action {action!r}; expected one of {', '.join(ACTIONS)}")
        return action

    def _make_info(self, reward: float, done: bool, action: str = "noop") -> dict:
        player = self.player
        dead = player.health <= 0
        return {
            "inventory": dict(player.inventory),
            "achievements": dict(player.achievements),
            "sleeping": player.sleeping,
            "dead": dead,
            "discount": 1 - float(dead),
            "semantic": self.engine.semantic(),
            "player_pos": player.pos.copy(),
            "player_facing": tuple(player.facing),
            "reward": reward,
            "view": (9, 9),
            "task_complete": player.task_completed,
            "done": done,
            "walk_in": self.engine.world[player.pos][0],
            "score": episode_score(len(self.engine.unlocked), len(self.world.achievements)),
            "all_reward": self.engine.all_reward,
            "event": player.event,
            "action": action,
            "action_result": player.action_result,
            "block_interact": player.block_interact,
            "outcome": player.outcome,
            "daylight": self.engine.daylight,
        }
