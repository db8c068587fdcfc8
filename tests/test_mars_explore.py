"""Exploration: the same arguments give the same bytes, and the ground truth predicts its records."""

from __future__ import annotations

import importlib
import json

import pytest

from walle_asp.consistency import check
from walle_asp.envs.mars.explore import explore
from walle_asp.envs.mars.generate import new_world
from walle_asp.envs.mars.truth import ground_truth
from walle_asp.envs.mars.world import load_world
from walle_asp.records import read_transitions
from walle_asp.rulefile import format_ruleset, gate_text

STEPS = 400
EPISODES = 3
"""The issue's figure: three episodes of 400 primitive steps."""


@pytest.fixture(scope="module", params=[(11, "terrain,survival,task"), (12, "task"), (13, "survival,task")], ids=lambda p: f"s{p[0]}-{p[1]}")
def generated(request):
    world, _ = new_world(*request.param)
    return world


def _check(world, transitions):
    rules = gate_text(format_ruleset(ground_truth(world, date="2026-01-01")), f"{world.name}.lp")
    return check([rules], transitions)


def _assert_explored_and_predicted(world, transitions):
    report = _check(world, transitions)
    assert report.transitions == len(transitions) >= 30
    assert report.accuracy_deterministic == 1.0, report.mispredicted
    assert report.accuracy >= 0.97, report.mispredicted
    stochastic = {t.id for t in transitions if t.stochastic}
    assert set(report.mispredicted) <= stochastic
    outcomes = {(t.action.split("(")[0], t.success) for t in transitions}
    for kind in ("collect", "place", "make"):
        assert {(kind, True), (kind, False)} <= outcomes, (kind, sorted(outcomes))


@pytest.mark.parametrize("name", ["default", "survival_task", "terrain_survival_task"])
def test_ground_truth_predicts_every_deterministic_transition(name):
    world = load_world(name)
    _assert_explored_and_predicted(world, explore(name, episodes=EPISODES, steps=STEPS, seed=4))


def test_ground_truth_predicts_a_generated_world(generated):
    _assert_explored_and_predicted(generated, explore(generated, episodes=EPISODES, steps=STEPS, seed=4))


def test_the_same_arguments_give_the_same_bytes(cli, tmp_path):
    first, second = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    args = ["explore", "--world", "terrain", "--episodes", "1", "--steps", "90", "--seed", "7"]
    code, out, _ = cli(*args, "--out", str(first))
    assert code == 0 and "transitions" in out and "collect" in out
    code, _, _ = cli(*args, "--out", str(second))
    assert code == 0
    assert first.read_bytes() == second.read_bytes()
    records = read_transitions(first)
    assert records and all(t.env == "mars" and t.world == "terrain" and t.id.startswith("terrain-s7-e0-t") for t in records)
    steps = [t.step for t in records]
    assert steps == sorted(steps) and steps[-1] + records[-1].steps <= 90
    code, _, _ = cli("explore", "--world", "terrain", "--episodes", "1", "--steps", "90", "--seed", "8", "--out", str(second))
    assert first.read_bytes() != second.read_bytes(), "another seed explores differently"


def test_explore_reports_the_steps_each_episode_reached_and_the_deaths(cli, tmp_path):
    out = tmp_path / "s.jsonl"
    code, text, _ = cli("explore", "--world", "survival", "--episodes", "1", "--steps", "200", "--seed", "1", "--out", str(out), "--json")
    summary = json.loads(text)
    assert code == 0 and summary["episodes"] == 1 and summary["died"] == 1, summary
    (reached,) = summary["steps_reached"]
    assert reached < 200 and reached >= read_transitions(out)[-1].step, summary
    code, text, _ = cli("explore", "--world", "terrain", "--episodes", "2", "--steps", "60", "--seed", "7", "--out", str(out))
    assert code == 0 and "of 60; 0 episode(s) ended in death" in text, text


def test_explore_refuses_bad_arguments(cli, tmp_path):
    code, _, err = cli("explore", "--world", "nowhere", "--out", str(tmp_path / "x.jsonl"))
    assert code == 2 and "no such preset or file" in err
    code, _, err = cli("explore", "--world", "default", "--steps", "0", "--out", str(tmp_path / "x.jsonl"))
    assert code == 2 and "--episodes and --steps must be at least 1" in err


def test_probes_favour_an_outcome_not_yet_recorded():
    from walle_asp.envs.mars.explore import NOVEL_OUTCOME, Explorer

    explorer = Explorer(load_world("survival_task"), seed=0, steps=100)
    explorer.skills.begin_episode(1, 0)
    inventory = explorer.env.player.inventory
    inventory["sapling"] = 0
    # survival_task: drinking from lava needs a sapling
    assert explorer._expected("drink(lava)") is False
    assert explorer._expected("make(wood_pickaxe)") is False  # no table nearby
    assert explorer._expected("sleep") is None
    explorer.seen[("drink(lava)", True)] = 4
    assert explorer._novelty("drink(lava)") == NOVEL_OUTCOME
    inventory["sapling"] = 1
    assert explorer._expected("drink(lava)") is True
    assert explorer._novelty("drink(lava)") == 1.0


def test_the_last_episode_tries_a_kind_never_seen_to_fail_where_it_fails():
    from walle_asp.envs.mars.explore import Explorer

    explorer = Explorer(load_world("default"), seed=0, steps=400)
    explorer._begin(0)
    assert explorer._owed_failure() is None, "only the run's last episode owes it"
    explorer.last = True
    explorer.seen[("make(wood_pickaxe)", True)] += 1  # no first make or place is owed
    explorer.seen[("place(table)", True)] += 1
    owed = explorer._owed_failure()
    assert owed.startswith("place(") and explorer._expected(owed) is False
    assert explorer._choose() == owed, "before any goal, probe or experiment"
    explorer.seen[(owed, False)] += 1
    owed = explorer._owed_failure()
    assert owed.startswith("make(") and explorer._expected(owed) is False
    explorer.seen[(owed, False)] += 1
    assert explorer._owed_failure() is None


def test_a_run_marks_only_its_last_episode(monkeypatch):
    from walle_asp.envs.mars.explore import Explorer

    explorer = Explorer(load_world("default"), seed=0, steps=20)
    marks = []
    monkeypatch.setattr(Explorer, "run_episode", lambda self, episode, last=False: marks.append((episode, last)))
    explorer.run(3)
    assert marks == [(0, False), (1, False), (2, True)]


def _dear_making() -> str:
    """The default world, but every make needs a furnace of eight coal beside the table (and coal
    is mined by hand)."""
    from walle_asp.envs.mars.world import preset_path

    text = preset_path("default").read_text()
    text = text.replace("furnace: {uses: {stone: 4}", "furnace: {uses: {coal: 8}")
    text = text.replace("coal: {require: {wood_pickaxe: 1}", "coal: {require: {}")
    return text.replace("nearby: [table]}", "nearby: [table, furnace]}").replace("nearby: [table], gives", "nearby: [table, furnace], gives")


def test_the_campaign_places_first_when_making_is_far_dearer():
    from walle_asp.envs.mars.explore import PLACE_FIRST, Explorer
    from walle_asp.envs.mars.world import parse_world

    dear = parse_world(_dear_making(), "dear_making")
    assert all("furnace" in rule.nearby for rule in dear.make.values())
    kinds = {}
    for world in (load_world("default"), dear):
        explorer = Explorer(world, seed=0, steps=100)
        explorer._begin(0)
        make, place = explorer._cheapest("make"), explorer._cheapest("place")
        kinds[world.name] = (explorer._campaign(), make.cost / place.cost)
    assert kinds["default"][0] == "make" and kinds["default"][1] <= PLACE_FIRST
    assert kinds["dear_making"][0] == "place" and kinds["dear_making"][1] > PLACE_FIRST


def test_a_collect_walks_unrecorded_up_to_its_material():
    from walle_asp.envs.mars.explore import APPROACH_KEEP, Explorer

    explorer = Explorer(load_world("default"), seed=0, steps=400)
    transitions = explorer.run(1)
    collects = [t for t in transitions if t.action.startswith(("collect(", "drink(")) and t.success]
    assert collects
    # the skill's own steps: at most the moves left to it, a turn and the collect
    assert max(t.steps for t in collects) <= APPROACH_KEEP + 3, [(t.action, t.steps) for t in collects if t.steps > APPROACH_KEEP + 3]


def test_a_collect_is_left_open_until_what_it_needs_is_pinned_down():
    from walle_asp.envs.mars.explore import Explorer

    explorer = Explorer(load_world("default"), seed=0, steps=100)
    none, pickaxe, both = frozenset(), frozenset({"wood_pickaxe"}), frozenset({"wood_pickaxe", "wood_sword"})
    assert explorer._open("collect(stone)", none), "never tried: anything may happen"
    explorer.outcomes["collect(stone)"] = [(both, True)]
    assert explorer._open("collect(stone)", none) and explorer._open("collect(stone)", pickaxe), "either tool may be the one it needs"
    assert not explorer._open("collect(stone)", both), "every tool held at a success is held: it succeeds"
    explorer.outcomes["collect(stone)"].append((none, False))
    assert not explorer._open("collect(stone)", none), "it failed holding nothing"
    assert explorer._open("collect(stone)", pickaxe)
    explorer.outcomes["collect(stone)"].append((pickaxe, True))
    assert not explorer._open("collect(stone)", pickaxe)
    assert explorer._open("collect(stone)", frozenset({"wood_sword"})), "the sword alone was never tried"


def test_the_explorer_tries_a_collect_before_the_tools_it_was_only_seen_with():
    from test_mars_support import put, stage

    from walle_asp.envs.mars.explore import Explorer

    explorer = Explorer(load_world("default"), seed=0, steps=400)
    explorer._begin(0)
    stage(explorer.env, ground="grass", radius=5, vitals=9)
    put(explorer.env, (4, 0), "stone")
    explorer.scene.reset()
    explorer.scene.observe(explorer.env)
    explorer.outcomes["collect(stone)"] = [(frozenset({"wood_pickaxe"}), True)]
    explorer.outcomes["collect(grass)"] = [(frozenset(), True)]
    assert explorer._experiment(1) is None, "farther than that"
    assert explorer._last_chance("collect(tree)") == "collect(tree)"
    assert explorer._last_chance("make(wood_pickaxe)") == "collect(stone)", "held nothing, stone was seen mined only with a pickaxe"
    assert explorer._experiment(8) is None, "one trial per tool set"
    explorer.env.player.inventory["wood_pickaxe"] = 1
    explorer.experimented.clear()
    assert explorer._experiment(8) is None, "with a pickaxe it is known to succeed"


def _staged_explorer(world="default", **stage_args):
    from test_mars_support import stage

    from walle_asp.envs.mars.explore import Explorer

    explorer = Explorer(load_world(world), seed=0, steps=1000)
    explorer._begin(0)
    stage(explorer.env, **stage_args)
    explorer.scene.reset()
    explorer.scene.observe(explorer.env)
    return explorer


def test_a_frontier_walk_keeps_its_goal_until_it_is_seen_around():
    explorer = _staged_explorer(ground="grass", radius=12, vitals=9)
    edge = explorer.scene.frontier()
    px, py = explorer.scene.pos
    goal = max(edge[:20], key=lambda c: (abs(c[0] - px) + abs(c[1] - py), c))
    explorer.frontier_goal = ("coal", goal)
    before = abs(goal[0] - px) + abs(goal[1] - py)
    explorer._explore_frontier("coal")
    x, y = explorer.scene.pos
    assert abs(goal[0] - x) + abs(goal[1] - y) < before, "walked toward the kept goal"
    kept = explorer.frontier_goal
    assert kept == ("coal", goal) or goal not in explorer.scene.frontier()
    explorer._explore_frontier("diamond")
    assert explorer.frontier_goal[0] == "diamond", "another search draws its own goal"


def test_the_last_episode_puts_a_first_make_within_reach_before_a_vital_that_is_not_pressing():
    from test_mars_support import put

    from walle_asp.envs.mars.explore import THIRSTY

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    put(explorer.env, (0, 2), "water")
    explorer.scene.observe(explorer.env)
    inventory = explorer.env.player.inventory
    inventory["drink"], inventory["wood"] = 4, 3  # a table and a pickaxe's wood, and a thirst to top up
    assert explorer._campaign() == "make" and explorer._survival() == "drink(water)"
    assert explorer._choose() == "drink(water)", "before the last episode, the vital comes first"
    explorer.last = True
    step = explorer._choose()
    assert getattr(step, "then", step) == "place(table)", "the make's station, then the make"
    inventory["drink"] = THIRSTY
    assert explorer._choose() == "drink(water)", "a pressing vital still comes first"


def test_the_last_episode_spends_no_choice_on_probes_while_no_make_was_seen_to_succeed(monkeypatch):
    from walle_asp.envs.mars.explore import Explorer

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    calls = []
    for name in ("_experiment", "_probe", "_dig"):
        monkeypatch.setattr(Explorer, name, lambda self, *a, _n=name: calls.append(_n))
    explorer.last = True
    for _ in range(5):
        explorer._choose()
    assert calls == []
    for action in ("make(wood_pickaxe)", "place(table)"):
        explorer.seen[(action, True)] += 1
        explorer.seen[(action, False)] += 1  # nor is any failure owed
    for _ in range(20):
        explorer._choose()
    assert calls, "once a make and a place were seen to succeed, probes come back"


def test_at_dusk_the_explorer_walks_to_where_it_can_dig_in_and_waits():
    from test_mars_support import put

    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    for x in range(2, 5):
        for y in range(-3, 4):
            put(explorer.env, (x, y), "stone")
    explorer.scene.observe(explorer.env)
    explorer.env.engine.step_count = 100  # the first night falls at step 161
    assert explorer._survival() is None, "too early to go"
    explorer.env.engine.step_count = 155
    step = explorer._survival()
    assert isinstance(step, ex.Walk) and step.then == ex.WAIT and step.moves
    explorer._act()
    assert explorer._survival() == ex.WAIT, "at the entrance, it waits for the dark"


def test_before_a_tool_is_made_the_explorer_looks_for_materials_never_tried_without_it():
    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    assert "stone" not in explorer.scene.known
    for material in explorer.world.collect:
        if material != "stone":
            explorer.outcomes[explorer._collect_action(material)] = [(frozenset(), False)]
    seeks = [explorer._last_chance("make(wood_pickaxe)") for _ in range(ex.UNSEEN_SEEKS)]
    assert all(isinstance(s, ex.Seek) and s.material == "stone" for s in seeks), seeks
    assert explorer._last_chance("make(wood_pickaxe)") == "make(wood_pickaxe)", "a few walks per episode, no more"
    explorer._begin(1)
    stone = explorer._collect_action("stone")
    explorer.outcomes[stone] = [(frozenset(), True)]
    assert explorer._last_chance("make(wood_pickaxe)") == "make(wood_pickaxe)", "stone was mined holding nothing: nothing left to see"
    explorer.outcomes[stone] = [(frozenset({"wood_pickaxe"}), True)]
    assert explorer._last_chance("collect(tree)") == "collect(tree)", "only before a tool is made"


def _behind_stone(material: str):
    """A staged explorer on grass with a block of stone two to six cells to its right and
    ``material`` inside it, four cells away: seen, out of reach."""
    from test_mars_support import put

    explorer = _staged_explorer(ground="grass", radius=7, vitals=9)
    for x in range(2, 7):
        for y in range(-2, 3):
            put(explorer.env, (x, y), "stone")
    cell = put(explorer.env, (4, 0), material)
    explorer.scene.observe(explorer.env)
    return explorer, cell


def test_the_explorer_tunnels_through_stone_to_a_material_seen_out_of_reach_and_tries_it():
    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer, diamond = _behind_stone("diamond")
    env = explorer.env
    assert "diamond" in explorer.scene.known and "diamond" not in explorer._reachable()
    assert explorer._dig() is None, "no pickaxe: stone cannot be mined"
    env.player.inventory["wood_pickaxe"] = 1
    dig = explorer._dig()
    px, py = explorer.scene.pos
    assert dig == ex.Dig("diamond", ((px + 1, py), (px + 2, py), (px + 3, py))), dig
    explorer._tunnel(dig)
    assert [t.action for t in explorer.transitions] == ["collect(stone)", "collect(stone)", "collect(diamond)"]
    assert all(t.success for t in explorer.transitions[:2]) and not explorer.transitions[2].success, "a diamond needs an iron pickaxe"
    assert env.engine.world[diamond][0] == "diamond" and explorer.scene.pos == (px + 3, py)
    assert explorer._dig() is None, "its collect has been tried"


def test_a_tunnel_clears_what_mined_stone_leaves_in_its_way():
    # w3003 (world new --seed 3003 --change task): mined stone leaves a tree, a cut tree sand
    from test_mars_support import put, stage

    from walle_asp.envs.mars.explore import Explorer

    world, _ = new_world(3003, "task")
    assert world.collect["stone"].leaves.material == "tree" and not world.collect["stone"].require
    explorer = Explorer(world, seed=0, steps=1000)
    explorer._begin(0)
    stage(explorer.env, ground="grass", radius=7, vitals=9)
    explorer.scene.reset()
    for x in range(2, 7):
        for y in range(-2, 3):
            put(explorer.env, (x, y), "stone")
    diamond = put(explorer.env, (4, 0), "diamond")
    explorer.scene.observe(explorer.env)
    px, py = explorer.scene.pos
    dig = explorer._dig()
    assert dig is not None and dig.material == "diamond", dig
    explorer._tunnel(dig)
    assert [t.action for t in explorer.transitions] == ["collect(stone)", "collect(tree)", "collect(stone)", "collect(tree)", "collect(diamond)"]
    assert all(t.success for t in explorer.transitions), [t.feedback for t in explorer.transitions]
    assert explorer.scene.pos == (px + 3, py) and explorer.env.engine.world[diamond][0] == "sand"


def test_a_tunnel_to_lava_that_is_walked_on_ends_walking_toward_it():
    from test_mars_support import put

    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = _staged_explorer("task", ground="grass", radius=7, vitals=9)  # task: lava is walkable, and kills
    assert "lava" in explorer.beliefs.avoid
    px, py = explorer.scene.pos
    lava = put(explorer.env, (1, 2), "lava")
    explorer.scene.observe(explorer.env)
    cells, material = explorer._tunnel_path(["lava"])
    (ax, ay), (bx, by) = ([explorer.scene.pos] + list(cells))[-2:]
    assert material == "lava" and (2 * bx - ax, 2 * by - ay) == lava, ("a move toward lava enters it: it is faced by walking at it", cells)
    explorer._tunnel(ex.Dig(material, cells))
    assert [t.action for t in explorer.transitions] == ["drink(lava)"] and explorer.transitions[0].success
    assert not explorer.env.done


def test_an_item_seen_only_behind_stone_is_mined_to_not_searched_for(monkeypatch):
    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer, _ = _behind_stone("coal")
    assert "coal" in explorer.scene.known and "coal" not in explorer._reachable()
    explorer.env.player.inventory["wood_pickaxe"] = 1
    px, py = explorer.scene.pos
    dig = ex.Dig("coal", ((px + 1, py), (px + 2, py), (px + 3, py)))
    assert explorer._acquire("coal", 2, depth=0) == dig, "a search of the map's edge walks away from it"

    explorer.beliefs.walkable.add("stone")
    assert explorer._mine_to("coal") is None, "where stone is walked on, a tunnel is no way in"
    explorer.beliefs.walkable.discard("stone")

    stray = ex.Dig("coal", ((px + 5, py + 5),))  # not a step from here: nothing is mined
    monkeypatch.setattr(explorer, "_choose", lambda: stray)
    explorer._act()
    assert explorer.transitions == []
    assert explorer._acquire("coal", 2, depth=0) == ex.Seek("coal"), "a tunnel that recorded nothing is not dug again at once"
    explorer.used += ex.COOLDOWN + 1
    assert explorer._acquire("coal", 2, depth=0) == dig


def test_a_harmless_creature_in_the_only_way_out_is_fought_not_waited_on():
    from test_mars_support import put, spawn

    explorer = _staged_explorer("survival_task", ground="grass", radius=6, vitals=9)
    for offset in ((1, 0), (0, 1), (0, -1)):
        put(explorer.env, offset, "stone")
    spawn(explorer.env, "skeleton", (-1, 0))  # survival_task's skeletons walk up and never shoot
    explorer.scene.observe(explorer.env)
    assert explorer.scene.frontier() == [] and explorer._blocker() == "skeleton"
    explorer._explore_frontier("coal")
    assert [t.action for t in explorer.transitions] == ["attack(skeleton)"]


def test_a_hungry_explorer_walks_toward_a_cow_too_far_to_chase(monkeypatch):
    from test_mars_support import spawn

    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    explorer.env.player.inventory["food"] = 2
    spawn(explorer.env, "cow", (4, 2))
    explorer.scene.observe(explorer.env)
    monkeypatch.setattr(ex, "CHASE", 3)
    step = explorer._survival()
    assert isinstance(step, ex.Walk) and step.then == "eat(cow)" and step.moves
    monkeypatch.setattr(ex, "CHASE", 12)
    assert explorer._survival() == "eat(cow)"


def test_an_explorer_only_remembering_a_creature_walks_to_look_and_records_no_chase_that_finds_nothing():
    from test_mars_support import spawn

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    explorer.env.player.inventory["food"] = 2
    cow = spawn(explorer.env, "cow", (0, 3))
    explorer.scene.observe(explorer.env)
    explorer.env.engine.world.remove(cow)  # it wandered off: only the memory of it is left
    explorer.scene.visible = {}
    assert explorer._survival() == "eat(cow)"
    explorer._act()
    assert explorer.used > 0, "it walked toward where the cow was"
    assert explorer.transitions == [], "the cow is not where it was: no go_to(cow) failure is recorded"
    assert "cow" not in explorer._reachable()
    # a cow in view is chased and recorded; one never seen fails for certain, and is recorded too
    spawn(explorer.env, "cow", (0, 2))
    explorer.scene.observe(explorer.env)
    explorer._act()
    assert [t.action for t in explorer.transitions] == ["eat(cow)"]
    assert explorer._approach("go_to(zombie)") is True


def test_probes_never_go_for_an_arrow_in_flight():
    from test_mars_support import spawn

    from walle_asp.envs.mars.engine import MarsArrow

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    player = explorer.env.player
    cell = (int(player.pos[0]) + 2, int(player.pos[1]))
    explorer.env.engine.world.add(MarsArrow(explorer.env.engine.world, cell, (0, 1), 2, explorer.env.world))
    spawn(explorer.env, "cow", (0, 2))
    explorer.scene.observe(explorer.env)
    assert {"arrow", "cow"} <= set(explorer.scene.visible.values()) and {"arrow", "cow"} <= explorer._reachable()
    offered = []
    explorer.rng.choices = lambda actions, weights: offered.extend(actions) or [actions[0]]
    explorer._probe()
    assert "attack(cow)" in offered and not [a for a in offered if "arrow" in a]


def test_probes_walk_to_materials_and_plants_never_chase_a_creature():
    from test_mars_support import spawn

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    for kind, offset in (("cow", (0, 2)), ("zombie", (2, 0))):
        spawn(explorer.env, kind, offset)
    explorer.scene.observe(explorer.env)
    assert {"cow", "zombie"} <= explorer._reachable()
    offered = []
    explorer.rng.choices = lambda actions, weights: offered.extend(actions) or [actions[0]]
    explorer._probe()
    walks = {a for a in offered if a.startswith("go_to(")}
    assert {"go_to(grass)", "go_to(plant)"} <= walks
    assert not walks & {"go_to(cow)", "go_to(zombie)", "go_to(skeleton)"}
    assert {"attack(cow)", "eat(cow)", "attack(zombie)"} <= set(offered), "creatures are still fought and eaten"


def test_before_a_second_station_is_placed_each_make_that_needs_both_is_tried_without_it():
    from test_mars_support import put

    ex = importlib.import_module("walle_asp.envs.mars.explore")

    # terrain_task: stone tools need a table and a furnace; with stations only ever seen together
    # or not at all, nothing would tell which of them a stone sword needs
    explorer = _staged_explorer("terrain_task", ground="grass", radius=6, vitals=9)
    put(explorer.env, (1, 1), "table")
    inventory = explorer.env.player.inventory
    inventory.update(wood=2, stone=2, coal=4, wood_sword=1)
    explorer.scene.observe(explorer.env)
    step = explorer._advance(("make", "stone_sword"), depth=0)
    assert isinstance(step, ex.Walk) and step.then == "make(stone_pickaxe)", step
    chosen, choose = iter([step]), explorer._choose
    explorer._choose = lambda: next(chosen, None) or choose()
    explorer._act()
    explorer._act()  # the queued one, right there
    tried = [(t.action, t.success, sorted(f for f in t.before if f.startswith("near(t") or f.startswith("near(f"))) for t in explorer.transitions]
    assert tried == [("make(stone_pickaxe)", False, ["near(table)"]), ("make(stone_sword)", False, ["near(table)"])]
    step = explorer._advance(("make", "stone_sword"), depth=0)
    assert isinstance(step, ex.Walk) and step.then == "place(furnace)", "each is tried once: then the furnace"
    inventory.update(wood=0)
    assert explorer._station_trials("furnace", ("table",)) == [], "a make tried without its items tells nothing"


def test_an_item_a_collect_requires_counts_as_held_when_its_outcome_is_left_open():
    # terrain_survival_task: water is drunk only holding a sapling, which no tool stands in for
    explorer = _staged_explorer("terrain_survival_task", ground="grass", radius=6, vitals=9)
    assert explorer._held() == frozenset()
    explorer.env.player.inventory.update(sapling=1, wood_pickaxe=1)
    assert explorer._held() == {"sapling", "wood_pickaxe"}
    assert _staged_explorer(ground="grass")._held() == frozenset(), "default: a sapling is needed by no collect"


def test_with_no_food_in_reach_the_explorer_grows_a_plant_of_its_own(monkeypatch):
    from walle_asp.envs.mars.explore import WAIT, Explorer

    explore_module = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = Explorer(load_world("default"), seed=0, steps=400)
    explorer._begin(0)
    inventory = explorer.env.player.inventory
    inventory["sapling"] = 0
    assert explorer._farm({"grass", "sand"}) == "collect(grass)", "default: grass gives a sapling now and then"
    assert explorer._farm({"sand"}) is None
    inventory["sapling"] = 1
    monkeypatch.setattr(explore_module, "facing_of", lambda env: "sand")
    assert explorer._farm({"grass", "sand"}) == "go_to(grass)", "a sapling goes on grass here"
    monkeypatch.setattr(explore_module, "facing_of", lambda env: "grass")
    assert explorer._farm({"grass", "sand"}) == "place(plant)"
    assert explorer._farm({"grass", "plant"}) == "go_to(plant)", "remembered out of view: it may have ripened"
    explorer.scene.visible = {(1, 1): "plant"}
    assert explorer._farm({"grass", "plant"}) == WAIT, "in view and not ripe: it ripens by itself"


def test_the_explorer_farms_only_where_plants_feed():
    from walle_asp.envs.mars.explore import Explorer

    world = load_world("default")
    plant = world.npc_objects["plant"].model_copy(update={"inc_food_func": 0})
    starving = world.model_copy(update={"npc_objects": {**world.npc_objects, "plant": plant}})
    explorer = Explorer(starving, seed=0, steps=400)
    explorer._begin(0)
    assert explorer._farm({"grass"}) is None


def test_with_nothing_known_that_gives_drink_the_explorer_eats_what_is_in_reach_before_it_looks():
    from test_mars_support import spawn

    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    inventory = explorer.env.player.inventory
    assert "water" not in explorer.scene.known
    inventory["drink"] = 3
    assert explorer._survival() == ex.Seek("water")
    inventory["food"] = 3
    spawn(explorer.env, "cow", (2, 0))
    explorer.scene.observe(explorer.env)
    assert explorer._survival() == "eat(cow)", "food in reach before a search for water"


def test_out_of_energy_the_explorer_sleeps_before_it_searches():
    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    inventory = explorer.env.player.inventory
    inventory["drink"], inventory["energy"] = 3, 2
    assert explorer._survival() == "sleep", "energy is the lowest vital: it drains health as thirst does"
    inventory["drink"], inventory["energy"] = 2, 3
    assert explorer._survival() == ex.Seek("water"), "drink is lower: the search comes first"


def test_at_night_a_vital_at_its_end_is_mended_before_the_shelter():
    from test_mars_support import put

    explorer = _staged_explorer(ground="grass", radius=6, vitals=9)
    put(explorer.env, (2, 0), "water")
    explorer.scene.observe(explorer.env)
    explorer.env.engine.step_count = 240
    explorer.env.engine._update_time()
    assert explorer.night_danger
    explorer.env.player.inventory["drink"] = 5
    assert explorer._survival() == "shelter"
    explorer.env.player.inventory["drink"] = 1
    assert explorer._survival() == "drink(water)", "a night in a nook at drink 1 ends at drink 0"


def test_where_a_cow_quenches_a_thirsty_explorer_eats_one_in_reach():
    from test_mars_support import spawn, stage

    from walle_asp.envs.mars.explore import Explorer

    world = load_world("default")
    cow = world.npc_objects["cow"].model_copy(update={"inc_thirst_func": 1})
    quenching = world.model_copy(update={"npc_objects": {**world.npc_objects, "cow": cow}})
    for source, expected in ((world, None), (quenching, "eat(cow)")):
        explorer = Explorer(source, seed=0, steps=1000)
        explorer._begin(0)
        stage(explorer.env, ground="grass", radius=6, vitals=9)
        explorer.env.player.inventory["drink"] = 3
        spawn(explorer.env, "cow", (2, 0))
        explorer.scene.reset()
        explorer.scene.observe(explorer.env)
        step = explorer._survival()
        assert (step if step == "eat(cow)" else None) == expected, (source.name, step)


def test_where_water_feeds_a_hungry_explorer_with_none_to_eat_drinks_it():
    from test_mars_support import put, stage

    from walle_asp.envs.mars.explore import Explorer

    world = load_world("default")
    feeding = world.model_copy(update={"drink": {**world.drink, "water": world.drink["water"].model_copy(update={"inc_food_func": 1})}})
    thirsty = feeding.model_copy(update={"drink": {**world.drink, "water": world.drink["water"].model_copy(update={"inc_food_func": 1, "inc_drink_func": -2})}})
    harmful = feeding.model_copy(update={"drink": {**world.drink, "water": world.drink["water"].model_copy(update={"inc_food_func": 1, "inc_damage_func": -1})}})
    for source, drink, expected in ((world, 9, None), (feeding, 9, "drink(water)"), (thirsty, 9, "drink(water)"),
                                    (thirsty, 4, None), (harmful, 9, None)):
        explorer = Explorer(source, seed=0, steps=1000)
        explorer._begin(0)
        stage(explorer.env, ground="grass", radius=6, vitals=9)
        put(explorer.env, (2, 0), "water")
        explorer.scene.reset()
        explorer.scene.observe(explorer.env)
        explorer.env.player.inventory["food"], explorer.env.player.inventory["drink"] = 3, drink
        step = explorer._survival()
        assert (step if step == "drink(water)" else None) == expected, (source.drink["water"], drink, step)


def test_a_thirsty_explorer_tunnels_to_water_seen_behind_stone():
    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer, _ = _behind_stone("water")
    env = explorer.env
    assert "water" in explorer.scene.known and "water" not in explorer._reachable()
    env.player.inventory["drink"] = 3
    assert not isinstance(explorer._survival(), ex.Dig), "no pickaxe: stone cannot be mined"
    env.player.inventory["wood_pickaxe"] = 1
    px, py = explorer.scene.pos
    assert explorer._survival() == ex.Dig("water", ((px + 1, py), (px + 2, py), (px + 3, py)))


def _explorer_in_a_nook():
    """An explorer in a 2x2 nook walled by trees, facing its one gap (test_ways_out's nook),
    with wood and saplings to place a table or a plant."""
    from test_mars_support import give
    from test_ways_out import _nook

    explorer = _staged_explorer("default", ground="grass", vitals=9)
    cells = _nook(explorer.env)
    give(explorer.env, wood=9, sapling=1)
    explorer.scene.reset()
    explorer.scene.observe(explorer.env)
    outside = (cells["gap"][0] - 1, cells["gap"][1])
    return explorer, cells, outside


def test_a_station_is_not_placed_in_the_one_gap_of_a_nook():
    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer, cells, outside = _explorer_in_a_nook()
    assert explorer.scene.shuts_in(cells["gap"])
    step = explorer._place("table", anchors=())
    assert isinstance(step, ex.Walk) and step.then == "place(table)", step
    chosen, choose = iter([step]), explorer._choose
    explorer._choose = lambda: next(chosen, None) or choose()
    explorer._act()
    assert [(t.action, t.success) for t in explorer.transitions] == [("place(table)", True)]
    assert explorer.env.engine.world[cells["gap"]][0] == "grass", "the gap stays open"
    explorer.scene.observe(explorer.env)
    assert explorer.scene.distances()[outside] >= 0, "the field outside is still in reach"


def test_no_probe_or_farm_fills_the_one_gap_of_a_nook(monkeypatch):
    explorer, _, _ = _explorer_in_a_nook()
    offered = []

    class Capture:
        def choices(self, population, weights):
            offered.extend(population)
            return [population[0]]

    monkeypatch.setattr(explorer, "rng", Capture())
    explorer._probe()
    placed = sorted(a for a in offered if a.startswith("place("))
    assert placed == ["place(furnace)", "place(stone)"], "only places that fail here (no stone held) are probed"
    monkeypatch.setattr(explorer, "_food_sources", lambda thirst=False: ["plant"])
    assert explorer._farm(explorer._reachable()) != "place(plant)"



def test_the_explorer_never_starts_a_kill_that_would_cost_its_last_health():
    from test_mars_support import spawn

    explorer = _staged_explorer("terrain_survival", ground="grass", radius=6, vitals=9)
    skeleton = explorer.world.npc_objects["skeleton"]
    assert (skeleton.kill_loss, skeleton.bite_loss) == (2, 2), "eating it costs 2 x 1 health, its blow 2 x 1"
    spawn(explorer.env, "skeleton", (1, 0))
    explorer.scene.observe(explorer.env)
    explorer.env.player.health = 5
    assert explorer._affordable("attack(skeleton)") and explorer._affordable("eat(skeleton)")
    explorer.env.player.health = 4
    assert not explorer._affordable("attack(skeleton)"), "the kill and one blow would leave nothing"
    assert not explorer._affordable("eat(skeleton)")
    assert explorer._survival() != "attack(skeleton)"
    default = _staged_explorer(ground="grass", radius=6, vitals=9)
    default.env.player.health = 1
    assert not default._fatal_kill("zombie"), "crafter's zombie is no harm to kill"



def test_a_station_at_the_end_of_a_tunnel_gets_its_neighbour_where_a_stone_is_mined_beside_it():
    from test_mars_support import front, give, put

    ex = importlib.import_module("walle_asp.envs.mars.explore")

    explorer = _staged_explorer(ground="stone", radius=4, vitals=9, facing=(0, 1))
    for offset in ((0, 0), (0, -1), (0, -2), (0, -3)):
        put(explorer.env, offset, "path")  # a tunnel running up from the player
    table = put(explorer.env, (0, 1), "table")  # at its end, below the player
    explorer.scene.observe(explorer.env)
    where = explorer.world.place["furnace"].where
    assert explorer._placement(where, ("table",)) is None, "the one free cell by the table is the way out"
    assert explorer._room(where, ("table",)) is None, "no pickaxe: no stone can be mined"
    assert explorer._place("furnace", ("table",)) == "go_to(table)"
    give(explorer.env, wood_pickaxe=1)
    room = explorer._room(where, ("table",))
    assert isinstance(room, ex.Walk) and room.then == "collect(stone)"
    explorer._act()
    mined = front(explorer.env)
    assert max(abs(mined[0] - table[0]), abs(mined[1] - table[1])) <= 2
    assert [t.action for t in explorer.transitions] == ["collect(stone)"]
    assert explorer.env.engine.world[mined][0] == "path", "default's stone leaves path"
    assert explorer._placement(where, ("table",)) == (), "the furnace goes where the stone was, by the table"
