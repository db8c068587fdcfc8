"""Situation classes: transitions that no loaded rule can tell apart, grounded once.

clingo's parser costs about a microsecond per token here, so a hundred thousand transitions of
fifteen facts each take longer to read than to ground. But a rule can only see what its body
asks about. For a given set of rules, each transition is projected onto

* the facts that unify with some ``holds(T, P)`` pattern of a rule that can apply to its action
  (a rule applies when one of its ``occurs(T, P)`` patterns unifies with the action, or it has none);
* the ``has(I, N)`` facts of the items such rules count, where a count that is only compared with
  integer constants (``count(T, wood, N), N < 2``) is replaced by the least value of its interval
  between the thresholds, which keeps every comparison's truth;

and transitions with the same action and projection form one class, weighted by how many of its
members succeeded and failed. The projection is sound: a rule fires on a class exactly when it
fires on each member. Rules with effects read the state after the action, so transitions their
patterns can apply to keep their full facts and are only merged when identical.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import clingo
import clingo.ast as A

from .facts import asp_string
from .records import RuleSet, Transition
from .solver import Source, parse_ast

_COMPARISONS = {
    A.ComparisonOperator.LessThan: "<",
    A.ComparisonOperator.LessEqual: "<=",
    A.ComparisonOperator.GreaterThan: ">",
    A.ComparisonOperator.GreaterEqual: ">=",
    A.ComparisonOperator.Equal: "=",
    A.ComparisonOperator.NotEqual: "!=",
}
_FLIP = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "=", "!=": "!="}


def _cuts(op: str, k: int) -> set[int]:
    """Values where the truth of ``N op k`` can change, as the first value of a new interval."""
    return {"<": {k}, ">=": {k}, "<=": {k + 1}, ">": {k + 1}, "=": {k, k + 1}, "!=": {k, k + 1}}[op]


def _walk(node: A.AST):
    yield node
    for key in node.child_keys:
        child = getattr(node, key)
        if isinstance(child, A.AST):
            yield from _walk(child)
        elif child is not None:
            for item in child:
                if isinstance(item, A.AST):
                    yield from _walk(item)


def _atoms(node: A.AST, name: str, arity: int) -> list[A.AST]:
    out = []
    for n in _walk(node):
        if n.ast_type == A.ASTType.SymbolicAtom and n.symbol.ast_type == A.ASTType.Function:
            if n.symbol.name == name and len(n.symbol.arguments) == arity:
                out.append(n.symbol)
    return out


def _int(term: A.AST) -> int | None:
    if term.ast_type == A.ASTType.SymbolicTerm and term.symbol.type == clingo.SymbolType.Number:
        return term.symbol.number
    if term.ast_type == A.ASTType.UnaryOperation and term.operator_type == A.UnaryOperator.Minus:
        inner = _int(term.argument)
        return None if inner is None else -inner
    return None


def matches(pattern: A.AST, symbol: clingo.Symbol) -> bool:
    """Could ``pattern`` (a term of a rule body) unify with the ground ``symbol``? Conservative: yes
    when unsure."""
    kind = pattern.ast_type
    if kind == A.ASTType.Variable:
        return True
    if kind == A.ASTType.SymbolicTerm:
        return pattern.symbol == symbol
    if kind == A.ASTType.Function:
        if pattern.external or symbol.type != clingo.SymbolType.Function:
            return pattern.external
        if pattern.name != symbol.name or len(pattern.arguments) != len(symbol.arguments):
            return False
        return all(matches(p, s) for p, s in zip(pattern.arguments, symbol.arguments))
    return True


@dataclass
class _ClauseView:
    occurs: list[A.AST] = field(default_factory=list)
    holds: list[A.AST] = field(default_factory=list)
    counted: set[str] = field(default_factory=set)
    counts_all: bool = False
    reads_after: bool = False


@dataclass
class _View:
    """What the loaded rules can see."""

    clauses: list[_ClauseView]
    exact_items: set[str]
    all_exact: bool
    thresholds: dict[str, list[int]]


def _count_usage(stm: A.AST, view: _ClauseView, exact: set[str], cuts: dict[str, set[int]]) -> bool:
    """Record the items ``stm`` counts; return False when some count is used beyond constant comparisons."""
    simple = True
    comparisons: dict[str, list[tuple[str, int]]] = {}
    other_uses: dict[str, int] = {}
    for n in _walk(stm):
        if n.ast_type == A.ASTType.Comparison:
            guards = list(n.guards)
            if len(guards) == 1:
                left, op, right = n.term, _COMPARISONS[guards[0].comparison], guards[0].term
                if left.ast_type == A.ASTType.Variable and _int(right) is not None:
                    comparisons.setdefault(left.name, []).append((op, _int(right)))
                    continue
                if right.ast_type == A.ASTType.Variable and _int(left) is not None:
                    comparisons.setdefault(right.name, []).append((_FLIP[op], _int(left)))
                    continue
        if n.ast_type == A.ASTType.Variable:
            other_uses[n.name] = other_uses.get(n.name, 0) + 1
    for atom in _atoms(stm, "count", 3):
        item, value = atom.arguments[1], atom.arguments[2]
        if item.ast_type == A.ASTType.SymbolicTerm and item.symbol.type == clingo.SymbolType.Function and not item.symbol.arguments:
            name = item.symbol.name
        elif item.ast_type == A.ASTType.Function and not item.arguments and not item.external:
            name = item.name
        else:
            view.counts_all = True
            simple = False
            continue
        view.counted.add(name)
        number = _int(value)
        if number is not None:
            cuts.setdefault(name, set()).update(_cuts("=", number))
        elif value.ast_type == A.ASTType.Variable and value.name == "_":
            pass
        elif value.ast_type == A.ASTType.Variable and other_uses.get(value.name, 0) == 1 + len(comparisons.get(value.name, ())):
            for op, k in comparisons.get(value.name, ()):
                cuts.setdefault(name, set()).update(_cuts(op, k))
        else:
            exact.add(name)
    return simple


def _analyse(rulesets: Sequence[RuleSet]) -> _View:
    clauses: list[_ClauseView] = []
    exact: set[str] = set()
    cuts: dict[str, set[int]] = {}
    all_exact = False
    for rs in rulesets:
        for rule in rs.rules:
            def visit(stm: A.AST, rule=rule) -> None:
                nonlocal all_exact
                if stm.ast_type != A.ASTType.Rule:
                    return
                view = _ClauseView(reads_after=rule.kind in ("effect", "may"))
                for lit in stm.body:
                    if lit.ast_type == A.ASTType.Literal and lit.sign == A.Sign.NoSign:
                        view.occurs.extend(a.arguments[1] for a in _atoms(lit, "occurs", 2))
                if rule.kind == "aux":
                    view.occurs = []
                view.holds = [a.arguments[1] for a in _atoms(stm, "holds", 2)]
                for pattern in view.holds:
                    if pattern.ast_type == A.ASTType.Function and pattern.name == "has":
                        first = pattern.arguments[0] if pattern.arguments else None
                        if first is not None and first.ast_type == A.ASTType.SymbolicTerm:
                            exact.add(str(first.symbol))
                        else:
                            all_exact = True
                    elif pattern.ast_type == A.ASTType.Variable:
                        all_exact = True
                if not _count_usage(stm, view, exact, cuts):
                    all_exact = True
                clauses.append(view)

            parse_ast(Source(rule.id, rule.clause), visit)
    thresholds = {item: sorted(c for c in cut if c > 0) for item, cut in cuts.items() if item not in exact}
    return _View(clauses, exact, all_exact, thresholds)


@dataclass
class SituationClass:
    id: int
    action: str
    facts: tuple[str, ...]
    after: tuple[str, ...]
    members_ok: list[str] = field(default_factory=list)
    members_fail: list[str] = field(default_factory=list)

    @property
    def members(self) -> list[str]:
        return self.members_ok + self.members_fail


@dataclass
class Situations:
    classes: list[SituationClass]
    reads_after: bool

    def facts(self) -> str:
        lines: list[str] = []
        for c in self.classes:
            lines.append(f"occurs({c.id},{c.action}).")
            lines.extend(f"holds({c.id},{f})." for f in c.facts)
            lines.extend(f"after({c.id},{f})." for f in c.after)
            if c.members_ok:
                lines.append(f"n({c.id},ok,{len(c.members_ok)}).")
            if c.members_fail:
                lines.append(f"n({c.id},fail,{len(c.members_fail)}).")
        return "\n".join(lines) + "\n"


def _parse(text: str, cache: dict) -> clingo.Symbol:
    symbol = cache.get(text)
    if symbol is None:
        symbol = cache[text] = clingo.parse_term(text)
    return symbol


def group(rulesets: Sequence[RuleSet], transitions: Iterable[Transition]) -> Situations:
    """Project ``transitions`` onto what ``rulesets`` can see and merge the indistinguishable ones."""
    view = _analyse(rulesets)
    symbols: dict[str, clingo.Symbol] = {}
    per_action: dict[str, tuple] = {}
    keep: dict[tuple[str, str], str | None] = {}
    classes: dict[tuple, SituationClass] = {}
    reads_after = any(c.reads_after for c in view.clauses)

    def action_view(action: str) -> tuple:
        sym = _parse(action, symbols)
        applicable = [c for c in view.clauses if not c.occurs or any(matches(p, sym) for p in c.occurs)]
        holds = [p for c in applicable for p in c.holds]
        counted = set().union(*(c.counted for c in applicable)) if applicable else set()
        counts_all = any(c.counts_all for c in applicable)
        after = any(c.reads_after for c in applicable)
        return holds, counted, counts_all, after

    def projected(action: str, fact: str, av: tuple) -> str | None:
        holds, counted, counts_all, _ = av
        sym = _parse(fact, symbols)
        if any(matches(p, sym) for p in holds):
            return fact
        if sym.type == clingo.SymbolType.Function and sym.name == "has" and len(sym.arguments) == 2:
            item = str(sym.arguments[0])
            if counts_all or view.all_exact or item in view.exact_items:
                return fact if (counts_all or item in counted or view.all_exact) else None
            if item in counted:
                cuts = view.thresholds.get(item, [])
                n = sym.arguments[1].number if sym.arguments[1].type == clingo.SymbolType.Number else None
                if n is None:
                    return fact
                i = bisect_right(cuts, n)
                rep = cuts[i - 1] if i else 0
                return f"has({item},{rep})" if rep > 0 else None
        return None

    for t in transitions:
        av = per_action.get(t.action)
        if av is None:
            av = per_action[t.action] = action_view(t.action)
        kept = []
        for fact in t.before:
            key = (t.action, fact)
            if key not in keep:
                keep[key] = projected(t.action, fact, av)
            value = keep[key]
            if value is not None:
                kept.append(value)
        if av[3]:
            kept = list(t.before)
            after = t.after
        else:
            after = ()
        class_key = (t.action, tuple(sorted(set(kept))), after)
        c = classes.get(class_key)
        if c is None:
            c = classes[class_key] = SituationClass(len(classes), t.action, class_key[1], after)
        (c.members_ok if t.success else c.members_fail).append(t.id)
    return Situations(list(classes.values()), reads_after)
