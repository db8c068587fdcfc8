"""The LLM prior: the model asked, from the text observation, whether an action will succeed.

    predictions = predict_outcomes(transitions, LLMConfig(model="openai/gpt-4o-mini"))
    predictions[0].success        # True: the model expects success

Each transition's ``observation`` (Mars's text observation) is shown with its action; a
transition without one is shown with its facts. The answer is read as yes or no; an answer that
says neither counts as a predicted success (the optimism of common sense) and is marked
``parsed=False``. Answers are cached like every LLM answer.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

from pydantic import BaseModel, ConfigDict

from ..records import Transition
from . import prompts
from .answers import parse_yes_no
from .client import LLMClient
from .config import LLMConfig

log = logging.getLogger(__name__)


class PriorPrediction(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    transition: str
    success: bool
    parsed: bool
    answer: str


def predict_outcomes(transitions: Sequence[Transition], config: LLMConfig, *, client: LLMClient | None = None) -> list[PriorPrediction]:
    """One prediction per transition, in the order given."""
    client = client or LLMClient(config)
    client.preflight()
    out: list[PriorPrediction] = []
    for t in transitions:
        answer = client.complete(prompts.prior_messages(t), prompt_version=prompts.PRIOR_VERSION, purpose=f"prior for {t.id}").text
        verdict = parse_yes_no(answer)
        if verdict is None:
            log.info("LLM prior %s: no yes or no in %r; assuming success", t.id, answer[:120])
        out.append(PriorPrediction(transition=t.id, success=True if verdict is None else verdict, parsed=verdict is not None, answer=answer))
    return out
