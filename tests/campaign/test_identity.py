"""Run ids are frozen: a fixed sweep file must plan to the same bed and run ids in any fresh process.

A workspace keys every finished bed and impact by its id (the folder name). If a change to the schema,
its defaults, the normalisation or the hashing gives the same sweep other ids, every user's existing
workspace re-keys: `campaign run` no longer finds any finished run and redoes them all. So the ids of
tests/fixtures/frozen_ids.yaml (a copy of sweeps/smoke.yaml that is never edited) are written here as
literals, recorded once from the code, and each check plans the sweep in a fresh interpreter (nothing
cached in this one, and PYTHONHASHSEED varied), as a user's next `campaign run` would.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from ..conftest import ROOT

FROZEN_SWEEP = ROOT / "tests" / "fixtures" / "frozen_ids.yaml"

PLAN_IDS = """
import json, sys
from campaign.plan import make_plan
from campaign.spec import load_sweep
plan = make_plan(load_sweep(sys.argv[1]))
print(json.dumps({
    "beds": {b.id: {"parent": b.parent.id if b.parent else None, "seed": b.seed} for b in plan.beds},
    "impacts": {r.id: {"velocity_m_s": r.incident_velocity, "moisture": r.moisture, "repeat": r.repeat,
                       "case_id": r.case_id, "bed_id": r.bed.id, "seed": r.seed} for r in plan.impacts},
}, sort_keys=True))
"""

FROZEN_BEDS = {
    # bed id: the bed it is relaxed from (the wet bed is the dry bed wetted), its packing seed
    "2326461b976f4d60": {"parent": None, "seed": 1971116964},
    "71e20ba912544be4": {"parent": "2326461b976f4d60", "seed": 1971116964},
}

FROZEN_IMPACTS = {
    "fcbebd7e882ea508": {"velocity_m_s": 2.0, "moisture": 0.0, "repeat": 0, "case_id": "9fd5209f787181fc",
                         "bed_id": "2326461b976f4d60", "seed": 1953912795},
    "d66473122edc88e9": {"velocity_m_s": 2.0, "moisture": 0.03, "repeat": 0, "case_id": "d86ef177f30a3ac8",
                         "bed_id": "71e20ba912544be4", "seed": 1953912795},
    "1f5d39bec2a46d47": {"velocity_m_s": 4.0, "moisture": 0.0, "repeat": 0, "case_id": "4093c27cde98fbf2",
                         "bed_id": "2326461b976f4d60", "seed": 1953912795},
    "f3e6847e1bcfb872": {"velocity_m_s": 4.0, "moisture": 0.03, "repeat": 0, "case_id": "897116fbb2138d4b",
                         "bed_id": "71e20ba912544be4", "seed": 1953912795},
}

RE_KEYED = (
    "the run ids of the frozen sweep tests/fixtures/frozen_ids.yaml changed. A changed id means every "
    "user's existing workspace re-keys: `campaign run` finds none of its finished beds and impacts under "
    "the new ids and redoes them all (hours to days of LIGGGHTS), and the old folders are orphaned. If "
    "this change is intended, it needs a migration note (which ids change and how to carry a workspace "
    "over, e.g. a rename script from old to new ids) before these literals are updated; if not, restore "
    "what the id hashes (schema defaults, normalisation, campaign/identity.py, campaign/plan.py)."
)


def fresh_plan(hash_seed: str) -> dict:
    """The frozen sweep's ids and seeds, planned by a new interpreter with this PYTHONHASHSEED."""
    env = {**os.environ, "PYTHONHASHSEED": hash_seed}
    done = subprocess.run([sys.executable, "-c", PLAN_IDS, str(FROZEN_SWEEP)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture(scope="module")
def planned() -> dict:
    """The frozen sweep planned once by a fresh process without hash randomisation."""
    return fresh_plan("0")


def test_bed_and_impact_ids_of_the_frozen_sweep_never_change(planned):
    got = planned
    assert sorted(got["beds"]) == sorted(FROZEN_BEDS), f"{RE_KEYED}\nbed ids now: {sorted(got['beds'])}"
    assert sorted(got["impacts"]) == sorted(FROZEN_IMPACTS), f"{RE_KEYED}\nrun ids now: {sorted(got['impacts'])}"
    # which physical point and which bed each id stands for, and the case ids the tables group by
    for rid, frozen in FROZEN_IMPACTS.items():
        now = got["impacts"][rid]
        assert now["case_id"] == frozen["case_id"], f"{RE_KEYED}\n{rid}: case id {now['case_id']}"
        assert now["bed_id"] == frozen["bed_id"], f"{RE_KEYED}\n{rid}: now on bed {now['bed_id']}"
        assert (now["velocity_m_s"], now["moisture"], now["repeat"]) == (
            frozen["velocity_m_s"], frozen["moisture"], frozen["repeat"]), f"{RE_KEYED}\n{rid}: now {now}"
    for bid, frozen in FROZEN_BEDS.items():
        assert got["beds"][bid]["parent"] == frozen["parent"], f"{RE_KEYED}\nbed {bid}: {got['beds'][bid]}"


def test_seeds_under_the_frozen_ids_never_change(planned):
    # an unchanged id with a changed seed is worse than a re-key: a run redone under the old id (after a
    # crash, or with more repeats) would settle another packing or hit another point, silently
    got = planned
    for kind, frozen in (("beds", FROZEN_BEDS), ("impacts", FROZEN_IMPACTS)):
        seeds = {i: got[kind][i]["seed"] for i in frozen if i in got[kind]}
        assert seeds == {i: f["seed"] for i, f in frozen.items()}, (
            f"the seeds of {kind} of tests/fixtures/frozen_ids.yaml changed under unchanged ids: a run "
            "redone in an existing workspace would no longer reproduce the finished ones beside it; if "
            "intended, this needs a migration note (the finished runs must be redone)")


def test_ids_do_not_depend_on_the_hash_seed_of_the_process(planned):
    assert fresh_plan("4242") == planned, (
        "two fresh processes with different PYTHONHASHSEED planned different ids or seeds: something "
        "iterates a set or a str hash; every new process would re-key the workspace")


def test_campaign_plan_lists_the_frozen_run_ids():
    done = subprocess.run([sys.executable, "-m", "campaign.cli", "plan", str(FROZEN_SWEEP), "--format", "csv"],
                          cwd=ROOT, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONHASHSEED": "7"})
    assert done.returncode == 0, done.stderr
    header, *rows = done.stdout.strip().splitlines()
    cols = header.split(",")
    listed = {r.split(",")[cols.index("run_id")]: r.split(",")[cols.index("bed_id")] for r in rows}
    assert listed == {rid: f["bed_id"] for rid, f in FROZEN_IMPACTS.items()}, f"{RE_KEYED}\n`campaign plan`: {listed}"
