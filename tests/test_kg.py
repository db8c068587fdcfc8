"""The knowledge graph read off a rule set's world model: edges, provenance, exports."""

import networkx as nx

from walle_asp.glosses import chance_of
from walle_asp.kg import build
from walle_asp.records import Transition
from walle_asp.rulefile import gate_text

RULES = gate_text("""
% mines/2: an auxiliary the graph must see through
mines(T, M) :- occurs(T, collect(M)).
% r_stone_needs_pickaxe: stone needs a wood pickaxe
fails(r_stone_needs_pickaxe, T) :- mines(T, stone), count(T, wood_pickaxe, N), N < 1.
% r_table_diamonds: a table needs 2 diamonds
fails(r_table_diamonds, T) :- occurs(T, place(table)), count(T, diamond, N), N < 2.
% r_pick_near: a pickaxe needs a table nearby
fails(r_pick_near, T) :- occurs(T, make(wood_pickaxe)), not holds(T, near(table)).
% r_stone_gives_diamond: stone gives a diamond
effect(r_stone_gives_diamond, T, gained(diamond, 1)) :- mines(T, stone), not failed(T).
% r_table_cost: a table costs 2 diamonds
effect(r_table_cost, T, lost(diamond, 2)) :- occurs(T, place(table)), not failed(T).
% r_grass_sapling: grass sometimes gives a sapling (p 0.1)
may(r_grass_sapling, T, gained(sapling, 1)) :- occurs(T, collect(grass)), not failed(T).
""", "kg.lp")

ACTIONS = ["collect(stone)", "collect(grass)", "place(table)", "make(wood_pickaxe)"]


def edges(kg):
    return {(u, d["kind"], v, d["amount"], d["probability"]) for u, v, d in kg.edges()}


def test_edges_from_the_rules_meaning():
    kg = build(RULES, actions=ACTIONS)
    found = edges(kg)
    assert ("collect(stone)", "requires", "wood_pickaxe", 1, None) in found
    assert ("place(table)", "requires", "diamond", 2, None) in found
    assert ("make(wood_pickaxe)", "needs_nearby", "table", None, None) in found
    assert ("collect(stone)", "produces", "diamond", 1, None) in found
    assert ("place(table)", "consumes", "diamond", 2, None) in found
    assert ("collect(grass)", "produces", "sapling", 1, 0.1) in found
    assert ("diamond", "collected_from", "stone", None, None) in found
    assert kg.producers("diamond") == [("collect(stone)", 1, None)]


def test_provenance_names_rules_and_transitions():
    ts = [Transition(id=f"t{i}", before=["has(wood_pickaxe,1)"], action="collect(stone)", success=True) for i in range(3)]
    kg = build(RULES, ts, actions=ACTIONS)
    [(u, v, d)] = [e for e in kg.edges("produces") if e[1] == "diamond"]
    assert d["rules"] == ["r_stone_gives_diamond"] and d["support"] == 3 and d["transitions"] == ["t0", "t1", "t2"]


def test_exports(tmp_path):
    kg = build(RULES, actions=ACTIONS)
    facts = kg.to_facts()
    gate_text(facts, "kg-facts.lp")
    assert "kg_requires(place(table),diamond,2)." in facts and "kg_collected_from(diamond,stone)." in facts
    kg.write_graphml(tmp_path / "kg.graphml")
    assert nx.read_graphml(tmp_path / "kg.graphml").number_of_edges() == kg.graph.number_of_edges()
    kg.draw(tmp_path / "kg.png", "test")
    assert (tmp_path / "kg.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_chance_from_the_gloss():
    assert chance_of("collecting grass sometimes gives 1 sapling (p 0.1)") == 0.1
    assert chance_of("x (observed after 33% of successes)") == 0.33
    assert chance_of("gives 1 sapling with probability 0.5") == 0.5
    assert chance_of("certain") is None


def test_an_edge_reads_the_chance_a_worlds_true_rule_states():
    from walle_asp.glosses import edge_chance

    assert edge_chance("collecting water leaves lava in front (probability 0.9)") == 0.9
    assert edge_chance("collecting lava gives 2 drink (certain; a vital can also tick in the same step)") == 1.0
    assert edge_chance("a placed table is in front (certain, unless a creature steps in front in the same step)") == 1.0
    assert edge_chance("x (observed after 33% of successes)") == 0.33
    assert edge_chance("uncertain talk") is None and chance_of("x (probability 0.9)") is None, "checking reads only the old forms"


def test_an_action_that_must_face_its_target_is_read_facing_it():
    rules = gate_text("""
% r_unripe: only a ripe plant in front can be eaten
fails(r_unripe, T) :- occurs(T, eat(plant)), not holds(T, facing(ripe_plant)).
% r_plant_food: eating a ripe plant gives food
effect(r_plant_food, T, gained(food, 4)) :- occurs(T, eat(plant)), not failed(T).
% r_plant_wood: eating a plant needs a wood pickaxe
fails(r_plant_wood, T) :- occurs(T, eat(plant)), count(T, wood_pickaxe, N), N < 1.
% r_never: sleeping never works
fails(r_never, T) :- occurs(T, sleep).
""", "plant.lp")
    found = edges(build(rules, actions=["eat(plant)", "sleep"]))
    assert ("eat(plant)", "produces", "food", 4, None) in found
    assert {e for e in found if e[0] == "eat(plant)" and e[1] == "requires"} == {("eat(plant)", "requires", "wood_pickaxe", 1, None)}, \
        "what it needs besides facing the plant, nothing else"
    assert not [e for e in found if e[0] == "sleep"], "an action that fails whatever it faces has no edges"


def test_what_a_collect_leaves_where_it_worked_is_an_edge_the_planners_book_reads():
    from walle_asp.agents.beliefs import RecipeBook

    rules = gate_text("""
% r_water_leaves_lava: collect(water) makes facing(lava) (observed after 100% of successes)
may(r_water_leaves_lava, T, becomes(facing(lava))) :- occurs(T, collect(water)), not failed(T).
% r_stone_leaves_path: mined stone leaves a path
effect(r_stone_leaves_path, T, becomes(facing(path))) :- occurs(T, collect(stone)), not failed(T).
% r_table_faced: a placed table is faced
effect(r_table_faced, T, becomes(facing(table))) :- occurs(T, place(table)), not failed(T).
""", "leaves.lp")
    kg = build(rules, actions=["collect(water)", "collect(stone)", "place(table)"])
    found = edges(kg)
    assert ("collect(water)", "leaves", "lava", None, 1.0) in found
    assert ("collect(stone)", "leaves", "path", None, None) in found
    assert not any(kind == "leaves" for u, kind, *_ in found if u == "place(table)"), "a place puts a thing down; it leaves nothing"
    facts = kg.to_facts()
    gate_text(facts, "kg-facts.lp")
    assert "kg_leaves(collect(water),lava)." in facts
    book = RecipeBook.from_kg(kg)
    assert book.left_by["lava"] == {"collect(water)": 1.0} and book.copy().left_by["path"] == {"collect(stone)": 1.0}
