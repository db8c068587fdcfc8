import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from walle_asp.errors import BadInputError, RecordError
from walle_asp.facts import transition_facts, transitions_from_symbols
from walle_asp.records import Transition, read_transitions, write_transitions
from walle_asp.solver import solve

LINE = {"id": "s1-e0-t17", "before": ["near(table)", "has(wood, 1)"], "action": "make(wood_pickaxe)", "success": True, "after": ["has(wood_pickaxe,1)"], "feedback": "I made wood_pickaxe. ", "episode": 0}


def test_transition_canonical_and_sorted():
    t = Transition(**LINE)
    assert t.before == ("has(wood,1)", "near(table)")
    assert t.action == "make(wood_pickaxe)"
    assert t.action_name == "make"


def test_extra_keys_are_kept_and_written_back(tmp_path):
    line = dict(LINE, observation_text="You see a tree.", custom=3)
    t = Transition(**line)
    assert t.extra == {"observation_text": "You see a tree.", "custom": 3}
    path = tmp_path / "t.jsonl"
    write_transitions(path, [t])
    data = json.loads(path.read_text())
    assert data["custom"] == 3 and data["observation_text"] == "You see a tree."
    assert read_transitions(path) == [t]


def test_bad_line_names_file_line_and_field(write):
    good = json.dumps(LINE)
    bad = json.dumps(dict(LINE, id="x2", success="maybe"))
    path = write("run.jsonl", good + "\n" + bad + "\n")
    with pytest.raises(RecordError) as err:
        read_transitions(path)
    assert f"{path}:2:" in str(err.value)
    assert "field 'success'" in str(err.value)


def test_bad_fact_names_field(write):
    path = write("run.jsonl", json.dumps(dict(LINE, before=["has(wood,"])) + "\n")
    with pytest.raises(RecordError) as err:
        read_transitions(path)
    assert f"{path}:1:" in str(err.value) and "field 'before" in str(err.value)
    assert "expected a ground ASP term" in str(err.value)


def test_invalid_json_and_missing_field(write):
    path = write("a.jsonl", '{"id": "a", \n')
    with pytest.raises(RecordError, match=r"a\.jsonl:1: invalid JSON"):
        read_transitions(path)
    path = write("b.jsonl", json.dumps({"id": "a", "before": [], "success": True}) + "\n")
    with pytest.raises(RecordError, match=r"b\.jsonl:1: field 'action': Field required"):
        read_transitions(path)


def test_duplicate_id_and_missing_file(write, tmp_path):
    path = write("d.jsonl", json.dumps(LINE) + "\n" + json.dumps(LINE) + "\n")
    with pytest.raises(RecordError, match="duplicate transition id 's1-e0-t17' \\(first on line 1\\)"):
        read_transitions(path)
    with pytest.raises(BadInputError, match="no such file"):
        read_transitions(tmp_path / "missing.jsonl")


def test_write_is_atomic(tmp_path, monkeypatch):
    path = tmp_path / "out.jsonl"
    path.write_text("old\n")

    class Boom(Exception):
        pass

    def bad_json(self):
        raise Boom()

    monkeypatch.setattr(Transition, "to_json", bad_json)
    with pytest.raises(Boom):
        write_transitions(path, [Transition(**LINE)])
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.jsonl"]


names = st.sampled_from(["wood", "stone", "table", "grass", "iron_pickaxe"])
facts = st.one_of(
    st.builds(lambda i, n: f"has({i},{n})", names, st.integers(1, 9)),
    st.builds(lambda m: f"near({m})", names),
    st.builds(lambda m: f"facing({m})", names),
    st.just("sleeping"),
)
transitions = st.builds(
    lambda i, before, action, success, after: Transition(id=f"t{i}", before=before, action=action, success=success, after=after),
    st.integers(0, 10_000),
    st.lists(facts, max_size=6),
    st.builds(lambda a, m: f"{a}({m})", st.sampled_from(["collect", "place", "make"]), names),
    st.booleans(),
    st.lists(facts, max_size=6),
)


@settings(max_examples=60, deadline=None)
@given(st.lists(transitions, max_size=5, unique_by=lambda t: t.id))
def test_records_to_facts_to_records(ts):
    text = transition_facts(ts, outcome=True, after=True)
    model = solve([text]).model
    assert transitions_from_symbols(model) == sorted(ts, key=lambda t: t.id)


@settings(max_examples=40, deadline=None)
@given(st.lists(transitions, max_size=5, unique_by=lambda t: t.id))
def test_jsonl_round_trip(tmp_path_factory, ts):
    path = tmp_path_factory.mktemp("rt") / "t.jsonl"
    write_transitions(path, ts)
    assert read_transitions(path) == ts
