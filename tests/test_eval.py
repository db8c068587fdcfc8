"""``walle-asp eval``: results.json, results.md and the plots on a tiny run; determinism across jobs."""

from __future__ import annotations

import json

import pytest

from walle_asp.envs.mars.metrics import crafter_score, success_rates
from walle_asp.envs.mars.world import load_world
from walle_asp.eval import evaluate, resolve_worlds
from walle_asp.eval.agents import parse_agent

PNG = b"\x89PNG\r\n\x1a\n"
TIMING = ("seconds", "learn_seconds")


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    """One world, one episode of 60 steps, the prior and the oracle, through the CLI."""
    from walle_asp.cli import main

    out = tmp_path_factory.mktemp("eval")
    code = main(["eval", "--worlds", "default", "--agents", "prior,oracle", "--episodes", "1", "--steps", "60", "--seed", "3", "--out", str(out)])
    return code, out


def test_tiny_run_writes_results_json(tiny):
    code, out = tiny
    assert code == 0
    data = json.loads((out / "results.json").read_text())
    assert [(r["world"], r["agent"]) for r in data["results"]] == [("default", "prior"), ("default", "oracle")]
    achievements = load_world("default").achievements
    for r in data["results"]:
        assert {"world", "agent", "episodes", "reward_mean", "reward_std", "score", "achievements_mean"} <= set(r)
        assert r["episodes"] == 1 and r["reward_std"] == 0.0
        (episode,) = [e for e in data["episodes"] if e["agent"] == r["agent"]]
        assert episode["steps"] <= 60 and r["reward_mean"] == episode["reward"]
        assert r["achievements_mean"] == len(episode["achievements"])
        assert r["score"] == round(crafter_score(success_rates([episode["achievements"]], achievements)), 4)
    assert data["results"][1]["oracle_ratio"] == 1.0
    assert data["config"]["episodes"] == 1 and data["config"]["steps"] == 60 and data["config"]["seed"] == 3
    assert [a["name"] for a in data["config"]["agents"]] == ["prior", "oracle"]


def test_tiny_run_writes_the_table_and_the_plots(tiny):
    _, out = tiny
    data = json.loads((out / "results.json").read_text())
    lines = (out / "results.md").read_text().splitlines()
    assert lines[0] == "Mars, 1 episode(s) of 60 steps, seed 3."
    assert lines[2] == "| world | agent | reward (mean ± std) | score | achievements | reward / oracle |"
    prior = data["results"][0]
    ratio = "–" if prior["oracle_ratio"] is None else f"{prior['oracle_ratio']:.2f}"
    assert lines[4] == (
        f"| default | prior | {prior['reward_mean']:.2f} ± 0.00 | {prior['score']:.1f} | {prior['achievements_mean']:.1f} / 22 | {ratio} |"
    )
    for name in ("rewards.png", "learning_curve.png"):
        assert (out / name).read_bytes()[:8] == PNG


def test_results_do_not_depend_on_the_number_of_jobs():
    worlds = resolve_worlds("default")
    agents = [parse_agent("prior"), parse_agent("oracle:rounds=2")]
    one = evaluate(worlds, agents, episodes=1, steps=30, seed=5, workers=1)
    two = evaluate(worlds, agents, episodes=1, steps=30, seed=5, workers=2)
    strip = lambda rows: [{k: v for k, v in r.items() if k not in TIMING} for r in rows]  # noqa: E731
    assert strip(one.rows) == strip(two.rows)
    assert [e.model_dump(exclude=set(TIMING)) for e in one.episodes] == [e.model_dump(exclude=set(TIMING)) for e in two.episodes]
    assert [e.agent for e in two.episodes] == ["prior", "oracle:rounds=2"]


def test_worlds_all_is_the_eight_presets_and_paths_are_labelled_by_name(tmp_path):
    assert [w.label for w in resolve_worlds("all")] == [
        "default", "terrain", "survival", "task", "terrain_survival", "terrain_task", "survival_task", "terrain_survival_task",
    ]
    world = tmp_path / "mine" / "world.yaml"
    world.parent.mkdir()
    world.write_text(load_world("terrain").to_yaml())
    (ref,) = resolve_worlds(str(world))
    assert (ref.spec, ref.label) == (str(world), "mine")


def test_bad_world_and_bad_agent_exit_2(cli, tmp_path):
    code, out, err = cli("eval", "--worlds", "nowhere", "--agents", "prior", "--episodes", "1", "--steps", "5", "--out", tmp_path)
    assert code == 2 and out == "" and "nowhere: no such preset or file" in err
    code, out, err = cli("eval", "--worlds", "default", "--agents", "prior,walle:budget=many", "--episodes", "1", "--steps", "5", "--out", tmp_path)
    assert code == 2 and err.strip() == "walle-asp eval: walle:budget=many: budget expects a whole number >= 0 or 'unlimited', got 'many'"
    code, _, err = cli("eval", "--worlds", "default", "--agents", "llm", "--episodes", "1", "--steps", "5", "--out", tmp_path)
    assert code == 2 and "agent 'llm' needs an LLM: pass --llm MODEL" in err
    assert not (tmp_path / "results.json").exists()


def test_help_text_names_options_and_ablations(capsys):
    from walle_asp.cli import main

    with pytest.raises(SystemExit) as exit_:
        main(["eval", "--help"])
    assert exit_.value.code == 0
    text = capsys.readouterr().out
    assert "AGENT is NAME[:OPTION=VALUE]" in text
    assert "knowledge=rules+kg+scene" in text and "budget=N|unlimited" in text
    assert "--ablations paper adds: walle, walle:knowledge=rules, walle:knowledge=kg+scene, walle:budget=1" in text


def test_an_empty_evaluation_is_bad_input():
    from walle_asp.errors import BadInputError

    with pytest.raises(BadInputError, match="episodes and steps must be at least 1, got 0 and 10"):
        evaluate(resolve_worlds("default"), [parse_agent("prior")], episodes=0, steps=10)
    with pytest.raises(BadInputError, match="at least one world and one agent"):
        evaluate(resolve_worlds("default"), [], episodes=1, steps=10)


def test_a_death_is_named_by_the_vitals_at_0_else_harm():
    from walle_asp.agents.runner import death_cause

    assert death_cause({"health": 0, "food": 3, "drink": 0, "energy": 2}) == "thirst"
    assert death_cause({"health": 0, "food": 0, "drink": 0, "energy": 0}) == "thirst+hunger+fatigue"
    assert death_cause({"health": 0, "food": 5, "drink": 5, "energy": 5}) == "harm"


def test_episodes_keep_their_end_vitals_and_rows_count_deaths_by_cause():
    from walle_asp.agents.runner import AgentRun, AgentSpec
    from walle_asp.eval.report import markdown
    from walle_asp.eval.summary import row

    run = AgentRun(AgentSpec(kind="prior"), "default", steps=40, seed=1)
    lived = run.episode(0)
    assert not lived.died and lived.death is None
    assert set(lived.vitals) == {"health", "food", "drink", "energy"} and lived.vitals["health"] == run.env.player.inventory["health"]
    thirst = lived.model_copy(update={"died": True, "death": "thirst", "episode": 1})
    harm = lived.model_copy(update={"died": True, "death": "harm", "episode": 2})
    r = row("default", "default", AgentSpec(kind="prior"), [lived, thirst, harm, thirst])
    assert r["deaths"] == 3 and r["death_causes"] == {"harm": 1, "thirst": 2}
    table = markdown([dict(r, oracle_ratio=None)], {"episodes": 4, "steps": 40, "seed": 1})
    assert "| default | prior | 3 / 4 | harm 1, thirst 2 |" in table.splitlines()
