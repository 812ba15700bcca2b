"""The progress display: each kind's ETA from its own mean, the running runs named with their step
fraction, the plain lines of a log, and the log reader behind the fractions. A constructed schedule with
a fake clock: no LIGGGHTS, no waiting."""

from __future__ import annotations

import io
import json
from types import SimpleNamespace

import pytest

from campaign.executors.display import PlainDisplay, block, plain_line
from campaign.executors.progress import Progress
from campaign.executors.stepping import current_step, step_fraction


class Clock:
    def __init__(self, t: float = 1000.0):
        self.t = t

    def __call__(self) -> float:
        return self.t


def run(id_: str, kind: str, v_in: float = 2.0, w: float = 0.0):
    settings = SimpleNamespace(impact=SimpleNamespace(incident_velocity_m_s=v_in),
                               liquid=SimpleNamespace(moisture=w))
    return SimpleNamespace(id=id_, kind=kind, settings=settings)


def schedule(fractions: dict[str, float] | None = None):
    """2 beds of 120 s, then 4 of 10 impacts done in 10 s each, 2 impacts running for 5 s, on 2 workers."""
    clock, fractions = Clock(), fractions or {}
    beds = [run(f"bed{i}aaaaaaaa", "bed") for i in range(2)]
    impacts = [run(f"imp{i}bbbbbbbb", "impact", v_in=2.0 + i, w=0.03) for i in range(10)]
    p = Progress(jobs=2, clock=clock, fraction_of=lambda r: fractions.get(r.id))
    p.plan(beds + impacts, beds + impacts)
    for bed in beds:
        p.began(bed)
        clock.t += 120
        p.ended(bed, True, 120.0)
    for imp in impacts[:4]:
        p.began(imp)
        clock.t += 10
        p.ended(imp, True, 10.0)
    p.began(impacts[4])
    p.began(impacts[5])
    clock.t += 5
    return p, clock


def test_each_kind_is_estimated_from_its_own_mean():
    p, _ = schedule()
    # 4 queued impacts x 10 s + 2 running impacts x (10 - 5) s, over 2 workers; the beds are finished
    assert p.eta_s() == pytest.approx((4 * 10 + 2 * 5) / 2)
    assert p.eta_s(("bed",)) == 0.0
    # one mean over beds and impacts (the old line) would have said (240 + 40) / 6 s per run
    assert p.mean_s("impact", p.running()) == pytest.approx(10.0)


def test_a_running_run_with_a_step_fraction_is_estimated_from_it():
    p, _ = schedule({"imp4bbbbbbbb": 0.25})  # 5 s for a quarter: 15 s still to go
    assert p.eta_s() == pytest.approx((4 * 10 + 15 + 5) / 2)


def test_no_estimate_before_a_run_of_the_kind_says_anything():
    clock = Clock()
    bed, imp = run("b" * 12, "bed"), run("i" * 12, "impact")
    p = Progress(jobs=2, clock=clock)
    p.plan([bed, imp], [bed, imp])
    p.began(bed)
    clock.t += 60
    assert p.eta_s() is None  # a settling bed has no planned end and no bed has finished
    p.ended(bed, True, 60.0)
    assert p.eta_s(("bed",)) == 0.0 and p.eta_s() is None  # impacts: no mean of their own yet


def test_the_longest_running_run_bounds_the_estimate():
    clock, fractions = Clock(), {"i" * 12: 0.1}
    imp = run("i" * 12, "impact")
    p = Progress(jobs=4, clock=clock, fraction_of=lambda r: fractions.get(r.id))
    p.plan([imp], [imp])
    p.began(imp)
    clock.t += 10
    assert p.eta_s() == pytest.approx(90.0)  # not 90 / 4: one run does not spread over workers


def test_the_block_names_each_running_run_with_its_fraction_or_age():
    p, _ = schedule({"imp4bbbbbbbb": 0.25})
    text = block(p)
    assert text.splitlines()[0] == ("runs 6/12 done (0 earlier), 0 failed, 2 running, elapsed 0:04:45, "
                                    "eta 0:00:30")
    assert "beds     2/2 done, 0 failed, 0 running, 0:02:00 per run, left 0:00:00" in text
    assert "impacts  4/10 done, 0 failed, 2 running, 10.0 s per run, left 0:00:30" in text
    assert "> impact imp4bbbb V_in 6 w 0.03: 25%, 0:00:05" in text
    assert "> impact imp5bbbb V_in 7 w 0.03: starting, 0:00:05" in text


def test_a_settling_bed_shows_its_age():
    clock = Clock()
    bed = run("cafe0123beef", "bed", w=0.03)
    p = Progress(clock=clock)
    p.plan([bed], [bed])
    p.began(bed)
    clock.t += 75
    assert "bed cafe0123 w 0.03: settling, 0:01:15" in plain_line(p)


def test_plain_mode_prints_one_line_at_start_on_the_timer_and_at_the_end():
    p, clock = schedule()
    out = io.StringIO()
    display = PlainDisplay(p, out, every_s=3600)  # the timer never fires within the test
    with display:
        clock.t += 1
    lines = out.getvalue().splitlines()
    assert len(lines) == 2 and "\r" not in out.getvalue() and "\x1b" not in out.getvalue()
    assert lines[0].startswith("runs 6/12 done (0 earlier), 0 failed, 2 running, elapsed 0:04:45")
    assert lines[1].startswith("runs 6/12 done (0 earlier), 0 failed, 2 running, elapsed 0:04:46")
    assert "; impacts 4/10 done" in lines[0] and "; running: impact imp4bbbb V_in 6 w 0.03: starting" in lines[0]


def test_plain_mode_repeats_on_its_timer():
    p, _ = schedule()
    out = io.StringIO()
    display = PlainDisplay(p, out, every_s=0.01)
    with display:
        while out.getvalue().count("\n") < 3:  # the timer's lines, however slow the machine
            display._stop.wait(0.01)
    assert out.getvalue().count("runs 6/12 done") >= 4


def test_the_step_is_read_from_the_last_thermo_line(tmp_path):
    log = tmp_path / "log.liggghts"
    log.write_text("LIGGGHTS (Version 3.8.0)\nStep Atoms\n       0      121\n    4000      121 \n"
                   "Loop time of 1.2 on 1 procs for 4000 steps with 121 atoms\n" + "x" * 5000 + "\n"
                   "Step c_surf\n    5000  0.0013\n    6000  0.0014\n")
    assert current_step(log) == 6000
    assert current_step(tmp_path / "missing") is None


def test_the_fraction_is_against_the_statepoints_planned_last_step(tmp_path):
    (tmp_path / "log.liggghts").write_text("Step c_surf\n 2500 0.001\n")
    assert step_fraction(tmp_path) is None  # no statepoint yet
    (tmp_path / "statepoint.json").write_text(json.dumps({"derived": {"steps": 10000}}))
    assert step_fraction(tmp_path) == pytest.approx(0.25)
    (tmp_path / "log.liggghts").write_text("Step c_surf\n 2000000 0.001\n")  # the restart's bed steps
    assert step_fraction(tmp_path) is None
    (tmp_path / "statepoint.json").write_text(json.dumps({"derived": {"timestep_s": 1e-6}}))  # a bed
    assert step_fraction(tmp_path) is None


def test_a_bed_is_estimated_from_its_own_work_drop_or_wetting():
    """A dun2022 drop takes minutes and a wetting seconds: after one of each has ended, the beds left
    are each estimated at their own work's mean, not at the mean of all beds."""
    clock = Clock()
    drops = [run(f"drop{i}aaaaaaa", "bed") for i in range(2)]
    wets = [run(f"wet{i}bbbbbbbb", "bed", w=0.03) for i in range(6)]
    work = {r.id: ("drop" if r in drops else "wet") for r in drops + wets}
    p = Progress(jobs=1, clock=clock, work_of=lambda r: work[r.id])
    p.plan(drops + wets, drops + wets)
    for bed, wall in ((drops[0], 300.0), (wets[0], 6.0)):
        p.began(bed)
        clock.t += wall
        p.ended(bed, True, wall)
    # left: one drop at 300 s and five wettings at 6 s; the beds' mean (153 s) would say 6 x 153 s
    assert p.eta_s(("bed",)) == pytest.approx(300.0 + 5 * 6.0)
    p.began(drops[1])
    clock.t += 100.0
    assert p.eta_s(("bed",)) == pytest.approx(200.0 + 5 * 6.0)  # the running drop: its work's mean less its age
