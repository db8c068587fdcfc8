"""The evaluation's PNG plots (matplotlib's Agg renderer; pyplot's global state is never touched).

* :func:`plot_rewards`: mean reward per world, one bar per agent, the standard deviation as
  error bars;
* :func:`plot_learning_curves`: per world, each learning agent's reward per episode index, with
  the non-learning agents' mean rewards (the prior's, the oracle's) as dashed reference lines.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

LEARNING_KINDS = ("walle",)
DASHES = ("--", ":", "-.")  # distinct, so that equal reference lines stay visible


def _save(fig: Figure, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        fig.savefig(tmp, format="png", dpi=110, metadata={"Software": None})
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _order(rows: list[dict], key: str) -> list[str]:
    return list(dict.fromkeys(r[key] for r in rows))


def plot_rewards(rows: list[dict], path: str | Path) -> None:
    worlds, agents = _order(rows, "world"), _order(rows, "agent")
    by = {(r["world"], r["agent"]): r for r in rows}
    width = 0.8 / max(1, len(agents))
    palette = colormaps["tab10"]
    fig = Figure(figsize=(max(6.0, 1.1 * len(worlds) * max(1, len(agents)) * 0.45 + 2), 4.2), layout="constrained")
    ax = fig.add_subplot()
    for j, agent in enumerate(agents):
        xs, means, stds = [], [], []
        for i, world in enumerate(worlds):
            r = by.get((world, agent))
            if r is not None:
                xs.append(i - 0.4 + width * (j + 0.5))
                means.append(r["reward_mean"])
                stds.append(r["reward_std"])
        ax.bar(xs, means, width, yerr=stds, capsize=3, label=agent, color=palette(j % 10))
    ax.set_xticks(range(len(worlds)), worlds, rotation=30 if len(worlds) > 3 else 0, ha="right" if len(worlds) > 3 else "center")
    ax.set_ylabel("reward (mean ± std over episodes)")
    ax.set_title("Mars: reward per world and agent")
    ax.axhline(0, color="black", linewidth=0.6)
    ax.legend(fontsize="small", ncols=min(4, len(agents)))
    _save(fig, Path(path))


def plot_learning_curves(rows: list[dict], path: str | Path) -> None:
    worlds = _order(rows, "world")
    cols = min(4, len(worlds))
    lines = math.ceil(len(worlds) / cols)
    fig = Figure(figsize=(3.6 * cols + 0.6, 3.0 * lines + 0.6), layout="constrained")
    axes = fig.subplots(lines, cols, squeeze=False)
    palette = colormaps["tab10"]
    colour = {agent: palette(i % 10) for i, agent in enumerate(_order(rows, "agent"))}  # one colour per agent in every panel
    for k, world in enumerate(worlds):
        ax = axes[k // cols][k % cols]
        mine = [r for r in rows if r["world"] == world]
        for r in mine:
            if r["kind"] in LEARNING_KINDS:
                ax.plot(range(1, len(r["rewards"]) + 1), r["rewards"], marker="o", color=colour[r["agent"]], label=r["agent"])
        for n, r in enumerate(x for x in mine if x["kind"] not in LEARNING_KINDS):
            ax.axhline(r["reward_mean"], linestyle=DASHES[n % len(DASHES)], linewidth=1.4, color=colour[r["agent"]], label=f"{r['agent']} (mean)")
        episodes = max((len(r["rewards"]) for r in mine), default=1)
        ax.set_xlim(0.5, episodes + 0.5)
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(world, fontsize="medium")
        ax.set_xlabel("episode")
        ax.set_ylabel("reward")
        ax.legend(fontsize="x-small")
    for k in range(len(worlds), lines * cols):
        axes[k // cols][k % cols].set_axis_off()
    fig.suptitle("Reward per episode (dashed and dotted: the mean of an agent that does not learn)", fontsize="medium")
    _save(fig, Path(path))
