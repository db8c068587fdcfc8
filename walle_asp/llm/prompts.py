"""The prompts, as data: what the model is told at each step, and their versions.

A version is part of every cache key: change a prompt's text, bump its version, and cached
answers to the old text are no longer used.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from ..records import Transition

INDUCE_VERSION = "induce-v1"
TRANSLATE_VERSION = "translate-v4"
REPAIR_VERSION = "repair-v4"
PRIOR_VERSION = "prior-v1"

SYSTEM = (
    "You learn the rules of a game whose rules differ from common sense and from Minecraft or Crafter. "
    "You answer briefly and exactly in the format asked."
)

VOCABULARY = """\
Vocabulary (clingo ASP; T is the situation):
  occurs(T, A)     the action taken, e.g. place(table), make(wood_pickaxe), collect(stone), eat(cow), sleep
  holds(T, F)      F is true before the action: near(M), facing(X), on(M), sees(C), sleeping, night, has(I, N)
  count(T, I, N)   the player has N of item I (N is 0 when the player has none)
A failure rule:  fails(r_NAME, T) :- occurs(T, ACTION), CONDITIONS.
An effect rule:  effect(r_NAME, T, lost(ITEM, N)) :- occurs(T, ACTION), not failed(T).
                 (or gained(ITEM, N) instead of lost(ITEM, N))
Use only these predicates, no helper predicates, variables in capitals, constants in lower case."""

# Failure examples come last: a small model copies most from the turns nearest its own.
FEW_SHOT = (
    ("Placing a table uses up 1 wood.",
     "effect(r_table_cost, T, lost(wood, 1)) :- occurs(T, place(table)), not failed(T)."),
    ("Collecting a tree gives the player 1 wood.",
     "effect(r_tree_wood, T, gained(wood, 1)) :- occurs(T, collect(tree)), not failed(T)."),
    ("Placing a table fails when the player has fewer than 2 wood.",
     "fails(r_table_wood, T) :- occurs(T, place(table)), count(T, wood, N), N < 2."),
    ("Making a wood pickaxe fails unless the player is near a table.",
     "fails(r_pickaxe_table, T) :- occurs(T, make(wood_pickaxe)), not holds(T, near(table))."),
    ("Attacking a zombie fails when the player is sleeping.",
     "fails(r_attack_sleeping, T) :- occurs(T, attack(zombie)), holds(T, sleeping)."),
    ("Collecting stone fails when the player has no wood pickaxe.",
     "fails(r_stone_pickaxe, T) :- occurs(T, collect(stone)), count(T, wood_pickaxe, 0)."),
)


def _outcome(success: bool) -> str:
    return "succeeded" if success else "FAILED"


def describe_transition(t: Transition, *, predicted: bool | None = None) -> str:
    """One transition on one line: state, action, what was predicted and what happened."""
    parts = [f"state: {', '.join(t.before) or '(nothing)'}", f"action: {t.action}"]
    if predicted is not None:
        parts.append(f"predicted: {'success' if predicted else 'failure'}")
    parts.append(f"observed: {_outcome(t.success)}")
    if t.feedback:
        parts.append(f"feedback: {' '.join(t.feedback.split())}")
    return f"- {'; '.join(parts)}"


def names_seen(transitions: Iterable[Transition]) -> tuple[list[str], list[str], list[str]]:
    """The actions, the fluents other than inventory, and the inventory items in ``transitions``, sorted."""
    actions, fluents, items = set(), set(), set()
    for t in transitions:
        actions.add(t.action)
        for fact in t.before:
            if fact.startswith("has(") and "," in fact:
                items.add(fact[4:].split(",", 1)[0])
            else:
                fluents.add(fact)
    return sorted(actions), sorted(fluents), sorted(items)


def induce_messages(mispredicted: Sequence[Transition], correct: Sequence[Transition], current_rules: str, max_rules: int) -> list[dict[str, str]]:
    rules = current_rules.strip() or "(none yet: we assume every action succeeds)"
    lines = [
        "Current rules, in ASP (fails(...) means the action is predicted to fail):",
        rules,
        "",
        "These actions were predicted wrongly:",
        *(describe_transition(t, predicted=not t.success) for t in mispredicted),
    ]
    if correct:
        lines += ["", "These were predicted right:", *(describe_transition(t) for t in correct)]
    lines += [
        "",
        f"Write at most {max_rules} short rules in plain English that explain the wrong predictions, "
        'such as "Making a bed fails when the player has fewer than 3 wool." or "Making a bed uses up 3 wool." '
        'One rule per line, each line starting with "- ". No other text.',
    ]
    return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": "\n".join(lines)}]


def translate_messages(rule: str, transitions: Sequence[Transition] = ()) -> list[dict[str, str]]:
    """The instruction and vocabulary as the system message, the examples as earlier turns of the
    conversation (small models follow those far better than examples inside one message)."""
    system = ["Translate each game rule into one ASP clause. Answer with the clause only.", "", VOCABULARY]
    actions, fluents, items = names_seen(transitions)
    if actions:
        system += [
            "",
            f"Actions in this game: {', '.join(actions)}",
            f"Fluents in this game: {', '.join(fluents)}",
            f"Items counted with count(T, ITEM, N): {', '.join(items)}",
        ]
    messages = [{"role": "system", "content": "\n".join(system)}]
    for text, clause in FEW_SHOT:
        messages += [{"role": "user", "content": f"Rule: {text}"}, {"role": "assistant", "content": clause}]
    messages.append({"role": "user", "content": f"Rule: {rule}"})
    return messages


def repair_message(clause: str, problems: Sequence[str]) -> dict[str, str]:
    listed = "\n".join(f"  {p}" for p in problems)
    text = f"clingo rejected this clause:\n  {clause}\n{listed}\nAnswer with the corrected clause only."
    return {"role": "user", "content": text}


def prior_messages(t: Transition) -> list[dict[str, str]]:
    seen = t.observation.strip() if t.observation else "You have: " + (", ".join(t.before) or "nothing")
    text = (
        "You play a game like Crafter.\n"
        f"Observation:\n{seen}\n\n"
        f"Action: {t.action}\n"
        "Will this action succeed? Answer yes or no."
    )
    return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": text}]
