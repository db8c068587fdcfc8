"""World alignment: the loop that turns observed transitions into an aligned rule set.

Each iteration, as in WALL-E:

1. gather real transitions (a new batch joins the buffer);
2. predict them with the current model (clingo, ``consistency``) and log the cover rate on the new
   batch before learning from it: that is what the model learnt so far is worth on unseen data;
3. keep the prior's rules that no transition contradicts (a certain effect seen only sometimes
   kept as a chance);
4. the mispredicted set: failures the surviving rules predict to succeed;
5. propose candidates for the actions involved (the symbolic inducer; an LLM through litellm);
6. gate every candidate, check each against every transition (clingo), select the fewest that
   cover the most mispredictions under the budget (clingo optimisation, proven when it can be);
7. new model = surviving prior rules + selected failure rules + consistent effect rules, less
   the prior's item requirements of an action that a learnt one displaced (``_displaced``).

The loop never reads a world's ground truth: it sees transitions and the prior, nothing else.
"""

from __future__ import annotations

import logging
import re
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace

from pydantic import BaseModel, ConfigDict

from .consistency import FireCache, FireTable, check, fire_table
from .errors import RecordError, RuleFileError
from .induce.effects import effect_candidates
from .induce.failures import Candidate as Proposal
from .induce.failures import clause_for, failure_candidates, rule_id
from .induce.literals import Literal, ModeBias
from .records import CheckReport, Provenance, Rule, RuleFileHeader, RuleSet, Transition
from .rulefile import format_ruleset, gate_text, sort_rules
from .selection import Candidate, SelectionProblem, select

log = logging.getLogger(__name__)

Proposer = Callable[[Sequence[Transition], Sequence[Transition], str], list[Proposal]]
"""An extra proposer: (mispredicted, correctly predicted, current rules text) -> proposals."""


class IterationLog(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    iteration: int
    new_transitions: int
    buffer: int
    prior_mispredicted_new: int
    cover_rate_new: float | None
    accuracy_new: float | None
    accuracy_buffer: float | None
    cover_rate_buffer: float | None
    mispredicted_buffer: int
    candidates: int
    valid_candidates: int
    selected: int
    covered: int
    optimal: bool
    rules_kept: int
    prior_rules_kept: int
    effect_rules: int
    seconds: float
    llm_tokens: int = 0
    llm_proposals: int = 0
    llm_valid: int = 0


@dataclass
class AlignConfig:
    budget: int | None = None
    min_precision: float = 1.0
    bias: ModeBias = field(default_factory=ModeBias)
    select_timeout: float = 20.0
    patience: int | None = None
    learn_effects: bool = True
    proposers: Sequence[tuple[str, Proposer]] = ()
    prior_predictor: Callable[[Sequence[Transition]], dict[str, bool]] | None = None
    """A prior that is not a rule file (an LLM asked whether each action succeeds): transition id ->
    predicted success. It then defines the mispredictions the cover rate is measured on."""


@dataclass
class AlignmentResult:
    ruleset: RuleSet
    iterations: list[IterationLog]
    buffer: list[Transition]


def cover_rate(prior_report: CheckReport | set[str], model_report: CheckReport, transitions: Sequence[Transition]) -> tuple[float | None, int]:
    """Of the deterministic transitions the prior mispredicts (a report, or the ids themselves),
    the share the model predicts right."""
    deterministic = {t.id for t in transitions if not t.stochastic}
    wrong = prior_report if isinstance(prior_report, set) else set(prior_report.mispredicted)
    prior_wrong = wrong & deterministic
    if not prior_wrong:
        return None, 0
    still_wrong = prior_wrong & set(model_report.mispredicted)
    return 1 - len(still_wrong) / len(prior_wrong), len(prior_wrong)


def _surviving(prior: RuleSet, report: CheckReport) -> list[Rule]:
    """The prior's rules no transition contradicts, less each requirement of ``K`` of an item whose
    only ground was that the action uses ``K`` of it, once a success showed that it does not."""
    bad = {r.id for r in report.rules if r.contradicts or r.refuted}
    unused = set()
    for rule in prior.rules:
        match = _USES.match(rule.clause)
        if match and rule.id in bad and rule.kind == "effect":
            unused.add((match["action"], match["item"], match["k"]))
    for rule in prior.rules:
        match = _NEEDS.match(rule.clause)
        if match and (match["action"], match["item"], match["k"]) in unused:
            bad.add(rule.id)
    return [r for r in prior.rules if r.id not in bad]


def _unheld_alike(prior: RuleSet, survivors: Sequence[Rule], report: CheckReport, base: FireTable, bias: ModeBias) -> set[str]:
    """Ids of the prior's station requirements of a make that no failure holds (every failure it
    fires on another survivor explains too) once a make alike (``bias.alike_makes``) was seen to go
    without that station: the iron pickaxe made away from a furnace, the iron sword never tried
    with all it takes, is believed not to need one either."""
    group = {item: i for i, makes in enumerate(bias.alike_makes) for item in makes}
    bad = {r.id for r in report.rules if r.contradicts or r.refuted}
    refuted = set()
    for rule in prior.rules:
        match = _NEAR.match(rule.clause)
        if match and rule.id in bad and match["item"] in group:
            refuted.add((group[match["item"]], match["station"]))
    out = set()
    for rule in survivors:
        match = _NEAR.match(rule.clause)
        if match is None or (group.get(match["item"]), match["station"]) not in refuted:
            continue
        others = set().union(*(fires for rid, fires in base.fires.items() if rid != rule.id))
        if base.fires.get(rule.id, frozenset()) <= others:
            out.add(rule.id)
    return out


def _revisions(prior: RuleSet, survivors: Sequence[Rule], buffer: Sequence[Transition]) -> list[Rule]:
    """Refuted failure rules of the prior that read what the player faces or stands on through a
    variable (``holds(T,facing(M))``), each narrowed to the values it was seen to fail on that no
    surviving rule explains, and never seen to succeed on: once a plant took root on sand, "only
    on grass" says nothing of the other grounds, while the tree it would not go on stays a
    failure. (Mars's worlds bear this out: a plant grows on grass alone, or on every ground but
    trees; a revision that kept "not on what was not seen to work" failed on the first new ground.)"""
    kept_ids = {r.id for r in survivors}
    revisable = [r for r in prior.rules if r.id not in kept_ids and r.kind == "fail" and _OPEN_CONTEXT.search(r.clause)]
    if not revisable:
        return []
    table = fire_table(prior, buffer)
    kept_fail = [r for r in survivors if r.kind == "fail"]
    own = fire_table(RuleSet(rules=tuple(kept_fail)), buffer) if kept_fail else None
    explained = frozenset(t for fired in own.fires.values() for t in fired) if own else frozenset()
    by_id = {t.id: t for t in buffer}
    out = []
    for rule in revisable:
        kinds = {m["kind"] for m in _OPEN_CONTEXT.finditer(rule.clause)}
        if len(kinds) != 1:
            continue
        fired = [by_id[t] for t in sorted(table.fires.get(rule.id, ()))]
        worked = {f for t in fired if t.success for f in t.before if f.split("(")[0] in kinds}
        failed = {f for t in fired if not t.success and not t.stochastic and t.id not in explained for f in t.before if f.split("(")[0] in kinds}
        values = sorted(f.split("(", 1)[1][:-1] for f in failed - worked)
        head = f"fails({rule.id},T)"
        if not values or not rule.clause.startswith(head):
            continue
        new_id = f"{rule.id}_revised"
        (kind,) = kinds
        pooled = values[0] if len(values) == 1 else "(" + ";".join(values) + ")"
        clause = f"fails({new_id},T)" + rule.clause[len(head):-1] + f", holds(T,{kind}({pooled}))."
        seen = ", ".join(values)
        gloss = f"{rule.gloss} (revised: only {seen}, where it was seen to fail)" if rule.gloss else f"revised: only {seen}"
        out.append(Rule(id=new_id, clause=clause, kind="fail", gloss=gloss, provenance=Provenance(learner="revision", source=(rule.id,))))
    defined = [(name, int(arity)) for r in prior.rules if r.kind == "aux" for name, arity in [r.id.rsplit("/", 1)]]
    kept = []
    for rule in out:
        try:
            gated = gate_text(rule.clause + "\n", f"<revision {rule.id}>", extra_defined=defined).rules[0]
        except RuleFileError as exc:
            log.info("revision %s rejected by the gate: %s", rule.id, exc)
            continue
        kept.append(rule.model_copy(update={"clause": gated.clause}))
    return kept


def _chance_revisions(prior: RuleSet, survivors: Sequence[Rule], report: CheckReport) -> list[Rule]:
    """Certain effects of the prior that some successes showed and others did not, each kept as a
    chance rule at the rate observed: a tree that gives wood at one cut in two and diamond at the
    other no longer "always gives wood", yet still gives it sometimes (with the certain rule gone and
    one sighting too few to induce a chance rule, a planner lost its only way to wood)."""
    kept_ids = {r.id for r in survivors}
    stats = {r.id: r for r in report.rules}
    out = []
    for rule in prior.rules:
        st = stats.get(rule.id)
        head = f"effect({rule.id},T,"
        if rule.kind != "effect" or rule.id in kept_ids or st is None or not st.support or not st.fires or not rule.clause.startswith(head):
            continue
        new_id = f"{rule.id}_sometimes"
        clause = f"may({new_id},T," + rule.clause[len(head):]
        rate = f"observed after {st.support / st.fires:.0%} of successes"
        gloss = f"{rule.gloss} (revised: sometimes, {rate})" if rule.gloss else f"revised: sometimes ({rate})"
        out.append(Rule(id=new_id, clause=clause, kind="may", gloss=gloss, provenance=Provenance(learner="revision", source=(rule.id,))))
    return out


def _earning(revisions: Sequence[Rule], survivors: Sequence[Rule], buffer: Sequence[Transition]) -> list[Rule]:
    """The revisions that explain a failure no surviving rule explains. A revision is kept without
    selection, so it must earn its place: one that fires only where another rule already says the
    action fails (a plant not placed with no sapling) has no evidence of its own, and would claim
    failure on every value it never saw succeed (in ``survival_task`` a plant takes root on stone)."""
    if not revisions:
        return []
    table = fire_table(RuleSet(rules=tuple(survivors) + tuple(revisions)), buffer)
    ids = {r.id for r in revisions}
    explained = frozenset(t for rid, fired in table.fires.items() if rid not in ids for t in fired)
    failed = {t.id for t in buffer if not t.success and not t.stochastic}
    return [r for r in revisions if (table.fires.get(r.id, frozenset()) & failed) - explained]


REFUTING_SUCCESSES = 5
"""Successes without its effect that show a prior's effect rule wrong, not merely a chance (as
``may_evidence`` in ``encodings/consistency.lp``)."""
_OPEN_CONTEXT = re.compile(r"holds\(T,(?P<kind>facing|on)\([A-Z][A-Za-z0-9_]*\)\)")
_USES = re.compile(r"^effect\(r_[a-z0-9_]+,T,lost\((?P<item>[a-z0-9_]+),(?P<k>[0-9]+)\)\) :- occurs\(T,(?P<action>[a-z_]+\([a-z0-9_]+\))\), not failed\(T\)\.$")
_NEEDS = re.compile(r"^fails\(r_[a-z0-9_]+,T\) :- occurs\(T,(?P<action>[a-z_]+\([a-z0-9_]+\))\), count\(T,(?P<item>[a-z0-9_]+),N\), N < (?P<k>[0-9]+)\.$")


_NEAR = re.compile(r"^fails\(r_[a-z0-9_]+,T\) :- occurs\(T,make\((?P<item>[a-z0-9_]+)\)\), not holds\(T,near\((?P<station>[a-z0-9_]+)\)\)\.$")
_EFFECT_KEY = re.compile(r"^(?:effect|may)\(r_[a-z0-9_]+,T,(?P<effect>.+)\) :- occurs\(T,(?P<action>[^)]*\)?)\)")


def named_requirements(prior: RuleSet) -> dict[str, tuple[str, ...]]:
    """Per action kind, the items the prior's requirement rules ("collecting iron needs a stone
    pickaxe") name: what the inducer suspects first of the tools an action never seen to work
    lacked (see ``ModeBias.suspect_tools``)."""
    named: dict[str, set[str]] = {}
    for rule in prior.rules:
        match = _NEEDS.match(rule.clause) if rule.kind == "fail" else None
        if match:
            named.setdefault(match["action"].split("(", 1)[0], set()).add(match["item"])
    return {kind: tuple(sorted(items)) for kind, items in sorted(named.items())}


def named_stations(prior: RuleSet) -> tuple[str, ...]:
    """The stations the prior's rules say a make needs nearby ("making an iron pickaxe needs a
    furnace nearby"): what the inducer counts as put down by the player before it was seen to be
    (see ``ModeBias.known_stations``)."""
    return tuple(sorted({m["station"] for rule in prior.rules if rule.kind == "fail" and (m := _NEAR.match(rule.clause))}))


def _entailed_needs(rules: Sequence[Rule]) -> list[tuple[Rule, str]]:
    """What a certain cost entails: an action that always uses K of an item fails with fewer (a
    furnace of four iron is not placed with three), where no rule already says so. Each requirement
    comes with the id of its cost rule (the caller keeps only those no transition contradicts, and
    drops one with its cost)."""
    needs = {(m["action"], m["item"]): int(m["k"]) for r in rules if r.kind == "fail" and (m := _NEEDS.match(r.clause))}
    ids = {r.id for r in rules}
    out = []
    for rule in rules:
        match = _USES.match(rule.clause) if rule.kind == "effect" else None
        if match is None:
            continue
        action, item, k = match["action"], match["item"], int(match["k"])
        literal = Literal("lacks", item, k)
        rid = rule_id(action, [literal], False)
        if needs.get((action, item), 0) >= k or rid in ids:
            continue
        ids.add(rid)
        needs[(action, item)] = k
        need = Rule(
            id=rid,
            kind="fail",
            clause=clause_for(rid, action, [literal]),
            gloss=f"{action} fails with fewer than {k} {item} (it uses {k}: {rule.id})",
            provenance=Provenance(learner="symbolic"),
        )
        out.append((need, rule.id))
    return out


def _without_redundant(rules: list[Rule], selected: Sequence[Rule], buffer: Sequence[Transition], sizes: dict[str, int]) -> list[Rule]:
    """``rules`` without the selected failure rules that predict no failure the others do not: a
    requirement a cost entails (added after selection) may explain what a selected rule was chosen
    for, and a rule kept for nothing claims unseen ground for nothing (w805: "placing X fails where
    an X is on the map" beside "placing a table fails with fewer than eight iron"). The heaviest
    (see ``failures._weight``) goes first."""
    if not selected:
        return rules
    fires = fire_table(RuleSet(rules=tuple(rules)), buffer).fires
    failed = {t.id for t in buffer if not t.success}
    keep = {r.id for r in rules}
    for rule in sorted(selected, key=lambda r: (-sizes.get(r.id, 0), r.id)):
        mine = fires.get(rule.id, frozenset()) & failed
        others = set().union(*(fires[k] for k in keep if k != rule.id and k in fires))
        if mine <= others:
            keep.discard(rule.id)
    return [r for r in rules if r.id in keep]


def _displaced(prior: RuleSet, rules: Sequence[Rule], buffer: Sequence[Transition]) -> set[str]:
    """Ids of the prior's item requirements of an action (``count(T,I,N), N < K``) that no failure
    holds on its own (every failure it fires on another rule explains too) once a learnt item
    requirement of the same action stands beside them: a recipe that changed is one requirement
    put in place of another, and the old one kept on no ground of its own would forbid what the
    world allows (w3606: iron is collected with a wood pickaxe; every failure of "it needs a stone
    pickaxe" also lacked the wood pickaxe, and a fresh episode collected iron without one)."""
    prior_ids = {r.id for r in prior.rules}
    learnt = {m["action"] for r in rules if r.id not in prior_ids and (m := _NEEDS.match(r.clause))}
    old = [r for r in rules if r.id in prior_ids and (m := _NEEDS.match(r.clause)) and m["action"] in learnt]
    if not old:
        return set()
    fires = fire_table(RuleSet(rules=tuple(rules)), [t for t in buffer if t.action in learnt]).fires  # no other transition bears on them
    out: set[str] = set()
    for rule in old:
        others = set().union(*(f for rid, f in fires.items() if rid != rule.id and rid not in out))
        if fires.get(rule.id, frozenset()) <= others:
            out.add(rule.id)
    return out


def _effect_key(rule: Rule) -> tuple[str, str] | None:
    match = _EFFECT_KEY.match(rule.clause)
    return (match["action"], match["effect"]) if match else None


def _with_stats(rules: Iterable[Rule], report: CheckReport, covers: dict[str, int] | None = None) -> list[Rule]:
    stats = {r.id: r for r in report.rules}
    out = []
    for rule in rules:
        s = stats.get(rule.id)
        if s is None:
            out.append(rule)
            continue
        p = rule.provenance.model_copy(update={"support": s.support, "contradicts": s.contradicts, "covers": (covers or {}).get(rule.id, rule.provenance.covers)})
        out.append(rule.model_copy(update={"provenance": p}))
    return out


class Aligner:
    """Runs iterations over batches of transitions, keeping the buffer and the model between them."""

    def __init__(self, prior: RuleSet, config: AlignConfig | None = None, header: RuleFileHeader | None = None):
        self.prior = prior
        self.config = config or AlignConfig()
        bias = self.config.bias
        from_prior = {name: derive(prior) for name, derive in (("suspect_tools", named_requirements), ("known_stations", named_stations)) if getattr(bias, name) is None}
        if from_prior:
            self.config = replace(self.config, bias=bias.model_copy(update=from_prior))
        self.header = header or RuleFileHeader(learner="walle-asp symbolic")
        self.buffer: list[Transition] = []
        self.model = RuleSet(header=self.header, rules=prior.rules)
        self.iterations: list[IterationLog] = []
        self._prior_wrong: set[str] = set()
        self.refuted_effects: set[str] = set()
        """The prior's effect rules whose effect showed in none of at least REFUTING_SUCCESSES
        successes they fired on (a rule contradicted once may only be a chance; these are wrong)."""
        self._fires = FireCache()
        """Where the candidates fired on the buffer so far (most come back at every step)."""
        self._ids: set[str] = set()
        self._verdicts: dict[str, bool] = {}
        """The gate's word on each candidate clause so far (candidates come back at every step)."""

    def _prior_mispredicted(self, batch: Sequence[Transition], buffer_report: CheckReport) -> set[str]:
        """What the prior mispredicts of ``batch``: read off its report on the buffer (which holds the
        batch; a prediction is made transition by transition), or asked of the prior predictor."""
        if self.config.prior_predictor is None:
            ids = {t.id for t in batch}
            return {t for t in buffer_report.mispredicted if t in ids}
        predicted = self.config.prior_predictor(batch)
        return {t.id for t in batch if predicted.get(t.id, True) != t.success}

    def _ruleset(self, rules: Iterable[Rule]) -> RuleSet:
        return RuleSet(header=self.header, rules=tuple(sort_rules(rules)))

    def step(self, batch: Sequence[Transition]) -> IterationLog:
        start = time.perf_counter()
        cfg = self.config
        batch = list(batch)
        self._admit(batch)
        # 2. the current model on the new batch, before learning from it
        model_new = check([self.model], batch, explain=False) if batch else None
        self.buffer.extend(batch)
        buffer = self.buffer
        prior_report = check([self.prior], buffer, explain=False)
        prior_new = self._prior_mispredicted(batch, prior_report) if batch else None
        cover_new, prior_wrong_new = cover_rate(prior_new, model_new, batch) if batch else (None, 0)

        self.refuted_effects = {r.id for r in prior_report.rules if r.kind in ("effect", "may") and r.support == 0 and r.fires >= REFUTING_SUCCESSES}

        # 3. prior rules no transition contradicts
        survivors = _surviving(self.prior, prior_report)
        survivors += _earning(_revisions(self.prior, survivors, buffer), survivors, buffer)
        survivors += _chance_revisions(self.prior, survivors, prior_report)
        survivor_set = RuleSet(header=self.header, rules=tuple(survivors))
        base = fire_table(survivor_set, buffer)
        unheld = _unheld_alike(self.prior, survivors, prior_report, base, cfg.bias)
        if unheld:
            survivors = [r for r in survivors if r.id not in unheld]
            survivor_set = RuleSet(header=self.header, rules=tuple(survivors))
            base = fire_table(survivor_set, buffer)

        # 4. failures the survivors do not predict
        failed = frozenset(t.id for t in buffer if not t.success)
        succeeded = frozenset(t.id for t in buffer if t.success)
        deterministic_failures = frozenset(t.id for t in buffer if not t.success and not t.stochastic)
        mispredicted = deterministic_failures - base.predicted_fail
        by_id = {t.id: t for t in buffer}
        actions = sorted({by_id[t].action for t in mispredicted})

        # 5. proposals
        proposals = failure_candidates(buffer, cfg.bias, actions=actions, min_precision=cfg.min_precision) if actions else []
        llm_counts = {"tokens": 0, "proposals": 0, "valid": 0}
        if mispredicted and cfg.proposers:
            wrong = [by_id[t] for t in sorted(mispredicted)]
            right = [t for t in buffer if t.id not in mispredicted][:40]
            for name, proposer in cfg.proposers:
                extra = proposer(wrong, right, format_ruleset(survivor_set))
                proposals.extend(extra)
                stats = getattr(proposer, "last_stats", None) or {"proposals": len(extra)}
                llm_counts["proposals"] += stats.get("proposals", 0)
                llm_counts["tokens"] += stats.get("tokens", 0)
        proposals = _dedupe(proposals)

        # 6. gate, check, select
        valid = _gate(proposals, self._verdicts)
        llm_counts["valid"] = sum(1 for p in valid if (p.rule.provenance.learner or "").startswith("llm"))
        selected_rules: list[Rule] = []
        covers: dict[str, int] = {}
        result = None
        if valid and mispredicted:
            table = fire_table(RuleSet(rules=tuple(p.rule for p in valid)), buffer, cache=self._fires)
            sizes = {p.rule.id: p.size for p in valid}
            problem = SelectionProblem(
                candidates=tuple(Candidate(rid, fires, sizes[rid]) for rid, fires in sorted(table.fires.items()) if fires),
                failed=failed,
                succeeded=succeeded,
                mispredicted=mispredicted,
            )
            result = select(problem, cfg.budget, cfg.min_precision, timeout=cfg.select_timeout)
            chosen = set(result.selected)
            selected_rules = [p.rule for p in valid if p.rule.id in chosen]
            covers = {rid: len(table.fires[rid] & mispredicted) for rid in chosen}

        # effects: learned where the surviving prior says nothing about that action and effect
        effect_rules: list[Rule] = []
        if cfg.learn_effects:
            known = {k for r in survivors if (k := _effect_key(r))}
            fresh = [p.rule for p in effect_candidates(buffer, cfg.bias) if _effect_key(p.rule) not in known]
            fresh = [p.rule for p in _gate([Proposal(r, 0, 0) for r in fresh], self._verdicts)]
            if fresh:
                report = check([self._ruleset(survivors + selected_rules), RuleSet(rules=tuple(fresh))], buffer, explain=False)
                bad = {r.id for r in report.rules if r.contradicts or r.refuted}
                effect_rules = [r for r in fresh if r.id not in bad]

        # 7. the new model. An effect rule of the prior guarded by "not failed(T)" may only now fire
        # (a failure rule that hid it was refuted): effect rules are judged again in the new model.
        rules = survivors + selected_rules + effect_rules
        entailed = _entailed_needs(rules)
        if entailed:
            report = check([self._ruleset(rules), RuleSet(rules=tuple(need for need, _ in entailed))], buffer, explain=False)
            refuted = {r.id for r in report.rules if r.contradicts or r.refuted}
            entailed = [(need, cost) for need, cost in entailed if need.id not in refuted]
            rules += [need for need, _ in entailed]
            rules = _without_redundant(rules, selected_rules, buffer, {p.rule.id: p.size for p in valid})
        displaced = _displaced(self.prior, rules, buffer)
        if displaced:
            rules = [r for r in rules if r.id not in displaced]
            survivors = [r for r in survivors if r.id not in displaced]
        final_report = check([self._ruleset(rules)], buffer, explain=False)
        wrong = {r.id for r in final_report.rules if (r.contradicts or r.refuted) and r.kind in ("effect", "may")}
        wrong |= {need.id for need, cost in entailed if cost in wrong}  # a requirement goes with its refuted cost
        if wrong:
            rules = [r for r in rules if r.id not in wrong]
            survivors = [r for r in survivors if r.id not in wrong]
            final_report = check([self._ruleset(rules)], buffer, explain=False)
        self.model = self._ruleset(_with_stats(rules, final_report, covers))
        self._prior_wrong |= prior_new or set()
        cover_buffer, _ = cover_rate(self._prior_wrong if cfg.prior_predictor else prior_report, final_report, buffer)
        entry = IterationLog(
            iteration=len(self.iterations) + 1,
            new_transitions=len(batch),
            buffer=len(buffer),
            prior_mispredicted_new=prior_wrong_new,
            cover_rate_new=cover_new,
            accuracy_new=model_new.accuracy if model_new else None,
            accuracy_buffer=final_report.accuracy,
            cover_rate_buffer=cover_buffer,
            mispredicted_buffer=len(mispredicted),
            candidates=len(proposals),
            valid_candidates=len(valid),
            selected=len(selected_rules),
            covered=result.covered if result else 0,
            optimal=result.optimal if result else True,
            rules_kept=sum(1 for r in rules if r.kind != "aux"),
            prior_rules_kept=sum(1 for r in survivors if r.kind != "aux"),
            effect_rules=len(effect_rules),
            seconds=round(time.perf_counter() - start, 3),
            llm_tokens=llm_counts["tokens"],
            llm_proposals=llm_counts["proposals"],
            llm_valid=llm_counts["valid"],
        )
        self.iterations.append(entry)
        log.info("iteration %d: %s", entry.iteration, entry.model_dump())
        return entry

    def _admit(self, batch: Sequence[Transition]) -> None:
        """Transition ids name transitions in fire tables and the cache: each may come only once."""
        fresh: set[str] = set()
        for t in batch:
            if t.id in self._ids or t.id in fresh:
                raise RecordError(f"transition id {t.id!r} given to the aligner twice (ids must be unique across batches)")
            fresh.add(t.id)
        self._ids |= fresh

    def should_stop(self) -> bool:
        patience = self.config.patience
        if not patience or len(self.iterations) <= patience:
            return False
        recent = [i.cover_rate_new for i in self.iterations[-patience - 1 :]]
        if any(r is None for r in recent):
            return False
        return max(recent[1:]) <= recent[0]

    def result(self) -> AlignmentResult:
        return AlignmentResult(self.model, list(self.iterations), list(self.buffer))


def _dedupe(proposals: Iterable[Proposal]) -> list[Proposal]:
    seen: dict[str, Proposal] = {}
    for p in proposals:
        seen.setdefault(p.rule.id, p)
    return list(seen.values())


def _gate(proposals: Sequence[Proposal], verdicts: dict[str, bool] | None = None) -> list[Proposal]:
    """The gate for every proposal: invalid ones are dropped (each one alone, with its message logged).
    ``verdicts``: the gate's word on clauses met before (a clause passes or fails alone), kept
    between calls; only clauses it has not judged are gated."""
    if verdicts is not None:
        fresh = [p for p in proposals if p.rule.clause not in verdicts]
        passed = {p.rule.clause for p in _gate(fresh)}
        verdicts.update((p.rule.clause, p.rule.clause in passed) for p in fresh)
        return [p for p in proposals if verdicts[p.rule.clause]]
    if not proposals:
        return []
    try:
        gate_text("\n".join(p.rule.clause for p in proposals) + "\n", "<candidates>")
        return list(proposals)
    except RuleFileError:
        pass
    kept = []
    for p in proposals:
        try:
            gate_text(p.rule.clause + "\n", f"<candidate {p.rule.id}>")
            kept.append(p)
        except RuleFileError as exc:
            log.info("candidate %s rejected by the gate: %s", p.rule.id, exc)
    return kept


def align(batches: Iterable[Sequence[Transition]], prior: RuleSet, config: AlignConfig | None = None, header: RuleFileHeader | None = None, on_iteration: Callable[[IterationLog], None] | None = None) -> AlignmentResult:
    aligner = Aligner(prior, config, header)
    for batch in batches:
        entry = aligner.step(batch)
        if on_iteration:
            on_iteration(entry)
        if aligner.should_stop():
            break
    return aligner.result()
