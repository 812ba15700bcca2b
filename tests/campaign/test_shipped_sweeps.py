"""Every sweep file the repository ships runs: the README's and the Makefile's commands name them, and a
change to a base sweep (dun2022.yaml) reaches every sweep that `extends:` it.

A derived sweep that turns a shortcut off must also turn off what refines it: when dun2022.yaml gained
the wet beds' own look, the six sweeps that null `sleep_after_impact_s` (the disks, the Bond scan and four
studies) were refused by `campaign run` until they nulled the wet look too. Only the whole file, its
`extends:` chain resolved, shows that; a test of each file's own fields does not.
"""

from __future__ import annotations

import pytest

from campaign.converge import make_study
from campaign.executors.base import preflight
from campaign.plan import make_plan
from campaign.spec import load_sweep

from ..conftest import SWEEPS

SHIPPED = sorted(SWEEPS.glob("*.yaml"))


@pytest.mark.parametrize("path", SHIPPED, ids=[p.name for p in SHIPPED])
def test_every_shipped_sweep_and_every_rung_of_it_can_run(path):
    sweep = load_sweep(path)  # the schema, extends: resolved
    plan = make_plan(sweep)
    assert plan.impacts and plan.beds
    preflight(plan)  # every point's numerics, as `campaign run` checks them before the first process
    if sweep.convergence is not None:
        study = make_study(sweep)
        assert study.rungs
        preflight(study.merged_plan())  # as `campaign converge` checks them


def test_the_sweeps_the_readme_runs_are_shipped():
    names = {p.name for p in SHIPPED}
    assert {"dun2022.yaml", "dun2022_disks.yaml", "bond_scan.yaml", "demo.yaml", "convergence.yaml",
            "convergence_faithful.yaml"} <= names
