"""Put a generated file into a hand-written one between two markers, so that a README shows a table
the tool wrote (the faithful study's headline, `make faithful-tables`) and never a hand copy of it.

    python scripts/splice_block.py README.md convergence_faithful docs/results/convergence_faithful_summary.md

replaces what lies between `<!-- begin convergence_faithful -->` and `<!-- end convergence_faithful -->`
in README.md with the file's text. Either marker missing, or found twice, is an error that names it:
the block is never appended somewhere the author did not choose.
"""

from __future__ import annotations

import sys
from pathlib import Path


def splice(text: str, name: str, block: str) -> str:
    begin, end = f"<!-- begin {name} -->", f"<!-- end {name} -->"
    for marker in (begin, end):
        if text.count(marker) != 1:
            raise ValueError(f"{marker!r} must occur once, found {text.count(marker)} times")
    if text.index(end) < text.index(begin):
        raise ValueError(f"{end!r} comes before {begin!r}")
    head, rest = text.split(begin)
    _, tail = rest.split(end)
    return f"{head}{begin}\n{block.strip()}\n{end}{tail}"


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print("usage: python scripts/splice_block.py TARGET NAME SOURCE", file=sys.stderr)
        return 2
    target, name, source = Path(argv[0]), argv[1], Path(argv[2])
    try:
        target.write_text(splice(target.read_text(), name, source.read_text()))
    except ValueError as err:
        print(f"splice_block: {target}: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
