"""Rules against transitions: which rule fires where, and what that says about each rule.

Everything is computed by clingo with ``encodings/base.lp`` and ``encodings/consistency.lp``;
Python assembles the facts and reads back counts. A transition is predicted to fail iff some
``fails(R, T)`` holds. *Support*: a failure rule fires on a failed transition; *contradiction*: it
fires on a successful one. For effect rules, support is an effect observed as predicted and a
contradiction a successful transition without the predicted effect.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import math

import clingo
import clingo.ast as A

from .facts import asp_string, items_of, transition_facts
from .glosses import chance_of
from .situations import Situations, body_predicates, group
from .records import CheckReport, Explanation, RuleSet, RuleStats, Transition
from .resources import encoding
from .rulefile import program_text, referenced_items
from .solver import Session, Source, parse_ast

_VOCABULARY_ATOMS = {("holds", 2), ("occurs", 2), ("count", 3)}
_OTHER_RULES_CONCLUSIONS = {("fails", 2), ("failed", 1)}


def evidence_needed(probability: float) -> int:
    """Successes without the effect that refute a chance rule of this probability: (1-p)^N < 1%."""
    p = min(max(probability, 0.01), 0.99)
    return max(3, math.ceil(math.log(0.01) / math.log(1 - p)))


def _rule_facts(rulesets: Sequence[RuleSet]) -> str:
    kinds = {"fail": "rule", "effect": "effect_rule", "may": "may_rule"}
    lines = [f"{kinds[r.kind]}({r.id}).\n" for rs in rulesets for r in rs.rules if r.kind in kinds]
    for rs in rulesets:
        for r in rs.rules:
            if r.kind == "may" and (p := chance_of(r.gloss)) is not None:
                lines.append(f"evidence({r.id},{evidence_needed(p)}).\n")
    return "".join(lines)


def _items(rulesets: Sequence[RuleSet], transitions: Sequence[Transition]) -> set[str]:
    named, open_item = referenced_items(rulesets)
    return named | items_of(transitions) if open_item else named


def _needs_after(rulesets: Sequence[RuleSet]) -> bool:
    return any(r.kind in ("effect", "may") for rs in rulesets for r in rs.rules)


def _session(rulesets: Sequence[RuleSet], transitions: Sequence[Transition], *extra: Source) -> tuple[Session, Situations]:
    """A grounded-to-be program over the situation classes of ``transitions``."""
    situations = group(rulesets, transitions)
    session = Session()
    session.add(Source.from_file(encoding("base.lp")))
    for s in extra:
        session.add(s)
    session.add(Source("<rules>", program_text(rulesets)))
    items = "".join(f"item({i}).\n" for i in sorted(_items(rulesets, transitions)))
    session.add(Source("<rule ids>", _rule_facts(rulesets) + items))
    session.add(Source("<transitions>", situations.facts()))
    return session, situations


@dataclass(frozen=True)
class FireTable:
    """For each failure rule, the transitions it fires on; and the transitions predicted to fail."""

    fires: dict[str, frozenset[str]]
    predicted_fail: frozenset[str]


def _fired(model, situations: Situations) -> dict[str, set[str]]:
    """For each rule, the transitions of the classes it owns and fires on."""
    fires: dict[str, set[str]] = {}
    for sym in model:
        if sym.name == "fires":
            fires.setdefault(sym.arguments[0].name, set()).update(situations.classes[sym.arguments[1].number].members)
    return fires


def fire_table(rulesets: RuleSet | Sequence[RuleSet], transitions: Sequence[Transition], *, timeout: float = 120.0, cache: "FireCache | None" = None) -> FireTable:
    """``cache``: what earlier tables found, for rules that fire or not whatever else is in the
    program (see :class:`FireCache`); other rule sets are grounded whole, as without one."""
    rulesets = [rulesets] if isinstance(rulesets, RuleSet) else list(rulesets)
    if cache is not None and FireCache.applies(rulesets):
        return cache.table(rulesets, transitions, timeout)
    return _fire_table(rulesets, transitions, timeout)


def _fire_table(rulesets: list[RuleSet], transitions: Sequence[Transition], timeout: float) -> FireTable:
    session, situations = _session(rulesets, transitions, Source("<show>", "fires(R,T) :- fails(R,T), own(R,T).\n#show fires/2.\n"))
    session.ground()
    fired = _fired(session.solve(timeout=timeout).model, situations)
    fires = {r.id: frozenset(fired.get(r.id, ())) for rs in rulesets for r in rs.rules if r.kind == "fail"}
    predicted = frozenset(t for s in fires.values() for t in s)
    return FireTable(fires, predicted)


@dataclass
class FireCache:
    """Where failure rules fired, kept across the fire tables of a buffer that only grows (an
    aligner's): a rule met again is grounded only on the transitions it has not yet been evaluated
    on. Sound for a rule set of failure rules alone that read no rule's conclusions (``fails/2``,
    ``failed/1``): each then fires on a transition or not whatever else is in the program. A
    transition id must name the same transition in every call."""

    done: dict[str, tuple[frozenset[str], frozenset[str]]] = field(default_factory=dict)
    """Per clause: the ids of the transitions it was evaluated on, and of those it fired on."""

    @staticmethod
    def applies(rulesets: Sequence[RuleSet]) -> bool:
        return all(r.kind == "fail" and not body_predicates(r) & _OTHER_RULES_CONCLUSIONS for rs in rulesets for r in rs.rules)

    def table(self, rulesets: Sequence[RuleSet], transitions: Sequence[Transition], timeout: float) -> FireTable:
        ids = frozenset(t.id for t in transitions)
        rules = [r for rs in rulesets for r in rs.rules]
        pending: dict[frozenset[str], list] = {}
        for rule in rules:
            evaluated = self.done.get(rule.clause, (frozenset(), frozenset()))[0]
            missing = ids - evaluated
            if missing:
                pending.setdefault(missing, []).append(rule)
        for missing, group_rules in pending.items():
            part = _fire_table([RuleSet(rules=tuple(group_rules))], [t for t in transitions if t.id in missing], timeout)
            merged: dict[int, tuple[frozenset[str], frozenset[str]]] = {}  # rules evaluated alike share one set
            for rule in group_rules:
                evaluated, fired = self.done.get(rule.clause, (frozenset(), frozenset()))
                _, union = merged.setdefault(id(evaluated), (evaluated, evaluated | missing))
                self.done[rule.clause] = (union, fired | part.fires[rule.id])
        fires = {r.id: self.done[r.clause][1] & ids for r in rules}
        return FireTable(fires, frozenset(t for s in fires.values() for t in s))


def _ratio(a: int, b: int) -> float | None:
    return a / b if b else None


def check(rulesets: Sequence[RuleSet], transitions: Sequence[Transition], *, timeout: float = 120.0, explain: bool = True) -> CheckReport:
    """Count fires, support and contradictions per rule, and score failure prediction."""
    session, situations = _session(rulesets, transitions, Source.from_file(encoding("consistency.lp")))
    session.ground()
    model = session.solve(timeout=timeout).model
    stats: dict[str, tuple[int, int, int]] = {}
    examples: dict[str, str] = {}
    refuted: set[str] = set()
    for sym in model:
        if sym.name == "stat":
            stats[sym.arguments[0].name] = tuple(a.number for a in sym.arguments[1:])
        elif sym.name == "refuted":
            refuted.add(sym.arguments[0].name)
        elif sym.name == "example":
            examples[sym.arguments[0].name] = min(situations.classes[sym.arguments[1].number].members_ok)
    fail_ids = {r.id for rs in rulesets for r in rs.rules if r.kind == "fail"}
    predicted_fail = {t for rid, members in _fired(model, situations).items() if rid in fail_ids for t in members}
    tp = fp = tn = fn = 0
    mispredicted = []
    for t in transitions:
        predicted = t.id in predicted_fail
        if predicted and not t.success:
            tp += 1
        elif predicted:
            fp += 1
            mispredicted.append(t.id)
        elif t.success:
            tn += 1
        else:
            fn += 1
            mispredicted.append(t.id)
    rule_stats = []
    for rs in rulesets:
        for r in rs.rules:
            if r.kind == "aux":
                continue
            f, s, c = stats.get(r.id, (0, 0, 0))
            rule_stats.append(RuleStats(id=r.id, kind=r.kind, fires=f, support=s, contradicts=c, refuted=r.id in refuted, path=rs.path))
    mispredicted.sort()
    wrong = set(mispredicted)
    deterministic = [t for t in transitions if not t.stochastic]
    det_right = sum(1 for t in deterministic if t.id not in wrong)
    explanations = explain_examples(rulesets, transitions, examples) if explain and examples else ()
    n = len(transitions)
    return CheckReport(
        ok=not any(r.contradicts for r in rule_stats),
        rules=tuple(rule_stats),
        transitions=n,
        deterministic=len(deterministic),
        accuracy=_ratio(tp + tn, n),
        accuracy_deterministic=_ratio(det_right, len(deterministic)),
        precision=_ratio(tp, tp + fp),
        recall=_ratio(tp, tp + fn),
        true_positive=tp,
        false_positive=fp,
        true_negative=tn,
        false_negative=fn,
        mispredicted=tuple(mispredicted),
        explanations=tuple(explanations),
        files=tuple(rs.path for rs in rulesets if rs.path),
    )


def _why_rules(rulesets: Sequence[RuleSet]) -> str:
    """Each failure or effect rule again, deriving ``why(R, T, Atom)`` for each positive vocabulary atom
    of its body and ``why_not(R, T, "literal")`` for its negative literals."""
    out: list[str] = []
    for rs in rulesets:
        for rule in rs.rules:
            out.append(rule.clause)
            if rule.kind not in ("fail", "effect"):
                continue

            def visit(stm: A.AST, rule=rule) -> None:
                if stm.ast_type != A.ASTType.Rule:
                    return
                t_var = str(stm.head.atom.symbol.arguments[1])
                body = ", ".join(str(b) for b in stm.body) if not any(b.ast_type == A.ASTType.ConditionalLiteral for b in stm.body) else "; ".join(str(b) for b in stm.body)
                for lit in stm.body:
                    if lit.ast_type != A.ASTType.Literal or lit.atom.ast_type != A.ASTType.SymbolicAtom:
                        continue
                    sym = lit.atom.symbol
                    if sym.ast_type != A.ASTType.Function or (sym.name, len(sym.arguments)) not in _VOCABULARY_ATOMS:
                        continue
                    if lit.sign == A.Sign.NoSign:
                        out.append(f"why({rule.id},{t_var},{sym}) :- {body}.")
                    else:
                        out.append(f"why_not({rule.id},{t_var},{asp_string(str(lit))}) :- {body}.")

            parse_ast(Source(rule.id, rule.clause), visit)
    return "\n".join(out) + "\n#show why/3.\n#show why_not/3.\n"


def _fact_text(atom: clingo.Symbol) -> str:
    if atom.name == "holds":
        return str(atom.arguments[1])
    if atom.name == "occurs":
        return f"action {atom.arguments[1]}"
    return f"count({atom.arguments[1]},{atom.arguments[2]})"


def explain_examples(rulesets: Sequence[RuleSet], transitions: Sequence[Transition], examples: dict[str, str]) -> list[Explanation]:
    """For each rule, the facts of transition ``examples[rule]`` that made it fire."""
    wanted = {t.id: t for t in transitions if t.id in set(examples.values())}
    session = Session()
    session.add(Source.from_file(encoding("base.lp")))
    session.add(Source("<why>", _why_rules(rulesets)))
    facts = transition_facts(wanted.values(), outcome=False, items=_items(rulesets, list(wanted.values())))
    session.add(Source("<transitions>", facts))
    session.ground()
    model = session.solve(timeout=60).model
    found: dict[tuple[str, str], set[str]] = {}
    for sym in model:
        key = (sym.arguments[0].name, sym.arguments[1].string)
        text = _fact_text(sym.arguments[2]) if sym.name == "why" else sym.arguments[2].string
        found.setdefault(key, set()).add(text)
    return [Explanation(rule=r, transition=t, facts=tuple(sorted(found.get((r, t), ())))) for r, t in sorted(examples.items())]
