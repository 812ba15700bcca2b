"""The cluster options: a time limit per array, --runs-per-task batching, --slurm-profile, the SLURM
job a task records, and `campaign status` asking SLURM about runs that say running."""

from __future__ import annotations

import json
import os
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from campaign import commands
from campaign.cli import main
from campaign.executors import run_one as run_one_module
from campaign.executors import slurm_state
from campaign.executors.arrays import plan_arrays
from campaign.executors.batch import BatchExecutor
from campaign.executors.profile import merged, read_profile
from campaign.executors.run_one import run_several
from campaign.executors.slurm import SlurmScheduler, SlurmSettings
from campaign.executors.slurm_state import TaskState, parse_states
from campaign.executors.slurm_time import slurm_time_s
from campaign.jobtag import slurm_task
from campaign.plan import make_plan
from campaign.spec import load_sweep
from campaign.workspace import Workspace

from ...conftest import IN_CI, ROOT, SWEEPS, slurm_up
from ...conftest import slurm_state as sinfo_state

SMOKE = SWEEPS / "smoke.yaml"


@pytest.fixture(scope="module")
def plan():
    return make_plan(load_sweep(SMOKE))


def slurm_run(ws: Path, *extra: str) -> int:
    return main(["run", str(SMOKE), "--workspace", str(ws), "--executor", "slurm", *extra])


def sbatch_line(script: Path, option: str) -> str | None:
    lines = [line for line in script.read_text().splitlines() if line.startswith(f"#SBATCH --{option}=")]
    return lines[0].split("=", 1)[1] if lines else None


# ------------------------------------------------------------------------------- time limits per array

@pytest.mark.parametrize("text, seconds", [
    ("30", 1800), ("5:30", 330), ("01:00:00", 3600), ("100:00:00", 360000), ("2-12", 216000),
    ("1-00:30", 88200), ("1-00:00:01", 86401),
    ("2h", None), ("01:60:00", None), ("1:00:00\n", None), ("-1", None), ("1-", None), ("", None), ("1:2:3:4", None),
])
def test_slurm_time_syntax(text, seconds):
    assert slurm_time_s(text) == seconds


def test_each_array_gets_its_own_time_limit_and_the_single_one_is_the_default(tmp_path):
    ws = tmp_path / "ws"
    assert slurm_run(ws, "--slurm-time", "00:30:00", "--slurm-time-beds", "1-00:00:00") == 0
    assert sbatch_line(ws / "slurm" / "beds_dry.sh", "time") == "1-00:00:00"
    assert sbatch_line(ws / "slurm" / "beds_wet.sh", "time") == "1-00:00:00"
    assert sbatch_line(ws / "slurm" / "impacts.sh", "time") == "00:30:00"  # no --slurm-time-impacts: the default
    other = tmp_path / "other"
    assert slurm_run(other, "--slurm-time-impacts", "10") == 0
    assert sbatch_line(other / "slurm" / "impacts.sh", "time") == "10"
    assert sbatch_line(other / "slurm" / "beds_dry.sh", "time") is None  # the partition's default


def test_faithful_impacts_of_a_study_have_their_own_array_and_time(tmp_path):
    from ...conftest import smoke_ladder_file

    ws = tmp_path / "ws"
    assert main(["converge", str(smoke_ladder_file(tmp_path)), "--workspace", str(ws), "--executor", "slurm",
                 "--slurm-time", "00:10:00", "--slurm-time-faithful", "03:00:00", "--runs-per-task", "3"]) == 0
    assert sbatch_line(ws / "slurm" / "impacts_faithful.sh", "time") == "03:00:00"
    assert sbatch_line(ws / "slurm" / "impacts.sh", "time") == "00:10:00"
    assert sbatch_line(ws / "slurm" / "impacts_faithful.sh", "array") == "0-2"  # never batched
    assert sbatch_line(ws / "slurm" / "impacts.sh", "array") == "0-0"


@pytest.mark.parametrize("flag", ["--slurm-time-beds", "--slurm-time-impacts", "--slurm-time-faithful"])
def test_a_bad_time_limit_is_refused_naming_its_flag_before_a_script_is_written(tmp_path, capsys, flag):
    ws = tmp_path / "ws"
    assert slurm_run(ws, flag, "1:70:00") == 2
    err = capsys.readouterr().err
    assert f"{flag} '1:70:00'" in err and "HH:MM:SS" in err
    assert not (ws / "slurm").exists()


# ------------------------------------------------------------------------------------ --runs-per-task

def test_runs_per_task_batches_the_impacts_array_only(tmp_path, plan, capsys):
    ws = tmp_path / "ws"
    assert slurm_run(ws, "--runs-per-task", "3") == 0
    assert "2 task(s) (4 runs, up to 3 a task)" in capsys.readouterr().out
    assert sbatch_line(ws / "slurm" / "impacts.sh", "array") == "0-1"
    assert sbatch_line(ws / "slurm" / "beds_dry.sh", "array") == "0-0"
    assert (ws / "slurm" / "impacts.ids").read_text().split() == [r.id for r in plan.impacts]
    subprocess.run(["bash", "-n", str(ws / "slurm" / "impacts.sh")], check=True)


def test_a_rerun_batches_only_what_is_not_done(tmp_path, plan, monkeypatch):
    from campaign.executors import arrays

    ws = Workspace(tmp_path / "ws")
    monkeypatch.setattr(arrays, "is_done", lambda ws, run: run.id == plan.impacts[1].id)
    jobs = {j.name: j for j in plan_arrays(plan, ws, runs_per_task=2)}
    assert jobs["impacts"].ids == [r.id for r in plan.impacts if r.id != plan.impacts[1].id]
    assert jobs["impacts"].tasks == 2 and jobs["beds_dry"].per_task == 1


def test_an_array_over_the_cluster_limit_is_split_by_tasks_not_runs():
    from campaign.executors.arrays import ArrayJob, split_arrays

    batched = ArrayJob("impacts", "impact", "impacts", list("abcde"), ["beds_dry"], "impacts", per_task=2)
    assert [(j.name, j.ids, j.tasks) for j in split_arrays([batched], max_tasks=3)] == \
        [("impacts", list("abcde"), 3)]  # 5 runs, 3 tasks: fits
    parts = split_arrays([batched], max_tasks=2)
    assert [(j.name, j.ids, j.tasks, j.per_task, j.after) for j in parts] == [
        ("impacts_part1", list("abcd"), 2, 2, ["beds_dry"]), ("impacts_part2", ["e"], 1, 2, ["beds_dry"])]


def test_a_batched_task_runs_its_lines_of_the_ids_file(tmp_path, plan):
    """Task 1 of 3 a task holds line 4 only; the stub stands for Python and prints what run-one got."""
    stub = tmp_path / "python"
    stub.write_text("#!/bin/bash\necho \"$@\"\n")
    stub.chmod(stub.stat().st_mode | stat.S_IEXEC)
    ws = Workspace(tmp_path / "ws")
    executor = BatchExecutor(SlurmScheduler(), sweep_file=SMOKE, runs_per_task=3, python=str(stub),
                             out=open(os.devnull, "w"))
    executor.run(plan, ws)
    for task, expected in ((0, plan.impacts[:3]), (1, plan.impacts[3:])):
        env = {**os.environ, "SLURM_ARRAY_TASK_ID": str(task), "SLURM_ARRAY_JOB_ID": "7"}
        done = subprocess.run(["bash", str(ws.root / "slurm" / "impacts.sh")], capture_output=True, text=True,
                              env=env, timeout=60)
        assert done.returncode == 0, done.stderr
        assert done.stdout.splitlines()[-1].split("--impact ")[1].split() == [r.id for r in expected]
    env = {**os.environ, "SLURM_ARRAY_TASK_ID": "2", "SLURM_ARRAY_JOB_ID": "7"}  # past the end of the file
    past = subprocess.run(["bash", str(ws.root / "slurm" / "impacts.sh")], capture_output=True, text=True, env=env)
    assert past.returncode == 2 and "has no lines 7 to 9" in past.stderr


def test_one_refused_run_of_a_batch_does_not_stop_the_others(tmp_path, plan, capsys, monkeypatch):
    ws = Workspace(tmp_path / "ws")
    first, second, third = plan.impacts[:3]
    monkeypatch.setattr(run_one_module, "is_done", lambda ws, run: run.id == second.id)
    code = run_several(plan, ws, impact_ids=[first.id, second.id, third.id])
    out, err = capsys.readouterr()
    assert code == 1  # the worst of the three: two wait for their bed
    assert err.count("needs bed") == 2 and f"impact {second.id}: already done" in out
    assert "this task: 1 of 3 runs done" in out


@pytest.mark.liggghts
def test_a_batch_records_a_failed_impacts_liggghts_error_and_runs_the_next(tmp_path, plan, monkeypatch, capsys):
    """The binary, behind a wrapper that fails (with a LIGGGHTS-style ERROR line) in one run's folder."""
    ws = Workspace(tmp_path / "ws")
    dry = next(b for b in plan.beds if b.parent is None)
    failing, passing = [r for r in plan.impacts if r.bed.id == dry.id][:2]
    wrapper = tmp_path / "liggghts"
    wrapper.write_text("#!/bin/bash\n"
                       f'if [ "$(basename "$PWD")" = {failing.id} ]; then echo "ERROR: refused by the test wrapper"; exit 1; fi\n'
                       'exec liggghts "$@"\n')
    wrapper.chmod(wrapper.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("CAMPAIGN_LIGGGHTS", str(wrapper))
    assert run_several(plan, ws, bed_ids=[dry.id]) == 0
    assert run_several(plan, ws, impact_ids=[failing.id, passing.id]) == 1
    failed = ws.status(failing.folder(ws))
    assert failed["state"] == "failed" and "refused by the test wrapper" in failed["error"]
    assert ws.status(passing.folder(ws))["state"] == "done"
    assert "this task: 1 of 2 runs done" in capsys.readouterr().out
    assert [j.ids for j in plan_arrays(plan, ws, runs_per_task=4) if j.name == "impacts"][0][0] == failing.id


def test_a_batch_stops_after_a_sigterm(tmp_path, plan, monkeypatch, capsys):
    ws = Workspace(tmp_path / "ws")
    ran = []

    def terminated(plan, ws, bed_id=None, impact_id=None, out=None, err=None):
        ran.append(impact_id)
        run = next(r for r in plan.impacts if r.id == impact_id)
        Workspace.set_status(run.folder(ws), state="failed", reason="terminated", finished=f"now {len(ran)}")
        return 1

    monkeypatch.setattr(run_one_module, "run_one", terminated)
    assert run_several(plan, ws, impact_ids=[r.id for r in plan.impacts[:3]]) == 1
    assert ran == [plan.impacts[0].id] and "2 run(s) not started" in capsys.readouterr().err


def test_an_unknown_id_in_a_batch_runs_nothing(tmp_path, plan):
    from campaign.errors import UsageError

    with pytest.raises(UsageError, match="no impact 'nope'"):
        run_several(plan, Workspace(tmp_path / "ws"), impact_ids=[plan.impacts[0].id, "nope"])
    assert not (tmp_path / "ws").exists()


def test_runs_per_task_needs_a_scheduler_and_a_positive_number(tmp_path, capsys):
    assert main(["run", str(SMOKE), "--workspace", str(tmp_path / "a"), "--runs-per-task", "2"]) == 2
    assert "--runs-per-task needs" in capsys.readouterr().err
    assert slurm_run(tmp_path / "b", "--runs-per-task", "0") == 2
    assert "--runs-per-task 0: how many impacts" in capsys.readouterr().err
    assert not (tmp_path / "a").exists() and not (tmp_path / "b" / "slurm").exists()


# --------------------------------------------------------------------------------------- --slurm-profile

def profile(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "site.yaml"
    path.write_text(text)
    return path


def test_a_profile_gives_the_settings_and_the_flags_override_it(tmp_path):
    site = profile(tmp_path, "partition: short\nqos: normal\ntime: 01:00:00\ntime-beds: '2-00:00:00'\n"
                   "extra: [--mem=4G, --constraint=avx2]\nsetup: module load liggghts\n")
    ws = tmp_path / "ws"
    assert slurm_run(ws, "--slurm-profile", str(site), "--slurm-extra=--mem=8G", "--slurm-time", "00:20:00",
                     "--slurm-setup", "echo second") == 0
    impacts = (ws / "slurm" / "impacts.sh").read_text()
    assert sbatch_line(ws / "slurm" / "impacts.sh", "partition") == "short"
    assert sbatch_line(ws / "slurm" / "impacts.sh", "time") == "00:20:00"  # the flag over the profile
    assert sbatch_line(ws / "slurm" / "beds_dry.sh", "time") == "2-00:00:00"  # the profile's own
    assert "#SBATCH --qos=normal\n#SBATCH --constraint=avx2\n#SBATCH --mem=8G\n" in impacts
    assert "--mem=4G" not in impacts  # replaced by the flag's option of the same name
    assert impacts.index("module load liggghts\n") < impacts.index("echo second\n") < impacts.index("exec ")


def test_merging_keeps_the_profile_where_no_flag_was_given():
    base = {"partition": "a", "extra": ("--qos=x", "--mem=1G"), "setup": ("one",)}
    out = merged(base, {"extra": ("--mem=2G",), "setup": ("two",), "time": "5"}, SlurmSettings)
    assert out == {"partition": "a", "extra": ("--qos=x", "--mem=2G"), "setup": ("one", "two"), "time": "5"}
    assert merged(base, {}, SlurmSettings) == base


@pytest.mark.parametrize("text, needle", [
    ("partiton: short\n", "unknown key 'partiton'; the keys are partition"),
    ("cpus: two\n", "cpus: give a whole number"),
    ("time: 3600\n", "time: give a string"),
    ("extra: {mem: 4G}\n", "extra: give a list of strings"),
    ("- partition\n", "give a mapping of settings"),
    ("partition: a\npartition: b\n", "not a profile"),
    ("time_beds: 2h\n", "time_beds '2h': give the time limit"),
])
def test_a_bad_profile_is_refused_naming_the_file_and_key(tmp_path, capsys, text, needle):
    site = profile(tmp_path, text)
    assert slurm_run(tmp_path / "ws", "--slurm-profile", str(site)) == 2
    err = capsys.readouterr().err
    assert f"--slurm-profile {site}" in err and needle in err, err
    assert not (tmp_path / "ws" / "slurm").exists()


def test_a_profile_reads_as_the_fields_with_dashes_and_aliases(tmp_path):
    site = profile(tmp_path, "time-impacts: '10:00'\nqos: high\nextra: --mem=1G\nthrottle: 5\n")
    assert read_profile(site, SlurmSettings, "--slurm-profile", SlurmSettings.profile_aliases) == \
        {"time_impacts": "10:00", "extra": ("--qos=high", "--mem=1G"), "throttle": 5}


def test_a_missing_profile_is_named(tmp_path, capsys):
    assert slurm_run(tmp_path / "ws", "--slurm-profile", str(tmp_path / "none.yaml")) == 2
    assert "none.yaml: cannot be read" in capsys.readouterr().err


# ------------------------------------------------------------------------- the task's job, and status

def test_a_task_records_its_slurm_job_and_nothing_outside_slurm():
    assert slurm_task({"SLURM_JOB_ID": "15", "SLURM_ARRAY_JOB_ID": "12", "SLURM_ARRAY_TASK_ID": "3"}) == \
        {"slurm_job": "12_3", "slurm_job_id": "15"}
    assert slurm_task({"SLURM_JOB_ID": "15"}) == {"slurm_job": "15", "slurm_job_id": "15"}
    assert slurm_task({}) == {}
    assert slurm_task({"SLURM_JOB_ID": "15; rm -rf ~"}) == {}


SACCT = """12_3|RUNNING
12_3.batch|RUNNING
12_4|CANCELLED by 0
12_5|OUT_OF_MEMORY
12_5.batch|OUT_OF_MEMORY
13|NODE_FAIL
14|PENDING
not a line
15|
"""


def test_sacct_lines_are_read_as_the_jobs_states():
    assert parse_states(SACCT) == {"12_3": "RUNNING", "12_4": "CANCELLED", "12_5": "OUT_OF_MEMORY",
                                   "13": "NODE_FAIL", "14": "PENDING"}


@pytest.mark.parametrize("state, alive", [("RUNNING", True), ("PENDING", True), ("COMPLETING", True),
                                          ("OUT_OF_MEMORY", False), ("NODE_FAIL", False), ("CANCELLED", False),
                                          ("COMPLETED", False), ("TIMEOUT", False), ("not known", False)])
def test_which_states_still_run(state, alive):
    task = TaskState("12_3", state, "sacct")
    assert task.alive is alive
    assert ("running (slurm job 12_3" in task.shown()) is alive
    assert ("the task is dead, `campaign run` will redo it" in task.shown()) is (not alive)


def test_squeue_answers_when_sacct_cannot(monkeypatch):
    asked = []

    def ask(command):
        asked.append(command[0])
        return None if command[0] == "sacct" else "12_3|RUNNING\n"

    monkeypatch.setattr(slurm_state, "_ask", ask)
    said = slurm_state.slurm_states(["12_3", "12_9"])
    assert asked == ["sacct", "squeue"]
    assert said["12_3"] == TaskState("12_3", "RUNNING", "squeue") and said["12_9"].state == "not known"
    monkeypatch.setattr(slurm_state, "_ask", lambda command: None)
    assert slurm_state.slurm_states(["12_3"]) is None


def _running_elsewhere(ws: Workspace, run, job: str) -> None:
    Workspace.set_status(run.folder(ws), state="running", attempt=1, started="earlier", pid=1,
                         host="another-node", slurm_job=job, slurm_job_id="99")


def _status(tmp_path: Path, capsys) -> str:
    assert main(["status", str(SMOKE), "--workspace", str(tmp_path / "ws")]) == 0
    return capsys.readouterr().out


def test_status_shows_what_slurm_says_of_running_tasks(tmp_path, plan, monkeypatch, capsys):
    ws = Workspace(tmp_path / "ws")
    alive, dead = plan.impacts[:2]
    _running_elsewhere(ws, alive, "12_3")
    _running_elsewhere(ws, dead, "12_5")
    monkeypatch.setattr(slurm_state, "_ask", lambda command: SACCT if command[0] == "sacct" else None)
    out = _status(tmp_path, capsys)
    assert f"impact {alive.id}: running (slurm job 12_3 RUNNING)" in out
    assert f"impact {dead.id}: slurm says OUT_OF_MEMORY (sacct, job 12_5): the task is dead" in out
    frame = commands.status_frame(plan, ws)
    assert frame.set_index("id").loc[dead.id, "state"] == "lost"
    assert frame.set_index("id").loc[alive.id, "state"] == "running"


def test_status_without_slurm_commands_is_unchanged(tmp_path, plan, monkeypatch, capsys):
    ws = Workspace(tmp_path / "ws")
    _running_elsewhere(ws, plan.impacts[0], "12_5")
    monkeypatch.setattr(slurm_state.shutil, "which", lambda name: None)
    out = _status(tmp_path, capsys)
    assert "slurm job" not in out and "slurm says" not in out and "lost" not in out
    assert commands.status_frame(plan, ws).set_index("id").loc[plan.impacts[0].id, "state"] == "running"


def test_a_run_that_ended_while_slurm_was_asked_is_not_lost(tmp_path, plan, monkeypatch):
    ws = Workspace(tmp_path / "ws")
    run = plan.impacts[0]
    _running_elsewhere(ws, run, "12_5")

    def ask(command):  # the task ends and writes its folder between the two reads
        Workspace.set_status(run.folder(ws), state="failed", reason="liggghts_error", error="ERROR: x")
        return SACCT

    monkeypatch.setattr(slurm_state, "_ask", ask)
    assert commands.status_frame(plan, ws).set_index("id").loc[run.id, "state"] == "running"


# ------------------------------------------------------------------------------ on the one-node cluster

@pytest.fixture
def cluster():
    if not slurm_up(wait_s=180.0 if IN_CI else 0.0):
        if IN_CI:
            pytest.fail(f"CI=true but no SLURM cluster answers (make slurm-up); sinfo says {sinfo_state()!r}")
        pytest.skip("no SLURM cluster answers here (make slurm-up starts one)")


def _squeue_state(job: str) -> str:
    out = subprocess.run(["squeue", "-h", "--states=all", "-j", job, "-o", "%T"], capture_output=True, text=True)
    return out.stdout.strip()


@pytest.mark.slurm
@pytest.mark.usefixtures("cluster")
def test_status_asks_the_cluster_and_flags_a_killed_task_as_lost(tmp_path, plan, capsys):
    """A real array task that sleeps stands for a run's task; killed with SIGKILL (as the OOM killer
    would), SLURM ends it while its run's folder still says running."""
    job = subprocess.run(["sbatch", "--parsable", "--array=0-0", "-o", "/dev/null", "--wrap", "sleep 300"],
                         capture_output=True, text=True, check=True).stdout.strip().split(";")[0]
    task = f"{job}_0"
    try:
        deadline = time.monotonic() + 120
        while _squeue_state(task) != "RUNNING":
            assert time.monotonic() < deadline, f"task {task} never ran ({_squeue_state(task)!r})"
            time.sleep(1)
        ws = Workspace(tmp_path / "ws")
        _running_elsewhere(ws, plan.impacts[0], task)
        assert f"running (slurm job {task} RUNNING)" in _status(tmp_path, capsys)
        subprocess.run(["scancel", "--signal=KILL", "--full", task], check=True)
        while _squeue_state(task) in ("RUNNING", "COMPLETING"):
            assert time.monotonic() < deadline, "the killed task never ended"
            time.sleep(1)
        out = _status(tmp_path, capsys)
        assert "lost (1)" in out and "the task is dead, `campaign run` will redo it" in out, out
    finally:
        subprocess.run(["scancel", job], capture_output=True)


@pytest.mark.liggghts
@pytest.mark.slurm
@pytest.mark.usefixtures("cluster")
def test_smoke_impacts_batched_on_the_cluster(tmp_path):
    ws = tmp_path / "ws"
    env = {**os.environ, "CAMPAIGN_SLURM_POLL_S": "1"}
    result = subprocess.run([sys.executable, "-m", "campaign.cli", "run", str(SMOKE), "--workspace", str(ws),
                             "--executor", "slurm", "--submit", "--wait", "--runs-per-task", "3",
                             "--slurm-time-impacts", "00:20:00", "--slurm-time-beds", "00:30:00"],
                            cwd=ROOT, capture_output=True, text=True, env=env, timeout=900)
    assert result.returncode == 0, result.stderr
    assert "6/6 done" in result.stderr
    statuses = [json.loads(p.read_text()) for p in (ws / "impacts").glob("*/status.json")]
    jobs = [s["slurm_job"] for s in statuses]
    assert len(statuses) == 4 and len(set(jobs)) == 2  # 4 impacts in 2 tasks of 3 and 1
    assert sorted(jobs.count(j) for j in set(jobs)) == [1, 3]
