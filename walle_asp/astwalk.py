"""Small helpers over clingo.ast shared by the modules that read rules' meaning from their syntax."""

from __future__ import annotations

import clingo
import clingo.ast as A

COMPARISONS = {
    A.ComparisonOperator.LessThan: "<",
    A.ComparisonOperator.LessEqual: "<=",
    A.ComparisonOperator.GreaterThan: ">",
    A.ComparisonOperator.GreaterEqual: ">=",
    A.ComparisonOperator.Equal: "=",
    A.ComparisonOperator.NotEqual: "!=",
}
FLIPPED = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "=", "!=": "!="}
"""The operator that keeps a comparison true when its sides swap."""


def walk(node: A.AST):
    """``node`` and every node below it."""
    yield node
    for key in node.child_keys:
        child = getattr(node, key)
        if isinstance(child, A.AST):
            yield from walk(child)
        elif child is not None:
            for item in child:
                if isinstance(item, A.AST):
                    yield from walk(item)


def has_variable(node: A.AST) -> bool:
    return any(n.ast_type == A.ASTType.Variable for n in walk(node))


def ground_text(term: A.AST) -> str | None:
    """The term's text when it has no variable."""
    return None if has_variable(term) else str(term)


ANY = ("any",)
"""The pattern of a term that anything may match (see :func:`term_pattern`)."""


def plain_term(sym: clingo.Symbol) -> tuple:
    """A ground term as plain data, to match patterns against without calling into clingo."""
    if sym.type == clingo.SymbolType.Function:
        return ("f", sym.name, tuple(plain_term(a) for a in sym.arguments))
    if sym.type == clingo.SymbolType.Number:
        return ("n", sym.number)
    return ("x", str(sym))


def term_pattern(term: A.AST) -> tuple:
    """A term of a rule body as plain data: ("sym", ground term), ("fun", name, args) or ANY
    (a variable, arithmetic, a pool, an external function: anything may match it)."""
    if term.ast_type == A.ASTType.SymbolicTerm:
        return ("sym", plain_term(term.symbol))
    if term.ast_type == A.ASTType.Function and not term.external:
        return ("fun", term.name, tuple(term_pattern(t) for t in term.arguments))
    return ANY


def may_match(pattern: tuple, term: tuple, env: dict[str, tuple] | None = None) -> bool:
    """False only when ``pattern`` cannot unify with the ground ``term`` (both plain data). A
    ("var", name) pattern matches anything, or, given ``env``, binds ``name`` there and matches
    only the term it is bound to."""
    kind = pattern[0]
    if kind == "sym":
        return pattern[1] == term
    if kind == "fun":
        _, name, args = pattern
        if term[0] != "f" or term[1] != name or len(term[2]) != len(args):
            return False
        return all(may_match(p, t, env) for p, t in zip(args, term[2]))
    if kind == "var" and env is not None:
        return env.setdefault(pattern[1], term) == term
    return True
