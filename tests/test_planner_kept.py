"""What a source of drink or food needs held is kept: learnt (or, for the oracle, the world's)
requirements of a vital's sources join the planner's beliefs, and an item they need and do not use
up is come by again once it is used elsewhere (in ``survival_task`` lava and water are drunk only
with a sapling in hand)."""

from __future__ import annotations

from walle_asp.agents.beliefs import RecipeBook
from walle_asp.agents.planner import Planner, View
from walle_asp.agents.runner import AgentRun, AgentSpec, _prior_rules
from walle_asp.records import RuleSet
from walle_asp.rulefile import gate_text

LEARNT = """\
% r_collect_lava_lacks_sapling_1: collect(lava) fails with fewer than 1 sapling
fails(r_collect_lava_lacks_sapling_1,T) :- occurs(T,collect(lava)), count(T,sapling,N), N < 1.
% r_collect_lava_may_gains_drink_2: collect(lava) gains 2 drink (observed after 100% of successes)
may(r_collect_lava_may_gains_drink_2,T,gained(drink,2)) :- occurs(T,collect(lava)), not failed(T).
% r_make_wood_sword_lacks_coal_1: make(wood_sword) fails with fewer than 1 coal
fails(r_make_wood_sword_lacks_coal_1,T) :- occurs(T,make(wood_sword)), count(T,coal,N), N < 1.
"""


def _planner(book: RecipeBook) -> Planner:
    return Planner(book, ["collect_diamond"])


def _book(**requires) -> RecipeBook:
    book = RecipeBook()
    book.produces["drink"]["collect(lava)"] = (2, 1.0)
    book.requires["collect(lava)"].update(requires)
    return book


def test_an_item_a_drink_source_needs_held_is_a_goal_while_none_is_held():
    planner = _planner(_book(sapling=1))
    assert planner.kept() == {"sapling": 1}
    assert "have(sapling,1)" in planner.goals(View.of(["has(sapling,0)"]), set())
    assert "have(sapling,1)" not in planner.goals(View.of(["has(sapling,1)"]), set())


def test_nothing_is_kept_for_a_source_that_uses_it_up_or_is_impossible_or_for_health():
    used = _book(sapling=1)
    used.consumes["collect(lava)"]["sapling"] = 1
    assert _planner(used).kept() == {}, "what a drink uses up is bought for it, not held back"
    impossible = _book(sapling=1)
    impossible.impossible.add("collect(lava)")
    assert _planner(impossible).kept() == {}
    assert _planner(_book(health=2, food=1)).kept() == {}, "vitals are not items to keep"


def test_learnt_requirements_of_a_drink_source_join_the_beliefs_and_others_do_not():
    kept = tuple(r for r in _prior_rules().rules if r.id != "r_cs_collect_lava")  # a success refuted it
    rules = RuleSet(rules=kept + gate_text(LEARNT, "learnt.lp").rules)
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0, rules=rules)
    book = run._book()
    assert book.requires["collect(lava)"] == {"sapling": 1}
    assert "coal" not in book.requires.get("make(wood_sword)", {}), "not a source of drink or food"
    assert _planner(book).kept() == {"sapling": 1}
    assert run.prior_book.requires.get("collect(lava)", {}) == {}, "common sense knows no such need"


def test_the_oracle_keeps_what_the_world_s_own_drink_sources_need():
    run = AgentRun(AgentSpec(kind="oracle"), "survival_task", steps=50, seed=0)
    book = run._book()
    assert book.requires["collect(lava)"].get("sapling") == 1
    assert book.requires["collect(water)"].get("sapling") == 1
    assert _planner(book).kept().get("sapling") == 1
