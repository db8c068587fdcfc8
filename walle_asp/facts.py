"""Records to ASP facts, in one place, and strictly back.

A transition ``T`` becomes ``occurs(T,A)``, ``holds(T,F)`` for each fact before, and, when asked,
``outcome(T,ok|fail)`` and ``after(T,F)``. Situation ids are ASP strings. The output is sorted by
transition id, then as the record lists its facts (records keep facts sorted), so the same records
always give the same text.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import clingo

from .errors import RecordError
from .records import Transition


def asp_string(text: str) -> str:
    """``text`` as an ASP string literal."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def transition_facts(
    transitions: Iterable[Transition],
    *,
    outcome: bool = True,
    after: bool = False,
    items: Iterable[str] = (),
) -> str:
    lines: list[str] = []
    for t in sorted(transitions, key=lambda t: t.id):
        tid = asp_string(t.id)
        lines.append(f"occurs({tid},{t.action}).")
        lines.extend(f"holds({tid},{f})." for f in t.before)
        if outcome:
            lines.append(f"outcome({tid},{'ok' if t.success else 'fail'}).")
        if after:
            lines.extend(f"after({tid},{f})." for f in t.after)
    lines.extend(f"item({i})." for i in sorted(set(items)))
    return "\n".join(lines) + "\n"


def state_facts(situation: str, facts: Sequence[str], action: str | None = None) -> str:
    """Facts for one state (and optionally an action) outside any transition record."""
    tid = asp_string(situation)
    lines = [f"holds({tid},{f})." for f in sorted(set(facts))]
    if action is not None:
        lines.append(f"occurs({tid},{action}).")
    return "\n".join(lines) + "\n"


def items_of(transitions: Iterable[Transition]) -> set[str]:
    """Every item named in a ``has(I,N)`` fact before or after."""
    found = set()
    for t in transitions:
        for f in t.before + t.after:
            if f.startswith("has(") and "," in f:
                found.add(f[4:].split(",", 1)[0])
    return found


def transitions_from_symbols(symbols: Iterable[clingo.Symbol]) -> list[Transition]:
    """Rebuild transition records from ``occurs/holds/outcome/after`` atoms (strict)."""
    parts: dict[str, dict] = {}

    def entry(sym: clingo.Symbol) -> dict:
        if sym.arguments[0].type != clingo.SymbolType.String:
            raise RecordError(f"expected a string situation id in {sym}")
        return parts.setdefault(sym.arguments[0].string, {"before": [], "after": []})

    for sym in symbols:
        if sym.type != clingo.SymbolType.Function or len(sym.arguments) != 2:
            continue
        if sym.name == "occurs":
            e = entry(sym)
            if "action" in e:
                raise RecordError(f"two actions for situation {sym.arguments[0]}")
            e["action"] = str(sym.arguments[1])
        elif sym.name == "holds":
            entry(sym)["before"].append(str(sym.arguments[1]))
        elif sym.name == "after":
            entry(sym)["after"].append(str(sym.arguments[1]))
        elif sym.name == "outcome":
            value = str(sym.arguments[1])
            if value not in ("ok", "fail"):
                raise RecordError(f"expected outcome ok or fail, got {sym}")
            entry(sym)["success"] = value == "ok"
    out = []
    for tid in sorted(parts):
        data = parts[tid]
        missing = [k for k in ("action", "success") if k not in data]
        if missing:
            raise RecordError(f"situation {tid!r} has no {' and no '.join(missing)}")
        out.append(Transition(id=tid, **data))
    return out
