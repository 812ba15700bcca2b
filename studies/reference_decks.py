"""The paper's reference decks, rendered from the templates into liggghts_inputs/ (`make inputs`).

They let a reader see, without running anything, exactly what LIGGGHTS is given for the paper's
reference case: the dry bed (bed 0), the impact at V_in = 5 m/s on it (repeat 0), and the same impact
at w = 0.03 with its capillary block. tests/campaign/test_render.py fails when they drift from the templates.
"""

from __future__ import annotations

import sys
from pathlib import Path

from campaign.plan import make_plan
from campaign.render import bed_context, impact_context, render
from campaign.spec import load_sweep

SWEEP = Path(__file__).resolve().parent.parent / "sweeps" / "dun2022.yaml"
REFERENCE = {"in.bed": None, "in.impact": 0.0, "in.impact_w0.03": 0.03}
"""Deck file -> moisture of the reference impact (None: the bed deck)."""


def reference_decks() -> dict[str, str]:
    plan = make_plan(load_sweep(SWEEP))
    decks = {}
    for name, moisture in REFERENCE.items():
        run = next(r for r in plan.impacts
                   if r.incident_velocity == 5.0 and r.moisture == (moisture or 0.0) and r.repeat == 0)
        if moisture is None:
            decks[name] = render("bed.in.j2", bed_context(**run.bed.deck_inputs()))
        else:
            decks[name] = render("impact.in.j2", impact_context(**run.deck_inputs()))
    return decks


def main(argv: list[str]) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m studies.reference_decks", description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", type=Path, default=Path("liggghts_inputs"),
                        help="folder for in.bed, in.impact and in.impact_w0.03 (default: liggghts_inputs)")
    out = parser.parse_args(argv).out
    out.mkdir(parents=True, exist_ok=True)
    for name, text in reference_decks().items():
        (out / name).write_text(text)
        print(f"wrote {out / name}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
