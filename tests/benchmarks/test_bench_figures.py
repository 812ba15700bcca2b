"""benchmarks.run's pure parts: which finished impacts count as the faithful rung, and the projections."""

from __future__ import annotations

import json
from types import SimpleNamespace

import pytest

from benchmarks import run as bench


def point(policy="paper", fraction=0.1, depth=None, distance=None, flight="simulated", count=5000):
    return {"numerics": {"stiffness_policy": policy, "timestep_fraction": fraction},
            "shortcuts": {"frozen_depth_diameters": depth, "frozen_distance_diameters": distance, "flight": flight},
            "grains": {"count": count}}


def write_run(root, workspace, run_id, pt, state="done", cpu=1200.0, wall=2600.0):
    d = root / workspace / "impacts" / run_id
    d.mkdir(parents=True)
    (d / "statepoint.json").write_text(json.dumps({"point": pt}))
    (d / "status.json").write_text(json.dumps({"state": state, "cpu_time_s": cpu, "wall_time_s": wall}))


@pytest.mark.parametrize("changed", [dict(policy="max_overlap"), dict(fraction=0.2), dict(depth=20.0),
                                     dict(distance=25.0), dict(flight="closed_form"), dict(count=600)])
def test_any_shortcut_makes_a_rung_unfaithful(changed):
    assert bench.is_faithful(point())
    assert not bench.is_faithful(point(**changed))


def test_the_measured_faithful_cost_is_the_cpu_time_of_finished_faithful_impacts(tmp_path):
    write_run(tmp_path, "convergence_faithful", "a", point(), cpu=1200.0, wall=2600.0)
    write_run(tmp_path, "convergence_faithful", "b", point(), cpu=1300.0, wall=2800.0)
    write_run(tmp_path, "convergence_faithful", "c", point(), state="failed", cpu=5.0, wall=5.0)
    write_run(tmp_path, "convergence_faithful", "d", point(policy="max_overlap"), cpu=10.0, wall=20.0)
    write_run(tmp_path, "convergence", "e", point(), cpu=1100.0, wall=1150.0)
    (tmp_path / "convergence" / "impacts" / "broken").mkdir()
    (tmp_path / "convergence" / "impacts" / "broken" / "status.json").write_text("{not json")
    found = bench.measured_faithful(tmp_path)
    assert found == {"impacts": 3, "cpu_s_mean": pytest.approx(1200.0), "wall_s_mean_shared": pytest.approx(2183.333333),
                     "workspaces": ["convergence", "convergence_faithful"]}
    seconds, source = bench.faithful_wall_s(1e6, tmp_path)
    assert seconds == pytest.approx(1200.0) and source.startswith("measured: mean CPU time of 3 faithful impacts")


def test_without_a_measured_faithful_impact_its_cost_is_projected_from_the_throughput(tmp_path):
    slow, _ = bench.faithful_wall_s(1e6, tmp_path)
    fast, source = bench.faithful_wall_s(2e6, tmp_path)
    assert source.startswith("projected") and slow == pytest.approx(2 * fast)
    # 0.05 s at dt = t_c/10 of the 70 GPa spring is several hundred thousand steps of 5001 atoms
    assert 1e9 < slow * 1e6 < 1e10


def test_each_bed_is_costed_by_what_it_does():
    drop = SimpleNamespace(point={"liquid": {"moisture": 0.0}}, parent=None)
    relax = SimpleNamespace(point={"liquid": {"moisture": 0.0}}, parent=drop)
    wet = SimpleNamespace(point={"liquid": {"moisture": 0.01}}, parent=relax)
    assert [bench.bed_role(b) for b in (drop, relax, wet)] == ["drop", "relax", "wet"]


def test_projected_campaign_spreads_the_work_over_the_cores_and_is_bounded_by_a_bed_chain():
    beds = []
    for _ in range(2):  # two seeds: drop, relax, two wet beds each
        drop = SimpleNamespace(point={"liquid": {"moisture": 0.0}}, parent=None)
        relax = SimpleNamespace(point={"liquid": {"moisture": 0.0}}, parent=drop)
        beds += [drop, relax] + [SimpleNamespace(point={"liquid": {"moisture": w}}, parent=relax) for w in (0.01, 0.03)]
    impacts = [SimpleNamespace(moisture=w) for w in (0, 0, 0.01, 0.01, 0.03, 0.03)]
    plan = SimpleNamespace(beds=beds, impacts=impacts)
    measured = {"drop": {"wall_time_s": 100.0}, "relax": {"wall_time_s": 50.0}, "wet": {"wall_time_s": 20.0}}
    costs = {"dry": {"wall_time_s": 10.0}, "wet": {"wall_time_s": 15.0}}
    # work: 2 x (100 + 50 + 2 x 20) + 2 x 10 + 4 x 15 = 380 + 80 = 460 s
    assert bench.projected_campaign_s(plan, measured, costs, jobs=2) == pytest.approx(230.0)
    assert bench.projected_campaign_s(plan, measured, costs, jobs=8) == pytest.approx(170.0)  # one chain


class _Stat:
    """A /proc/stat that moves on between two reads: 100 jiffies pass, 25 of them idle."""

    def __init__(self):
        self.reads = ["cpu  100 0 50 800 50 0 0 0 0 0\ncpu0 ...\n", "cpu  150 0 70 820 55 0 0 5 0 0\ncpu0 ...\n"]

    def read_text(self):
        return self.reads.pop(0)


def test_busy_fraction_is_the_non_idle_share_of_the_jiffies_between_two_reads():
    assert bench._cpu_times("cpu  1 2 3 4 5 6 7 8 9 10\n") == (4 + 5, 36)
    # 100 jiffies pass (50 user, 20 system, 20 idle, 5 iowait, 5 steal): 25 idle or waiting
    assert bench.busy_fraction(0.0, _Stat()) == pytest.approx(0.75)


def test_busy_fraction_is_unknown_without_proc_stat(tmp_path):
    assert bench.busy_fraction(0.0, tmp_path / "no-such-file") is None
