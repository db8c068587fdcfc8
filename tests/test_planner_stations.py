"""Two stations a make needs, standing apart: the planner places one by the other instead of walking
between them for ever."""

from __future__ import annotations

from walle_asp.agents.mpc import MPC
from walle_asp.agents.planner import Planner
from walle_asp.agents.runner import AgentRun, AgentSpec

VITALS = ["has(food,9)", "has(drink,9)", "has(energy,9)", "has(health,9)"]
READY = VITALS + ["has(wood,1)", "has(coal,1)", "has(iron,1)", "has(stone,9)", "has(wood_pickaxe,1)", "has(stone_pickaxe,1)"]
AROUND = ["reachable(table)", "reachable(furnace)", "reachable(grass)", "reachable(stone)", "facing(grass)"]


def _planner() -> Planner:
    planner = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)._proposer()
    assert isinstance(planner, Planner)
    planner.achievements = ["make_iron_pickaxe"]
    return planner


def test_by_the_table_with_the_furnace_far_the_planner_places_a_furnace_here():
    step = _planner().propose(READY + AROUND + ["near(table)", "near(grass)"], set(), set())
    assert step.action == "place(furnace)", step


def test_by_the_furnace_with_the_table_far_the_planner_places_a_table_here():
    facts = READY + ["has(wood,3)"] + AROUND + ["near(furnace)", "near(grass)"]  # two for the table, one for the pickaxe
    step = _planner().propose([f for f in facts if f != "has(wood,1)"], set(), set())
    assert step.action == "place(table)", step


def test_by_neither_station_the_planner_walks_to_one():
    step = _planner().propose(READY + AROUND + ["near(grass)"], set(), set())
    assert step.action in ("go_to(table)", "go_to(furnace)"), step


def test_a_station_that_cannot_be_placed_here_is_walked_to():
    poor = [f for f in READY if not f.startswith("has(stone,")]
    step = _planner().propose(poor + ["reachable(table)", "reachable(furnace)", "facing(grass)", "near(table)"], set(), set())
    assert step.action == "go_to(furnace)", "no stone for a furnace and none in reach: the far one is the way"


def test_a_vital_is_not_topped_up_by_walking_to_a_station_when_the_source_is_out_of_reach():
    planner = _planner()
    planner.achievements = []
    planner.book.produces["drink"] = {"drink(water)": (1, 1.0)}
    planner.book.nearby["drink(water)"] = {"coal"}  # a belief learnt from where drinks happened
    thirsty = [f for f in VITALS if not f.startswith("has(drink,")] + ["has(drink,1)", "reachable(coal)", "reachable(grass)", "facing(grass)"]
    step = planner.propose(thirsty, set(), set())
    assert step.goal != "survive: drink", ("no water in reach: the coal by it is no top-up, and walking to it and back loops", step)
    step = planner.propose(thirsty + ["reachable(water)"], set(), set())
    assert (step.action, step.goal) == ("go_to(coal)", "survive: drink"), step


def test_a_source_out_of_reach_is_uncovered_by_a_collect_believed_to_leave_it():
    planner = _planner()
    planner.achievements = []
    planner.book.produces["drink"] = {"collect(lava)": (2, 1.0)}
    planner.book.requires["collect(lava)"] = {"sapling": 1}
    planner.book.requires["collect(water)"] = {"sapling": 1}
    thirsty = [f for f in VITALS if not f.startswith("has(drink,")] + ["has(drink,1)", "reachable(water)", "reachable(grass)", "facing(grass)"]
    assert planner.propose(thirsty + ["has(sapling,1)"], set(), set()).goal != "survive: drink", "nothing known leaves lava"
    planner.book.left_by["lava"] = {"collect(water)": 1.0}
    step = planner.propose(thirsty + ["has(sapling,1)"], set(), set())
    assert (step.action, step.goal) == ("collect(water)", "survive: drink"), step
    planner.book.produces["sapling"] = {"collect(sand)": (1, 1.0)}
    step = planner.propose(thirsty + ["reachable(sand)"], set(), set())
    assert (step.action, step.goal) == ("collect(sand)", "survive: drink"), ("the sapling both collects need comes first", step)


def test_a_collect_that_keeps_leaving_something_else_is_no_longer_a_way_to_uncover():
    planner = _planner()
    planner.achievements = []
    planner.book.produces["drink"] = {"collect(lava)": (2, 1.0)}
    planner.book.left_by["lava"] = {"collect(tree)": 0.9}
    thirsty = [f for f in VITALS if not f.startswith("has(drink,")] + ["has(drink,1)", "reachable(tree)", "reachable(grass)", "facing(grass)"]
    assert planner.propose(thirsty, set(), set()).action == "collect(tree)"
    for _ in range(5):
        planner.observe_left("collect(tree)", True, "path")
    assert planner.propose(thirsty, set(), set()).goal != "survive: drink", "five cuts, five paths: no lava that way"
    planner.left_tries.clear()
    for _ in range(5):
        planner.observe_left("collect(tree)", True, "lava")
    assert planner.propose(thirsty, set(), set()).action == "collect(tree)"


def test_a_make_to_be_probed_is_planned_for_without_the_one_station_there_is_no_way_to():
    planner = _planner()
    planner.book.produces["stone"] = {}  # no stone, so no furnace: "iron pickaxe needs a furnace" blocks every plan
    facts = VITALS + ["has(wood,1)", "has(coal,1)", "has(wood_pickaxe,1)", "has(stone_pickaxe,1)", "reachable(iron)", "reachable(table)", "facing(grass)"]
    assert planner.propose(facts, set(), set()) is None, "no way to a furnace, no plan"
    planner.probing = {"make(iron_pickaxe)"}
    assert planner.propose(facts, set(), set()).action == "collect(iron)", "what the make takes is gathered"
    assert planner.propose(facts + ["has(iron,1)"], set(), set()).action == "go_to(table)", "and the station there is a way to is gone to"
    planner.book.produces["wood"] = {}
    assert planner.propose([f for f in facts if f != "has(wood,1)"] + ["has(iron,1)"], set(), set()) is None, "only a station is waived, not an item"


def test_the_makes_to_probe_are_those_not_unlocked_and_never_tried():
    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    planner = run._proposer()
    assert {"make(iron_pickaxe)", "make(wood_sword)"} <= set(run._to_probe(planner))
    run.tried.add("make(iron_pickaxe)")
    run.probed.add("make(wood_sword)")
    assert not {"make(iron_pickaxe)", "make(wood_sword)"} & set(run._to_probe(planner))
    assert all(a.startswith("make(") for a in run._to_probe(planner))


def test_a_station_placed_for_a_make_leaves_enough_of_what_the_make_needs():
    planner = _planner()
    planner.book.consumes["place(table)"] = {"coal": 4}  # survival_task: a table of four coal
    planner.book.requires["place(table)"] = {"coal": 4}
    facts = VITALS + ["has(wood,1)", "has(iron,1)", "has(wood_pickaxe,1)", "has(stone_pickaxe,1)", "near(furnace)", "reachable(furnace)", "reachable(coal)", "facing(grass)", "near(grass)"]
    step = planner.propose(facts + ["has(coal,4)"], set(), set())
    assert step.action == "collect(coal)", "four coal would all go into the table, none left for the pickaxe"
    assert planner.propose(facts + ["has(coal,5)"], set(), set()).action == "place(table)"


def test_by_neither_station_the_one_walked_to_is_the_one_that_cannot_be_placed_and_the_other_is_paid_for():
    planner = _planner()
    step = planner.propose(READY + AROUND + ["near(grass)"], set(), set())
    assert step.action == "go_to(table)", ("one wood: no table can be placed by the furnace, four stones of nine can", step)
    poor = [f for f in READY if not f.startswith("has(stone,")] + ["has(stone,1)", "has(wood,3)"]
    step = planner.propose([f for f in poor if f != "has(wood,1)"] + AROUND + ["near(grass)"], set(), set())
    assert step.action == "go_to(furnace)", ("three wood pay for a table by the furnace; one stone is no furnace", step)


def test_what_is_walked_to_asks_for_the_same_wood_as_what_is_stood_by():
    """A furnace by the player, a table far: a table is placed here, for two wood; walked away from
    the furnace (for the wood), the plan must still ask for three, or it walks back with two and
    away again (``terrain_survival_task``: a player walked between a far stone and its furnace)."""
    planner = _planner()
    poor = [f for f in READY if not f.startswith(("has(wood,", "has(stone,"))] + ["has(wood,2)"]
    far = planner.propose(poor + AROUND + ["near(grass)"], set(), set())
    by = planner.propose(poor + AROUND + ["near(grass)", "near(furnace)"], set(), set())
    assert far.action != "go_to(furnace)" and by.action != "place(table)", (far, by)
    planner.together = lambda stations: True
    assert planner.propose(poor + AROUND + ["near(grass)"], set(), set()).action in ("go_to(table)", "go_to(furnace)"), \
        "stations known to stand together are walked to"


def test_the_map_memory_knows_stations_that_stand_within_one_square():
    from walle_asp.envs.mars.scene import Scene

    scene = Scene((16, 16))
    code = {m: scene._code_of(m) for m in ("table", "furnace")}
    scene.seen[:, :] = True
    scene.material[3, 3] = code["table"]
    scene.material[5, 4] = code["furnace"]
    assert scene.together(["table", "furnace"]), "two apart on one axis: one cell between them has both near"
    scene.material[5, 4] = 0
    scene.material[6, 3] = code["furnace"]
    assert not scene.together(["table", "furnace"])
    assert not scene.together(["table", "iron"]), "no iron seen"


def test_ground_for_a_table_by_the_furnace_is_walked_to_without_leaving_the_furnace():
    facts = [f for f in READY if f != "has(wood,1)"] + ["has(wood,3)", "reachable(table)", "reachable(furnace)",
                                                       "reachable(grass)", "facing(furnace)", "near(furnace)", "near(grass)"]
    step = _planner().propose(facts, set(), set())
    assert (step.action, step.beside) == ("go_to(grass)", ("furnace",)), step
    decision = MPC(_planner()).decide(facts, set(), set())
    assert (decision.action, decision.beside) == ("go_to(grass)", ("furnace",)), "the skill is told what to stay by"


def test_a_walk_to_ground_for_a_lone_station_keeps_nothing_near():
    planner = _planner()
    planner.achievements = ["place_table"]
    step = planner.propose(VITALS + ["has(wood,3)", "reachable(grass)", "facing(stone)", "near(furnace)"], set(), set())
    assert (step.action, step.beside) == ("go_to(grass)", ()), step
