"""Benchmark: steps per second of the Mars adapter against raw crafter, in the same run.

Both envs take the same seeded random actions; resets are not timed. "Without rendering" means no
image: for raw crafter its ``_obs`` is replaced by a no-op (crafter has no switch), the adapter is
built with ``render=False``. The adapter's step includes Mars's rules, the semantic map and the
info dict; ``facts`` times the symbolic state (:func:`walle_asp.envs.mars.state.facts` with map
memory) on top of a step, which is what a recorded skill adds per primitive.

    python benchmarks/env.py [--steps 3000] [--world default] [--seed 0] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import crafter  # noqa: E402
import numpy as np  # noqa: E402

from walle_asp.envs.mars.engine import ACTIONS  # noqa: E402
from walle_asp.envs.mars.env import MarsEnv  # noqa: E402
from walle_asp.envs.mars.scene import Scene  # noqa: E402
from walle_asp.envs.mars.state import facts  # noqa: E402


def _actions(n: int, seed: int) -> list[int]:
    return np.random.RandomState(seed).randint(0, len(ACTIONS), size=n).tolist()


def time_raw(steps: int, seed: int, render: bool) -> float:
    env = crafter.Env(seed=seed, length=1000)
    if not render:
        env._obs = lambda: None
    env.reset()
    spent = 0.0
    for action in _actions(steps, seed):
        start = time.perf_counter()
        _, _, done, _ = env.step(action)
        spent += time.perf_counter() - start
        if done:
            env.reset()
    return steps / spent


def time_adapter(steps: int, seed: int, render: bool, world: str, with_facts: bool = False) -> float:
    env = MarsEnv(world, render=render, seed=seed)
    scene = Scene(env.engine.area)
    env.reset(seed)
    scene.observe(env)
    spent = 0.0
    for action in _actions(steps, seed):
        start = time.perf_counter()
        _, _, done, _ = env.step(action)
        if with_facts:
            scene.observe(env)
            facts(env, scene)
        spent += time.perf_counter() - start
        if done:
            env.reset(seed + 1)
            scene.reset()
            scene.observe(env)
    return steps / spent


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--world", default="default")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    figures = {
        "steps": args.steps,
        "world": args.world,
        "raw_no_render": time_raw(args.steps, args.seed, render=False),
        "adapter_no_render": time_adapter(args.steps, args.seed, False, args.world),
        "raw_render": time_raw(args.steps, args.seed, render=True),
        "adapter_render": time_adapter(args.steps, args.seed, True, args.world),
        "adapter_no_render_with_facts": time_adapter(args.steps, args.seed, False, args.world, with_facts=True),
    }
    figures["ratio_no_render"] = figures["adapter_no_render"] / figures["raw_no_render"]
    figures["ratio_render"] = figures["adapter_render"] / figures["raw_render"]
    if args.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"steps per second over {args.steps} random steps ({args.world}):")
    print(f"  without rendering: raw crafter {figures['raw_no_render']:8.0f}   adapter {figures['adapter_no_render']:8.0f}   ratio {figures['ratio_no_render']:.2f}")
    print(f"  with rendering:    raw crafter {figures['raw_render']:8.0f}   adapter {figures['adapter_render']:8.0f}   ratio {figures['ratio_render']:.2f}")
    print(f"  adapter without rendering, plus state facts and map memory each step: {figures['adapter_no_render_with_facts']:8.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
