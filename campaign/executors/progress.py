"""What a campaign has done and how long the rest will take, counted per kind of run.

Beds take minutes and impacts seconds, so one mean over both says nothing: each kind keeps its own
counts and wall times, and its remaining work is its queued runs, each at the mean of its own work (a
bed's drop, relaxation or wetting: minutes against seconds) or else its kind's, plus what its running
runs still need (from their step fraction where the deck plans an end, else the mean less their age).
The estimate is that work spread over the workers, and never less than the longest running run still
needs. A kind with no finished run yet is estimated from its running runs' step fractions, or not at all
("?"): a guess from the other kind's mean is what made the old line say hours for minutes.

This module only counts and computes, with an injected clock and step reader, so a test can build a
schedule; executors/display.py shows it.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ..runs import Run

KINDS = ("bed", "impact")
MIN_FRACTION = 0.02
"""A running run's step fraction below this says too little to extrapolate its wall time from."""


@dataclass
class Tally:
    """One kind's counts in one invocation, and the wall seconds of its runs that ended here."""

    total: int = 0
    skipped: int = 0
    done: int = 0
    failed: int = 0
    walls: list[float] = field(default_factory=list)

    @property
    def mean_s(self) -> float | None:
        return sum(self.walls) / len(self.walls) if self.walls else None


@dataclass(frozen=True)
class Running:
    """One run in flight: what it is, when it started, how far it has got (None: no planned end)."""

    run: Run
    age_s: float
    fraction: float | None

    def label(self) -> str:
        """kind, short id, and the settings a user tells runs apart by: V_in (impacts) and w."""
        s = self.run.settings
        v_in = f" V_in {s.impact.incident_velocity_m_s:g}" if self.run.kind == "impact" else ""
        return f"{self.run.kind} {self.run.id[:8]}{v_in} w {s.liquid.moisture:g}"

    def remaining_s(self, mean_s: float | None) -> float | None:
        """Wall seconds it still needs: from its fraction where it says enough, else the kind's mean."""
        if self.fraction is not None and self.fraction >= MIN_FRACTION:
            return self.age_s * (1.0 - self.fraction) / self.fraction
        return None if mean_s is None else max(mean_s - self.age_s, 0.0)


@dataclass
class Progress:
    """The counts of one executor invocation, safe to read from a display's thread while runs end."""

    jobs: int = 1
    clock: Callable[[], float] = time.monotonic
    fraction_of: Callable[[Run], float | None] = lambda run: None
    """How far a running run has got (executors/stepping.step_fraction of its folder)."""
    work_of: Callable[[Run], str] = lambda run: run.kind
    """What a run does, within its kind (executors/ordering.work_kind: a bed's drop, relax or wet): a
    dun2022 drop takes minutes and a wetting seconds, so a bed's remaining time is read per work."""
    tallies: dict[str, Tally] = field(default_factory=lambda: {k: Tally() for k in KINDS})
    works: dict[str, Tally] = field(default_factory=dict)
    """The wall times of the runs that ended here, per work (work_of)."""
    pending: dict[str, Run] = field(default_factory=dict)
    """The runs of the plan not yet started here."""
    started: dict[str, tuple[Run, float]] = field(default_factory=dict)
    start: float = field(default=-1.0)
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def __post_init__(self) -> None:
        if self.start < 0:
            self.start = self.clock()

    def plan(self, runs: list[Run], todo: list[Run]) -> None:
        """Every run of the plan is counted; those not in `todo` finished earlier."""
        left = {r.id for r in todo}
        for run in runs:
            tally = self.tallies[run.kind]
            tally.total += 1
            tally.skipped += run.id not in left
        self.pending.update({r.id: r for r in todo})

    def began(self, run: Run) -> None:
        with self._lock:
            self.pending.pop(run.id, None)
            self.started[run.id] = (run, self.clock())

    def ended(self, run: Run, ok: bool, wall_s: float | None = None) -> None:
        """A run ended (or was failed without running, when its bed failed: no wall time)."""
        with self._lock:
            self.started.pop(run.id, None)
            self.pending.pop(run.id, None)
            tally = self.tallies[run.kind]
            tally.done += ok
            tally.failed += not ok
            if wall_s is not None:
                tally.walls.append(wall_s)
                self.works.setdefault(self.work_of(run), Tally()).walls.append(wall_s)

    def running(self) -> list[Running]:
        now = self.clock()
        with self._lock:
            flight = list(self.started.values())
        return [Running(run, now - t0, self.fraction_of(run)) for run, t0 in flight]

    def elapsed_s(self) -> float:
        return self.clock() - self.start

    def mean_s(self, kind: str, running: list[Running]) -> float | None:
        """The kind's mean wall per run: of its finished runs, else extrapolated from its running ones."""
        mean = self.tallies[kind].mean_s
        if mean is not None:
            return mean
        guesses = [r.age_s / r.fraction for r in running
                   if r.run.kind == kind and r.fraction is not None and r.fraction >= MIN_FRACTION]
        return sum(guesses) / len(guesses) if guesses else None

    def work_mean_s(self, run: Run, kind_mean_s: float | None) -> float | None:
        """A run's expected wall seconds: the mean of its work's finished runs, else its kind's."""
        mine = self.works.get(self.work_of(run))
        return mine.mean_s if mine is not None and mine.mean_s is not None else kind_mean_s

    def work_s(self, kind: str, running: list[Running]) -> tuple[float | None, float]:
        """The kind's remaining wall seconds of work (None: unknown), and the most one running run needs."""
        mean = self.mean_s(kind, running)
        with self._lock:
            queued = [r for r in self.pending.values() if r.kind == kind]
        needs = [r.remaining_s(self.work_mean_s(r.run, mean)) for r in running if r.run.kind == kind]
        expected = [self.work_mean_s(r, mean) for r in queued]
        if None in needs or None in expected:
            return None, 0.0
        return sum(expected) + sum(needs), max(needs, default=0.0)

    def eta_s(self, kinds: tuple[str, ...] = KINDS, running: list[Running] | None = None) -> float | None:
        """Wall seconds until every run of these kinds has ended, with `jobs` workers; None: unknown."""
        running = self.running() if running is None else running
        total, longest = 0.0, 0.0
        for kind in kinds:
            work, most = self.work_s(kind, running)
            if work is None:
                return None
            total, longest = total + work, max(longest, most)
        return max(total / max(self.jobs, 1), longest)
