"""Starting one LIGGGHTS process in its run folder, and stopping them all: what every executor uses.

The child is tied to the process that started it (Linux PR_SET_PDEATHSIG): if the campaign (or a SLURM
task's `campaign run-one`) is killed, its LIGGGHTS dies with it instead of writing into a folder that
the next campaign resets.
"""

from __future__ import annotations

import ctypes
import os
import select
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from .binary import child_environment, liggghts_path, private_mpi_session, stdbuf_prefix
from .errors import Interrupted

_PR_SET_PDEATHSIG = 1
_LIBC = ctypes.CDLL("libc.so.6", use_errno=True) if sys.platform.startswith("linux") else None
"""Loaded once in the parent: loading a library in the child after a fork of a threaded process can
deadlock, while calling an already resolved function (prctl) is safe."""


def _die_with_parent() -> None:
    if _LIBC is not None:
        _LIBC.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)


@dataclass(frozen=True)
class ProcessResult:
    """How one LIGGGHTS process ended and what it cost (CPU seconds are its own user + system time,
    so they compare runs whatever else shared the cores; peak memory is its maximum resident set)."""

    returncode: int
    wall_time_s: float
    error: str | None
    cpu_time_s: float | None = None
    peak_memory_mb: float | None = None
    interrupted: bool = False
    """The campaign killed it because the campaign itself was stopped (kill_running), not LIGGGHTS."""

    @property
    def failure_reason(self) -> str:
        """analysis.files.FAILURE_REASONS key of a process that did not end well."""
        return "terminated" if self.interrupted else "liggghts_error"


def first_error_line(*paths: Path) -> str | None:
    """LIGGGHTS's own ERROR line, from its screen output or log, whichever has it."""
    for path in paths:
        try:
            text = path.read_text(errors="replace")
        except OSError:
            continue
        for line in text.splitlines():
            if line.startswith("ERROR"):
                return line.strip()
    return None


_LIVE: set[subprocess.Popen] = set()
_LIVE_LOCK = threading.Lock()
_STOPPING = threading.Event()


def reset_stop() -> None:
    """Let runs start again after kill_running: each campaign run (an executor's `run`) begins with it, so
    one interrupt in a long-lived process (a Jupyter kernel) does not refuse every later run."""
    _STOPPING.clear()


def stopping() -> bool:
    """Whether the campaign is being stopped (kill_running): a run that waits for something (a bed
    another campaign is settling, campaign/bedstore.py) gives up instead of starting."""
    return _STOPPING.is_set()


def kill_running() -> int:
    """Kill every LIGGGHTS process this campaign started that still runs (on Ctrl-C), and start no
    new one; how many were killed."""
    _STOPPING.set()
    with _LIVE_LOCK:
        procs = list(_LIVE)
    for proc in procs:
        with _LIVE_LOCK:
            if proc in _LIVE:
                os.kill(proc.pid, signal.SIGKILL)
    return len(procs)


def run_liggghts(run_dir: Path, deck: str, log: str = "log.liggghts") -> ProcessResult:
    """Run `liggghts -in deck` in run_dir, screen output to stdout.txt; never raises on failure.

    The child runs in its own session, so a Ctrl-C reaches the campaign (which then stops its
    children with kill_running) and not LIGGGHTS directly.
    """
    cmd = stdbuf_prefix() + [liggghts_path(), "-in", deck, "-log", log]
    start = time.monotonic()
    with open(run_dir / "stdout.txt", "wb") as out, private_mpi_session() as mpi_session:
        with _LIVE_LOCK:
            if _STOPPING.is_set():
                raise Interrupted("the campaign was interrupted before this run started")
            proc = subprocess.Popen(cmd, cwd=run_dir, stdout=out, stderr=subprocess.STDOUT, env=child_environment(mpi_session),
                                    stdin=subprocess.DEVNULL, preexec_fn=_die_with_parent, start_new_session=True)
            _LIVE.add(proc)
        try:
            usage, peak_mb = _wait_with_usage(proc)
        finally:
            with _LIVE_LOCK:
                _LIVE.discard(proc)
    wall = time.monotonic() - start
    interrupted = _STOPPING.is_set() and proc.returncode == -signal.SIGKILL
    error = first_error_line(run_dir / "stdout.txt", run_dir / log)
    if interrupted:
        error = ("stopped when the campaign was interrupted (Ctrl-C, SIGTERM or SIGHUP); the next "
                 "`campaign run` runs it again")
    elif proc.returncode != 0 and error is None:
        error = f"liggghts exited with code {proc.returncode} and printed no ERROR line"
    cpu = None if usage is None else usage.ru_utime + usage.ru_stime
    return ProcessResult(proc.returncode, wall, error, cpu, peak_mb, interrupted)


def _peak_memory_mb(pid: int) -> float | None:
    """The process's peak resident set (VmHWM) so far, MB; None once it has exited.

    Not ru_maxrss: that also counts the forked Python parent's pages from before exec.
    """
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except (OSError, ValueError, IndexError):
        return None
    return None


def _exit_waiter(pid: int):
    """A function that waits up to `timeout` seconds for the child to exit and says whether it has, and
    the pidfd it polls (None without one; the caller closes it).

    The function returns as soon as the child exits (a pidfd polled with the timeout), so no core idles between
    one run's end and the next run's start; where pidfds are missing (Linux before 5.3), it sleeps the
    timeout and then looks.
    """
    try:
        fd = os.pidfd_open(pid)
    except (AttributeError, OSError):
        def sleep_then_look(timeout: float) -> bool:
            if os.waitid(os.P_PID, pid, os.WEXITED | os.WNOWAIT | os.WNOHANG) is not None:
                return True
            time.sleep(timeout)
            return os.waitid(os.P_PID, pid, os.WEXITED | os.WNOWAIT | os.WNOHANG) is not None
        return sleep_then_look, None
    poller = select.poll()
    poller.register(fd, select.POLLIN)
    return (lambda timeout: bool(poller.poll(timeout * 1000.0))), fd


def _wait_with_usage(proc: subprocess.Popen) -> tuple[os.struct_rusage | None, float | None]:
    """Wait for the child, sampling its peak memory, and reap it with its CPU time.

    The child is waited for without reaping first (a pidfd, or WNOWAIT), so that kill_running, which
    only signals processes still in _LIVE, can never signal a reaped (and possibly reused) pid. The
    memory samples thin out over a long run (every second at most), but the wait ends on the exit.
    """
    peak: float | None = None
    pause = 0.02
    exited, fd = _exit_waiter(proc.pid)
    try:
        while True:
            sample = _peak_memory_mb(proc.pid)
            if sample is not None:
                peak = max(peak or 0.0, sample)
            if exited(pause):
                break
            pause = min(1.0, pause * 1.5)
        with _LIVE_LOCK:
            _LIVE.discard(proc)
            _, status, usage = os.wait4(proc.pid, 0)
            proc.returncode = os.waitstatus_to_exitcode(status)
        return usage, peak
    except ChildProcessError:  # reaped elsewhere (Popen's own poll): no usage to report
        proc.wait()
        return None, peak
    finally:
        if fd is not None:
            os.close(fd)
