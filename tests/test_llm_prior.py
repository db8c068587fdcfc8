"""The LLM prior: yes/no outcome predictions from the text observation, through litellm."""

from __future__ import annotations

from walle_asp.llm import LLMConfig, predict_outcomes
from walle_asp.llm import fake
from walle_asp.records import Transition

SEEN = Transition(id="a", before=["has(wood,1)"], action="place(table)", success=False, observation="You see a tree. You have 1 wood.")
BARE = Transition(id="b", before=["has(wood,5)", "near(tree)"], action="place(table)", success=True)
ODD = Transition(id="c", before=[], action="sleep", success=True)


def test_predictions_follow_the_answers(tmp_path):
    script = fake.script("prior", ["No, you need more wood.", "Yes.", "Hard to say."])
    predictions = predict_outcomes([SEEN, BARE, ODD], LLMConfig(model=script.model, cache_mode="off", cache_dir=tmp_path))
    assert [(p.transition, p.success, p.parsed) for p in predictions] == [("a", False, True), ("b", True, True), ("c", True, False)]
    first, second, _ = (r[-1]["content"] for r in script.requests)
    assert "You see a tree. You have 1 wood." in first and "Action: place(table)" in first
    assert "You have: has(wood,5), near(tree)" in second


def test_predictions_are_cached(tmp_path):
    script = fake.script("prior-cached", ["No."])
    config = LLMConfig(model=script.model, cache_mode="readwrite", cache_dir=tmp_path)
    predict_outcomes([SEEN], config)
    fake.script("prior-cached", [])
    again = predict_outcomes([SEEN], LLMConfig(model=script.model, cache_mode="replay", cache_dir=tmp_path))
    assert again[0].success is False and again[0].answer == "No."
