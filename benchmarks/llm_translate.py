"""How well an LLM translates natural-language rules into ASP clauses of our vocabulary.

For each rule of a fixed set (tests/fixtures/llm/translate_set.json), the proposer's translation
step (with gate feedback for up to K repairs) is run through litellm. Reported: the share of rules
translated into a clause that passes the gate, and the share whose first such clause means the
right thing: clingo finds it firing exactly where the reference clause does on the set's
transitions.

    python benchmarks/llm_translate.py --local                       # the bundled SmolLM2, on 127.0.0.1
    python benchmarks/llm_translate.py --llm openai/gpt-4o-mini      # needs OPENAI_API_KEY
    python benchmarks/llm_translate.py --llm openai/ALIAS --api-base http://127.0.0.1:8080/v1 --json
"""

from __future__ import annotations

import sys
from pathlib import Path

# Run as a script, this folder comes first on sys.path, and its select.py would shadow the
# standard library's select module that httpx needs.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import argparse  # noqa: E402
import contextlib  # noqa: E402
import json  # noqa: E402
import logging  # noqa: E402
import time  # noqa: E402

from walle_asp.errors import WalleError  # noqa: E402
from walle_asp.llm import LLMClient, LLMConfig, ProposeOptions, translate_rule  # noqa: E402
from walle_asp.llm.server import LocalModelServer  # noqa: E402
from walle_asp.llm.translation_set import clause_fire_set, load_translate_set  # noqa: E402

DEFAULT_SET = Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "llm" / "translate_set.json"


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--llm", metavar="MODEL", help="litellm model string, e.g. openai/gpt-4o-mini")
    which.add_argument("--local", action="store_true", help="start the bundled SmolLM2 on llama.cpp's server and use it")
    parser.add_argument("--api-base", metavar="URL", help="endpoint of an OpenAI-compatible server")
    parser.add_argument("--set", type=Path, default=DEFAULT_SET, help="the translation set (JSON)")
    parser.add_argument("--repair-attempts", type=int, default=2, metavar="K")
    parser.add_argument("--max-tokens", type=int, default=160)
    parser.add_argument("--cache-mode", choices=("readwrite", "replay", "off"), default="off")
    parser.add_argument("--cache-dir", type=Path, default=Path(".walle-cache") / "llm")
    parser.add_argument("--limit", type=int, default=None, help="only the first N rules")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    return parser.parse_args(argv)


def evaluate(config: LLMConfig, set_path: Path, repair_attempts: int, limit: int | None) -> dict:
    data = load_translate_set(set_path)
    items = data.items[:limit] if limit else data.items
    client = LLMClient(config)
    client.preflight()
    options = ProposeOptions(repair_attempts=repair_attempts)
    rows = []
    started = time.perf_counter()
    for item in items:
        translation = translate_rule(item.rule, data.transitions, config, client=client, options=options)
        first = translation.candidates[0] if translation.candidates else None
        right = first is not None and clause_fire_set(first.clause, data.transitions) == clause_fire_set(item.reference, data.transitions, "<reference>")
        rows.append(
            {
                "id": item.id,
                "passed_gate": first is not None,
                "right_meaning": right,
                "attempts": translation.attempts,
                "clause": first.clause if first else None,
                "problems": list(translation.rejection.problems) if translation.rejection else [],
            }
        )
    seconds = time.perf_counter() - started
    n = len(rows)
    passed = sum(r["passed_gate"] for r in rows)
    return {
        "model": config.model,
        "rules": n,
        "passed_gate": passed,
        "right_meaning": sum(r["right_meaning"] for r in rows),
        "passed_gate_share": passed / n if n else None,
        "right_meaning_share": sum(r["right_meaning"] for r in rows) / n if n else None,
        "repaired": sum(1 for r in rows if r["passed_gate"] and r["attempts"] > 1),
        "repair_attempts": repair_attempts,
        "seconds": round(seconds, 1),
        "usage": client.usage.as_dict(),
        "items": rows,
    }


def print_text(report: dict) -> None:
    n = report["rules"]
    print(f"model {report['model']}: {n} rules, up to {report['repair_attempts']} repairs each")
    print(f"  passed the gate   {report['passed_gate']:3d}/{n}  ({report['passed_gate_share']:.0%})  ({report['repaired']} after a repair)")
    print(f"  right meaning     {report['right_meaning']:3d}/{n}  ({report['right_meaning_share']:.0%})")
    u = report["usage"]
    print(f"  {u['requests']} requests ({u['cache_hits']} cached), {u['prompt_tokens']} prompt + {u['completion_tokens']} completion tokens, {report['seconds']} s")
    for row in report["items"]:
        mark = "ok " if row["right_meaning"] else ("gate" if row["passed_gate"] else "--  ")
        detail = row["clause"] or (row["problems"][0] if row["problems"] else "")
        print(f"  {mark} {row['id']:<22} {detail}")


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    logging.basicConfig(level=logging.WARNING, stream=sys.stderr, format="%(levelname)s %(name)s: %(message)s")
    overrides = {"cache_mode": args.cache_mode, "cache_dir": args.cache_dir, "max_tokens": args.max_tokens}
    try:
        with LocalModelServer() if args.local else contextlib.nullcontext() as server:
            config = server.llm_config(**overrides) if server else LLMConfig(model=args.llm, api_base=args.api_base, **overrides)
            report = evaluate(config, args.set, args.repair_attempts, args.limit)
    except WalleError as exc:
        print(f"llm_translate: {exc}", file=sys.stderr)
        return exc.exit_code
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print_text(report)
    return 0


if __name__ == "__main__":
    sys.exit(main())
