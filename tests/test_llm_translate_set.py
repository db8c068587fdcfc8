"""The translation benchmark: its fixture set, its measure of meaning, and its figures."""

from __future__ import annotations

import importlib.util
import json
from collections import defaultdict
from pathlib import Path

import pytest

from walle_asp.errors import BadInputError, RuleFileError
from walle_asp.llm import LLMConfig, fake, prompts
from walle_asp.llm.translation_set import clause_fire_set, load_translate_set, same_meaning

ROOT = Path(__file__).resolve().parent.parent
SET_PATH = ROOT / "tests" / "fixtures" / "llm" / "translate_set.json"
DATA = load_translate_set(SET_PATH)


def test_the_set_has_twenty_distinct_rules_none_among_the_examples():
    assert len(DATA.items) == 20 and len({i.id for i in DATA.items}) == 20
    shown = {text for text, _ in prompts.FEW_SHOT}
    assert not shown & {i.rule for i in DATA.items}


@pytest.mark.parametrize("item", DATA.items, ids=lambda i: i.id)
def test_each_reference_discriminates_on_the_pool(item):
    fired = clause_fire_set(item.reference, DATA.transitions)
    kinds = {f[0] for f in fired}
    assert len(kinds) == 1
    hit = {f[1] for f in fired}
    action = next(t.action for t in DATA.transitions if t.id in hit)
    same_action = {t.id for t in DATA.transitions if t.action == action}
    assert hit <= same_action
    if kinds == {"fail"}:
        assert same_action - hit, f"{item.id}: fires on every {action} transition, so it cannot tell conditions apart"


def test_no_two_references_mean_the_same():
    meanings = defaultdict(list)
    for item in DATA.items:
        meanings[clause_fire_set(item.reference, DATA.transitions)].append(item.id)
    assert [ids for ids in meanings.values() if len(ids) > 1] == []


def test_meaning_ignores_ids_and_spelling_but_not_thresholds():
    reference = "fails(r_ref, T) :- occurs(T, place(furnace)), count(T, stone, N), N < 3."
    assert same_meaning("fails(r_other, T) :- occurs(T, place(furnace)), count(T, stone, M), M <= 2.", reference, DATA.transitions)
    assert not same_meaning("fails(r_other, T) :- occurs(T, place(furnace)), count(T, stone, N), N < 2.", reference, DATA.transitions)
    assert not same_meaning("effect(r_other, T, lost(stone, 3)) :- occurs(T, place(furnace)), not failed(T).", reference, DATA.transitions)


def test_a_clause_that_fails_the_gate_cannot_be_scored():
    with pytest.raises(RuleFileError, match="syntax error"):
        clause_fire_set("fails(r_x, T) :- occurs(T, sleep) holds(T, night).", DATA.transitions)


def test_a_malformed_set_names_the_key(tmp_path):
    path = tmp_path / "set.json"
    path.write_text(json.dumps({"items": [{"id": "a", "rule": "x"}], "transitions": []}))
    with pytest.raises(BadInputError, match=r"set.json: key 'items.0.reference': Field required"):
        load_translate_set(path)


def _benchmark():
    spec = importlib.util.spec_from_file_location("llm_translate", ROOT / "benchmarks" / "llm_translate.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_benchmark_figures_through_the_fake_provider(tmp_path):
    first, second, third = DATA.items[:3]
    wrong_meaning = second.reference.replace("not holds", "holds")
    script = fake.script("bench", [f"ASP: {first.reference}", wrong_meaning, "I cannot do that."])
    config = LLMConfig(model=script.model, cache_mode="off", cache_dir=tmp_path)
    report = _benchmark().evaluate(config, SET_PATH, repair_attempts=0, limit=3)
    assert (report["rules"], report["passed_gate"], report["right_meaning"]) == (3, 2, 1)
    assert [r["right_meaning"] for r in report["items"]] == [True, False, False]
    assert report["items"][2]["problems"] == ["no ASP clause found; answer with one clause in the vocabulary, like the examples"]
    assert report["usage"]["requests"] == 3
