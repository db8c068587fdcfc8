"""Reading models' free text: clauses, natural-language rules, yes or no."""

from __future__ import annotations

import pytest

from walle_asp.llm.answers import extract_clauses, extract_rule_lines, parse_yes_no

CLAUSE = "fails(r_a, T) :- occurs(T, place(table)), count(T, wood, N), N < 3."
WRAPPED = "fails(r_a, T) :- occurs(T, place(table)),\n    count(T, wood, N), N < 3."


@pytest.mark.parametrize(
    "answer",
    [
        CLAUSE,
        f"ASP: {CLAUSE}",
        f"Sure! Here it is:\n```asp\n{WRAPPED}\n```\nThis means you need 3 wood.",
        f"```prolog\n% the table rule\n{CLAUSE}\n```",
        f"The rule is `{CLAUSE}` as asked.",
        f"{CLAUSE} This rule says that a table needs three wood.",
    ],
)
def test_one_clause_is_found_in_prose_and_fences(answer):
    assert extract_clauses(answer) == [CLAUSE]


def test_several_clauses_keep_their_order_and_drop_repeats():
    effect = "effect(r_b, T, lost(wood, 3)) :- occurs(T, place(table)), not failed(T)."
    assert extract_clauses(f"{CLAUSE}\n{effect}\n{CLAUSE}") == [CLAUSE, effect]


def test_intervals_and_strings_do_not_end_a_clause():
    text = 'fails(r_a, T) :- occurs(T, x), N = 1..3, count(T, a, N), holds(T, said("a. b")).'
    assert extract_clauses(text) == [text]


def test_a_clause_missing_its_final_dot_gets_one():
    assert extract_clauses("fails(r_a, T) :- occurs(T, sleep)") == ["fails(r_a, T) :- occurs(T, sleep)."]


def test_statements_without_our_heads_are_kept_for_the_gate_to_judge():
    assert extract_clauses("rule: fail(T) :- occurs(T, sleep). Done.") == ["fail(T) :- occurs(T, sleep)."]


def test_directives_are_kept_for_the_gate_to_refuse():
    clauses = extract_clauses('#include "/etc/passwd".\n' + CLAUSE)
    assert clauses == ['#include "/etc/passwd".', CLAUSE]


@pytest.mark.parametrize("answer", ["", "!!! ### ???", "I do not know.", "Tables are nice. Wood is brown."])
def test_no_clause_in_garbage(answer):
    assert extract_clauses(answer) == []


def test_rule_lines_from_lists_with_markup():
    answer = "Here are the rules:\n1. **Placing a table** fails without 3 wood.\n2) Collecting stone needs a pickaxe.\n- ok\n* Sleeping fails near zombies."
    assert extract_rule_lines(answer, 5) == ["Placing a table fails without 3 wood.", "Collecting stone needs a pickaxe.", "Sleeping fails near zombies."]
    assert extract_rule_lines(answer, 2) == ["Placing a table fails without 3 wood.", "Collecting stone needs a pickaxe."]


def test_rule_lines_without_a_list_are_the_lines():
    assert extract_rule_lines("Placing a table needs three wood.\n\nRules:\n", 5) == ["Placing a table needs three wood."]


def test_rule_lines_ignore_code():
    assert extract_rule_lines(f"```asp\n{CLAUSE}\n```\n- Tables need three wood.", 5) == ["Tables need three wood."]


@pytest.mark.parametrize(
    ("answer", "verdict"),
    [
        ("Yes.", True),
        ("yes, it will work", True),
        ("The action will succeed.", True),
        ("No, it will fail.", False),
        ("Answer: **No**", False),
        ("It fails because you lack wood.", False),
        ("I think it won't work", False),
        ("It cannot be done.", False),
        ("hmm", None),
        ("", None),
    ],
)
def test_yes_or_no(answer, verdict):
    assert parse_yes_no(answer) is verdict
