"""The world model: rules (and a knowledge graph) that judge actions and plans before they run.

    model = WorldModel([load_rules("learned.lp")], kg=kg)
    model.check(state, "place(table)")      # Judgement(ok=False, rules=("r_place_table_lacks_diamond_2",),
                                            #   missing=(Requirement(kind="count", ...),), words=...)
    model.predict(state, "collect(tree)")   # the next state, as facts
    model.verify(state, plan)               # PlanReport: first failing step (1-based), its rule, ...

Each action has its own grounded one-step program (``encodings/plan.lp`` with horizon 1, the
action as a fact, the rules that can fire on it and an explanation of each failure rule). The
fluents those rules can see or change are externals, left free and fixed for each solve by one
array of assumptions; the others cannot matter to the step, so they are left out of the program
and carried over to the next state as they are (what ``plan.lp``'s inertia would do). A check is
one solve, not a grounding, and a plan of n steps is n solves, each on the state the last
predicted. A state holding a fluent the action's program can see but was not grounded for (or a
new item, whose absence counts as 0) grounds that program again; seeding the universe with an
environment's whole vocabulary (``fluents=``, ``actions=``) grounds each action once. Step
results are kept in a small LRU (the MPC loop checks a pair, then predicts it), dropped whenever
the universe grows.
"""

from __future__ import annotations

import logging
import re
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache

import clingo
import clingo.ast as A

from .astwalk import ANY, COMPARISONS, FLIPPED, has_variable, may_match, plain_term, term_pattern, walk
from .facts import asp_string
from .records import Rule, RuleSet
from .resources import encoding
from .rulefile import referenced_items
from .solver import Session, Source, parse_ast
from .terms import canonical_term

log = logging.getLogger(__name__)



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

    def why_lines(self) -> list[str]:
        """The failing step's missing conditions, then the knowledge graph's hints, a line each."""
        return [f"missing: {r.words()}" for r in self.missing] + [f"hint: {h}" for h in self.hints]


_WHY_SHOW = "#show why(R,T,X) : why(R,T,X), first_failure(T).\n"


def _explanation(rule: Rule) -> str:
    """For a failure rule: why(R,T,X) for what made it fire, X one of ``holds(T,F)``,
    ``count_cmp(I,N,Op,K)`` (a count and its comparison), ``missing(F)`` (a negated fluent);
    nothing for other rules."""
    if rule.kind != "fail":
        return ""
    out: list[str] = []

    def visit(stm: A.AST) -> None:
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
                left, op, right = atom.term, COMPARISONS[atom.guards[0].comparison], atom.guards[0].term
                if left.ast_type == A.ASTType.Variable and left.name in counts:
                    out.append(f'why({rule.id},{t},count_cmp({counts[left.name]},{left},"{op}",{right})) :- {body}.')
                    conditions += 1
                elif right.ast_type == A.ASTType.Variable and right.name in counts:
                    out.append(f'why({rule.id},{t},count_cmp({counts[right.name]},{right},"{FLIPPED[op]}",{left})) :- {body}.')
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
    return "".join(line + "\n" for line in out)


_CONSTANT = re.compile(r"[a-z_][A-Za-z0-9_']*")


def _bindable(term: A.AST) -> tuple:
    """A term of a rule body as plain data that keeps its variables: like
    :func:`~walle_asp.astwalk.term_pattern`, with ("var", name) for a named variable (``_`` is
    anything)."""
    if term.ast_type == A.ASTType.Variable:
        return ("var", term.name) if term.name != "_" else ANY
    if term.ast_type == A.ASTType.Function and not term.external:
        return ("fun", term.name, tuple(_bindable(t) for t in term.arguments))
    return term_pattern(term)


def _substitute(pattern: tuple, env: dict[str, tuple]) -> tuple:
    """``pattern`` with its bound variables replaced by their values and the others by anything."""
    kind = pattern[0]
    if kind == "var":
        return ("sym", env[pattern[1]]) if pattern[1] in env else ANY
    if kind == "fun":
        return ("fun", pattern[1], tuple(_substitute(p, env) for p in pattern[2]))
    return pattern


def _lifted(pattern: tuple) -> tuple:
    """A ground function term as ("fun", name, args) so that it compares with partial ones."""
    if pattern[0] == "sym" and pattern[1][0] == "f":
        _, name, args = pattern[1]
        return ("fun", name, tuple(("sym", a) for a in args))
    return pattern


def _unifiable(a: tuple, b: tuple) -> bool:
    """False only when the patterns (variables substituted, :func:`_substitute`) cannot denote the
    same ground term."""
    if a[0] not in ("sym", "fun") or b[0] not in ("sym", "fun"):
        return True
    if a[0] == "sym" and b[0] == "sym":
        return a[1] == b[1]
    a, b = _lifted(a), _lifted(b)
    if a[0] != "fun" or b[0] != "fun" or a[1] != b[1] or len(a[2]) != len(b[2]):
        return False
    return all(_unifiable(x, y) for x, y in zip(a[2], b[2]))


@dataclass(frozen=True)
class _Statement:
    """What a statement's positive body needs (an action matching each of ``actions``, its
    ``occurs/2`` literals, and an atom matching each of ``needs``, (signature, pattern) pairs), the
    atom it defines (``head``, a pattern, or None) and what of the state it reads or changes."""

    actions: tuple[tuple, ...]
    needs: tuple[tuple[tuple[str, int], tuple], ...]
    head: tuple[tuple[str, int], tuple] | None
    reads: "_Reads"

    def fires(self, action: tuple, defined: set[tuple[str, int]], possible: dict[tuple[str, int], list[tuple]]):
        """Whether it may fire on ``action`` when of the atoms the rules define (predicates
        ``defined``) only those matching ``possible`` can hold: False if not; if so, the atom it
        may define, (signature, pattern), or True when it defines none."""
        env: dict[str, tuple] = {}
        if not all(may_match(p, action, env) for p in self.actions):
            return False
        for signature, pattern in self.needs:
            if signature in defined:
                wanted = _substitute(pattern, env)
                if not any(_unifiable(wanted, h) for h in possible.get(signature, ())):
                    return False
        if self.head is None:
            return True
        return self.head[0], _substitute(self.head[1], env)


def _statement(stm: A.AST) -> _Statement:
    actions, needs = [], []
    for lit in stm.body:
        if lit.ast_type == A.ASTType.Literal and lit.sign == A.Sign.NoSign and lit.atom.ast_type == A.ASTType.SymbolicAtom:
            sym = lit.atom.symbol
            if sym.ast_type != A.ASTType.Function:
                continue
            if sym.name == "occurs" and len(sym.arguments) == 2:
                actions.append(_bindable(sym.arguments[1]))
            else:
                needs.append(((sym.name, len(sym.arguments)), _bindable(sym)))
    head = None
    if stm.head.ast_type == A.ASTType.Literal and stm.head.atom.ast_type == A.ASTType.SymbolicAtom:
        sym = stm.head.atom.symbol
        if sym.ast_type == A.ASTType.Function:
            head = ((sym.name, len(sym.arguments)), _bindable(sym))
    return _Statement(tuple(actions), tuple(needs), head, _statement_reads(stm))


_SILENT = {("occurs", 2), ("situation", 1), ("item", 1), ("failed", 1), ("fails", 2), ("why", 3)}
"""Predicates a rule may mention that read no fluent."""


@dataclass(frozen=True)
class _Reads:
    """What statements can see or change of a state: fluents matching ``fluents`` (held, made or
    ended), the counts of items matching ``items`` (counted, gained or lost), or ``everything``;
    and the predicates they define (``heads``) and mention beyond the vocabulary (``others``: a
    predicate no rule defines could be anything, so it stands for everything)."""

    fluents: tuple[tuple, ...] = ()
    items: tuple[tuple, ...] = ()
    everything: bool = False
    heads: frozenset[tuple[str, int]] = frozenset()
    others: frozenset[tuple[str, int]] = frozenset()

    def __or__(self, other: "_Reads") -> "_Reads":
        return _Reads(self.fluents + other.fluents, self.items + other.items, self.everything or other.everything,
                      self.heads | other.heads, self.others | other.others)


def _signature(pattern: tuple) -> tuple[str, int] | None:
    if pattern[0] == "fun":
        return pattern[1], len(pattern[2])
    if pattern[0] == "sym" and pattern[1][0] == "f":
        return pattern[1][1], len(pattern[1][2])
    return None


class _Sight:
    """Which fluents a program's rules (their :class:`_Reads`) can see or change, indexed by the
    fluents' names: a fluent one of them may match, a count of an item one of them may match, or
    a fluent of a functional kind when one of its kind may be made (it would be replaced)."""

    def __init__(self, reads: _Reads, functional: tuple[str, ...], defined: set[tuple[str, int]]):
        self.everything = reads.everything or ANY in reads.fluents or bool(reads.others - defined)
        self.by_signature: dict[tuple[str, int], list[tuple]] = {}
        for pattern in set(reads.fluents):
            signature = _signature(pattern)
            if signature is not None:
                self.by_signature.setdefault(signature, []).append(pattern)
        self.kinds = {name for name, _ in self.by_signature} & set(functional)
        self.any_item = ANY in reads.items
        self.items = set(reads.items)

    def sees(self, fluent: tuple) -> bool:
        """``fluent`` as plain data (:func:`~walle_asp.astwalk.plain_term`)."""
        if self.everything:
            return True
        _, name, args = fluent
        if any(may_match(p, fluent) for p in self.by_signature.get((name, len(args)), ())):
            return True
        if name == "has" and len(args) == 2:
            return self.any_item or any(may_match(p, args[0]) for p in self.items)
        return name in self.kinds


def _statement_reads(stm: A.AST) -> _Reads:
    """What one statement reads or changes of the state."""
    fluents: list[tuple] = []
    items: list[tuple] = []
    heads: set[tuple[str, int]] = set()
    others: set[tuple[str, int]] = set()
    everything = False
    if stm.ast_type == A.ASTType.Rule and stm.head.ast_type == A.ASTType.Literal and stm.head.atom.ast_type == A.ASTType.SymbolicAtom:
        head = stm.head.atom.symbol
        if head.ast_type == A.ASTType.Function:
            heads.add((head.name, len(head.arguments)))
    for node in walk(stm):
        if node.ast_type != A.ASTType.SymbolicAtom:
            continue
        sym = node.symbol
        if sym.ast_type != A.ASTType.Function:
            everything = True
            continue
        sig = (sym.name, len(sym.arguments))
        if sig == ("holds", 2):
            fluents.append(term_pattern(sym.arguments[1]))
        elif sig == ("count", 3):
            items.append(term_pattern(sym.arguments[1]))
        elif sig in (("effect", 3), ("may", 3)):
            effect = term_pattern(sym.arguments[2])
            if effect[0] == "fun" and effect[1] in ("becomes", "stops") and len(effect[2]) == 1:
                fluents.append(effect[2][0])
            elif effect[0] == "fun" and effect[1] in ("gained", "lost") and len(effect[2]) == 2:
                items.append(effect[2][0])
            else:
                everything = True
        elif sig not in _SILENT:
            others.add(sig)
    return _Reads(tuple(fluents), tuple(items), everything, frozenset(heads), frozenset(others - heads))


def _reads(text: str) -> _Reads:
    """What the statements of ``text`` read or change of the state."""
    out = _Reads()
    parts: list[_Reads] = []
    parse_ast(Source("<rule>", text), lambda stm: parts.append(_statement_reads(stm)))
    for part in parts:
        out |= part
    return _Reads(out.fluents, out.items, out.everything, out.heads, out.others - out.heads)


@dataclass(frozen=True)
class _RuleText:
    """A rule's clauses and explanation, its statements (:class:`_Statement`: which may fire in an
    action's program and what they read) and what the whole rule reads or changes."""

    clause: str
    why: str
    statements: tuple[_Statement, ...]
    reads: _Reads


@lru_cache(maxsize=65536)
def _rule_text(rule: Rule) -> _RuleText:
    why = _explanation(rule)
    statements: list[_Statement] = []
    parse_ast(Source(rule.id, rule.clause), lambda stm: statements.append(_statement(stm)) if stm.ast_type == A.ASTType.Rule else None)
    return _RuleText(rule.clause, why, tuple(statements), _reads(rule.clause + "\n" + why))


def _requirement(rule: str, x: clingo.Symbol) -> Requirement | None:
    """The condition a ``why`` reason of ``rule`` says is unmet."""
    if x.name == "count_cmp":
        item, have, op, k = str(x.arguments[0]), x.arguments[1].number, x.arguments[2].string, x.arguments[3].number
        need = {"<": ("count", k), "<=": ("count", k + 1), ">=": ("at_most", k - 1), ">": ("at_most", k), "=": ("count", k + 1), "!=": ("count", k)}[op]
        return Requirement(need[0], item, need[1], have, rule)
    if x.name == "holds":
        return Requirement("avoid", str(x.arguments[0]), rule=rule)
    if x.name == "missing":
        return Requirement("need", str(x.arguments[0]), rule=rule)
    if x.name == "missing_text":
        return Requirement("need", x.arguments[0].string, rule=rule)
    if x.name == "always":
        return Requirement("impossible", rule=rule)
    return None


def _sorted_requirements(found: Iterable[Requirement]) -> list[Requirement]:
    return sorted(set(found), key=lambda r: (r.kind, r.subject, r.amount or 0))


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
                            if not has_variable(fluent):
                                out.add(canonical_term(str(fluent)))
                parse_ast(Source(rule.id, rule.clause), visit)
    return out


_SHOWS = "#show next(F) : state(F,2).\n#show effect_at(R,E) : effect(R,1,E).\n#show chance_at(R,E) : may(R,1,E).\n"


@dataclass(frozen=True)
class _Step:
    """What one solve says about one action in one state."""

    ok: bool
    next: tuple[str, ...]
    rules: tuple[str, ...]
    missing: tuple[Requirement, ...]
    effects: tuple[tuple[str, str, str], ...]


def _parse_shown(sym: clingo.Symbol) -> tuple:
    """A shown symbol of the step program as (tag, payload)."""
    name = sym.name
    if name == "next":
        return ("next", str(sym.arguments[0]))
    if name == "fail_at":
        return ("fail", str(sym.arguments[0]))
    if name == "why":
        rule = str(sym.arguments[0])
        return ("why", (rule, _requirement(rule, sym.arguments[2])))
    if name in ("effect_at", "chance_at"):
        return ("effect", (str(sym.arguments[0]), "effect" if name == "effect_at" else "may", str(sym.arguments[1])))
    return ("other", None)


@dataclass
class _Program:
    """One action's grounded step. The fluents its rules can see or change are externals, all
    assumed false but the true ones; the others (``passive``) hold after a successful step iff
    they held before, so they stay out of the program and are carried over."""

    session: Session
    fluents: frozenset[str]
    items_version: int
    sight: _Sight
    position: dict[str, int]
    all_false: list[int]
    shown: dict[clingo.Symbol, tuple] = field(default_factory=dict)

    def assumptions(self, state: Iterable[str]) -> list[int]:
        out = self.all_false.copy()
        for f in state:
            i = self.position.get(f)
            if i is not None:
                out[i] = -out[i]
        return out

    def passive(self, state: Iterable[str]) -> list[str]:
        return [f for f in state if f not in self.position]


@dataclass
class WorldModel:
    """Rules (plus an optional knowledge graph for hints) as a judge of actions and plans.

    ``fluents`` and ``actions`` seed the universe (an environment's whole vocabulary, e.g.
    :func:`walle_asp.envs.mars.vocabulary.mars_vocabulary`), so that no state grows it and each
    action's program is grounded once. At most ``max_programs`` grounded programs are kept (the
    least recently used goes first) and ``cache_size`` step results (0: none)."""

    rulesets: Sequence[RuleSet]
    kg: object | None = None
    functional: tuple[str, ...] = ("facing", "on")
    max_count: int = 9
    fluents: set[str] = field(default_factory=set)
    actions: set[str] = field(default_factory=set)
    max_programs: int = 128
    cache_size: int = 512

    def __post_init__(self) -> None:
        self.rulesets = list(self.rulesets)
        self._rule_texts = [_rule_text(rule) for rs in self.rulesets for rule in rs.rules]
        self._defined = set().union(*(r.reads.heads for r in self._rule_texts))
        self._encodings = [Source.from_file(encoding("base.lp")), Source.from_file(encoding("plan.lp"))]
        named, _ = referenced_items(self.rulesets)
        seed, self.fluents = set(self.fluents), set()
        self._items: set[str] = set()
        self._items_version = 0
        self._plain: dict[str, tuple] = {}
        self._programs: OrderedDict[str, _Program] = OrderedDict()
        self._cache: OrderedDict[tuple[str, tuple[str, ...]], _Step] = OrderedDict()
        self._init_fluent: dict[clingo.Symbol, str] = {}
        self.groundings = 0
        self.cache_hits = 0
        counted = {i for i in named | _effect_items(self.rulesets) if _CONSTANT.fullmatch(i)}
        self._add_fluents(seed | _effect_fluents(self.rulesets) | {f"has({i},1)" for i in counted})
        self.actions = {canonical_term(a) for a in self.actions}

    # ------------------------------------------------------------- universe and grounding

    def _add_fluents(self, new: Iterable[str]) -> None:
        """Add fluents to the universe; a count of an item brings every count up to ``max_count``."""
        for f in new:
            f = canonical_term(f)
            self.fluents.add(f)
            if f.startswith("has(") and "," in f:
                item = f[4:].split(",", 1)[0]
                self.fluents.update(f"has({item},{n})" for n in range(1, self.max_count + 1))
                if item not in self._items:
                    self._items.add(item)
                    self._items_version += 1

    def _grow(self, state: Iterable[str], actions: Iterable[str]) -> None:
        """Add unseen fluents and actions to the universe. Cached steps are dropped when fluents
        are added; an action's program is grounded again when a state it is asked about lies
        outside its universe or the items (counted as 0 when absent) changed."""
        new_f = set(state) - self.fluents
        if new_f:
            self._add_fluents(new_f)
            self._cache.clear()
        new_a = set(actions) - self.actions
        if new_a:
            self.actions |= {canonical_term(a) for a in new_a}

    def _term(self, text: str) -> tuple:
        """A fluent or action as plain data."""
        term = self._plain.get(text)
        if term is None:
            term = self._plain[text] = plain_term(clingo.parse_term(text))
        return term

    def _universe(self, fluents: Iterable[str]) -> str:
        lines = [f"item({i})." for i in sorted(self._items)]
        lines += [f"kind({name}(X),{name}) :- state({name}(X),_)." for name in self.functional]
        lines += [f"fluent({f})." for f in sorted(fluents)]
        lines.append("#external init(F) : fluent(F). [free]")
        return "\n".join(lines) + "\n"

    def _may_fire(self, action: tuple) -> tuple[list[_RuleText], _Reads]:
        """The rules with a statement that may fire on ``action``, and what those statements read:
        a least fixpoint over the atoms they define, as patterns (``mines(T,M) :- occurs(T,drink(M))``
        on ``drink(water)`` defines ``mines(_,water)`` only, so a statement needing ``mines(T,coal)``
        cannot fire). A rule without statements is always in, with all it reads."""
        possible: dict[tuple[str, int], list[tuple]] = {}
        fired: set[tuple[int, int]] = set()
        chosen = {i for i, r in enumerate(self._rule_texts) if not r.statements}
        reads = _Reads()
        for i in chosen:
            reads |= self._rule_texts[i].reads
        grew = True
        while grew:
            grew = False
            for i, r in enumerate(self._rule_texts):
                for j, stm in enumerate(r.statements):
                    if (i, j) in fired:
                        continue
                    defines = stm.fires(action, self._defined, possible)
                    if defines is False:
                        continue
                    fired.add((i, j))
                    chosen.add(i)
                    reads |= stm.reads
                    if defines is not True:
                        possible.setdefault(defines[0], []).append(defines[1])
                    grew = True
        return [r for i, r in enumerate(self._rule_texts) if i in chosen], reads

    def _program(self, action: str, state: tuple[str, ...]) -> _Program:
        g = self._programs.get(action)
        if g is not None and g.items_version == self._items_version:
            if g.fluents.issuperset(state) or not any(f not in g.fluents and g.sight.sees(self._term(f)) for f in state):
                self._programs.move_to_end(action)
                return g
        rules, reads = self._may_fire(self._term(action))
        sight = _Sight(reads, self.functional, self._defined)
        seen = [f for f in self.fluents if sight.sees(self._term(f))]
        session = Session(["-c", "horizon=1", "-c", f"max_count={self.max_count}", "-c", "show_states=0"])
        for source in self._encodings:
            session.add(source)
        session.add(Source("<rules>", "".join(r.clause + "\n" for r in rules)))
        session.add(Source("<explanations>", "".join(r.why for r in rules) + _WHY_SHOW))
        session.add(Source("<universe>", self._universe(seen) + f"plan({action},1).\n" + _SHOWS))
        session.ground()
        position: dict[str, int] = {}
        all_false: list[int] = []
        for sa in session.control.symbolic_atoms.by_signature("init", 1):
            sym = sa.symbol
            fluent = self._init_fluent.get(sym)
            if fluent is None:
                fluent = self._init_fluent[sym] = str(sym.arguments[0])
            position[fluent] = len(all_false)
            all_false.append(-sa.literal)
        g = _Program(session, frozenset(self.fluents), self._items_version, sight, position, all_false)
        self._programs[action] = g
        self._programs.move_to_end(action)
        while len(self._programs) > max(1, self.max_programs):
            self._programs.popitem(last=False)
        self.groundings += 1
        log.debug("world model grounded for %s: %d of %d fluents", action, len(position), len(self.fluents))
        return g

    # ------------------------------------------------------------- the judge

    def _step(self, state: tuple[str, ...], action: str) -> _Step:
        """One step of ``action`` in ``state`` (canonical, sorted, inside the universe)."""
        key = (action, state)
        hit = self._cache.get(key)
        if hit is not None:
            self._cache.move_to_end(key)
            self.cache_hits += 1
            return hit
        g = self._program(action, state)
        nxt: list[str] = []
        rules: list[str] = []
        missing: list[Requirement] = []
        effects: list[tuple[str, str, str]] = []
        shown = g.shown
        for sym in g.session.solve(assumptions=g.assumptions(state)).model:
            parsed = shown.get(sym)
            if parsed is None:
                parsed = shown[sym] = _parse_shown(sym)
            tag, value = parsed
            if tag == "next":
                nxt.append(value)
            elif tag == "fail":
                rules.append(value)
            elif tag == "why":
                if value[1] is not None:
                    missing.append(value[1])
            elif tag == "effect":
                effects.append(value)
        if not rules:
            nxt += g.passive(state)
        rules.sort()
        by_rule = [req for rule in rules for req in _sorted_requirements(r for r in missing if r.rule == rule)]
        step = _Step(not rules, tuple(sorted(nxt)), tuple(rules), tuple(by_rule), tuple(sorted(effects)))
        if self.cache_size > 0:
            self._cache[key] = step
            if len(self._cache) > self.cache_size:
                self._cache.popitem(last=False)
        return step

    def effects(self, state: Sequence[str], action: str) -> list[tuple[str, str, str]]:
        """(rule id, ``effect`` or ``may``, effect term) predicted for ``action`` in ``state``."""
        current = tuple(sorted({canonical_term(f) for f in state}))
        action = canonical_term(action)
        self._grow(current, [action])
        return list(self._step(current, action).effects)

    def verify(self, state: Sequence[str], plan: Sequence[str]) -> PlanReport:
        """Check each step in the state the earlier ones are predicted to leave.

        Each step is one solve of the action's grounded one-step program, the predicted state
        carried to the next.
        """
        current = tuple(sorted({canonical_term(f) for f in state}))
        plan = [canonical_term(a) for a in plan]
        self._grow(current, plan)
        states = [current]
        for t, action in enumerate(plan, start=1):
            step = self._step(current, action)
            if not step.ok:
                return PlanReport(False, t, step.rules[0], step.rules, step.missing, tuple(states), tuple(self.hints(step.missing)))
            current = step.next
            self._grow(current, ())
            states.append(current)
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
