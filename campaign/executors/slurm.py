"""SLURM: job arrays submitted with sbatch, followed with squeue, cancelled with scancel.

`--executor slurm` writes <workspace>/slurm/ (executors/arrays.py) with templates/slurm/: each array's
script holds its #SBATCH lines (the --slurm-* settings, checked here before a script is written), and
submit.sh submits the arrays with `sbatch --parsable`, each `--dependency=afterany` on the arrays it
waits for. An array longer than the cluster's MaxArraySize (`scontrol show config`, or
--slurm-max-array-size) is split into parts.
"""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

from .scheduler import Scheduler
from .settings import setting
from .slurm_time import time_problem

if TYPE_CHECKING:
    from .arrays import ArrayFiles, ArrayJob

MAX_ARRAY_SIZE = 1001
"""SLURM's default MaxArraySize: array indices 0..1000."""

_PARTITION = re.compile(r"[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*")
_ACCOUNT = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")
"""The option patterns, used with fullmatch only: with `match`, a `$` also matches before a trailing
newline, and "short\\n" would end a #SBATCH line and start another."""
_EXTRA = re.compile(r"--[a-z][a-z0-9-]*(=[A-Za-z0-9_.,:=/@+%-]+)?")
"""An extra #SBATCH option: `--name` or `--name=value`, value without spaces, quotes or shell syntax."""
_OWN_OPTIONS = ("job-name", "array", "ntasks", "cpus-per-task", "output", "partition", "time", "account")
"""The #SBATCH options the scripts write themselves (or --slurm-* set): an extra one may not repeat them."""
TIMES = ("time", "time_beds", "time_impacts", "time_faithful")
"""The time-limit settings: the default of every array, then one per group of arrays (arrays.GROUPS)."""
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")
_UNSAFE_IN_SCRIPT_PATH = re.compile(r"[%\\\x00-\x1f\x7f]")
"""Characters a path may not hold in a #SBATCH line: % starts a SLURM filename pattern, sbatch reads
backslash as an escape even inside quotes, control characters end the line."""


@dataclass(frozen=True)
class SlurmSettings:
    """What the user may set for every array task (the --slurm-* flags, or a --slurm-profile file);
    checked before a script is written."""

    profile_aliases: ClassVar[dict[str, tuple[str, str]]] = {"qos": ("extra", "--qos={}")}
    """Profile keys that stand for one --slurm-extra option (executors/profile.py)."""

    partition: str | None = setting("partition of every array task", "P")
    """A partition name, or several separated by commas (SLURM tries them in turn)."""
    time: str | None = setting("time limit of one array task of every array that has none of its own below",
                               "HH:MM:SS")
    """SLURM's syntax (slurm_time.FORMS); None: the partition's default."""
    time_beds: str | None = setting("time limit of one task of the bed arrays (default: --slurm-time)", "HH:MM:SS")
    """Beds take minutes each; None: `time`."""
    time_impacts: str | None = setting("time limit of one task of the impacts array, which runs --runs-per-task "
                                       "impacts (default: --slurm-time)", "HH:MM:SS")
    """Impacts take seconds each; the limit covers every run of a batched task. None: `time`."""
    time_faithful: str | None = setting("time limit of one task of the impacts_faithful array (a convergence "
                                        "study's faithful rung, one impact per task; default: --slurm-time)",
                                        "HH:MM:SS")
    """A faithful impact takes half an hour or more; None: `time`."""
    account: str | None = setting("account charged for the tasks", "A")
    """None: the user's default account."""
    cpus: int = setting("CPUs per array task (default 1: LIGGGHTS runs as one serial process)", "N", int, 1)
    """--cpus-per-task; LIGGGHTS runs as one serial process, so 1 unless memory asks for more cores."""
    throttle: int | None = setting("at most N tasks of each array at once (sbatch --array=...%%N)", "N", int)
    """`--array=0-N%throttle`; None: as many as fit."""
    max_array_size: int | None = setting("the cluster's MaxArraySize (default: `scontrol show config`, else "
                                         "1001); larger arrays are split into parts", "N", int)
    """None: read from `scontrol show config`, else SLURM's default 1001."""
    extra: tuple[str, ...] = setting("an extra #SBATCH option of every array task, e.g. --qos=normal, --mem=4G, "
                                     "--constraint=avx2, --gres=... (repeatable)", "OPTION", repeat=True)
    """Written as `#SBATCH <option>` lines after the ones the script sets itself."""
    setup: tuple[str, ...] = setting("a shell line every array task runs before its run, e.g. "
                                     "'module load liggghts' or 'source ~/venv/bin/activate' (repeatable)",
                                     "LINE", repeat=True)
    """Lines of the task script before `campaign run-one`, in order, as given: the site's own shell."""

    def problems(self) -> list[str]:
        out = []
        if self.partition is not None and not _PARTITION.fullmatch(self.partition):
            out.append(f"--slurm-partition {self.partition!r}: a partition name is letters, digits, "
                       "'_', '.', '-' (several separated by commas)")
        out += [line for name in TIMES if (line := time_problem(f"--slurm-{name.replace('_', '-')}",
                                                                 getattr(self, name))) is not None]
        if self.account is not None and not _ACCOUNT.fullmatch(self.account):
            out.append(f"--slurm-account {self.account!r}: an account name is letters, digits, '_', '.', '-'")
        if isinstance(self.cpus, bool) or not isinstance(self.cpus, int) or not 1 <= self.cpus <= 1024:
            out.append(f"--slurm-cpus {self.cpus!r}: a whole number of CPUs per task, 1 to 1024")
        if self.throttle is not None and not 1 <= self.throttle <= 100_000:
            out.append(f"--slurm-throttle {self.throttle!r}: at most this many tasks of an array at once, 1 to 100000")
        if self.max_array_size is not None and not 1 <= self.max_array_size <= 4_000_001:
            out.append(f"--slurm-max-array-size {self.max_array_size!r}: the cluster's MaxArraySize, 1 to 4000001")
        return out + self._extra_problems() + self._setup_problems()

    def time_for(self, group: str) -> str | None:
        """The time limit of one task of an array of this group (arrays.GROUPS): its own, else `time`."""
        return getattr(self, f"time_{group}", None) or self.time

    def _extra_problems(self) -> list[str]:
        out = []
        for option in self.extra:
            name = option[2:].split("=", 1)[0]
            if not _EXTRA.fullmatch(option):
                out.append(f"--slurm-extra {option!r}: an sbatch option as --name or --name=value (letters, digits "
                           "and _.,:=/@+%- in the value; no spaces or quotes)")
            elif name in _OWN_OPTIONS:
                out.append(f"--slurm-extra {option!r}: the scripts set --{name} themselves"
                           + (f"; use --slurm-{name}" if name in ("partition", "time", "account") else ""))
        return out

    def _setup_problems(self) -> list[str]:
        return [f"--slurm-setup {line!r}: one shell line, without line breaks or control characters"
                for line in self.setup if not line.strip() or _CONTROL.search(line)]


def script_path_problems(*paths: Path) -> list[str]:
    return [f"{p}: this path cannot go into a #SBATCH line (it holds '%', a backslash or a control "
            "character); choose another --workspace" for p in paths if _UNSAFE_IN_SCRIPT_PATH.search(str(p))]


def cluster_max_array_size() -> int:
    """MaxArraySize of the cluster this machine submits to (`scontrol show config`), else 1001."""
    try:
        text = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True, timeout=10).stdout
    except (OSError, subprocess.TimeoutExpired):
        return MAX_ARRAY_SIZE
    m = re.search(r"^MaxArraySize\s*=\s*(\d+)", text, re.M)
    return int(m.group(1)) if m else MAX_ARRAY_SIZE


class SlurmScheduler(Scheduler):
    name = "slurm"
    title = "SLURM"
    summary = "write SLURM job arrays into <workspace>/slurm/ (and submit them with --submit)"
    Settings = SlurmSettings
    task_variable = "SLURM_ARRAY_TASK_ID"
    job_variable = "SLURM_ARRAY_JOB_ID"
    notes = ("the nodes need this filesystem, this Python and `liggghts` on PATH (or CAMPAIGN_LIGGGHTS; "
             "sbatch passes the submitting environment on)")

    def problems(self, root: Path) -> list[str]:
        return self.settings.problems() + script_path_problems(root)

    def max_tasks(self, query: bool) -> int | None:
        if self.settings.max_array_size:
            return self.settings.max_array_size
        return cluster_max_array_size() if query and shutil.which("sbatch") is not None else MAX_ARRAY_SIZE

    def array_context(self, files: ArrayFiles, job: ArrayJob) -> dict[str, Any]:
        return {"log_pattern": files.logs / f"{job.name}_%A_%a.out"}

    def dependency(self, after: list[str]) -> str | None:
        return ":".join(["afterany"] + [f"${a}" for a in after]) if after else None

    def submit_problem(self, files: ArrayFiles) -> str | None:
        if shutil.which("sbatch") is None:
            return f"--submit: sbatch is not on PATH here; on a machine that has it: bash {shlex.quote(str(files.submit))}"
        return None

    def active(self, job_ids: list[str]) -> set[str] | None:
        """Which of the jobs squeue still lists (pending or running); None if squeue cannot answer."""
        try:
            result = subprocess.run(["squeue", "-h", "-j", ",".join(job_ids), "-o", "%A"], capture_output=True,
                                    text=True, timeout=60)
        except (OSError, subprocess.TimeoutExpired):
            return None
        if result.returncode != 0:
            # squeue refuses a list of only finished jobs ("Invalid job id specified") once they left
            return set() if "Invalid job id" in result.stderr else None
        return {line.split("_")[0].strip() for line in result.stdout.splitlines() if line.strip()}

    def cancel(self, job_ids: list[str]) -> None:
        """scancel: SLURM sends the running tasks SIGTERM, then SIGKILL after its KillWait."""
        subprocess.run(["scancel", *job_ids], check=True, capture_output=True, timeout=60)
