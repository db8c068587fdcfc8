"""What a rule's gloss states besides words: the probability of a chance rule.

Glosses are written by people, the inducer and other tools; the forms read here are
``(p 0.1)``, ``with probability 0.1`` and the inducer's ``(observed after 10% of successes)``;
:func:`edge_chance` also reads those of a world's true rules (``walle-asp world rules``).
"""

from __future__ import annotations

import re

_PROBABILITY = (
    re.compile(r"observed after (\d+)% of successes"),
    re.compile(r"\(p (0?\.\d+|1(?:\.0*)?)\)"),
    re.compile(r"with probability (0?\.\d+|1(?:\.0*)?)"),
)


def chance_of(gloss: str) -> float | None:
    """The probability a chance rule's gloss states, if it states one."""
    for i, pattern in enumerate(_PROBABILITY):
        match = pattern.search(gloss)
        if match:
            value = float(match.group(1))
            return value / 100 if i == 0 else value
    return None


_TRUTH_PROBABILITY = re.compile(r"\(probability (0?\.\d+|1(?:\.0*)?)\)")
_TRUTH_CERTAIN = re.compile(r"\(certain[,;)]")


def edge_chance(gloss: str) -> float | None:
    """:func:`chance_of`, or the chance a world's true rule states: ``(probability 0.9)``, or 1 for
    ``(certain, unless ...)``, a chance rule only because an accident can hide its effect (a
    creature stepping in front, a vital ticking in the same step)."""
    stated = chance_of(gloss)
    if stated is not None:
        return stated
    match = _TRUTH_PROBABILITY.search(gloss)
    if match:
        return float(match.group(1))
    return 1.0 if _TRUTH_CERTAIN.search(gloss) else None
