"""MPC turns down what the world model predicts to cost too much; agents keep off deadly ground."""

from __future__ import annotations

from walle_asp.agents.mpc import MPC, SETTLED_SUPPORT
from walle_asp.agents.planner import EXPLORE, Step, View
from walle_asp.agents.runner import STOCK_ROUNDS, SUDDEN_LOSS, AgentRun, AgentSpec
from walle_asp.rulefile import gate_text
from walle_asp.worldmodel import WorldModel

RULES = """\
% r_skeleton_costs_food: killing a skeleton costs 6 food (p 1)
may(r_skeleton_costs_food,T,lost(food,6)) :- occurs(T,attack(skeleton)), not failed(T), count(T,food,N), N >= 6.
% r_zombie_costs_health: killing a zombie costs 1 health (p 1)
may(r_zombie_costs_health,T,lost(health,1)) :- occurs(T,attack(zombie)), not failed(T), count(T,health,N), N >= 1.
"""


class Scripted:
    """A planner that proposes its actions in order, skipping what MPC turned down."""

    def __init__(self, actions):
        self.actions = actions
        self.book = None

    def propose(self, facts, unlocked, blocked=frozenset(), hurt=False):
        for action in self.actions:
            if action not in blocked:
                return Step(action, 1.0, "goal")
        return None


def _mpc(actions, **kw):
    return MPC(Scripted(actions), WorldModel([gate_text(RULES, "r.lp")]), rounds=3, lookahead=1, **kw)


FACTS = ["has(food,6)", "has(health,9)", "facing(skeleton)"]


def test_an_action_predicted_to_cost_too_much_is_turned_down_with_the_reason():
    decision = _mpc(["attack(skeleton)", "attack(zombie)"]).decide(FACTS, set(), set())
    assert decision.action == "attack(zombie)"
    assert decision.feedback == ["attack(skeleton) is predicted to cost 6 food"]


def test_a_bearable_cost_is_accepted_and_harm_judging_can_be_switched_off():
    assert _mpc(["attack(zombie)"]).decide(FACTS, set(), set()).action == "attack(zombie)"
    assert _mpc(["attack(skeleton)"], judge_harm=False).decide(FACTS, set(), set()).action == "attack(skeleton)"
    plenty = ["has(food,9)", "has(health,9)"]
    assert _mpc(["attack(skeleton)"]).decide(plenty, set(), set()).action == "attack(skeleton)"


def test_when_everything_costs_too_much_the_agent_explores():
    decision = _mpc(["attack(skeleton)"]).decide(FACTS, set(), set())
    assert decision.action == EXPLORE


def test_ground_that_hurts_when_first_entered_is_kept_off_and_trusted_ground_is_not():
    from test_mars_support import stage

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    run.skills.begin_episode(1, 0)
    stage(run.env, vitals=9)
    assert run.skills.on_enter == run._on_enter
    run._on_enter("grass", 9, 9)
    run._on_enter("grass", 9, 9 - SUDDEN_LOSS)
    assert "grass" not in run.scene.beliefs.avoid
    run._on_enter("coal", 9, 1)
    assert "coal" in run.scene.beliefs.avoid and "coal" not in run.scene.beliefs.walkable
    prior = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)
    assert prior.skills.on_enter is None


def test_an_action_that_only_ever_failed_is_tried_again_once_more_is_held():
    import random

    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    poor = ["has(coal,1)", "has(wood,2)", "has(health,9)", "facing(grass)"]
    for i in range(3):
        run._note_outcome(Transition(id=f"t{i}", before=poor, action="place(table)", success=False))
    rng = random.Random(0)
    assert run._retry(poor) == []
    richer = ["has(coal,4)", "has(health,5)", "facing(grass)"]
    assert run._retry(["has(coal,4)", "facing(water)"]) == [], "not where a table cannot go, whatever is held"
    assert run._retry(richer) == ["place(table)"]
    assert run._experiment(richer, rng, set()) == "place(table)"
    assert run._retry(richer) == []  # one try per richer state
    run._note_outcome(Transition(id="t9", before=["has(coal,5)"], action="place(table)", success=True))
    assert run._retry(["has(coal,9)"]) == []


def test_an_action_that_only_ever_failed_sets_a_richer_stock_and_is_retried_where_it_can_be_done():
    from walle_asp.agents.planner import Planner, View
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    planner = run._proposer()
    poor = ["has(coal,1)", "has(wood,2)", "has(wood_pickaxe,1)", "has(health,9)", "facing(grass)"]
    run._note_outcome(Transition(id="t1", before=poor, action="place(table)", success=False))
    # twice as many of each collected item as it was tried with; not of a tool, nor of a vital
    stock = run._stock_for_retries(planner)
    assert stock == {"coal": 2, "wood": 4}
    planner.stock = stock
    assert "have(coal,2)" in planner.goals(View.of(poor), set()) and "have(wood,4)" in planner.goals(View.of(poor), set())
    assert run._achievement_retry(["has(coal,2)", "has(wood,3)", "facing(grass)"], planner) is None  # stock not complete
    richer = ["has(coal,2)", "has(wood,4)", "has(health,9)"]
    assert run._achievement_retry(richer + ["facing(tree)"], planner) is None  # a table cannot go on a tree
    assert run._achievement_retry(richer + ["facing(grass)"], planner) == "place(table)"
    assert run._achievement_retry(richer + ["facing(grass)"], planner) == "place(table)", "still due: not made yet"
    run._take_trial("place(table)", richer + ["facing(grass)"], probe=False)
    assert run._achievement_retry(richer + ["facing(grass)"], planner) is None  # once per richer state
    assert run._stock_for_retries(planner) == {"coal": 4, "wood": 8}
    run.stock_rounds["place(table)"] = STOCK_ROUNDS
    assert run._stock_for_retries(planner) == {}  # given up after STOCK_ROUNDS richer tries
    assert isinstance(planner, Planner)


def test_a_richer_retry_doubles_up_to_the_inventory_cap_before_it_gives_up():
    from walle_asp.agents.planner import INVENTORY_CAP
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    planner = run._proposer()
    run._note_outcome(Transition(id="t1", before=["has(coal,1)", "has(wood,2)", "facing(grass)"], action="place(table)", success=False))
    tried_with = []
    for _ in range(2 * INVENTORY_CAP):
        stock = run._stock_for_retries(planner)
        if not stock:
            break
        held = [f"has(coal,{stock['coal']})", f"has(wood,{stock.get('wood', INVENTORY_CAP)})", "facing(grass)"]
        assert run._achievement_retry(held, planner) == "place(table)"
        run._take_trial("place(table)", held, probe=False)
        tried_with.append(stock["coal"])
    assert tried_with == [2, 4, 8, INVENTORY_CAP], "twice the coal each round, up to the cap (a table may cost eight)"


def test_a_possible_loss_weighs_by_its_chance():
    rules = """\
% r_tree_may_hurt: collecting a tree costs 2 health (observed after 15% of successes)
may(r_tree_may_hurt,T,lost(health,2)) :- occurs(T,collect(tree)), not failed(T).
% r_lava_hurts: drinking lava costs 3 health (observed after 100% of successes)
may(r_lava_hurts,T,lost(health,3)) :- occurs(T,drink(lava)), not failed(T).
"""
    mpc = MPC(Scripted([]), WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1)
    facts = ["has(health,9)", "facing(tree)"]
    assert mpc.harm(facts, "collect(tree)") is None
    assert mpc.harm(facts, "drink(lava)") == "3 health"


def test_a_possible_loss_of_food_seen_in_a_third_of_the_kills_is_judged_at_its_full_size():
    """``survival``, eval seed 0: "killing a skeleton costs 6 food" was seen after a third of the
    kills, weighed as a loss of two, and two fights to defend took eight food to none."""
    rules = """\
% r_skeleton_may_cost_food: attack(skeleton) uses 6 food (observed after 33% of successes)
may(r_skeleton_may_cost_food,T,lost(food,6)) :- occurs(T,attack(skeleton)), not failed(T), count(T,food,N), N >= 6.
% r_skeleton_may_cost_food_all: attack(skeleton) uses all food when fewer than 6 are held (observed after 33% of successes)
may(r_skeleton_may_cost_food_all,T,lost(food,N)) :- occurs(T,attack(skeleton)), not failed(T), count(T,food,N), N > 0, N < 6.
% r_tree_may_tire: collecting a tree uses 4 drink (observed after 20% of successes)
may(r_tree_may_tire,T,lost(drink,4)) :- occurs(T,collect(tree)), not failed(T).
% r_cow_may_hurt: killing a cow costs 2 health (observed after 50% of successes)
may(r_cow_may_hurt,T,lost(health,2)) :- occurs(T,attack(cow)), not failed(T).
"""
    mpc = MPC(Scripted([]), WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1)
    fed = ["has(food,8)", "has(drink,4)", "has(health,9)", "facing(skeleton)"]
    assert mpc.harm(fed, "attack(skeleton)", "survive: defend") == "6 food"
    assert mpc.harm(["has(food,2)", "has(health,9)", "facing(skeleton)"], "attack(skeleton)", "survive: defend") == "2 food", "the last two food"
    assert mpc.harm(["has(food,9)", "has(health,9)", "facing(skeleton)"], "attack(skeleton)") is None, "three are left"
    assert mpc.harm(["has(drink,4)", "facing(tree)"], "collect(tree)") is None, "a fifth of it: 0.8 drink"
    assert mpc.harm(["has(health,9)", "facing(cow)"], "attack(cow)") is None, "health is weighed by its chance: 1"


def test_an_action_predicted_to_lose_what_it_is_done_for_is_turned_down():
    rules = """\
% r_water_dries: drinking water costs 1 drink (observed after 100% of successes)
may(r_water_dries,T,lost(drink,1)) :- occurs(T,drink(water)), not failed(T).
"""
    mpc = MPC(Scripted([]), WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1)
    facts = ["has(drink,2)", "has(health,9)", "facing(water)"]
    assert mpc.futile(facts, Step("drink(water)", 1, "survive: drink")) == "1 drink (not a gain of it)"
    assert mpc.futile(facts, Step("drink(water)", 1, "have(drink,3)")) == "1 drink (not a gain of it)"
    assert mpc.futile(facts, Step("drink(water)", 1, "do(place(table))")) is None
    assert mpc.futile(facts, Step("collect(tree)", 1, "survive: drink")) is None
    thirsty = Scripted(["drink(water)", "drink(lava)"])
    thirsty.propose = lambda facts, unlocked, blocked=frozenset(), hurt=False: next(
        (Step(a, 1.0, "survive: drink") for a in thirsty.actions if a not in blocked), None)
    decision = MPC(thirsty, WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1).decide(facts, set(), set())
    assert decision.action == "drink(lava)"
    assert decision.feedback == ["drink(water) is predicted to cost 1 drink (not a gain of it)"]


def test_an_action_that_would_lose_the_goal_item_is_turned_down_even_when_none_is_held():
    rules = """\
% r_water_dries: drinking water costs 1 drink (observed after 100% of successes)
may(r_water_dries,T,lost(drink,1)) :- occurs(T,drink(water)), not failed(T), count(T,drink,N), N >= 1.
"""
    mpc = MPC(Scripted([]), WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1)
    parched = ["has(health,9)", "facing(water)"]
    assert mpc.futile(parched, Step("drink(water)", 1, "survive: drink")) == "1 drink (not a gain of it)"
    assert mpc.futile(parched, Step("drink(water)", 1, "survive: food")) is None
    assert mpc.futile(parched, Step("drink(lava)", 1, "survive: drink")) is None


def test_an_action_whose_known_effects_give_none_of_the_goal_item_is_turned_down():
    rules = """\
% r_water_hurts: drinking water costs 1 health
effect(r_water_hurts,T,lost(health,1)) :- occurs(T,drink(water)), not failed(T).
% r_tree_wood: collecting a tree gives 1 wood
effect(r_tree_wood,T,gained(wood,1)) :- occurs(T,collect(tree)), not failed(T).
"""
    mpc = MPC(Scripted([]), WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1)
    facts = ["has(drink,2)", "has(health,9)"]
    assert mpc.futile(facts, Step("drink(water)", 1, "survive: drink")) == "no gain of drink"
    assert mpc.futile(facts, Step("collect(tree)", 1, "have(wood,2)")) is None
    assert mpc.futile(facts, Step("drink(lava)", 1, "survive: drink")) is None  # nothing known of it
    assert mpc.futile(facts, Step("attack(zombie)", 1, "survive: defend")) is None


def test_a_learnt_effect_seen_a_few_times_does_not_yet_rule_out_other_gains():
    def model(support: int) -> WorldModel:
        rules = f"""\
% r_tree_diamond: collect(tree) gains 1 diamond [support {support}, contradicts 0]
effect(r_tree_diamond,T,gained(diamond,1)) :- occurs(T,collect(tree)), not failed(T).
"""
        return WorldModel([gate_text(rules, "r.lp")])

    facts = ["has(health,9)", "facing(tree)"]
    wood = Step("collect(tree)", 1, "have(wood,2)")
    assert SETTLED_SUPPORT > 4
    assert MPC(Scripted([]), model(4), rounds=3, lookahead=1).futile(facts, wood) is None  # wood may still come at even odds
    assert MPC(Scripted([]), model(SETTLED_SUPPORT), rounds=3, lookahead=1).futile(facts, wood) == "no gain of wood"
    assert MPC(Scripted([]), model(SETTLED_SUPPORT - 1), rounds=3, lookahead=1).futile(facts, wood) is None


def test_ground_where_most_steps_cost_health_is_kept_off_unless_something_else_explains_it():
    from test_mars_support import spawn, stage

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    run.skills.begin_episode(1, 0)
    stage(run.env, vitals=9)
    for _ in range(3):
        run._on_enter("sand", 9, 8)
    run._on_enter("sand", 9, 9)
    assert "sand" not in run.scene.beliefs.avoid  # three of four
    run._on_enter("sand", 9, 8)
    assert "sand" in run.scene.beliefs.avoid and "sand" not in run.scene.beliefs.walkable
    # a zombie next to the player explains a loss: grass is not blamed
    spawn(run.env, "zombie", (1, 0))
    for _ in range(6):
        run._on_enter("grass", 9, 8)
    assert "grass" not in run.scene.beliefs.avoid


def test_no_collect_goal_past_the_inventory_cap():
    from walle_asp.agents.planner import INVENTORY_CAP, View

    run = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)
    planner = run._proposer()
    full = View.of([f"has(drink,{INVENTORY_CAP})", "has(wood,2)"])
    goals = planner.goals(full, set())
    assert "have(wood,3)" in goals
    assert not [g for g in goals if g.startswith("have(drink,")]


def test_a_make_held_back_by_one_believed_need_is_tried_once_before_paying_for_it():
    run = AgentRun(AgentSpec(kind="walle"), "task", steps=50, seed=0)
    run.skills.begin_episode(1, 0)
    planner = run._proposer()
    assert "furnace" in planner.book.nearby["make(iron_pickaxe)"], "common sense: iron tools need a furnace too"
    ready = ["has(wood,1)", "has(coal,1)", "has(iron,1)", "has(health,9)", "near(table)", "near(grass)"]
    assert run._belief_probe(ready, planner) == "make(iron_pickaxe)"
    run._take_trial("make(iron_pickaxe)", ready, probe=True)
    assert run._belief_probe(ready, planner) != "make(iron_pickaxe)", "once per run"
    fresh = AgentRun(AgentSpec(kind="walle"), "task", steps=50, seed=0)
    fresh.skills.begin_episode(1, 0)
    far = [f for f in ready if f != "near(table)"]
    assert fresh._belief_probe(far, fresh._proposer()) != "make(iron_pickaxe)", "two things short: no probe"


def test_an_episode_goes_on_when_every_chosen_skill_takes_no_step(monkeypatch):
    from walle_asp.agents.mpc import MPC, Decision
    from walle_asp.envs.mars.state import facing_of

    run = AgentRun(AgentSpec(kind="prior"), "default", steps=40, seed=0)
    calls = []

    def decide(self, facts, unlocked, blocked, hurt=False):
        calls.append(1)
        assert len(calls) < 2000, "the episode stopped moving"
        return Decision(f"go_to({facing_of(run.env)})", "test: already facing it", 1)  # succeeds in no step

    monkeypatch.setattr(MPC, "decide", decide)
    result = run.episode(0)
    assert result.steps == 40 or result.died


def _due_retry_run(monkeypatch, goal):
    """A walle run whose richer retry of make(wood_sword) is due at every step, and whose proposer
    always chooses a zero-step go_to with ``goal``."""
    from walle_asp.agents.mpc import Decision
    from walle_asp.envs.mars.state import facing_of

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=30, seed=0)
    monkeypatch.setattr(AgentRun, "_stocking", lambda self, planner: ["make(wood_sword)"])
    monkeypatch.setattr(AgentRun, "_stock_targets", lambda self, action, planner: {"wood": 0})  # complete
    monkeypatch.setattr(MPC, "decide", lambda self, facts, unlocked, blocked, hurt=False: Decision(f"go_to({facing_of(run.env)})", goal, 1))
    return run


def test_a_retry_passed_over_for_survival_stays_due_and_one_made_is_booked(monkeypatch):
    run = _due_retry_run(monkeypatch, "survive: the night")
    run.episode(0)
    assert run.stock_rounds["make(wood_sword)"] == 0, "never made: nothing booked"
    assert "make(wood_sword)" not in run.richest_failure
    run = _due_retry_run(monkeypatch, "do(collect(wood))")
    run.episode(0)
    assert run.stock_rounds["make(wood_sword)"] >= 1, "made: booked"
    assert "make(wood_sword)" in run.tried


def test_a_material_learnt_to_be_needed_nearby_is_sought_never_placed():
    from walle_asp.agents.planner import Planner

    run = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)
    planner = run._proposer()
    assert isinstance(planner, Planner)
    planner.book.nearby["make(wood_pickaxe)"].add("coal")
    state = ["has(wood,3)", "has(health,9)", "near(table)", "near(grass)"]
    planner._blocked, planner._facts, planner._judged = set(), frozenset(state), {}
    step = planner._solve(View.of(state), "do(make(wood_pickaxe))", frozenset(), 0)
    assert (step.action, step.seek) == (EXPLORE, "coal")
    step = planner._solve(View.of(state + ["reachable(coal)"]), "do(make(wood_pickaxe))", frozenset(), 0)
    assert step.action == "go_to(coal)"


def test_a_night_in_the_shelter_is_judged_on_health_alone():
    rules = """\
% r_shelter_dries: a night in the shelter costs 4 drink (observed after 100% of successes)
may(r_shelter_dries,T,lost(drink,4)) :- occurs(T,shelter), not failed(T).
% r_sleep_hurts: sleeping costs 3 health
effect(r_sleep_hurts,T,lost(health,3)) :- occurs(T,sleep), not failed(T).
"""
    mpc = MPC(Scripted([]), WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1)
    facts = ["has(drink,4)", "has(health,9)", "night"]
    assert mpc.harm(facts, "shelter", "survive: the night") is None, "the hours cost the drink, whatever is done"
    assert mpc.harm(facts, "shelter", "do(place(table))") == "4 drink"
    assert mpc.harm(facts, "sleep", "survive: energy") == "3 health"
    night = Scripted(["shelter"])
    night.propose = lambda facts, unlocked, blocked=frozenset(), hurt=False: Step("shelter", 1.0, "survive: the night")
    assert MPC(night, WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1).decide(facts, set(), set()).action == "shelter"


def test_a_producer_turned_down_as_futile_is_no_longer_believed_in_this_episode():
    rules = """\
% r_stone_gives_diamond: collecting stone gives 1 diamond
effect(r_stone_gives_diamond,T,gained(diamond,1)) :- occurs(T,collect(stone)), not failed(T).
"""
    run = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)
    planner = run._proposer()
    mpc = MPC(planner, WorldModel([gate_text(rules, "r.lp")]), rounds=4, lookahead=1)
    facts = ["has(health,9)", "has(food,9)", "has(drink,9)", "has(energy,9)", "has(wood_pickaxe,1)", "has(wood,9)",
             "reachable(stone)", "reachable(tree)", "facing(grass)"]
    planner.achievements = ["collect_stone"]
    decision = mpc.decide(facts, set(), set())
    assert decision.feedback == ["collect(stone) is predicted to cost no gain of stone"]
    assert "collect(stone)" not in planner.book.produces["stone"]
    assert mpc.decide(facts, set(), set()).feedback == [], "not proposed again"


def test_a_skill_on_a_target_is_judged_where_it_will_face_the_target():
    rules = """\
% r_eat_unripe: only a ripe plant in front can be eaten
fails(r_eat_unripe,T) :- occurs(T,eat(plant)), not holds(T,facing(ripe_plant)).
"""
    model = WorldModel([gate_text(rules, "r.lp")])
    from walle_asp.agents.beliefs import RecipeBook

    eat = Scripted(["eat(plant)"])
    eat.book = RecipeBook()
    facts = ["has(food,2)", "has(health,9)", "facing(grass)", "reachable(ripe_plant)", "reachable(plant)"]
    decision = MPC(eat, model, rounds=3, lookahead=1).decide(facts, set(), set())
    assert (decision.action, decision.predicted_ok) == ("eat(plant)", True)
    unripe = [f for f in facts if f != "reachable(ripe_plant)"]
    assert MPC(eat, model, rounds=3, lookahead=1).decide(unripe, set(), set()).action == EXPLORE


def test_a_source_of_drink_that_only_ever_failed_is_tried_holding_what_it_was_never_tried_with():
    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    run.skills.begin_episode(1, 0)
    planner = run._proposer()
    dry = ["has(wood,2)", "has(health,9)", "has(drink,2)", "reachable(water)", "facing(grass)"]
    run._raise_richest("collect(water)", dry)
    run.ever_held |= {"wood", "sapling"}
    assert run._stock_targets("collect(water)", planner) == {"sapling": 1}, "not one more wood: what was never held"
    assert run._stock_for_retries(planner)["sapling"] == 1
    assert run._achievement_retry(dry, planner) is None, "no sapling in hand yet"
    held = dry + ["has(sapling,1)"]
    assert run._achievement_retry([f for f in held if f != "reachable(water)"], planner) is None, "no water in reach"
    assert run._achievement_retry(held, planner) == "collect(water)"
    assert run.richest_failure["collect(water)"]["sapling"] == 0, "chosen, not yet made"
    run._take_trial("collect(water)", held, probe=False)
    assert run.richest_failure["collect(water)"]["sapling"] == 1, "tried with it now"
    run._raise_richest("place(table)", dry)
    assert run._stock_targets("place(table)", planner) == {"wood": 4}, "a place or make: twice what was held"


def test_a_way_to_an_item_that_learning_refuted_leaves_the_planners_beliefs():
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    assert {"collect(water)", "drink(water)"} <= set(run._book().produces["drink"]), "common sense: water quenches"
    dry = [Transition(id=f"t{i}", before=["has(drink,3)", "facing(water)"], action="drink(water)", success=True, after=["has(drink,3)", "facing(water)"]) for i in range(4)]
    run._learn(dry)
    assert "drink(water)" in run._book().produces["drink"], "four drinks without a gain: perhaps a chance"
    run._learn([dry[0].model_copy(update={"id": "t4"})])
    book = run._book()
    assert "drink(water)" not in book.produces["drink"], "five: the model learnt that water gives none"
    assert "collect(water)" in book.produces["drink"], "another way, never refuted, stays"
    assert "collect(grass)" in book.produces["sapling"]
    common = AgentRun(AgentSpec(kind="prior"), "default", steps=50, seed=0)
    assert "drink(water)" in common._book().produces["drink"], "no learning: common sense stands"


def test_a_fight_to_defend_is_not_turned_down_for_the_health_it_costs():
    rules = """\
% r_zombie_fight_hurts: fighting a zombie costs 3 health
effect(r_zombie_fight_hurts,T,lost(health,3)) :- occurs(T,attack(zombie)), not failed(T).
"""
    mpc = MPC(Scripted([]), WorldModel([gate_text(rules, "r.lp")]), rounds=3, lookahead=1)
    facts = ["has(health,6)", "facing(zombie)"]
    assert mpc.harm(facts, "attack(zombie)", "do(attack(zombie))") == "3 health", "for the achievement: too dear"
    assert mpc.harm(facts, "attack(zombie)", "survive: defend") is None, "the zombie hits whatever is done"


class Defending(Scripted):
    def propose(self, facts, unlocked, blocked=frozenset(), hurt=False):
        step = super().propose(facts, unlocked, blocked, hurt)
        return Step(step.action, step.cost, "survive: defend") if step and step.action.startswith("attack(") else step


def test_a_fight_to_defend_is_turned_down_for_the_food_it_costs():
    assert _mpc([]).harm(FACTS, "attack(skeleton)", "survive: defend") == "6 food"
    mpc = MPC(Defending(["attack(skeleton)", "noop"]), WorldModel([gate_text(RULES, "r.lp")]), rounds=3, lookahead=1)
    decision = mpc.decide(FACTS, set(), set())
    assert decision.action == "noop"
    assert decision.feedback == ["attack(skeleton) is predicted to cost 6 food"]


def test_an_action_seen_once_to_give_what_it_is_not_believed_to_give_is_done_once_more():
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    planner = run._proposer()
    assert "collect(lava)" not in planner.book.produces["drink"], "common sense: lava cannot be collected"
    lava = Transition(id="t1", before=["has(drink,0)", "has(sapling,1)", "facing(lava)"], action="collect(lava)", success=True, after=["has(drink,2)", "has(sapling,1)", "facing(water)"])
    run._note_surprise(lava, planner)
    here = ["has(drink,0)", "has(sapling,1)", "reachable(lava)"]
    assert run._confirmations(here, set()) == ["collect(lava)"]
    assert run._confirmations(here, set(), ["drink"]) == ["collect(lava)"]
    assert run._confirmations(here, set(), ["food"]) == [], "it gave drink, not food"
    assert run._confirmations(["has(drink,0)"], set()) == [], "no lava in reach"
    assert run._confirmations(here, {"collect(lava)"}) == [], "blocked"
    water = Transition(id="t2", before=["has(drink,3)", "facing(water)"], action="collect(water)", success=True, after=["has(drink,4)", "facing(water)"])
    run._note_surprise(water, planner)
    assert "collect(water)" not in run.surprises, "believed: no surprise"
    run._note_surprise(lava.model_copy(update={"id": "t3"}), planner)
    assert run._confirmations(here, set()) == [], "seen twice: the learner has what it needs"


def test_what_learning_found_a_collect_leaves_reaches_the_planners_beliefs():
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    assert "lava" not in run._book().left_by, "common sense: no collect leaves lava"
    water = [Transition(id=f"t{i}", before=["has(drink,3)", "has(sapling,1)", "facing(water)"], action="collect(water)", success=True,
                        after=["has(drink,3)", "has(sapling,1)", "facing(lava)"]) for i in range(4)]
    run._learn(water)
    assert run._book().left_by["lava"] == {"collect(water)": 1.0}, "seen every time: the model's word replaces common sense's"
    common = AgentRun(AgentSpec(kind="prior"), "survival_task", steps=50, seed=0)
    assert "lava" not in common._book().left_by, "no learning: common sense stands"


def test_a_way_to_an_item_learning_found_joins_the_planners_beliefs_at_its_chance():
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "survival_task", steps=50, seed=0)
    assert "collect(lava)" not in run._book().produces["drink"], "common sense: lava is no drink"
    lava = [Transition(id=f"t{i}", before=[f"has(drink,{3 + i % 2})", "has(sapling,1)", "facing(lava)"], action="collect(lava)", success=True,
                       after=[f"has(drink,{5 + i % 2})", "has(sapling,1)", "facing(lava)"]) for i in range(4)]
    run._learn(lava)
    assert run._book().produces["drink"]["collect(lava)"] == (2, 1.0)
    assert run._book().produces["wood"] == run.prior_book.produces["wood"], "what common sense knows stays as it was"


def test_the_oracle_plans_with_what_the_worlds_true_rules_say_is_produced_and_left():
    oracle = AgentRun(AgentSpec(kind="oracle"), "survival_task", steps=50, seed=0)
    book = oracle._book()
    assert book.produces["drink"]["collect(lava)"][0] == 2
    assert book.left_by["lava"] == {"collect(water)": 0.9, "drink(water)": 0.9}, "true: water drunk leaves lava nine times in ten"
    assert book.produces["drink"]["collect(lava)"] == (2, 1.0), "certain but for a vital ticking in the same step"
    assert "lava" not in AgentRun(AgentSpec(kind="prior"), "survival_task", steps=50, seed=0)._book().left_by


def test_a_failure_common_sense_explains_by_what_was_lacking_is_not_put_to_a_richer_test():
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    planner = run._proposer()
    no_iron = ["has(coal,1)", "has(wood,2)", "has(health,9)", "near(table)", "near(furnace)", "facing(grass)"]
    run._note_outcome(Transition(id="t1", before=no_iron, action="make(iron_pickaxe)", success=False))
    assert "make(iron_pickaxe)" not in run.richest_failure
    assert run._stock_for_retries(planner) == {}, "more wood would still lack the iron"
    assert run._retry(no_iron + ["has(wood,5)"]) == []
    with_iron = no_iron + ["has(iron,1)"]
    run._note_outcome(Transition(id="t2", before=with_iron, action="make(iron_pickaxe)", success=False))
    assert run._stock_for_retries(planner) == {"coal": 2, "iron": 2, "wood": 4}, "a failure common sense cannot explain is"


def test_energy_from_sleep_is_no_surprise_to_confirm_and_a_drink_from_lava_is():
    from walle_asp.records import Transition

    run = AgentRun(AgentSpec(kind="walle"), "default", steps=50, seed=0)
    planner = run._proposer()
    run._note_surprise(Transition(id="t1", before=["has(energy,3)"], action="sleep", success=True, after=["has(energy,4)"]), planner)
    run._note_surprise(Transition(id="t2", before=["has(drink,3)", "facing(lava)"], action="collect(lava)", success=True, after=["has(drink,5)", "facing(lava)"]), planner)
    assert run.surprises == {"collect(lava)": (1, frozenset({"drink"}))}
    assert run._confirmations(["reachable(lava)", "reachable(grass)"], set()) == ["collect(lava)"]


def test_health_lost_to_thirst_does_not_make_a_harmless_cow_an_attacker(monkeypatch):
    """``survival``, eval seed 0: a player at drink 0 took the fall of its health for a bite and
    fought the cows beside it, eight steps a fight, until it died of thirst."""
    from test_mars_support import spawn, stage

    from walle_asp.agents import mpc as mpc_module

    run = AgentRun(AgentSpec(kind="walle"), "survival", steps=24, seed=0)
    begin = run.skills.begin_episode

    def staged(seed, index):
        begin(seed, index)
        stage(run.env, "grass", vitals=6)
        run.env.player.inventory["drink"] = 0
        run.env.player._recover = -15  # thirst takes a health point at the next step
        spawn(run.env, "cow", (2, 0))
        return run.skills.state()

    run.skills.begin_episode = staged
    seen = []
    decide = mpc_module.MPC.decide

    def recorded(self, facts, unlocked, blocked, hurt=False):
        decision = decide(self, facts, unlocked, blocked, hurt)
        seen.append((hurt, decision.goal, "has(drink,0)" in facts or not any(f.startswith("has(drink,") for f in facts)))
        return decision

    monkeypatch.setattr(mpc_module.MPC, "decide", recorded)
    run.episode(0)
    parched = [(hurt, goal) for hurt, goal, dry in seen if dry]
    assert len(parched) >= 2 and run.env.player.health < 6, "thirst cost health before a drink"
    assert not any(hurt for hurt, _ in parched)
    assert not any(goal == "survive: defend" for _, goal in parched)
    assert AgentRun._starving(["has(health,5)", "has(food,3)", "has(energy,2)"]), "no drink held: at 0"
    assert not AgentRun._starving(["has(health,5)", "has(food,3)", "has(drink,1)", "has(energy,2)"])
