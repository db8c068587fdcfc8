"""Mars (Tang et al., NeurIPS 2024): Crafter worlds with counter-common-sense rules, over PyPI crafter.

    from walle_asp.envs.mars import MarsEnv, Skills, explore, load_world

    env = MarsEnv("terrain")                  # a preset name or a path to a world.yaml
    skills = Skills(env, run_seed=0)
    skills.begin_episode(seed=7)
    result = skills.run("collect(tree)")      # one Transition, its primitive steps and reward

Modules, one job each: ``world`` (the world file as a model; presets; defects decided),
``engine`` (Mars's rules applied to crafter without touching its globals), ``env`` (MarsEnv:
reset, step, Mars's info and feedback), ``text`` (Mars's text observation), ``state`` (facts),
``scene`` (map memory, ``known``/``reachable``, planning), ``skills`` (high-level actions as
transition records), ``explore`` (the recording policy), ``metrics`` (reward and scores),
``generate`` (new worlds and the solvability check) and ``truth`` (the ground-truth rule file:
the evaluation oracle, which nothing that learns may import).
"""

from .env import MarsEnv
from .explore import explore
from .scene import Beliefs, Scene
from .skills import SkillResult, Skills
from .state import facts
from .world import PRESETS, World, load_world

__all__ = ["MarsEnv", "Skills", "SkillResult", "Scene", "Beliefs", "World", "PRESETS", "facts", "explore", "load_world"]
