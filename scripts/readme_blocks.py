"""The README's generated blocks, so that no figure in it is a hand copy that drifts (`make docs` splices
them with scripts/splice_block.py; tests/test_docs.py fails while one is stale):

    python scripts/readme_blocks.py sweeps      # the shipped sweeps: beds, impacts, axes, what each is for
    python scripts/readme_blocks.py exit-codes  # the exit codes, from campaign/errors.py

The sweeps' counts are their plans' (campaign/plan.py), made without running anything.
"""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

README_SWEEPS = ("demo", "smoke", "incident_angle", "dun2022", "dun2022_disks", "bond_scan")
"""The sweeps the README names, in the order it names them."""


def sweeps_block(names: tuple[str, ...] = README_SWEEPS, folder: Path = ROOT / "sweeps") -> str:
    """A Markdown table: one row per sweep file, with its plan's beds, impacts and axes."""
    from campaign.plan import make_plan
    from campaign.spec import load_sweep

    lines = ["| sweep file | beds | impacts | axes | what it is |", "|---|---|---|---|---|"]
    for name in names:
        sweep = load_sweep(folder / f"{name}.yaml")
        plan = make_plan(sweep)
        axes = ", ".join(f"`{a}` ({n})" for a, n in plan_axes(plan))
        lines.append(f"| `sweeps/{name}.yaml` | {len(plan.beds)} | {len(plan.impacts)} | {axes} | "
                     f"{sweep.description} |")
    return "\n".join(lines) + "\n"


def plan_axes(plan) -> list[tuple[str, int]]:
    """The plan's axes with more than one value: (dotted name, values), as `campaign plan` heads them."""
    return [(name, len(values)) for name, values in plan.axes.items() if len(values) > 1]


def exit_codes_block() -> str:
    """A Markdown table of the exit codes every command uses."""
    from campaign.errors import EXIT_CODES

    lines = ["| exit code | meaning |", "|---|---|"]
    lines += [f"| {code} | {meaning} |" for code, meaning in EXIT_CODES.items()]
    return "\n".join(lines) + "\n"


BLOCKS = {"sweeps": sweeps_block, "exit-codes": exit_codes_block}


def main(argv: list[str]) -> int:
    if len(argv) != 1 or argv[0] not in BLOCKS:
        print(f"usage: python scripts/readme_blocks.py {{{','.join(BLOCKS)}}}", file=sys.stderr)
        return 2
    sys.stdout.write(BLOCKS[argv[0]]())
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main(sys.argv[1:]))
