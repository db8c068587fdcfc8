"""Situation classes: transitions that a rule cannot tell apart, grounded once.

clingo's parser costs about a microsecond per token here, so a hundred thousand transitions of
fifteen facts each take longer to read than to ground. But a rule can only see what its body
asks about. Each failure rule (with the auxiliary rules it reads) is a *scope*; for each scope,
each transition its rule can apply to (one of its ``occurs(T, P)`` patterns unifies with the
action, or it has none) is projected onto

* the facts that unify with one of the scope's ``holds(T, P)`` patterns;
* the ``has(I, N)`` facts of the items it counts, where a count that is only compared with integer
  constants (``count(T, wood, N), N < 2``) is replaced by the least value of its interval between
  the thresholds, which keeps every comparison's truth;

and transitions with the same action and projection form one class, weighted by how many of its
members succeeded and failed, and owned (``own(R, C)``) by the scope's rule. The projection is
sound: a rule fires on its class exactly when it fires on each member; which transitions are
predicted to fail is the union, over rules, of the members of the classes they fire on. Effect
and chance rules read the state after the action: they share one scope whose classes keep the
full facts and merge only identical transitions.
"""

from __future__ import annotations

import gc
from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import clingo
import clingo.ast as A

from .astwalk import COMPARISONS, FLIPPED, may_match, plain_term, term_pattern, walk
from .records import Rule, RuleSet, Transition
from .solver import Source, parse_ast

def _cuts(op: str, k: int) -> set[int]:
    """Values where the truth of ``N op k`` can change, as the first value of a new interval."""
    return {"<": {k}, ">=": {k}, "<=": {k + 1}, ">": {k + 1}, "=": {k, k + 1}, "!=": {k, k + 1}}[op]


def _int(term: A.AST) -> int | None:
    if term.ast_type == A.ASTType.SymbolicTerm and term.symbol.type == clingo.SymbolType.Number:
        return term.symbol.number
    if term.ast_type == A.ASTType.UnaryOperation and term.operator_type == A.UnaryOperator.Minus:
        inner = _int(term.argument)
        return None if inner is None else -inner
    return None


@dataclass
class _ClauseView:
    """What one statement can see: the patterns (:func:`~walle_asp.astwalk.term_pattern`) of its
    positive ``occurs`` literals' actions and of its ``holds`` literals' fluents, the items it counts."""

    occurs: list[tuple] = field(default_factory=list)
    holds: list[tuple] = field(default_factory=list)
    counted: set[str] = field(default_factory=set)
    counts_all: bool = False
    reads_after: bool = False
    aux: bool = False


@dataclass
class _View:
    """What the loaded rules can see."""

    clauses: list[_ClauseView]
    exact_items: set[str]
    all_exact: bool
    thresholds: dict[str, list[int]]


def _typed(node: A.AST) -> list[tuple[A.AST, A.ASTType]]:
    """``node`` and every node below it, each with its type (read once: clingo's AST attributes
    are slow to reach)."""
    return [(n, n.ast_type) for n in walk(node)]


def _atoms_of(nodes: list[tuple[A.AST, A.ASTType]], name: str, arity: int) -> list[A.AST]:
    """The function terms of the symbolic atoms ``name/arity`` among ``nodes``."""
    out = []
    for n, kind in nodes:
        if kind == A.ASTType.SymbolicAtom:
            sym = n.symbol
            if sym.ast_type == A.ASTType.Function and sym.name == name and len(sym.arguments) == arity:
                out.append(sym)
    return out


def _count_usage(nodes: list[tuple[A.AST, A.ASTType]], view: _ClauseView, exact: set[str], cuts: dict[str, set[int]]) -> bool:
    """Record the items a statement (its ``nodes``) counts; return False when some count is used
    beyond constant comparisons."""
    simple = True
    comparisons: dict[str, list[tuple[str, int]]] = {}
    other_uses: dict[str, int] = {}
    for n, kind in nodes:
        if kind == A.ASTType.Comparison:
            guards = list(n.guards)
            if len(guards) == 1:
                left, op, right = n.term, COMPARISONS[guards[0].comparison], guards[0].term
                if left.ast_type == A.ASTType.Variable and _int(right) is not None:
                    comparisons.setdefault(left.name, []).append((op, _int(right)))
                    continue
                if right.ast_type == A.ASTType.Variable and _int(left) is not None:
                    comparisons.setdefault(right.name, []).append((FLIPPED[op], _int(left)))
                    continue
        if kind == A.ASTType.Variable:
            other_uses[n.name] = other_uses.get(n.name, 0) + 1
    for atom in _atoms_of(nodes, "count", 3):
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


@lru_cache(maxsize=65536)
def _rule_analysis(kind: str, clause: str) -> tuple[tuple[_ClauseView, ...], frozenset[str], tuple[tuple[str, frozenset[int]], ...], bool, frozenset[tuple[str, int]]]:
    """What one rule's clauses can see (cached: the same rules are checked many times)."""
    clauses: list[_ClauseView] = []
    exact: set[str] = set()
    cuts: dict[str, set[int]] = {}
    all_exact = False
    body: set[tuple[str, int]] = set()

    def visit(stm: A.AST) -> None:
        nonlocal all_exact
        if stm.ast_type != A.ASTType.Rule:
            return
        literals = [(b, _typed(b)) for b in stm.body]
        nodes = [(stm, A.ASTType.Rule)] + _typed(stm.head) + [n for _, typed in literals for n in typed]
        for _, typed in literals:
            for n, node_kind in typed:
                if node_kind == A.ASTType.SymbolicAtom and n.symbol.ast_type == A.ASTType.Function:
                    body.add((n.symbol.name, len(n.symbol.arguments)))
        view = _ClauseView(reads_after=kind in ("effect", "may"), aux=kind == "aux")
        for lit, typed in literals:
            if typed[0][1] == A.ASTType.Literal and lit.sign == A.Sign.NoSign:
                view.occurs.extend(term_pattern(a.arguments[1]) for a in _atoms_of(typed, "occurs", 2))
        if kind == "aux":
            view.occurs = []
        holds = [a.arguments[1] for a in _atoms_of(nodes, "holds", 2)]
        view.holds = [term_pattern(p) for p in holds]
        for pattern in holds:
            if pattern.ast_type == A.ASTType.Function and pattern.name == "has":
                first = pattern.arguments[0] if pattern.arguments else None
                if first is not None and first.ast_type == A.ASTType.SymbolicTerm:
                    exact.add(str(first.symbol))
                else:
                    all_exact = True
            elif pattern.ast_type == A.ASTType.Variable:
                all_exact = True
        if not _count_usage(nodes, view, exact, cuts):
            all_exact = True
        clauses.append(view)

    parse_ast(Source("<rule>", clause), visit)
    return tuple(clauses), frozenset(exact), tuple((i, frozenset(c)) for i, c in cuts.items()), all_exact, frozenset(body)


def _analyse(rules: Sequence[Rule]) -> _View:
    clauses: list[_ClauseView] = []
    exact: set[str] = set()
    cuts: dict[str, set[int]] = {}
    all_exact = False
    for rule in rules:
        views, rule_exact, rule_cuts, rule_all, _ = _rule_analysis(rule.kind, rule.clause)
        clauses.extend(views)
        exact |= rule_exact
        for item, c in rule_cuts:
            cuts.setdefault(item, set()).update(c)
        all_exact = all_exact or rule_all
    thresholds = {item: sorted(c for c in cut if c > 0) for item, cut in cuts.items() if item not in exact}
    return _View(clauses, exact, all_exact, thresholds)


def body_predicates(rule: Rule) -> set[tuple[str, int]]:
    """The predicates (name, arity) the bodies of ``rule``'s statements read."""
    return set(_rule_analysis(rule.kind, rule.clause)[4])


@dataclass(frozen=True)
class Scope:
    """Rules grounded on the same classes: one failure rule (with the auxiliary rules it reads), or
    every effect and chance rule together (those read the state after, and are checked exactly)."""

    name: str
    rules: tuple[str, ...]
    view: _View
    exact: bool


def scopes(rulesets: Sequence[RuleSet]) -> list[Scope]:
    rules = [r for rs in rulesets for r in rs.rules]
    aux = [r for r in rules if r.kind == "aux"]
    aux_names = {tuple(r.id.rsplit("/", 1)) for r in aux}
    aux_names = {(name, int(arity)) for name, arity in aux_names}
    out = []
    for rule in rules:
        if rule.kind == "fail":
            reads_aux = bool(body_predicates(rule) & aux_names)
            out.append(Scope(rule.id, (rule.id,), _analyse([rule] + (aux if reads_aux else [])), False))
    effects = [r for r in rules if r.kind in ("effect", "may")]
    if effects:
        out.append(Scope("effects", tuple(r.id for r in effects), _analyse(effects + aux), True))
    return out


@dataclass
class SituationClass:
    id: int
    scope: Scope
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

    def facts(self) -> str:
        """The classes as facts. Fluents, actions and scopes are numbered once (``fluent_code/2``,
        ``action_code/2``, ``scope_rule/2``) and each class lists numbers (``sit_holds/2``,
        ``sit_after/2``, ``sit_occurs/2``, ``sit_scope/2``): clingo reads them about twice as fast as the terms spelt out,
        and a scope's rules are written once rather than once per class. Rules turn them back
        into ``holds/2``, ``after/2``, ``occurs/2`` and ``own/2``."""
        fluents: dict[str, int] = {}
        actions: dict[str, int] = {}
        scopes: dict[int, int] = {}
        lines: list[str] = []

        def fluent(f: str) -> int:
            k = fluents.get(f)
            if k is None:
                k = fluents[f] = len(fluents)
            return k

        for c in self.classes:
            code = actions.setdefault(c.action, len(actions))
            lines.append(f"sit_occurs({c.id},{code}).")
            lines.extend(f"sit_holds({c.id},{fluent(f)})." for f in c.facts)
            lines.extend(f"sit_after({c.id},{fluent(f)})." for f in c.after)
            scope = scopes.get(id(c.scope))
            if scope is None:
                scope = scopes[id(c.scope)] = len(scopes)
                lines.extend(f"scope_rule({scope},{r})." for r in c.scope.rules)
            lines.append(f"sit_scope({c.id},{scope}).")
            if c.members_ok:
                lines.append(f"n({c.id},ok,{len(c.members_ok)}).")
            if c.members_fail:
                lines.append(f"n({c.id},fail,{len(c.members_fail)}).")
        lines.extend(f"fluent_code({k},{f})." for f, k in fluents.items())
        lines.extend(f"action_code({k},{a})." for a, k in actions.items())
        lines.extend(_DECODE)
        return "\n".join(lines) + "\n"


_DECODE = (
    "holds(C,F) :- sit_holds(C,K), fluent_code(K,F).",
    "after(C,F) :- sit_after(C,K), fluent_code(K,F).",
    "occurs(C,A) :- sit_occurs(C,K), action_code(K,A).",
    "own(R,C) :- sit_scope(C,S), scope_rule(S,R).",
)
FACT_PREDICATES = frozenset({("sit_holds", 2), ("sit_after", 2), ("sit_occurs", 2), ("sit_scope", 2), ("scope_rule", 2),
                             ("fluent_code", 2), ("action_code", 2)})
"""The predicates of :meth:`Situations.facts` (beside the encodings' own): no rule file may define them."""


def _parse(text: str, cache: dict) -> tuple:
    """A fact or action as plain data (:func:`~walle_asp.astwalk.plain_term`)."""
    term = cache.get(text)
    if term is None:
        term = cache[text] = plain_term(clingo.parse_term(text))
    return term


def group(rulesets: Sequence[RuleSet], transitions: Sequence[Transition]) -> Situations:
    """For each scope, project ``transitions`` onto what its rules can see and merge the ones they
    cannot tell apart."""
    # Grouping allocates millions of small objects that all stay alive: the cyclic collector
    # would walk every record again and again for nothing.
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _group(rulesets, transitions)
    finally:
        if collecting:
            gc.enable()


def _group(rulesets: Sequence[RuleSet], transitions: Sequence[Transition]) -> Situations:
    symbols: dict[str, tuple] = {}
    classes: list[SituationClass] = []
    by_action: dict[str, _ActionIndex] = {}
    for t in transitions:
        index = by_action.get(t.action)
        if index is None:
            index = by_action[t.action] = _ActionIndex([], {})
        position = len(index.members)
        index.members.append(t)
        for fact in t.before:
            index.postings.setdefault(fact, []).append(position)
    for scope in scopes(rulesets):
        _group_scope(scope, by_action, symbols, classes)
    return Situations(classes)


@dataclass
class _ActionIndex:
    """The transitions of one action, and for each fact the positions of those it holds in."""

    members: list[Transition]
    postings: dict[str, list[int]]


def _group_scope(scope: Scope, by_action: dict[str, _ActionIndex], symbols: dict, out: list[SituationClass]) -> None:
    view = scope.view
    classes: dict[tuple, SituationClass] = {}

    def action_view(action: str) -> tuple | None:
        term = _parse(action, symbols)
        applicable = [c for c in view.clauses if not c.occurs or any(may_match(p, term) for p in c.occurs)]
        if not any(not c.aux for c in applicable):
            return None
        holds = [p for c in applicable for p in c.holds]
        counted = set().union(*(c.counted for c in applicable))
        counts_all = any(c.counts_all for c in applicable)
        return holds, counted, counts_all

    def projected(fact: str, av: tuple) -> str | None:
        holds, counted, counts_all = av
        term = _parse(fact, symbols)
        if any(may_match(p, term) for p in holds):
            return fact
        if term[0] == "f" and term[1] == "has" and len(term[2]) == 2:
            first = term[2][0]
            item = first[1] if first[0] == "f" and not first[2] else str(clingo.parse_term(fact).arguments[0])
            if counts_all or view.all_exact or item in view.exact_items:
                return fact if (counts_all or item in counted or view.all_exact) else None
            if item in counted:
                cuts = view.thresholds.get(item, [])
                amount = term[2][1]
                if amount[0] != "n":
                    return fact
                i = bisect_right(cuts, amount[1])
                rep = cuts[i - 1] if i else 0
                return f"has({item},{rep})" if rep > 0 else None
        return None

    for action, index in by_action.items():
        av = action_view(action)
        if av is None:
            continue
        if scope.exact:
            keys = [(t.before, t.after) for t in index.members]
        else:
            kept: list[list[str]] = [[] for _ in index.members]
            for fact, positions in index.postings.items():
                value = projected(fact, av)
                if value is not None:
                    for i in positions:
                        kept[i].append(value)
            keys = [(frozenset(k), ()) for k in kept]
        for t, (facts, after) in zip(index.members, keys):
            class_key = (action, facts, after)
            c = classes.get(class_key)
            if c is None:
                c = classes[class_key] = SituationClass(len(out), scope, action, facts if scope.exact else tuple(sorted(facts)), after)
                out.append(c)
            (c.members_ok if t.success else c.members_fail).append(t.id)
