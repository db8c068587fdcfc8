"""Failure rules from a mode bias: enumerate bodies for the actions that failed, keep the consistent.

For each ground action with failures that are not marked stochastic, every literal of the mode
bias that is true in at least one of them is a building block. A body (up to ``max_literals``
literals, conjunctions only of literals that are not already consistent alone) is kept when it is
true in at least ``min_support`` failures and its precision on this action's transitions (failures
it is true in over all transitions it is true in) is at least ``min_precision``. An action that
never succeeded gets the empty body too, once it has failed ``min_unexplained`` times: the data
cannot tell its cause, and the most general rule is the one later evidence will refute (before
that, one failure is too little to condemn an action for good: it gets only the conjunction of the
tools missing at every failure, "it fails until one of these is held"). Literals with the same coverage are merged into one:
for ``lacks`` the amount every success of the action used up when that is among them (a table
that costs two diamonds needs two), else the most conservative (the smallest ``k`` of a ``lacks``,
the largest of a ``holds_at_least``), so that a rule claims as little unseen ground as the data
allows.

This is a proposer: clingo then checks every candidate against every transition (the consistency
encoding) and the selection encoding chooses among them.
"""

from __future__ import annotations

import hashlib
import re
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from ..records import Provenance, Rule, Transition
from .literals import Literal, ModeBias, StateView, candidate_literals, view_of


@dataclass(frozen=True)
class Candidate:
    rule: Rule
    size: int
    support: int


def _slug(text: str) -> str:
    return re.sub(r"_+", "_", re.sub(r"[^a-z0-9_]", "_", text.lower())).strip("_")


def rule_id(action: str, literals: Sequence[Literal], lifted: bool) -> str:
    """A readable id derived from the rule's content; long ones end in a content hash."""
    argument = _argument(action) if lifted else None
    head = _slug(action if not lifted else action.split("(", 1)[0] + "_x")

    def part(lit: Literal) -> str:
        slug = _slug(lit.slug())
        return re.sub(rf"(?<![a-z0-9]){re.escape(argument)}(?![a-z0-9])", "x", slug) if argument else slug

    parts = [head] + [part(lit) for lit in literals]
    rid = "r_" + "_".join(parts) if literals else f"r_{head}_always"
    if len(rid) > 72:
        digest = hashlib.sha1(rid.encode()).hexdigest()[:8]
        rid = rid[:60].rstrip("_") + "_" + digest
    return rid


def _argument(action: str) -> str | None:
    match = re.fullmatch(r"[a-z_][A-Za-z0-9_']*\(([a-z_][A-Za-z0-9_']*)\)", action)
    return match.group(1) if match else None


def clause_for(rid: str, action: str, literals: Sequence[Literal], lift: str | None = None) -> str:
    occurs = f"occurs(T,{action})" if lift is None else f"occurs(T,{action.split('(', 1)[0]}(X))"
    body = [occurs] + [lit.asp(f"N{i}" if len(literals) > 1 else "N", lift) for i, lit in enumerate(literals)]
    return f"fails({rid},T) :- {', '.join(body)}."


def _gloss(action: str, literals: Sequence[Literal], lift: str | None) -> str:
    if not literals:
        return f"{action} always fails"
    shown = action if lift is None else action.split("(", 1)[0] + "(X)"
    words = [lit.words() if lift is None else lit.words().replace(lift, "X") for lit in literals]
    return f"{shown} fails with {' and '.join(words)}"


def _bits(views: Sequence[StateView], lit: Literal, idx: Sequence[int]) -> int:
    bits = 0
    for pos, i in enumerate(idx):
        if lit.true_in(views[i]):
            bits |= 1 << pos
    return bits


def _merge_equal(literals: list[Literal], cover: dict[Literal, tuple[int, int]], consumed: dict[str, int]) -> list[Literal]:
    """One literal per coverage and subject: for a count, the amount the action is seen to consume,
    else the most conservative threshold."""
    best: dict[tuple, Literal] = {}

    def better(a: Literal, b: Literal) -> bool:
        if a.family == b.family == "lacks" and a.subject == b.subject:
            uses = consumed.get(a.subject)
            if uses in (a.k, b.k) and a.k != b.k:
                return a.k == uses
            return a.k < b.k
        if a.family == b.family == "holds_at_least" and a.subject == b.subject:
            return a.k > b.k
        return a.sort_key < b.sort_key

    for lit in literals:
        key = (cover[lit], lit.family, lit.subject)
        if key not in best or better(lit, best[key]):
            best[key] = lit
    return sorted(best.values(), key=lambda lit: lit.sort_key)


def drifting_items(transitions: Sequence[Transition], bias: ModeBias) -> set[str]:
    """Items whose count changes during the passive actions (navigation) or after a certain
    failure (a failed action takes and gives nothing), or drops by one after some but not all
    successes of each of two actions or more (hunger that strikes during a long collect, when walks
    are seldom recorded): they drift on their own."""
    out = set()
    drops: dict[str, dict[str, list[bool]]] = defaultdict(lambda: defaultdict(list))
    for t in transitions:
        if not t.after:
            continue
        before, after = view_of(t), view_of(Transition(id="after", before=t.after, action=t.action, success=True))
        if t.action_name in bias.passive_actions or (not t.success and not t.stochastic):
            out.update(i for i in set(before.counts) | set(after.counts) if before.counts.get(i, 0) != after.counts.get(i, 0))
        elif t.success and not t.stochastic:
            for item in set(before.counts) | set(after.counts):
                drops[item][t.action].append(before.counts.get(item, 0) - after.counts.get(item, 0) == 1)
    for item, by_action in drops.items():
        if sum(1 for seen in by_action.values() if any(seen) and not all(seen)) >= 2:
            out.add(item)
    return out


@dataclass(frozen=True)
class ItemRoles:
    """What the transitions show items to be: ``spent``, used up by some action (resources);
    ``tools``, made by an action that used up other items and never used up themselves, and what
    such an action was ever asked to make."""

    spent: frozenset[str] = frozenset()
    tools: frozenset[str] = frozenset()
    drifting: frozenset[str] = frozenset()
    """Items that drift on their own, such as vitals (see drifting_items)."""
    placed: frozenset[str] = frozenset()
    """What the player was seen to put down (the argument of a successful ``station_actions`` action),
    and the stations the bias knows it puts down (``ModeBias.known_stations``)."""
    facing_actions: frozenset[str] | None = None
    """Names of the actions some success of which changed what the player faces (a collect, a
    place): what is faced matters to them; None when not known."""
    makers: frozenset[str] = frozenset()
    """Names of the actions some success of which gave a tool (a make)."""


def item_roles(transitions: Sequence[Transition], bias: ModeBias, drifting: set[str] = frozenset()) -> ItemRoles:
    spent, made = set(), set()
    placed = {t.action[len(t.action_name) + 1 : -1] for t in transitions if t.success and t.action_name in bias.station_actions and "(" in t.action}
    placed |= set(bias.known_stations or ())
    facing_actions = {
        t.action_name for t in transitions
        if t.success and t.after and t.action_name not in bias.passive_actions and _faced(t.before) != _faced(t.after)
    }
    gains: dict[str, set[str]] = defaultdict(set)
    for t in transitions:
        if t.success and not t.stochastic and t.after and t.action_name not in bias.passive_actions:
            before, after = view_of(t), view_of(Transition(id="after", before=t.after, action=t.action, success=True))
            lost = {i for i, c in before.counts.items() if after.counts.get(i, 0) < c} - set(drifting)
            spent |= lost
            gained = {i for i, c in after.counts.items() if c > before.counts.get(i, 0)}
            gains[t.action_name] |= gained
            if lost:
                made.update(gained)
    tools = frozenset(made - spent - set(drifting))
    makers = frozenset(name for name, gained in gains.items() if gained & tools)
    # what a maker was ever asked for is a tool too, made or not yet (an iron pickaxe that coal needs)
    tools |= {t.action[len(t.action_name) + 1 : -1] for t in transitions if t.action_name in makers and "(" in t.action} - spent - set(drifting)
    return ItemRoles(frozenset(spent), tools, frozenset(drifting), frozenset(placed), frozenset(facing_actions), makers)


def _faced(facts: Sequence[str]) -> set[str]:
    return {f for f in facts if f.startswith("facing(")}


def _weight(literals: Sequence[Literal], consumed: dict[str, int], roles: ItemRoles = ItemRoles(), suspects: bool = False, weak: tuple[str, ...] = (), action_name: str | None = None) -> int:
    """The size selection minimises: three per literal, plus one unless every literal is a count the
    action is seen to use up (an action that uses two diamonds cannot succeed with fewer: of the
    rules that explain the same failures, that one is the safe guess), plus one when the rule asks
    for a resource (an item some action uses up) that this action does not use: of a pickaxe and a
    diamond that were held alike, the durable tool is the likelier requirement; plus one when it asks
    for an item not used up by this action that is no tool (a raw material, as likely to have been
    held by chance as needed); plus three (a literal's worth) when it reads a ``weak`` fluent, two
    when it reads the count of a drifting item (a vital's level explains failures by coincidence);
    plus three (a literal's worth) when it blames holding at least so many of an item (too much of
    something is seldom why an action fails: of "lava fails holding two stones" and "lava fails
    with no sapling", where every failure held stones and lacked the sapling every success held,
    the second); plus one when it blames not facing something (one thing is faced at a time, so
    that holds almost everywhere: what is missing nearby is the likelier cause); plus three (a
    literal's worth) when it blames something being nearby (what is near seldom stops an action,
    and grass is near almost everywhere: of "fails near grass" and "fails with no furnace near", the
    second; lava collected twice with six saplings and failing three times without, each time by a
    path, was "fails near a path" while the extra weight was one); plus one when
    it blames something missing nearby that the player was never seen to put down, once something
    was (of "no furnace near" and "no diamond near", the station the player places), three (a
    literal's worth) when the action is not one seen to make a tool (of "water fails away from sand"
    and "water fails with no sapling", where every drink stood by the sand that gave the sapling,
    the second); plus one when
    it reads what is faced for an action no success of which changed it (a make takes nothing from
    the cell in front: of "fails facing diamond" and "fails with no furnace near", the second); plus
    one when an action that gives a tool is said to need another tool (tools are made of materials
    at stations: a stone sword made before every stone pickaxe is held there by chance); plus one when
    it reads the time of day (of "fails in daylight" and "fails with no furnace near", where every
    failure fell in the day, the second); plus one when it asks for more of an item than every
    success of the action used up (a stone sword seen to use one stone, said to need five: the
    five were held by chance, and of that and "no furnace near", the second); plus one when it asks
    for more than one of an item the action does not use up (what is only held, a tool or a sapling
    in hand, is held one at a time: of "fails with fewer than two diamonds" and "fails with no
    sapling", where every failure lacked both and diamonds were never spent by it, the second). A conjunction of
    ``suspects`` (see :func:`_specific_where_ambiguous`) names one cause the data cannot single out
    and weighs as one literal."""
    entailed = all(lit.family == "lacks" and consumed.get(lit.subject) == lit.k for lit in literals)
    unused_resource = any(lit.family == "lacks" and lit.subject in roles.spent and lit.subject not in consumed for lit in literals)
    raw = any(lit.family == "lacks" and lit.subject not in roles.tools and lit.subject not in consumed for lit in literals)
    overasks = any(lit.family == "lacks" and consumed.get(lit.subject, lit.k) < lit.k for lit in literals)
    hoards = any(lit.family == "lacks" and lit.k > 1 and lit.subject not in consumed for lit in literals)
    reads_weak = 3 * any(lit.family in ("holds", "absent") and lit.subject.split("(")[0] in weak for lit in literals)
    vital = 2 * any(lit.family in ("lacks", "holds_at_least") and lit.subject in roles.drifting for lit in literals)
    excess = 3 * any(lit.family == "holds_at_least" and lit.subject not in roles.drifting for lit in literals)
    unfaced = any(lit.family == "absent" and lit.subject.startswith("facing(") for lit in literals)
    crowded = 3 * any(lit.family == "holds" and lit.subject.startswith("near(") for lit in literals)
    unplaced = bool(roles.placed) and any(lit.family == "absent" and lit.subject.startswith("near(") and lit.subject[5:-1] not in roles.placed for lit in literals)
    makes_nothing = bool(roles.makers) and action_name is not None and action_name not in roles.makers
    unplaced_weight = (3 if makes_nothing else 1) * unplaced  # stations serve makes
    blind = (
        action_name is not None and roles.facing_actions is not None and action_name not in roles.facing_actions
        and any(lit.family in ("holds", "absent") and lit.subject.startswith("facing(") for lit in literals)
    )
    tool_for_tool = action_name in roles.makers and any(lit.family == "lacks" and lit.subject in roles.tools for lit in literals)
    timed = any(lit.family in ("holds", "absent") and lit.subject == "night" for lit in literals)
    return (
        3 * (1 if suspects and literals else len(literals)) + (0 if literals and entailed else 1)
        + unused_resource + raw + overasks + hoards + reads_weak + vital + excess + unfaced + crowded + unplaced_weight + blind + tool_for_tool + timed
    )


def _consumed(views: Sequence[StateView], transitions: Sequence[Transition], idx: Sequence[int]) -> dict[str, int]:
    """Items every success of the action used up in the same amount: a success needs at least that."""
    amounts: dict[str, set[int]] = {}
    successes = [i for i in idx if transitions[i].success and not transitions[i].stochastic and transitions[i].after]
    if not successes:
        return {}
    for n, i in enumerate(successes):
        after = view_of(Transition(id="after", before=transitions[i].after, action=transitions[i].action, success=True))
        lost = {item: c - after.counts.get(item, 0) for item, c in views[i].counts.items() if after.counts.get(item, 0) < c}
        if n == 0:
            amounts = {item: {d} for item, d in lost.items()}
        else:
            amounts = {item: ds | {lost[item]} for item, ds in amounts.items() if item in lost}
    return {item: next(iter(ds)) for item, ds in amounts.items() if len(ds) == 1}


def _weak(lit: Literal, bias: ModeBias) -> bool:
    return lit.family in ("holds", "absent") and lit.subject.split("(", 1)[0] in bias.weak_fluent_names


def _specific_where_ambiguous(alone: Sequence[Literal], cover: dict, consumed: dict[str, int], bias: ModeBias, roles: ItemRoles = ItemRoles(), maker: bool = False, kind: str | None = None, kin: frozenset[str] = frozenset()) -> list[tuple[tuple[Literal, ...], int, bool]]:
    """One-literal bodies; where several explain exactly the same few failures (fewer than
    ``decisive_support``) and no success tells them apart by what it used up, their conjunction
    instead: the data cannot tell which one is the cause, and the most specific rule claims
    failure only where every suspect is present. Where some suspects are a missing tool (else a
    missing item no action used up), the conjunction is of those alone: a missing tool is the
    likelier cause than a missing resource or what happened to be nearby. For an action that gives
    a tool (``maker``), the stations missing nearby that the player puts down come first: tools are
    made of materials at stations, and a tool made earlier is held there by chance. For an action
    ``kind`` the prior names no requirement for (``bias.suspect_tools`` given and without it:
    drinking needs nothing), no kind of item is likelier than another, and every suspect stays
    (in ``survival_task`` water needs a sapling, and every drink seen to work also held an iron
    sword: "not without an iron sword" kept the player from the very drink that would tell). A
    weak fluent (``bias.weak_fluent_names``) is a suspect only where no other literal is: lava,
    collected three times with a sapling and failing once without, was "fails with no sapling,
    a plant in sight and in reach", which outweighed "fails near a path and water". Where a
    suspect is missing an item that an action of the same kind on another target was seen to need
    without doubt (``kin``, see :func:`_settled_needs`), the suspects are those alone: lava, failed
    once without a sapling, a diamond and wood, and collected once with all three, needs the sapling
    that water failed twice for, lacking nothing else (it was "fails with no diamond and no wood")."""
    by_cover: dict[int, list[Literal]] = defaultdict(list)
    for lit in alone:
        by_cover[cover[lit][0]].append(lit)
    believed = bias.suspect_tools is None or kind is None or kind in bias.suspect_tools
    out = []
    for pos, group in by_cover.items():
        entailed = any(lit.family == "lacks" and consumed.get(lit.subject) == lit.k for lit in group)
        if len(group) > 1 and pos.bit_count() < bias.decisive_support and not entailed:
            lacking = [lit for lit in group if lit.family == "lacks"]
            stations = [lit for lit in group if lit.family == "absent" and lit.subject.startswith("near(") and lit.subject[5:-1] in roles.placed] if maker else []
            related = [lit for lit in lacking if lit.subject in kin]
            if related:
                group = related
            elif believed:
                group = stations or [lit for lit in lacking if lit.subject in roles.tools] or [lit for lit in lacking if lit.subject not in roles.spent] or group
            else:
                group = stations or group
            group = [lit for lit in group if not _weak(lit, bias)] or group
            group = sorted(group, key=lambda lit: lit.sort_key)[: bias.max_specific_literals]
            out.append((tuple(group), pos, True))
        else:
            out.extend(((lit,), pos, False) for lit in group)
    return out


KIN_SUPPORT = 2
"""Failures, each missing one item alone, that settle it as what the action needs (for
:func:`_settled_needs`): water failed twice without a sapling, each time with everything else a
success held."""


def _settled_needs(found_of: dict) -> dict[str, set[str]]:
    """Per action, the items its failures are put down to without doubt (one missing item, the
    only one missing at each of at least KIN_SUPPORT failures, and at no success): what an action
    of the same kind on another target is first suspected to need where its own few failures
    cannot tell."""
    out: dict[str, set[str]] = {}
    for action, (found, _consumed) in found_of.items():
        for literals, pos, suspects in found:
            if not suspects and len(literals) == 1 and literals[0].family == "lacks" and pos.bit_count() >= KIN_SUPPORT:
                out.setdefault(action, set()).add(literals[0].subject)
    return out


def _enumerated(views, idx, fail_pos, fail_mask, ok_mask, consumed, bias, items, roles, min_precision, maker=False, kind=None, kin: frozenset[str] = frozenset()) -> list[tuple[tuple[Literal, ...], int, bool]]:
    """Bodies of one and two literals from the mode bias that explain failures of one action."""
    found: list[tuple[tuple[Literal, ...], int, bool]] = []
    lits = candidate_literals(views, [idx[p] for p in fail_pos], bias, items, roles.drifting)
    cover = {}
    for lit in lits:
        bits = _bits(views, lit, idx)
        cover[lit] = (bits & fail_mask, bits & ok_mask)
    lits = [lit for lit in _merge_equal(lits, cover, consumed) if cover[lit][0].bit_count() >= bias.min_support]

    def precise(pos: int, neg: int) -> bool:
        p, n = pos.bit_count(), neg.bit_count()
        return p >= bias.min_support and p >= min_precision * (p + n)

    alone = [lit for lit in lits if precise(*cover[lit])]
    found.extend(_specific_where_ambiguous(alone, cover, consumed, bias, roles, maker, kind, kin))
    if bias.max_literals >= 2 and ok_mask:
        rest = [lit for lit in lits if lit not in set(alone) and cover[lit][1]]
        rest.sort(key=lambda lit: (-cover[lit][0].bit_count(), lit.sort_key))
        rest = rest[:150]
        for a_i, a in enumerate(rest):
            pa, na = cover[a]
            for b in rest[a_i + 1 :]:
                if a.subject == b.subject and a.family in ("lacks", "holds_at_least") and b.family in ("lacks", "holds_at_least"):
                    continue
                pos, neg = pa & cover[b][0], na & cover[b][1]
                if pos and precise(pos, neg):
                    found.append((tuple(sorted((a, b), key=lambda lit: lit.sort_key)), pos, False))
    return found


def _missing_tools(views, fail_idx, fail_mask, roles: ItemRoles, bias: ModeBias, kind: str) -> list[tuple[tuple[Literal, ...], int, bool]]:
    """An action never seen to succeed: the tools missing at every failure, as one conjunction of
    suspects (it fails until one of them is held); of those, the ones the bias names for the
    action's ``kind`` when any is missing (grass that needs an iron tool: the pickaxe, not the
    sword). Only once every tool has been held at some failure (none missing at all) is it
    condemned outright ("always fails"): until then it may be a tool the player never brought.
    Where no tool is known at all, nothing is condemned: that every tool was held is then no
    evidence (in ``survival_task`` a table costs four coal, nothing can be made before it, and
    "placing a table always fails" kept the player from every make of the run)."""
    missing = [Literal("lacks", tool, 1) for tool in sorted(roles.tools) if all(views[i].counts.get(tool, 0) < 1 for i in fail_idx)]
    suspects = (bias.suspect_tools or {}).get(kind, ())
    missing = [lit for lit in missing if lit.subject in suspects] or missing
    return [(tuple(missing[: bias.max_specific_literals]), fail_mask, True)] if missing else []


def _without_the_product(found: list[tuple[tuple[Literal, ...], int, bool]], product: str | None) -> list[tuple[tuple[Literal, ...], int, bool]]:
    """The bodies for a make of ``product`` (or a collect of it: ``ModeBias.gathering_actions``)
    that do not blame the want of the product itself: such
    a make could never give the first one, and every make of a world is reachable (Mars's
    constraints), so the literal only ever fits by chance (w912: "make(X) fails with no X held and
    no skeleton in reach", lifted, held on every make seen). A body found consistent as a whole
    goes with it; a conjunction of suspect tools (any one of which may be what is missing) only
    loses that suspect."""
    out = []
    for literals, pos, suspects in found:
        kept = tuple(lit for lit in literals if not (lit.family == "lacks" and lit.subject == product))
        if kept == literals or (suspects and kept):
            out.append((kept, pos, suspects))
    return out


def failure_candidates(
    transitions: Sequence[Transition],
    bias: ModeBias = ModeBias(),
    *,
    actions: Iterable[str] | None = None,
    min_precision: float = 1.0,
    learner: str = "symbolic",
) -> list[Candidate]:
    views = [view_of(t) for t in transitions]
    items = sorted({i for v in views for i in v.counts})
    roles = item_roles(transitions, bias, drifting_items(transitions, bias))
    by_action: dict[str, list[int]] = defaultdict(list)
    for i, t in enumerate(transitions):
        by_action[t.action].append(i)
    wanted = set(actions) if actions is not None else None
    out: list[Candidate] = []
    seen_ids: set[str] = set()

    def bodies(action: str, kin: frozenset[str] = frozenset()) -> tuple[list[tuple[tuple[Literal, ...], int, bool]], dict[str, int]]:
        idx = by_action[action]
        fail_pos = [p for p, i in enumerate(idx) if not transitions[i].success and not transitions[i].stochastic]
        if not fail_pos:
            return [], {}
        fail_mask = sum(1 << p for p in fail_pos)
        ok_mask = sum(1 << p for p, i in enumerate(idx) if transitions[i].success)
        found: list[tuple[tuple[Literal, ...], int, bool]] = []
        consumed = _consumed(views, transitions, idx)
        name = action.split("(")[0]
        maker = name in roles.makers
        enumerate_bodies = True
        if ok_mask == 0:
            found = _missing_tools(views, [idx[p] for p in fail_pos], fail_mask, roles, bias, name)
            if not found and len(fail_pos) >= bias.min_unexplained and roles.tools:
                found.append(((), fail_mask, False))
            else:
                # a make never seen to succeed: a station missing nearby is as likely as a tool
                enumerate_bodies = bool(found) and maker
        if enumerate_bodies:
            found.extend(_enumerated(views, idx, fail_pos, fail_mask, ok_mask, consumed, bias, items, roles, min_precision, maker, name, kin))
        if name in bias.making_actions + bias.gathering_actions:
            found = _without_the_product(found, _argument(action))
        return found, consumed

    chosen = [a for a in sorted(by_action) if wanted is None or a in wanted]
    found_of = {action: bodies(action) for action in chosen}
    settled = _settled_needs(found_of)
    for action in chosen:
        kin = frozenset(item for other, items in settled.items() if other != action and other.split("(")[0] == action.split("(")[0] for item in items)
        if kin and any(suspects for _literals, _pos, suspects in found_of[action][0]):
            found_of[action] = bodies(action, kin)
    for action in chosen:
        found, consumed = found_of[action]
        if not found:
            continue
        name = action.split("(")[0]
        weighed = [(literals, pos, _weight(literals, consumed, roles, suspects, bias.weak_fluent_names, name)) for literals, pos, suspects in found]
        weighed.sort(key=lambda f: (-f[1].bit_count(), f[2], [lit.sort_key for lit in f[0]]))
        argument = _argument(action) if bias.lift else None
        for literals, pos, weight in weighed[: bias.max_candidates_per_action]:
            variants = [None]
            if argument is not None and literals and any(lit.mentions(argument) for lit in literals):
                variants.append(argument)
            for lift in variants:
                rid = rule_id(action, literals, lift is not None)
                if rid in seen_ids:
                    continue
                seen_ids.add(rid)
                rule = Rule(
                    id=rid,
                    kind="fail",
                    clause=clause_for(rid, action, literals, lift),
                    gloss=_gloss(action, literals, lift),
                    provenance=Provenance(learner=learner, support=pos.bit_count()),
                )
                out.append(Candidate(rule, weight, pos.bit_count()))
    return out
