"""The error hierarchy: one base error with a stable code, and located diagnostics.

Every error the library raises derives from :class:`WalleError`; ``code`` is stable and
machine readable, the message is for people. Errors about a place in a file carry
:class:`Diagnostic` objects (path, line, column, message) so that the CLI can print
``FILE:LINE:COLUMN: message`` and ``--json`` can report them as data.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Diagnostic:
    path: str | None
    line: int | None
    column: int | None
    message: str

    def __str__(self) -> str:
        where = self.path or "<input>"
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        return f"{where}: {self.message}"

    def as_dict(self) -> dict:
        return {"path": self.path, "line": self.line, "column": self.column, "message": self.message}


class WalleError(Exception):
    """Base of every error raised by walle_asp."""

    code = "walle_error"
    exit_code = 1

    def __init__(self, message: str, diagnostics: list[Diagnostic] | tuple[Diagnostic, ...] = ()):
        self.diagnostics = tuple(diagnostics)
        if self.diagnostics and not message:
            message = "; ".join(str(d) for d in self.diagnostics)
        super().__init__(message)

    @property
    def message(self) -> str:
        return str(self)


class BadInputError(WalleError):
    """Input that cannot be used as given: a missing file, bad JSONL, a rejected rule file."""

    code = "bad_input"
    exit_code = 2


class RecordError(BadInputError):
    """A record (a JSONL line, a state file) that does not match its model."""

    code = "bad_record"


class RuleFileError(BadInputError):
    """A rule file or rule text that does not pass the gate; see ``diagnostics``."""

    code = "rule_rejected"


class RuleSyntaxError(RuleFileError):
    code = "rule_syntax"


class UnsafeVariableError(RuleFileError):
    code = "unsafe_variable"


class UndefinedAtomError(RuleFileError):
    code = "undefined_atom"


class ForbiddenConstructError(RuleFileError):
    code = "forbidden_construct"


class WorldError(BadInputError):
    """A world file (Mars world.yaml) or world name that cannot be loaded."""

    code = "bad_world"


class SolverError(WalleError):
    code = "solver_error"


class SolverTimeout(SolverError):
    code = "solver_timeout"


class EnvError(WalleError):
    code = "env_error"


class LLMError(WalleError):
    """An LLM call that failed (missing key, unreachable endpoint, bad answer)."""

    code = "llm_error"


class LLMConfigError(LLMError, BadInputError):
    code = "llm_config"
    exit_code = 2
