"""The alignment loop on a small hidden world: prior rules refuted, missing rules learnt, cover rate."""

import random

import pytest

from walle_asp.align import AlignConfig, Aligner, align, cover_rate
from walle_asp.consistency import check
from walle_asp.induce.literals import ModeBias
from walle_asp.records import RuleSet, Transition
from walle_asp.rulefile import gate_text

NO_PRIOR = RuleSet(rules=())

PRIOR = gate_text("""
% r_cs_table_wood: a table needs 2 wood (common sense; wrong in this world)
fails(r_cs_table_wood, T) :- occurs(T, place(table)), count(T, wood, N), N < 2.
% r_cs_pickaxe_table: a pickaxe needs a table nearby (right)
fails(r_cs_pickaxe_table, T) :- occurs(T, make(wood_pickaxe)), not holds(T, near(table)).
""", "prior.lp")


def world(state: dict, near: set, action: str) -> bool:
    """The hidden rules: a table costs 2 diamonds; a tree needs an iron pickaxe; a pickaxe needs a table."""
    if action == "place(table)":
        return state.get("diamond", 0) >= 2
    if action == "collect(tree)":
        return state.get("iron_pickaxe", 0) >= 1
    if action == "make(wood_pickaxe)":
        return "table" in near and state.get("wood", 0) >= 1
    return True


def episode(rng: random.Random, e: int, n: int = 60) -> list[Transition]:
    out = []
    for i in range(n):
        inv = {item: rng.randint(0, 3) for item in ("wood", "diamond", "iron_pickaxe", "stone") if rng.random() < 0.6}
        near = {m for m in ("table", "water") if rng.random() < 0.5}
        action = rng.choice(["place(table)", "collect(tree)", "make(wood_pickaxe)", "collect(grass)"])
        before = [f"has({k},{v})" for k, v in inv.items() if v] + [f"near({m})" for m in near]
        ok = world(inv, near, action)
        after = list(before)
        if ok and action == "place(table)":
            inv2 = dict(inv, diamond=inv["diamond"] - 2)
            after = [f"has({k},{v})" for k, v in inv2.items() if v] + [f"near({m})" for m in near | {"table"}]
        out.append(Transition(id=f"e{e}-t{i}", before=before, action=action, success=ok, after=after, episode=e))
    return out


@pytest.fixture(scope="module")
def learnt():
    rng = random.Random(7)
    batches = [episode(rng, e) for e in range(4)]
    return align(batches, PRIOR, AlignConfig()), episode(random.Random(99), 9, 200)


def test_prior_rule_refuted_and_the_world_rules_learnt(learnt):
    result, _ = learnt
    ids = set(result.ruleset.ids())
    assert "r_cs_table_wood" not in ids
    assert "r_cs_pickaxe_table" in ids
    assert "r_place_table_lacks_diamond_2" in ids
    assert "r_collect_tree_lacks_iron_pickaxe_1" in ids
    assert "r_make_wood_pickaxe_lacks_wood_1" in ids


def test_learnt_rules_predict_fresh_transitions(learnt):
    result, fresh = learnt
    report = check([result.ruleset], fresh)
    assert report.accuracy == 1.0 and report.ok
    prior_report = check([PRIOR], fresh)
    rate, n = cover_rate(prior_report, report, fresh)
    assert n > 20 and rate == 1.0


def test_the_curve_is_logged_per_iteration(learnt):
    result, _ = learnt
    assert [i.iteration for i in result.iterations] == [1, 2, 3, 4]
    first, last = result.iterations[0], result.iterations[-1]
    assert first.cover_rate_new == 0.0
    assert last.cover_rate_new == 1.0 and last.accuracy_buffer == 1.0
    assert last.buffer == 240 and all(i.optimal for i in result.iterations)


def test_budget_limits_new_rules():
    rng = random.Random(7)
    result = align([episode(rng, 0, 120)], PRIOR, AlignConfig(budget=1, learn_effects=False))
    learnt = [r for r in result.ruleset.rules if r.kind == "fail" and not r.id.startswith("r_cs_")]
    assert len(learnt) == 1


def test_patience_stops_when_the_cover_rate_stops_rising():
    rng = random.Random(3)
    aligner = Aligner(PRIOR, AlignConfig(patience=1))
    batches = [episode(rng, e) for e in range(6)]
    result = align(batches, PRIOR, AlignConfig(patience=1))
    assert len(result.iterations) < 6
    assert aligner.should_stop() is False


def test_a_requirement_grounded_only_in_a_refuted_cost_goes_with_it():
    from walle_asp.align import _surviving

    prior = gate_text("""
% r_cs_furnace_needs_stone: a furnace needs 4 stone
fails(r_cs_furnace_needs_stone,T) :- occurs(T,place(furnace)), count(T,stone,N), N < 4.
% r_cs_furnace_uses_stone: a furnace uses 4 stone
effect(r_cs_furnace_uses_stone,T,lost(stone,4)) :- occurs(T,place(furnace)), not failed(T).
% r_cs_table_needs_wood: a table needs 1 wood
fails(r_cs_table_needs_wood,T) :- occurs(T,place(table)), count(T,wood,N), N < 1.
""", "prior.lp")
    # a furnace placed with stone to spare, and none of it used: the cost is refuted
    placed = Transition(id="t1", before=["has(stone,5)", "has(iron,4)"], action="place(furnace)", success=True, after=["has(stone,5)", "near(furnace)"])
    kept = {r.id for r in _surviving(prior, check([prior], [placed], explain=False))}
    assert kept == {"r_cs_table_needs_wood"}
    # when the cost holds, the requirement stays
    used = placed.model_copy(update={"after": ("has(stone,1)", "has(iron,4)", "near(furnace)")})
    kept = {r.id for r in _surviving(prior, check([prior], [used], explain=False))}
    assert kept == {"r_cs_furnace_needs_stone", "r_cs_furnace_uses_stone", "r_cs_table_needs_wood"}


PLANT_ON_GRASS = """
% cs_on/2: where a plant grows, by common sense
cs_on(plant,grass).
% r_cs_plant_where: a plant can only be placed on grass
fails(r_cs_plant_where,T) :- occurs(T,place(plant)), holds(T,facing(M)), not cs_on(plant,M).
"""


def test_a_refuted_where_rule_is_narrowed_to_where_it_was_seen_to_fail():
    prior = gate_text(PLANT_ON_GRASS, "prior.lp")
    seen = [
        Transition(id="t1", before=["facing(sand)", "has(sapling,1)"], action="place(plant)", success=True, after=["facing(plant)"]),
        Transition(id="t2", before=["facing(grass)", "has(sapling,1)"], action="place(plant)", success=True, after=["facing(plant)"]),
        Transition(id="t3", before=["facing(tree)", "has(sapling,1)"], action="place(plant)", success=False, after=["facing(tree)", "has(sapling,1)"]),
    ]
    aligner = Aligner(prior, AlignConfig(learn_effects=False))
    aligner.step(seen)
    rules = {r.id: r for r in aligner.model.rules}
    assert "r_cs_plant_where" not in rules
    revised = rules["r_cs_plant_where_revised"]
    assert revised.clause.endswith("not cs_on(plant,M), holds(T,facing(tree)).")
    assert "only tree, where it was seen to fail" in revised.gloss
    assert revised.provenance.source == ("r_cs_plant_where",)
    # once "only on grass" is refuted, a ground never tried is not presumed to refuse the plant
    stone = Transition(id="t4", before=["facing(stone)", "has(sapling,1)"], action="place(plant)", success=True, after=["facing(plant)"])
    tree = Transition(id="t5", before=["facing(tree)", "has(sapling,1)"], action="place(plant)", success=False, after=["facing(tree)"])
    report = check([aligner.model], seen + [stone, tree], explain=False)
    assert report.ok and not report.mispredicted


def test_a_narrowed_where_rule_names_every_ground_it_failed_on():
    prior = gate_text(PLANT_ON_GRASS, "prior.lp")
    seen = [Transition(id="t1", before=["facing(sand)", "has(sapling,1)"], action="place(plant)", success=True, after=["facing(plant)"])]
    seen += [Transition(id=f"t{i}", before=[f"facing({m})", "has(sapling,1)"], action="place(plant)", success=False, after=[f"facing({m})"])
             for i, m in enumerate(("water", "tree"), start=2)]
    aligner = Aligner(prior, AlignConfig(learn_effects=False))
    aligner.step(seen)
    revised = {r.id: r for r in aligner.model.rules}["r_cs_plant_where_revised"]
    assert revised.clause.endswith("holds(T,facing((tree;water))).")
    assert check([aligner.model], seen, explain=False).ok


def test_a_certain_effect_seen_only_sometimes_is_kept_as_a_chance_at_the_rate_seen():
    from walle_asp.glosses import chance_of

    prior = gate_text("""
% r_cs_tree_wood: collecting a tree gives wood
effect(r_cs_tree_wood,T,gained(wood,1)) :- occurs(T,collect(tree)), not failed(T).
% r_cs_grass_sapling: collecting grass gives a sapling
effect(r_cs_grass_sapling,T,gained(sapling,1)) :- occurs(T,collect(grass)), not failed(T).
""", "prior.lp")
    seen = [
        Transition(id="t1", before=["facing(tree)"], action="collect(tree)", success=True, after=["facing(grass)", "has(wood,1)"]),
        Transition(id="t2", before=["facing(tree)"], action="collect(tree)", success=True, after=["facing(grass)", "has(diamond,1)"]),
        Transition(id="t3", before=["facing(grass)"], action="collect(grass)", success=True, after=["facing(grass)"]),
    ]
    aligner = Aligner(prior, AlignConfig(learn_effects=False))
    aligner.step(seen)
    rules = {r.id: r for r in aligner.model.rules}
    assert "r_cs_tree_wood" not in rules, "a cut that gave no wood: not certain"
    sometimes = rules["r_cs_tree_wood_sometimes"]
    assert (sometimes.kind, sometimes.clause) == ("may", "may(r_cs_tree_wood_sometimes,T,gained(wood,1)) :- occurs(T,collect(tree)), not failed(T).")
    assert chance_of(sometimes.gloss) == 0.5 and "revised: sometimes" in sometimes.gloss
    assert sometimes.provenance.source == ("r_cs_tree_wood",)
    assert not [r for r in rules if r.startswith("r_cs_grass_sapling")], "never seen: no chance kept"


def test_a_revision_whose_every_failure_another_rule_explains_is_not_kept():
    prior = gate_text("""
% cs_on/2: where a plant grows, by common sense
cs_on(plant,grass).
% r_cs_plant_sapling: a plant needs a sapling
fails(r_cs_plant_sapling,T) :- occurs(T,place(plant)), count(T,sapling,N), N < 1.
% r_cs_plant_where: a plant can only be placed on grass
fails(r_cs_plant_where,T) :- occurs(T,place(plant)), holds(T,facing(M)), not cs_on(plant,M).
""", "prior.lp")
    seen = [
        Transition(id="t1", before=["facing(sand)", "has(sapling,1)"], action="place(plant)", success=True, after=["facing(plant)"]),
        # the only failure off grass held no sapling: the sapling rule explains it
        Transition(id="t2", before=["facing(stone)"], action="place(plant)", success=False, after=["facing(stone)"]),
    ]
    aligner = Aligner(prior, AlignConfig(learn_effects=False))
    aligner.step(seen)
    ids = {r.id for r in aligner.model.rules}
    assert "r_cs_plant_sapling" in ids
    assert "r_cs_plant_where" not in ids and "r_cs_plant_where_revised" not in ids
    stone = Transition(id="t3", before=["facing(stone)", "has(sapling,1)"], action="place(plant)", success=True, after=["facing(plant)"])
    assert check([aligner.model], [stone], explain=False).ok
    # a failure of its own (a sapling held, facing a tree) and the revision is kept
    tree = Transition(id="t4", before=["facing(tree)", "has(sapling,1)"], action="place(plant)", success=False, after=["facing(tree)", "has(sapling,1)"])
    aligner = Aligner(prior, AlignConfig(learn_effects=False))
    aligner.step(seen + [tree])
    assert "r_cs_plant_where_revised" in {r.id for r in aligner.model.rules}


def test_a_certain_cost_entails_the_requirement_no_failure_showed():
    def furnace(i, iron, ok):
        after = [f"has(iron,{iron - 4})", "near(furnace)"] if ok and iron > 4 else (["near(furnace)"] if ok else [f"has(iron,{iron})"])
        return Transition(id=f"t{i}", before=[f"has(iron,{iron})", "facing(grass)"], action="place(furnace)", success=ok, after=after)

    placed = [furnace(1, 4, True), furnace(2, 6, True), furnace(3, 5, True)]
    model = align([placed], NO_PRIOR, AlignConfig()).ruleset
    rules = {r.id: r for r in model.rules}
    assert "r_place_furnace_loses_iron_4" in rules, sorted(rules)
    need = rules["r_place_furnace_lacks_iron_4"]
    assert need.kind == "fail" and "it uses 4" in need.gloss
    report = check([model], [furnace(9, 3, False), furnace(10, 7, True)], explain=False)
    assert report.accuracy == 1.0, report.mispredicted
    # a success with fewer than the cost refutes what it entailed
    cheap = Transition(id="t4", before=["has(iron,2)", "facing(grass)"], action="place(furnace)", success=True, after=["near(furnace)"])
    kept = {r.id for r in align([placed + [cheap]], NO_PRIOR, AlignConfig()).ruleset.rules}
    assert "r_place_furnace_lacks_iron_4" not in kept


def test_one_placing_of_a_station_is_enough_to_entail_its_cost():
    once = Transition(id="t1", before=["has(iron,4)", "facing(grass)"], action="place(furnace)", success=True, after=["near(furnace)"])
    rules = {r.id: r for r in align([[once]], NO_PRIOR, AlignConfig()).ruleset.rules}
    assert rules["r_place_furnace_loses_iron_4"].kind == "effect"
    assert rules["r_place_furnace_lacks_iron_4"].kind == "fail", sorted(rules)
    short = Transition(id="t9", before=["has(iron,3)", "facing(grass)"], action="place(furnace)", success=False, after=["has(iron,3)"])
    assert check([align([[once]], NO_PRIOR, AlignConfig()).ruleset], [short], explain=False).accuracy == 1.0

def test_the_aligner_refuses_a_transition_id_it_was_given_before():
    from walle_asp.errors import RecordError

    aligner = Aligner(PRIOR)
    batch = episode(random.Random(3), 0, 20)
    aligner.step(batch)
    with pytest.raises(RecordError, match=r"transition id 'e0-t0' given to the aligner twice"):
        aligner.step(episode(random.Random(4), 0, 20))
    assert len(aligner.buffer) == 20 and len(aligner.iterations) == 1, "nothing of the refused batch was kept"


def test_the_gate_judges_each_candidate_clause_once_and_keeps_its_verdict(monkeypatch):
    import walle_asp.align as align_module
    from walle_asp.induce.failures import Candidate as Proposal
    from walle_asp.records import Rule

    gated: list[str] = []
    real = align_module.gate_text

    def counting(text, name):
        gated.append(text)
        return real(text, name)

    monkeypatch.setattr(align_module, "gate_text", counting)
    good = Proposal(Rule(id="r_good", clause="fails(r_good,T) :- occurs(T,sleep), count(T,energy,N), N > 8."), 2, 1)
    bad = Proposal(Rule(id="r_bad", clause="fails(r_bad,T) :- occurs(T,sleep), N > 8."), 2, 1)  # unsafe
    verdicts: dict[str, bool] = {}
    assert align_module._gate([good, bad], verdicts) == [good]
    assert verdicts == {good.rule.clause: True, bad.rule.clause: False}
    first = len(gated)
    assert align_module._gate([bad, good], verdicts) == [good] and len(gated) == first, "judged before: not gated again"
    other = Proposal(Rule(id="r_other", clause="fails(r_other,T) :- occurs(T,sleep), holds(T,night)."), 2, 1)
    assert align_module._gate([good, other], verdicts) == [good, other]
    assert gated[first:] == [other.rule.clause + "\n"], "only the new clause is gated"


def test_the_aligner_suspects_the_tools_the_prior_names_for_each_kind_of_action():
    from walle_asp.align import named_requirements
    from walle_asp.learning import default_prior

    named = named_requirements(default_prior())
    assert named["collect"] == ("iron_pickaxe", "stone_pickaxe", "wood_pickaxe")
    assert "wood" in named["place"] and "iron_sword" not in named.get("collect", ())
    assert Aligner(default_prior()).config.bias.suspect_tools == named
    given = AlignConfig(bias=AlignConfig().bias.model_copy(update={"suspect_tools": {"collect": ("iron_sword",)}}))
    assert Aligner(default_prior(), given).config.bias.suspect_tools == {"collect": ("iron_sword",)}
    none = AlignConfig(bias=AlignConfig().bias.model_copy(update={"suspect_tools": {}}))
    assert Aligner(default_prior(), none).config.bias.suspect_tools == {}, "{} names no tools: every missing one is suspected"


def test_the_aligner_knows_the_stations_the_prior_names():
    from walle_asp.align import named_stations
    from walle_asp.learning import default_prior

    assert named_stations(default_prior()) == ("furnace", "table")
    assert Aligner(default_prior()).config.bias.known_stations == ("furnace", "table")
    none = AlignConfig(bias=AlignConfig().bias.model_copy(update={"known_stations": ()}))
    assert Aligner(default_prior(), none).config.bias.known_stations == ()


def test_a_selected_rule_that_explains_nothing_the_others_do_not_is_dropped():
    # w805: "placing X fails where an X is on the map" was chosen for failures that the table's
    # entailed need (it uses eight iron) explains as well once it joins; fresh data refuted it
    from walle_asp.align import _without_redundant

    rules = gate_text("""
% r_place_table_lacks_iron_8: placing a table fails with fewer than 8 iron
fails(r_place_table_lacks_iron_8,T) :- occurs(T,place(table)), count(T,iron,N), N < 8.
% r_place_x_reachable_x: place(X) fails with reachable(X)
fails(r_place_x_reachable_x,T) :- occurs(T,place(X)), holds(T,reachable(X)).
% r_place_stone_lacks_stone_1: placing stone fails with fewer than 1 stone
fails(r_place_stone_lacks_stone_1,T) :- occurs(T,place(stone)), count(T,stone,N), N < 1.
""", "learnt.lp").rules
    seen = [
        Transition(id="t1", before=["has(iron,2)", "reachable(table)"], action="place(table)", success=False),
        Transition(id="t2", before=["has(iron,3)", "reachable(table)"], action="place(table)", success=False),
        Transition(id="t3", before=["reachable(stone)"], action="place(stone)", success=False),
        Transition(id="t4", before=["has(iron,9)"], action="place(table)", success=True, after=["has(iron,1)"]),
    ]
    by_id = {r.id: r for r in rules}
    selected = [by_id["r_place_x_reachable_x"], by_id["r_place_stone_lacks_stone_1"]]
    sizes = {"r_place_x_reachable_x": 7, "r_place_stone_lacks_stone_1": 4}  # the inducer's weights
    kept = {r.id for r in _without_redundant(list(rules), selected, seen, sizes)}
    assert kept == {"r_place_table_lacks_iron_8", "r_place_stone_lacks_stone_1"}, "the heavier goes first: the stone rule explains t3 too"
    alone = [r for r in rules if r.id != "r_place_stone_lacks_stone_1"]
    assert {r.id for r in _without_redundant(alone, selected[:1], seen, sizes)} == {r.id for r in alone}, "t3 is its own"


IRON_PRIOR = gate_text("""
% r_cs_pickaxe_furnace: an iron pickaxe needs a furnace nearby (wrong in this world)
fails(r_cs_pickaxe_furnace,T) :- occurs(T,make(iron_pickaxe)), not holds(T,near(furnace)).
% r_cs_sword_furnace: so does an iron sword (wrong too, and never seen)
fails(r_cs_sword_furnace,T) :- occurs(T,make(iron_sword)), not holds(T,near(furnace)).
% r_cs_sword_iron: an iron sword needs iron (right)
fails(r_cs_sword_iron,T) :- occurs(T,make(iron_sword)), count(T,iron,N), N < 1.
""", "iron.lp")


def test_a_station_one_make_was_seen_to_go_without_is_dropped_for_the_makes_alike():
    made = [Transition(id=f"p{i}", before=["has(iron,1)", "near(table)"], action="make(iron_pickaxe)", success=True, after=["has(iron_pickaxe,1)"]) for i in range(2)]
    poor = Transition(id="s1", before=["near(table)"], action="make(iron_sword)", success=False, after=["near(table)"])
    kept = {r.id for r in align([made + [poor]], IRON_PRIOR, AlignConfig()).ruleset.rules}
    assert "r_cs_pickaxe_furnace" not in kept and "r_cs_sword_iron" in kept
    assert "r_cs_sword_furnace" not in kept, "the sword's one failure lacked iron too: nothing holds the furnace"
    held = Transition(id="s2", before=["has(iron,1)", "near(table)"], action="make(iron_sword)", success=False, after=["near(table)"])
    assert "r_cs_sword_furnace" in {r.id for r in align([made + [poor, held]], IRON_PRIOR, AlignConfig()).ruleset.rules}
    apart = AlignConfig(bias=ModeBias(alike_makes=()))
    assert "r_cs_sword_furnace" in {r.id for r in align([made + [poor]], IRON_PRIOR, apart).ruleset.rules}


def test_a_prior_requirement_with_no_failure_of_its_own_gives_way_to_a_learnt_one():
    # w3606: iron is collected with a wood pickaxe. Every failure of the prior's "it needs a stone
    # pickaxe" also lacked the wood pickaxe, and a fresh episode collected iron without a stone one
    from walle_asp.align import _displaced

    prior = gate_text("""
% r_cs_iron_stone_pickaxe: collecting iron needs a stone pickaxe
fails(r_cs_iron_stone_pickaxe,T) :- occurs(T,collect(iron)), count(T,stone_pickaxe,N), N < 1.
% r_cs_stone_wood_pickaxe: collecting stone needs a wood pickaxe
fails(r_cs_stone_wood_pickaxe,T) :- occurs(T,collect(stone)), count(T,wood_pickaxe,N), N < 1.
""", "prior.lp")
    learnt = gate_text("""
% r_collect_iron_lacks_wood_pickaxe_1: collecting iron fails with fewer than 1 wood_pickaxe
fails(r_collect_iron_lacks_wood_pickaxe_1,T) :- occurs(T,collect(iron)), count(T,wood_pickaxe,N), N < 1.
""", "learnt.lp")
    rules = list(prior.rules) + list(learnt.rules)
    seen = [
        Transition(id="t1", before=["facing(iron)"], action="collect(iron)", success=False),
        Transition(id="t2", before=["facing(iron)", "has(stone_pickaxe,1)"], action="collect(iron)", success=False),
        Transition(id="t3", before=["facing(iron)", "has(stone_pickaxe,1)", "has(wood_pickaxe,1)"], action="collect(iron)", success=True, after=["has(iron,1)"]),
        Transition(id="t4", before=["facing(stone)"], action="collect(stone)", success=False),
    ]
    assert _displaced(prior, rules, seen) == {"r_cs_iron_stone_pickaxe"}, "its one failure, t1, also lacked the wood pickaxe"
    assert _displaced(prior, list(prior.rules), seen) == set(), "no learnt requirement of collect(iron): nothing gives way"
    own = seen + [Transition(id="t5", before=["facing(iron)", "has(wood_pickaxe,1)"], action="collect(iron)", success=False)]
    assert _displaced(prior, rules, own) == set(), "t5 failed with the wood pickaxe and no stone one: the prior's rule holds it"


def test_the_aligner_drops_a_displaced_prior_requirement():
    prior = gate_text("""
% r_cs_iron_stone_pickaxe: collecting iron needs a stone pickaxe
fails(r_cs_iron_stone_pickaxe,T) :- occurs(T,collect(iron)), count(T,stone_pickaxe,N), N < 1.
""", "prior.lp")
    seen = [
        Transition(id="t1", before=["facing(iron)"], action="collect(iron)", success=False),
        Transition(id="t2", before=["facing(iron)", "has(stone_pickaxe,1)"], action="collect(iron)", success=False),
        Transition(id="t3", before=["facing(iron)", "has(stone_pickaxe,1)", "has(wood_pickaxe,1)"], action="collect(iron)", success=True, after=["has(iron,1)"]),
    ]
    aligner = Aligner(prior, AlignConfig(learn_effects=False))
    aligner.step(seen)
    ids = {r.id for r in aligner.model.rules}
    assert "r_cs_iron_stone_pickaxe" not in ids, f"kept beside the learnt requirement: {sorted(ids)}"
    assert any("wood_pickaxe" in r.clause and "collect(iron)" in r.clause for r in aligner.model.rules), sorted(ids)
