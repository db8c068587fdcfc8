"""The translation benchmark's data and its measure of meaning.

A translation set (``tests/fixtures/llm/translate_set.json``) holds natural-language rules, each
with a reference clause, and one shared pool of transitions. A translated clause *means the right
thing* when, on that pool, it fires exactly where the reference does: the same transitions for a
failure rule, the same transitions and effects for an effect rule, whatever the rule ids. Both
are computed by clingo (``encodings/base.lp`` with the pool's facts).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import BadInputError, Diagnostic
from ..facts import items_of, transition_facts
from ..records import RuleSet, Transition
from ..resources import encoding
from ..rulefile import gate_text, program_text, referenced_items
from ..solver import Session, Source


class TranslateItem(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    id: str = Field(min_length=1)
    rule: str = Field(min_length=1, description="the rule in plain English")
    reference: str = Field(min_length=1, description="a clause with the intended meaning")


class TranslateSet(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    description: str = ""
    items: tuple[TranslateItem, ...]
    transitions: tuple[Transition, ...]


def load_translate_set(path: str | Path) -> TranslateSet:
    path = Path(path)
    try:
        return TranslateSet.model_validate_json(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BadInputError(f"{path}: no such file") from None
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(x) for x in first.get("loc", ())) or "(top level)"
        text = f"key '{where}': {first.get('msg', 'invalid value')}"
        raise BadInputError(f"{path}: {text}", [Diagnostic(str(path), None, None, text)]) from None


Firing = tuple[str, ...]


def fire_set(ruleset: RuleSet, transitions: Sequence[Transition]) -> frozenset[Firing]:
    """Where the rules fire: ``("fail", T)`` and ``("effect", T, E)``, rule ids left out."""
    named, open_item = referenced_items([ruleset])
    items = named | items_of(transitions) if open_item else named
    session = Session()
    session.add(Source.from_file(encoding("base.lp")))
    session.add(Source("<rules>", program_text([ruleset])))
    session.add(Source("<transitions>", transition_facts(transitions, outcome=False, items=items)))
    session.add(Source("<show>", "#defined effect/3.\n#show fails/2.\n#show effect/3.\n"))
    session.ground()
    fired: set[Firing] = set()
    for atom in session.solve(timeout=30).model:
        situation = atom.arguments[1].string
        if atom.name == "fails":
            fired.add(("fail", situation))
        else:
            fired.add(("effect", situation, str(atom.arguments[2])))
    return frozenset(fired)


def clause_fire_set(clause: str, transitions: Sequence[Transition], name: str = "<clause>") -> frozenset[Firing]:
    """:func:`fire_set` of one clause, gated first (a rejected clause raises RuleFileError)."""
    return fire_set(gate_text(clause, name), transitions)


def same_meaning(clause: str, reference: str, transitions: Sequence[Transition]) -> bool:
    return clause_fire_set(clause, transitions) == clause_fire_set(reference, transitions, "<reference>")
