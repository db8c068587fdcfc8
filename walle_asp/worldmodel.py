"""The world model: rules (and a knowledge graph) that judge actions and plans before they run.

    model = WorldModel([load_rules("learned.lp")], kg=kg)
    model.check(state, "place(table)")      # Judgement(ok=False, rules=("r_place_table_lacks_diamond_2",),
                                            #   missing=(Requirement(kind="count", ...),), words=...)
    model.predict(state, "collect(tree)")   # the next state, as facts
    model.verify(state, plan)               # PlanReport: first failing step (1-based), its rule, ...

One grounded one-step program (``encodings/plan.lp`` with horizon 1, the rules and an explanation
of each rule) is reused for every call: the state and the action are externals over a universe of
fluents and actions, left free and fixed for each solve by assumptions (one array for the whole
state), so a check is one solve, not a grounding, and a plan of n steps is n solves, each on the
state the last predicted. A state or action
outside the universe grows it, and the programs are grounded again.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import clingo
import clingo.ast as A

from .facts import asp_string
from .records import RuleSet
from .resources import encoding
from .rulefile import program_text, referenced_items
from .solver import Session, Source, parse_ast
from .terms import canonical_term

log = logging.getLogger(__name__)

_OPS = {
    A.ComparisonOperator.LessThan: "<",
    A.ComparisonOperator.LessEqual: "<=",
    A.ComparisonOperator.GreaterThan: ">",
    A.ComparisonOperator.GreaterEqual: ">=",
    A.ComparisonOperator.Equal: "=",
    A.ComparisonOperator.NotEqual: "!=",
}
_FLIP = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "=", "!=": "!="}


@dataclass(frozen=True)
class Requirement:
    """A condition a failing step lacks: ``count`` (item at least/at most), ``need`` (a fluent that
    must hold), ``avoid`` (a fluent that must not), or ``impossible`` (the rule has no condition)."""

    kind: str
    subject: str = ""
    amount: int | None = None
    have: int | None = None
    rule: str = ""

    def fact(self) -> str:
        if self.kind == "count":
            return f"has({self.subject},{self.amount})" if self.amount and self.amount > 0 else f"not has({self.subject},_)"
        if self.kind == "at_most":
            return f"at most {self.amount} {self.subject}"
        if self.kind == "need":
            return self.subject
        if self.kind == "avoid":
            return f"not {self.subject}"
        return "impossible"

    def words(self) -> str:
        if self.kind == "count":
            return f"{self.amount} {self.subject} (have {self.have or 0})"
        if self.kind == "at_most":
            return f"at most {self.amount} {self.subject} (have {self.have})"
        if self.kind == "need":
            return self.subject
        if self.kind == "avoid":
            return f"not {self.subject}"
        return f"nothing: {self.rule} says this action always fails"

    def as_dict(self) -> dict:
        return {"kind": self.kind, "subject": self.subject, "amount": self.amount, "have": self.have, "rule": self.rule, "fact": self.fact(), "words": self.words()}


@dataclass(frozen=True)
class Judgement:
    ok: bool
    rules: tuple[str, ...] = ()
    missing: tuple[Requirement, ...] = ()
    hints: tuple[str, ...] = ()

    def feedback(self, action: str) -> str:
        if self.ok:
            return f"{action}: predicted to succeed"
        parts = [f"{action} is predicted to fail ({', '.join(self.rules)})"]
        if self.missing:
            parts.append("missing: " + "; ".join(r.words() for r in self.missing))
        parts.extend(self.hints)
        return ". ".join(parts)


@dataclass(frozen=True)
class PlanReport:
    ok: bool
    failed_step: int | None
    rule: str | None
    rules: tuple[str, ...]
    missing: tuple[Requirement, ...]
    states: tuple[tuple[str, ...], ...]
    hints: tuple[str, ...] = ()

    def as_dict(self) -> dict:
        return {
            "ok": self.ok,
            "failed_step": self.failed_step,
            "rule": self.rule,
            "rules": list(self.rules),
            "missing": [r.fact() for r in self.missing],
            "missing_detail": [r.as_dict() for r in self.missing],
            "hints": list(self.hints),
            "states": [list(s) for s in self.states],
        }


def _explanation_rules(rulesets: Sequence[RuleSet]) -> str:
    """For each failure rule: why(R,T,X) for what made it fire, X one of ``holds(T,F)``,
    ``count_cmp(I,N,Op,K)`` (a count and its comparison), ``missing(F)`` (a negated fluent)."""
    out: list[str] = []
    for rs in rulesets:
        for rule in rs.rules:
            if rule.kind != "fail":
                continue

            def visit(stm: A.AST, rule=rule) -> None:
                if stm.ast_type != A.ASTType.Rule:
                    return
                t = str(stm.head.atom.symbol.arguments[1])
                conditional = any(b.ast_type == A.ASTType.ConditionalLiteral for b in stm.body)
                body = ("; " if conditional else ", ").join(str(b) for b in stm.body)
                counts: dict[str, str] = {}
                for lit in stm.body:
                    if lit.ast_type == A.ASTType.Literal and lit.atom.ast_type == A.ASTType.SymbolicAtom:
                        sym = lit.atom.symbol
                        if sym.ast_type == A.ASTType.Function and sym.name == "count" and len(sym.arguments) == 3 and lit.sign == A.Sign.NoSign:
                            if sym.arguments[2].ast_type == A.ASTType.Variable:
                                counts[sym.arguments[2].name] = str(sym.arguments[1])
                conditions = 0
                for lit in stm.body:
                    if lit.ast_type != A.ASTType.Literal:
                        continue
                    atom = lit.atom
                    if atom.ast_type == A.ASTType.Comparison and len(atom.guards) == 1:
                        left, op, right = atom.term, _OPS[atom.guards[0].comparison], atom.guards[0].term
                        if left.ast_type == A.ASTType.Variable and left.name in counts:
                            out.append(f'why({rule.id},{t},count_cmp({counts[left.name]},{left},"{op}",{right})) :- {body}.')
                            conditions += 1
                        elif right.ast_type == A.ASTType.Variable and right.name in counts:
                            out.append(f'why({rule.id},{t},count_cmp({counts[right.name]},{right},"{_FLIP[op]}",{left})) :- {body}.')
                            conditions += 1
                        continue
                    if atom.ast_type != A.ASTType.SymbolicAtom or atom.symbol.ast_type != A.ASTType.Function:
                        continue
                    sym = atom.symbol
                    if sym.name == "holds" and len(sym.arguments) == 2:
                        fluent = sym.arguments[1]
                        anonymous = any(n == "_" for n in str(fluent).replace("(", " ").replace(")", " ").replace(",", " ").split())
                        if lit.sign == A.Sign.NoSign:
                            out.append(f"why({rule.id},{t},holds({fluent})) :- {body}.")
                        elif not anonymous:
                            out.append(f"why({rule.id},{t},missing({fluent})) :- {body}.")
                        else:
                            out.append(f"why({rule.id},{t},missing_text({asp_string(str(fluent))})) :- {body}.")
                        conditions += 1
                    elif sym.name == "count" and lit.sign == A.Sign.NoSign and sym.arguments[2].ast_type != A.ASTType.Variable:
                        out.append(f'why({rule.id},{t},count_cmp({sym.arguments[1]},{sym.arguments[2]},"=",{sym.arguments[2]})) :- {body}.')
                        conditions += 1
                if conditions == 0:
                    out.append(f"why({rule.id},{t},always) :- {body}.")

            parse_ast(Source(rule.id, rule.clause), visit)
    out.append("#show why(R,T,X) : why(R,T,X), first_failure(T).")
    return "\n".join(out) + "\n"


def _requirements(rule: str, reasons: Iterable[clingo.Symbol]) -> list[Requirement]:
    out = []
    for x in reasons:
        if x.name == "count_cmp":
            item, have, op, k = str(x.arguments[0]), x.arguments[1].number, x.arguments[2].string, x.arguments[3].number
            need = {"<": ("count", k), "<=": ("count", k + 1), ">=": ("at_most", k - 1), ">": ("at_most", k), "=": ("count", k + 1), "!=": ("count", k)}[op]
            out.append(Requirement(need[0], item, need[1], have, rule))
        elif x.name == "holds":
            out.append(Requirement("avoid", str(x.arguments[0]), rule=rule))
        elif x.name == "missing":
            out.append(Requirement("need", str(x.arguments[0]), rule=rule))
        elif x.name == "missing_text":
            out.append(Requirement("need", x.arguments[0].string, rule=rule))
        elif x.name == "always":
            out.append(Requirement("impossible", rule=rule))
    return sorted(set(out), key=lambda r: (r.kind, r.subject, r.amount or 0))


def _effect_items(rulesets: Sequence[RuleSet]) -> set[str]:
    """Items that effect and chance rules gain or lose."""
    out = set()
    for rs in rulesets:
        for rule in rs.rules:
            if rule.kind in ("effect", "may"):
                for kind in ("gained(", "lost("):
                    at = rule.clause.find(kind)
                    if at >= 0:
                        out.add(rule.clause[at + len(kind):].split(",", 1)[0])
    return out


def _has_variable(node: A.AST) -> bool:
    if node.ast_type == A.ASTType.Variable:
        return True
    for key in node.child_keys:
        child = getattr(node, key)
        children = [child] if isinstance(child, A.AST) else (child or [])
        if any(isinstance(c, A.AST) and _has_variable(c) for c in children):
            return True
    return False


def _effect_fluents(rulesets: Sequence[RuleSet]) -> set[str]:
    """Ground fluents that effect and chance rules make true: they belong to the universe."""
    out = set()
    for rs in rulesets:
        for rule in rs.rules:
            if rule.kind in ("effect", "may"):
                def visit(stm: A.AST) -> None:
                    if stm.ast_type == A.ASTType.Rule:
                        effect = stm.head.atom.symbol.arguments[2]
                        if effect.ast_type == A.ASTType.Function and effect.name == "becomes" and len(effect.arguments) == 1:
                            fluent = effect.arguments[0]
                            if not _has_variable(fluent):
                                out.add(canonical_term(str(fluent)))
                parse_ast(Source(rule.id, rule.clause), visit)
    return out


@dataclass
class _Grounded:
    session: Session
    init: dict[str, int]
    plan: dict[tuple[str, int], int]
    horizon: int
    externals: list[int] = field(default_factory=list)


@dataclass
class WorldModel:
    """Rules (plus an optional knowledge graph for hints) as a judge of actions and plans."""

    rulesets: Sequence[RuleSet]
    kg: object | None = None
    functional: tuple[str, ...] = ("facing", "on")
    max_count: int = 9
    fluents: set[str] = field(default_factory=set)
    actions: set[str] = field(default_factory=set)
    _grounded: dict[int, _Grounded] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        self._last_effects: list[tuple[str, str, str]] = []
        self.rulesets = list(self.rulesets)
        self._rules_text = program_text(self.rulesets)
        self._why_text = _explanation_rules(self.rulesets)
        named, _ = referenced_items(self.rulesets)
        self._rule_items = named | _effect_items(self.rulesets)
        self.fluents |= _effect_fluents(self.rulesets)

    # ------------------------------------------------------------- universe and grounding

    def _grow(self, state: Iterable[str], actions: Iterable[str]) -> None:
        """Add unseen fluents and actions to the universe (and ground again). A count of an item is
        added with every count up to ``max_count``, so later counts of it need no new grounding."""
        new_f = set(state) - self.fluents
        new_a = set(actions) - self.actions
        if new_f or new_a:
            for f in new_f:
                f = canonical_term(f)
                self.fluents.add(f)
                if f.startswith("has(") and "," in f:
                    item = f[4:].split(",", 1)[0]
                    self.fluents.update(f"has({item},{n})" for n in range(1, self.max_count + 1))
            self.actions |= {canonical_term(a) for a in new_a}
            self._grounded.clear()

    def _universe(self) -> str:
        items = {f[4:].split(",", 1)[0] for f in self.fluents if f.startswith("has(")} | self._rule_items
        lines = [f"item({i})." for i in sorted(items)]
        lines += [f"kind({name}(X),{name}) :- state({name}(X),_)." for name in self.functional]
        for f in sorted(self.fluents):
            lines.append(f"fluent({f}).")
        for i in sorted(items):
            lines.extend(f"fluent(has({i},{n}))." for n in range(1, self.max_count + 1) if f"has({i},{n})" not in self.fluents)
        lines += [f"action({a})." for a in sorted(self.actions)]
        lines.append("#external init(F) : fluent(F).")
        lines.append("#external plan(A,T) : action(A), time(T).")
        return "\n".join(lines) + "\n"

    def _program(self, horizon: int) -> _Grounded:
        g = self._grounded.get(horizon)
        if g is not None:
            return g
        session = Session(["-c", f"horizon={horizon}", "-c", f"max_count={self.max_count}", "-c", "show_states=0"])
        session.add(Source.from_file(encoding("base.lp")))
        session.add(Source.from_file(encoding("plan.lp")))
        session.add(Source("<rules>", self._rules_text))
        session.add(Source("<explanations>", self._why_text))
        shows = "#show next(F) : state(F,2).\n#show effect_at(R,E) : effect(R,1,E).\n#show chance_at(R,E) : may(R,1,E).\n"
        session.add(Source("<universe>", self._universe() + shows))
        session.ground()
        atoms = session.control.symbolic_atoms
        init = {}
        plan = {}
        for sa in atoms.by_signature("init", 1):
            init[str(sa.symbol.arguments[0])] = sa.literal
        for sa in atoms.by_signature("plan", 2):
            plan[(str(sa.symbol.arguments[0]), sa.symbol.arguments[1].number)] = sa.literal
        externals = sorted(set(init.values()) | set(plan.values()))
        for lit in externals:
            session.control.assign_external(lit, None)
        g = self._grounded[horizon] = _Grounded(session, init, plan, horizon, externals)
        log.debug("world model grounded for horizon %d: %d fluents, %d actions", horizon, len(init), len(self.actions))
        return g

    # ------------------------------------------------------------- the judge

    def _step(self, state: Iterable[str], action: str) -> tuple[bool, list[str], list[str], dict[str, list[clingo.Symbol]]]:
        """One step: (ok, next state, failing rules, reasons per rule). ``state`` is canonical."""
        g = self._program(1)
        true = {g.init[f] for f in state if f in g.init}
        true.add(g.plan[(action, 1)])
        nxt: list[str] = []
        rules: list[str] = []
        reasons: dict[str, list[clingo.Symbol]] = {}
        self._last_effects = []
        for sym in g.session.solve(assumptions=[lit if lit in true else -lit for lit in g.externals]).model:
            text = str(sym)
            if text.startswith("next("):
                nxt.append(text[5:-1])
            elif text.startswith("fail_at("):
                rules.append(text[8:].rsplit(",", 1)[0])
            elif text.startswith("why("):
                reasons.setdefault(sym.arguments[0].name, []).append(sym.arguments[2])
            elif text.startswith(("effect_at(", "chance_at(")):
                self._last_effects.append((sym.arguments[0].name, "effect" if text[0] == "e" else "may", str(sym.arguments[1])))
        return not rules, sorted(nxt), sorted(rules), reasons

    def effects(self, state: Sequence[str], action: str) -> list[tuple[str, str, str]]:
        """(rule id, ``effect`` or ``may``, effect term) predicted for ``action`` in ``state``."""
        current = sorted({canonical_term(f) for f in state})
        action = canonical_term(action)
        self._grow(current, [action])
        self._last_effects = []
        self._step(current, action)
        return sorted(self._last_effects)

    def verify(self, state: Sequence[str], plan: Sequence[str]) -> PlanReport:
        """Check each step in the state the earlier ones are predicted to leave.

        Each step is one solve of the grounded one-step program, the predicted state carried to
        the next.
        """
        current = sorted({canonical_term(f) for f in state})
        plan = [canonical_term(a) for a in plan]
        self._grow(current, plan)
        states = [tuple(current)]
        for t, action in enumerate(plan, start=1):
            ok, nxt, rules, reasons = self._step(current, action)
            if not ok:
                missing = [req for rule in rules for req in _requirements(rule, reasons.get(rule, ()))]
                return PlanReport(False, t, rules[0] if rules else None, tuple(rules), tuple(missing), tuple(states), tuple(self.hints(missing)))
            current = nxt
            self._grow(current, ())
            states.append(tuple(current))
        return PlanReport(True, None, None, (), (), tuple(states))

    def check(self, state: Sequence[str], action: str) -> Judgement:
        report = self.verify(state, [action])
        return Judgement(report.ok, report.rules, report.missing, report.hints)

    def predict(self, state: Sequence[str], action: str) -> tuple[str, ...] | None:
        """The predicted next state, or None when the action is predicted to fail."""
        report = self.verify(state, [action])
        return report.states[-1] if report.ok else None

    def hints(self, missing: Iterable[Requirement]) -> list[str]:
        """From the knowledge graph: how to meet each missing condition."""
        if self.kg is None:
            return []
        out = []
        for r in missing:
            if r.kind == "count":
                producers = self.kg.producers(r.subject)
                if producers:
                    ways = ", ".join(f"{a}" + (f" (p {p:.2f})" if p is not None else "") for a, _, p in producers)
                    out.append(f"{r.subject}: {ways} produces it here")
            elif r.kind == "need" and r.subject.startswith("near("):
                thing = r.subject[5:-1]
                producers = [u for u, v, d in self.kg.edges() if d["kind"] == "produces" and v == thing]
                place = f"place({thing})"
                if self.kg.graph.has_node(place) or producers:
                    out.append(f"{thing}: {place} makes one nearby")
        return out
