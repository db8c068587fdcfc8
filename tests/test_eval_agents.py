"""Agent strings and ablation sets for ``walle-asp eval``."""

from __future__ import annotations

import pytest

from walle_asp.eval.agents import ABLATIONS, AgentStringError, agent_strings, parse_agent, parse_agents
from walle_asp.llm import LLMConfig


def test_options_become_agent_spec_fields_and_the_label_is_the_string():
    spec = parse_agent("walle:knowledge=kg+scene:budget=3:rounds=2:experiments=no")
    assert (spec.kind, spec.label, spec.knowledge, spec.budget, spec.rounds, spec.experiments) == (
        "walle", "walle:knowledge=kg+scene:budget=3:rounds=2:experiments=no", ("kg", "scene"), 3, 2, False,
    )
    assert parse_agent("walle:budget=unlimited").budget is None
    assert parse_agent("walle:knowledge_in=prompt").knowledge_in == "prompt"
    assert parse_agent(" oracle ").label == "oracle"


def test_the_paper_ablations():
    specs = parse_agents("prior,walle,oracle", "paper")
    assert [s.label for s in specs] == ["prior", "walle", "oracle", *ABLATIONS["paper"][1:]]
    by = {s.label: s for s in specs}
    assert by["walle:knowledge=rules"].knowledge == ("rules",)
    assert by["walle:knowledge=kg+scene"].knowledge == ("kg", "scene")
    assert by["walle"].knowledge == ("rules", "kg", "scene") and by["walle"].budget is None and by["walle"].knowledge_in == "model"
    assert [by[f"walle:budget={n}"].budget for n in (1, 3, 5, 7)] == [1, 3, 5, 7]
    assert by["walle:knowledge_in=prompt"].knowledge_in == "prompt"


def test_llm_agents_use_the_llm_proposer_with_look_ahead_one():
    config = LLMConfig(model="walle-fake/x")
    llm, both = parse_agents("llm,llm_walle:lookahead=2", llm=config)
    assert (llm.kind, llm.proposer, llm.lookahead, llm.llm) == ("prior", "llm", 1, config)
    assert (both.kind, both.proposer, both.lookahead) == ("walle", "llm", 2)


@pytest.mark.parametrize(
    "text, message",
    [
        ("wale", "unknown agent 'wale' in 'wale' (agents: prior, walle, oracle, llm, llm_walle)"),
        ("knowledge=rules", "unknown agent 'knowledge=rules' in 'knowledge=rules' (agents: prior, walle, oracle, llm, llm_walle); separate an agent's options with ':', agents with ','"),
        ("walle:colour=red", "walle:colour=red: unknown option 'colour' (options: rounds, lookahead, learn_episodes, learn_every, budget, knowledge, knowledge_in, experiments)"),
        ("walle:budget", "walle:budget: expected OPTION=VALUE after ':', got 'budget'"),
        ("walle:budget=-1", "walle:budget=-1: budget expects a whole number >= 0 or 'unlimited', got '-1'"),
        ("walle:rounds=unlimited", "walle:rounds=unlimited: rounds expects a whole number >= 0, got 'unlimited'"),
        ("walle:knowledge=rules+graph", "walle:knowledge=rules+graph: knowledge expects some of rules, kg, scene joined by '+', got 'rules+graph'"),
        ("walle:knowledge=", "walle:knowledge=: knowledge expects some of rules, kg, scene joined by '+', got ''"),
        ("walle:knowledge_in=head", "walle:knowledge_in=head: knowledge_in expects model or prompt, got 'head'"),
        ("walle:experiments=maybe", "walle:experiments=maybe: experiments expects true or false, got 'maybe'"),
        ("walle:budget=1:budget=2", "walle:budget=1:budget=2: option 'budget' given twice"),
        ("walle:kind=oracle", "walle:kind=oracle: unknown option 'kind'"),
        ("llm_walle", "agent 'llm_walle' needs an LLM: pass --llm MODEL (and --llm-api-base URL for a local server)"),
    ],
)
def test_bad_agent_strings_say_what_is_wrong(text, message):
    with pytest.raises(AgentStringError) as error:
        parse_agent(text)
    assert str(error.value).startswith(message)
    assert error.value.exit_code == 2


def test_agent_lists():
    assert agent_strings("prior, walle,,prior") == ["prior", "walle"]
    with pytest.raises(AgentStringError, match="no agents given"):
        agent_strings(" , ")
    with pytest.raises(AgentStringError, match=r"unknown ablation set 'tiny' \(sets: paper\)"):
        agent_strings("prior", "tiny")
