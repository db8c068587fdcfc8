"""The llm and llm_walle agents in an evaluation, through the scripted fake provider."""

from __future__ import annotations

import itertools

from walle_asp.eval import evaluate, resolve_worlds
from walle_asp.eval.agents import parse_agents
from walle_asp.llm import LLMConfig, fake


def test_llm_agents_play_and_the_world_model_speaks_to_llm_walle(tmp_path):
    answers = itertools.cycle(["ACTION: collect(tree)", "ACTION: place_table", "ACTION: make_wood_pickaxe", "ACTION: do", "ACTION: move_left"])
    script = fake.script("eval-llm", [lambda messages: next(answers)] * 3000)
    config = LLMConfig(model=script.model, cache_mode="off", cache_dir=tmp_path / "cache")
    agents = parse_agents("llm,llm_walle", llm=config)
    result = evaluate(resolve_worlds("default"), agents, episodes=1, steps=30, seed=1, workers=1)
    llm, llm_walle = result.rows
    assert (llm["agent"], llm_walle["agent"]) == ("llm", "llm_walle")
    assert all(r["actions_mean"] > 0 for r in result.rows)
    assert "collect_wood" in result.episodes[0].achievements
    prompts = [request[-1]["content"] for request in script.requests]
    assert all("Observation:\nYou are on the" in p for p in prompts if p.startswith("Achievements"))
    assert llm["predicted_failures_mean"] == 0 and llm_walle["predicted_failures_mean"] > 0
    assert any("The world model judged your proposals for this state:\n- " in p for p in prompts)
