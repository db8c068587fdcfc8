import json
import random

from walle_asp.records import write_transitions
from walle_asp.rulefile import load_rules

from test_align import PRIOR, episode


def test_learn_from_transitions_writes_rules_kg_and_report(cli, tmp_path, write):
    rng = random.Random(5)
    tr = tmp_path / "t.jsonl"
    write_transitions(tr, [t for e in range(3) for t in episode(rng, e)])
    prior = write("prior.lp", "\n".join(r.clause for r in PRIOR.rules) + "\n")
    out = tmp_path / "learnt" / "rules.lp"
    code, stdout, err = cli("learn", "--transitions", tr, "--prior", prior, "--out", out, "--no-progress")
    assert code == 0, err
    rules = load_rules(out)
    assert "r_place_table_lacks_diamond_2" in rules.ids() and "r_cs_table_wood" not in rules.ids()
    assert rules.header.learner == "walle-asp symbolic" and rules.header.source == (str(tr),)
    report = json.loads((tmp_path / "learnt" / "rules.report.json").read_text())
    assert [i["iteration"] for i in report["iterations"]] == [1, 2, 3]
    assert (tmp_path / "learnt" / "rules.graphml").exists()
    load_rules(tmp_path / "learnt" / "rules.kg.lp")
    assert "learned failure rules:" in stdout and "r_place_table_lacks_diamond_2" in stdout
    code, _, _ = cli("check", out, "--transitions", tr)
    assert code == 0


def test_learn_reports_the_rules_no_transition_it_learnt_from_tested(cli, tmp_path, write):
    rng = random.Random(5)
    tr = tmp_path / "t.jsonl"
    write_transitions(tr, [t for e in range(3) for t in episode(rng, e)])
    lava = "% r_cs_lava_never: lava cannot be collected\nfails(r_cs_lava_never, T) :- occurs(T, collect(lava)).\n"
    prior = write("prior.lp", "\n".join(r.clause for r in PRIOR.rules) + "\n" + lava)
    out = tmp_path / "rules.lp"
    code, stdout, err = cli("learn", "--transitions", tr, "--prior", prior, "--out", out, "--no-progress")
    assert code == 0, err
    report = json.loads((tmp_path / "rules.report.json").read_text())
    assert "r_cs_lava_never" in report["untested"], "no episode collected lava"
    assert "r_cs_pickaxe_table" not in report["untested"], "it fired on the pickaxes made away from a table"
    assert "untested: " in stdout and "r_cs_lava_never" in stdout.split("untested: ", 1)[1]
    code, stdout, _ = cli("learn", "--transitions", tr, "--prior", prior, "--out", tmp_path / "again.lp", "--no-progress", "--json")
    assert code == 0 and "r_cs_lava_never" in json.loads(stdout)["untested"]


def test_learn_a_mars_world_offline(cli, tmp_path):
    out = tmp_path / "task.lp"
    code, stdout, err = cli("learn", "--world", "task", "--episodes", "2", "--steps", "150", "--seed", "1", "--out", out, "--json")
    assert code == 0, err
    data = json.loads(stdout)
    assert len(data["iterations"]) == 2
    rules = load_rules(out)
    assert rules.header.world == "task"
    learnt = {r.id: r for r in rules.rules if not r.id.startswith("r_cs_")}
    # nobody wrote it down: in Mars's task world mining stone gives a diamond
    assert learnt["r_collect_stone_gains_diamond_1"].kind == "effect", sorted(learnt)


def test_learn_refuses_a_missing_transition_file(cli, tmp_path):
    code, _, err = cli("learn", "--transitions", tmp_path / "none.jsonl", "--out", tmp_path / "r.lp", "--no-progress")
    assert code == 2 and "none.jsonl: no such file" in err
    assert not (tmp_path / "r.lp").exists()


def test_learn_refuses_transition_files_that_share_an_id(cli, tmp_path):
    first, second = tmp_path / "a.jsonl", tmp_path / "b.jsonl"
    write_transitions(first, episode(random.Random(1), 0, 10))
    write_transitions(second, episode(random.Random(2), 0, 10))
    code, _, err = cli("learn", "--transitions", first, second, "--out", tmp_path / "r.lp", "--no-progress")
    assert code == 2 and f"{second}: transition id 'e0-t0' also appears in {first}" in err
    assert not (tmp_path / "r.lp").exists()


def test_kg_show_draws_a_rule_file(cli, tmp_path, write):
    rules = write("r.lp", "\n".join(r.clause for r in PRIOR.rules) + "\neffect(r_cost, T, lost(wood, 2)) :- occurs(T, place(table)), not failed(T).\n")
    code, out, err = cli("kg", "show", "--rules", rules, "--out", tmp_path / "kg.png")
    assert code == 0, err
    assert (tmp_path / "kg.png").exists() and "place(table) -consumes 2-> wood" in out


def test_learn_stops_before_any_work_when_the_llm_endpoint_is_unreachable(cli, tmp_path):
    out = tmp_path / "r.lp"
    code, _, err = cli("learn", "--world", "default", "--episodes", "1", "--llm", "openai/alias", "--llm-api-base", "http://127.0.0.1:9/v1", "--out", out, "--no-progress")
    assert code == 2 and "http://127.0.0.1:9/v1" in err
    assert not out.exists()


def test_learn_with_an_llm_prior_and_proposer(cli, tmp_path):
    from walle_asp.llm import fake

    def answer(messages):
        text = messages[-1]["content"]
        if "Action:" in text:
            return "Yes, that will work."
        if "A table needs 2 diamonds" in text:
            return "fails(r_llm_table, T) :- occurs(T, place(table)), count(T, diamond, N), N < 2."
        return "- A table needs 2 diamonds."

    script = fake.script("learn-cli", [answer] * 2000)
    rng = random.Random(5)
    tr = tmp_path / "t.jsonl"
    write_transitions(tr, [t for e in range(2) for t in episode(rng, e, 30)])
    out = tmp_path / "llm.lp"
    code, stdout, err = cli("learn", "--transitions", tr, "--llm", script.model, "--llm-prior", "--llm-cache", "off", "--out", out, "--json")
    assert code == 0, err
    report = json.loads(stdout)
    first = report["iterations"][0]
    assert first["prior_mispredicted_new"] == sum(1 for t in episode(random.Random(5), 0, 30) if not t.success)
    assert first["llm_proposals"] >= 1 and first["llm_valid"] >= 1
    ids = load_rules(out).ids()
    assert "r_place_table_lacks_diamond_2" in ids or "r_llm_table" in ids
    assert any("Action:" in r[-1]["content"] for r in script.requests)


def test_llm_prior_needs_a_model(cli, tmp_path):
    code, _, err = cli("learn", "--world", "default", "--llm-prior", "--out", tmp_path / "r.lp", "--no-progress")
    assert code == 2 and "--llm-prior needs --llm MODEL" in err


def test_learning_a_world_learns_from_what_explore_records_with_the_same_arguments():
    from walle_asp.envs.mars.explore import explore
    from walle_asp.envs.mars.world import load_world
    from walle_asp.learning import learn_world

    result = learn_world("task", episodes=2, steps=80, seed=3)
    explored = explore(load_world("task"), episodes=2, steps=80, seed=3)
    assert [t.id for t in result.buffer] == [t.id for t in explored]
    assert list(result.buffer) == explored, "the rule file's header names that explore command as its source"
