"""Running a campaign on a SLURM cluster: three job arrays, and the one-run command their tasks call.

`campaign run SWEEP --executor slurm` writes into <workspace>/slurm/:

    sweep.yaml                   the sweep file as submitted (the tasks read this copy, so editing the
                                 original while jobs are queued cannot change what they run; an
                                 `extends:` chain is resolved into it, the copy being away from the
                                 files it names)
    beds_dry.sh  beds_dry.ids    one array task per unfinished dry bed
    beds_wet.sh  beds_wet.ids    one per unfinished wet bed; waits for the dry array if a parent is in it
    impacts.sh   impacts.ids     one per unfinished impact; waits for the bed arrays its beds are in
    submit.sh                    sbatch --parsable each array, chained with --dependency=afterany
    logs/<array>_<jobid>_<task>.out

Task i of an array reads line i+1 of its .ids file and runs `campaign run-one ... --bed/--impact ID`.
afterany, not afterok: one failed bed must not hold every other run pending forever; run-one of an
impact whose bed failed refuses with a message naming the bed (exit 1) and records that reason in the
impact's status.json, as the local executor does. Only validated numbers, enumerations and paths the
tool made (shell-quoted) go into the scripts.

A run is done exactly when its status.json says so, on the cluster as locally: a second
`campaign run --executor slurm` writes arrays for what did not finish, and `campaign report` builds
the tables from whatever finished. `campaign converge SWEEP --executor slurm` writes the same arrays for
a convergence study's unfinished runs (run-one finds every rung's runs: converge.runnable_plan), and
`campaign converge SWEEP --no-run` builds its tables.
"""

from __future__ import annotations

import errno
import fcntl
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

import jinja2
import yaml

from ..binary import liggghts_path
from ..errors import EXIT_ENVIRONMENT, EXIT_OK, EXIT_RUN_FAILED, EnvironmentProblem, UsageError, WorkspaceBusy
from ..execution import execute, fail_preparation, fail_unrun
from ..integrity import is_done
from ..plan import Plan
from ..runs import BedRun, Run
from ..workspace import DONE, FAILED, Workspace, atomic_write_json, atomic_write_text
from .base import CampaignOutcome, hms, unfinished

ARRAYS = ("beds_dry", "beds_wet", "impacts")
"""The array jobs of a sweep whose beds are dry, then wet; soft-settled sweeps add beds_stage<d>."""

MAX_ARRAY_SIZE = 1001
"""SLURM's default MaxArraySize: array indices 0..1000."""

_PARTITION = re.compile(r"[A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*")
_ACCOUNT = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")
_TIME = re.compile(r"(\d{1,2}-)?\d{1,3}:[0-5]\d:[0-5]\d")
"""The option patterns, used with fullmatch only: with `match`, a `$` also matches before a trailing
newline, and "short\\n" would end a #SBATCH line and start another."""
_UNSAFE_IN_SCRIPT_PATH = re.compile(r"[%\\\x00-\x1f\x7f]")
"""Characters a path may not hold in a #SBATCH line: % starts a SLURM filename pattern, sbatch reads
backslash as an escape even inside quotes, control characters end the line."""


# --------------------------------------------------------------------------------------------- options

@dataclass(frozen=True)
class SlurmOptions:
    """What the user may set for every array task; each value is checked before a script is written."""

    partition: str | None = None
    """--partition: a partition name, or several separated by commas (SLURM tries them in turn)."""
    time: str | None = None
    """--time of each array task, HH:MM:SS (or D-HH:MM:SS); None: the partition's default."""
    account: str | None = None
    """--account to charge; None: the user's default account."""
    cpus: int = 1
    """--cpus-per-task; LIGGGHTS runs as one serial process, so 1 unless memory asks for more cores."""
    throttle: int | None = None
    """At most this many tasks of one array at once (`--array=0-N%throttle`); None: as many as fit."""
    max_array_size: int | None = None
    """The cluster's MaxArraySize; None: read from `scontrol show config`, else SLURM's default 1001."""

    def problems(self) -> list[str]:
        out = []
        if self.partition is not None and not _PARTITION.fullmatch(self.partition):
            out.append(f"--slurm-partition {self.partition!r}: a partition name is letters, digits, "
                       "'_', '.', '-' (several separated by commas)")
        if self.time is not None and not (_TIME.fullmatch(self.time) and any(c not in "0:-" for c in self.time)):
            out.append(f"--slurm-time {self.time!r}: give the time limit of one task as HH:MM:SS "
                       "(or D-HH:MM:SS), above zero")
        if self.account is not None and not _ACCOUNT.fullmatch(self.account):
            out.append(f"--slurm-account {self.account!r}: an account name is letters, digits, '_', '.', '-'")
        if isinstance(self.cpus, bool) or not isinstance(self.cpus, int) or not 1 <= self.cpus <= 1024:
            out.append(f"--slurm-cpus {self.cpus!r}: a whole number of CPUs per task, 1 to 1024")
        if self.throttle is not None and not 1 <= self.throttle <= 100_000:
            out.append(f"--slurm-throttle {self.throttle!r}: at most this many tasks of an array at once, 1 to 100000")
        if self.max_array_size is not None and not 1 <= self.max_array_size <= 4_000_001:
            out.append(f"--slurm-max-array-size {self.max_array_size!r}: the cluster's MaxArraySize, 1 to 4000001")
        return out


def script_path_problems(*paths: Path) -> list[str]:
    return [f"{p}: this path cannot go into a #SBATCH line (it holds '%', a backslash or a control "
            "character); choose another --workspace" for p in paths if _UNSAFE_IN_SCRIPT_PATH.search(str(p))]


# ----------------------------------------------------------------------------------- what goes where

@dataclass
class ArrayJob:
    """One job array: its runs (one task each, in plan order) and the arrays it waits for."""

    name: str
    kind: str  # "bed" or "impact": the run-one flag
    title: str
    ids: list[str]
    after: list[str] = field(default_factory=list)


def _depth(bed: BedRun, pending: set[str]) -> int:
    """How many unfinished beds this bed waits for, one after the other (0: it can start now)."""
    need = bed.needs
    return 0 if need is None or need.id not in pending else 1 + _depth(need, pending)


def _bed_array_name(depth: int, beds: list[BedRun], taken: set[str]) -> str:
    """beds_dry or beds_wet when every bed of the array is dry or wet (the arrays of a sweep whose beds
    are dry, then wetted); beds_stage<d> for other stages (a soft-settled sweep's relaxed beds)."""
    wet = {b.point["liquid"]["moisture"] > 0 for b in beds}
    if wet == {False} and "beds_dry" not in taken:
        return "beds_dry"
    if wet == {True} and "beds_wet" not in taken:
        return "beds_wet"
    return f"beds_stage{depth}"


def plan_arrays(plan: Plan, ws: Workspace) -> list[ArrayJob]:
    """The arrays the unfinished runs of `plan` need, with their dependencies: beds by how many
    unfinished beds they wait for, then the impacts; each array waits for the arrays its runs need."""
    todo = unfinished(plan, ws)
    beds = [r for r in todo if r.kind == "bed"]
    pending = {b.id for b in beds}
    by_depth: dict[int, list[BedRun]] = {}
    for bed in beds:
        by_depth.setdefault(_depth(bed, pending), []).append(bed)
    array_of: dict[str, str] = {}
    jobs: list[ArrayJob] = []
    for depth in sorted(by_depth):
        group = by_depth[depth]
        name = _bed_array_name(depth, group, {j.name for j in jobs})
        title = {"beds_dry": "dry beds", "beds_wet": "wet beds"}.get(name, f"beds made from stage {depth - 1}")
        jobs.append(ArrayJob(name, "bed", title, [b.id for b in group], _after(group, array_of, jobs)))
        array_of.update({b.id: name for b in group})
    impacts = [r for r in todo if r.kind == "impact"]
    if impacts:
        jobs.append(ArrayJob("impacts", "impact", "impacts", [r.id for r in impacts], _after(impacts, array_of, jobs)))
    return jobs


def cluster_max_array_size() -> int:
    """MaxArraySize of the cluster this machine submits to (`scontrol show config`), else 1001."""
    try:
        text = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True, timeout=10).stdout
    except (OSError, subprocess.TimeoutExpired):
        return MAX_ARRAY_SIZE
    m = re.search(r"^MaxArraySize\s*=\s*(\d+)", text, re.M)
    return int(m.group(1)) if m else MAX_ARRAY_SIZE


def split_arrays(jobs: list[ArrayJob], max_tasks: int) -> list[ArrayJob]:
    """Arrays with more tasks than the cluster allows, cut into parts `<name>_part<k>` with the same
    dependencies; an array that waited for a split one waits for all its parts."""
    parts: dict[str, list[str]] = {}
    out: list[ArrayJob] = []
    for job in jobs:
        after = [p for a in job.after for p in parts.get(a, [a])]
        if len(job.ids) <= max_tasks:
            parts[job.name] = [job.name]
            out.append(ArrayJob(job.name, job.kind, job.title, job.ids, after))
            continue
        chunks = [job.ids[i:i + max_tasks] for i in range(0, len(job.ids), max_tasks)]
        names = [f"{job.name}_part{k + 1}" for k in range(len(chunks))]
        parts[job.name] = names
        out += [ArrayJob(n, job.kind, f"{job.title} (part {k + 1} of {len(chunks)})", c, after)
                for k, (n, c) in enumerate(zip(names, chunks))]
    return out


def _after(runs: list, array_of: dict[str, str], jobs: list[ArrayJob]) -> list[str]:
    needed = {array_of[r.needs.id] for r in runs if r.needs is not None and r.needs.id in array_of}
    return [j.name for j in jobs if j.name in needed]


@dataclass
class SlurmFiles:
    folder: Path
    jobs: list[ArrayJob]

    def script(self, name: str) -> Path:
        return self.folder / f"{name}.sh"

    def ids(self, name: str) -> Path:
        return self.folder / f"{name}.ids"

    @property
    def submit(self) -> Path:
        return self.folder / "submit.sh"

    @property
    def sweep(self) -> Path:
        return self.folder / "sweep.yaml"

    @property
    def logs(self) -> Path:
        return self.folder / "logs"


def _templates() -> jinja2.Environment:
    from ..render import TEMPLATE_DIR

    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR / "slurm")),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True,
        keep_trailing_newline=True, autoescape=False,
    )
    env.filters["q"] = lambda value: shlex.quote(str(value))
    return env


def write_scripts(plan: Plan, ws: Workspace, sweep_text: str, options: SlurmOptions,
                  python: str = sys.executable, query_cluster: bool = False,
                  tables_command: str = "report") -> SlurmFiles:
    """Write <workspace>/slurm/ for the unfinished runs of `plan`; `ws.root` must be absolute.
    `tables_command` is the campaign command submit.sh names for the tables (shell-quoted words).

    Scripts and ids files of arrays that are not needed this time are removed, so submit.sh and the
    folder only ever describe the current set.
    """
    root = ws.root
    if not root.is_absolute():
        raise ValueError(f"{root}: the workspace must be an absolute path in job scripts")
    ask = query_cluster and shutil.which("sbatch") is not None
    max_tasks = options.max_array_size or (cluster_max_array_size() if ask else MAX_ARRAY_SIZE)
    files = SlurmFiles(root / "slurm", split_arrays(plan_arrays(plan, ws), max_tasks))
    files.logs.mkdir(parents=True, exist_ok=True)  # SLURM does not create the --output folder
    atomic_write_text(files.sweep, sweep_text)
    env = _templates()
    for stale in [*files.folder.glob("*.sh"), *files.folder.glob("*.ids")]:
        stale.unlink(missing_ok=True)
    files.submit.unlink(missing_ok=True)
    if not files.jobs:
        return files
    common = {"sweep_name": plan.sweep.name, "python": python, "sweep": files.sweep, "workspace": root,
              "options": options, "tables_command": tables_command}
    for job in files.jobs:
        atomic_write_text(files.ids(job.name), "".join(f"{i}\n" for i in job.ids))
        text = env.get_template("array.sh.j2").render(
            **common, job=job, ids_path=files.ids(job.name),
            log_pattern=files.logs / f"{job.name}_%A_%a.out")
        atomic_write_text(files.script(job.name), text)
        os.chmod(files.script(job.name), 0o755)
    text = env.get_template("submit.sh.j2").render(
        **common, jobs=[{"name": j.name, "script": files.script(j.name),
                         "dependency": ":".join(["afterany"] + [f"${a}" for a in j.after]) if j.after else None}
                        for j in files.jobs])
    atomic_write_text(files.submit, text)
    os.chmod(files.submit, 0o755)
    return files


# ----------------------------------------------------------------------------------------- locking

@contextmanager
def _flock(path: Path, exclusive: bool, err: TextIO) -> Iterator[bool]:
    """Hold a lock on `path` (shared or exclusive); yield False if another process holds it.

    Some cluster filesystems (Lustre mounted without `flock`) refuse flock altogether: then the run goes
    ahead unlocked, with a note, rather than every array task failing.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as fh:
        try:
            fcntl.flock(fh, (fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH) | fcntl.LOCK_NB)
        except BlockingIOError:
            yield False
            return
        except OSError as exc:
            if exc.errno not in (errno.ENOSYS, errno.ENOLCK, errno.EINVAL, errno.EOPNOTSUPP):
                raise
            print(f"campaign: note: {path.parent} does not support file locks ({exc.strerror}); "
                  "going ahead without", file=err)
        yield True


def _workspace_lock(ws: Workspace, exclusive: bool, err: TextIO):
    """The same .lock as Workspace.lock(): array tasks share it, a local `campaign run` excludes them."""
    return _flock(ws.root / ".lock", exclusive, err)


def _run_lock(ws: Workspace, run_id: str, err: TextIO):
    """One process per run: a run submitted twice is not run twice at once."""
    return _flock(ws.root / ".locks" / f"{run_id}.lock", True, err)


# ------------------------------------------------------------------------------------------ run-one

class Terminated(BaseException):
    """SIGTERM: SLURM's time limit, scancel or preemption."""


def _on_sigterm(signum, frame):
    raise Terminated()


def _state_text(ws: Workspace, run_dir: Path) -> str:
    st = ws.status(run_dir)
    state = st.get("state", "pending")
    return f"{state}: {st['error']}" if st.get("error") else state


def run_one(plan: Plan, ws: Workspace, bed_id: str | None = None, impact_id: str | None = None,
            out: TextIO | None = None, err: TextIO | None = None) -> int:
    """Settle one bed or run one impact of the plan; 0 done, 1 failed or not runnable yet, 2 unknown id.

    A run that is already done is left alone (exit 0). A run whose bed (an impact's bed, a wet bed's dry
    parent) is not done is refused, exit 1, with a message naming that bed; if that bed failed, the
    refusal is recorded in this run's status.json as the local executor records it.
    """
    out, err = out or sys.stdout, err or sys.stderr
    if (bed_id is None) == (impact_id is None):
        raise ValueError("give exactly one of bed_id and impact_id")
    run = _find(plan, bed_id, impact_id)
    run_dir = run.folder(ws)
    with _workspace_lock(ws, False, err) as free:
        if not free:
            print(f"campaign: {ws.root}: a local `campaign run` is using this workspace", file=err)
            return EXIT_ENVIRONMENT
        with _run_lock(ws, run.id, err) as free:
            if not free:
                print(f"campaign: {run.kind} {run.id} is being run by another process", file=err)
                return EXIT_ENVIRONMENT
            if is_done(ws, run):
                print(f"{run.kind} {run.id}: already done, nothing to run", file=out)
                return EXIT_OK
            if (refused := _refuse_without_bed(ws, run, err)) is not None:
                return refused
            liggghts_path()
            print(f"{run.kind} {run.id}: running in {run_dir}", file=out, flush=True)
            status = _execute_terminable(ws, run)
    wall = f", {status['wall_time_s']:.1f} s" if status.get("wall_time_s") is not None else ""
    if status.get("state") == DONE:
        print(f"{run.kind} {run.id}: done{wall}", file=out)
        return EXIT_OK
    print(f"campaign: {run.kind} {run.id} failed{wall}: {status.get('error')}", file=err)
    return EXIT_RUN_FAILED


def _find(plan: Plan, bed_id: str | None, impact_id: str | None) -> Run:
    if bed_id is not None:
        kind, run_id, runs = "bed", bed_id, plan.beds
        listing = f"{len(plan.beds)} beds; `campaign status SWEEP` lists them"
    else:
        kind, run_id, runs = "impact", impact_id, plan.impacts
        listing = f"{len(plan.impacts)} impacts; `campaign plan SWEEP` lists their run_id"
    run = next((r for r in runs if r.id == run_id), None)
    if run is None:
        raise UsageError(f"no {kind} {run_id!r} in the plan of sweep '{plan.sweep.name}' ({listing}); "
                         "was the sweep file changed after the jobs were written?")
    return run


def _refuse_without_bed(ws: Workspace, run: Run, err: TextIO) -> int | None:
    """Exit 1 (recording why, when the bed failed) if the bed this run needs is not done."""
    needed = run.needs
    if needed is None or is_done(ws, needed):
        return None
    what = "impact" if run.kind == "impact" else "wet bed"
    state = _state_text(ws, needed.folder(ws))
    print(f"campaign: {what} {run.id} needs bed {needed.id}, which is not done ({state}); not run", file=err)
    if ws.status(needed.folder(ws)).get("state") == FAILED:
        fail_unrun(run.folder(ws), f"bed {needed.id} failed: {ws.status(needed.folder(ws)).get('error')}")
    return EXIT_RUN_FAILED


def _execute_terminable(ws: Workspace, run: Run) -> dict:
    """Execute the run; SIGTERM (a time limit, scancel, preemption) marks it failed with that reason."""
    previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return execute(ws, run)
    except Terminated as exc:
        return fail_preparation(ws, run.folder(ws), exc, reason="terminated",
                                error="terminated by SIGTERM (SLURM time limit, scancel or preemption)")
    except Exception as exc:  # preparation itself failed (bad bed file, disk full...)
        return fail_preparation(ws, run.folder(ws), exc)
    finally:
        signal.signal(signal.SIGTERM, previous)


# ---------------------------------------------------------------------------- run --executor slurm

@dataclass
class SlurmExecutor:
    """Runs a plan as SLURM job arrays: writes them into <workspace>/slurm/ and, with `submit`, submits
    them; the arrays' tasks call `campaign run-one`, which executes one run as the local executor does."""

    sweep_file: Path
    options: SlurmOptions = field(default_factory=SlurmOptions)
    submit: bool = False
    wait: bool = False
    tables_command: str = "report"
    """The campaign command that builds the tables once the jobs are done: `report` after `run`,
    `converge --no-run` after `converge` (printed as the next step)."""
    python: str = sys.executable
    out: TextIO | None = None
    err: TextIO | None = None
    poll_s: float = field(default_factory=lambda: float(os.environ.get("CAMPAIGN_SLURM_POLL_S", "10")))
    """Seconds between two looks at squeue and the run folders while waiting."""

    def run(self, plan: Plan, ws: Workspace) -> CampaignOutcome:
        out, err = self.out or sys.stdout, self.err or sys.stderr
        root = Path(os.path.abspath(ws.root))
        ws = Workspace(root)
        problems = self.options.problems() + script_path_problems(root)
        if not self.python:
            problems.append("the Python interpreter's path is unknown (sys.executable is empty)")
        if problems:
            raise UsageError(["cannot write the SLURM job scripts:", *[f"  - {line}" for line in problems]])
        with _workspace_lock(ws, True, err) as free:
            if not free:
                raise WorkspaceBusy(f"{root}: another campaign process (a local `campaign run`, or array tasks "
                                    "of an earlier submission) is using this workspace")
            atomic_write_json(root / "sweep.json", plan.sweep.model_dump())
            files = write_scripts(plan, ws, snapshot_text(Path(self.sweep_file)), self.options, self.python,
                                  query_cluster=self.submit, tables_command=self.tables_command)
        _check_snapshot(plan, files)
        _describe(plan, files, self.sweep_file, root, out, err, self.tables_command)
        if not files.jobs:
            return outcome_of(plan, ws)
        if not self.submit:
            print(f"submit:   bash {shlex.quote(str(files.submit))}   (or add --submit)", file=out)
            return CampaignOutcome(finished=False)
        job_ids = _submit(files, out, err)
        if not self.wait:
            return CampaignOutcome(finished=False)
        follow(job_ids, plan, ws, self.poll_s, err)
        return outcome_of(plan, ws)


def outcome_of(plan: Plan, ws: Workspace) -> CampaignOutcome:
    """What the run folders say once nothing runs any more: the failed beds and impacts, the done impacts
    (a run that is not done, whatever its status says, counts as failed)."""
    outcome = CampaignOutcome()
    for run in [*plan.beds, *plan.impacts]:
        if is_done(ws, run):
            outcome.impacts_done += run.kind == "impact"
        else:
            (outcome.beds_failed if run.kind == "bed" else outcome.impacts_failed).append(run.id)
    return outcome


def queued(job_ids: list[str]) -> set[str] | None:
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


def follow(job_ids: list[str], plan: Plan, ws: Workspace, poll_s: float, err: TextIO) -> None:
    """Wait until none of the submitted jobs is in the queue, showing progress from the run folders."""
    total = len(plan.beds) + len(plan.impacts)
    start = time.monotonic()
    misses = 0
    while True:
        left = queued(job_ids)
        states = [ws.status(r.folder(ws)).get("state") for r in [*plan.beds, *plan.impacts]]
        print(f"slurm: {states.count(DONE)}/{total} done, {states.count(FAILED)} failed, "
              f"{states.count('running')} running; jobs in the queue: {len(left) if left is not None else '?'}; "
              f"elapsed {hms(time.monotonic() - start)}", file=err, flush=True)
        misses = misses + 1 if left is None else 0
        if left == set() or misses >= 6:
            if misses:
                print("campaign: squeue does not answer; stopped waiting (the jobs may still run)", file=err)
            return
        time.sleep(poll_s)


def _describe(plan: Plan, files: SlurmFiles, sweep_file: Path, root: Path, out: TextIO, err: TextIO,
              tables_command: str = "report") -> None:
    report = f"campaign {tables_command} {shlex.quote(str(sweep_file))} --workspace {shlex.quote(str(root))}"
    total = len(plan.beds) + len(plan.impacts)
    if not files.jobs:
        print(f"nothing to submit: all {total} runs of '{plan.sweep.name}' are done in {root}", file=out)
        print(f"tables: {report}", file=out)
        return
    todo = sum(len(j.ids) for j in files.jobs)
    print(f"slurm: {len(files.jobs)} job arrays for {todo} unfinished runs (of {total}) in {files.folder}/", file=out)
    for job in files.jobs:
        waits = f", after {' and '.join(job.after)} (afterany)" if job.after else ""
        print(f"  {job.name + '.sh':12} {len(job.ids):5d} task(s): {job.title}{waits}; ids in {job.name}.ids", file=out)
    print(f"logs:     {files.logs}/<array>_<jobid>_<task>.out", file=out)
    print(f"progress: campaign status {shlex.quote(str(sweep_file))} --workspace {shlex.quote(str(root))}", file=out)
    print(f"then:     {report}   (builds the tables from the finished runs, as after a local run)", file=out)
    print("the nodes need this filesystem, this Python and `liggghts` on PATH (or CAMPAIGN_LIGGGHTS; "
          "sbatch passes the submitting environment on)", file=out)


def _submit(files: SlurmFiles, out: TextIO, err: TextIO) -> list[str]:
    """Run submit.sh; the ids of the jobs it submitted."""
    if shutil.which("sbatch") is None:
        raise EnvironmentProblem(f"--submit: sbatch is not on PATH here; on a machine that has it: "
                                 f"bash {shlex.quote(str(files.submit))}")
    result = subprocess.run(["bash", str(files.submit)], capture_output=True, text=True)
    out.write(result.stdout)
    if result.returncode != 0:
        err.write(result.stderr)
        raise EnvironmentProblem(f"submit.sh failed (exit {result.returncode}); arrays submitted before the "
                                 "failure stay queued")
    return re.findall(r"^submitted \S+: job (\d+)", result.stdout, re.M)


def snapshot_text(sweep_file: Path) -> str:
    """The sweep file as the array tasks read it from <workspace>/slurm/sweep.yaml: the file itself, or,
    when it `extends:` another, the whole chain resolved into one document (the copy's folder does not
    hold the files the chain names, so a copy of the text alone cannot be read there)."""
    from ..sweepfile import read_sweep_file, read_yaml

    text = sweep_file.read_text()
    own = read_yaml(text)
    if not (isinstance(own, dict) and "extends" in own):
        return text
    return (f"# {sweep_file} with its extends: chain resolved (written by campaign for the array tasks)\n"
            + yaml.safe_dump(read_sweep_file(sweep_file), sort_keys=False, allow_unicode=True))


def _check_snapshot(plan: Plan, files: SlurmFiles) -> None:
    """The tasks read slurm/sweep.yaml: every run written must be one that run-one finds there, the same
    id (the same settings, bed and impact point)."""
    from ..converge import runnable_plan
    from ..spec import load_sweep

    again = runnable_plan(load_sweep(files.sweep))
    beds, impacts = {b.id for b in again.beds}, {r.id for r in again.impacts}
    lost = [b.id for b in plan.beds if b.id not in beds] + [r.id for r in plan.impacts if r.id not in impacts]
    if lost:
        raise RuntimeError(f"{files.sweep}: the copied sweep does not plan {len(lost)} of the runs written "
                           f"(first: {lost[0]})")
