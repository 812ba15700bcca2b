"""The run order on constructed schedules (durations given): longest chain first against the order
before (beds first, then the plan's), by makespan and idle core-seconds."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from campaign.executors.local import _Schedule
from campaign.executors.ordering import PRIOR_S, estimates, longest_first, plan_order, simulate, work_kind


def run(id_: str, kind: str, needs=None, seconds: float = 1.0, moisture: float = 0.0):
    return SimpleNamespace(id=id_, kind=kind, needs=needs, parent=needs if kind == "bed" else None,
                           seconds=seconds, point={"liquid": {"moisture": moisture}})


def seconds(r) -> float:
    return r.seconds


def long_bed_last():
    """Three short beds listed first (10 s, two 5 s impacts each), a long one last (100 s, two impacts)."""
    runs = []
    for name, length in (("b1", 10), ("b2", 10), ("b3", 10), ("long", 100)):
        bed = run(name, "bed", seconds=length)
        runs += [bed, run(f"{name} i1", "impact", bed, 5), run(f"{name} i2", "impact", bed, 5)]
    return sorted(runs, key=lambda r: r.kind != "bed")  # the plan lists beds, then impacts


def test_the_long_bed_starts_first_and_the_campaign_is_shorter():
    runs = long_bed_last()
    new = simulate(runs, seconds, 2, longest_first(runs, seconds))
    old = simulate(runs, seconds, 2, plan_order(runs))
    assert new.starts["long"] == 0.0 and old.starts["long"] == 10.0
    # work 170 s on 2 slots; old: the long bed ends at 110, its impacts at 115; new: at 100 and 105
    assert (new.makespan_s, old.makespan_s) == (105.0, 115.0)
    assert (new.idle_core_s, old.idle_core_s) == (40.0, 60.0)


def test_impacts_of_a_ready_bed_go_before_a_bed_whose_chain_is_shorter():
    long_bed, short_bed = run("long", "bed", seconds=20), run("short", "bed", seconds=2)
    runs = [short_bed, long_bed, *[run(f"i{k}", "impact", long_bed, 6) for k in range(4)]]
    new = simulate(runs, seconds, 2, longest_first(runs, seconds))
    old = simulate(runs, seconds, 2, plan_order(runs))
    assert new.makespan_s <= old.makespan_s
    key = longest_first(runs, seconds)
    assert key(runs[2]) < key(short_bed)  # an impact (6 s to go) before the 2 s bed


def test_one_slot_makes_every_order_equally_long():
    runs = long_bed_last()
    one = [simulate(runs, seconds, 1, k).makespan_s for k in (longest_first(runs, seconds), plan_order(runs))]
    assert one == [170.0, 170.0]


def test_the_kinds_of_work_and_their_estimates():
    dry = run("dry", "bed", seconds=160)
    relaxed, wet = run("relaxed", "bed", dry), run("wet", "bed", dry, moisture=0.03)
    assert [work_kind(r) for r in (dry, relaxed, wet, run("i", "impact", dry))] == ["drop", "relax", "wet", "impact"]
    got = estimates([(dry, {"wall_time_s": 100.0}), (wet, {"wall_time_s": 9.0, "from_store": {}})])
    assert got["drop"] == 100.0 and got["wet"] == PRIOR_S["wet"]  # a bed from the store ran elsewhere


@pytest.mark.parametrize("measured", [None, {"drop": 1.0, "relax": 1.0, "wet": 1.0, "impact": 50.0}])
def test_the_local_schedule_follows_the_estimates(measured):
    bed = run("bed", "bed")
    other = run("other", "bed")
    schedule = _Schedule.of([bed, other, run("i", "impact", bed)], measured)
    schedule.ready.extend(schedule.waiting.pop("bed"))
    schedule.ready.remove(bed)
    # with the priors a bed's drop (160 s) outranks an impact (4.4 s); impacts measured at 50 s outrank it
    assert schedule.next_ready().id == ("other" if measured is None else "i")
