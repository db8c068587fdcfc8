"""The LLM proposer as one of the alignment loop's proposers.

:func:`llm_proposer` makes a callable ``(mispredicted, correct, current_rules_text) -> proposals``
for :class:`walle_asp.align.AlignConfig`. Its client is created, and its preflight run, when the
proposer is made: a missing key or an unreachable endpoint stops the run before any work starts.
Each call's counts (proposals, valid, tokens) are kept in ``last_stats`` for the iteration log.
"""

from __future__ import annotations

from collections.abc import Sequence

import clingo.ast as A

from ..induce.failures import Candidate as Proposal
from ..records import Provenance, Rule, Transition
from ..solver import Source, parse_ast
from .client import LLMClient
from .config import LLMConfig
from .proposer import ProposeOptions, propose


def _body_size(clause: str) -> int:
    sizes = []

    def visit(stm: A.AST) -> None:
        if stm.ast_type == A.ASTType.Rule:
            sizes.append(max(0, len(stm.body) - 1))

    parse_ast(Source("<llm clause>", clause), visit)
    return max(sizes, default=0)


class LLMProposer:
    def __init__(self, config: LLMConfig, options: ProposeOptions | None = None):
        self.config = config
        self.options = options or ProposeOptions()
        self.client = LLMClient(config)
        self.client.preflight()
        self.last_stats: dict[str, int] = {}

    def __call__(self, mispredicted: Sequence[Transition], correct: Sequence[Transition], current_rules_text: str) -> list[Proposal]:
        batch = propose(mispredicted, correct, current_rules_text, self.config, client=self.client, options=self.options)
        self.last_stats = {"tokens": batch.usage.get("total_tokens", 0), "proposals": batch.proposals, "valid": batch.valid}
        out = []
        for c in batch.candidates:
            if c.kind != "fail":
                continue
            rule = Rule(id=c.rule_id, kind="fail", clause=c.clause, gloss=c.gloss, provenance=Provenance(learner=f"llm {self.config.model}"))
            out.append(Proposal(rule, _body_size(c.clause), 0))
        return out


def llm_proposer(config: LLMConfig, options: ProposeOptions | None = None) -> LLMProposer:
    return LLMProposer(config, options)
