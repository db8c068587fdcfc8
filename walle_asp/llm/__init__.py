"""LLMs through litellm: configuration, the client, the rule proposer and the outcome prior.

The public API (litellm itself is imported only when a request is made)::

    from walle_asp.llm import LLMConfig, LLMClient, propose, predict_outcomes

    config = LLMConfig(model="openai/gpt-4o-mini", cache_mode="readwrite")
    client = LLMClient(config)
    client.preflight()                                    # LLMConfigError before any work
    batch = propose(mispredicted, correct, rules_text, config, client=client)
    prior = predict_outcomes(transitions, config, client=client)
    client.usage.as_dict()                                # requests, cache hits, tokens

Modules: :mod:`.config` (LLMConfig), :mod:`.client` (LLMClient, retries, preflight),
:mod:`.cache` (responses on disk), :mod:`.proposer` (induce, translate, gate, repair),
:mod:`.prior` (yes/no outcome prediction), :mod:`.answers` (reading free text),
:mod:`.prompts`, :mod:`.server` (llama.cpp on 127.0.0.1), :mod:`.fake` (scripted provider for tests).
"""

from .client import Completion, LLMClient, LLMUsage
from .config import LLMConfig
from .prior import PriorPrediction, predict_outcomes
from .proposer import Candidate, ProposalBatch, ProposeOptions, Rejection, Translation, propose, translate_rule

__all__ = [
    "Candidate",
    "Completion",
    "LLMClient",
    "LLMConfig",
    "LLMUsage",
    "PriorPrediction",
    "ProposalBatch",
    "ProposeOptions",
    "Rejection",
    "Translation",
    "predict_outcomes",
    "propose",
    "translate_rule",
]
