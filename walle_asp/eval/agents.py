"""Agent strings: ``NAME[:OPTION=VALUE]...`` -> an :class:`~walle_asp.agents.runner.AgentSpec`.

    parse_agent("walle:knowledge=kg+scene:budget=3")   # AgentSpec(kind="walle", knowledge=("kg", "scene"), budget=3, name=...)
    parse_agents("prior,walle,oracle", ablations="paper")

Names: ``prior``, ``walle``, ``oracle``, ``llm`` (an LLM proposes, no world model), ``llm_walle``
(the LLM proposer in the MPC loop with a world model learnt in the run). Options are AgentSpec
fields, one ``:`` before each: ``knowledge`` (``+``-joined, of ``rules``, ``kg``, ``scene``),
``knowledge_in`` (``model`` or ``prompt``), ``budget`` (a whole number or ``unlimited``),
``rounds``, ``lookahead``, ``learn_episodes``, ``learn_every``, ``experiments`` (true/false).
The agent's label is the string as written.
"""

from __future__ import annotations

import textwrap
import types
import typing
from collections.abc import Iterable

from pydantic import ValidationError

from ..agents.runner import AgentSpec
from ..errors import BadInputError

AGENTS = ("prior", "walle", "oracle", "llm", "llm_walle")
LLM_AGENTS = ("llm", "llm_walle")
KNOWLEDGE = ("rules", "kg", "scene")
FIXED_FIELDS = ("kind", "name", "proposer", "llm")
UNLIMITED = ("unlimited", "none")
CHOICES = {"knowledge_in": ("model", "prompt")}
TRUE, FALSE = ("true", "yes", "on", "1"), ("false", "no", "off", "0")

ABLATIONS = {
    # rules only, knowledge graph and scene graph only, both (plain walle); rule budget 1, 3, 5, 7 and
    # unlimited (plain walle); knowledge in the agent's prompt, or in the world model (plain walle)
    "paper": (
        "walle",
        "walle:knowledge=rules",
        "walle:knowledge=kg+scene",
        "walle:budget=1",
        "walle:budget=3",
        "walle:budget=5",
        "walle:budget=7",
        "walle:knowledge_in=prompt",
    ),
}

SYNTAX = f"""\
AGENT is NAME[:OPTION=VALUE]..., NAME one of {', '.join(AGENTS)}; its label in the
results is the string as written. OPTIONs (AgentSpec fields): knowledge=rules+kg+scene (any of
{', '.join(KNOWLEDGE)}, joined by +), knowledge_in=model|prompt, budget=N|unlimited, rounds=N,
lookahead=N, learn_episodes=N, learn_every=N, experiments=true|false.
Example: --agents prior,walle,walle:knowledge=rules,walle:budget=1,walle:knowledge_in=prompt,oracle
{textwrap.fill("--ablations paper adds: " + ", ".join(ABLATIONS["paper"]) + " (plain walle is rules+kg+scene, unlimited budget, knowledge in the model).", 96)}"""


class AgentStringError(BadInputError):
    """An agent string that names no agent, an unknown option or a bad value."""

    code = "bad_agent"


def options() -> tuple[str, ...]:
    return tuple(name for name in AgentSpec.model_fields if name not in FIXED_FIELDS)


def _field_type(key: str) -> tuple[object, bool]:
    """The type of AgentSpec field ``key`` and whether it may be None."""
    annotation = AgentSpec.model_fields[key].annotation
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(annotation) if a is not type(None)]
        return args[0], len(args) < len(typing.get_args(annotation))
    return annotation, False


def _value(agent: str, key: str, text: str):
    base, optional = _field_type(key)
    lowered = text.strip().lower()
    if optional and lowered in UNLIMITED:
        return None
    if base is bool:
        if lowered in TRUE or lowered in FALSE:
            return lowered in TRUE
        raise AgentStringError(f"{agent}: {key} expects true or false, got {text!r}")
    if base is int:
        try:
            number = int(lowered)
        except ValueError:
            number = -1
        if number < 0:
            extra = " or 'unlimited'" if optional else ""
            raise AgentStringError(f"{agent}: {key} expects a whole number >= 0{extra}, got {text!r}")
        return number
    if typing.get_origin(base) is tuple:
        parts = [p.strip() for p in lowered.split("+") if p.strip()]
        unknown = [p for p in parts if p not in KNOWLEDGE] if key == "knowledge" else []
        if not parts or unknown:
            raise AgentStringError(f"{agent}: {key} expects some of {', '.join(KNOWLEDGE)} joined by '+', got {text!r}")
        return tuple(dict.fromkeys(parts))
    if key in CHOICES and lowered not in CHOICES[key]:
        raise AgentStringError(f"{agent}: {key} expects {' or '.join(CHOICES[key])}, got {text!r}")
    return lowered


def parse_agent(text: str, *, llm=None) -> AgentSpec:
    """One agent string as a spec named by the string; ``llm`` (an LLMConfig) for the LLM agents."""
    label = text.strip()
    name, *settings = label.split(":")
    if name not in AGENTS:
        hint = "; separate an agent's options with ':', agents with ','" if "=" in name else ""
        raise AgentStringError(f"unknown agent {name!r} in {label!r} (agents: {', '.join(AGENTS)}){hint}")
    values: dict = {}
    if name in LLM_AGENTS:
        if llm is None:
            raise AgentStringError(f"agent {label!r} needs an LLM: pass --llm MODEL (and --llm-api-base URL for a local server)")
        values.update(proposer="llm", llm=llm, lookahead=1)
    allowed = options()
    given: set[str] = set()
    for setting in settings:
        key, sep, raw = setting.partition("=")
        key = key.strip()
        if not sep or not key:
            raise AgentStringError(f"{label}: expected OPTION=VALUE after ':', got {setting!r}")
        if key not in allowed:
            raise AgentStringError(f"{label}: unknown option {key!r} (options: {', '.join(allowed)})")
        if key in given:
            raise AgentStringError(f"{label}: option {key!r} given twice")
        given.add(key)
        values[key] = _value(label, key, raw)
    kind = {"llm": "prior", "llm_walle": "walle"}.get(name, name)
    try:
        return AgentSpec(kind=kind, name=label, **values)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"])
        raise AgentStringError(f"{label}: {where}: {first['msg']}") from None


def agent_strings(agents: str, ablations: str | None = None) -> list[str]:
    """The comma-separated ``agents`` followed by an ablation set's agents, each label once."""
    out = [a.strip() for a in agents.split(",") if a.strip()]
    if ablations:
        if ablations not in ABLATIONS:
            raise AgentStringError(f"unknown ablation set {ablations!r} (sets: {', '.join(ABLATIONS)})")
        out += ABLATIONS[ablations]
    if not out:
        raise AgentStringError("no agents given")
    return list(dict.fromkeys(out))


def parse_agents(agents: str, ablations: str | None = None, *, llm=None) -> list[AgentSpec]:
    return [parse_agent(a, llm=llm) for a in agent_strings(agents, ablations)]


def needs_llm(labels: Iterable[str]) -> bool:
    return any(label.split(":", 1)[0].strip() in LLM_AGENTS for label in labels)
