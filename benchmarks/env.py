"""Benchmark: steps per second of the Mars adapter against raw crafter, in the same run.

Both envs take the same seeded random actions, interleaved in chunks so that other load on the
machine hits both alike; resets are not timed. "Without rendering" means no image: for raw crafter
its ``_obs`` is replaced by a no-op (crafter has no switch), the adapter is built with
``render=False``. The adapter's step includes Mars's rules, the semantic map and the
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


class _Raw:
    """Raw crafter; without rendering its ``_obs`` is a no-op (crafter has no switch)."""

    def __init__(self, seed: int, render: bool):
        self.env = crafter.Env(seed=seed, length=1000)
        if not render:
            self.env._obs = lambda: None
        self.env.reset()

    def step(self, action: int) -> float:
        """Seconds the step took (a reset that follows the end of an episode is not counted)."""
        start = time.perf_counter()
        _, _, done, _ = self.env.step(action)
        spent = time.perf_counter() - start
        if done:
            self.env.reset()
        return spent


class _Adapter:
    def __init__(self, seed: int, render: bool, world: str, with_facts: bool = False):
        self.env = MarsEnv(world, render=render, seed=seed)
        self.scene = Scene(self.env.engine.area)
        self.with_facts = with_facts
        self.seed = seed
        self.env.reset(seed)
        self.scene.observe(self.env)

    def step(self, action: int) -> float:
        start = time.perf_counter()
        _, _, done, _ = self.env.step(action)
        if self.with_facts:
            self.scene.observe(self.env)
            facts(self.env, self.scene)
        spent = time.perf_counter() - start
        if done:
            self.env.reset(self.seed)  # the same map again: its layout is cached, so resets are quick
            self.scene.reset()
            self.scene.observe(self.env)
        return spent


def steps_per_second(runners: dict, steps: int, seed: int, chunk: int = 250) -> dict[str, float]:
    """Interleave the runners in chunks of the same actions, so that load on the machine hits all alike.

    Resets are not timed: only ``step`` calls are.
    """
    actions = _actions(steps, seed)
    spent = {name: 0.0 for name in runners}
    for begin in range(0, steps, chunk):
        for name, runner in runners.items():
            for action in actions[begin: begin + chunk]:
                spent[name] += runner.step(action)
    return {name: steps / spent[name] for name in runners}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--world", default="default")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    quiet = steps_per_second({"raw": _Raw(args.seed, False), "adapter": _Adapter(args.seed, False, args.world),
                              "facts": _Adapter(args.seed, False, args.world, with_facts=True)}, args.steps, args.seed)
    shown = steps_per_second({"raw": _Raw(args.seed, True), "adapter": _Adapter(args.seed, True, args.world)}, args.steps, args.seed)
    figures = {
        "steps": args.steps,
        "world": args.world,
        "raw_no_render": quiet["raw"],
        "adapter_no_render": quiet["adapter"],
        "raw_render": shown["raw"],
        "adapter_render": shown["adapter"],
        "adapter_no_render_with_facts": quiet["facts"],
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
