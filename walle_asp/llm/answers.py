"""Reading a model's free text: natural-language rules, ASP clauses, yes or no.

Models wrap what we asked for in prose, code fences, numbering and bold; these functions find it.
They only cut text: the clauses they return are still untrusted and go through the gate.
"""

from __future__ import annotations

import re

_FENCE = re.compile(r"```[A-Za-z0-9_+-]*[ \t]*\n?(.*?)(?:```|\Z)", re.S)
_RULE_HEAD = re.compile(r"\b(?:fails|effect|may)\s*\(")
_LIST_ITEM = re.compile(r"^\s*(?:[-*\u2022]|\d+\s*[.)]|rule\s*\d*\s*[:.)-])\s*(?P<text>.+?)\s*$", re.I)
_ANSWER = re.compile(r"\banswer\s*[:=]?\s*\**\s*(yes|no)\b")
_VERDICT = re.compile(r"\b(yes|no|not succeed|won'?t succeed|will not|won'?t|cannot|can'?t|unsuccessful|succeeds?|successful|success|fails?|failure|true|false)\b")
_POSITIVE = {"yes", "succeed", "succeeds", "successful", "success", "true"}


def _strip_comments(text: str) -> str:
    return re.sub(r"%[^\n]*", "", text)


def _statements(text: str) -> list[str]:
    """Cut ``text`` at each ``.`` that ends an ASP statement: outside parentheses and strings,
    not part of an interval ``..``, followed by white space or the end."""
    out: list[str] = []
    depth, start, in_string = 0, 0, False
    n = len(text)
    for i, ch in enumerate(text):
        if in_string:
            if ch == '"' and text[i - 1] != "\\":
                in_string = False
            continue
        if ch == '"':
            in_string = True
        elif ch == "(":
            depth += 1
        elif ch == ")":
            depth = max(0, depth - 1)
        elif ch == "." and depth == 0:
            before = text[i - 1] if i else ""
            after = text[i + 1] if i + 1 < n else ""
            if before != "." and after != "." and (after == "" or after.isspace()):
                out.append(text[start : i + 1])
                start = i + 1
    tail = text[start:].strip()
    if tail:
        out.append(tail)
    return out


def _without_prose_prefix(statement: str) -> str:
    """``rule: a(T) :- b(T).`` -> ``a(T) :- b(T).`` (a label before the head, ended by ``: ``)."""
    head = statement.split(":-", 1)[0]
    label_end = head.rfind(": ")
    return statement[label_end + 2 :] if label_end >= 0 else statement


def extract_clauses(text: str) -> list[str]:
    """The ASP clauses in a model's answer, in order, each on one line and ending with ``.``.

    Code fences are preferred when present. A statement counts when it holds a rule head
    (``fails(``, ``effect(``, ``may(``), taken from that head on, and so does a directive
    (``#script``...); failing that, statements with ``:-`` are returned, so that the gate can say
    what is wrong with them.
    """
    fenced = [block for block in _FENCE.findall(text) if block.strip()]
    body = "\n".join(fenced) if fenced else text
    body = _strip_comments(body).replace("`", "")
    statements = [" ".join(s.split()) for s in _statements(body)]
    found: list[str] = []
    for statement in statements:
        match = _RULE_HEAD.search(statement)
        if statement.startswith("#"):
            found.append(statement)  # a directive goes to the gate, which refuses it by name
        elif match:
            found.append(statement[match.start() :])
    if not found:
        found = [_without_prose_prefix(s) for s in statements if ":-" in s]
    clauses: list[str] = []
    for clause in found:
        clause = clause if clause.endswith(".") else clause + "."
        if clause not in clauses:
            clauses.append(clause)
    return clauses


def _clean_line(line: str) -> str:
    return re.sub(r"\*\*|__", "", line).strip().strip('"').strip()


def extract_rule_lines(text: str, limit: int) -> list[str]:
    """Up to ``limit`` natural-language rules: the list items of the answer, or else its lines."""
    lines = [_clean_line(l) for l in _strip_code(text).splitlines()]
    items = [m["text"] for l in lines if (m := _LIST_ITEM.match(l))]
    candidates = items if items else lines
    rules: list[str] = []
    for line in candidates:
        line = _clean_line(line)
        words = re.findall(r"[A-Za-z]{2,}", line)
        if len(words) < 3 or line.endswith(":") or len(line) > 400:
            continue
        if line not in rules:
            rules.append(line)
        if len(rules) == limit:
            break
    return rules


def _strip_code(text: str) -> str:
    return _FENCE.sub("", text)


def parse_yes_no(text: str) -> bool | None:
    """``True`` for a yes (the action succeeds), ``False`` for a no, ``None`` when neither is said."""
    lowered = text.lower()
    match = _ANSWER.search(lowered) or _VERDICT.search(lowered)
    if not match:
        return None
    return match.group(1) in _POSITIVE
