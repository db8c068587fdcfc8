"""The LLM proposer end to end through litellm (scripted fake provider) and the real gate."""

from __future__ import annotations

import pytest

from walle_asp.llm import LLMClient, LLMConfig, ProposeOptions, propose
from walle_asp.llm import fake
from walle_asp.records import Transition
from walle_asp.rulefile import gate_text

WRONG = [
    Transition(id="t1", before=["has(wood,2)", "near(tree)"], action="place(table)", success=False, feedback="You need more wood."),
]
RIGHT = [
    Transition(id="t2", before=["has(sapling,1)"], action="place(plant)", success=True),
    Transition(id="t3", before=["has(wood,3)", "near(tree)"], action="place(table)", success=True),
]
RULE = "- Placing a table fails when the player has fewer than 3 wood."
GOOD = "fails(r_table_three, T) :- occurs(T, place(table)), count(T, wood, N), N < 3."


def run(tmp_path, name, steps, *, rules="", repair_attempts=2):
    script = fake.script(name, steps)
    config = LLMConfig(model=script.model, cache_mode="off", cache_dir=tmp_path)
    client = LLMClient(config, sleep=lambda _s: None)
    batch = propose(WRONG, RIGHT, rules, config, client=client, options=ProposeOptions(repair_attempts=repair_attempts))
    return script, batch


def test_valid_translation_becomes_a_gated_candidate(tmp_path):
    script, batch = run(tmp_path, "valid", [f"Here you go:\n{RULE}\n", f"Sure!\n```asp\n{GOOD}\n```\nThis needs 3 wood."])
    assert [c.clause for c in batch.candidates] == ["fails(r_table_three,T) :- occurs(T,place(table)), count(T,wood,N), N < 3."]
    candidate = batch.candidates[0]
    assert candidate.gloss == RULE[2:] and candidate.kind == "fail" and candidate.attempts == 1
    assert (batch.proposals, batch.valid, batch.repaired, batch.rejected) == (1, 1, 0, 0)
    gate_text(candidate.clause, "again")
    assert batch.usage["requests"] == 2 and batch.usage["total_tokens"] > 0
    induce_prompt = script.requests[0][-1]["content"]
    assert "action: place(table); predicted: success; observed: FAILED; feedback: You need more wood." in induce_prompt
    # correct transitions with a mispredicted action come first
    assert induce_prompt.index("has(wood,3)") < induce_prompt.index("has(sapling,1)")
    translate_system = script.requests[1][0]["content"]
    assert "Actions in this game: place(plant), place(table)" in translate_system
    assert "Fluents in this game: near(tree)" in translate_system
    assert "Items counted with count(T, ITEM, N): sapling, wood" in translate_system
    assert script.requests[1][-1] == {"role": "user", "content": f"Rule: {RULE[2:]}"}


def test_garbage_induction_answer_gives_an_empty_batch(tmp_path):
    script, batch = run(tmp_path, "garbage", ["!!! ### ???"])
    assert batch.candidates == () and batch.proposals == 0 and batch.unusable_answers == 1
    assert len(script.requests) == 1


def test_echoed_transitions_are_not_rules(tmp_path):
    echo = "- state: has(wood,2), near(tree); action: place(table); observed: FAILED"
    script, batch = run(tmp_path, "echo", [echo])
    assert batch.proposals == 0 and len(script.requests) == 1


def test_invalid_asp_is_repaired_with_clingos_message(tmp_path):
    broken = "fails(r_table_three, T) :- occurs(T, place(table)), count(T, wood, N) N < 3."
    script, batch = run(tmp_path, "repaired", [RULE, broken, GOOD])
    assert (batch.valid, batch.repaired, batch.repair_requests) == (1, 1, 1)
    assert batch.candidates[0].attempts == 2
    repair = script.requests[2]
    assert repair[-2] == {"role": "assistant", "content": broken}
    assert "clingo rejected this clause" in repair[-1]["content"]
    assert "column 71: syntax error, unexpected <VARIABLE>" in repair[-1]["content"]


def test_answer_without_a_clause_is_sent_back(tmp_path):
    script, batch = run(tmp_path, "prose", [RULE, "I think the table needs more wood.", GOOD])
    assert batch.valid == 1 and batch.repaired == 1
    assert "no ASP clause found" in script.requests[2][-1]["content"]


def test_invalid_asp_never_repaired_gives_up_after_k(tmp_path):
    undefined = "fails(r_table_three, T) :- occurs(T, place(table)), wood(T)."
    script, batch = run(tmp_path, "hopeless", [RULE, undefined, undefined, undefined], repair_attempts=2)
    assert batch.candidates == () and (batch.proposals, batch.valid, batch.rejected, batch.repair_requests) == (1, 0, 1, 2)
    assert script.remaining == 0
    rejection = batch.rejections[0]
    assert rejection.answer == undefined
    assert any("atom used but defined nowhere: wood/1" in p for p in rejection.problems)


def test_script_directives_are_rejected_not_run(tmp_path):
    hostile = '#script (python)\nimport os\nos._exit(3)\n#end.\n' + GOOD
    script, batch = run(tmp_path, "hostile", [RULE, hostile, hostile], repair_attempts=1)
    assert batch.valid == 0 and batch.rejected == 1
    assert "'#script' is not allowed in a rule file (it would run code)" in script.requests[2][-1]["content"]


def test_reading_the_outcome_is_rejected(tmp_path):
    cheat = "fails(r_cheat, T) :- occurs(T, place(table)), outcome(T, fail)."
    script, batch = run(tmp_path, "cheat", [RULE, cheat], repair_attempts=0)
    assert batch.rejected == 1 and "must not read outcome/2" in batch.rejections[0].problems[0]


def test_helper_predicates_alone_are_not_candidates(tmp_path):
    helper = "short_of_wood(T) :- count(T, wood, N), N < 3."
    script, batch = run(tmp_path, "helper", [RULE, helper, GOOD])
    assert batch.repaired == 1 and "no helper predicates" in script.requests[2][-1]["content"]


def test_rule_ids_are_made_unique(tmp_path):
    current = "fails(r_table_three, T) :- occurs(T, place(table)), count(T, wood, N), N < 1."
    two_rules = f"{RULE}\n- Placing a table fails far from water."
    other = "fails(r_table_three, T) :- occurs(T, place(table)), not holds(T, near(water))."
    _, batch = run(tmp_path, "ids", [two_rules, GOOD, other], rules=current)
    ids = [c.rule_id for c in batch.candidates]
    assert len(set(ids)) == 2 and "r_table_three" not in ids
    assert all(i.startswith("r_table_three_") for i in ids)
    for c in batch.candidates:
        assert c.clause.startswith(f"fails({c.rule_id},T)")


def test_nothing_mispredicted_asks_nothing(tmp_path):
    script = fake.script("idle", [])
    config = LLMConfig(model=script.model, cache_mode="off", cache_dir=tmp_path)
    assert propose([], RIGHT, "", config).proposals == 0 and script.requests == []


def test_replayed_batch_is_identical(tmp_path):
    steps = [RULE, "fails(r_t, T) :- occurs(T, place(table)) count(T, wood, N), N < 3.", GOOD]
    script = fake.script("record", steps)
    config = LLMConfig(model=script.model, cache_mode="readwrite", cache_dir=tmp_path)
    first = propose(WRONG, RIGHT, "", config)
    replay = LLMConfig(model=script.model, cache_mode="replay", cache_dir=tmp_path)
    fake.script("record", [])
    second = propose(WRONG, RIGHT, "", replay)
    assert second.candidates == first.candidates and second.repaired == first.repaired == 1
    assert second.usage["cache_hits"] == 3 and second.usage["requests"] == 0


@pytest.mark.parametrize("mode", ["Raise"])
def test_rate_limited_induction_is_retried(tmp_path, mode):
    _, batch = run(tmp_path, "limited", [fake.Raise("RateLimitError"), RULE, GOOD])
    assert batch.valid == 1 and batch.usage["retries"] == 1
