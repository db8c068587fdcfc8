"""The written results of an evaluation: ``results.json``, ``results.md`` and the plots.

``results.json`` is ``{"results": [row...], "means": {...}, "config": {...}, "episodes": [every
EpisodeResult]}`` (rows from :mod:`walle_asp.eval.summary`). ``results.md`` has one table row per
(world, agent): reward mean ± std, Crafter score, achievements unlocked (mean of how many), and
reward / oracle; then the means over the worlds per agent (and over the modified worlds, without
``default``, when both kinds were run).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..agents.runner import EpisodeResult
from ..records import atomic_write_text, write_json
from .plots import plot_learning_curves, plot_rewards
from .summary import means_over_worlds

BASELINE_WORLD = "default"


def _ratio(value: float | None) -> str:
    return "–" if value is None else f"{value:.2f}"


def means(rows: list[dict]) -> dict[str, list[dict]]:
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    out = {"all": means_over_worlds(rows, worlds)}
    modified = [w for w in worlds if w != BASELINE_WORLD]
    if BASELINE_WORLD in worlds and modified:
        out["modified"] = means_over_worlds(rows, modified)
    return out


def markdown(rows: list[dict], config: dict) -> str:
    lines = [
        f"Mars, {config['episodes']} episode(s) of {config['steps']} steps, seed {config['seed']}.",
        "",
        "| world | agent | reward (mean ± std) | score | achievements | reward / oracle |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['world']} | {r['agent']} | {r['reward_mean']:.2f} ± {r['reward_std']:.2f} | {r['score']:.1f} "
            f"| {r['achievements_mean']:.1f} / {r['achievements_total']} | {_ratio(r['oracle_ratio'])} |"
        )
    titles = {"all": "all worlds", "modified": f"the modified worlds (without {BASELINE_WORLD})"}
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    if len(worlds) > 1:
        for key, table in means(rows).items():
            if not table:
                continue
            lines += ["", f"Mean over {titles[key]}:", "", "| agent | reward | score | achievements | reward / oracle |", "|---|---:|---:|---:|---:|"]
            for m in table:
                lines.append(f"| {m['agent']} | {m['reward_mean']:.2f} | {m['score_mean']:.1f} | {m['achievements_mean']:.1f} | {_ratio(m['oracle_ratio_mean'])} |")
    died = [r for r in rows if r.get("deaths")]
    if died:
        lines += ["", "Deaths before the last step, by cause (a vital at 0 when health ran out; harm: none was):", "",
                  "| world | agent | deaths | causes |", "|---|---|---:|---|"]
        for r in died:
            causes = ", ".join(f"{cause} {n}" for cause, n in r.get("death_causes", {}).items())
            lines.append(f"| {r['world']} | {r['agent']} | {r['deaths']} / {r['episodes']} | {causes} |")
    return "\n".join(lines) + "\n"


def write_results(out: str | Path, rows: list[dict], episodes: Sequence[EpisodeResult], config: dict) -> dict[str, Path]:
    """Write the JSON, the Markdown table and the two plots into ``out``; return their paths."""
    out = Path(out)
    paths = {
        "json": out / "results.json",
        "markdown": out / "results.md",
        "rewards_plot": out / "rewards.png",
        "learning_plot": out / "learning_curve.png",
    }
    write_json(paths["json"], {"results": rows, "means": means(rows), "config": config, "episodes": [e.model_dump(mode="json") for e in episodes]})
    atomic_write_text(paths["markdown"], markdown(rows, config))
    plot_rewards(rows, paths["rewards_plot"])
    plot_learning_curves(rows, paths["learning_plot"])
    return paths
