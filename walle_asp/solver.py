"""The solver gateway: the only module that creates clingo Controls.

Every call passes a logger; clingo's messages become located diagnostics, and errors become
typed exceptions (:class:`RuleSyntaxError` with path, line, column and clingo's text,
:class:`UnsafeVariableError` naming the variable, :class:`UndefinedAtomError` for an atom used
but defined nowhere). Solving has a time limit. Results are typed: :class:`SolveResult`.

Programs are given as :class:`Source` objects (a name for messages and the text), so that
a message about generated facts or a rule file names the right origin.
"""

from __future__ import annotations

import logging
import re
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import clingo

from .errors import (
    BadInputError,
    Diagnostic,
    RuleSyntaxError,
    SolverError,
    SolverTimeout,
    UndefinedAtomError,
    UnsafeVariableError,
)

log = logging.getLogger(__name__)

_LOCATION = re.compile(r"^(?P<path>.*?):(?P<line>\d+):(?P<col>\d+)(?:-(?:\d+:)?\d+)?: (?P<kind>error|warning|info|note): (?P<text>.*)$", re.S)


@dataclass(frozen=True)
class Source:
    """A program text with the name its messages should carry (a file path or a label)."""

    name: str
    text: str

    @classmethod
    def from_file(cls, path: str | Path) -> "Source":
        path = Path(path)
        try:
            return cls(str(path), path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise BadInputError(f"{path}: no such file", [Diagnostic(str(path), None, None, "no such file")]) from None
        except (OSError, UnicodeDecodeError) as exc:
            raise BadInputError(f"{path}: cannot read: {exc}") from None


@dataclass(frozen=True)
class Message:
    code: clingo.MessageCode
    text: str
    diagnostic: Diagnostic
    kind: str


@dataclass
class SolveResult:
    satisfiable: bool | None
    models: list[list[clingo.Symbol]] = field(default_factory=list)
    costs: list[list[int]] = field(default_factory=list)
    optimal: bool = False
    timed_out: bool = False
    seconds: float = 0.0
    ground_seconds: float = 0.0
    warnings: list[Diagnostic] = field(default_factory=list)
    statistics: dict = field(default_factory=dict)

    @property
    def model(self) -> list[clingo.Symbol]:
        if not self.models:
            raise SolverError("no model")
        return self.models[-1]

    @property
    def cost(self) -> list[int]:
        return self.costs[-1] if self.costs else []


class _Collector:
    """The logger: turns each clingo message into a located diagnostic."""

    def __init__(self) -> None:
        self.current: str = "<program>"
        self.messages: list[Message] = []

    def __call__(self, code: clingo.MessageCode, text: str) -> None:
        self.messages.append(_to_message(code, text, self.current))

    def errors(self) -> list[Message]:
        return [m for m in self.messages if m.kind == "error"]


def _to_message(code: clingo.MessageCode, text: str, current: str) -> Message:
    first, _, rest = text.partition("\n")
    match = _LOCATION.match(first)
    if not match:
        return Message(code, text.strip(), Diagnostic(current, None, None, text.strip()), "error" if code == clingo.MessageCode.RuntimeError else "info")
    path = match["path"]
    if path in ("<block>", "<string>"):
        path = current
    body = match["text"].strip()
    detail = rest.strip()
    if code == clingo.MessageCode.RuntimeError and "unsafe variables" in body:
        names = re.findall(r"note: '([^']+)' is unsafe", detail)
        body = f"unsafe variable{'s' if len(names) > 1 else ''} {', '.join(names)} in: " + detail.splitlines()[0].strip()
    elif detail:
        body = f"{body} {detail.splitlines()[0].strip()}"
    kind = match["kind"]
    if code == clingo.MessageCode.AtomUndefined:
        kind = "info"
    return Message(code, text.strip(), Diagnostic(path, int(match["line"]), int(match["col"]), body), kind)


def _raise_for(messages: list[Message], fallback: str) -> None:
    errors = [m for m in messages if m.kind == "error"]
    if not errors:
        raise SolverError(fallback)
    diags = [m.diagnostic for m in errors]
    text = "; ".join(str(d) for d in diags)
    if any("unsafe variable" in m.diagnostic.message for m in errors):
        raise UnsafeVariableError(text, diags)
    raise RuleSyntaxError(text, diags)


class Session:
    """A clingo Control with a logger: add sources, ground once, solve many times.

    Use it directly for multi-shot work (assumptions, externals); :func:`solve` is the
    one-shot shortcut.
    """

    def __init__(self, args: Sequence[str] = (), *, undefined_is_error: bool = False):
        self._log = _Collector()
        self.undefined_is_error = undefined_is_error
        self.control = clingo.Control(list(args), logger=self._log, message_limit=1000)
        self.ground_seconds = 0.0

    @property
    def messages(self) -> list[Message]:
        return self._log.messages

    def add(self, source: Source | str, part: str = "base", params: Sequence[str] = ()) -> None:
        if isinstance(source, str):
            source = Source("<program>", source)
        self._log.current = source.name
        before = len(self._log.messages)
        try:
            self.control.add(part, list(params), source.text)
        except RuntimeError:
            _raise_for(self._log.messages[before:], f"{source.name}: parsing failed")

    def add_all(self, sources: Iterable[Source | str]) -> None:
        for s in sources:
            self.add(s)

    def ground(self, parts: Sequence[tuple[str, Sequence[clingo.Symbol]]] = (("base", ()),), context: object | None = None) -> None:
        before = len(self._log.messages)
        start = time.perf_counter()
        try:
            self.control.ground([(n, list(a)) for n, a in parts], context=context)
        except RuntimeError:
            _raise_for(self._log.messages[before:], "grounding failed")
        finally:
            self.ground_seconds += time.perf_counter() - start
        undefined = [m for m in self._log.messages[before:] if m.code == clingo.MessageCode.AtomUndefined]
        if undefined and self.undefined_is_error:
            diags = [Diagnostic(m.diagnostic.path, m.diagnostic.line, m.diagnostic.column, "atom used but defined nowhere: " + m.text.rsplit("\n", 1)[-1].strip()) for m in undefined]
            raise UndefinedAtomError("; ".join(str(d) for d in diags), diags)

    def solve(
        self,
        *,
        timeout: float | None = None,
        assumptions: Sequence[tuple[clingo.Symbol, bool] | int] = (),
        on_model: Callable[[clingo.Model], None] | None = None,
        keep_all: bool = False,
        partial_ok: bool = False,
        shown: bool = True,
    ) -> SolveResult:
        """Solve; keep the last model (or all with ``keep_all``).

        With ``timeout``, a search still running is interrupted: with ``partial_ok`` the best
        model found so far is returned with ``timed_out=True``; otherwise :class:`SolverTimeout`.
        ``timeout=None`` solves in the calling thread with no limit: for the small repeated
        solves of a grounded world model, where starting a search thread would cost more than
        the search.
        """
        result = SolveResult(satisfiable=None, ground_seconds=self.ground_seconds)

        def _on_model(model: clingo.Model) -> None:
            atoms = model.symbols(shown=True) if shown else model.symbols(atoms=True)
            if keep_all or not result.models:
                result.models.append(atoms)
            else:
                result.models[-1] = atoms
            if model.cost:
                if keep_all or not result.costs:
                    result.costs.append(list(model.cost))
                else:
                    result.costs[-1] = list(model.cost)
            result.optimal = bool(model.optimality_proven)
            if on_model is not None:
                on_model(model)

        start = time.perf_counter()
        if timeout is None:
            outcome = self.control.solve(assumptions=list(assumptions), on_model=_on_model)
            result.seconds = time.perf_counter() - start
            result.satisfiable = bool(outcome.satisfiable)
            if result.satisfiable and result.costs:
                result.optimal = True if outcome.exhausted else result.optimal
            return result
        with self.control.solve(assumptions=list(assumptions), on_model=_on_model, async_=True) as handle:
            finished = handle.wait(timeout) if timeout is not None else handle.wait()
            if not finished:
                handle.cancel()
                result.timed_out = True
            outcome = handle.get()
        result.seconds = time.perf_counter() - start
        if result.timed_out:
            if not partial_ok:
                raise SolverTimeout(f"the solver did not finish within the time limit of {timeout:g} s")
            result.satisfiable = True if result.models else None
        else:
            result.satisfiable = bool(outcome.satisfiable)
            if result.satisfiable and result.costs:
                result.optimal = True if outcome.exhausted else result.optimal
        result.warnings = [m.diagnostic for m in self._log.messages if m.kind == "warning"]
        stats = self.control.statistics
        try:
            result.statistics = {"summary": dict(stats.get("summary", {}).get("times", {}))}
        except (AttributeError, TypeError):
            result.statistics = {}
        return result


def solve(
    sources: Iterable[Source | str],
    *,
    args: Sequence[str] = (),
    timeout: float | None = 30.0,
    undefined_is_error: bool = False,
    keep_all: bool = False,
    partial_ok: bool = False,
    context: object | None = None,
) -> SolveResult:
    """Add ``sources``, ground, solve once."""
    session = Session(args, undefined_is_error=undefined_is_error)
    session.add_all(sources)
    session.ground(context=context)
    return session.solve(timeout=timeout, keep_all=keep_all, partial_ok=partial_ok)


def check_syntax(source: Source) -> list[Diagnostic]:
    """Parse only (no grounding); return the diagnostics of a syntax error, or []."""
    collector = _Collector()
    collector.current = source.name
    try:
        clingo.ast.parse_string(source.text, lambda _stm: None, logger=collector, message_limit=1000)
    except RuntimeError:
        return [m.diagnostic for m in collector.errors()] or [Diagnostic(source.name, None, None, "parsing failed")]
    return []


def parse_ast(source: Source, callback: Callable[[clingo.ast.AST], None]) -> None:
    """Parse ``source`` with clingo.ast, raising :class:`RuleSyntaxError` with located messages."""
    collector = _Collector()
    collector.current = source.name
    try:
        clingo.ast.parse_string(source.text, callback, logger=collector, message_limit=1000)
    except RuntimeError:
        _raise_for(collector.messages, f"{source.name}: parsing failed")
