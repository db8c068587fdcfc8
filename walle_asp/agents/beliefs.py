"""What a planner believes about a world's recipes: producers, requirements, costs, stations.

:class:`RecipeBook` is read off a knowledge graph (:mod:`walle_asp.kg`), so the common-sense
prior, learnt rules and a world's true rules all give a planner its beliefs the same way. The
MPC loop corrects it from the world model's feedback (:meth:`RecipeBook.absorb`): a missing
count becomes a requirement, a missing station a nearby requirement, a fluent to avoid a
constraint, an unconditional failure an impossible action, and the knowledge graph's hints
("diamond: collect(stone) produces it here") become producers.
"""

from __future__ import annotations

import re
from collections import defaultdict
from dataclasses import dataclass, field

from ..worldmodel import Judgement

_HINT = re.compile(r"^(?P<item>[a-z_][a-z0-9_]*): (?P<ways>.+) produces it here$")
_WAY = re.compile(r"(?P<action>[a-z_]+\([a-z_0-9,]*\)|[a-z_]+)(?: \(p (?P<p>[0-9.]+)\))?")


@dataclass
class RecipeBook:
    produces: dict[str, dict[str, tuple[int, float]]] = field(default_factory=lambda: defaultdict(dict))
    requires: dict[str, dict[str, int]] = field(default_factory=lambda: defaultdict(dict))
    nearby: dict[str, set[str]] = field(default_factory=lambda: defaultdict(set))
    consumes: dict[str, dict[str, int]] = field(default_factory=lambda: defaultdict(dict))
    impossible: set[str] = field(default_factory=set)
    avoid: dict[str, set[str]] = field(default_factory=lambda: defaultdict(set))
    needs: dict[str, set[str]] = field(default_factory=lambda: defaultdict(set))
    left_by: dict[str, dict[str, float]] = field(default_factory=lambda: defaultdict(dict))
    """material -> {collect or drink that leaves it where it worked: chance}"""

    @classmethod
    def from_kg(cls, kg, refuted: frozenset[str] | set[str] = frozenset()) -> "RecipeBook":
        """``refuted``: rule ids learning showed wrong; an edge resting on them alone is left out."""
        book = cls()
        for u, v, d in kg.edges():
            kind, amount = d["kind"], d["amount"]
            if d["rules"] and set(d["rules"]) <= refuted:
                continue
            if kind == "produces":
                p = 1.0 if d["probability"] is None else d["probability"]
                old = book.produces[v].get(u)
                if old is None or p > old[1]:
                    book.produces[v][u] = (amount or 1, p)
            elif kind == "requires":
                book.requires[u][v] = max(book.requires[u].get(v, 0), amount or 1)
            elif kind == "needs_nearby":
                book.nearby[u].add(v)
            elif kind == "consumes":
                book.consumes[u][v] = max(book.consumes[u].get(v, 0), amount or 1)
            elif kind == "leaves":
                p = 1.0 if d["probability"] is None else d["probability"]
                book.left_by[v][u] = max(book.left_by[v].get(u, 0.0), p)
        return book

    def copy(self) -> "RecipeBook":
        other = RecipeBook()
        for item, ways in self.produces.items():
            other.produces[item] = dict(ways)
        for a, reqs in self.requires.items():
            other.requires[a] = dict(reqs)
        for a, s in self.nearby.items():
            other.nearby[a] = set(s)
        for a, c in self.consumes.items():
            other.consumes[a] = dict(c)
        other.impossible = set(self.impossible)
        for a, s in self.avoid.items():
            other.avoid[a] = set(s)
        for a, s in self.needs.items():
            other.needs[a] = set(s)
        for m, ways in self.left_by.items():
            other.left_by[m] = dict(ways)
        return other

    def needed(self, action: str) -> dict[str, int]:
        """Items the action needs: what it requires and what it uses up."""
        out = dict(self.consumes.get(action, {}))
        for item, k in self.requires.get(action, {}).items():
            out[item] = max(out.get(item, 0), k)
        return out

    def absorb(self, action: str, judgement: Judgement) -> bool:
        """Learn from the world model's feedback on ``action``; return whether anything changed."""
        changed = False
        for r in judgement.missing:
            if r.kind == "count" and r.amount:
                if self.requires[action].get(r.subject, 0) < r.amount:
                    self.requires[action][r.subject] = r.amount
                    changed = True
            elif r.kind == "need":
                if r.subject.startswith("near(") and r.subject.endswith(")"):
                    station = r.subject[5:-1]
                    if station not in self.nearby[action]:
                        self.nearby[action].add(station)
                        changed = True
                elif r.subject not in self.needs[action]:
                    self.needs[action].add(r.subject)
                    changed = True
            elif r.kind == "avoid":
                if r.subject not in self.avoid[action]:
                    self.avoid[action].add(r.subject)
                    changed = True
            elif r.kind == "impossible" and action not in self.impossible:
                self.impossible.add(action)
                changed = True
        for hint in judgement.hints:
            match = _HINT.match(hint)
            if not match:
                continue
            item = match["item"]
            for way in _WAY.finditer(match["ways"]):
                p = float(way["p"]) if way["p"] else 1.0
                act = way["action"]
                if act not in self.produces[item]:
                    self.produces[item][act] = (1, p)
                    changed = True
        if not judgement.missing and not judgement.ok and action not in self.impossible:
            self.impossible.add(action)
            changed = True
        return changed
