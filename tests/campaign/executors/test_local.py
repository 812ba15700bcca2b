"""The local executor's order: beds first, then the plan's order, also for runs whose bed finishes late."""

from __future__ import annotations

from types import SimpleNamespace

from campaign.executors.local import _Schedule


def run(id_: str, kind: str, needs=None):
    return SimpleNamespace(id=id_, kind=kind, needs=needs)


def test_an_impact_released_late_by_its_bed_keeps_its_place_in_the_plan():
    dry, wet = run("dry", "bed"), run("wet", "bed")
    # a convergence study's order: repeat 1 on both beds before repeat 2
    plan = [dry, wet, run("dry r1", "impact", dry), run("wet r1", "impact", wet), run("dry r2", "impact", dry),
            run("dry r3", "impact", dry)]
    schedule = _Schedule.of(plan)
    assert [schedule.next_ready().id, schedule.next_ready().id] == ["dry", "wet"]
    schedule.ready.extend(schedule.waiting.pop("dry"))  # the dry bed is done first
    assert schedule.next_ready().id == "dry r1"
    schedule.ready.extend(schedule.waiting.pop("wet"))  # then the wet one, while dry r1 runs
    assert [schedule.next_ready().id for _ in range(3)] == ["wet r1", "dry r2", "dry r3"]


def test_beds_go_first_whatever_their_place():
    bed, late_bed = run("b", "bed"), run("late", "bed")
    schedule = _Schedule.of([bed, run("i", "impact", bed), late_bed])
    schedule.ready.extend(schedule.waiting.pop("b"))
    schedule.next_ready()  # b itself was taken first
    assert schedule.next_ready().id == "late"
