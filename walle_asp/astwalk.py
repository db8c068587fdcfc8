"""Small helpers over clingo.ast shared by the modules that read rules' meaning from their syntax."""

from __future__ import annotations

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


def atoms(node: A.AST, name: str, arity: int) -> list[A.AST]:
    """The function terms of the symbolic atoms ``name/arity`` below ``node``."""
    return [
        n.symbol
        for n in walk(node)
        if n.ast_type == A.ASTType.SymbolicAtom and n.symbol.ast_type == A.ASTType.Function and n.symbol.name == name and len(n.symbol.arguments) == arity
    ]


def has_variable(node: A.AST) -> bool:
    return any(n.ast_type == A.ASTType.Variable for n in walk(node))


def ground_text(term: A.AST) -> str | None:
    """The term's text when it has no variable."""
    return None if has_variable(term) else str(term)
