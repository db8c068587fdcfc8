"""The mode bias: which body literals the symbolic inducer may use, and what each one says.

Literal families over the shared vocabulary (``count/3`` for inventory, ``holds/2`` for fluents):

* ``lacks``: ``count(T,I,N), N < k``  (fewer than k of item I; tools held are items too)
* ``holds_at_least``: ``count(T,I,N), N >= k``
* ``holds``: ``holds(T,F)`` and ``absent``: ``not holds(T,F)`` for a fluent other than ``has/2``
  (``near(M)``, ``facing(X)``, ``on(M)``, ``sees(C)``, ``sleeping``, ...)

A literal whose fluent names the argument of a unary action (``go_to(tree)`` and
``reachable(tree)``) can be *lifted*: ``occurs(T,go_to(X)), not holds(T,reachable(X))``.

:class:`ModeBias` declares what is allowed; its defaults are generic (every fluent name seen,
every item seen, thresholds 1..max_count). ``min_unexplained``: an action never seen to succeed gets rules only once it has failed this many
times (before, any body would be a guess, and the most general one, "always fails", would keep an
agent from ever trying it again). ``decisive_support``: literals that explain exactly the same
failures, fewer than this many, are not told apart by a guess: their conjunction (at most
``max_specific_literals``) is proposed instead. ``passive_actions`` name the actions that change no
inventory on purpose: an item that changes during them drifts on its own (vitals that time wears
down), and the effect inducer only gives it chance rules. Per-environment bias can come from a YAML file with the
same fields.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import BadInputError
from ..records import Transition


class ModeBias(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    max_literals: int = 2
    max_count: int = 9
    count_families: tuple[str, ...] = ("lacks", "holds_at_least")
    fluent_names: tuple[str, ...] | None = None
    excluded_fluent_names: tuple[str, ...] = ("known",)
    weak_fluent_names: tuple[str, ...] = ("reachable", "sees", "on")
    """Fluents a failure rule may read at one literal's more size: what the agent's map happens to
    show (a target reachable, a creature in sight) and the ground it stands on (which changes with
    every step) explain failures by coincidence; a missing item, even a resource, is the likelier cause."""
    lift: bool = True
    min_support: int = 1
    min_unexplained: int = 3
    decisive_support: int = 3
    max_specific_literals: int = 6
    passive_actions: tuple[str, ...] = ("go_to", "move", "noop")
    chance_actions: tuple[str, ...] = ("shelter", "sleep")
    """Actions whose inventory changes are what happened meanwhile (a night waited out, a sleep
    until woken: hunger, thirst and healing go on for as long as it lasts), not what the action
    does: the effect inducer gives them chance rules only."""
    inventory_cap: int | None = 9
    """No item is held above it (Crafter's inventory limit): a gain of K is claimed only where it
    fits under the cap, and a gain that fills the inventory up to it is read as one gain."""
    station_actions: tuple[str, ...] = ("place",)
    """Actions that put their argument down near the player: what a missing-nearby literal is
    likeliest to be about (see failures._weight)."""
    making_actions: tuple[str, ...] = ("make",)
    """Actions that give the player their argument: no failure body blames the want of the
    argument itself (see failures._without_the_product)."""
    gathering_actions: tuple[str, ...] = ("collect",)
    """Actions that take their argument from the map: no failure body blames the want of that
    material held either. In w912 (learn seed 1) every collect of diamonds came after diamonds
    were had elsewhere, and a lifted "collect(X) fails with fewer than 3 X" fitted the run and
    said that every material needs some of itself."""
    vitals: tuple[str, ...] = ("health", "food", "drink", "energy")
    """Quantities the world changes by itself (harm, hunger, thirst, fatigue): the one success of
    a place or a make shows no cost of them (see effects._lone_costs), though a vital seldom
    changes during the few walks recorded and so may not show as drifting."""
    movers: tuple[str, ...] = ("cow", "zombie", "skeleton", "arrow")
    """Things that walk or fly in front of the player: a state facing one shows nothing of the
    material in that cell, so a success that ends facing one is no evidence on what the action
    leaves in front of the player (see effects._fluent_effects)."""
    alike_makes: tuple[tuple[str, ...], ...] = (("wood_pickaxe", "wood_sword"), ("stone_pickaxe", "stone_sword"), ("iron_pickaxe", "iron_sword"))
    """Makes that need the same stations (a tier's pickaxe and sword: so in Crafter, in Mars's worlds
    and in ours): the prior's "needs station S" for one is dropped once another of its group was
    made away from S, unless a failure only it explains holds it (see align._unheld_alike)."""
    max_candidates_per_action: int = 60
    known_stations: tuple[str, ...] | None = None
    """Stations known to be put down by the player before any was seen to be (the furnace of the
    prior's "an iron pickaxe needs a furnace nearby"): missing nearby, they are as likely a cause
    as a station seen placed (where a furnace costs four iron and was never placed, "a wood pickaxe
    fails with no furnace near", not "fails holding an iron"; see failures.item_roles). None (not
    given): the aligner fills it from the prior's station requirements; ``()`` names none."""
    suspect_tools: dict[str, tuple[str, ...]] | None = None
    """Per action kind (``collect``), the tools its requirements are about, as the prior knows them
    (mining needs pickaxes): of the tools missing at every failure of an action of that kind never
    seen to work, only these are suspected, when any of them is missing (see
    ``failures._missing_tools``). A kind not named: every missing tool is a suspect, and where a
    few failures leave several suspects none is preferred to another, a tool or otherwise (the
    prior believes the kind needs nothing; see ``failures._specific_where_ambiguous``). None (not
    given): the aligner fills it from the prior's requirement rules; ``{}`` names none."""

    @classmethod
    def from_file(cls, path: str | Path) -> "ModeBias":
        try:
            data = yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}
            return cls.model_validate(data)
        except FileNotFoundError:
            raise BadInputError(f"{path}: no such file") from None
        except yaml.YAMLError as exc:
            raise BadInputError(f"{path}: not YAML: {exc}") from None
        except ValidationError as exc:
            first = exc.errors()[0]
            key = ".".join(str(x) for x in first["loc"])
            raise BadInputError(f"{path}: key '{key}': {first['msg']}") from None

    def allows_fluent(self, name: str) -> bool:
        if name in self.excluded_fluent_names:
            return False
        return self.fluent_names is None or name in self.fluent_names


@dataclass(frozen=True)
class Literal:
    """One body literal. ``family`` is lacks / holds_at_least / holds / absent."""

    family: str
    subject: str
    k: int = 0

    @property
    def sort_key(self) -> tuple:
        order = {"lacks": 0, "holds_at_least": 1, "absent": 2, "holds": 3}
        return (order[self.family], self.subject, self.k)

    def true_in(self, view: "StateView") -> bool:
        if self.family == "lacks":
            return view.counts.get(self.subject, 0) < self.k
        if self.family == "holds_at_least":
            return view.counts.get(self.subject, 0) >= self.k
        if self.family == "holds":
            return self.subject in view.fluents
        return self.subject not in view.fluents

    def asp(self, var: str, argument: str | None = None) -> str:
        """The literal as clause text; with ``argument`` (the action's constant) replaced by X."""
        subject = self.subject
        if argument is not None:
            subject = lift_text(subject, argument)
        if self.family == "lacks":
            return f"count(T,{subject},{var}), {var} < {self.k}"
        if self.family == "holds_at_least":
            return f"count(T,{subject},{var}), {var} >= {self.k}"
        if self.family == "holds":
            return f"holds(T,{subject})"
        return f"not holds(T,{subject})"

    def words(self) -> str:
        if self.family == "lacks":
            return f"fewer than {self.k} {self.subject}"
        if self.family == "holds_at_least":
            return f"at least {self.k} {self.subject}"
        if self.family == "holds":
            return self.subject
        return f"not {self.subject}"

    def slug(self) -> str:
        subject = self.subject.replace("(", "_").replace(")", "").replace(",", "_")
        return {"lacks": f"lacks_{subject}_{self.k}", "holds_at_least": f"{subject}_ge_{self.k}", "holds": subject, "absent": f"no_{subject}"}[self.family]

    def mentions(self, argument: str) -> bool:
        return lift_text(self.subject, argument) != self.subject


def lift_text(text: str, argument: str) -> str:
    """Replace the whole-word constant ``argument`` in a term text by the variable X."""
    import re

    return re.sub(rf"(?<![A-Za-z0-9_']){re.escape(argument)}(?![A-Za-z0-9_'(])", "X", text)


@dataclass(frozen=True)
class StateView:
    counts: dict[str, int]
    fluents: frozenset[str]


def view_of(t: Transition) -> StateView:
    counts: dict[str, int] = {}
    fluents = set()
    for fact in t.before:
        if fact.startswith("has(") and fact.endswith(")") and "," in fact:
            item, _, n = fact[4:-1].rpartition(",")
            if n.lstrip("-").isdigit() and "(" not in item:
                counts[item] = int(n)
                continue
        fluents.add(fact)
    return StateView(counts, frozenset(fluents))


def fluent_name(fact: str) -> str:
    return fact.split("(", 1)[0]


def candidate_literals(views: Sequence[StateView], failures: Iterable[int], bias: ModeBias, items: Iterable[str], drifting: Iterable[str] = ()) -> list[Literal]:
    """Literals true in at least one failure of the action (the others can cover nothing).

    A drifting item (a vital that time wears down) only appears at its cap, ``N >= max``: what
    such a count says between its bounds is mostly the time of day, a coincidence a rule would
    only pretend to explain (sleeping at full energy is the case it keeps)."""
    failures = list(failures)
    drifting = set(drifting)
    out: set[Literal] = set()
    fluents_seen = set().union(*(v.fluents for v in views)) if views else set()
    fluents_seen |= {f"near({station})" for station in bias.known_stations or ()}  # missing even where never seen
    cap = {item: max((v.counts.get(item, 0) for v in views), default=0) for item in drifting}
    for i in failures:
        v = views[i]
        for item in items:
            c = v.counts.get(item, 0)
            if item in drifting:
                if "holds_at_least" in bias.count_families and cap[item] > 0 and c >= cap[item]:
                    out.add(Literal("holds_at_least", item, cap[item]))
                continue
            if "lacks" in bias.count_families:
                out.update(Literal("lacks", item, k) for k in range(c + 1, bias.max_count + 1))
            if "holds_at_least" in bias.count_families:
                out.update(Literal("holds_at_least", item, k) for k in range(1, min(c, bias.max_count) + 1))
        for f in v.fluents:
            if bias.allows_fluent(fluent_name(f)):
                out.add(Literal("holds", f))
        for f in fluents_seen - v.fluents:
            if bias.allows_fluent(fluent_name(f)):
                out.add(Literal("absent", f))
    return sorted(out, key=lambda lit: lit.sort_key)
