"""Rule files: load, gate, format, write.

A rule file holds only rules and comments. The gate, applied to every rule source (a file, an
LLM's answer, the inducer's output):

1. rejects, before anything parses it, ``#script`` (it would run code), ``#include`` (it would read
   another file), the other directives (``#external``, ``#program``, ``#const``, ``#show``, ...)
   and ``@``-calls, naming the line;
2. parses with ``clingo.ast`` (a syntax error carries path, line, column and clingo's message);
3. checks every head: ``fails(r_ID, T)``, ``effect(r_ID, T, E)``, ``may(r_ID, T, E)`` or an
   auxiliary predicate of the file's own; never a vocabulary or encoding predicate, never a
   constraint or a choice;
4. checks every body: it may read the vocabulary (``holds/2``, ``occurs/2``, ``count/3``,
   ``situation/1``, ``item/1``; ``failed/1`` only in effect rules) and predicates some loaded file
   defines, never the observed outcome (``outcome/2``, ``after/2``, ``gained/3`` ...); a predicate used
   but defined nowhere is an error;
5. grounds the rules with ``encodings/base.lp`` so that clingo names unsafe variables.

The canonical form (what :func:`format_ruleset` writes) is a header of ``% key: value`` lines, then
each rule as ``% r_id: gloss [support n, contradicts m, covers k]`` above its clauses, sorted
(auxiliary definitions first, then failure, effect and chance rules, each by id). Loading what it
writes gives back the same :class:`RuleSet`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import clingo
import clingo.ast as A

from .errors import (
    Diagnostic,
    ForbiddenConstructError,
    RuleFileError,
    RuleSyntaxError,
    UndefinedAtomError,
    UnsafeVariableError,
)
from .records import AUX_ID_PATTERN, RULE_ID_PATTERN, Provenance, Rule, RuleFileHeader, RuleSet, atomic_write_text
from .resources import encoding, encodings_dir
from .situations import FACT_PREDICATES
from .solver import Session, Source, parse_ast

RULE_HEADS = {("fails", 2): "fail", ("effect", 3): "effect", ("may", 3): "may"}
BODY_VOCABULARY = {("holds", 2), ("occurs", 2), ("count", 3), ("situation", 1), ("item", 1)}
EFFECT_ONLY = {("failed", 1)}
OBSERVED = {
    ("outcome", 2): "the observed outcome",
    ("after", 2): "the state after the action",
    ("count_after", 3): "the state after the action",
    ("gained", 3): "the observed effect",
    ("lost", 3): "the observed effect",
    ("becomes", 2): "the observed effect",
    ("stops", 2): "the observed effect",
    ("observed", 1): "the state after the action",
}
HEADER_KEYS = ("title", "env", "world", "learner", "source", "date")
_ALLOWED_HASH = {"count", "sum", "min", "max", "true", "false", "inf", "sup", "infimum", "supremum"}
_FORBIDDEN_REASON = {
    "script": "it would run code",
    "include": "it would read another file",
    "external": "a rule file holds only rules and comments",
}
_RULE_ID = re.compile(RULE_ID_PATTERN)
_AUX_ID = re.compile(AUX_ID_PATTERN)
_GLOSS = re.compile(r"^%\s*(?P<id>r_[a-z0-9_]+|[a-z_][A-Za-z0-9_']*/\d+):\s?(?P<gloss>.*?)\s*(?:\[(?P<stats>[^\]]*)\])?\s*$")
_STAT = re.compile(r"^\s*(support|contradicts|covers)\s+(\d+)\s*$")
_HEADER_LINE = re.compile(r"^%\s*(?P<key>[a-z]+):\s?(?P<value>.*?)\s*$")


# ------------------------------------------------------------------ step 1: the textual scan


def scan_forbidden(text: str, path: str) -> list[Diagnostic]:
    """Directives and ``@``-calls outside comments and strings, each with its line and column."""
    found: list[Diagnostic] = []
    i, line, col, n = 0, 1, 1, len(text)

    def advance(k: int) -> None:
        nonlocal i, line, col
        for ch in text[i : i + k]:
            if ch == "\n":
                line, col = line + 1, 1
            else:
                col += 1
        i += k

    while i < n:
        ch = text[i]
        if text.startswith("%*", i):
            end = text.find("*%", i + 2)
            advance((end + 2 - i) if end >= 0 else n - i)
        elif ch == "%":
            end = text.find("\n", i)
            advance((end - i) if end >= 0 else n - i)
        elif ch == '"':
            j = i + 1
            while j < n and text[j] != '"' and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            advance(j + 1 - i)
        elif ch == "#":
            match = re.match(r"#([A-Za-z_]+)", text[i:])
            word = match.group(1) if match else ""
            if word not in _ALLOWED_HASH:
                reason = _FORBIDDEN_REASON.get(word, "a rule file holds only rules and comments")
                shown = f"#{word}" if word else "#"
                found.append(Diagnostic(path, line, col, f"'{shown}' is not allowed in a rule file ({reason})"))
            advance(len(word) + 1)
        elif ch == "@":
            match = re.match(r"@([A-Za-z_][A-Za-z0-9_]*)", text[i:])
            name = match.group(1) if match else ""
            found.append(Diagnostic(path, line, col, f"'@{name}' calls are not allowed in a rule file (they would run code)"))
            advance(max(1, len(name) + 1))
        else:
            advance(1)
    return found


# ------------------------------------------------------------------ AST helpers


def _walk(node: A.AST, located: A.AST | None = None):
    """Every node below ``node``, each with its nearest ancestor that has a location."""
    if "location" in node.keys():
        located = node
    yield node, located
    for key in node.child_keys:
        child = getattr(node, key)
        if child is None:
            continue
        if isinstance(child, A.AST):
            yield from _walk(child, located)
        else:
            for item in child:
                if isinstance(item, A.AST):
                    yield from _walk(item, located)


def _signature(term: A.AST) -> tuple[str, int] | None:
    if term.ast_type == A.ASTType.Function:
        return (term.name, len(term.arguments))
    if term.ast_type == A.ASTType.SymbolicTerm and term.symbol.type == clingo.SymbolType.Function:
        return (term.symbol.name, len(term.symbol.arguments))
    return None


def _atoms(node: A.AST) -> list[tuple[tuple[str, int], A.AST, A.AST]]:
    """(signature, atom, its located ancestor) for every symbolic atom below ``node``."""
    return [(sig, n, at) for n, at in _walk(node) if n.ast_type == A.ASTType.SymbolicAtom if (sig := _signature(n.symbol))]


def _loc(path: str, node: A.AST) -> tuple[str, int, int]:
    return path, node.location.begin.line, node.location.begin.column


def format_clause(rule: A.AST) -> str:
    """A rule statement in canonical text: ``head :- l1, l2.`` (``;`` when a literal has a condition)."""
    head = str(rule.head)
    if not rule.body:
        return f"{head}."
    parts = [str(b) for b in rule.body]
    conditional = any(b.ast_type == A.ASTType.ConditionalLiteral for b in rule.body)
    return f"{head} :- {('; ' if conditional else ', ').join(parts)}."


# ------------------------------------------------------------------ steps 2-4: parse and check


@dataclass
class _Clause:
    text: str
    rule_id: str
    kind: str
    line: int
    end_line: int
    body_atoms: list[tuple[tuple[str, int], A.AST, A.AST]]
    node: A.AST


@dataclass
class ParsedFile:
    """A parsed rule source before the cross-file checks."""

    path: str
    text: str
    clauses: list[_Clause] = field(default_factory=list)
    problems: list[Diagnostic] = field(default_factory=list)
    syntax: bool = False

    @property
    def defined(self) -> set[tuple[str, int]]:
        out = set()
        for c in self.clauses:
            if c.kind == "aux":
                name, arity = c.rule_id.rsplit("/", 1)
                out.add((name, int(arity)))
        return out


@lru_cache(maxsize=1)
def encoding_predicates() -> frozenset[tuple[str, int]]:
    """Every predicate an encoding defines or reads, and those of the situation facts
    (:data:`walle_asp.situations.FACT_PREDICATES`): a rule file must not define these."""
    found: set[tuple[str, int]] = set()
    for path in sorted(encodings_dir().glob("*.lp")):
        def visit(stm: A.AST) -> None:
            if stm.ast_type == A.ASTType.Rule:
                for sig, _, _ in _atoms(stm.head):
                    found.add(sig)
            elif stm.ast_type == A.ASTType.Defined:
                found.add((stm.name, stm.arity))
        parse_ast(Source.from_file(path), visit)
    found -= set(RULE_HEADS)
    return frozenset(found | BODY_VOCABULARY | EFFECT_ONLY | set(OBSERVED) | FACT_PREDICATES)


def parse_rules(source: Source) -> ParsedFile:
    parsed = ParsedFile(source.name, source.text)
    forbidden = scan_forbidden(source.text, source.name)
    if forbidden:
        parsed.problems.extend(forbidden)
        return parsed
    statements: list[A.AST] = []
    try:
        parse_ast(source, statements.append)
    except RuleSyntaxError as exc:
        parsed.problems.extend(exc.diagnostics)
        parsed.syntax = True
        return parsed
    reserved = encoding_predicates()
    for stm in statements:
        kind = stm.ast_type
        if kind == A.ASTType.Comment:
            continue
        if kind == A.ASTType.Program and stm.name == "base" and not stm.parameters and stm.location.begin.line == 1:
            continue
        if kind != A.ASTType.Rule:
            parsed.problems.append(Diagnostic(*_loc(source.name, stm), f"'{str(stm).split()[0]}' is not allowed in a rule file (a rule file holds only rules and comments)"))
            continue
        clause = _check_rule(stm, source.name, reserved, parsed.problems)
        if clause is not None:
            parsed.clauses.append(clause)
    return parsed


def _check_rule(stm: A.AST, path: str, reserved: frozenset, problems: list[Diagnostic]) -> _Clause | None:
    head = stm.head
    where = _loc(path, stm)
    if head.ast_type != A.ASTType.Literal or head.atom.ast_type != A.ASTType.SymbolicAtom or head.sign != A.Sign.NoSign:
        if head.ast_type == A.ASTType.Literal and head.atom.ast_type == A.ASTType.BooleanConstant:
            problems.append(Diagnostic(*where, "an integrity constraint is not allowed in a rule file: a rule names itself in its head, e.g. fails(r_id, T) :- ..."))
        else:
            problems.append(Diagnostic(*where, f"unsupported head '{head}': expected fails(r_id, T), effect(r_id, T, E), may(r_id, T, E) or an auxiliary atom"))
        return None
    sig = _signature(head.atom.symbol)
    if sig is None:
        problems.append(Diagnostic(*where, f"unsupported head '{head}'"))
        return None
    body_atoms = [pair for b in stm.body for pair in _atoms(b)]
    if sig in RULE_HEADS:
        kind = RULE_HEADS[sig]
        first = head.atom.symbol.arguments[0]
        rule_id = str(first)
        if not _RULE_ID.match(rule_id):
            problems.append(Diagnostic(*where, f"the rule id '{rule_id}' in {sig[0]}/{sig[1]} must be a constant r_<lowercase letters, digits, _>"))
            return None
    elif sig in reserved:
        problems.append(Diagnostic(*where, f"a rule file must not define {sig[0]}/{sig[1]}: it belongs to the vocabulary or an encoding"))
        return None
    else:
        kind = "aux"
        rule_id = f"{sig[0]}/{sig[1]}"
        if not _AUX_ID.match(rule_id):
            problems.append(Diagnostic(*where, f"unsupported predicate name {sig[0]}"))
            return None
    for body_sig, _, node in body_atoms:
        if body_sig in OBSERVED:
            problems.append(Diagnostic(*_loc(path, node), f"a rule body must not read {body_sig[0]}/{body_sig[1]} ({OBSERVED[body_sig]}): rules predict from the state before the action"))
        elif body_sig in RULE_HEADS:
            problems.append(Diagnostic(*_loc(path, node), f"a rule body must not read {body_sig[0]}/{body_sig[1]}: use failed(T) in effect rules"))
        elif body_sig in EFFECT_ONLY and kind not in ("effect", "may"):
            problems.append(Diagnostic(*_loc(path, node), "failed/1 may only be read by effect rules (a failure or auxiliary rule reading it would depend on itself)"))
    return _Clause(format_clause(stm), rule_id, kind, stm.location.begin.line, stm.location.end.line, body_atoms, stm)


def _cross_check(files: Sequence[ParsedFile], extra_defined: Iterable[tuple[str, int]]) -> None:
    defined = set(BODY_VOCABULARY) | set(EFFECT_ONLY) | set(extra_defined)
    for f in files:
        defined |= f.defined
    owner: dict[str, tuple[str, str, int]] = {}
    for f in files:
        for c in f.clauses:
            for sig, _, node in c.body_atoms:
                if sig not in defined and sig not in OBSERVED and sig not in RULE_HEADS:
                    f.problems.append(Diagnostic(*_loc(f.path, node), f"atom used but defined nowhere: {sig[0]}/{sig[1]} (not in the vocabulary, not a head of any loaded rule file)"))
            if c.kind == "aux":
                continue
            seen = owner.get(c.rule_id)
            if seen is None:
                owner[c.rule_id] = (f.path, c.kind, c.line)
            elif seen[0] != f.path:
                f.problems.append(Diagnostic(f.path, c.line, 1, f"rule id {c.rule_id} is already used in {seen[0]}:{seen[2]}"))
            elif seen[1] != c.kind:
                f.problems.append(Diagnostic(f.path, c.line, 1, f"rule id {c.rule_id} names a {seen[1]} rule on line {seen[2]} and a {c.kind} rule here"))


def _ground_check(files: Sequence[ParsedFile]) -> None:
    session = Session()
    session.add(Source.from_file(encoding("base.lp")))
    for f in files:
        session.add(Source(f.path, f.text))
    session.ground()


def _raise(files: Sequence[ParsedFile]) -> None:
    problems = [d for f in files for d in f.problems]
    if not problems:
        return
    text = "; ".join(str(d) for d in problems)
    if any(f.syntax for f in files):
        raise RuleSyntaxError(text, problems)
    if all("not allowed in a rule file" in d.message and d.message.startswith(("'#", "'@")) for d in problems):
        raise ForbiddenConstructError(text, problems)
    if all(d.message.startswith("atom used but defined nowhere") for d in problems):
        raise UndefinedAtomError(text, problems)
    raise RuleFileError(text, problems)


# ------------------------------------------------------------------ comments: header, glosses


def _comment_lines(text: str) -> list[str]:
    return text.splitlines()


def _read_header(lines: list[str], first_statement: int) -> tuple[RuleFileHeader, int]:
    """The leading comment block, when a blank line separates it from the first rule."""
    block: list[str] = []
    i = 0
    while i < len(lines) and lines[i].lstrip().startswith("%") and i + 1 < first_statement:
        block.append(lines[i].strip())
        i += 1
    if not block or (i < len(lines) and lines[i].strip() != ""):
        return RuleFileHeader(), 0
    values: dict = {}
    notes: list[str] = []
    for line in block:
        match = _HEADER_LINE.match(line)
        if match and match["key"] in HEADER_KEYS and match["key"] not in values:
            value = match["value"]
            values[match["key"]] = tuple(s.strip() for s in value.split(",") if s.strip()) if match["key"] == "source" else value
        else:
            notes.append(line)
    return RuleFileHeader(**values, notes=tuple(notes)), i


def _parse_stats(text: str | None) -> dict:
    out: dict = {}
    if not text:
        return out
    for part in text.split(","):
        match = _STAT.match(part)
        if match:
            out[match.group(1)] = int(match.group(2))
    return out


def _build_ruleset(parsed: ParsedFile) -> RuleSet:
    lines = _comment_lines(parsed.text)
    first = min((c.line for c in parsed.clauses), default=len(lines) + 1)
    header, header_end = _read_header(lines, first)
    grouped: dict[str, dict] = {}
    previous_end = header_end
    for c in sorted(parsed.clauses, key=lambda c: c.line):
        comments: list[str] = []
        j = c.line - 2
        while j >= previous_end and lines[j].lstrip().startswith("%"):
            comments.insert(0, lines[j].strip())
            j -= 1
        previous_end = c.end_line
        entry = grouped.setdefault(c.rule_id, {"kind": c.kind, "clauses": [], "gloss": None, "notes": [], "stats": {}})
        entry["clauses"].append(c.text)
        for line in comments:
            match = _GLOSS.match(line)
            if match and match["id"] == c.rule_id:
                if entry["gloss"] is None:
                    entry["gloss"] = match["gloss"].strip()
                    entry["stats"] = _parse_stats(match["stats"])
            elif line not in entry["notes"]:
                entry["notes"].append(line)
    rules = []
    for rule_id, entry in grouped.items():
        rules.append(
            Rule(
                id=rule_id,
                kind=entry["kind"],
                clause="\n".join(sorted(set(entry["clauses"]))),
                gloss=entry["gloss"] or "",
                notes=tuple(entry["notes"]),
                provenance=Provenance(learner=header.learner, source=header.source, **entry["stats"]),
            )
        )
    return RuleSet(header=header, rules=tuple(sort_rules(rules)), path=parsed.path)


_KIND_ORDER = {"aux": 0, "fail": 1, "effect": 2, "may": 3}


def sort_rules(rules: Iterable[Rule]) -> list[Rule]:
    return sorted(rules, key=lambda r: (_KIND_ORDER[r.kind], r.id))


# ------------------------------------------------------------------ public API


def gate_sources(sources: Sequence[Source], *, extra_defined: Iterable[tuple[str, int]] = ()) -> list[RuleSet]:
    """Gate several rule sources loaded together; raise :class:`RuleFileError` listing every problem."""
    parsed = [parse_rules(s) for s in sources]
    if any(p.syntax for p in parsed):
        _raise(parsed)
    _cross_check(parsed, extra_defined)
    _raise(parsed)
    _ground_check(parsed)
    return [_build_ruleset(p) for p in parsed]


def gate_text(text: str, name: str = "<rules>", *, extra_defined: Iterable[tuple[str, int]] = ()) -> RuleSet:
    """Gate one rule text (an LLM's answer, an inducer's output)."""
    return gate_sources([Source(name, text)], extra_defined=extra_defined)[0]


def load_rules(path: str | Path) -> RuleSet:
    return gate_sources([Source.from_file(path)])[0]


def load_rule_files(paths: Sequence[str | Path]) -> list[RuleSet]:
    return gate_sources([Source.from_file(p) for p in paths])


def _stats_suffix(p: Provenance) -> str:
    parts = [f"{k} {v}" for k, v in (("support", p.support), ("contradicts", p.contradicts), ("covers", p.covers)) if v is not None]
    return f" [{', '.join(parts)}]" if parts else ""


def format_ruleset(ruleset: RuleSet) -> str:
    out: list[str] = []
    h = ruleset.header
    for key in HEADER_KEYS:
        value = getattr(h, key)
        if value:
            out.append(f"% {key}: {', '.join(value) if key == 'source' else value}")
    out.extend(h.notes)
    if out:
        out.append("")
    for rule in sort_rules(ruleset.rules):
        out.extend(rule.notes)
        gloss = f" {rule.gloss}" if rule.gloss else ""
        out.append(f"% {rule.id}:{gloss}{_stats_suffix(rule.provenance)}")
        out.extend(rule.clause.splitlines())
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


def write_ruleset(path: str | Path, ruleset: RuleSet) -> None:
    """Gate the formatted text, then write it atomically: a rule file on disk always passes the gate."""
    text = format_ruleset(ruleset)
    gate_text(text, str(path))
    atomic_write_text(path, text)


def format_text(text: str, name: str) -> str:
    return format_ruleset(gate_text(text, name))


def program_text(rulesets: Iterable[RuleSet]) -> str:
    """The clauses of ``rulesets``, ready to add to a Control."""
    return "\n".join(rule.clause for rs in rulesets for rule in rs.rules) + "\n"


@lru_cache(maxsize=65536)
def _counted_items(clause: str) -> tuple[frozenset[str], bool]:
    items: set[str] = set()
    open_item = False

    def visit(stm: A.AST) -> None:
        nonlocal open_item
        if stm.ast_type != A.ASTType.Rule:
            return
        for b in stm.body:
            for sig, node, _ in _atoms(b):
                if sig == ("count", 3):
                    arg = node.symbol.arguments[1]
                    if arg.ast_type == A.ASTType.SymbolicTerm or (arg.ast_type == A.ASTType.Function and not arg.arguments):
                        items.add(str(arg))
                    else:
                        open_item = True

    parse_ast(Source("<rules>", clause), visit)
    return frozenset(items), open_item


def referenced_items(rulesets: Iterable[RuleSet]) -> tuple[set[str], bool]:
    """Item constants named in ``count/3`` body literals, and whether some literal leaves the item open."""
    items: set[str] = set()
    open_item = False
    for rs in rulesets:
        for rule in rs.rules:
            named, unnamed = _counted_items(rule.clause)
            items |= named
            open_item = open_item or unnamed
    return items, open_item
