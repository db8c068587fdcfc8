"""What a rule's gloss states besides words: the probability of a chance rule.

Glosses are written by people, the inducer and other tools; the forms read here are
``(p 0.1)``, ``with probability 0.1`` and the inducer's ``(observed after 10% of successes)``.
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
