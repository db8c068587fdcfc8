"""``walle-asp fmt FILE.lp ... [--check]``: rewrite rule files in the canonical form."""

from __future__ import annotations

import argparse
import sys

HELP = "rewrite rule files in the canonical form (--check: list the files that would change)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("files", nargs="+", metavar="FILE.lp")
    p.add_argument("--check", action="store_true", help="change nothing; exit 1 and list the files that would change")


def run(args: argparse.Namespace) -> int:
    from ..records import atomic_write_text
    from ..rulefile import format_text
    from ..solver import Source

    changed = []
    for path in args.files:
        source = Source.from_file(path)
        formatted = format_text(source.text, path)
        if formatted != source.text:
            changed.append(path)
            if not args.check:
                atomic_write_text(path, formatted)
    for path in changed:
        print(f"{'would reformat' if args.check else 'reformatted'} {path}")
    if args.check and changed:
        print(f"{len(changed)} file(s) would change", file=sys.stderr)
        return 1
    return 0
