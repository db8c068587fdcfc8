"""Agents playing Mars: the common-sense agent, WALL-E (learning inside the run), and the oracle.

* ``prior``: the planner with common-sense beliefs, no world model. An action that fails is not
  proposed again for a while (after three failures, not again this episode).
* ``walle``: the same planner, with MPC against a world model whose rules are learnt inside the
  run from the agent's own transitions (the first ``learn_episodes`` episodes; their steps count).
  The model starts as the common-sense prior; after a misprediction (an outcome it got wrong, or
  a success that changed what it did not predict: see ``AgentRun._surprising_effects``), once
  ``learn_every`` new transitions have gathered (and at the end of each episode), an alignment
  iteration runs on everything seen so far. When the planner has nothing in reach, WALL-E experiments: it tries an
  action on a reachable material its model predicts nothing about, to learn what it gives (or, once,
  an action again that gave what it is not believed to give, for a second sighting); with
  drink or food at PARCHED and every source of it in reach given up, it does so whatever its
  health and before any achievement. A place or make that only ever failed is retried holding
  twice what its richest failure held, unless an unrefuted common-sense rule explains its
  failures by what was lacking (see ``AgentRun._stock_targets``). A make never tried that the
  beliefs hold back by one station they see no way to is planned for without it and tried once
  (see ``AgentRun._belief_probe``: in Mars's ``task`` an iron pickaxe needs no furnace, whose stone
  takes an iron pickaxe). A common-sense way to an item
  that learning refuted leaves the planner's beliefs (see ``AgentRun._drop_disbelieved``); a way
  learnt, and what a learnt collect leaves, join them (``_learn_what_gives``, ``_learn_what_is_left``).
* ``oracle``: the same planner with MPC against the world's true rules, its beliefs revised by
  their knowledge graph as WALL-E's are by the learnt one: the ceiling.

Where the knowledge sits (``knowledge_in``): ``model`` (the paper's best: the planner keeps common
sense and is corrected by the model's feedback) or ``prompt`` (the planner's beliefs are read off
the learnt knowledge graph, and no world model judges its proposals). ``knowledge`` chooses what
the world model uses: ``rules`` (failure rules and effects), ``kg`` (hints from the knowledge graph),
``scene`` (the scene graph's known/reachable facts for exploring and navigating).
"""

from __future__ import annotations

import logging
import random
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import replace

from pydantic import BaseModel, ConfigDict, Field

from ..align import AlignConfig, Aligner
from ..errors import EnvError, LLMConfigError
from ..kg import KnowledgeGraph, build
from ..llm.config import LLMConfig
from ..records import RuleFileHeader, RuleSet, Transition
from ..worldmodel import WorldModel
from .beliefs import RecipeBook
from .mpc import MPC, VITALS, may_chances, predicted_changes
from .planner import CREATURES as PLANNER_CREATURES, DEFAULT_PLACEABLE, EXPLORE, INVENTORY_CAP, SOURCES_KEPT_FOR, Planner, View

log = logging.getLogger(__name__)

AGENT_KINDS = ("prior", "walle", "oracle")
FRONTIER_STEPS = 8
OPEN_MOVES = 12
"""The longest walk a place takes to leave the player a way out (see AgentRun._keep_a_way_out)."""
BLOCK_STEPS = 40
SAFE_HEALTH = 5
"""Experiments (actions tried only to learn what they do) wait until health is at least this."""
DUSK = 30
"""Steps before nightfall from which the planner tops up drink and food (``Planner.dusk``)."""
PARCHED = 1
"""At or below this drink (or food), with every source of it in reach believed impossible or given
up, WALL-E experiments whatever its health, before any achievement: a known way that always fails
will not save it, an untried one may (a sapling from sand, where water is drunk only with one in
hand); with nothing here left to try, it explores."""
MAX_IDLE = 8
"""Skills in a row that took no step (a go_to already facing its target) before a noop lets time pass."""
SUDDEN_LOSS = 3
"""A loss of at least this much health in the step that enters new ground is blamed on it."""
LAST_RESORT_HEALTH = 3
"""At or below this health, with drink or food at 0 and no source of it in reach, WALL-E puts
ground kept off by common sense alone (lava) to the test: it bumps into the nearest such cell, at
most LAST_RESORT_MOVES moves off. A death it was bound for anyway comes some steps sooner, or the
ground turns out a wall to stand at: in ``terrain_survival_task`` lava refuses the player and
quenches thirst, and a player that never faced it died of thirst beside it."""
LAST_RESORT_MOVES = 16
CHRONIC_ENTRIES = 4
CHRONIC_SHARE = 0.6
"""Ground is kept off once at least CHRONIC_ENTRIES steps onto it, and that share of all, cost health."""


class AgentSpec(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: str = Field(pattern="^(prior|walle|oracle)$")
    name: str | None = None
    rounds: int = 4
    lookahead: int = 2
    learn_episodes: int = 5
    learn_every: int = 12
    budget: int | None = None
    knowledge: tuple[str, ...] = ("rules", "kg", "scene")
    knowledge_in: str = Field(default="model", pattern="^(model|prompt)$")
    experiments: bool = True
    proposer: str = Field(default="planner", pattern="^(planner|llm)$")
    llm: LLMConfig | None = None

    @property
    def label(self) -> str:
        return self.name or self.kind


class EpisodeResult(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    world: str
    agent: str
    episode: int
    seed: int
    reward: float
    achievements: tuple[str, ...]
    steps: int
    actions: int
    failures: int
    predicted_failures: int
    mispredictions: int
    rules: int
    learn_seconds: float
    seconds: float
    died: bool
    vitals: dict[str, int] = {}
    """Health, food, drink and energy when the episode ended."""
    death: str | None = None
    """Why a death came (see :func:`death_cause`); None for an episode that lived to its end."""


def action_universe(world) -> list[str]:
    """Every high-level action term of a Mars world, for probing a world model's knowledge."""
    from ..envs.mars.world import MAKEABLE, MATERIALS, PLACEABLE

    out = {f"collect({m})" for m in MATERIALS} | {f"drink({m})" for m in MATERIALS}
    out |= {f"place({x})" for x in PLACEABLE} | {f"make({x})" for x in MAKEABLE}
    out |= {f"attack({c})" for c in ("cow", "zombie", "skeleton")} | {f"eat({c})" for c in ("cow", "zombie", "skeleton", "plant")}
    out.update(("sleep", "shelter"))
    return sorted(out)


COMMON_NEIGHBOURS = {"coal": "stone", "iron": "stone", "diamond": "stone", "lava": "stone", "tree": "grass", "water": "sand"}
"""Where common sense (Crafter's world generator) looks for a material: next to this one."""


def neighbour_counts(scene) -> dict[str, Counter]:
    """For each material seen, how often each other material is seen in its 8 neighbouring cells."""
    import numpy as np

    from ..envs.mars.world import MATERIALS

    out: dict[str, Counter] = {}
    mat = np.where(scene.seen, scene.material, 0).astype(np.int16)
    padded = np.pad(mat, 1)
    width, height = mat.shape
    for index, name in enumerate(MATERIALS, start=1):
        cells = np.argwhere(mat == index)
        if not len(cells):
            continue
        counts: Counter = Counter()
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                if dx or dy:
                    around = padded[cells[:, 0] + 1 + dx, cells[:, 1] + 1 + dy]
                    counts.update(int(v) for v in around if v and v != index)
        out[name] = Counter({MATERIALS[k - 1]: n for k, n in counts.items()})
    return out


def _prior_rules() -> RuleSet:
    from ..learning import default_prior

    return default_prior()


class AgentRun:
    """One agent over a sequence of episodes in one world (learning carries across episodes)."""

    def __init__(self, spec: AgentSpec, world: str, *, steps: int = 1000, seed: int = 0, prior: RuleSet | None = None, rules: RuleSet | None = None):
        """``prior``: the common-sense rules the planner believes (and WALL-E's starting model);
        ``rules``: WALL-E's starting model instead, e.g. rules learnt earlier (it goes on learning)."""
        from ..envs.mars.env import MarsEnv
        from ..envs.mars.scene import Beliefs, Scene
        from ..envs.mars.skills import Skills
        from ..envs.mars.watch import CreatureWatch
        from ..envs.mars.world import load_world

        self.spec = spec
        self.world_name = world
        self.world = load_world(world)
        self.steps = steps
        self.seed = seed
        self.env = MarsEnv(self.world)
        self.scene = Scene(self.env.engine.area, beliefs=Beliefs(cautious=True), learn_materials=True)
        self.watch: "CreatureWatch | None" = None
        """What creatures are seen to do (the scene's knowledge, kept by every agent but the prior)."""
        if spec.kind != "prior" and "scene" in spec.knowledge:
            self.watch = CreatureWatch()
        self.skills = Skills(self.env, self.scene, run_seed=seed, stop_when_hurt=True, keep_ways_open=True, watch=self.watch)
        self.safe_ground: set[str] = set()
        self.entries: dict[str, list[int]] = {}
        """Per ground material: steps onto it, and of those the ones that cost health."""
        if spec.kind != "prior" and "scene" in spec.knowledge:
            self.skills.on_enter = self._on_enter
        self.prior = prior or _prior_rules()
        self.actions = action_universe(self.world)
        self.prior_kg = build(self.prior, actions=self.actions)
        self._prior_ids = frozenset(r.id for r in self.prior.rules)
        self.prior_book = RecipeBook.from_kg(self.prior_kg)
        self.rules: RuleSet | None = None
        self.aligner: Aligner | None = None
        if spec.kind == "oracle":
            from ..envs.mars.truth import ground_truth

            self.rules = ground_truth(self.world)
        elif spec.kind == "walle":
            start = rules or self.prior
            self.aligner = Aligner(start, AlignConfig(budget=spec.budget), RuleFileHeader(learner="walle-asp agent", env="mars", world=self.world.name))
            self.rules = start
        self.model: WorldModel | None = None
        self.kg: KnowledgeGraph | None = None
        self._rebuild([])
        self.tried: set[str] = set()
        self.biters: set[str] = set()
        """Creature kinds seen to cost health (see :meth:`_note_bite`)."""
        self.probed: set[str] = set()
        self.succeeded: set[str] = set()
        self.surprises: dict[str, tuple[int, frozenset[str]]] = {}
        """Per action: successes that gave an item the planner does not believe it gives, and those items."""
        self._chances_of: tuple = (None, {})
        """(model, its possible-effect rules' chances: see mpc.may_chances), read once a model."""
        self.richest_failure: dict[str, Counter] = {}
        """Per action that never succeeded: the most of each item held at any of its failures."""
        self.stock_rounds: Counter = Counter()
        self.ever_held: set[str] = set()
        """Items held at some point of the run: what it knows how to come by."""
        self.stock_since: dict[str, int] = {}
        """Per action being stocked for: the step of its last try (within the current episode)."""
        self.learn_seconds = 0.0
        self.undiggable: set[str] = set()
        """Materials a strike on the way out of a pocket left standing (this episode: see _dig_out)."""
        self.seen_near: dict[str, Counter] = {}
        self.untested_ground = set(self.scene.beliefs.avoid)
        """Ground kept off on common sense alone, never bumped into (see :meth:`_last_resort`)."""
        if spec.kind == "oracle":
            self.found_near = dict(self.world.terrain_neighbour)
        else:
            self.found_near = dict(COMMON_NEIGHBOURS)
        self.llm_client = None  # made on the first LLM proposer, shared by the run's episodes

    # ------------------------------------------------------------------ knowledge

    def _rebuild(self, buffer: Sequence[Transition]) -> None:
        if self.rules is None:
            self.model, self.kg = None, None
            return
        self.kg = build(self.rules, buffer, actions=self.actions) if "kg" in self.spec.knowledge else None
        if "rules" in self.spec.knowledge and self.spec.knowledge_in == "model":
            self.model = WorldModel([self.rules], kg=self.kg)
        elif self.spec.knowledge_in == "model" and self.kg is not None:
            self.model = WorldModel([RuleSet()], kg=self.kg)
        else:
            self.model = None

    def _book(self) -> RecipeBook:
        if self.spec.knowledge_in == "prompt" and self.rules is not None:
            return RecipeBook.from_kg(self.kg if self.kg is not None else build(self.rules, actions=self.actions))
        book = self.prior_book.copy()
        self._revise(book)
        return book

    def _revise(self, book: RecipeBook) -> None:
        """What learning changed in the planner's common-sense beliefs (knowledge in the model; for
        the oracle, what the world's true rules say)."""
        self._drop_disbelieved(book)
        if self.kg is None or self.spec.knowledge_in != "model":
            return
        self._learn_what_gives(book)
        self._learn_what_sources_need(book)
        self._learn_what_is_left(book)

    def _learn_what_gives(self, book: RecipeBook) -> None:
        """Ways to an item that learning found (the model's knowledge graph's ``produces`` edges
        resting on learnt rules) join the planner's beliefs at their observed chance and amount,
        in place of common sense's word on the same way: in ``survival_task`` lava quenches, two
        drink a time, while the planner believed in no source but cows. The oracle's model is the
        world's truth: every way it knows joins."""
        for action, item, d in self.kg.edges("produces"):
            if "(" not in action or not d["rules"] or set(d["rules"]) & self._prior_ids:
                continue  # a bare primitive (``do``) gives what it faces: no way the planner can aim
            book.produces[item][action] = (d["amount"] or 1, 1.0 if d["probability"] is None else d["probability"])

    def _learn_what_sources_need(self, book: RecipeBook) -> None:
        """What a source of drink or food the planner believes in needs held (the model's knowledge
        graph's ``requires`` edges resting on learnt rules) joins its beliefs, so that the
        planner keeps it (see ``Planner.goals``): in ``survival_task`` lava and water are drunk
        only with a sapling in hand, and a player that planted its last sapling died of thirst
        by the water. The oracle's are the world's own."""
        for action, item, d in self.kg.edges("requires"):
            if not d["rules"] or set(d["rules"]) & self._prior_ids or item in VITALS:
                continue
            if any(action in book.produces.get(vital, {}) for vital in SOURCES_KEPT_FOR):
                book.requires[action][item] = max(book.requires[action].get(item, 0), d["amount"] or 1)

    def _learn_what_is_left(self, book: RecipeBook) -> None:
        """The model's word on what each collect leaves where it worked (its knowledge graph's
        ``leaves`` edges) replaces common sense's: collecting water leaves lava, and lava quenches,
        in a world where common sense knows neither. The planner reaches lava that way. A way
        whose every rule is common sense's and learning refuted (see :meth:`_drop_disbelieved`)
        is not one: a cut tree leaves a path, not grass. The oracle's are the world's own."""
        refuted = self.aligner.refuted_effects if self.aligner is not None else frozenset()
        book.left_by = RecipeBook.from_kg(self.kg, refuted=refuted).left_by

    def _drop_disbelieved(self, book: RecipeBook) -> None:
        """Take out of ``book`` each way to an item that common sense believes in and that learning
        showed wrong (the prior's rule for it refuted: its effect in none of at least five
        successes), unless a learnt rule gives it too: common sense believes that water gives drink,
        and a model that learnt otherwise must not leave the planner drinking water at 0 drink. A
        way only held back by a failure rule (collecting grass "always fails" until a pickaxe is
        held) stays a way."""
        if self.aligner is None or not self.aligner.refuted_effects or self.spec.knowledge_in != "model":
            return
        refuted = self.aligner.refuted_effects
        kg = self.kg if self.kg is not None else build(self.rules, actions=self.actions)
        given = {(u, v) for u, v, _ in kg.edges("produces")}
        for u, v, d in self.prior_kg.edges("produces"):
            if set(d["rules"]) <= refuted and (u, v) not in given:
                book.produces.get(v, {}).pop(u, None)

    def _learn(self, batch: list[Transition]) -> None:
        if self.aligner is None or not batch:
            return
        start = time.perf_counter()
        self.aligner.step(batch)
        self.rules = self.aligner.model
        self._rebuild(self.aligner.buffer)
        self.learn_seconds += time.perf_counter() - start

    def _proposer(self):
        """The planner, or (``proposer="llm"``) an LLM reading the env's text observation."""
        if self.spec.proposer != "llm":
            return Planner(self._book(), list(self.world.achievements))
        from ..llm.client import LLMClient
        from .llm_agent import llm_proposer

        if self.llm_client is None:
            if self.spec.llm is None:
                raise LLMConfigError(f"agent {self.spec.label}: proposer llm needs an LLM config")
            self.llm_client = LLMClient(self.spec.llm)
        return llm_proposer(self.llm_client, self.env, self._book(), show_book=self.spec.knowledge_in == "prompt")

    # ------------------------------------------------------------------ playing

    def run(self, episodes: int, on_episode: Callable[[EpisodeResult], None] | None = None) -> list[EpisodeResult]:
        out = []
        for e in range(episodes):
            result = self.episode(e)
            out.append(result)
            if on_episode:
                on_episode(result)
        return out

    def episode(self, index: int) -> EpisodeResult:
        from ..envs.mars.explore import episode_seed
        from ..envs.mars.state import steps_to_night

        start = time.perf_counter()
        learn_before = self.learn_seconds
        seed = episode_seed(self.seed, index)
        rng = random.Random(seed)
        facts = self.skills.begin_episode(seed, index)
        self.stock_since = dict.fromkeys(self.stock_since, 0)  # step counts start again
        self.undiggable = set()
        planner = self._proposer()
        if isinstance(planner, Planner):
            planner.biters = self.biters  # the run's, as it grows
            planner.together = self.scene.together
        if self.model is not None and self.spec.knowledge_in == "model":
            planner.judge = lambda facts, action: self.model.check(sorted(facts), action).ok
            if self.kg is not None:
                planner.advisor = lambda item: self.kg.producers(item)
        mpc = MPC(planner, self.model if "rules" in self.spec.knowledge or "kg" in self.spec.knowledge else None, self.spec.rounds, self.spec.lookahead)
        learning = self.aligner is not None and index < self.spec.learn_episodes
        blocked_until: dict[str, int] = {}
        failures: Counter = Counter()
        pending: list[Transition] = []
        mispredicted_since = 0
        actions = fails = predicted_failures = mispredictions = 0
        last_health = _count(facts, "health")
        idle = 0
        while not self.env.done and self.env.step_count < self.steps:
            now = self.env.step_count
            blocked = {a for a, until in blocked_until.items() if until > now}
            health = _count(facts, "health")
            self.ever_held.update(item for item, n in _holdings(facts).items() if n > 0)
            can_experiment = self.aligner is not None and self.spec.experiments and learning
            parched = self._parched(facts, planner, blocked) if can_experiment and isinstance(planner, Planner) else []
            curious = can_experiment and (health >= SAFE_HEALTH or bool(parched))
            if isinstance(planner, Planner):
                planner.wanderers = self._biting_wanderers()
                planner.stock = self._stock_for_retries(planner) if curious else {}
                planner.probing = set(self._to_probe(planner)) if curious else set()
                planner.dusk = 0 < steps_to_night(now, DUSK) <= DUSK
            retry = self._achievement_retry(facts, planner, parched) if curious else None
            probe = retry is None and curious and isinstance(planner, Planner)
            if probe:
                retry = self._belief_probe(facts, planner)
            if health < last_health and self.aligner is not None:
                self._note_bite()
            decision = mpc.decide(facts, self.env.engine.unlocked, blocked, hurt=health < last_health and not self._starving(facts))
            if retry is not None and not decision.goal.startswith("survive"):
                self._take_trial(retry, facts, probe)
                why = "before paying for what it is believed to need" if probe else "again, with more"
                decision = replace(decision, action=retry, goal=f"experiment: {retry} {why}", predicted_ok=None)
            elif _parched_overrides(decision.goal, parched):
                trial = self._parched_trial(facts, rng, blocked, parched, planner)
                if trial is not None:
                    decision = replace(decision, action=trial, goal=f"experiment: {trial} for {', '.join(parched)}", predicted_ok=None)
                else:  # nothing here left to try: new ground may hold what works
                    decision = replace(decision, action=EXPLORE, goal=f"explore: for {', '.join(parched)}", seek=None, predicted_ok=None)
            elif can_experiment and not decision.goal.startswith(("survive: drink", "survive: food", "survive: defend")):
                trial = self._last_resort(facts, rng, blocked)
                if trial is not None:
                    decision = replace(decision, action=trial, goal=f"experiment: {trial}, the last resort", predicted_ok=None)
                elif self.env.done:
                    break
            last_health = health
            away = self._step_away(decision.action)
            if away is not None:
                self.skills.primitive(f"move_{away}")
                facts = self.skills.state()
                continue
            predicted_failures += len(decision.feedback)
            action = decision.action
            if action == EXPLORE:
                action = self._experiment(facts, rng, blocked) if curious else None
                if action is None:
                    self._explore(rng, decision.seek)
                    facts = self.skills.state()
                    continue
            if action.startswith("place("):
                self._keep_a_way_out()
                if self.env.done or self.env.step_count >= self.steps:
                    break
                now = self.env.step_count
            try:
                result = self.skills.run(action, max_steps=self.steps - now, beside=decision.beside if action == decision.action else ())
            except EnvError:
                if self.env.done:
                    break
                raise
            t = result.transition
            if result.steps == 0:
                blocked_until[t.action] = max(blocked_until.get(t.action, 0), now + BLOCK_STEPS)  # done again, it would change nothing
                idle += 1
                if idle >= MAX_IDLE and not self.env.done:
                    self.skills.primitive("noop")  # nothing chosen takes a step: let time pass
                    idle = 0
            else:
                idle = 0
            planner.observe(t.action, t.success, _gained(t))
            if isinstance(planner, Planner):
                planner.observe_left(t.action, t.success, View.of(t.after).facing if t.after else None)
            self._note_surprise(t, planner)
            actions += 1
            self.tried.add(t.action)
            self._note_outcome(t)
            if not t.success:
                fails += 1
                failures[t.action] += 1
                blocked_until[t.action] = 10**9 if failures[t.action] >= 3 else self.env.step_count + BLOCK_STEPS
                if t.action != action:
                    blocked_until[action] = self.env.step_count + BLOCK_STEPS
            if learning:
                pending.append(t)
                if decision.predicted_ok is not None and decision.predicted_ok != t.success and not t.stochastic:
                    mispredictions += 1
                    mispredicted_since += 1
                elif decision.predicted_ok and t.success and not t.stochastic and self._surprising_effects(t):
                    mispredicted_since += 1  # the outcome was right, what it changed was not
                if mispredicted_since and len(pending) >= self.spec.learn_every:
                    self._learn(pending)
                    pending, mispredicted_since = [], 0
                    mpc.model = self.model if mpc.model is not None else None
                    if self.spec.knowledge_in == "prompt":
                        planner.book = self._book()
                    else:
                        self._revise(planner.book)
                    if isinstance(planner, Planner):
                        planner.asked.clear()
            elif decision.predicted_ok is not None and decision.predicted_ok != t.success and not t.stochastic:
                mispredictions += 1
            facts = self.skills.state() if not self.env.done else facts
        if learning and pending:
            self._learn(pending)
        if self.aligner is not None and "scene" in self.spec.knowledge:
            self._learn_where_things_are()
        info = self.env.info
        vitals = {v: int(self.env.player.inventory[v]) for v in VITALS}
        return EpisodeResult(
            world=self.world_name,
            agent=self.spec.label,
            episode=index,
            seed=seed,
            reward=round(float(info["all_reward"]), 4),
            achievements=tuple(sorted(self.env.engine.unlocked)),
            steps=self.env.step_count,
            actions=actions,
            failures=fails,
            predicted_failures=predicted_failures,
            mispredictions=mispredictions,
            rules=sum(1 for r in self.rules.rules if r.kind != "aux") if self.rules else 0,
            learn_seconds=round(self.learn_seconds - learn_before, 3),
            seconds=round(time.perf_counter() - start, 3),
            died=bool(info["dead"]),
            vitals=vitals,
            death=death_cause(vitals) if info["dead"] else None,
        )

    def _on_enter(self, material: str | None, health_before: int, health_after: int) -> None:
        """The scene graph's lesson of a step: ground first entered with a sudden loss of health
        (a death trap, as Mars's terrain can make coal) is kept away from from now on; ground
        entered unharmed is trusted, unless most steps onto it cost health (sand that burns a
        little at every step). The common-sense agent learns nothing of it."""
        if material is None:
            return
        if not self._hurt_from_outside():
            entries = self.entries.setdefault(material, [0, 0])
            entries[0] += 1
            entries[1] += health_after < health_before
        entries = self.entries.get(material, [0, 0])
        if entries[1] >= CHRONIC_ENTRIES and entries[1] >= CHRONIC_SHARE * entries[0] and material not in self.scene.beliefs.avoid:
            self.scene.beliefs.walkable.discard(material)
            self.scene.beliefs.avoid.add(material)
            log.info("%s: %s keeps off %s from now on (%d of %d steps onto it cost health)", self.world_name, self.spec.label, material, entries[1], entries[0])
        elif health_before - health_after >= SUDDEN_LOSS and material not in self.safe_ground:
            self.scene.beliefs.walkable.discard(material)
            self.scene.beliefs.avoid.add(material)
            log.info("%s: %s keeps off %s from now on (entering it cost %d health)", self.world_name, self.spec.label, material, health_before - health_after)
        elif health_after >= health_before:
            self.safe_ground.add(material)

    def _open_ways(self) -> list[str]:
        """Directions whose next cell is not of ground kept off (a random step may still find
        that ground believed solid can be walked)."""
        from ..envs.mars.engine import DIRECTIONS

        px, py = self.scene.pos
        out = []
        for name in ("left", "right", "up", "down"):
            dx, dy = DIRECTIONS[name]
            material = self.env.engine.world[(px + dx, py + dy)][0]
            if material is not None and material not in self.scene.beliefs.avoid:
                out.append(name)
        return out

    def _escape(self) -> tuple[str, ...]:
        """The shortest walk off the ground kept off that the player stands on, over that ground,
        to the nearest cell of other ground (nothing when it stands elsewhere)."""
        import numpy as np

        here = self.env.engine.world[self.scene.pos][0]
        avoid, walkable = self.scene.beliefs.avoid, self.scene.beliefs.walkable
        if here not in avoid:
            return ()
        was_walkable = here in walkable
        avoid.discard(here)
        walkable.add(here)
        try:
            dist = self.scene.distances()
            ids = self.env.engine.world._mat_ids
            mask = (dist > 0) & self.scene.seen & ~np.isin(self.scene.material, [ids[m] for m in avoid | {here} if m in ids])
            if not mask.any():
                return ()
            cells = np.argwhere(mask)
            best = cells[int(np.argmin(dist[mask]))]
            return self.scene.path_to((int(best[0]), int(best[1]))) or ()
        finally:
            if not was_walkable:
                walkable.discard(here)
            avoid.add(here)

    def _biting_wanderers(self) -> frozenset[str]:
        """Kinds that hurt at contact and do not come at the player (see :class:`CreatureWatch`). A
        wanderer that does not hurt is still fought in view, as common sense fights: the fight
        is judged on what it costs, and it is the achievement's chance (in
        ``terrain_survival_task`` zombies and skeletons never move; let be, they were killed a
        third less often)."""
        if self.watch is None:
            return frozenset()
        return frozenset(kind for kind in PLANNER_CREATURES if self.watch.wanders(kind) and self.watch.hurts_at_contact(kind))

    def _step_away(self, action: str) -> str | None:
        """The direction of a step that takes the player out of reach of a creature next to it that
        wanders and hurts at contact (None: no such creature, it is the one ``action`` attacks, or
        no free cell is out of its reach). In ``survival_task`` the zombie bites and does not follow:
        a fight without a sword costs four health, a step away nothing."""
        if self.watch is None:
            return None
        kinds = set(self._biting_wanderers()) - {_argument(action)}
        if not kinds:
            return None
        from ..envs.mars.engine import DIRECTIONS

        world = self.env.engine.world
        px, py = self.scene.pos
        threats = [(int(o.pos[0]), int(o.pos[1])) for o in world.objects
                   if o is not self.env.player and getattr(o, "kind", None) in kinds and abs(int(o.pos[0]) - px) + abs(int(o.pos[1]) - py) <= 1]
        if not threats:
            return None
        best: tuple[int, str] | None = None
        for name in self._open_ways():
            dx, dy = DIRECTIONS[name]
            cell = (px + dx, py + dy)
            material, obj = world[cell]
            if obj is not None or material not in self.scene.beliefs.walkable:
                continue
            reach = min(abs(cell[0] - tx) + abs(cell[1] - ty) for tx, ty in threats)
            if reach >= 2 and (best is None or reach > best[0]):
                best = (reach, name)
        return best[1] if best else None

    def _note_bite(self) -> None:
        """Health fell since the last decision: a creature next to the player, other than a zombie
        or a skeleton, is kept as one that bites when nothing else that hurts was near (no zombie,
        skeleton or arrow within two cells, no vital at 0): in ``survival_task`` cows bite, and a
        player fighting back only right after a bite walked on among them and died of it."""
        if any(self.env.player.inventory[v] <= 0 for v in VITALS if v != "health"):
            return
        if any(self.skills.within(kind, 2) for kind in ("zombie", "skeleton", "arrow")):
            return
        self.biters.update(kind for kind in PLANNER_CREATURES if self.skills.within(kind, 1))

    @staticmethod
    def _starving(facts: Sequence[str]) -> bool:
        """A vital other than health is at 0: health falls by itself, and a fall of it is no sign
        of a creature that bites (in ``survival`` a player dying of thirst fought harmless cows as
        its attackers until it died)."""
        return any(_count(facts, v) <= 0 for v in VITALS if v != "health")

    def _hurt_from_outside(self) -> bool:
        """Something else may have cost the health of a step: a vital at 0 or a creature (or an
        arrow) next to the player."""
        player = self.env.player
        if any(player.inventory[v] <= 0 for v in VITALS if v != "health"):
            return True
        px, py = int(player.pos[0]), int(player.pos[1])
        return any(obj is not player and abs(int(obj.pos[0]) - px) + abs(int(obj.pos[1]) - py) <= 2 for obj in self.env.engine.world.objects)

    def _note_outcome(self, t: Transition) -> None:
        if t.success:
            self.succeeded.add(t.action)
            self.richest_failure.pop(t.action, None)
        elif t.action_name in RETRIED and t.action not in self.succeeded and not self._as_believed(t):
            self.stock_since[t.action] = self.env.step_count
            self._raise_richest(t.action, t.before)

    def _as_believed(self, t: Transition) -> bool:
        """A failed place or make that a common-sense rule no observation refuted explains by an
        item or a station it lacked (an iron pickaxe tried with no iron): no guess to put to a
        richer test (a retry holding eight wood would still lack the iron). Sources of drink and
        food are tried again whatever is said of them."""
        if self.model is None or self.aligner is None or not t.action.startswith(("place(", "make(")):
            return False
        judgement = self.model.check(sorted(t.before), t.action)
        return not judgement.ok and any(r.rule in self._prior_ids and r.kind in ("count", "need") for r in judgement.missing)

    def _surprising_effects(self, t: Transition) -> set[str]:
        """Items whose change in a success the model did not predict: a gain it expects (certain, or
        possible at a chance of EXPECTED or more, or at none stated) that did not come (drinking
        water that gives no drink), an expected use of a tool or material that did not
        come, or one gained or lost that no rule of the model speaks of (a table that took coal).
        Vitals drift with the steps a skill walks, so only their predicted gains are held to
        account."""
        if self.model is None:
            return set()
        before, after = Counter(View.of(t.before).counts), Counter(View.of(t.after).counts)
        expected_gains, expected_losses, spoken_of = set(), set(), set()
        if self._chances_of[0] is not self.model:
            self._chances_of = (self.model, may_chances(self.model))
        for _rule, change, item, _n, chance, _certain in predicted_changes(self.model, sorted(t.before), t.action, self._chances_of[1]):
            if item is None:
                continue
            spoken_of.add(item)
            if chance >= EXPECTED:
                (expected_gains if change == "gained" else expected_losses).add(item)
        out = {item for item in expected_gains if after[item] <= before[item]}
        out |= {item for item in expected_losses if after[item] >= before[item] and item not in VITALS}
        changed = {item for item in set(before) | set(after) if before[item] != after[item]}
        out |= {item for item in changed - spoken_of if item not in VITALS}
        return out

    def _note_surprise(self, t: Transition, planner) -> None:
        book = getattr(planner, "book", None)
        if not t.success or book is None:
            return
        unexpected = {item for item in _gained(t) - {"health"} - COUNTED_ON.get(t.action, set()) if t.action not in book.produces.get(item, {})}
        if unexpected:
            n, items = self.surprises.get(t.action, (0, frozenset()))
            self.surprises[t.action] = (n + 1, items | unexpected)

    def _confirmations(self, facts: Sequence[str], blocked: set[str], wanted: Sequence[str] = ()) -> list[str]:
        """Actions seen once to give what they are not believed to give (lava that quenches, where
        common sense calls lava impossible to collect), to be done once more where they can be done
        here: a single sighting is too few for the learner to induce an effect from, and no belief
        leads the planner back to it. ``wanted``: only those that gave one of these items."""
        reachable = _in_reach(facts)
        out = []
        for action, (n, items) in sorted(self.surprises.items()):
            if n != 1 or action in blocked or (wanted and not items & set(wanted)):
                continue
            target = _argument(action)
            if target is not None and target not in reachable:
                continue
            out.append(action)
        return out

    def _raise_richest(self, action: str, facts: Sequence[str]) -> None:
        """Count what ``facts`` hold as held at a failure of ``action`` (a retry from them needs more)."""
        richest = self.richest_failure.setdefault(action, Counter())
        for item, n in _holdings(facts).items():
            richest[item] = max(richest[item], n)

    def _retry(self, facts: Sequence[str]) -> list[str]:
        """Actions that have only ever failed, now that more of some item is held than at any of
        their failures: "it always fails" is a guess from poorer states, worth one more try. A place
        only where the player faces ground it is believed to go on: facing water, a table fails
        whatever is held, and that failure would count as one with more held."""
        held = _holdings(facts)
        reachable = {f[10:-1] for f in facts if f.startswith("reachable(")}
        facing = View.of(facts).facing
        out = []
        for action, richest in sorted(self.richest_failure.items()):
            target = _argument(action)
            if action.startswith(("collect(", "drink(")) and target not in reachable:
                continue
            if action.startswith("place(") and facing not in DEFAULT_PLACEABLE:
                continue
            if any(n > richest[i] for i, n in held.items()):
                out.append(action)
        return out

    def _stock_targets(self, action: str, planner: Planner) -> dict[str, int]:
        """A place or make: twice as many of every collected item as at its richest failure (at
        least one more, at most the cap): an unknown amount is found in a few rounds, a table of
        eight coal first tried with one at the fourth, not the eighth. A source of a vital: one of
        every item the run has held but never at its failures (water that is drunk only with a
        sapling in hand is never drunk by trying it with more of what was held)."""
        richest = self.richest_failure.get(action, Counter())

        def collected(item: str) -> bool:
            return any(a.startswith(("collect(", "drink(")) for a in planner.book.produces.get(item, {}))

        if self._vital_source(action, planner):
            return {item: 1 for item in sorted(self.ever_held) if richest[item] == 0 and item not in VITALS and collected(item)}
        return {item: min(STOCK_CAP, 2 * n) for item, n in richest.items() if 0 < n < STOCK_CAP and collected(item)}

    @staticmethod
    def _vital_source(action: str, planner: Planner) -> bool:
        return action.startswith(("collect(", "drink(")) and _produces_any(planner, action, ("drink", "food"))

    def _stocking(self, planner: Planner) -> list[str]:
        return [a for a in sorted(self.richest_failure)
                if (a.startswith(("place(", "make(")) or self._vital_source(a, planner)) and self.stock_rounds[a] < STOCK_ROUNDS]

    def _stock_for_retries(self, planner: Planner) -> dict[str, int]:
        """For each place or make that has only ever failed (at most STOCK_ROUNDS times over): more
        of every collected item than it was ever tried with (see :meth:`_stock_targets`), so that
        "it always fails" is put to a richer test (a table that costs four coal is not found by
        trying it with the one coal a player happens to hold); for each source of drink or food
        that has only ever failed, what :meth:`_stock_targets` names for it."""
        out: dict[str, int] = {}
        for action in self._stocking(planner):
            for item, n in self._stock_targets(action, planner).items():
                out[item] = max(out.get(item, 0), n)
        return out

    def _achievement_retry(self, facts: Sequence[str], planner: Planner, parched: Sequence[str] = ()) -> str | None:
        """A place or make (or a source of drink or food) whose stock is complete, or that has waited
        STOCK_PATIENCE steps for it (a source of a vital that is ``parched``: no wait) and holds more
        of something than at any of its failures, where it can be done right here (a collect or a
        drink: its target in reach). Nothing is booked until :meth:`_take_trial`."""
        view = View.of(facts)
        retry = set(self._retry(facts))
        for action in self._stocking(planner):
            targets = self._stock_targets(action, planner)
            complete = bool(targets) and all(view.count(item) >= n for item, n in targets.items())
            urgent = _produces_any(planner, action, parched)
            waited = urgent or self.env.step_count - self.stock_since.get(action, self.env.step_count) >= STOCK_PATIENCE
            if not complete and not (action in retry and (waited or self._no_way_but_itself(action, facts, planner))):
                continue
            target = _argument(action)
            if (action.startswith("make(") or (action.startswith("place(") and view.facing in planner.placeable)
                    or (action.startswith(("collect(", "drink(")) and view.has(f"reachable({target})"))):
                return action
        return None

    def _no_way_but_itself(self, action: str, facts: Sequence[str], planner: Planner) -> bool:
        """Whether the model holds back an achievement's ``action`` only for want of items the
        beliefs know no way to without doing ``action`` itself (in ``terrain_survival_task`` a
        furnace "fails lacking a wood pickaxe and a wood sword", learnt where both are made only
        by a furnace: every failure lacked them). Every achievement of a Mars world is reachable,
        so such a rule is a guess no plan can put to the test: the action is retried without
        waiting, each time with more of something than at any of its failures."""
        kind, _, what = action.partition("(")
        if self.model is None or f"{kind}_{what[:-1]}" not in self.world.achievements:
            return False
        judgement = self.model.check(sorted(facts), action)
        if judgement.ok or not judgement.missing or any(r.kind != "count" or not r.amount for r in judgement.missing):
            return False
        return not any(planner.has_way(facts, f"have({r.subject},{r.amount})", action) for r in judgement.missing)

    def _take_trial(self, action: str, facts: Sequence[str], probe: bool) -> None:
        """Book a trial of :meth:`_achievement_retry` or :meth:`_belief_probe` as made: only a trial
        the agent makes counts (one passed over for a step of survival stays due: booked when
        chosen, a sapling's retry of water was spent while the player fought a zombie, and a
        parched player never tried the water again)."""
        if probe:
            self.probed.add(action)
            return
        self.stock_rounds[action] += 1
        self.stock_since[action] = self.env.step_count
        self._raise_richest(action, facts)

    def _to_probe(self, planner: Planner) -> list[str]:
        """The makes :meth:`_belief_probe` may yet try, in the achievements' order: not unlocked,
        never tried in this run."""
        out = []
        for achievement in planner.achievements:
            kind, _, what = achievement.partition("_")
            action = f"{kind}({what})"
            if kind == "make" and achievement not in self.env.engine.unlocked and action not in self.probed and action not in self.tried:
                out.append(action)
        return out

    def _belief_probe(self, facts: Sequence[str], planner: Planner) -> str | None:
        """A make not yet unlocked and never tried in this run that the beliefs hold back by one
        station only, every item at hand and another station near: tried once before that station
        is paid for (a furnace of four iron that the make never needed); the planner gathers toward
        it without a station it sees no way to (see :meth:`_to_probe`). Booked by :meth:`_take_trial`."""
        view = View.of(facts)
        for action in self._to_probe(planner):
            short = [i for i, k in planner.book.needed(action).items() if view.count(i) < k]
            stations = planner.book.nearby.get(action, ())
            away = [s for s in stations if not view.has(f"near({s})")]
            if not short and len(away) == 1 and len(stations) > 1:
                return action
        return None

    @staticmethod
    def _parched(facts: Sequence[str], planner: Planner, blocked: set[str]) -> list[str]:
        """The vitals (drink, food) at or below PARCHED whose every source believed in and in reach
        is believed impossible or was given up (what is here does not work; where nothing is in
        reach, exploring for a source is what helps)."""
        reachable = _in_reach(facts)
        out = []
        for vital in ("drink", "food"):
            if _count(facts, vital) > PARCHED:
                continue
            here = [a for a in planner.book.produces.get(vital, {}) if _argument(a) in reachable]
            if here and all(a in planner.book.impossible or a in blocked for a in here):
                out.append(vital)
        return out

    def _parched_trial(self, facts: list[str], rng: random.Random, blocked: set[str], parched: Sequence[str], planner: Planner) -> str | None:
        """What a ``parched`` player tries: a source of the vital that only ever failed, again now
        that more of something is held (see :meth:`_retry`), else an action seen once to give the
        vital unbelieved (see :meth:`_confirmations`), else an action on a reachable material not
        yet tried (it may be the source), else any other retry."""
        sources = [a for a in self._retry(facts) if _produces_any(planner, a, parched)]
        if sources:
            action = rng.choice(sources)
            self._raise_richest(action, facts)
            return action
        again = self._confirmations(facts, blocked, parched)
        if again:
            return again[0]
        return self._untried(facts, rng, blocked) or self._experiment(facts, rng, blocked)

    def _experiment(self, facts: list[str], rng: random.Random, blocked: set[str]) -> str | None:
        """An action that has only ever failed and may not now (see :meth:`_retry`), else one seen
        once to give what it is not believed to (see :meth:`_confirmations`), else an action on a
        reachable material not yet tried in this run."""
        retry = self._retry(facts)
        if retry:
            action = rng.choice(retry)
            self._raise_richest(action, facts)
            return action
        again = self._confirmations(facts, blocked)
        if again:
            return again[0]
        return self._untried(facts, rng, blocked)

    def _untried(self, facts: list[str], rng: random.Random, blocked: set[str]) -> str | None:
        options = []
        for f in facts:
            if f.startswith("reachable(") and f.endswith(")"):
                thing = f[10:-1]
                for action in (f"collect({thing})",):
                    if action not in self.tried and action not in blocked and thing not in NOT_COLLECTED:
                        options.append(action)
        return rng.choice(sorted(options)) if options else None

    def _last_resort(self, facts: Sequence[str], rng: random.Random, blocked: set[str]) -> str | None:
        """At LAST_RESORT_HEALTH or less with drink or food at 0: a collect of a material in reach
        never tried in this run (see :meth:`_untried`), else a walk (unrecorded moves) that bumps
        into the nearest cell of :attr:`untested_ground`. Refused, the ground is a wall the scene
        now lets the player face, and the collect of it is the trial returned; entered unharmed,
        it is walkable ground; entered at a loss, the loss is the lesson (:meth:`_on_enter`)."""
        if _count(facts, "health") > LAST_RESORT_HEALTH:
            return None
        if all(_count(facts, v) > 0 for v in ("drink", "food")):
            return None
        untried = self._untried(list(facts), rng, blocked)
        if untried is not None or not self.untested_ground:
            return untried
        route = self.scene.bump_route(self.untested_ground, LAST_RESORT_MOVES)
        if route is None:
            return None
        moves, cell = route
        material = self.env.engine.world[cell][0]
        if not self._walk(moves):
            return None
        self.untested_ground.discard(material)
        log.info("%s: %s bumps into %s as a last resort (%s)", self.world_name, self.spec.label, material,
                 "refused" if self.scene.pos != cell else "entered")
        if self.env.done or self.scene.pos == cell:
            if not self.env.done and _count(self.skills.state(), "health") >= _count(facts, "health"):
                self.scene.beliefs.avoid.discard(material)
                self.scene.beliefs.walkable.add(material)
            return None
        return f"collect({material})" if material in self.scene.beliefs.solid else None

    def _learn_where_things_are(self) -> None:
        """The scene graph's lesson of an episode: next to what each material was seen."""
        for material, counts in neighbour_counts(self.scene).items():
            self.seen_near.setdefault(material, Counter()).update(counts)
            most, _ = self.seen_near[material].most_common(1)[0]
            self.found_near[material] = most

    def _keep_a_way_out(self) -> None:
        """Before a place: when filling the cell in front would shut the player in (a table set
        in the one gap of a nook walled by diamonds and water), first walk to face another cell of
        that ground that leaves a way out, if one is at most OPEN_MOVES moves off (unrecorded
        moves, as exploring's)."""
        scene = self.scene
        front = scene.front()
        if not scene.shuts_in(front):
            return
        plan = scene.plan_open(self.env.engine.world[front][0])
        if plan is None or len(plan.moves) > OPEN_MOVES:
            return
        log.info("%s: %s walks %d moves not to shut itself in", self.world_name, self.spec.label, len(plan.moves))
        for direction, where in zip(plan.moves, plan.positions):
            if self.env.done or self.env.step_count >= self.steps:
                return
            self.skills.primitive(f"move_{direction}")
            if scene.pos != where:
                return

    def _walk(self, moves: Sequence[str]) -> bool:
        """Take ``moves`` (unrecorded, as exploring's); the last may be a bump. False when the
        episode ended or something stood in the way of one before the last (decide again)."""
        for i, direction in enumerate(moves):
            if self.env.done or self.env.step_count >= self.steps:
                return False
            start = self.scene.pos
            self.skills.primitive(f"move_{direction}")
            if i < len(moves) - 1 and self.scene.pos == start:
                return False
        return True

    def _dig_out(self) -> bool:
        """Shut in (nothing in reach borders ground never seen): walk to face the first cell on the
        way out that a collect of this run worked on (:meth:`Scene.dig_route`) and strike it, as
        unrecorded as exploring's moves; a material the strike left standing is not struck again
        this episode (a tree gives wood and stays). True when a step was taken."""
        diggable = {_argument(a) for a in self.succeeded if a.startswith("collect(")}
        route = self.scene.dig_route(diggable - self.scene.beliefs.avoid - self.undiggable)
        if route is None:
            return False
        moves, cell = route
        first = self.env.step_count
        if not self._walk(moves):
            return self.env.step_count > first
        if self.scene.front() == cell and not self.env.done and self.env.step_count < self.steps:
            material = self.env.engine.world[cell][0]
            self.skills.primitive("do")
            if self.env.engine.world[cell][0] == material:
                self.undiggable.add(material)
        return self.env.step_count > first

    def _explore(self, rng: random.Random, seek: str | None = None) -> None:
        """Walk toward the edge of the map seen so far (unrecorded moves); when looking for a
        material, toward the edge nearest to what it is believed to be found next to. Standing on
        ground it keeps off, the walk leaves it by the shortest way first; hemmed in by such
        ground, it walks on it. Every call takes at least one step (a wait if no move is left)."""
        frontier = self.scene.frontier()
        moves: Sequence[str] = self._escape()
        heeding = not moves
        if not moves and frontier:
            near = self.found_near.get(seek) if seek else None
            candidates = frontier[:3]
            if near is not None:
                import numpy as np

                from ..envs.mars.world import MATERIALS

                if near in MATERIALS:
                    spots = np.argwhere(self.scene.seen & (self.scene.material == MATERIALS.index(near) + 1))
                    if len(spots):
                        ranked = sorted(frontier[:60], key=lambda c: (int(np.abs(spots - np.array(c)).sum(axis=1).min()), c))
                        candidates = ranked[:3]
            cell = rng.choice(candidates)
            moves = self.scene.path_to(cell) or ()
        if not moves and not frontier and self._dig_out():
            return
        if not moves:
            ways = self._open_ways()
            moves = [rng.choice(ways or ["left", "right", "up", "down"])] * 3
            heeding = bool(ways)
        first = self.env.step_count
        for direction in list(moves)[:FRONTIER_STEPS]:
            if self.env.done or self.env.step_count >= self.steps:
                return
            if heeding and direction not in self._open_ways():
                break  # ground kept off ahead (learnt on the way, or a random walk's next step)
            start = self.scene.pos
            self.skills.primitive(f"move_{direction}")
            if self.scene.pos == start:
                break
        if self.env.step_count == first and not self.env.done:
            self.skills.primitive("noop")


STOCK_CAP = INVENTORY_CAP
"""Crafter's inventory limit: no stock target above it."""
STOCK_PATIENCE = 150
"""Steps a richer retry waits for its whole stock before it settles for holding more of something."""
STOCK_ROUNDS = STOCK_CAP
"""Richer retries of one place or make per run before its stock is given up: each holds twice as
many of every item as any failure did (see AgentRun._stock_targets), so that an item held once at
a failure reaches the cap in four rounds; rounds spent before any of it was held count too (with
three rounds, spent before any coal was held, a table of four coal was never found)."""
NOT_COLLECTED = ("cow", "zombie", "skeleton", "arrow", "plant", "ripe_plant")
"""What is in reach but is no material to collect."""
COUNTED_ON = {"sleep": {"energy"}, "shelter": {"energy"}}
"""What an action is done for by the planner's survival itself, though no rule says it gives it: no
surprise to confirm (a sleep "confirmed" by day in the open is a zombie's blow of seven)."""
RETRIED = ("place", "make", "collect", "drink")
"""Kinds of action an experiment tries again after it has only ever failed."""
EXPECTED = 0.5
"""A possible effect at this chance or more is expected of a success (see _surprising_effects)."""


STARVED = {"drink": "thirst", "food": "hunger", "energy": "fatigue"}
"""The want a vital at 0 is, named as a cause of death."""


def death_cause(vitals: dict[str, int]) -> str:
    """Why a player with these vitals at its death died: the wants of the vitals at 0, joined by
    "+" in the order drink, food, energy (each drains health while it lasts), else "harm" (blows,
    arrows, lava or ground that kills, with every vital above 0)."""
    wants = [name for vital, name in STARVED.items() if vitals.get(vital, 1) <= 0]
    return "+".join(wants) or "harm"


def _argument(action: str) -> str | None:
    """The argument of an action term (``collect(water)`` -> ``water``), None for one without."""
    return action[action.index("(") + 1 : -1] if "(" in action else None


def _in_reach(facts: Sequence[str]) -> set[str]:
    """What the player faces or can walk up to."""
    return {f[10:-1] for f in facts if f.startswith("reachable(")} | {f[7:-1] for f in facts if f.startswith("facing(")}


def _produces_any(planner: Planner, action: str, items: Sequence[str]) -> bool:
    """The planner believes ``action`` gives one of ``items``."""
    return any(action in planner.book.produces.get(item, {}) for item in items)


def _parched_overrides(goal: str, parched: Sequence[str]) -> bool:
    """Whether a ``parched`` player's trial replaces the planner's ``goal``: not when the goal
    already tops up a parched vital, nor a defence, nor the night's shelter (thirst costs a health
    point in some thirty steps asleep; a night of zombies in the open, far more: trials at night
    left a player dead by the middle of it)."""
    return bool(parched) and goal not in {f"survive: {v}" for v in parched} and not goal.startswith(("survive: defend", "survive: the night"))


def _holdings(facts: Sequence[str]) -> Counter:
    """Items held (vitals left out: they are not what an action needs)."""
    return Counter({item: n for item, n in View.of(facts).counts.items() if item not in VITALS})


def _count(facts: Sequence[str], item: str) -> int:
    prefix = f"has({item},"
    for f in facts:
        if f.startswith(prefix):
            return int(f[len(prefix):-1])
    return 0


def _gained(t: Transition) -> set[str]:
    def counts(facts):
        out = {}
        for f in facts:
            if f.startswith("has(") and "," in f:
                item, _, n = f[4:-1].rpartition(",")
                if n.isdigit():
                    out[item] = int(n)
        return out

    before, after = counts(t.before), counts(t.after)
    return {i for i, n in after.items() if n > before.get(i, 0)}


def run_agent(spec: AgentSpec, world: str, *, episodes: int = 5, steps: int = 1000, seed: int = 0, on_episode=None) -> list[EpisodeResult]:
    return AgentRun(spec, world, steps=steps, seed=seed).run(episodes, on_episode)
