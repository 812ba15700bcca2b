"""Showing a campaign's progress (executors/progress.py) while it runs, redrawn on a timer.

On a terminal, rich's Live block redraws once a second: a line for the campaign, one per kind of run,
one per running run with its step fraction (or, for a settling bed, its age). Anywhere else (a CI log,
a file, a notebook) a redrawn block is noise, so one plain line is printed at the start, every
`CAMPAIGN_PROGRESS_S` seconds (default 30) and at the end. The timer is what keeps a 50-minute impact
from showing a frozen line: nothing waits for a run to end before it says something.
"""

from __future__ import annotations

import os
import threading
from typing import TextIO

from .progress import KINDS, Progress, Running

PLAIN_EVERY_S = 30.0
"""Seconds between two plain lines, unless CAMPAIGN_PROGRESS_S says otherwise."""


def hms(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


def _eta(seconds: float | None) -> str:
    return "?" if seconds is None else hms(seconds)


def _per_run(seconds: float | None) -> str:
    if seconds is None:
        return "? per run"
    return f"{seconds:.1f} s per run" if seconds < 120 else f"{hms(seconds)} per run"


def headline(progress: Progress, running: list[Running]) -> str:
    """The whole invocation: runs done (and done earlier), failed, running, elapsed, eta."""
    t = progress.tallies.values()
    done, skipped = sum(x.done for x in t), sum(x.skipped for x in t)
    return (f"runs {done + skipped}/{sum(x.total for x in t)} done ({skipped} earlier), "
            f"{sum(x.failed for x in t)} failed, {len(running)} running, elapsed {hms(progress.elapsed_s())}, "
            f"eta {_eta(progress.eta_s(running=running))}")


def kind_lines(progress: Progress, running: list[Running], pad: int = 0) -> list[str]:
    """One line per kind the plan holds: its counts, its own mean wall per run and its own work left
    (`pad`: the kinds' width, so a terminal's block lines up)."""
    lines = []
    for kind in KINDS:
        x = progress.tallies[kind]
        if x.total:
            busy = sum(r.run.kind == kind for r in running)
            lines.append(f"{kind + 's':{pad}} {x.done + x.skipped}/{x.total} done, {x.failed} failed, {busy} running, "
                         f"{_per_run(progress.mean_s(kind, running))}, left {_eta(progress.eta_s((kind,), running))}")
    return lines


def where(r: Running) -> str:
    """A running run: its label and its step fraction, or its age where its deck plans no end."""
    got = "settling" if r.fraction is None and r.run.kind == "bed" else (
        "starting" if r.fraction is None else f"{100 * r.fraction:.0f}%")
    return f"{r.label()}: {got}, {hms(r.age_s)}"


def block(progress: Progress) -> str:
    """The terminal's redrawn block."""
    running = progress.running()
    return "\n".join([headline(progress, running), *(f"  {line}" for line in kind_lines(progress, running, 8)),
                      *(f"  > {where(r)}" for r in running)])


def plain_line(progress: Progress) -> str:
    """The same, as one line for a log."""
    running = progress.running()
    parts = [headline(progress, running), *kind_lines(progress, running)]
    if running:
        parts.append("running: " + ", ".join(where(r) for r in running))
    return "; ".join(parts)


class PlainDisplay:
    """One line at the start, every `every_s` seconds and at the end, from a timer thread."""

    def __init__(self, progress: Progress, stream: TextIO, every_s: float | None = None):
        self.progress, self.stream = progress, stream
        self.every_s = every_s if every_s is not None else float(os.environ.get("CAMPAIGN_PROGRESS_S") or PLAIN_EVERY_S)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._tick, name="campaign-progress", daemon=True)

    def _say(self) -> None:
        print(plain_line(self.progress), file=self.stream, flush=True)

    def _tick(self) -> None:
        while not self._stop.wait(self.every_s):
            self._say()

    def __enter__(self) -> PlainDisplay:
        self._say()
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._stop.set()
        self._thread.join()
        self._say()


class LiveDisplay:
    """rich's Live block on a terminal, redrawn once a second by rich's own thread."""

    def __init__(self, progress: Progress, stream: TextIO):
        from rich.console import Console
        from rich.live import Live
        from rich.text import Text

        self.live = Live(console=Console(file=stream), refresh_per_second=1, transient=False,
                         get_renderable=lambda: Text(block(progress)))

    def __enter__(self) -> LiveDisplay:
        self.live.start(refresh=True)
        return self

    def __exit__(self, *exc) -> None:
        self.live.stop()


def display_for(progress: Progress, stream: TextIO) -> PlainDisplay | LiveDisplay:
    """The live block on a terminal, plain lines elsewhere."""
    return LiveDisplay(progress, stream) if stream.isatty() else PlainDisplay(progress, stream)
