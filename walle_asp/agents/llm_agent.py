"""An LLM as the agent's proposer: the next action from Mars's text observation.

    proposer = LLMProposer(LLMClient(config), env.text_observation, world.achievements)
    step = proposer.propose(facts, unlocked, blocked)      # Step("collect(tree)", 1.0, "llm") or None

It plays the role of :class:`~walle_asp.agents.planner.Planner` in the MPC loop
(:class:`~walle_asp.agents.mpc.MPC`): ``propose(facts, unlocked, blocked, hurt) -> Step | None``,
``observe(action, success, gained)`` after each committed action, a ``book`` the loop absorbs
the world model's judgements into, and a ``judge`` slot (unused: the model judges through MPC).

The prompt follows Mars's LLM baselines (SEMANTICS §7): the text observation, and an answer
``ACTION: <name>``. It also lists the achievements still to unlock, the last outcomes, and every
judgement the world model gave on proposals in the current state (its feedback text: the rule,
the missing conditions, the knowledge graph's hints), so that the next proposal can take it into
account. With ``show_book`` (knowledge in the prompt) the beliefs of ``book`` are written out too.

Answers name our high-level actions (``collect(tree)``, ``go_to(water)``, ``make(wood_pickaxe)``)
or Mars's primitive names (``move_left``, ``do``, ``place_table``, ``make_wood_pickaxe``); a
primitive is mapped onto a high-level action (``do`` by what is in front: ``collect``, ``drink``,
``eat`` or ``attack``). An answer that names no action, or one that is blocked, is asked again
once, saying why; then ``propose`` returns ``None`` and the loop explores.

Use the proposer with look-ahead 1: the observation is always the real one, so the LLM cannot
propose for a predicted state.
"""

from __future__ import annotations

import logging
import re
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

from ..envs.mars.engine import DIRECTIONS
from ..envs.mars.scene import CREATURE_KINDS
from ..envs.mars.skills import EATABLE_TARGETS
from ..envs.mars.world import MAKEABLE, MATERIALS, PLACEABLE
from ..llm.client import LLMClient
from ..worldmodel import Judgement
from .beliefs import RecipeBook
from .planner import Step

log = logging.getLogger(__name__)

PROMPT_VERSION = "mars-act-v1"
GOAL = "llm"

SYSTEM = (
    "You play a 2D survival game like Crafter or Minecraft, but the rules of this world may differ from both. "
    "Each turn you choose one action. Answer with one line: ACTION: <action>."
)

ACTIONS_HELP = (
    "Actions: collect(M) mines the material M (walking to it first), e.g. collect(tree), collect(stone); "
    "drink(water); go_to(X) walks until facing X; place(stone|table|furnace|plant) places in front; "
    "make(wood_pickaxe|stone_pickaxe|iron_pickaxe|wood_sword|stone_sword|iron_sword); "
    "eat(cow), eat(plant); attack(zombie), attack(skeleton); sleep; move(left|right|up|down). "
    "Mars's names also work: move_left, do (act on what is in front), place_table, make_wood_pickaxe, sleep."
)

EXAMPLE = "Example answer:\nACTION: collect(tree)"

_ANSWER = re.compile(r"ACTION\s*[:=]\s*\**\s*`?([A-Za-z_]+(?:\s*\([A-Za-z_,\s]*\))?)", re.I)
_TERM = re.compile(r"\b([a-z_]+)\s*\(\s*([a-z_]+)\s*\)|\b(sleep|do|noop|move_(?:left|right|up|down)|place_[a-z]+|make_[a-z_]+)\b")
_ARGUMENTS: dict[str, tuple[str, ...]] = {
    "collect": MATERIALS,
    "drink": MATERIALS,
    "place": PLACEABLE,
    "make": MAKEABLE,
    "attack": CREATURE_KINDS,
    "eat": EATABLE_TARGETS,
    "go_to": MATERIALS + CREATURE_KINDS,
    "move": tuple(DIRECTIONS),
}
_NULLARY = ("sleep", "do", "noop")


def facing(facts: Iterable[str]) -> str | None:
    for f in facts:
        if f.startswith("facing(") and f.endswith(")"):
            return f[7:-1]
    return None


def do_action(target: str | None, drinkable: Sequence[str]) -> str:
    """The high-level action a primitive ``do`` performs on ``target`` (what is in front)."""
    if target in ("plant", "ripe_plant"):
        return "eat(plant)"
    if target in ("zombie", "skeleton"):
        return f"attack({target})"
    if target == "cow":
        return "eat(cow)"
    if target in MATERIALS:
        return f"drink({target})" if target in drinkable else f"collect({target})"
    return "do"


def to_action(name: str, facts: Iterable[str], drinkable: Sequence[str] = ("water",)) -> str | None:
    """A high-level action term for an answer's action name, or ``None`` when it is none."""
    name = re.sub(r"\s+", "", name.strip().strip("`*.").lower())
    if name in _NULLARY:
        return do_action(facing(facts), drinkable) if name == "do" else name
    if name.startswith("move_") and name[5:] in DIRECTIONS:
        return f"move({name[5:]})"
    for prefix in ("place", "make"):
        if name.startswith(prefix + "_") and name[len(prefix) + 1:] in _ARGUMENTS[prefix]:
            return f"{prefix}({name[len(prefix) + 1:]})"
    match = re.fullmatch(r"([a-z_]+)\(([a-z_]+)\)", name)
    if match and match[2] in _ARGUMENTS.get(match[1], ()):
        return f"{match[1]}({match[2]})"
    if match and match[1] == "eat" and match[2] == "ripe_plant":
        return "eat(plant)"
    return None


def parse_answer(text: str, facts: Iterable[str], drinkable: Sequence[str] = ("water",)) -> str | None:
    """The action of a model's answer: the ``ACTION:`` line, else the first action named anywhere."""
    facts = list(facts)
    for match in _ANSWER.finditer(text):
        action = to_action(match[1], facts, drinkable)
        if action:
            return action
    for match in _TERM.finditer(text.lower()):
        action = to_action(match[0], facts, drinkable)
        if action:
            return action
    return None


@dataclass
class FeedbackBook(RecipeBook):
    """A recipe book that also keeps the world model's feedback text on each judged proposal."""

    heard: list[str] = field(default_factory=list)

    @classmethod
    def of(cls, book: RecipeBook) -> "FeedbackBook":
        copy = book.copy()
        return cls(copy.produces, copy.requires, copy.nearby, copy.consumes, copy.impossible, copy.avoid, copy.needs)

    def absorb(self, action: str, judgement: Judgement) -> bool:
        self.heard.append(judgement.feedback(action))
        return super().absorb(action, judgement)


def describe_book(book: RecipeBook, limit: int = 40) -> list[str]:
    """The beliefs of ``book`` in words, one line each: what actions need and what produces items."""
    lines = []
    actions = sorted(set(book.requires) | set(book.consumes) | set(book.nearby) | set(book.needs) | set(book.avoid) | book.impossible)
    for action in actions:
        if action in book.impossible:
            lines.append(f"{action}: always fails")
            continue
        parts = [f"{k} {item}" for item, k in sorted(book.needed(action).items())]
        parts += [f"near {s}" for s in sorted(book.nearby.get(action, ()))]
        parts += sorted(book.needs.get(action, ()))
        parts += [f"not {f}" for f in sorted(book.avoid.get(action, ()))]
        uses = [f"{k} {item}" for item, k in sorted(book.consumes.get(action, {}).items())]
        if parts:
            lines.append(f"{action} needs {', '.join(parts)}" + (f"; uses up {', '.join(uses)}" if uses else ""))
    for item, ways in sorted(book.produces.items()):
        if ways:
            lines.append(f"{item} comes from {', '.join(sorted(ways))}")
    return lines[:limit]


class LLMProposer:
    """Proposes actions with an LLM; a drop-in for :class:`Planner` inside :class:`MPC`."""

    def __init__(
        self,
        client: LLMClient,
        observation: Callable[[], str],
        achievements: Sequence[str],
        *,
        book: RecipeBook | None = None,
        show_book: bool = False,
        feedback: Callable[[], str] | None = None,
        drinkable: Sequence[str] = ("water",),
        history: int = 6,
        asks: int = 2,
    ):
        self.client = client
        self.observation = observation
        self.achievements = list(achievements)
        self.show_book = show_book
        self.env_feedback = feedback
        self.drinkable = tuple(drinkable)
        self.asks = asks
        self.outcomes: deque[str] = deque(maxlen=history)
        self.judge = None
        self.book = book if book is not None else RecipeBook()
        self.answers: list[str] = []

    @property
    def book(self) -> FeedbackBook:
        return self._book

    @book.setter
    def book(self, value: RecipeBook) -> None:
        heard = self._book.heard if hasattr(self, "_book") else []
        self._book = value if isinstance(value, FeedbackBook) else FeedbackBook.of(value)
        self._book.heard = heard

    # ------------------------------------------------------------------ the proposer's protocol

    def propose(self, facts: Iterable[str], unlocked: Iterable[str], blocked: set[str] = frozenset(), hurt: bool = False) -> Step | None:
        """``hurt``: health dropped since the last decision (the prompt says so)."""
        facts = list(facts)
        messages = self.messages(set(unlocked), blocked, hurt)
        for ask in range(1, self.asks + 1):
            answer = self.client.complete(messages, prompt_version=PROMPT_VERSION, purpose="next action").text
            self.answers.append(answer)
            action = parse_answer(answer, facts, self.drinkable)
            if action is not None and action not in blocked:
                return Step(action, 1.0, GOAL)
            why = "names no action I can run" if action is None else f"proposes {action}, which is ruled out now"
            log.info("LLM answer %d %s: %r", ask, why, answer[:200])
            messages = messages + [
                {"role": "assistant", "content": answer},
                {"role": "user", "content": f"That answer {why}. Choose another action. Answer with one line: ACTION: <action>."},
            ]
        return None

    def observe(self, action: str, success: bool, gained: Iterable[str]) -> None:
        gained = sorted(gained)
        line = f"{action}: {'succeeded' if success else 'FAILED'}"
        if gained:
            line += f", gained {', '.join(gained)}"
        if self.env_feedback is not None:
            said = " ".join(self.env_feedback().split())
            if said:
                line += f" ({said})"
        self.outcomes.append(line)
        self._book.heard.clear()

    # ------------------------------------------------------------------ the prompt

    def messages(self, unlocked: set[str], blocked: Iterable[str] = (), hurt: bool = False) -> list[dict[str, str]]:
        todo = [a for a in self.achievements if a not in unlocked]
        parts = [f"Achievements still to unlock: {', '.join(todo) if todo else 'none'}."]
        if self.show_book:
            known = describe_book(self._book)
            if known:
                parts.append("What you know about this world:\n" + "\n".join(f"- {line}" for line in known))
        if self.outcomes:
            parts.append("Your last actions:\n" + "\n".join(f"- {line}" for line in self.outcomes))
        if self._book.heard:
            parts.append("The world model judged your proposals for this state:\n" + "\n".join(f"- {line}" for line in self._book.heard))
        if hurt:
            parts.append("You just lost health.")
        ruled_out = sorted(set(blocked))
        if ruled_out:
            parts.append(f"Do not choose: {', '.join(ruled_out)}.")
        parts.append("Observation:\n" + self.observation().strip())
        parts.append(ACTIONS_HELP)
        parts.append(EXAMPLE)
        parts.append("Your action?")
        return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": "\n\n".join(parts)}]


def llm_proposer(client: LLMClient, env, book: RecipeBook, *, show_book: bool) -> LLMProposer:
    """The proposer for one episode of a :class:`~walle_asp.envs.mars.env.MarsEnv`."""
    return LLMProposer(
        client,
        env.text_observation,
        env.world.achievements,
        book=book,
        show_book=show_book,
        feedback=lambda: env.info["event"],
        drinkable=env.world.drink_sources(),
    )
