"""The symbolic inducer: failure bodies from the mode bias, effects, and what it refuses to guess."""

from walle_asp.consistency import check
from walle_asp.induce.effects import effect_candidates
from walle_asp.induce.failures import failure_candidates
from walle_asp.induce.literals import ModeBias
from walle_asp.records import Transition
from walle_asp.rulefile import gate_text


def T(i, before, action, success, after=None, stochastic=False):
    return Transition(id=f"t{i}", before=before, action=action, success=success, after=after if after is not None else before, stochastic=stochastic)


TABLE = [
    T(1, ["has(diamond,1)", "has(wood,3)", "facing(grass)"], "place(table)", False),
    T(2, ["has(wood,5)", "facing(grass)"], "place(table)", False),
    T(3, ["has(diamond,3)", "has(coal,1)", "facing(grass)"], "place(table)", True, ["has(diamond,1)", "has(coal,1)", "facing(table)"]),
    T(4, ["has(diamond,2)", "has(coal,2)", "facing(sand)"], "place(table)", True, ["has(coal,2)", "facing(table)"]),
]


def ids(cands):
    return [c.rule.id for c in cands]


def test_finds_a_rule_nobody_wrote_down_and_prefers_the_consumed_amount():
    cands = failure_candidates(TABLE)
    best = min(cands, key=lambda c: (-c.support, c.size))
    assert best.rule.id == "r_place_table_lacks_diamond_2"
    assert best.rule.clause == "fails(r_place_table_lacks_diamond_2,T) :- occurs(T,place(table)), count(T,diamond,N), N < 2."
    assert "fewer than 2 diamond" in best.rule.gloss
    gate_text("\n".join(c.rule.clause for c in cands) + "\n")


def test_every_candidate_is_consistent_with_the_successes():
    for c in failure_candidates(TABLE):
        assert c.support >= 1
        assert "lacks_coal" not in c.rule.id or c.size > min(x.size for x in failure_candidates(TABLE))


def test_no_verdict_from_too_few_failures_of_an_action_never_seen_to_work():
    few = [T(1, ["has(wood,1)"], "make(iron_pickaxe)", False), T(2, ["has(wood,2)"], "make(iron_pickaxe)", False)]
    assert failure_candidates(few) == []
    more = few + [T(3, [], "make(iron_pickaxe)", False)]
    assert failure_candidates(more) == [], "no tool is known: that every tool was held is no evidence"
    armed = [T(i, ["has(wood_pickaxe,1)"], "collect(coal)", False) for i in range(4, 7)]
    assert "r_collect_coal_always" in ids(failure_candidates(armed + [MAKE_PICKAXE], actions=["collect(coal)"]))
    assert failure_candidates(armed + [MAKE_PICKAXE], ModeBias(min_unexplained=4), actions=["collect(coal)"]) == []


def test_stochastic_failures_are_never_claimed():
    random = [T(i, ["sees(cow)"], "eat(cow)", False, stochastic=True) for i in range(5)] + [T(9, ["sees(cow)"], "eat(cow)", True)]
    assert failure_candidates(random) == []


def test_lifted_rule_for_a_unary_action():
    go = [
        T(1, ["reachable(water)"], "go_to(tree)", False),
        T(2, ["reachable(tree)"], "go_to(tree)", True),
        T(3, ["reachable(water)", "reachable(tree)"], "go_to(tree)", True),
    ]
    clauses = [c.rule.clause for c in failure_candidates(go)]
    assert "fails(r_go_to_x_no_reachable_x,T) :- occurs(T,go_to(X)), not holds(T,reachable(X))." in clauses


def test_pairs_when_no_single_literal_explains():
    data = [
        T(1, ["near(table)"], "make(sword)", False),
        T(2, ["near(furnace)"], "make(sword)", False),
        T(3, ["near(table)", "near(furnace)"], "make(sword)", True),
        T(4, [], "make(sword)", False),
    ]
    assert {"r_make_sword_no_near_table", "r_make_sword_no_near_furnace"} <= set(ids(failure_candidates(data)))


def test_effects_certain_guarded_and_chance():
    rows = [
        T(1, ["has(wood,1)"], "collect(tree)", True, ["has(wood,2)"]),
        T(2, ["has(wood,4)"], "collect(tree)", True, ["has(wood,5)"]),
        T(3, ["has(wood,9)"], "collect(tree)", True, ["has(wood,9)"]),
        T(4, ["has(wood,2)"], "collect(tree)", True, ["has(wood,3)", "has(sapling,1)"]),
        T(5, ["has(wood,3)"], "collect(tree)", True, ["has(wood,4)", "has(sapling,1)"]),
        T(6, [], "collect(tree)", True, ["has(wood,1)"]),
    ]
    rules = {c.rule.id: c.rule for c in effect_candidates(rows)}
    guarded = rules["r_collect_tree_gains_wood_1_if_lacks_wood_9"]
    assert guarded.kind == "effect" and "count(T,wood,N), N < 9" in guarded.clause
    chance = rules["r_collect_tree_may_gains_sapling_1"]
    assert chance.kind == "may" and "observed after 33% of successes" in chance.gloss
    gate_text("\n".join(r.clause for r in rules.values()) + "\n")


def test_drifting_vitals_only_get_chance_rules():
    rows = [T(i, ["has(food,5)"], "go_to(tree)", True, ["has(food,4)"]) for i in range(3)]
    rows += [T(10 + i, ["has(food,5)"], "drink(water)", True, ["has(food,5)", "has(drink,1)"]) for i in range(3)]
    rows += [T(20 + i, ["has(food,4)"], "eat(cow)", True, ["has(food,9)"]) for i in range(3)]
    kinds = {c.rule.id: c.rule.kind for c in effect_candidates(rows)}
    assert kinds["r_drink_water_gains_drink_1"] == "effect"
    assert kinds["r_eat_cow_may_gains_food_5"] == "may"
    assert "r_eat_cow_gains_food_5" not in kinds


def test_a_drifting_vital_gained_by_one_action_and_by_nothing_else_gets_a_chance_rule():
    walks = [T(i, ["has(drink,5)", "has(food,5)"], "go_to(tree)", True, ["has(drink,4)", "has(food,4)"]) for i in range(3)]
    lava = [T(10 + i, ["has(drink,3)", "has(sapling,1)"], "collect(lava)", True, ["has(drink,5)", "has(sapling,1)"]) for i in range(2)]
    rules = {c.rule.id: c.rule for c in effect_candidates(walks + lava)}
    rule = rules["r_collect_lava_may_gains_drink_2"]
    assert rule.kind == "may" and "observed after 100% of successes" in rule.gloss
    once = {c.rule.id: c.rule for c in effect_candidates(walks + lava[:1])}
    assert "observed after 100% of successes" in once["r_collect_lava_may_gains_drink_2"].gloss, "nothing else ever raised drink"
    dry = T(12, ["has(drink,3)", "has(sapling,1)"], "collect(lava)", True, ["has(drink,3)", "has(sapling,1)"])
    half = {c.rule.id: c.rule for c in effect_candidates(walks + lava[:1] + [dry])}
    assert "observed after 50% of successes" in half["r_collect_lava_may_gains_drink_2"].gloss
    cows = [T(40, ["has(drink,3)"], "attack(cow)", True, ["has(drink,5)"])]
    assert "r_collect_lava_may_gains_drink_2" not in {c.rule.id for c in effect_candidates(walks + cows + lava[:1])}, "a cow gave it too: one sighting proves nothing"
    thirst = [T(20 + i, ["has(drink,5)"], "noop", True, ["has(drink,4)"]) for i in range(3)]
    walks_up = [T(30, ["has(drink,3)"], "go_to(tree)", True, ["has(drink,5)"])]
    explained = {c.rule.id for c in effect_candidates(walks + thirst + walks_up + lava)}
    assert "r_collect_lava_may_gains_drink_2" not in explained, "a gain time passing also gives waits for a third sighting"


def test_the_one_success_of_a_place_or_make_shows_its_cost():
    walks = [T(i, ["has(food,5)"], "go_to(tree)", True, ["has(food,4)"]) for i in range(3)]
    furnace = [T(5, ["has(iron,4)", "has(food,4)", "has(wood,1)"], "place(furnace)", True, ["has(food,3)", "has(wood,1)"])]
    rules = {c.rule.id: c.rule for c in effect_candidates(walks + furnace)}
    cost = rules["r_place_furnace_loses_iron_4"]
    assert cost.kind == "effect" and cost.clause == "effect(r_place_furnace_loses_iron_4,T,lost(iron,4)) :- occurs(T,place(furnace)), not failed(T)."
    assert not [r for r in rules if "food" in r], "hunger meanwhile is no cost"
    mined = [T(6, ["has(wood,2)"], "collect(stone)", True, ["has(wood,1)", "has(stone,1)"])]
    assert not effect_candidates(walks + mined), "a collect seen once shows nothing certain"
    assert not effect_candidates(walks + furnace, ModeBias(station_actions=(), making_actions=()))


def test_the_one_success_of_a_make_shows_no_cost_of_a_vital():
    walks = [T(i, ["has(food,5)"], "go_to(tree)", True, ["has(food,4)"]) for i in range(3)]
    sword = [T(5, ["facing(arrow)", "has(health,6)", "has(iron,1)", "has(wood,1)"], "make(iron_sword)", True, ["has(health,4)", "has(iron_sword,1)"])]
    rules = {c.rule.id for c in effect_candidates(walks + sword)}
    assert "r_make_iron_sword_loses_health_2" not in rules, "the arrow in front took the health, not the make"
    assert {"r_make_iron_sword_loses_iron_1", "r_make_iron_sword_loses_wood_1"} <= rules
    assert "r_make_iron_sword_loses_health_2" in {c.rule.id for c in effect_candidates(walks + sword, ModeBias(vitals=()))}


def test_a_creature_in_front_hides_what_an_action_left_there():
    water = [T(i, ["facing(water)", "has(sapling,1)"], "collect(water)", True, ["facing(lava)", "has(sapling,1)"]) for i in range(6)]
    water.append(T(9, ["facing(water)", "has(sapling,1)"], "collect(water)", True, ["facing(skeleton)", "has(sapling,1)"]))
    rule = {c.rule.id: c.rule for c in effect_candidates(water)}["r_collect_water_may_make_facing_lava"]
    assert rule.kind == "may" and "observed after 86% of successes" in rule.gloss
    assert "r_collect_water_may_make_facing_lava" not in {c.rule.id for c in effect_candidates(water, ModeBias(movers=()))}
    grass = water[:6] + [T(9, ["facing(water)", "has(sapling,1)"], "collect(water)", True, ["facing(grass)", "has(sapling,1)"])]
    assert "r_collect_water_may_make_facing_lava" not in {c.rule.id for c in effect_candidates(grass)}, "grass in front is seen: lava was not left"


GRASS = [
    T(1, ["has(diamond,1)", "has(wood_pickaxe,1)"], "collect(grass)", True, ["has(diamond,1)", "has(wood_pickaxe,1)", "has(sapling,1)"]),
    T(2, ["has(diamond,2)", "has(wood_pickaxe,1)"], "collect(grass)", True),
    T(3, ["has(wood,1)"], "collect(grass)", False),
]


def test_one_failure_with_several_suspects_gets_the_most_specific_rule_not_a_guess():
    cands = failure_candidates(GRASS)
    singles = [c for c in cands if c.rule.id in ("r_collect_grass_lacks_diamond_1", "r_collect_grass_lacks_wood_pickaxe_1")]
    assert singles == []
    both = [c for c in cands if "lacks_diamond_1" in c.rule.id and "lacks_wood_pickaxe_1" in c.rule.id]
    assert len(both) == 1
    assert "fewer than 1 diamond and fewer than 1 wood_pickaxe" in both[0].rule.gloss


def test_suspects_seen_often_enough_stay_apart_and_the_durable_tool_is_preferred():
    spend = T(9, ["has(diamond,2)", "facing(grass)"], "place(table)", True, ["has(diamond,1)", "facing(table)"])
    more = [T(10 + i, ["has(wood,1)"], "collect(grass)", False) for i in range(3)]
    cands = {c.rule.id: c for c in failure_candidates(GRASS + more + [spend], actions=["collect(grass)"])}
    tool, resource = cands["r_collect_grass_lacks_wood_pickaxe_1"], cands["r_collect_grass_lacks_diamond_1"]
    assert tool.support == resource.support == 4
    assert tool.size < resource.size


MAKE_PICKAXE = T(20, ["has(wood,2)", "near(table)"], "make(wood_pickaxe)", True, ["has(wood,1)", "has(wood_pickaxe,1)", "near(table)"])
SPEND_STONE = T(21, ["has(stone,2)", "facing(grass)"], "place(stone)", True, ["has(stone,1)", "facing(stone)"])


def test_suspects_narrow_to_the_missing_tool():
    # one failure lacking a stone (a resource), a pickaxe (made, never used up) and a table nearby
    grass = [
        T(1, ["has(stone,1)", "has(wood_pickaxe,1)", "near(table)"], "collect(grass)", True),
        T(2, [], "collect(grass)", False),
    ]
    cands = {c.rule.id: c for c in failure_candidates(grass + [MAKE_PICKAXE, SPEND_STONE], actions=["collect(grass)"])}
    assert "r_collect_grass_lacks_wood_pickaxe_1" in cands
    assert not [rid for rid in cands if "lacks_stone" in rid or rid == "r_collect_grass_no_near_table"]
    tool = cands["r_collect_grass_lacks_wood_pickaxe_1"]
    assert tool.size == min(c.size for c in cands.values())


def test_what_the_map_happens_to_show_weighs_more_than_a_missing_tool():
    tree = [T(i, [], "collect(tree)", False) for i in range(4)] + [
        T(9, ["has(wood_pickaxe,1)", "reachable(coal)"], "collect(tree)", True),
    ]
    cands = {c.rule.id: c for c in failure_candidates(tree + [MAKE_PICKAXE], actions=["collect(tree)"])}
    tool, map_fact = cands["r_collect_tree_lacks_wood_pickaxe_1"], cands["r_collect_tree_no_reachable_coal"]
    assert tool.support == map_fact.support == 4
    assert tool.size < map_fact.size
    plain = {c.rule.id: c for c in failure_candidates(tree + [MAKE_PICKAXE], ModeBias(weak_fluent_names=()), actions=["collect(tree)"])}
    assert plain["r_collect_tree_no_reachable_coal"].size == tool.size


def test_an_action_failed_once_and_never_seen_to_work_waits_for_a_missing_tool():
    make_sword = T(22, ["has(wood,2)", "near(table)"], "make(wood_sword)", True, ["has(wood,1)", "has(wood_sword,1)", "near(table)"])
    coal = [T(1, ["has(wood_pickaxe,1)", "has(stone,3)"], "collect(coal)", False)]
    cands = failure_candidates(coal + [MAKE_PICKAXE, make_sword], actions=["collect(coal)"])
    assert [c.rule.id for c in cands] == ["r_collect_coal_lacks_wood_sword_1"]
    # with no tool missing there is nothing to suspect, and one failure condemns nothing
    armed = [coal[0].model_copy(update={"before": ("has(wood_pickaxe,1)", "has(wood_sword,1)")})]
    assert failure_candidates(armed + [MAKE_PICKAXE, make_sword], actions=["collect(coal)"]) == []


def test_a_cost_that_takes_all_when_fewer_are_held_gets_two_chance_rules():
    kills = [
        T(1, ["has(food,9)"], "attack(skeleton)", True, ["has(food,3)"]),
        T(2, ["has(food,4)"], "attack(skeleton)", True, []),
        T(3, ["has(food,8)"], "attack(skeleton)", True, ["has(food,2)"]),
    ]
    rules = {c.rule.id: c.rule for c in effect_candidates(kills) if "_may_cost_" in c.rule.id}
    assert set(rules) == {"r_attack_skeleton_may_cost_food_6_at_most", "r_attack_skeleton_may_cost_food_6_all_below"}
    assert rules["r_attack_skeleton_may_cost_food_6_at_most"].clause.endswith("lost(food,6)) :- occurs(T,attack(skeleton)), count(T,food,N), N >= 6, not failed(T).")
    assert "uses 6 food, all of it when fewer are held (observed after 100% of successes)" in rules["r_attack_skeleton_may_cost_food_6_all_below"].gloss
    gate_text("\n".join(r.clause for r in rules.values()) + "\n")
    # one loss alone is not enough, nor one beside a loss of the last one held (a vital drifts)
    assert not [c for c in effect_candidates(kills[:1]) if "_may_cost_" in c.rule.id]
    drained = [kills[0], T(4, ["has(food,1)", "has(health,9)"], "attack(skeleton)", True, ["has(health,9)"])]
    assert not [c for c in effect_candidates(drained) if "_may_cost_" in c.rule.id]


def test_losses_of_all_that_was_held_count_toward_a_capped_cost():
    kills = [
        T(1, ["has(food,4)", "has(health,9)"], "attack(skeleton)", True, ["has(health,9)"]),
        T(2, ["has(food,6)", "has(health,9)"], "attack(skeleton)", True, ["has(health,9)"]),
    ]
    rules = {c.rule.id: c.rule for c in effect_candidates(kills) if "_may_cost_" in c.rule.id}
    assert set(rules) == {"r_attack_skeleton_may_cost_food_6_at_most", "r_attack_skeleton_may_cost_food_6_all_below"}
    assert "uses 6 food, all of it when fewer are held (observed after 100% of successes)" in rules["r_attack_skeleton_may_cost_food_6_at_most"].gloss


def test_kills_with_none_of_a_capped_cost_held_do_not_dilute_it():
    """``survival``, eval seed 0: three kills of a skeleton at 4, 6 and 2 food, each leaving none,
    then two more at no food: 3 of 5 successes showed the loss, below the share, and the cost that
    had been learnt was forgotten (the next fight, at eight food, left one)."""
    kills = [
        T(1, ["has(food,4)", "has(health,9)"], "attack(skeleton)", True, ["has(health,9)"]),
        T(2, ["has(food,6)", "has(health,9)"], "attack(skeleton)", True, ["has(health,9)"]),
        T(3, ["has(food,2)", "has(health,9)"], "attack(skeleton)", True, ["has(health,9)"]),
        T(4, ["has(health,9)"], "attack(skeleton)", True, ["has(health,9)"]),
        T(5, ["has(health,9)"], "attack(skeleton)", True, ["has(health,9)"]),
    ]
    rules = {c.rule.id: c.rule for c in effect_candidates(kills) if "_may_cost_" in c.rule.id}
    assert set(rules) == {"r_attack_skeleton_may_cost_food_6_at_most", "r_attack_skeleton_may_cost_food_6_all_below"}
    assert "(observed after 100% of successes)" in rules["r_attack_skeleton_may_cost_food_6_at_most"].gloss
    kept = kills[:2] + [T(6, ["has(food,5)", "has(health,9)"], "attack(skeleton)", True, ["has(food,5)", "has(health,9)"])]
    assert not [c for c in effect_candidates(kept + kills[3:]) if "_may_cost_" in c.rule.id], "a kill at five food that lost none: 2 of 3"


def test_an_action_never_seen_to_work_is_condemned_only_once_every_tool_was_held_at_a_failure():
    bare = [T(i, ["has(stone,3)"], "collect(coal)", False) for i in range(1, 5)]
    cands = failure_candidates(bare + [MAKE_PICKAXE], actions=["collect(coal)"])
    assert [c.rule.id for c in cands] == ["r_collect_coal_lacks_wood_pickaxe_1"], "four failures, but never with the tool"
    tried = bare + [T(9, ["has(wood_pickaxe,1)"], "collect(coal)", False)]
    assert "r_collect_coal_always" in ids(failure_candidates(tried + [MAKE_PICKAXE], actions=["collect(coal)"]))


def test_what_a_night_in_shelter_changes_gets_chance_rules_only():
    nights = [T(i, ["has(drink,6)", "has(stone,2)"], "shelter", True, ["has(drink,2)", "has(stone,3)"]) for i in range(1, 5)]
    rules = {c.rule.id: c for c in effect_candidates(nights)}
    assert rules and all(c.rule.kind == "may" for c in rules.values()), sorted((c.rule.id, c.rule.kind) for c in rules.values())
    assert "r_shelter_may_gains_stone_1" in rules
    assert any(c.rule.kind == "effect" for c in effect_candidates(nights, ModeBias(chance_actions=())))


def test_what_changes_while_asleep_gets_chance_rules_only():
    sleeps = [T(i, ["has(food,6)", "has(energy,2)"], "sleep", True, ["has(food,5)", "has(energy,9)"]) for i in range(1, 5)]
    rules = {c.rule.id: c for c in effect_candidates(sleeps)}
    assert "r_sleep_may_loses_food_1" in rules, sorted(rules)
    assert all(c.rule.kind == "may" for c in rules.values()), sorted((c.rule.id, c.rule.kind) for c in rules.values())


def test_a_missing_tool_weighs_less_than_holding_too_much():
    diamonds = [
        T(1, ["has(coal,4)", "has(wood,5)"], "collect(diamond)", False),
        T(2, ["has(coal,4)", "has(wood_pickaxe,1)"], "collect(diamond)", False),
        T(3, ["has(coal,5)", "has(wood_pickaxe,1)"], "collect(diamond)", False),
        T(4, ["has(coal,2)", "has(stone_pickaxe,1)"], "collect(diamond)", True, ["has(coal,2)", "has(stone_pickaxe,1)", "has(diamond,1)"]),
    ]
    make_stone_pickaxe = T(23, ["has(wood,1)", "has(stone,1)", "near(table)"], "make(stone_pickaxe)", True, ["has(stone_pickaxe,1)", "near(table)"])
    cands = failure_candidates(diamonds + [MAKE_PICKAXE, make_stone_pickaxe], actions=["collect(diamond)"])
    best = min(cands, key=lambda c: (-c.support, c.size, c.rule.id))
    assert best.rule.id == "r_collect_diamond_lacks_stone_pickaxe_1", sorted((c.support, c.size, c.rule.id) for c in cands)
    assert "r_collect_diamond_coal_ge_4" in ids(cands)


def test_a_missing_resource_weighs_less_than_the_ground_underfoot():
    # survival_task: drinking water needs a sapling; the failures happened off the path, by chance
    plant = T(30, ["has(sapling,2)", "facing(grass)"], "place(plant)", True, ["has(sapling,1)", "facing(plant)"])
    water = [
        T(31, ["has(sapling,1)", "on(path)"], "drink(water)", True),
        T(32, ["has(sapling,2)", "on(path)"], "drink(water)", True),
        T(33, ["on(grass)"], "drink(water)", False),
        T(34, ["on(sand)"], "drink(water)", False),
        T(35, ["on(grass)", "reachable(skeleton)"], "drink(water)", False),
    ]
    cands = {c.rule.id: c for c in failure_candidates(water + [plant], actions=["drink(water)"])}
    need, ground = cands["r_drink_water_lacks_sapling_1"], cands["r_drink_water_no_on_path"]
    assert need.support == ground.support == 3
    assert need.size < ground.size


def test_a_station_missing_nearby_weighs_less_than_a_thing_not_faced():
    sword = "make(wood_sword)"
    seen = [
        T(1, ["has(wood,1)", "near(table)", "facing(table)"], sword, False),
        T(2, ["has(wood,1)", "near(table)", "facing(grass)"], sword, False),
        T(5, ["has(wood,1)", "near(table)", "facing(sand)"], sword, False),
        T(3, ["has(wood,1)", "near(table)", "near(furnace)", "facing(furnace)"], sword, True, ["near(table)", "near(furnace)", "facing(furnace)", "has(wood_sword,1)"]),
        T(4, ["has(wood,2)", "near(table)", "near(furnace)", "facing(furnace)"], sword, True, ["has(wood,1)", "near(table)", "near(furnace)", "facing(furnace)", "has(wood_sword,1)"]),
    ]
    sizes = {c.rule.id: c.size for c in failure_candidates(seen, actions=[sword])}
    near, faced = "r_make_wood_sword_no_near_furnace", "r_make_wood_sword_no_facing_furnace"
    assert near in sizes and faced in sizes, sorted(sizes)
    assert sizes[near] < sizes[faced]


def _sizes(seen, action):
    return {c.rule.id: c.size for c in failure_candidates(seen, actions=[action])}


def _assert_lighter(seen, action, lighter, heavier):
    """Both rules are candidates, and ``lighter`` weighs less: selection keeps it."""
    sizes = _sizes(seen, action)
    assert lighter in sizes and heavier in sizes, sorted(sizes)
    assert sizes[lighter] < sizes[heavier]


def test_something_nearby_weighs_more_as_a_cause_than_a_station_missing():
    # w310: the one failure at a table without a furnace had grass near, the successes none
    sword = "make(wood_sword)"
    made = ["near(table)", "near(furnace)", "has(wood_sword,1)"]
    seen = [
        T(1, ["has(wood,1)", "near(table)", "near(grass)", "facing(grass)"], sword, False),
        T(4, ["has(wood,1)", "near(table)", "near(grass)", "facing(sand)"], sword, False),
        T(5, ["has(wood,1)", "near(table)", "near(grass)", "facing(table)"], sword, False),
        T(2, ["has(wood,1)", "near(table)", "near(furnace)", "facing(table)"], sword, True, made + ["facing(table)"]),
        T(3, ["has(wood,2)", "near(table)", "near(furnace)", "facing(table)"], sword, True, made + ["has(wood,1)", "facing(table)"]),
    ]
    _assert_lighter(seen, sword, "r_make_wood_sword_no_near_furnace", "r_make_wood_sword_near_grass")


def test_a_station_the_player_puts_down_weighs_less_than_a_material_that_lies_near():
    sword = "make(wood_sword)"
    made = ["near(table)", "near(furnace)", "near(diamond)", "has(wood_sword,1)"]
    seen = [
        T(1, ["has(wood,1)", "near(table)", "facing(grass)"], sword, False),
        T(5, ["has(wood,1)", "near(table)", "facing(sand)"], sword, False),
        T(6, ["has(wood,1)", "near(table)", "facing(table)"], sword, False),
        T(2, ["has(wood,1)", "near(table)", "near(furnace)", "near(diamond)"], sword, True, made),
        T(3, ["has(wood,2)", "near(table)", "near(furnace)", "near(diamond)"], sword, True, made + ["has(wood,1)"]),
        T(4, ["has(stone,1)", "facing(grass)"], "place(furnace)", True, ["facing(furnace)", "near(furnace)"]),
    ]
    station, natural = "r_make_wood_sword_no_near_furnace", "r_make_wood_sword_no_near_diamond"
    _assert_lighter(seen, sword, station, natural)
    without_place = _sizes(seen[:5], sword)
    assert without_place[station] == without_place[natural]  # nothing put down yet: no telling


def test_what_is_faced_weighs_more_for_an_action_that_never_changed_it():
    # terrain_task: a stone pickaxe tried at a table without a furnace, facing diamond by chance
    pickaxe = "make(stone_pickaxe)"
    made = ["has(stone_pickaxe,1)", "near(table)", "near(furnace)", "facing(grass)"]
    seen = [
        T(1, ["has(wood,1)", "has(stone,1)", "near(table)", "facing(diamond)", "on(grass)"], pickaxe, False),
        T(7, ["has(wood,1)", "has(stone,1)", "near(table)", "facing(diamond)", "on(sand)"], pickaxe, False),
        T(8, ["has(wood,1)", "has(stone,1)", "near(table)", "facing(diamond)", "on(path)"], pickaxe, False),
        T(2, ["has(wood,1)", "has(stone,1)", "near(table)", "near(furnace)", "facing(grass)"], pickaxe, True, made),
        T(3, ["has(wood,2)", "has(stone,2)", "near(table)", "near(furnace)", "facing(grass)"], pickaxe, True, made + ["has(wood,1)", "has(stone,1)"]),
        T(4, ["facing(tree)"], "collect(tree)", True, ["facing(grass)", "has(wood,1)"]),
    ]
    _assert_lighter(seen, pickaxe, "r_make_stone_pickaxe_no_near_furnace", "r_make_stone_pickaxe_facing_diamond")


def test_a_make_said_to_need_another_tool_weighs_more_than_a_station_missing():
    # terrain_task: every stone pickaxe was made after a stone sword, so a sword was always held
    pickaxe = "make(stone_pickaxe)"
    sword = T(9, ["has(wood,2)", "has(stone,2)", "near(table)", "near(furnace)"], "make(stone_sword)", True,
              ["has(wood,1)", "has(stone,1)", "has(stone_sword,1)", "near(table)", "near(furnace)"])
    made = ["has(stone_sword,1)", "has(stone_pickaxe,1)", "near(table)", "near(furnace)"]
    seen = [
        T(1, ["has(wood,1)", "has(stone,1)", "near(table)", "facing(grass)"], pickaxe, False),
        T(4, ["has(wood,1)", "has(stone,1)", "near(table)", "facing(sand)"], pickaxe, False),
        T(5, ["has(wood,1)", "has(stone,1)", "near(table)", "facing(table)"], pickaxe, False),
        T(2, ["has(wood,1)", "has(stone,1)", "has(stone_sword,1)", "near(table)", "near(furnace)"], pickaxe, True, made),
        T(3, ["has(wood,2)", "has(stone,2)", "has(stone_sword,1)", "near(table)", "near(furnace)"], pickaxe, True, made + ["has(wood,1)", "has(stone,1)"]),
        sword,
    ]
    _assert_lighter(seen, pickaxe, "r_make_stone_pickaxe_no_near_furnace", "r_make_stone_pickaxe_lacks_stone_sword_1")


def test_a_gain_is_claimed_only_where_it_fits_under_the_inventory_cap():
    # w411: drinking lava gives two drink; training never drank at the cap, the fresh episodes did
    sips = [T(i, [f"has(drink,{n})", "facing(lava)"], "drink(lava)", True, [f"has(drink,{n + 2})", "facing(lava)"]) for i, n in enumerate((1, 3, 5))]
    rules = {c.rule.id: c for c in effect_candidates(sips)}
    gain = rules["r_drink_lava_gains_drink_2"]
    assert gain.rule.clause == "effect(r_drink_lava_gains_drink_2,T,gained(drink,2)) :- occurs(T,drink(lava)), count(T,drink,N), N < 8, not failed(T)."
    assert gain.size == 0, "the cap's guard is no literal of the rule's: it costs nothing in selection"
    assert "r_drink_lava_gains_drink_2" in {c.rule.id for c in effect_candidates(sips, ModeBias(inventory_cap=None))}
    assert "N < 8" not in next(c for c in effect_candidates(sips, ModeBias(inventory_cap=None)) if c.rule.id == gain.rule.id).rule.clause


def test_a_gain_that_fills_the_inventory_up_to_the_cap_is_read_as_one_gain():
    # w410: a cow gives six food, or what fills the inventory up to nine
    meals = [T(i, [f"has(food,{n})", "facing(cow)"], "eat(cow)", True, [f"has(food,{min(9, n + 6)})", "facing(grass)"]) for i, n in enumerate((1, 2, 3, 5, 7))]
    rules = {c.rule.id: c.rule for c in effect_candidates(meals)}
    assert set(rules) >= {"r_eat_cow_gains_food_6_to_cap_below", "r_eat_cow_gains_food_6_to_cap_above"}, sorted(rules)
    assert not [r for r in rules if r.startswith("r_eat_cow_gains_food_") and "to_cap" not in r], sorted(rules)
    assert rules["r_eat_cow_gains_food_6_to_cap_above"].clause == (
        "effect(r_eat_cow_gains_food_6_to_cap_above,T,gained(food,M)) :- occurs(T,eat(cow)), count(T,food,N), N > 3, N < 9, M = 9-N, not failed(T)."
    )
    assert rules["r_eat_cow_gains_food_6_to_cap_below"].kind == "effect"
    gate_text("\n".join(r.clause for r in rules.values()) + "\n")
    checked = check([gate_text("\n".join(r.clause for r in rules.values()) + "\n")], meals + [T(9, ["has(food,8)"], "eat(cow)", True, ["has(food,9)"])])
    assert checked.ok, [r for r in checked.rules if r.contradicts]


def test_an_item_that_changes_after_a_certain_failure_drifts():
    from walle_asp.induce.failures import drifting_items

    hungry = [T(1, ["has(food,5)", "has(wood,1)"], "collect(stone)", False, ["has(food,4)", "has(wood,1)"])]
    assert drifting_items(hungry, ModeBias()) == {"food"}
    spent = [T(2, ["has(wood,2)", "facing(grass)"], "place(table)", True, ["has(wood,1)", "facing(table)"])]
    assert drifting_items(spent, ModeBias()) == set()


def test_for_a_make_the_suspect_is_a_station_put_down_before_a_tool_held_by_chance():
    # w406: the only wood pickaxe was made at a table and a furnace, holding a wood sword made before
    pickaxe = "make(wood_pickaxe)"
    seen = [
        T(1, ["has(wood,3)", "near(table)"], pickaxe, False),
        T(2, ["has(wood,3)"], pickaxe, False),
        T(3, ["has(wood,1)", "has(wood_sword,1)", "near(table)", "near(furnace)"], pickaxe, True, ["has(wood_sword,1)", "has(wood_pickaxe,1)", "near(table)", "near(furnace)"]),
        T(4, ["has(wood,2)", "near(table)"], "make(wood_sword)", True, ["has(wood,1)", "has(wood_sword,1)", "near(table)"]),
        T(5, ["has(stone,1)", "facing(grass)"], "place(furnace)", True, ["facing(furnace)", "near(furnace)"]),
    ]
    cands = {c.rule.id for c in failure_candidates(seen, actions=[pickaxe])}
    assert "r_make_wood_pickaxe_no_near_furnace" in cands, sorted(cands)
    assert "r_make_wood_pickaxe_lacks_wood_sword_1" not in cands


def test_what_a_make_was_asked_for_is_a_tool_a_collect_may_need_before_it_is_ever_made():
    # w412: coal needs an iron pickaxe, which training tried to make and never did
    coal = [T(i, ["has(wood_pickaxe,1)", "has(stone_pickaxe,1)"], "collect(coal)", False) for i in range(1, 4)]
    coal.append(T(4, ["has(wood_pickaxe,1)"], "collect(coal)", False))
    stone = T(5, ["has(wood,1)", "has(stone,1)", "near(table)"], "make(stone_pickaxe)", True, ["has(stone_pickaxe,1)", "near(table)"])
    never = T(6, ["has(wood,1)", "near(table)"], "make(iron_pickaxe)", False)
    cands = ids(failure_candidates(coal + [MAKE_PICKAXE, stone, never], actions=["collect(coal)"]))
    assert cands == ["r_collect_coal_lacks_iron_pickaxe_1"], cands
    assert "r_collect_coal_always" in ids(failure_candidates(coal + [MAKE_PICKAXE, stone], actions=["collect(coal)"]))


def test_a_make_never_seen_to_work_may_lack_a_station_and_not_a_tool():
    # w606: a wood sword needs a furnace besides the table and never worked in training; the tools
    # missing at its failures are no better a guess than the furnace missing
    sword = "make(wood_sword)"
    seen = [
        T(1, ["has(stone,4)", "facing(grass)"], "place(furnace)", True, ["facing(furnace)"]),
        T(2, ["has(wood,1)", "near(table)"], "make(wood_pickaxe)", True, ["near(table)", "has(wood_pickaxe,1)"]),
        T(3, ["has(wood,1)", "has(coal,8)", "has(stone_sword,1)", "near(furnace)"], sword, False),
        T(4, ["has(wood,3)", "has(stone_sword,1)", "near(table)"], sword, False),
        T(5, ["has(wood,3)", "has(stone,4)"], sword, False),
        T(6, ["has(wood,3)", "has(stone,4)", "near(tree)"], sword, False),
        T(7, ["has(wood,1)", "has(coal,4)", "has(stone,1)"], sword, False),
        T(8, ["has(wood,1)", "has(coal,5)", "has(stone,1)"], sword, False),
    ]
    _assert_lighter(seen, sword, "r_make_wood_sword_no_near_furnace", "r_make_wood_sword_lacks_wood_pickaxe_1")


def test_the_time_of_day_weighs_more_as_a_cause_than_a_station_missing():
    # w606: the one failure left to explain fell in the day, as did nearly every state
    sword = "make(wood_sword)"
    day = ["has(wood,3)", "near(table)"]
    seen = [
        T(1, ["has(stone,4)", "facing(grass)"], "place(furnace)", True, ["facing(furnace)"]),
        T(2, day, sword, False),
        T(3, day + ["near(tree)"], sword, False),
        T(4, day + ["near(sand)"], sword, False),
        T(5, day + ["night"], sword, False),
        T(6, day + ["near(furnace)", "night"], sword, True, ["has(wood,2)", "near(table)", "near(furnace)", "night", "has(wood_sword,1)"]),
    ]
    _assert_lighter(seen, sword, "r_make_wood_sword_no_near_furnace", "r_make_wood_sword_no_night")


def test_of_the_tools_an_action_never_seen_to_work_lacked_the_kind_the_prior_names_is_suspected():
    # w810: grass needs an iron pickaxe; training never held either iron tool, so "it fails until an
    # iron pickaxe or an iron sword is held" fits the data, and a fresh episode with the sword alone
    # fails; mining needs pickaxes, as the prior's requirement rules say
    grass = [T(i, ["has(wood_pickaxe,1)", "has(stone_pickaxe,1)", "has(wood_sword,1)"], "collect(grass)", False) for i in range(1, 4)]
    stone = T(5, ["has(wood,1)", "has(stone,1)", "near(table)"], "make(stone_pickaxe)", True, ["has(stone_pickaxe,1)", "near(table)"])
    tried = [T(6, ["has(wood,1)", "near(table)"], "make(iron_pickaxe)", False), T(7, ["has(wood,1)", "near(table)"], "make(iron_sword)", False)]
    seen = grass + [MAKE_PICKAXE, stone] + tried
    assert ids(failure_candidates(seen, actions=["collect(grass)"])) == ["r_collect_grass_lacks_iron_pickaxe_1_lacks_iron_sword_1"]
    named = ModeBias(suspect_tools={"collect": ("wood_pickaxe", "stone_pickaxe", "iron_pickaxe")})
    assert ids(failure_candidates(seen, named, actions=["collect(grass)"])) == ["r_collect_grass_lacks_iron_pickaxe_1"]
    # no named tool missing at every failure: every missing tool is still a suspect
    armed = [t.model_copy(update={"before": t.before + ("has(iron_pickaxe,1)",)}) for t in grass]
    assert ids(failure_candidates(armed + [MAKE_PICKAXE, stone] + tried, named, actions=["collect(grass)"])) == ["r_collect_grass_lacks_iron_sword_1"]


def test_a_mode_bias_file_names_the_suspect_tools_per_kind_and_a_bad_entry_names_its_key(tmp_path):
    import pytest

    from walle_asp.errors import BadInputError

    good = tmp_path / "modes.yaml"
    good.write_text("suspect_tools:\n  collect: [iron_pickaxe, stone_pickaxe]\n")
    assert ModeBias.from_file(good).suspect_tools == {"collect": ("iron_pickaxe", "stone_pickaxe")}
    bad = tmp_path / "bad.yaml"
    bad.write_text("suspect_tools:\n  collect: 3\n")
    with pytest.raises(BadInputError, match=r"bad.yaml: key 'suspect_tools.collect'"):
        ModeBias.from_file(bad)


def test_asking_for_more_than_every_success_used_weighs_more_than_a_station_missing():
    # terrain_task: a stone sword needs a furnace besides the table and uses one stone; its one
    # success held five, so "fails with fewer than five stone" explained the failures as well as
    # "no furnace near", and a fresh sword made with one stone contradicted it
    sword = "make(stone_sword)"
    seen = [
        T(1, ["has(stone,4)", "facing(grass)"], "place(furnace)", True, ["facing(furnace)"]),
        T(2, ["has(wood,5)", "has(stone,1)", "near(table)"], sword, False),
        T(3, ["has(wood,2)", "has(stone,2)", "near(table)"], sword, False),
        T(4, ["has(wood,2)", "has(stone,4)", "near(table)", "near(water)"], sword, False),
        T(5, ["has(wood,1)", "has(stone,5)", "near(table)", "near(furnace)"], sword, True, ["has(stone,4)", "has(stone_sword,1)", "near(table)", "near(furnace)"]),
    ]
    _assert_lighter(seen, sword, "r_make_stone_sword_no_near_furnace", "r_make_stone_sword_lacks_stone_5")


def test_more_than_one_of_an_item_the_action_does_not_use_up_weighs_more_than_a_missing_sapling():
    # w809: water is drunk only with a sapling in hand; every failure also held fewer than two
    # diamonds and every success three or more, so "fails with fewer than two diamonds" (first by
    # id) explained the failures as well, and fresh drinks with a sapling and no diamond refuted it
    plant = T(40, ["has(sapling,2)", "facing(grass)"], "place(plant)", True, ["has(sapling,1)", "facing(plant)"])
    table = T(41, ["has(diamond,3)", "facing(grass)"], "place(table)", True, ["has(diamond,1)", "facing(table)"])
    water = [
        T(42, ["has(diamond,1)"], "drink(water)", False),
        T(43, [], "drink(water)", False),
        T(44, ["has(diamond,1)"], "drink(water)", False),
        T(45, ["has(sapling,1)", "has(diamond,3)"], "drink(water)", True),
        T(46, ["has(sapling,1)", "has(diamond,4)"], "drink(water)", True),
    ]
    _assert_lighter(water + [plant, table], "drink(water)", "r_drink_water_lacks_sapling_1", "r_drink_water_lacks_diamond_2")


def test_a_station_missing_nearby_weighs_more_for_an_action_that_makes_nothing():
    # survival_task: water is drunk only with a sapling in hand, and the sapling comes from sand:
    # every drink stood by sand, so "fails away from sand" explained the failures as well as "fails
    # with no sapling", and won; stations serve makes, and a drink makes nothing
    made = T(50, ["has(wood,1)", "near(table)"], "make(wood_pickaxe)", True, ["has(wood_pickaxe,1)", "near(table)"])
    table = T(51, ["has(wood,2)", "facing(grass)"], "place(table)", True, ["has(wood,0)", "facing(table)"])
    plant = T(52, ["has(sapling,2)", "facing(grass)"], "place(plant)", True, ["has(sapling,1)", "facing(plant)"])
    water = [
        T(53, ["has(wood_pickaxe,1)"], "drink(water)", False),
        T(54, [], "drink(water)", False),
        T(57, ["has(wood,1)"], "drink(water)", False),
        T(58, ["has(wood_pickaxe,1)", "near(table)"], "drink(water)", False),
        T(55, ["has(sapling,1)", "near(sand)"], "drink(water)", True),
        T(56, ["has(sapling,1)", "near(sand)", "has(wood_pickaxe,1)"], "drink(water)", True),
    ]
    _assert_lighter(water + [made, table, plant], "drink(water)", "r_drink_water_lacks_sapling_1", "r_drink_water_no_near_sand")


def test_for_an_action_the_prior_names_no_requirement_for_every_suspect_stays():
    # survival_task: water needs a sapling; every drink seen to work also held an iron sword
    make_sword = T(30, ["has(wood,1)", "has(iron,1)", "near(table)"], "make(iron_sword)", True, ["has(iron_sword,1)", "near(table)"])
    plant = T(31, ["has(sapling,1)", "facing(grass)"], "place(plant)", True, ["facing(plant)"])
    drinks = [
        T(1, ["has(sapling,1)", "has(iron_sword,1)", "facing(water)"], "drink(water)", True, ["has(sapling,1)", "has(iron_sword,1)", "has(drink,1)", "facing(water)"]),
        T(2, ["facing(water)"], "drink(water)", False),
    ]
    data = drinks + [make_sword, plant]
    both = "r_drink_water_lacks_iron_sword_1_lacks_sapling_1"
    named = ModeBias(suspect_tools={"collect": ("wood_pickaxe",)})
    cands = ids(failure_candidates(data, named, actions=["drink(water)"]))
    assert both in cands and "r_drink_water_lacks_iron_sword_1" not in cands, cands
    believed = ModeBias(suspect_tools={"collect": ("wood_pickaxe",), "drink": ()})
    assert ids(failure_candidates(data, believed, actions=["drink(water)"])) == ["r_drink_water_lacks_iron_sword_1"], "a kind the prior has beliefs about: the tool first"
    assert ids(failure_candidates(data, ModeBias(), actions=["drink(water)"])) == ["r_drink_water_lacks_iron_sword_1"], "no prior given: as before"


def test_a_make_is_never_said_to_need_what_it_makes():
    swords = [T(i, ["has(wood,1)", "has(stone,1)", "near(table)"], "make(stone_sword)", False) for i in range(1, 4)]
    other = [T(9, ["has(wood,2)", "near(table)", "near(furnace)"], "make(wood_pickaxe)", True, ["has(wood,1)", "has(wood_pickaxe,1)", "near(table)", "near(furnace)"])]
    cands = failure_candidates(swords + other)
    assert cands, "the failures are still explained"
    assert not [c.rule.id for c in cands if "lacks_stone_sword" in c.rule.id or "lacks_x" in c.rule.id]
    # of the tools missing at every failure, the sword itself is no suspect; the others still are
    assert "r_make_stone_sword_lacks_wood_pickaxe_1" in ids(cands)
    assert "r_make_stone_sword_no_near_furnace" in ids(cands)
    # the mode bias declares which actions give their argument
    assert "r_make_x_lacks_x_1_lacks_wood_pickaxe_1" in ids(failure_candidates(swords + other, ModeBias(making_actions=())))


def test_a_collect_is_never_said_to_need_the_material_it_takes():
    # w912 (learn seed 1): coal failed, for want of a pickaxe, while little coal was held; every
    # collect of diamonds came with diamonds had elsewhere: "collect(X) fails with fewer than 3 X" fitted
    coal = [T(i, ["has(coal,1)", "facing(coal)"], "collect(coal)", False) for i in range(1, 4)]
    diamonds = [T(5, ["has(diamond,4)", "facing(diamond)"], "collect(diamond)", True, ["has(diamond,4)", "has(wood,1)", "facing(path)"])]
    iron = [T(6, ["has(coal,4)", "has(wood_pickaxe,1)", "facing(iron)"], "collect(iron)", True, ["has(coal,4)", "has(wood_pickaxe,1)", "has(iron,1)", "facing(path)"])]
    mined = [T(7, ["has(coal,4)", "has(wood_pickaxe,1)", "facing(coal)"], "collect(coal)", True, ["has(coal,5)", "has(wood_pickaxe,1)", "facing(path)"])]
    data = coal + diamonds + iron + mined
    unguarded = ids(failure_candidates(data, ModeBias(gathering_actions=())))
    assert [i for i in unguarded if "lacks_coal" in i or "lacks_x" in i], unguarded
    cands = ids(failure_candidates(data))
    assert "r_collect_coal_lacks_wood_pickaxe_1" in cands, "the failures are still explained"
    assert not [i for i in cands if "lacks_coal" in i or "lacks_x" in i], cands


def test_a_make_failing_where_a_known_station_was_never_put_down_blames_the_station():
    rows = [T(1, ["has(wood,3)", "facing(grass)"], "place(table)", True, ["has(wood,1)", "near(table)", "facing(table)"])]
    rows.append(T(2, ["has(wood,2)", "has(stone,1)", "near(table)"], "make(stone_pickaxe)", True, ["has(wood,1)", "has(stone_pickaxe,1)", "near(table)"]))
    rows += [T(10 + i, ["has(wood,2)", f"has(iron,{i + 1})", "near(table)"], "make(wood_pickaxe)", False, ["has(wood,2)", f"has(iron,{i + 1})", "near(table)"]) for i in range(3)]
    known = sorted(failure_candidates(rows, ModeBias(known_stations=("furnace", "table")), actions=["make(wood_pickaxe)"]), key=lambda c: c.size)
    assert known[0].rule.id == "r_make_wood_pickaxe_no_near_furnace", [c.rule.id for c in known[:3]]
    assert known[0].rule.clause == "fails(r_make_wood_pickaxe_no_near_furnace,T) :- occurs(T,make(wood_pickaxe)), not holds(T,near(furnace))."
    unknown = {c.rule.id for c in failure_candidates(rows, ModeBias(known_stations=()), actions=["make(wood_pickaxe)"])}
    assert "r_make_wood_pickaxe_no_near_furnace" not in unknown, "a furnace never seen is no literal"


def test_a_drifting_gain_that_ticked_down_in_the_same_step_counts_as_a_sighting():
    # survival_task: lava gave two drink, then one (thirst struck in the same step): no amount twice
    walks = [T(i, ["has(drink,5)"], "go_to(tree)", True, ["has(drink,4)"]) for i in range(3)]
    lava = [
        T(10, ["has(drink,0)", "has(sapling,1)"], "collect(lava)", True, ["has(drink,2)", "has(sapling,1)"]),
        T(11, ["has(drink,2)", "has(sapling,1)"], "collect(lava)", True, ["has(drink,3)", "has(sapling,1)"]),
    ]
    rules = {c.rule.id: c.rule for c in effect_candidates(walks + lava)}
    assert rules["r_collect_lava_may_gains_drink_2"].kind == "may"
    assert "r_collect_lava_may_gains_drink_1" not in rules, "the lesser amount is the tick, not a second rule"
    ones = [lava[1], lava[1].model_copy(update={"id": "t12"})]
    assert "r_collect_lava_may_gains_drink_2" not in {c.rule.id for c in effect_candidates(walks + ones)}, "no gain of two was seen"


LAVA_BY_A_PATH = [
    T(1, ["has(sapling,6)", "has(diamond,3)", "near(grass)"], "collect(lava)", True, ["has(sapling,6)", "has(diamond,3)", "near(grass)"]),
    T(2, ["has(sapling,6)", "has(diamond,3)", "near(coal)"], "collect(lava)", True, ["has(sapling,6)", "has(diamond,3)", "near(coal)"]),
    T(3, ["has(stone,2)", "near(path)"], "collect(lava)", False),
    T(4, ["has(stone,3)", "has(diamond,1)", "near(path)"], "collect(lava)", False),
    T(5, ["has(stone,3)", "near(path)", "near(water)"], "collect(lava)", False),
    T(6, ["has(sapling,2)", "facing(grass)"], "place(plant)", True, ["has(sapling,1)", "facing(plant)"]),
]


def test_a_missing_sapling_weighs_less_than_something_nearby():
    # survival_task, learn seed 1: "lava fails near a path" was learnt where a sapling was missing
    _assert_lighter(LAVA_BY_A_PATH, "collect(lava)", "r_collect_lava_lacks_sapling_1", "r_collect_lava_near_path")


def test_a_missing_sapling_weighs_less_than_holding_too_much():
    _assert_lighter(LAVA_BY_A_PATH, "collect(lava)", "r_collect_lava_lacks_sapling_1", "r_collect_lava_stone_ge_2")


def test_what_the_map_happens_to_show_is_no_suspect_beside_a_missing_item():
    # one failure without a sapling, a plant in sight and in reach; the successes held a sapling
    lava = [
        T(1, ["has(sapling,1)"], "collect(lava)", True),
        T(2, ["has(sapling,1)"], "collect(lava)", True),
        T(3, ["sees(plant)", "reachable(plant)"], "collect(lava)", False),
        T(6, ["has(sapling,2)", "facing(grass)"], "place(plant)", True, ["has(sapling,1)", "facing(plant)"]),
    ]
    cands = failure_candidates(lava, actions=["collect(lava)"])
    best = min(cands, key=lambda c: (-c.support, c.size, c.rule.id))
    assert best.rule.id == "r_collect_lava_lacks_sapling_1", sorted((c.support, c.size, c.rule.id) for c in cands)
    assert not [c.rule.id for c in cands if "lacks_sapling" in c.rule.id and "plant" in c.rule.id]


KIN = [
    T(1, ["has(wood,2)", "facing(water)"], "collect(water)", False),
    T(2, ["has(coal,1)", "has(diamond,1)", "facing(water)"], "collect(water)", False),
    T(3, ["has(sapling,1)", "facing(water)"], "collect(water)", True),
    T(4, ["has(coal,1)", "facing(lava)"], "collect(lava)", False),
    T(5, ["has(coal,1)", "has(diamond,1)", "has(sapling,1)", "has(wood,2)", "facing(lava)"], "collect(lava)", True),
]


def _best(cands, action):
    mine = [c for c in cands if f"_{action}_" in c.rule.id]
    return min(mine, key=lambda c: (-c.support, c.size, c.rule.id)).rule


def test_a_few_failures_are_put_down_to_what_the_same_kind_of_action_was_seen_to_need():
    cands = failure_candidates(KIN)
    assert _best(cands, "collect_water").id == "r_collect_water_lacks_sapling_1"
    assert _best(cands, "collect_lava").id == "r_collect_lava_lacks_sapling_1", "water needs a sapling: so may lava"
    alone = failure_candidates(KIN[3:])
    assert _best(alone, "collect_lava").id != "r_collect_lava_lacks_sapling_1", "without water's lesson it is a guess among three"
    once = failure_candidates(KIN[1:])
    assert _best(once, "collect_lava").id != "r_collect_lava_lacks_sapling_1", "water failed once: no lesson yet"
