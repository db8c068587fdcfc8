"""Effect rules: what a successful action gains, loses, starts and ends.

For each ground action, over its successful transitions (a stochastic outcome, such as a kill of
a creature that might have fled, still has the effects of a success):

* an inventory change (``gained(I,N)``, ``lost(I,N)``) seen after every one of them is an effect
  rule; seen after only some, it gets a guard when a count of the same item separates exactly the
  transitions that show it (an inventory at its cap gains nothing: ``count(T,wood,N), N < 9``);
* a fluent the action makes true (``becomes(F)``: F holds after at least 90% of the successes
  and changed in at least three; for what is faced, of the successes that do not end facing a
  creature, which hides the cell) or false (``stops(F)``, likewise, and held before at least half
  of them, so that what navigation happens to leave behind is not taken for an effect) is a
  chance rule ``may(...)``: a creature stepping in front can always undo it; fluents of the scene graph and of the surroundings (``known``, ``reachable``,
  ``sees``, ``night`` by default) are not effects of the action;
* a quantity that also drifts on its own (it changes after a good share of every action's
  transitions: vitals that time wears down) only gets chance rules ``may(...)``, as does an
  inventory change no guard explains but seen far more often after this action than after others;
  their gloss gives the observed frequency.
"""

from __future__ import annotations

import hashlib
from collections import Counter, defaultdict
from collections.abc import Sequence

from ..records import Provenance, Rule, Transition
from .failures import Candidate, _slug, drifting_items
from .literals import Literal, ModeBias, StateView, fluent_name, view_of

MIN_OBSERVED = 2
MIN_FLUENT_SUPPORT = 3
MIN_CHANCE = 0.05
DRIFT = 0.05
CAPPED_SHARE = 0.75
NOT_EFFECTS = ("known", "reachable", "sees", "night")


def inventory_changes(before: StateView, after: StateView) -> set[str]:
    out = set()
    for item in set(before.counts) | set(after.counts):
        d = after.counts.get(item, 0) - before.counts.get(item, 0)
        if d > 0:
            out.add(f"gained({item},{d})")
        elif d < 0:
            out.add(f"lost({item},{-d})")
    return out


def _item(effect: str) -> str:
    return effect.split("(", 1)[1].rsplit(",", 1)[0]


def _amount(effect: str) -> int:
    """The N of ``gained(I,N)`` or ``lost(I,N)``."""
    return int(effect[:-1].rpartition(",")[2])


def _effect_slug(effect: str) -> str:
    kind, _, rest = effect.partition("(")
    verb = {"gained": "gains", "lost": "loses", "becomes": "makes", "stops": "ends"}[kind]
    return f"{verb}_{_slug(rest)}"


def _words(effect: str) -> str:
    kind, _, rest = effect.partition("(")
    rest = rest[:-1]
    if kind in ("gained", "lost"):
        item, _, n = rest.rpartition(",")
        return f"{'gains' if kind == 'gained' else 'uses'} {n} {item}"
    return f"{'makes' if kind == 'becomes' else 'ends'} {rest}"


def effect_candidates(transitions: Sequence[Transition], bias: ModeBias = ModeBias(), *, learner: str = "symbolic") -> list[Candidate]:
    rows_by_action: dict[str, list[tuple[StateView, StateView]]] = defaultdict(list)
    for t in transitions:
        if t.success and t.after:
            after = view_of(Transition(id=t.id, before=t.after, action=t.action, success=True))
            rows_by_action[t.action].append((view_of(t), after))
    drifting = drifting_items(transitions, bias)
    background: Counter = Counter()
    total = 0
    for rows in rows_by_action.values():
        total += len(rows)
        for before, after in rows:
            background.update(inventory_changes(before, after))
    passive_rows = [r for a, rows in rows_by_action.items() if a.split("(", 1)[0] in bias.passive_actions for r in rows]
    passive_counts = Counter(e for b, a in passive_rows for e in inventory_changes(b, a))
    passive_rate = {e: n / len(passive_rows) for e, n in passive_counts.items()} if passive_rows else {}
    out: list[Candidate] = []
    for action in sorted(rows_by_action):
        rows = rows_by_action[action]
        out.extend(_lone_gains(action, rows, drifting, background, total, passive_rate, learner))
        if len(rows) < MIN_OBSERVED:
            out.extend(_lone_costs(action, rows, drifting, bias, learner))
            continue
        chance_only = drifting | _items_changed(rows) if action.split("(", 1)[0] in bias.chance_actions else drifting
        capped, filled = _capped_gains(action, rows, chance_only, bias.inventory_cap, learner)
        out.extend(capped)
        out.extend(_inventory_effects(action, rows, chance_only, background, total, passive_rate, learner, bias.inventory_cap, filled))
        out.extend(_capped_losses(action, rows, drifting, learner))
        out.extend(_fluent_effects(action, rows, bias, learner))
    return out


def _lone_costs(action, rows, drifting, bias: ModeBias, learner) -> list[Candidate]:
    """What the one success of a place or a make used up (a furnace placed once, with its four
    iron gone): a cost, certain, as a recipe's is; one success is all a dear recipe may show in
    five episodes, and without its cost the requirement it entails is never claimed. Never a
    vital (``ModeBias.vitals``): what an arrow or a zombie takes as the action happens is no cost of
    it (in ``task``, learn seed 42, an iron sword made facing an arrow was learnt to cost two health)."""
    if len(rows) != 1 or action.split("(", 1)[0] not in bias.station_actions + bias.making_actions:
        return []
    before, after = rows[0]
    out = []
    for effect in sorted(inventory_changes(before, after)):
        if effect.startswith("lost(") and _item(effect) not in drifting and _item(effect) not in bias.vitals:
            out.append(_candidate(f"r_{_slug(action)}_{_effect_slug(effect)}", action, effect, (), 1, learner, "effect", size=0))
    return out


def _lone_gains(action, rows, drifting, background, total, passive_rate, learner) -> list[Candidate]:
    """A gain of a drifting vital seen once, at one success of ``action``, that no other action
    and no passing of time ever gave (vitals drift down, never up, by themselves): a chance rule
    at the share of successes it showed in. Lava that gave two drink at the one collect a
    sapling allowed was never collected with a sapling again, and common sense calls it
    impossible: with no rule of it, nothing leads the player back to it."""
    changes = [inventory_changes(b, a) for b, a in rows]
    counts = Counter(e for c in changes for e in c)
    ticked = _ticked_gains(counts, drifting)
    out = []
    for effect, raw in sorted(counts.items()):
        if raw != 1 or ticked.get(effect, 0) or not effect.startswith("gained(") or _item(effect) not in drifting:
            continue
        if counts.get(f"gained({_item(effect)},{_amount(effect) + 1})"):
            continue  # the larger gain, ticked down in the same step
        elsewhere = (background[effect] - raw) / max(1, total - len(rows))
        if elsewhere == 0 and passive_rate.get(effect, 0.0) == 0:
            out.append(_candidate(f"r_{_slug(action)}_may_{_effect_slug(effect)}", action, effect, (), 1, learner, "may", 1 / len(rows)))
    return out


def _items_changed(rows) -> set[str]:
    return {_item(e) for b, a in rows for e in inventory_changes(b, a)}


def _inventory_effects(action, rows, drifting, background, total, passive_rate, learner, cap=None, filled=frozenset()) -> list[Candidate]:
    """``filled``: items whose gains _capped_gains read as one gain up to the cap."""
    out = []
    changes = [inventory_changes(b, a) for b, a in rows]
    counts = Counter(e for c in changes for e in c)
    ticked = _ticked_gains(counts, drifting)
    for effect, raw in sorted(counts.items()):
        seen = raw + ticked.get(effect, 0)
        item = _item(effect)
        if seen < MIN_OBSERVED or (item in filled and effect.startswith("gained(")):
            continue
        base = f"r_{_slug(action)}_{_effect_slug(effect)}"
        if item not in drifting:
            if seen == len(rows):
                out.append(_candidate(base, action, effect, _under_cap(effect, cap), seen, learner, "effect", size=0))
                continue
            guard = _count_guard([b for b, _ in rows], [effect in c for c in changes], item)
            if guard is not None:
                out.append(_candidate(f"{base}_if_{_slug(guard.slug())}", action, effect, (guard,), seen, learner, "effect"))
                continue
        freq = seen / len(rows)
        elsewhere = (background[effect] - raw) / max(1, total - len(rows))
        if item in drifting:
            elsewhere = max(elsewhere, passive_rate.get(effect, 0.0))
        unexplained = effect.startswith("gained(") and elsewhere == 0  # no other action, nor time passing, gave it
        if freq >= MIN_CHANCE and freq >= 3 * elsewhere and (item not in drifting or seen >= 3 or unexplained):
            out.append(_candidate(f"r_{_slug(action)}_may_{_effect_slug(effect)}", action, effect, (), seen, learner, "may", freq))
    return out


def _ticked_gains(counts: Counter, drifting: set[str]) -> Counter:
    """Per gain of K >= 2 of a drifting vital that was seen, the successes that showed K - 1: the
    vital ticked down in the same step (lava that gives two drink showed one at the second of its
    two collects, and neither amount was seen twice)."""
    out: Counter = Counter()
    for effect in counts:
        if effect.startswith("gained(") and _item(effect) in drifting:
            item, k = _item(effect), _amount(effect)
            if k >= 2:
                out[effect] = counts.get(f"gained({item},{k - 1})", 0)
    return out


def _under_cap(effect: str, cap: int | None) -> tuple[Literal, ...]:
    """The guard a gain of K needs under an inventory cap: fewer than cap - K + 1 held (at the cap
    an inventory gains nothing, though no training transition may have been there)."""
    if cap is None or not effect.startswith("gained("):
        return ()
    amount = _amount(effect)
    return (Literal("lacks", _item(effect), cap - amount + 1),) if 0 < amount <= cap else ()


def _capped_gains(action, rows, drifting, cap, learner) -> tuple[list[Candidate], frozenset[str]]:
    """A gain of K of an item that fills the inventory up to its cap when fewer than K would fit
    (eating a cow gives six food, or what is left to nine): the amounts differ with what was held,
    so no single ``gained(I,N)`` fits every success. Two rules, K where it fits and the rest up to
    the cap above that, when the cap was seen to bite and that reading fits most successes (all of
    them, for certain rules; chance rules for a drifting item, which may be off by one)."""
    out: list[Candidate] = []
    filled = set()
    if cap is None or len(rows) < MIN_OBSERVED:
        return out, frozenset()
    items = sorted({i for b, a in rows for i, c in a.counts.items() if c > b.counts.get(i, 0)})
    for item in items:
        gains = [(b.counts.get(item, 0), a.counts.get(item, 0) - b.counts.get(item, 0)) for b, a in rows]
        k = max(d for _, d in gains)
        tolerance = 1 if item in drifting else 0
        full = sum(1 for n, d in gains if d == k and n + k <= cap)
        bitten = [(n, d) for n, d in gains if n + k > cap]
        if k < 2 or full < MIN_OBSERVED or not any(d == cap - n for n, d in bitten):
            continue
        fits = sum(1 for n, d in gains if abs(d - min(k, cap - n)) <= tolerance)
        if fits < CAPPED_SHARE * len(rows):
            continue
        kind = "effect" if item not in drifting and fits == len(rows) else "may"
        freq = None if kind == "effect" else fits / len(rows)
        base = f"r_{_slug(action)}_gains_{_slug(item)}_{k}_to_cap"
        words = f"{action} gives {k} {item}, or what fills it up to {cap}" + (f" (observed after {freq:.0%} of successes)" if freq is not None else "")
        clauses = (
            (f"{base}_below", f"gained({item},{k})", f"count(T,{item},N), N < {cap - k + 1}"),
            (f"{base}_above", f"gained({item},M)", f"count(T,{item},N), N > {cap - k}, N < {cap}, M = {cap}-N"),
        )
        for rid, effect, guard in clauses:
            clause = f"{kind}({rid},T,{effect}) :- occurs(T,{action}), {guard}, not failed(T)."
            rule = Rule(id=rid, kind=kind, clause=clause, gloss=words, provenance=Provenance(learner=learner, support=fits))
            out.append(Candidate(rule, 1, fits))
        filled.add(item)
    return out, frozenset(filled)


def _capped_losses(action, rows, drifting, learner) -> list[Candidate]:
    """A cost of K of an item that takes all of it when fewer are held (killing a skeleton costs
    six food, or whatever food is left): the amounts differ from one success to the next, so no
    exact ``lost(I,N)`` is seen twice. Two chance rules, K when at least K is held, all of it
    below that, when the largest loss K (at least 2) is seen at least twice, or once beside losses
    of all that was held (at least two), and that reading fits most successes (a drifting item may
    be off by one): two skeletons killed at four food and at six, each leaving none, cost "six
    food, all of it when fewer are held", and the player that learnt nothing from them fought the
    next one at eight food and starved. The share is of the successes where some was held (none
    held, none can be lost): two more kills at no food left a player that knew it blind to it."""
    out = []
    items = sorted({i for b, a in rows for i in b.counts if a.counts.get(i, 0) < b.counts[i]})
    for item in items:
        losses = [(b.counts.get(item, 0), b.counts.get(item, 0) - a.counts.get(item, 0)) for b, a in rows]
        k = max(d for _, d in losses)
        tolerance = 1 if item in drifting else 0
        if k < 2 or sum(1 for held, d in losses if d >= k - tolerance or 2 <= held == d) < MIN_OBSERVED:
            continue
        fits = sum(1 for held, d in losses if held > 0 and abs(d - min(k, held)) <= tolerance)
        freq = fits / sum(1 for held, _ in losses if held > 0)
        if freq < CAPPED_SHARE:
            continue
        base = f"r_{_slug(action)}_may_cost_{_slug(item)}_{k}"
        words = f"{action} uses {k} {item}, all of it when fewer are held (observed after {freq:.0%} of successes)"
        clauses = (
            (f"{base}_at_most", f"may({base}_at_most,T,lost({item},{k})) :- occurs(T,{action}), count(T,{item},N), N >= {k}, not failed(T)."),
            (f"{base}_all_below", f"may({base}_all_below,T,lost({item},N)) :- occurs(T,{action}), count(T,{item},N), N > 0, N < {k}, not failed(T)."),
        )
        for rid, clause in clauses:
            rule = Rule(id=rid, kind="may", clause=clause, gloss=words, provenance=Provenance(learner=learner, support=fits))
            out.append(Candidate(rule, 1, fits))
    return out


def _fluent_effects(action, rows, bias: ModeBias, learner) -> list[Candidate]:
    """Fluents the action makes true or false, as chance rules: a creature stepping in front or
    a neighbour changing can always undo them, so they are never claimed as certain."""
    out = []
    if len(rows) < MIN_FLUENT_SUPPORT:
        return out
    names = lambda f: bias.allows_fluent(fluent_name(f)) and fluent_name(f) not in NOT_EFFECTS  # noqa: E731
    n = len(rows)
    made = Counter(f for b, a in rows for f in a.fluents - b.fluents)
    ended = Counter(f for b, a in rows for f in b.fluents - a.fluents)
    hidden = {f"facing({m})" for m in bias.movers}
    for f, changed in sorted(made.items()):
        holds_after = sum(1 for _, a in rows if f in a.fluents)
        shown = n - sum(1 for _, a in rows if fluent_name(f) == "facing" and f not in a.fluents and a.fluents & hidden)
        if names(f) and changed >= MIN_FLUENT_SUPPORT and holds_after >= 0.9 * shown:
            out.append(_candidate(f"r_{_slug(action)}_may_make_{_slug(f)}", action, f"becomes({f})", (), holds_after, learner, "may", holds_after / n))
    for f, changed in sorted(ended.items()):
        gone_after = sum(1 for _, a in rows if f not in a.fluents)
        if names(f) and changed >= MIN_FLUENT_SUPPORT and 2 * changed >= n and gone_after >= 0.9 * n:
            out.append(_candidate(f"r_{_slug(action)}_may_end_{_slug(f)}", action, f"stops({f})", (), gone_after, learner, "may", gone_after / n))
    return out


def _count_guard(views: Sequence[StateView], shows: Sequence[bool], item: str) -> Literal | None:
    """The widest ``count(T,item,N), N < k`` (or ``N >= k``) true exactly where the effect shows."""
    shown = [v.counts.get(item, 0) for v, s in zip(views, shows) if s]
    hidden = [v.counts.get(item, 0) for v, s in zip(views, shows) if not s]
    if max(shown) < min(hidden):
        return Literal("lacks", item, min(hidden))
    if min(shown) > max(hidden):
        return Literal("holds_at_least", item, min(shown))
    return None


def _candidate(rid: str, action: str, effect: str, guard: tuple[Literal, ...], seen: int, learner: str, kind: str, freq: float | None = None, size: int | None = None) -> Candidate:
    if len(rid) > 72:
        rid = rid[:60].rstrip("_") + "_" + hashlib.sha1(rid.encode()).hexdigest()[:8]
    body = [f"occurs(T,{action})"] + [g.asp("N") for g in guard] + ["not failed(T)"]
    head = "effect" if kind == "effect" else "may"
    gloss = f"{action} {_words(effect)}" + (f" when it holds {guard[0].words()}" if guard else "")
    if freq is not None:
        gloss += f" (observed after {freq:.0%} of successes)"
    rule = Rule(id=rid, kind=kind, clause=f"{head}({rid},T,{effect}) :- {', '.join(body)}.", gloss=gloss, provenance=Provenance(learner=learner, support=seen))
    return Candidate(rule, len(guard) if size is None else size, seen)
