"""ASP ground terms as strings: validation and the canonical spelling.

A fact or action in a record is a ground ASP term written as clingo prints it
(``has(wood,2)``, no spaces). Most terms match a fast pattern; anything else goes
through ``clingo.parse_term`` once and is re-spelt the way clingo prints it.
"""

from __future__ import annotations

import re
from functools import lru_cache

import clingo

_IDENT = r"[a-z_][A-Za-z0-9_']*"
_ATOM = rf"(?:{_IDENT}|-?\d+)"
_FLAT = rf"{_IDENT}(?:\({_ATOM}(?:,{_ATOM})*\))?"
_NESTED = rf"{_IDENT}(?:\((?:{_FLAT}|-?\d+)(?:,(?:{_FLAT}|-?\d+))*\))?"
_FAST = re.compile(_NESTED)


class TermError(ValueError):
    """Raised with a message saying what was expected."""


@lru_cache(maxsize=65536)
def _slow_canonical(text: str) -> str:
    try:
        symbol = clingo.parse_term(text)
    except (RuntimeError, ValueError) as exc:  # clingo raises RuntimeError on syntax errors
        raise TermError(f"expected a ground ASP term such as has(wood,2), got {text!r}") from exc
    if symbol.type != clingo.SymbolType.Function or symbol.name == "":
        raise TermError(f"expected a ground ASP term with a name, such as near(table), got {text!r}")
    return str(symbol)


def canonical_term(text: str) -> str:
    """Return ``text`` as clingo spells it, or raise :class:`TermError`."""
    if not isinstance(text, str):
        raise TermError(f"expected a term as a string, got {type(text).__name__}")
    if _FAST.fullmatch(text):
        return text
    return _slow_canonical(text.strip())


def parse(text: str) -> clingo.Symbol:
    return clingo.parse_term(canonical_term(text))
