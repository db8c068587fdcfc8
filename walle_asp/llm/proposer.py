"""The LLM rule proposer: the paper's two steps, induce then translate, each clause gated.

    batch = propose(mispredicted, correct, current_rules_text, LLMConfig(model="openai/gpt-4o-mini"))
    for c in batch.candidates:
        c.rule_id, c.kind, c.clause, c.gloss          # clause: canonical, passed the gate

1. *Induce*: the model sees the current rules and the transitions they mispredict (and some
   they predict right, preferring the same actions), and writes rules in plain English.
2. *Translate*: each rule, with the vocabulary and few-shot examples, becomes ASP clauses.
   Every clause goes through :func:`walle_asp.rulefile.gate_text`; when the gate rejects it,
   clingo's own messages are sent back for up to ``repair_attempts`` corrections.

The model's text is data: it is cut into clauses and gated, never executed. Rule ids are the
model's, made unique: an id already used by another clause (in the current rules or earlier in
the batch) gets a suffix derived from the clause. Pass one :class:`LLMClient` to several calls to
share its preflight, cache and usage counters.
"""

from __future__ import annotations

import hashlib
import logging
import re
from collections.abc import Callable, Sequence

from pydantic import BaseModel, ConfigDict, Field

from ..errors import Diagnostic, ForbiddenConstructError, RuleFileError
from ..records import RuleSet, Transition
from . import prompts
from .answers import extract_clauses, extract_rule_lines
from .client import LLMClient
from .config import LLMConfig

log = logging.getLogger(__name__)

Gate = Callable[[str, str], RuleSet]
_RULE_IDS = re.compile(r"\b(?:fails|effect|may)\s*\(\s*(r_[a-z0-9_]+)")
_CANDIDATE_KINDS = ("fail", "effect", "may")


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class ProposeOptions(_Frozen):
    max_rules: int = Field(default=5, ge=1, description="natural-language rules asked for in step 1")
    repair_attempts: int = Field(default=2, ge=0, description="K: corrections asked for after the gate rejects a translation")
    max_mispredicted: int = Field(default=8, ge=1, description="mispredicted transitions shown")
    max_correct: int = Field(default=6, ge=0, description="correctly predicted transitions shown")


class Candidate(_Frozen):
    rule_id: str
    kind: str
    clause: str = Field(description="canonical clause text; it passed the gate")
    gloss: str = Field(description="the natural-language rule it translates")
    attempts: int = Field(ge=1, description="translation answers it took (1 + repairs)")


class Rejection(_Frozen):
    gloss: str
    answer: str = Field(description="the model's last answer")
    problems: tuple[str, ...]


class ProposalBatch(_Frozen):
    candidates: tuple[Candidate, ...] = ()
    rules_induced: tuple[str, ...] = ()
    proposals: int = Field(default=0, description="translations attempted: one per induced rule")
    valid: int = Field(default=0, description="translations that gave at least one clause passing the gate")
    repaired: int = Field(default=0, description="valid translations that needed at least one repair")
    rejected: int = Field(default=0, description="translations given up after the repair attempts")
    repair_requests: int = 0
    unusable_answers: int = Field(default=0, description="induction answers with no rule in them")
    rejections: tuple[Rejection, ...] = ()
    usage: dict[str, int] = Field(default_factory=dict, description="LLMUsage of this batch")


def default_gate(text: str, name: str) -> RuleSet:
    from ..rulefile import gate_text

    return gate_text(text, name)


def _problem_lines(error: RuleFileError) -> list[str]:
    def line(d: Diagnostic) -> str:
        where = f"column {d.column}: " if d.column is not None else ""
        return f"{where}{d.message}"

    return [line(d) for d in error.diagnostics] or [str(error)]


def _suffixed(rule_id: str, clause: str) -> str:
    return f"{rule_id}_{hashlib.sha256(clause.encode('utf-8')).hexdigest()[:6]}"


def _contrast(correct: Sequence[Transition], actions: set[str], limit: int) -> list[Transition]:
    """Correct transitions to show: those with a mispredicted action first, then by id."""
    return sorted(correct, key=lambda t: (t.action not in actions, t.id))[:limit]


class _Translator:
    def __init__(self, client: LLMClient, gate: Gate, options: ProposeOptions, taken: dict[str, str]):
        self.client, self.gate, self.options = client, gate, options
        self.taken = taken
        self.repair_requests = 0
        self.gated = 0

    def _accept(self, clause: str, gloss: str, attempts: int) -> tuple[list[Candidate], list[str], bool]:
        """The candidates of one clause, the gate's problems with it, and whether it was hostile."""
        self.gated += 1
        try:
            ruleset = self.gate(clause, f"llm-clause-{self.gated}")
        except RuleFileError as exc:
            return [], _problem_lines(exc), isinstance(exc, ForbiddenConstructError)
        rules = [r for r in ruleset.rules if r.kind in _CANDIDATE_KINDS]
        if not rules:
            return [], ["a rule must name itself in a fails(r_name, T) or effect(r_name, T, E) head; no helper predicates"], False
        accepted = []
        for rule in rules:
            rule_id, text = rule.id, rule.clause
            if self.taken.get(rule_id, text) != text:
                rule_id = _suffixed(rule.id, text)
                text = self.gate(text.replace(f"({rule.id},", f"({rule_id},", 1), f"llm-clause-{self.gated}").rules[0].clause
            if self.taken.get(rule_id) == text:
                continue
            self.taken[rule_id] = text
            accepted.append(Candidate(rule_id=rule_id, kind=rule.kind, clause=text, gloss=gloss, attempts=attempts))
        return accepted, [], False

    def _judge(self, text: str, gloss: str, attempt: int) -> tuple[list[Candidate], str, list[str]]:
        """The answer's accepted candidates, and the clause to send back with its problems."""
        clauses = extract_clauses(text)
        if not clauses:
            shown = " ".join(text.split())[:200] or "(empty answer)"
            return [], shown, ["no ASP clause found; answer with one clause in the vocabulary, like the examples"]
        accepted: list[Candidate] = []
        shown, problems, hostile = "", [], False
        for clause in clauses:
            found, issues, forbidden = self._accept(clause, gloss, attempt)
            accepted.extend(found)
            if issues and (not problems or (forbidden and not hostile)):
                shown, problems = clause, issues
            hostile = hostile or forbidden
        if hostile:
            # An answer that tries to run code or read files is refused whole.
            for candidate in accepted:
                self.taken.pop(candidate.rule_id, None)
            accepted = []
        return accepted, shown, problems if not accepted else []

    def translate(self, gloss: str, context: Sequence[Transition]) -> tuple[list[Candidate], Rejection | None, int]:
        """Translate, then repair with the gate's messages while attempts remain."""
        messages = prompts.translate_messages(gloss, context)
        last_attempt = self.options.repair_attempts + 1
        for attempt in range(1, last_attempt + 1):
            version = prompts.TRANSLATE_VERSION if attempt == 1 else prompts.REPAIR_VERSION
            text = self.client.complete(messages, prompt_version=version, purpose="rule translation").text
            accepted, shown, problems = self._judge(text, gloss, attempt)
            if not problems:
                return accepted, None, attempt
            if attempt < last_attempt:
                self.repair_requests += 1
                messages = [*messages, {"role": "assistant", "content": text}, prompts.repair_message(shown, problems)]
        return [], Rejection(gloss=gloss, answer=text, problems=tuple(problems)), last_attempt


def propose(
    mispredicted: Sequence[Transition],
    correct: Sequence[Transition],
    current_rules_text: str,
    config: LLMConfig,
    *,
    client: LLMClient | None = None,
    options: ProposeOptions | None = None,
    gate: Gate = default_gate,
) -> ProposalBatch:
    """Ask the model for rules explaining ``mispredicted``; return the clauses that pass the gate."""
    options = options or ProposeOptions()
    client = client or LLMClient(config)
    client.preflight()
    if not mispredicted:
        return ProposalBatch()
    before = client.usage.copy()
    shown_wrong = sorted(mispredicted, key=lambda t: t.id)[: options.max_mispredicted]
    shown_right = _contrast(correct, {t.action for t in shown_wrong}, options.max_correct)
    induced = client.complete(
        prompts.induce_messages(shown_wrong, shown_right, current_rules_text, options.max_rules),
        prompt_version=prompts.INDUCE_VERSION,
        purpose="rule induction",
    )
    # Small models echo the transitions they were shown; an echo is not a rule.
    rules = [r for r in extract_rule_lines(induced.text, options.max_rules * 2) if not r.lower().startswith(("state:", "action:"))]
    rules = rules[: options.max_rules]
    if not rules:
        log.warning("LLM %s: no rule in the induction answer %r", config.model, induced.text[:200])
    taken = {m: "" for m in _RULE_IDS.findall(current_rules_text)}
    translator = _Translator(client, gate, options, taken)
    candidates: list[Candidate] = []
    rejections: list[Rejection] = []
    valid = repaired = 0
    for gloss in rules:
        found, rejection, attempts = translator.translate(gloss, [*shown_wrong, *shown_right])
        if rejection is not None:
            rejections.append(rejection)
            continue
        valid += 1
        repaired += attempts > 1
        candidates.extend(found)
    batch = ProposalBatch(
        candidates=tuple(candidates),
        rules_induced=tuple(rules),
        proposals=len(rules),
        valid=valid,
        repaired=repaired,
        rejected=len(rejections),
        repair_requests=translator.repair_requests,
        unusable_answers=0 if rules else 1,
        rejections=tuple(rejections),
        usage=client.usage.since(before).as_dict(),
    )
    log.info(
        "LLM %s: %d rules induced, %d valid (%d repaired), %d rejected, %d tokens",
        config.model, batch.proposals, batch.valid, batch.repaired, batch.rejected, batch.usage["total_tokens"],
    )
    return batch


class Translation(_Frozen):
    candidates: tuple[Candidate, ...] = ()
    rejection: Rejection | None = None
    attempts: int = 1


def translate_rule(
    rule: str,
    transitions: Sequence[Transition],
    config: LLMConfig,
    *,
    client: LLMClient | None = None,
    options: ProposeOptions | None = None,
    gate: Gate = default_gate,
) -> Translation:
    """Step 2 alone: one natural-language rule into gated clauses (``transitions`` name the game's atoms)."""
    client = client or LLMClient(config)
    translator = _Translator(client, gate, options or ProposeOptions(), {})
    found, rejection, attempts = translator.translate(rule, transitions)
    return Translation(candidates=tuple(found), rejection=rejection, attempts=attempts)
