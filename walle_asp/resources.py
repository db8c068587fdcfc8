"""Where the shipped encodings and rule files are, from a wheel or from a source checkout."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


@lru_cache(maxsize=None)
def _folder(name: str) -> Path:
    for candidate in (_PACKAGE / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"walle_asp: cannot find the shipped folder {name!r} next to {_PACKAGE}")


def encodings_dir() -> Path:
    return _folder("encodings")


def rules_dir() -> Path:
    return _folder("rules")


def encoding(name: str) -> Path:
    path = encodings_dir() / name
    if not path.is_file():
        raise FileNotFoundError(f"walle_asp: no encoding {name!r} in {encodings_dir()}")
    return path


def shipped_rules(relative: str) -> Path:
    path = rules_dir() / relative
    if not path.is_file():
        raise FileNotFoundError(f"walle_asp: no rule file {relative!r} in {rules_dir()}")
    return path
