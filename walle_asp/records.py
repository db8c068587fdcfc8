"""The records: one pydantic model per record, strict in and out.

A transition file is JSONL, one :class:`Transition` a line::

    {"id": "s1-e0-t17", "before": ["has(wood,1)", "near(table)"], "action": "make(wood_pickaxe)",
     "success": true, "after": ["has(wood_pickaxe,1)", "near(table)"], "feedback": "..."}

Facts and actions are ground ASP terms as strings, stored in clingo's spelling and sorted,
so equal states have equal records. An inventory item with count 0 is absent: ``has(I,N)``
only for ``N >= 1``. Keys a record does not declare are kept in ``extra`` and written back.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .errors import BadInputError, Diagnostic, RecordError
from .terms import TermError, canonical_term

RULE_ID_PATTERN = r"^r_[a-z0-9_]+$"
AUX_ID_PATTERN = r"^[a-z_][A-Za-z0-9_']*/\d+$"
RULE_KIND = Literal["fail", "effect", "may", "aux"]


class Record(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


def _canonical_facts(values: Any) -> tuple[str, ...]:
    if not isinstance(values, (list, tuple)):
        raise ValueError("expected a list of fact strings")
    out = set()
    for value in values:
        try:
            out.add(canonical_term(value))
        except TermError as exc:
            raise ValueError(str(exc)) from None
    return tuple(sorted(out))


class Transition(Record):
    """One situation: the facts before, the action, whether it succeeded, the facts after."""

    id: str = Field(min_length=1)
    before: tuple[str, ...]
    action: str
    success: bool
    after: tuple[str, ...] = ()
    feedback: str | None = None
    env: str | None = None
    world: str | None = None
    episode: int | None = None
    step: int | None = None
    steps: int | None = Field(default=None, description="primitive steps the action took")
    stochastic: bool = Field(default=False, description="the outcome was drawn at random by the world")
    observation: str | None = None
    extra: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="before")
    @classmethod
    def _collect_extra(cls, data: Any) -> Any:
        if isinstance(data, dict):
            known = set(cls.model_fields)
            unknown = {k: v for k, v in data.items() if k not in known}
            if unknown:
                data = {k: v for k, v in data.items() if k in known}
                data["extra"] = {**data.get("extra", {}), **unknown}
        return data

    @field_validator("before", "after", mode="before")
    @classmethod
    def _facts(cls, value: Any) -> tuple[str, ...]:
        return _canonical_facts(value)

    @field_validator("action", mode="before")
    @classmethod
    def _action(cls, value: Any) -> str:
        try:
            return canonical_term(value)
        except TermError as exc:
            raise ValueError(str(exc)) from None

    def to_json(self) -> str:
        data = self.model_dump(exclude_defaults=True, exclude={"extra"})
        data.setdefault("after", [])
        data["before"] = list(self.before)
        data["after"] = list(self.after)
        data.update(self.extra)
        return json.dumps(data, separators=(", ", ": "), ensure_ascii=False)

    @property
    def action_name(self) -> str:
        return self.action.split("(", 1)[0]


class Trajectory(Record):
    """An episode: where it was recorded and its transitions in order."""

    env: str
    world: str
    seed: int
    policy: str
    episode: int = 0
    transitions: tuple[Transition, ...] = ()


class Provenance(Record):
    learner: str | None = None
    source: tuple[str, ...] = ()
    support: int | None = None
    contradicts: int | None = None
    covers: int | None = None


class Rule(Record):
    """A rule of a rule file: its id (named in its head), its canonical clause text and gloss."""

    id: str = Field(pattern=f"{RULE_ID_PATTERN}|{AUX_ID_PATTERN}")
    clause: str
    kind: RULE_KIND = "fail"
    gloss: str = ""
    notes: tuple[str, ...] = ()
    provenance: Provenance = Provenance()


class RuleFileHeader(Record):
    env: str | None = None
    world: str | None = None
    learner: str | None = None
    source: tuple[str, ...] = ()
    date: str | None = None
    title: str | None = None
    notes: tuple[str, ...] = ()


class RuleSet(Record):
    header: RuleFileHeader = RuleFileHeader()
    rules: tuple[Rule, ...] = ()
    path: str | None = None

    def ids(self) -> list[str]:
        return [r.id for r in self.rules]

    def by_id(self, rule_id: str) -> Rule:
        for rule in self.rules:
            if rule.id == rule_id:
                return rule
        raise KeyError(rule_id)


class RuleStats(Record):
    id: str
    fires: int
    support: int
    contradicts: int
    refuted: bool = False
    kind: RULE_KIND = "fail"
    path: str | None = None


class Explanation(Record):
    """Why a rule fired on a transition it contradicts: the transition and the facts that matched."""

    rule: str
    transition: str
    facts: tuple[str, ...]


class CheckReport(Record):
    ok: bool
    rules: tuple[RuleStats, ...] = ()
    transitions: int = 0
    deterministic: int = 0
    accuracy: float | None = None
    accuracy_deterministic: float | None = None
    precision: float | None = None
    recall: float | None = None
    true_positive: int = 0
    false_positive: int = 0
    true_negative: int = 0
    false_negative: int = 0
    mispredicted: tuple[str, ...] = ()
    explanations: tuple[Explanation, ...] = ()
    errors: tuple[dict, ...] = ()
    warnings: tuple[dict, ...] = ()
    files: tuple[str, ...] = ()


# ---------------------------------------------------------------- JSONL in and out


def _field_of(error: dict) -> str:
    loc = [str(x) for x in error.get("loc", ()) if x != "__root__"]
    return ".".join(loc) if loc else "(record)"


def iter_transitions(path: str | os.PathLike) -> Iterator[Transition]:
    """Read a JSONL transition file; a bad line raises :class:`RecordError` naming file, line and field."""
    path = Path(path)
    try:
        handle = path.open("r", encoding="utf-8")
    except FileNotFoundError:
        raise BadInputError(f"{path}: no such file", [Diagnostic(str(path), None, None, "no such file")]) from None
    except OSError as exc:
        raise BadInputError(f"{path}: cannot read: {exc.strerror}") from None
    seen: dict[str, int] = {}
    with handle:
        for number, line in enumerate(handle, start=1):
            if not line.strip():
                continue
            try:
                record = Transition.model_validate_json(line)
            except ValidationError as exc:
                first = exc.errors()[0]
                field = _field_of(first)
                message = first.get("msg", "invalid value")
                if first.get("type") == "json_invalid":
                    text = f"invalid JSON: {first.get('ctx', {}).get('error', message)}"
                else:
                    text = f"field '{field}': {message}"
                raise RecordError(f"{path}:{number}: {text}", [Diagnostic(str(path), number, None, text)]) from None
            if record.id in seen:
                text = f"field 'id': duplicate transition id {record.id!r} (first on line {seen[record.id]})"
                raise RecordError(f"{path}:{number}: {text}", [Diagnostic(str(path), number, None, text)])
            seen[record.id] = number
            yield record


def read_transitions(paths: Iterable[str | os.PathLike] | str | os.PathLike) -> list[Transition]:
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    out: list[Transition] = []
    ids: dict[str, str] = {}
    for p in paths:
        for record in iter_transitions(p):
            if record.id in ids:
                raise RecordError(f"{p}: transition id {record.id!r} also appears in {ids[record.id]}")
            ids[record.id] = str(p)
            out.append(record)
    return out


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_transitions(path: str | os.PathLike, transitions: Iterable[Transition]) -> None:
    atomic_write_text(path, "".join(t.to_json() + "\n" for t in transitions))


def write_json(path: str | os.PathLike, data: Any) -> None:
    atomic_write_text(path, json.dumps(data, indent=2, sort_keys=False) + "\n")
