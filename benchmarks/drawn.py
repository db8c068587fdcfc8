"""Worlds drawn for a benchmark: ``world new`` over a range of seeds, the change sets taken in turn.

A benchmark's ``--worlds`` may name presets (``all``: the eight), world files and
``draw:START..END``: worlds drawn with seeds START to END into a folder (``--draw-dir``, a
temporary one by default), with the
change sets of ``--changes`` in turn (``seven``, the default: the seven of Mars's presets,
terrain; survival; task; terrain,survival; terrain,task; survival,task; terrain,survival,task;
``session4``: the twelve the README's batteries since session 4 were drawn with; or a list of
change sets separated by ';'). The same seeds and change sets give the same files, so a battery
can be run again on another commit.
"""

from __future__ import annotations

import argparse
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from walle_asp.envs.mars.generate import write_new_world
from walle_asp.envs.mars.world import PRESETS

SEVEN = "terrain;survival;task;terrain,survival;terrain,task;survival,task;terrain,survival,task"
"""The change sets of Mars's seven modified presets, in the presets' order."""

SESSION4 = ("terrain;survival;task;terrain,survival;survival,task;terrain,task;terrain,survival,task;"
            "terrain,survival,task;task;survival,task;terrain,task;terrain,survival,task")
"""The change sets of the worlds drawn since session 4 (``--seed 501..512`` and the batteries
``601..612``, ``701..712``, ``801..812``, ``901..912``), as the README's figures name them."""


CYCLES = {"seven": SEVEN, "session4": SESSION4}


def seeds_of(spec: str) -> range:
    """``START..END`` (inclusive) as a range; a clear error for anything else."""
    start, sep, end = spec.partition("..")
    if not sep or not start.strip().isdigit() or not end.strip().isdigit() or int(end) < int(start):
        raise ValueError(f"draw:{spec}: expected draw:START..END with START <= END, e.g. draw:2001..2014")
    return range(int(start), int(end) + 1)


def resolve(worlds: str, *, changes: str = SEVEN, folder: str | Path | None = None) -> list[str]:
    """The world names and paths a ``--worlds`` value stands for, drawing the ``draw:`` ranges."""
    cycle = [c for c in CYCLES.get(changes, changes).split(";") if c.strip()]
    if not cycle:
        raise ValueError("--changes: expected change sets separated by ';', e.g. 'terrain;survival,task'")
    out: list[str] = []
    for item in (w.strip() for w in worlds.split(",") if w.strip()):
        if item == "all":
            out.extend(PRESETS)
            continue
        if not item.startswith("draw:"):
            out.append(item)
            continue
        target = Path(folder) if folder is not None else Path(tempfile.mkdtemp(prefix="walle-drawn-"))
        target.mkdir(parents=True, exist_ok=True)
        for i, seed in enumerate(seeds_of(item[len("draw:"):])):
            path = target / f"w{seed}.yaml"
            write_new_world(seed, cycle[i % len(cycle)], path)
            out.append(str(path))
    return out


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options a benchmark over worlds takes: ``--worlds``, ``--changes``, ``--draw-dir``, ``--jobs``."""
    p.add_argument("--worlds", default="all")
    p.add_argument("--changes", default="seven", help="change sets for draw: ranges, taken in turn: seven (default), session4, or ';'-separated sets")
    p.add_argument("--draw-dir", default=None, help="where drawn worlds are written (default a temporary folder)")
    p.add_argument("--jobs", type=int, default=1, help="worlds measured at a time")


def measure_all(p: argparse.ArgumentParser, a: argparse.Namespace, measure, *args) -> list:
    """``measure(world, *args)`` for every world of ``a.worlds``, ``a.jobs`` at a time, in order;
    a bad ``--worlds`` or ``--changes`` is the parser's error."""
    try:
        worlds = resolve(a.worlds, changes=a.changes, folder=a.draw_dir)
    except ValueError as e:
        p.error(str(e))
    with ProcessPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        return list(pool.map(measure, worlds, *([arg] * len(worlds) for arg in args)))
