"""A goal-directed planner toward a world's achievements, planning with its own beliefs.

The planner is the agent's proposer (in the paper, an LLM; here a planner that believes what its
:class:`~walle_asp.agents.beliefs.RecipeBook` says, common sense by default). It turns each
achievement not yet unlocked into a goal, chains backwards through what it believes an action
needs (items, stations nearby, a target in reach) and what produces each item, and proposes the
first action of the cheapest chain. Survival comes first when a vital runs low, from what is in
reach however dear (with no cow in reach, a sapling planted and its plant eaten when ripe); at
dusk drink and food are topped up from a source near by, at night the shelter comes first unless a
vital is at its end, and out of energy the player sleeps before a vital that is not.

Goals: ``have(I, n)`` (hold at least n of item I), ``do(A)`` (an action), ``near(S)`` (a station
in the 3x3 square). The plan cost is a rough count of skills, with travel and chance folded in; it
only ranks goals.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence, Set
from dataclasses import dataclass, field, replace

from ..envs.mars.world import PLACEABLE, VITALS
from .beliefs import RecipeBook

CREATURES = ("cow", "zombie", "skeleton")
TARGETED = ("collect", "drink", "attack", "eat", "go_to")
"""Actions done on a target the player walks to and faces."""
DEFAULT_PLACEABLE = ("grass", "sand", "path")
EXPLORE = "explore"
INVENTORY_CAP = 9
"""Crafter's most of any item: a goal of holding more can never be met."""
SHELTER_STONES = 3
"""Stones kept for walling up a nook at night (the shelter skill); sleeping happens there."""
MAX_DEPTH = 7
MAX_COST = 10_000.0
DISTRUST_AFTER = 3
"""A producer believed in loses the planner's trust only once it was tried so often that it should
have given its item this many times (a sapling at one grass in ten takes thirty tries, not five)."""
WAIT = "noop"
"""What the planner answers while a plant in view ripens: one step of waiting."""
PLANT_GROUND = ("grass",)
"""Crafter's ground for a sapling (a table or a furnace also goes on sand and path)."""
RIPENING_WAIT = 10
"""The cost of waiting by a plant in view that is not yet ripe (it ripens by itself; a plant
remembered out of view is walked back to, it may have ripened since)."""
DUSK_LOW = {"drink": 7, "food": 6}
"""At dusk (see ``Planner.dusk``) a vital at or below this is topped up from a source within
DUSK_REACH: the night is spent in a nook, and where no stone walls it up the player waits awake
through it, a hundred steps that cost some four drink and food."""
DUSK_REACH = 30.0
SOURCES_KEPT_FOR = ("drink", "food")
"""Vitals whose sources' needs are held back (see Planner.kept)."""
NIGHT_LOW = 1
"""At night a vital at or below this is topped up from a source within DUSK_REACH before the
shelter (which leaves a nook it could not shut when one falls this low: see the shelter skill)."""


@dataclass(frozen=True)
class View:
    """The facts of a state, indexed for planning."""

    counts: dict[str, int]
    fluents: frozenset[str]

    @classmethod
    def of(cls, facts: Iterable[str]) -> "View":
        counts: dict[str, int] = {}
        fluents = set()
        for f in facts:
            if f.startswith("has(") and f.endswith(")"):
                item, _, n = f[4:-1].rpartition(",")
                if n.isdigit():
                    counts[item] = int(n)
                    continue
            fluents.add(f)
        return cls(counts, frozenset(fluents))

    def count(self, item: str) -> int:
        return self.counts.get(item, 0)

    def has(self, fluent: str) -> bool:
        return fluent in self.fluents

    @property
    def facing(self) -> str | None:
        for f in self.fluents:
            if f.startswith("facing("):
                return f[7:-1]
        return None


@dataclass(frozen=True)
class Step:
    action: str
    cost: float
    goal: str
    seek: str | None = None
    """With ``explore``: the material or creature the plan needs and no known one is in reach."""
    beside: tuple[str, ...] = ()
    """With a ``go_to`` of ground to place a station on: the stations near now that the make it is
    for needs as well, to be kept near (see ``Skills.run``)."""

    def costing(self, cost: float, goal: str = "") -> "Step":
        """This step as the first of a plan of ``cost`` toward ``goal``."""
        return replace(self, cost=cost, goal=goal)


@dataclass
class Planner:
    book: RecipeBook
    achievements: Sequence[str]
    placeable: set[str] = field(default_factory=lambda: set(DEFAULT_PLACEABLE))
    low: int = 3
    tries: dict[tuple[str, str], list[int]] = field(default_factory=dict)
    left_tries: dict[tuple[str, str], list[int]] = field(default_factory=dict)
    judge: Callable[[frozenset[str], str], bool] | None = None
    """The world model, when there is one: asked about an action the planner's beliefs hold back."""
    advisor: Callable[[str], list[tuple[str, int | None, float | None]]] | None = None
    """The world model's knowledge graph, when there is one: asked what produces an item when no
    way the planner believes in works."""
    asked: set[str] = field(default_factory=set)
    stock: dict[str, int] = field(default_factory=dict)
    """Items to hold at least so many of, besides the achievements' own needs (an experiment's)."""
    probing: set[str] = field(default_factory=set)
    """Makes the agent means to try once before believing all they need (see AgentRun._belief_probe):
    planned for without the one station among several the planner sees no way to."""
    dusk: bool = False
    """Set by the agent's loop: night falls within a few steps."""
    biters: Set[str] = frozenset()
    """Creature kinds other than zombies and skeletons that the agent has seen cost health: fought
    like them, in view and reachable, while health is below full (set by the agent's loop)."""
    together: Callable[[Sequence[str]], bool] | None = None
    """The map memory, when there is one: whether stations are known to stand within one 3x3
    square of each other."""
    wanderers: Set[str] = frozenset()
    """Creature kinds seen to bite and not to come at the player: never fought to defend (walked
    away from: see AgentRun._step_away), only for an achievement (set by the agent's loop)."""
    _reach_only: bool = field(default=False, init=False, repr=False)

    def observe(self, action: str, success: bool, gained: Iterable[str]) -> None:
        """Count, per producer believed in, how often doing it gave the item: a producer that keeps
        succeeding without giving what it was done for loses the planner's trust."""
        gained = set(gained)
        for item, ways in self.book.produces.items():
            if action in ways and success:
                entry = self.tries.setdefault((action, item), [0, 0])
                entry[0] += 1
                entry[1] += item in gained

    def observe_left(self, action: str, success: bool, faced: str | None) -> None:
        """Count, per collect believed to leave a material, how often a success of it left that
        material faced: common sense's "a cut tree leaves grass" loses the planner's trust where a
        cut tree leaves a path (else the planner cuts trees for ever to uncover grass)."""
        if not success:
            return
        for material, ways in self.book.left_by.items():
            if action in ways:
                entry = self.left_tries.setdefault((action, material), [0, 0])
                entry[0] += 1
                entry[1] += faced == material

    def chance(self, action: str, item: str, believed: float) -> float:
        return _chance_seen(self.tries.get((action, item), (0, 0)), believed)

    def propose(self, facts: Iterable[str], unlocked: Iterable[str], blocked: set[str] = frozenset(), hurt: bool = False) -> Step | None:
        """The first action of the cheapest plan toward a goal, or ``explore`` when none is in reach.
        ``hurt``: health dropped since the last decision, so a creature in view is fought first."""
        view = self._begin(facts, blocked, hurt)
        survival = self._survival(view)
        if survival is not None:
            return survival
        best: Step | None = None
        for goal in self.goals(view, set(unlocked)):
            step = self._solve(view, goal, frozenset(), 0)
            if step is not None and step.action != "" and (best is None or step.cost < best.cost):
                best = step.costing(step.cost, goal)
        return best

    def has_way(self, facts: Iterable[str], goal: str, without: str) -> bool:
        """Whether the beliefs hold a plan toward ``goal`` (exploring included) that never does
        ``without``: a furnace believed to need a wood pickaxe, where a wood pickaxe is believed
        made only by a furnace, has none."""
        return self._solve(self._begin(facts), goal, frozenset({f"do({without})"}), 0) is not None

    def _begin(self, facts: Iterable[str], blocked: Set[str] = frozenset(), hurt: bool = False) -> View:
        """Take up the state a search starts from (what the world model is asked about, what is
        blocked, whether health just fell), forgetting the last search's answers; its view."""
        self._facts = frozenset(facts)
        self._judged: dict[str, bool] = {}
        self._hurt = hurt
        self._blocked = set(blocked)
        return View.of(self._facts)

    def goals(self, view: View, unlocked: set[str]) -> list[str]:
        out = []
        for a in self.achievements:
            if a in unlocked:
                continue
            kind, _, what = a.partition("_")
            if kind == "collect":
                if view.count(what) < INVENTORY_CAP:  # at the cap, collecting more shows nothing
                    out.append(f"have({what},{view.count(what) + 1})")
            elif kind in ("place", "make"):
                out.append(f"do({kind}({what}))")
            elif a == "eat_plant":
                out.append("do(eat(plant))")
            elif kind in ("kill", "defeat"):
                out.append(f"do(attack({what}))")
            elif kind == "eat":
                out.append(f"do(eat({what}))")
        if view.count("stone") < SHELTER_STONES:
            out.append(f"have(stone,{SHELTER_STONES})")
        out.extend(f"have({item},{n})" for item, n in sorted(self.stock.items()) if view.count(item) < n)
        out.extend(f"have({item},{n})" for item, n in sorted(self.kept().items()) if view.count(item) < n)
        return out

    def kept(self) -> dict[str, int]:
        """Items held back for a source of drink or food believed to need them and not to use them
        up (a sapling in hand, where water is drunk only with one): once used elsewhere, they
        are come by again."""
        out: dict[str, int] = {}
        for vital in SOURCES_KEPT_FOR:
            for action in self.book.produces.get(vital, {}):
                if action in self.book.impossible:
                    continue
                for item, k in self.book.requires.get(action, {}).items():
                    if item not in VITALS and item not in self.book.consumes.get(action, {}):
                        out[item] = max(out.get(item, 0), k)
        return out

    def _survival(self, view: View) -> Step | None:
        enemies = ("zombie", "skeleton") + (CREATURES if self._hurt else tuple(sorted(self.biters)))
        for enemy in enemies:
            if enemy in self.wanderers:
                continue
            action = f"attack({enemy})"
            if view.has(f"sees({enemy})") and view.count("health") < 9 and action not in self._blocked and action not in self.book.impossible:
                if view.has(f"facing({enemy})") or view.has(f"reachable({enemy})"):
                    return Step(action, 2, "survive: defend")
        if view.has("night") and "shelter" not in self._blocked:
            for vital in ("drink", "food"):
                if view.count(vital) <= NIGHT_LOW:
                    step = self._top_up(view, vital)
                    if step is not None and step.cost <= DUSK_REACH:
                        return Step(step.action, step.cost, f"survive: {vital} at night")
            return Step("shelter", 1, "survive: the night")
        tired = view.count("energy") <= 1 and not view.has("night") and "sleep" not in self.book.impossible and "sleep" not in self._blocked
        for vital in ("drink", "food"):
            low = view.count(vital) <= self.low
            if low or (self.dusk and view.count(vital) <= DUSK_LOW[vital]):
                step = self._top_up(view, vital)
                if step is None or not (low or step.cost <= DUSK_REACH):
                    continue
                if tired and (view.count(vital) > NIGHT_LOW or step.cost > DUSK_REACH):
                    continue  # out of energy, health drains now: asleep it drains at half the rate
                return Step(step.action, step.cost, f"survive: {vital}" if low else f"survive: {vital} before the night")
        if tired:
            return Step("sleep", 1, "survive: energy")
        return None

    def _top_up(self, view: View, vital: str) -> Step | None:
        """The first step toward one more of ``vital`` from what is in reach (None: nothing is)."""
        step = self._in_reach(lambda: self._solve(view, f"have({vital},{view.count(vital) + 1})", frozenset(), 0))
        return None if step is None or step.action in ("", EXPLORE) else step

    def _in_reach(self, solve: Callable[[], Step | None]) -> Step | None:
        """``solve()`` over the ways that need nothing not yet found (a vital running low is topped
        up from what is in reach, however dear, before exploring for a cheaper source)."""
        self._reach_only = True
        try:
            return solve()
        finally:
            self._reach_only = False

    def _explore(self, cost: float, seek: str) -> Step | None:
        return None if self._reach_only else Step(EXPLORE, cost, "", seek)

    # ------------------------------------------------------------------ backward chaining

    def _solve(self, view: View, goal: str, chain: frozenset, depth: int) -> Step | None:
        if goal in chain or depth > MAX_DEPTH:
            return None
        chain = chain | {goal}
        kind, arg = goal.split("(", 1)
        arg = arg[:-1]
        if kind == "have":
            item, _, n = arg.rpartition(",")
            return self._have(view, item, int(n), chain, depth)
        if kind == "near":
            return self._near(view, arg, chain, depth)
        return self._do(view, arg, chain, depth)

    def _have(self, view: View, item: str, n: int, chain, depth) -> Step | None:
        if view.count(item) >= n:
            return Step("", 0, "")
        best = self._best_producer(view, item, n, chain, depth)
        if best is None and self.advisor is not None and item not in self.asked:
            self.asked.add(item)
            for action, amount, p in self.advisor(item):
                self.book.produces[item].setdefault(action, (amount or 1, 1.0 if p is None else p))
            best = self._best_producer(view, item, n, chain, depth)
        return best

    def _best_producer(self, view: View, item: str, n: int, chain, depth) -> Step | None:
        best = None
        for action, (amount, believed) in sorted(self.book.produces.get(item, {}).items()):
            seen = self.tries.get((action, item), (0, 0))
            if _given_up(seen, believed):
                continue
            p = _chance_seen(seen, believed)
            step = self._solve(view, f"do({action})", chain, depth + 1)
            if step is None:
                continue
            repeats = max(1, -(-(n - view.count(item)) // max(1, amount)))
            cost = step.cost + (repeats - 1) * 2 + (1 / max(p, 0.05) - 1) * 4
            if best is None or cost < best.cost:
                best = step.costing(cost)
        return best

    def _near(self, view: View, station: str, chain, depth) -> Step | None:
        if view.has(f"near({station})"):
            return Step("", 0, "")
        if view.has(f"reachable({station})") and f"go_to({station})" not in self._blocked:
            return Step(f"go_to({station})", 3, "")
        if station not in PLACEABLE:  # a material learnt to be needed nearby: found, not placed
            return self._explore(25, station)
        return self._solve(view, f"do(place({station}))", chain, depth + 1)

    def _uncover(self, view: View, material: str, chain, depth) -> Step | None:
        """Toward a material not in reach by way of a collect believed to leave it where it worked
        (water collected where it leaves lava), the cheapest, weighed by its chance as seen in this
        episode (see :meth:`observe_left`; a way seen to fail at it is given up); None when no
        such way is in reach."""
        best = None
        for way, believed in sorted(self.book.left_by.get(material, {}).items()):
            seen = self.left_tries.get((way, material), (0, 0))
            if _given_up(seen, believed):
                continue
            p = _chance_seen(seen, believed)
            step = self._solve(view, f"do({way})", chain, depth + 1)
            if step is None or not step.action or step.action == EXPLORE:
                continue
            cost = step.cost + 1 + (1 / max(p, 0.05) - 1) * 4
            if best is None or cost < best.cost:
                best = step.costing(cost)
        return best

    def _drop_false_beliefs(self, view: View, action: str) -> None:
        """The world model says ``action`` works now: what the beliefs required and is missing is not
        required after all."""
        for item, k in list(self.book.requires.get(action, {}).items()):
            if view.count(item) < k:
                del self.book.requires[action][item]
        for item, k in list(self.book.consumes.get(action, {}).items()):
            if view.count(item) < k:
                del self.book.consumes[action][item]
        for station in list(self.book.nearby.get(action, ())):
            if not view.has(f"near({station})"):
                self.book.nearby[action].discard(station)

    def _requirements(self, view: View, action: str, chain, depth) -> Step | None:
        """The first unmet requirement's step, Step('', 0) when all are met, None when one cannot be."""
        total = 0.0
        first: Step | None = None
        stations = sorted(self.book.nearby.get(action, ()))
        near_now = tuple(s for s in stations if view.has(f"near({s})"))
        keep = bool(near_now)
        needed = self.book.needed(action)
        walked_to = self._walked_to(view, stations) if not keep else None
        for station in stations:  # a station to be placed for it uses up what it may need too
            if not view.has(f"near({station})") and station in PLACEABLE and (
                    keep or not view.has(f"reachable({station})") or walked_to not in (None, station)):
                for item, k in self.book.consumes.get(f"place({station})", {}).items():
                    if item in needed:
                        needed[item] += k
        for item, k in sorted(needed.items()):
            if view.count(item) < k:
                step = self._solve(view, f"have({item},{k})", chain, depth + 1)
                if step is None:
                    return None
                total += step.cost
                first = first or (step if step.action else None)
        waived = action not in self.probing or len(stations) < 2
        for station in sorted(stations, key=lambda s: s != walked_to):
            if not view.has(f"near({station})"):
                step = self._station(view, station, keep or walked_to not in (None, station), chain, depth, near_now)
                if step is None and not waived:
                    waived = True  # the probe tries the make without it
                    continue
                if step is None:
                    return None
                total += step.cost
                first = first or (step if step.action else None)
        for fluent in sorted(self.book.needs.get(action, ())):
            if view.has(fluent):
                continue
            if fluent.startswith("facing("):
                target = fluent[7:-1]
                if view.has(f"reachable({target})") and f"go_to({target})" not in self._blocked:
                    total += 3
                    first = first or Step(f"go_to({target})", 3, "")
                    continue
            return None
        return first.costing(total) if first else Step("", total, "")

    def _walked_to(self, view: View, stations: Sequence[str]) -> str | None:
        """With none of ``stations`` near: the one the plan walks to, where the others are placed
        (of those in reach, the one whose placing lacks the most of what is held, then the
        dearest); None when there is one station, none in reach, or they are known to stand
        together. Were the others' costs counted only by a station, they would be forgotten on
        the way to it and remembered on arrival: a player walked between a far stone and a
        furnace for wood it never held enough of."""
        if len(stations) < 2 or (self.together is not None and self.together(stations)):
            return None
        in_reach = [s for s in stations if view.has(f"reachable({s})")]
        if not in_reach:
            return None

        def placing(station: str) -> tuple[int, int, str]:
            cost = self.book.consumes.get(f"place({station})", {})
            return sum(max(0, k - view.count(item)) for item, k in cost.items()), sum(cost.values()), station

        return max(in_reach, key=placing)

    def _station(self, view: View, station: str, keep: bool, chain, depth, near_now: tuple[str, ...] = ()) -> Step | None:
        """Toward ``station`` in the 3x3 square. ``keep``: another station the action needs is near
        now, and walking to a far one would lose it (a table and a furnace apart are walked between
        for ever): a new one is placed here, when what it takes is at hand or in reach, and a
        walk to ground to place it on ends by the stations ``near_now`` (one that walked off to
        the nearest grass lost the furnace, and walked back to it for ever)."""
        if keep and station in PLACEABLE:
            step = self._solve(view, f"do(place({station}))", chain, depth + 1)
            if step is not None and step.action != EXPLORE:
                if step.action.startswith("go_to(") and step.action[6:-1] in self.placeable | set(PLANT_GROUND):
                    step = replace(step, beside=near_now)
                return step
        return self._solve(view, f"near({station})", chain, depth + 1)

    def _tend_plant(self, view: View, chain, depth) -> Step | None:
        """Toward eating a plant when none in reach is ripe: a plant remembered out of view is
        walked back to, one in view is waited for, and with none in reach a sapling is planted
        (a plant grows back after it is eaten: one plant is food for good)."""
        if view.has("reachable(plant)"):
            if not view.has("sees(plant)"):
                return None if "go_to(plant)" in self._blocked else Step("go_to(plant)", 3, "")
            return None if WAIT in self._blocked else Step(WAIT, RIPENING_WAIT, "")
        return self._solve(view, "do(place(plant))", chain, depth + 1)

    def _doable_now(self, view: View, action: str) -> bool:
        """The world model's word on an action the beliefs say is not ready (only in the state now)."""
        if self.judge is None or view.fluents != View.of(self._facts).fluents:
            return False
        if action not in self._judged:
            self._judged[action] = self.judge(self._facts, action)
        return self._judged[action]

    def _do(self, view: View, action: str, chain, depth) -> Step | None:
        if action in self.book.impossible or action in self._blocked:
            return None
        if action == "eat(plant)" and not (view.has("facing(ripe_plant)") or view.has("reachable(ripe_plant)")):
            return self._tend_plant(view, chain, depth)
        reqs = self._requirements(view, action, chain, depth)
        if (reqs is None or reqs.action) and not action.startswith(("go_to(", "attack(", "eat(")) and self._doable_now(view, action):
            self._drop_false_beliefs(view, action)
            reqs = Step("", 0, "")
        if reqs is None:
            return None
        name, _, arg = action.partition("(")
        arg = arg[:-1]
        away = name in TARGETED and action != "eat(plant)" and not (view.has(f"facing({arg})") or view.has(f"reachable({arg})"))
        uncovered = None
        if away and arg not in CREATURES and (self._reach_only or not reqs.action):
            uncovered = self._uncover(view, arg, chain, depth)
        if reqs.action:
            if self._reach_only and away and uncovered is None:
                return None  # its requirements are in reach, its target is not
            return reqs.costing(reqs.cost + 1)
        avoid = self.book.avoid.get(action, set())
        if name in TARGETED:
            if action == "eat(plant)":
                return Step(action, 3, "")  # a ripe one is in reach (see _tend_plant)
            target = arg
            if view.has(f"facing({target})"):
                return Step(action, 1, "")
            if view.has(f"reachable({target})"):
                return Step(action, 4 if target not in CREATURES else 8, "")
            explore = self._explore(25 if target not in CREATURES else 60, target)
            if uncovered is not None and (explore is None or uncovered.cost < explore.cost):
                return uncovered
            return explore
        if name == "place":
            facing = view.facing
            ground = set(PLANT_GROUND) if arg == "plant" else self.placeable
            if facing in ground and f"facing({facing})" not in avoid:
                return Step(action, 1, "")
            for material in sorted(ground):
                if f"facing({material})" in avoid or f"go_to({material})" in self._blocked:
                    continue
                if view.has(f"reachable({material})"):
                    return Step(f"go_to({material})", 3, "")
            return None
        if any(view.has(f) for f in avoid):
            return None
        if name == "sleep" and view.count("energy") >= 9:
            return None
        return Step(action, 1, "")


def _chance_seen(seen: Sequence[int], believed: float) -> float:
    """The chance of a believed outcome after ``seen`` = (tries, times it came), the belief
    counting as two tries."""
    tries, hits = seen
    return (hits + 2 * believed) / (tries + 2)


def _given_up(seen: Sequence[int], believed: float) -> bool:
    """A way whose outcome came so seldom in its tries that it is no longer counted on."""
    return _chance_seen(seen, believed) < believed / 3 and seen[0] * believed >= DISTRUST_AFTER
