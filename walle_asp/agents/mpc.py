"""Model-predictive control: propose, judge, feed back, re-propose, then commit.

Each decision: the planner proposes an action; the world model checks it (and, with look-ahead
``k > 1``, the next ``k - 1`` actions the planner would take in the states the model predicts);
when a step is predicted to fail, the world model's feedback (the rule, the unmet conditions, the
knowledge graph's hints) is absorbed into the planner's beliefs and the planner proposes again,
up to ``rounds`` times. An action the model predicts to succeed but to cost too much of a vital
(see :meth:`MPC.harm`) is turned down the same way. Without a world model (the common-sense agent) the first proposal is
committed as it is.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from ..glosses import chance_of
from ..worldmodel import Judgement, WorldModel
from .planner import EXPLORE, Planner, Step, View


VITALS = ("health", "food", "drink", "energy")
HARM_HEALTH = 2
HARM_VITAL = 3
VITAL_FLOOR = 3
RISKY_CHANCE = 0.25
"""A possible loss of food or drink seen after at least this share of successes is judged at its
full size: a fight that ate six of eight food in a third of the kills seen is not a loss of two.
(Health is still weighed by its chance: over a skill of many steps it is lost to hunger, thirst
and blows as well, and a sleep "seen to cost health" would be turned down.)"""
PASSING_TIME = ("shelter", "sleep")
"""Skills that mostly let time pass (a night walled in, a sleep)."""
SETTLED_SUPPORT = 8
"""Successes a learnt certain effect must rest on before what it leaves out is taken as never
happening: a collect that gives wood or diamond at even odds shows only diamond four times in
sixteen runs of four."""


@dataclass
class Decision:
    action: str
    goal: str
    rounds: int
    feedback: list[str] = field(default_factory=list)
    predicted_ok: bool | None = None
    seek: str | None = None
    beside: tuple[str, ...] = ()
    """The proposal's stations to keep near on its walk (see ``Step.beside``)."""


@dataclass
class MPC:
    planner: Planner
    model: WorldModel | None = None
    rounds: int = 4
    lookahead: int = 1
    judge_harm: bool = True
    _chance_of: tuple = field(default=(None, {}), init=False, repr=False)
    """(model, rule id -> chance of each possible-effect rule), read from the glosses once a model."""
    _tentative_of: tuple = field(default=(None, frozenset()), init=False, repr=False)
    """(model, ids of its effect rules induced from fewer than SETTLED_SUPPORT successes)."""

    def decide(self, facts: list[str], unlocked: Iterable[str], blocked: set[str], hurt: bool = False) -> Decision:
        unlocked = set(unlocked)
        feedback: list[str] = []
        rejected: set[str] = set()
        for round_ in range(1, self.rounds + 1):
            step = self.planner.propose(facts, unlocked, blocked | rejected, hurt)
            if step is None:
                return Decision(EXPLORE, "nothing in reach", round_, feedback)
            if step.action == EXPLORE or self.model is None:
                return Decision(step.action, step.goal, round_, feedback, seek=step.seek, beside=step.beside)
            failing = self._first_failure(facts, step, unlocked, blocked | rejected)
            if failing is None:
                harm = self.harm(facts, step.action, step.goal)
                futile = None if harm else self.futile(facts, step)
                if harm is None and futile is None:
                    return Decision(step.action, step.goal, round_, feedback, predicted_ok=True, beside=step.beside)
                feedback.append(f"{step.action} is predicted to cost {harm or futile}")
                rejected.add(step.action)
                if futile is not None:
                    self._forget_producer(step)
                continue
            action, judgement = failing
            feedback.append(judgement.feedback(action))
            changed = self.planner.book.absorb(action, judgement)
            if not changed or action == step.action:
                rejected.add(action)
        return Decision(EXPLORE, "every proposal predicted to fail", self.rounds, feedback, predicted_ok=False)

    def harm(self, facts: Iterable[str], action: str, goal: str = "") -> str | None:
        """What ``action`` is predicted to cost (certain effects, and possible ones weighted by the
        chance their gloss gives) when that is too much:
        HARM_HEALTH health or more, or HARM_VITAL or more of another vital that it leaves below
        VITAL_FLOOR, or two or more that are all of it; None when the cost is bearable. A possible
        loss weighs its chance times its size, a loss of food or drink its whole size from
        RISKY_CHANCE up. A night in the shelter, or a sleep, done to
        survive is judged on health alone: the food and drink it costs are the hours passing, which
        any other choice pays as well. A fight to defend (``survive: defend``) is judged on every
        vital but health: the health it costs is the attacker's doing, and walking away from a
        zombie pays it too (turned down as "costs 3 health", a defence left the player to be hit
        to death); the food a fight costs is the fight's own (in ``survival`` a skeleton that
        never shoots is eaten when attacked, six food a bite, and "defending" against one starved
        the player)."""
        if not self.judge_harm or self.model is None:
            return None
        facts = self._as_done(facts, action)
        counts = View.of(facts).counts
        hours_only = goal.startswith("survive:") and action in PASSING_TIME
        defending = goal.startswith("survive: defend")
        worst: dict[str, float] = {}
        for _rule, change, item, n, chance, _certain in self._changes(facts, action):
            if (hours_only and item != "health") or (defending and item == "health"):
                continue
            if change == "lost" and item in VITALS and n is not None:
                full = item != "health" and chance >= RISKY_CHANCE
                worst[item] = max(worst.get(item, 0), n if full else chance * n)
        for item, loss in sorted(worst.items()):
            left = counts.get(item, 0) - loss
            if (item == "health" and loss >= HARM_HEALTH) or (
                    item != "health" and left < VITAL_FLOOR and (loss >= HARM_VITAL or (loss >= 2 and left <= 0))):
                return f"{loss:g} {item}"
        return None

    def futile(self, facts: Iterable[str], step: Step) -> str | None:
        """When ``step`` is done for an item (``have(X,N)``) or for drink or food (``survive: X``)
        and the model predicts its action to give none of X while it predicts what else the action
        certainly does (a learnt effect only once seen SETTLED_SUPPORT times), or to lose X: why not
        (drinking water where water dries the player out)."""
        item = _goal_item(step.goal)
        if item is None:
            return None
        if self.model is None or step.action.split("(")[0] not in ("collect", "drink", "eat", "attack"):
            return None
        book = self.planner.book
        if book is not None and step.action not in book.produces.get(item, {}):
            return None  # a means to a producer (grass for the sapling of a plant to eat)
        facts = self._as_done(facts, step.action)
        changes = self._changes(facts, step.action)
        tentative = self._tentative()
        certain = any(sure and rule not in tentative for rule, *_, sure in changes)
        if _most(changes, "gained", item) > 0:
            return None
        lost = _most(changes, "lost", item)
        if lost < 0.5 and View.of(facts).count(item) == 0:
            lost = self._loss_if_held(facts, step.action, item)
        if lost >= 0.5:
            return f"{lost:g} {item} (not a gain of it)"
        return f"no gain of {item}" if certain else None

    def _forget_producer(self, step: Step) -> None:
        """The model says ``step``'s action gives none of what it was done for: the planner stops
        believing it does (for this episode), so that its next proposal is another way to the item
        rather than the same one turned down again."""
        item = _goal_item(step.goal)
        book = self.planner.book
        if item is not None and book is not None:
            book.produces.get(item, {}).pop(step.action, None)

    @staticmethod
    def _as_done(facts: Iterable[str], action: str) -> list[str]:
        """The state an action is judged in. A skill on a target (collect, drink, eat, attack) first
        walks to face it, and its records are taken there: a ripe plant to eat is faced when eaten."""
        facts = list(facts)
        name, _, arg = action.partition("(")
        if name not in ("collect", "drink", "eat", "attack") or not arg.endswith(")"):
            return facts
        target = arg[:-1]
        if action == "eat(plant)" and "reachable(ripe_plant)" in facts:
            target = "ripe_plant"
        if f"facing({target})" in facts or f"reachable({target})" not in facts:
            return facts
        return sorted([f for f in facts if not f.startswith("facing(")] + [f"facing({target})"])

    def _loss_if_held(self, facts: Iterable[str], action: str, item: str) -> float:
        """The loss of ``item`` the model predicts for ``action`` had one been held: a rule that
        takes it away cannot fire while none is held, and still says the action gives none."""
        prefix = f"has({item},"
        held = [f for f in facts if not f.startswith(prefix)] + [f"has({item},1)"]
        return _most(self._changes(sorted(held), action), "lost", item)

    def _changes(self, facts: Iterable[str], action: str) -> list[tuple[str, str, str | None, int | None, float, bool]]:
        return predicted_changes(self.model, facts, action, self._chances())

    def _tentative(self) -> frozenset[str]:
        """The model's effect rules induced from fewer than SETTLED_SUPPORT successes. Rules not
        induced from observations (the prior's, the world's own) carry a support of 0 or none, and
        are never tentative."""
        if self._tentative_of[0] is not self.model:
            ids = frozenset(r.id for rs in self.model.rulesets for r in rs.rules
                            if r.kind == "effect" and r.provenance.support and r.provenance.support < SETTLED_SUPPORT)
            self._tentative_of = (self.model, ids)
        return self._tentative_of[1]

    def _chances(self) -> dict[str, float]:
        """Each possible-effect rule's chance, from its gloss: a loss seen once in seven successes
        weighs a seventh of it."""
        if self._chance_of[0] is not self.model:
            self._chance_of = (self.model, may_chances(self.model))
        return self._chance_of[1]

    def _first_failure(self, facts: list[str], step: Step, unlocked: set[str], blocked: set[str]) -> tuple[str, Judgement] | None:
        """The first action of the planner's next ``lookahead`` steps the model predicts to fail."""
        state = list(facts)
        action = step.action
        for depth in range(self.lookahead):
            judgement = self.model.check(self._as_done(state, action), action)
            if not judgement.ok:
                return action, judgement
            if depth + 1 == self.lookahead:
                break
            state = list(self.model.predict(state, action) or state)
            nxt = self.planner.propose(state, unlocked, blocked)
            if nxt is None or nxt.action in (EXPLORE, "go_to") or nxt.action.startswith(("go_to(", "attack(", "eat(")):
                break
            action = nxt.action
        return None


def _goal_item(goal: str) -> str | None:
    """The item a step is done for: X of ``survive: X`` (drink, food) and of ``have(X,N)``."""
    if goal in ("survive: drink", "survive: food"):
        return goal[len("survive: "):]
    if goal.startswith("have(") and "," in goal:
        return goal[len("have("):goal.rindex(",")]
    return None


def may_chances(model: WorldModel) -> dict[str, float]:
    """Each possible-effect rule's chance, from its gloss (rules whose gloss states none are left out)."""
    return {r.id: p for rs in model.rulesets for r in rs.rules if r.kind == "may" and (p := chance_of(r.gloss)) is not None}


def predicted_changes(model: WorldModel, facts: Iterable[str], action: str, chances: dict[str, float]) -> list[tuple[str, str, str | None, int | None, float, bool]]:
    """The model's predicted effects of ``action`` read once: (rule id, ``lost``/``gained``/other,
    item, amount when a number, chance (1 for a certain effect, or for a possible one whose
    ``chances`` entry is missing), certain)."""
    out = []
    for rule, kind, term in model.effects(list(facts), action):
        chance = chances.get(rule, 1.0) if kind == "may" else 1.0
        change, _, inner = term.partition("(")
        item, n = inner[:-1].split(",") if change in ("lost", "gained") and inner.count(",") == 1 else (None, "")
        out.append((rule, change, item, int(n) if n.isdigit() else None, chance, kind == "effect"))
    return out


def _most(changes, change: str, item: str) -> float:
    """The largest expected amount of ``item`` that ``changes`` (from :meth:`MPC._changes`) say is
    ``lost`` or ``gained`` (an amount that is not a number counts as one)."""
    return max((chance * (n if n is not None else 1) for _rule, c, what, n, chance, _sure in changes if c == change and what == item), default=0.0)
