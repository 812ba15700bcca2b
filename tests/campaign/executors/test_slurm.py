"""The SLURM executor: rendered job arrays against golden files, what they hold, and `campaign run-one`.

Regenerate the golden scripts after a deliberate template change with
    CAMPAIGN_UPDATE_GOLDEN=1 .venv/bin/python -m pytest -q tests/campaign/executors/test_slurm.py
"""

from __future__ import annotations

import io
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from campaign.cli import main
from campaign.errors import WorkspaceBusy
from campaign.executors.arrays import ARRAYS
from campaign.executors.batch import BatchExecutor
from campaign.executors.run_one import run_one
from campaign.executors.slurm import SlurmScheduler, SlurmSettings
from campaign.plan import make_plan
from campaign.spec import load_sweep, read_yaml
from campaign.workspace import Workspace

from ...conftest import IN_CI, ROOT, SWEEPS, slurm_state, slurm_up, smoke_ladder_file

SMOKE = SWEEPS / "smoke.yaml"
GOLDEN = ROOT / "tests" / "fixtures" / "slurm"
GOLDEN_OPTIONS = ["--slurm-partition", "short", "--slurm-time", "00:30:00", "--slurm-account", "geo",
                  "--slurm-cpus", "1"]
UPDATE = os.environ.get("CAMPAIGN_UPDATE_GOLDEN") == "1"


@pytest.fixture(scope="module")
def plan():
    return make_plan(load_sweep(SMOKE))


def normalised(text: str, ws: Path) -> str:
    return text.replace(str(ws), "<WORKSPACE>").replace(sys.executable, "<PYTHON>")


def slurm_run(ws: Path, *extra: str) -> int:
    return main(["run", str(SMOKE), "--workspace", str(ws), "--executor", "slurm", *extra])


def ids(ws: Path, name: str) -> list[str]:
    return (ws / "slurm" / f"{name}.ids").read_text().split()


def campaign(*args: str, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=300, **kw)


def array_task(script: Path, index: int) -> subprocess.CompletedProcess:
    """What SLURM does with one array task: run the script with its task id set."""
    env = {**os.environ, "SLURM_ARRAY_TASK_ID": str(index), "SLURM_ARRAY_JOB_ID": "4242"}
    return subprocess.run(["bash", str(script)], cwd=ROOT, capture_output=True, text=True, env=env, timeout=300)


def mark_done(run_dir: Path) -> None:
    Workspace.set_status(run_dir, state="done", attempt=1, finished="earlier")


# --------------------------------------------------------------------------------- rendered scripts

def test_scripts_match_golden_files(tmp_path, capsys):
    ws = tmp_path / "ws"
    assert slurm_run(ws, *GOLDEN_OPTIONS) == 0
    names = [f"{a}.sh" for a in ARRAYS] + ["submit.sh"]
    for name in names:
        text = normalised((ws / "slurm" / name).read_text(), ws)
        assert "<WORKSPACE>" in text
        if UPDATE:
            GOLDEN.mkdir(parents=True, exist_ok=True)
            (GOLDEN / name).write_text(text)
        assert text == (GOLDEN / name).read_text(), f"{name} differs from tests/fixtures/slurm/{name}"
    for name in names:
        subprocess.run(["bash", "-n", str(ws / "slurm" / name)], check=True)
    out = capsys.readouterr().out
    assert "campaign report" in out and "submit.sh" in out


def test_ids_files_are_the_unfinished_runs_of_the_plan(tmp_path, plan):
    ws = tmp_path / "ws"
    assert slurm_run(ws) == 0
    dry = [b.id for b in plan.beds if b.point["liquid"]["moisture"] == 0]
    wet = [b.id for b in plan.beds if b.point["liquid"]["moisture"] > 0]
    assert len(dry) == 1 and len(wet) == 1 and len(plan.impacts) == 4
    assert ids(ws, "beds_dry") == dry and ids(ws, "beds_wet") == wet
    assert ids(ws, "impacts") == [r.id for r in plan.impacts]
    assert all(b.parent.id in dry for b in plan.beds if b.id in wet)  # relax_dry: the wet bed waits
    for name, n in (("beds_dry", 1), ("beds_wet", 1), ("impacts", 4)):
        script = (ws / "slurm" / f"{name}.sh").read_text()
        assert f"#SBATCH --array=0-{n - 1}\n" in script
        assert "--partition" not in script and "--time" not in script and "--account" not in script
    # the tasks read a copy of the sweep that plans the same runs
    assert [r.id for r in make_plan(load_sweep(ws / "slurm" / "sweep.yaml")).impacts] == ids(ws, "impacts")
    assert json.loads((ws / "sweep.json").read_text())["name"] == "smoke"


def test_done_runs_are_left_out(tmp_path, plan, capsys, monkeypatch):
    # a status written by hand has no outputs record, which is damage (tests/end_to_end/test_faults.py); this test
    # is about which arrays a done run leaves out, so the runs marked done are taken as whole
    monkeypatch.setattr("campaign.integrity.damage", lambda ws, run, status=None: None)
    ws = tmp_path / "ws"
    assert slurm_run(ws) == 0
    dry_bed = next(b for b in plan.beds if b.parent is None)
    on_dry = [r for r in plan.impacts if r.bed.id == dry_bed.id]
    mark_done(Workspace(ws).bed_dir(dry_bed.id))
    mark_done(Workspace(ws).impact_dir(on_dry[0].id))
    assert slurm_run(ws) == 0
    folder = ws / "slurm"
    assert not (folder / "beds_dry.sh").exists() and not (folder / "beds_dry.ids").exists()
    assert ids(ws, "impacts") == [r.id for r in plan.impacts if r.id != on_dry[0].id]
    submit = (folder / "submit.sh").read_text()
    assert "beds_dry" not in submit
    assert re.search(r"beds_wet=\$\(sbatch --parsable \S*beds_wet\.sh", submit)  # its parent is done
    assert "--dependency=afterany:$beds_wet " in submit
    # all done: nothing to submit, and no stale script is left to submit by mistake
    for bed in plan.beds:
        mark_done(Workspace(ws).bed_dir(bed.id))
    for run in plan.impacts:
        mark_done(Workspace(ws).impact_dir(run.id))
    capsys.readouterr()
    assert slurm_run(ws) == 1  # all done: the tables follow, and leave out these runs that made no dumps
    assert "nothing to submit" in capsys.readouterr().out
    assert sorted(p.name for p in folder.iterdir()) == ["logs", "sweep.yaml"]


def test_submit_chains_the_arrays_with_afterany(tmp_path, monkeypatch, capsys):
    fake = tmp_path / "bin"
    fake.mkdir()
    calls = tmp_path / "calls.txt"
    (fake / "sbatch").write_text(
        "#!/bin/bash\n"
        f'echo "$*" >> {calls}\n'
        f'n=$(wc -l < {calls})\n'
        'echo "$((100 + n));cluster1"\n')  # --parsable prints jobid;cluster on federated setups
    (fake / "sbatch").chmod(0o755)
    (fake / "scontrol").write_text("#!/bin/bash\necho 'MaxArraySize            = 1001'\n")
    (fake / "scontrol").chmod(0o755)
    monkeypatch.setenv("PATH", f"{fake}{os.pathsep}{os.environ['PATH']}")
    ws = tmp_path / "ws"
    assert slurm_run(ws, "--submit") == 0
    lines = calls.read_text().splitlines()
    assert len(lines) == 3
    assert lines[0] == f"--parsable {ws}/slurm/beds_dry.sh"
    assert lines[1] == f"--parsable --dependency=afterany:101 {ws}/slurm/beds_wet.sh"
    assert lines[2] == f"--parsable --dependency=afterany:101:102 {ws}/slurm/impacts.sh"
    out = capsys.readouterr().out
    assert "submitted impacts: job 103" in out and "campaign report" in out


def test_submit_without_sbatch_says_how(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path))  # no sbatch here
    ws = tmp_path / "ws"
    assert slurm_run(ws, "--submit") == 3
    err = capsys.readouterr().err
    assert "sbatch is not on PATH" in err and f"bash {ws}/slurm/submit.sh" in err
    assert (ws / "slurm" / "submit.sh").exists()


@pytest.mark.parametrize("args, message", [
    (["--slurm-partition", "short;rm -rf ~"], "--slurm-partition"),
    (["--slurm-time", "2h"], "HH:MM:SS"),
    (["--slurm-time", "00:00:00"], "above zero"),
    (["--slurm-account", "geo lab"], "--slurm-account"),
    (["--slurm-cpus", "0"], "--slurm-cpus"),
    # a trailing newline would end the #SBATCH line (a `$` with `match` lets it through)
    (["--slurm-partition", "short\n"], "--slurm-partition"),
    (["--slurm-time", "01:00:00\n"], "HH:MM:SS"),
    (["--slurm-account", "geo\n"], "--slurm-account"),
    # extra options and setup lines: refused before a script is written
    (["--slurm-extra=--time=01:00:00"], "the scripts set --time themselves; use --slurm-time"),
    (["--slurm-extra=--array=0-3"], "the scripts set --array themselves"),
    (["--slurm-extra=qos normal"], "an sbatch option as --name or --name=value"),
    (["--slurm-extra=--comment=a;rm -rf ~"], "an sbatch option as --name or --name=value"),
    (["--slurm-setup", "module load x\nexit 0"], "one shell line, without line breaks"),
])
def test_bad_slurm_options_are_refused(tmp_path, capsys, args, message):
    ws = tmp_path / "ws"
    assert slurm_run(ws, *args) == 2
    assert message in capsys.readouterr().err
    assert not (ws / "slurm").exists()


def test_slurm_options_need_the_slurm_executor(tmp_path, capsys):
    assert main(["run", str(SMOKE), "--workspace", str(tmp_path / "ws"), "--slurm-time", "01:00:00"]) == 2
    assert "--slurm-time needs --executor slurm" in capsys.readouterr().err


def test_options_are_validated_in_the_library():
    assert SlurmSettings(partition="short,long", time="1-12:00:00", account="geo_1", cpus=2).problems() == []
    assert len(SlurmSettings(partition="", time="12h", account="-x", cpus=True).problems()) == 4
    assert SlurmSettings(time="12:00").problems() == []  # MM:SS, as sbatch takes it
    assert len(SlurmSettings(partition="short\n", time="01:00:00\n", account="geo\n").problems()) == 3


def test_workspace_path_is_quoted_or_refused(tmp_path, plan, capsys):
    odd = tmp_path / "my runs 'v2' $HOME" / "ws"
    assert slurm_run(odd) == 0
    script = odd / "slurm" / "impacts.sh"
    subprocess.run(["bash", "-n", str(script)], check=True)
    # the task of an impact whose bed is not settled: quoting carries the path, run-one refuses it
    task = array_task(script, 0)
    assert task.returncode == 1, task.stderr
    assert f"needs bed {plan.impacts[0].bed.id}, which is not done" in task.stderr
    assert not (odd / "impacts").exists()
    capsys.readouterr()
    assert slurm_run(tmp_path / "100%" / "ws") == 2
    assert "#SBATCH" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------ run-one

def test_run_one_refuses_an_id_not_in_the_plan(tmp_path):
    result = campaign("run-one", str(SMOKE), "--workspace", str(tmp_path / "ws"), "--impact", "0123456789abcdef")
    assert result.returncode == 2
    assert "no impact '0123456789abcdef' in the plan of sweep 'smoke'" in result.stderr
    result = campaign("run-one", str(SMOKE), "--workspace", str(tmp_path / "ws"), "--bed", "nosuchbed")
    assert result.returncode == 2 and "no bed 'nosuchbed'" in result.stderr
    assert campaign("run-one", str(SMOKE), "--workspace", str(tmp_path / "ws")).returncode == 2  # neither


def test_run_one_of_an_impact_before_its_bed_exits_1_naming_the_bed(tmp_path, plan):
    run = plan.impacts[0]
    result = campaign("run-one", str(SMOKE), "--workspace", str(tmp_path / "ws"), "--impact", run.id)
    assert result.returncode == 1
    assert f"impact {run.id} needs bed {run.bed.id}, which is not done (pending)" in result.stderr
    assert not Workspace(tmp_path / "ws").impact_dir(run.id).exists()  # a pending bed: nothing recorded


def test_run_one_of_a_wet_bed_before_its_dry_parent(tmp_path, plan):
    wet = next(b for b in plan.beds if b.parent is not None)
    err = io.StringIO()
    assert run_one(plan, Workspace(tmp_path / "ws"), bed_id=wet.id, err=err) == 1
    assert f"wet bed {wet.id} needs bed {wet.parent.id}" in err.getvalue()


def test_run_one_after_a_failed_bed_records_why(tmp_path, plan):
    ws = Workspace(tmp_path / "ws")
    run = plan.impacts[0]
    ws.set_status(ws.bed_dir(run.bed.id), state="failed", attempt=1, error="ERROR: Lost atoms: original 120")
    err = io.StringIO()
    assert run_one(plan, ws, impact_id=run.id, err=err) == 1
    assert f"needs bed {run.bed.id}, which is not done (failed: ERROR: Lost atoms" in err.getvalue()
    status = ws.status(ws.impact_dir(run.id))
    assert status["state"] == "failed" and status["error"].startswith(f"bed {run.bed.id} failed: ERROR: Lost atoms")


def test_run_one_waits_for_no_local_campaign(tmp_path, plan):
    ws = Workspace(tmp_path / "ws")
    err = io.StringIO()
    with ws.lock():
        assert run_one(plan, ws, bed_id=plan.beds[0].id, err=err) == 3
    assert "a local `campaign run` is using this workspace" in err.getvalue()


def test_slurm_run_refuses_while_a_local_campaign_runs(tmp_path, plan):
    ws = Workspace(tmp_path / "ws")
    executor = BatchExecutor(SlurmScheduler(), sweep_file=SMOKE, out=io.StringIO(), err=io.StringIO())
    with ws.lock(), pytest.raises(WorkspaceBusy, match="is using this workspace") as err:
        executor.run(plan, ws)
    assert err.value.exit_code == 3


@pytest.mark.liggghts
def test_run_one_settles_the_dry_bed_then_an_impact_on_it(tmp_path, plan):
    ws = tmp_path / "ws"
    assert slurm_run(ws) == 0
    bed = next(b for b in plan.beds if b.parent is None)
    result = campaign("run-one", str(SMOKE), "--workspace", str(ws), "--bed", bed.id)
    assert result.returncode == 0, result.stderr
    bed_status = Workspace(ws).status(Workspace(ws).bed_dir(bed.id))
    assert bed_status["state"] == "done" and bed_status["grains"] == 120
    # an impact on it, as its array task runs it: line i+1 of impacts.ids
    run = next(r for r in plan.impacts if r.bed.id == bed.id)
    task = array_task(ws / "slurm" / "impacts.sh", ids(ws, "impacts").index(run.id))
    assert task.returncode == 0, task.stderr
    assert f"impact {run.id} on " in task.stdout and f"impact {run.id}: done" in task.stdout
    case = Workspace(ws).impact_dir(run.id)
    assert json.loads((case / "status.json").read_text())["state"] == "done"
    assert (case / "splash.json").exists()
    # a task that runs again (a requeue, a double submission) leaves a done run alone
    again = campaign("run-one", str(SMOKE), "--workspace", str(ws), "--bed", bed.id)
    assert again.returncode == 0 and "already done" in again.stdout
    assert Workspace(ws).status(Workspace(ws).bed_dir(bed.id))["finished"] == bed_status["finished"]
    # and the next slurm run leaves both out
    assert slurm_run(ws) == 0
    assert not (ws / "slurm" / "beds_dry.ids").exists() and run.id not in ids(ws, "impacts")


# ---------------------------------------------------------------------- extends: and convergence studies

def test_a_sweep_that_extends_another_is_snapshotted_whole(tmp_path, capsys):
    (tmp_path / "smoke.yaml").write_text(SMOKE.read_text())  # extends: stays inside the sweep's folder
    child = tmp_path / "child.yaml"
    child.write_text("extends: smoke.yaml\nname: smoke_child\nimpact:\n  repeats: 1\n")
    ws = tmp_path / "ws"
    assert main(["run", str(child), "--workspace", str(ws), "--executor", "slurm"]) == 0, capsys.readouterr().err
    snapshot = ws / "slurm" / "sweep.yaml"
    assert "extends" not in read_yaml(snapshot.read_text())  # its folder does not hold the base file
    theirs, ours = make_plan(load_sweep(snapshot)), make_plan(load_sweep(child))
    assert [r.id for r in theirs.impacts] == [r.id for r in ours.impacts] and ids(ws, "impacts")
    plain = tmp_path / "plain"  # a sweep without extends: is copied as written, comments and all
    assert slurm_run(plain) == 0
    assert (plain / "slurm" / "sweep.yaml").read_text() == SMOKE.read_text()


@pytest.mark.liggghts
def test_a_convergence_study_runs_as_slurm_arrays_and_tables_as_a_local_one(tmp_path, capsys):
    from campaign.converge import make_study

    ladder = smoke_ladder_file(tmp_path)
    ws = tmp_path / "ws"
    assert main(["converge", str(ladder), "--workspace", str(ws), "--executor", "slurm"]) == 0
    out = capsys.readouterr().out
    assert f"campaign converge --no-run {ladder} --workspace {ws}" in out  # the next step, not `report`
    merged = make_study(load_sweep(ladder)).merged_plan()
    faithful = ids(ws, "impacts_faithful")  # the faithful rung's, in their own array (their own --time)
    assert len(merged.impacts) == 6 and len(faithful) == 3
    assert sorted(ids(ws, "impacts") + faithful) == sorted(r.id for r in merged.impacts)
    assert "campaign converge --no-run" in (ws / "slurm" / "submit.sh").read_text()
    submit = (ws / "slurm" / "submit.sh").read_text()
    for name in re.findall(r"^(\w+)=\$\(sbatch", submit, re.M):  # what SLURM does, array after array
        for index in range(len(ids(ws, name))):
            task = array_task(ws / "slurm" / f"{name}.sh", index)
            assert task.returncode == 0, task.stdout + task.stderr
    status = campaign("status", str(ladder), "--workspace", str(ws))  # the study's runs, every rung's
    assert status.returncode == 0 and "every rung" in status.stdout
    assert re.search(r"^impact\s+6$", status.stdout, re.M) and re.search(r"^bed\s+\d+$", status.stdout, re.M)
    again = campaign("converge", str(ladder), "--workspace", str(ws), "--no-run")
    assert again.returncode == 0, again.stderr
    local = tmp_path / "local"
    here = campaign("converge", str(ladder), "--workspace", str(local), "-j", "2")
    assert here.returncode == 0, here.stderr
    same = ["rung", "observable", "group", "n_pairs", "diff_mean", "reference_mean"]
    cluster = pd.read_csv(ws / "tables" / "convergence.csv")[same]
    pd.testing.assert_frame_equal(cluster, pd.read_csv(local / "tables" / "convergence.csv")[same])
    assert (cluster.query("rung == 'coarse' and observable == 'e_r' and group == 'all'").n_pairs == 3).all()


def test_slurm_options_of_a_study_need_the_slurm_executor_too(tmp_path, capsys):
    ws = tmp_path / "ws"
    code = main(["converge", str(smoke_ladder_file(tmp_path)), "--workspace", str(ws), "--slurm-cpus", "2", "--submit"])
    assert code == 2 and "--slurm-cpus, --submit need --executor slurm" in capsys.readouterr().err
    assert not ws.exists()  # refused before anything ran


def test_extra_sbatch_options_and_setup_lines_reach_every_array_script(tmp_path):
    ws = tmp_path / "ws"
    assert slurm_run(ws, "--slurm-extra=--qos=normal", "--slurm-extra=--mem=4G", "--slurm-setup",
                     "module load liggghts", "--slurm-setup", "source ~/venv/bin/activate") == 0
    for name in ARRAYS:
        script = (ws / "slurm" / f"{name}.sh").read_text()
        assert "#SBATCH --qos=normal\n#SBATCH --mem=4G\n" in script
        setup = script.index("module load liggghts\nsource ~/venv/bin/activate\n")
        assert script.index("set -euo pipefail") < setup < script.index("exec ")  # in order, before the run


def test_jobs_default_to_the_cpus_this_process_may_use(monkeypatch):
    from campaign import cli

    monkeypatch.setattr(cli.os, "sched_getaffinity", lambda pid: {0, 3, 5}, raising=False)
    assert cli.usable_cpus() == 3
    assert cli._parser().parse_args(["run", str(SMOKE)]).jobs == 3


def test_the_flags_come_from_the_settings_dataclass_with_the_documented_names():
    """--slurm-* are made from SlurmSettings' fields: the names the README and users' scripts give, each
    defaulting to None on the command line (so a misplaced one can be named), the dataclass's default after."""
    from dataclasses import fields

    from campaign.cli import _parser
    from campaign.executors.settings import settings_from

    run = _parser().parse_args(["run", str(SMOKE), "--executor", "slurm"])
    flags = ["--slurm-partition", "--slurm-time", "--slurm-time-beds", "--slurm-time-impacts",
             "--slurm-time-faithful", "--slurm-account", "--slurm-cpus", "--slurm-throttle",
             "--slurm-max-array-size", "--slurm-extra", "--slurm-setup"]
    assert [f"--slurm-{f.name.replace('_', '-')}" for f in fields(SlurmSettings)] == flags
    assert all(getattr(run, flag[2:].replace("-", "_")) is None for flag in flags)
    assert settings_from(run, "slurm", SlurmSettings) == SlurmSettings() and SlurmSettings().cpus == 1
    given = _parser().parse_args(["run", str(SMOKE), "--executor", "slurm", "--slurm-cpus", "4",
                                  "--slurm-time", "01:00:00"])
    assert settings_from(given, "slurm", SlurmSettings) == SlurmSettings(time="01:00:00", cpus=4)


# -------------------- folded in from tests/test_slurm_cluster.py (before the tests mirrored the packages)
# The SLURM executor on a real one-node cluster (`make slurm-up`; .ci/run brings it up and down).
#
# The same runs as the local executor; a cancelled or over-time task is failed with that reason, never
# done, and the next submission reruns only it; a campaign may start on one executor and finish on the
# other.


COMPARED = ["case_id", "run_id", "e_r", "n_ej", "v_ej", "energy_ratio"]


@pytest.fixture
def cluster():
    if not slurm_up(wait_s=180.0 if IN_CI else 0.0):
        if IN_CI:
            pytest.fail("CI=true but no SLURM cluster answers with a usable node within 180 s (.ci/run starts "
                        f"one with make slurm-up); sinfo says {slurm_state()!r}")
        pytest.skip("no SLURM cluster answers here (make slurm-up starts one)")


def cluster_campaign(*args: str, timeout: float = 900) -> subprocess.CompletedProcess:
    env = {**os.environ, "CAMPAIGN_SLURM_POLL_S": "1"}
    return subprocess.run([sys.executable, "-m", "campaign.cli", *args], cwd=ROOT, capture_output=True, text=True,
                          env=env, timeout=timeout)


def runs_csv(ws: Path) -> pd.DataFrame:
    return pd.read_csv(ws / "tables" / "runs.csv").sort_values("run_id").reset_index(drop=True)


def assert_same_runs(a: pd.DataFrame, b: pd.DataFrame) -> None:
    assert len(a) == len(b) and len(a) > 0
    pd.testing.assert_frame_equal(a[COMPARED], b[COMPARED])


@pytest.fixture(scope="module")
def local_smoke(tmp_path_factory):
    ws = tmp_path_factory.mktemp("local") / "ws"
    result = cluster_campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "-j", "2")
    assert result.returncode == 0, result.stderr
    return runs_csv(ws)


@pytest.mark.liggghts
@pytest.mark.slurm
@pytest.mark.usefixtures("cluster")
def test_smoke_through_slurm_gives_the_local_runs(tmp_path, local_smoke):
    ws = tmp_path / "ws"
    result = cluster_campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "--executor", "slurm",
                      "--submit", "--wait", "--slurm-extra=--comment=campaign-test",
                      "--slurm-setup", "echo campaign-setup-ran")
    assert result.returncode == 0, result.stderr
    assert "submitted impacts: job" in result.stdout and "6/6 done" in result.stderr
    assert_same_runs(runs_csv(ws), local_smoke)
    logs = [p.read_text() for p in (ws / "slurm" / "logs").glob("*")]
    assert logs and all("campaign-setup-ran" in text for text in logs)  # every task ran the setup line


@pytest.mark.liggghts
@pytest.mark.slurm
@pytest.mark.usefixtures("cluster")
def test_a_campaign_started_on_one_executor_finishes_on_the_other(tmp_path, local_smoke):
    ws = tmp_path / "ws"
    first = cluster_campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "-j", "2")
    assert first.returncode == 0, first.stderr
    impacts = sorted((ws / "impacts").iterdir())
    for run_dir in impacts[:2]:  # undo half of the local campaign: SLURM finishes it
        (run_dir / "status.json").unlink()
    second = cluster_campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "--executor", "slurm",
                      "--submit", "--wait")
    assert second.returncode == 0, second.stderr
    assert "1 job arrays for 2 unfinished runs" in second.stdout
    assert_same_runs(runs_csv(ws), local_smoke)
    for run_dir in impacts[2:]:  # and the other way round: the local executor finishes a SLURM campaign
        (run_dir / "status.json").unlink()
    third = cluster_campaign("run", str(SWEEPS / "smoke.yaml"), "--workspace", str(ws), "-j", "2")
    assert third.returncode == 0, third.stderr
    assert_same_runs(runs_csv(ws), local_smoke)


def _slow_sweep(tmp_path: Path) -> Path:
    """Two dry impacts of many seconds each: one to cancel, one to run out of its time limit."""
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data.update(name="slow")
    data["liquid"]["moisture"] = 0
    data["impact"]["t_end_s"] = 12.0  # minutes of LIGGGHTS: well past the 1-minute limit
    data["output"] = {"full_dump_interval_s": 0.5, "motion_dump_interval_s": 0.01, "pair_dump_interval_s": None}
    path = tmp_path / "slow.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _statuses(ws: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in (ws / "impacts").glob("*/status.json")}


def _wait_running(ws: Path, n: int, timeout: float = 300) -> list[str]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        running = [k for k, v in _statuses(ws).items() if v.get("state") == "running"]
        if len(running) >= n:
            return running
        time.sleep(0.5)
    pytest.fail(f"fewer than {n} impacts ever ran at once")


def _jobs_of(ws: Path) -> dict[str, str]:
    """array task 'jobid_index' -> run id, from squeue and the ids files."""
    out = subprocess.run(["squeue", "-h", "-o", "%i %j"], capture_output=True, text=True).stdout
    ids = (ws / "slurm" / "impacts.ids").read_text().split()
    tasks = {}
    for line in out.splitlines():
        job, name = line.split()
        if name.endswith("impacts") and "_" in job and "[" not in job:
            tasks[job] = ids[int(job.split("_")[1])]
    return tasks


@pytest.mark.liggghts
@pytest.mark.slurm
@pytest.mark.usefixtures("cluster")
def test_cancelled_and_over_time_tasks_are_failed_and_only_they_are_resubmitted(tmp_path):
    sweep, ws = _slow_sweep(tmp_path), tmp_path / "ws"
    submit = cluster_campaign("run", str(sweep), "--workspace", str(ws), "--executor", "slurm", "--submit",
                      "--slurm-time", "00:01:00")
    assert submit.returncode == 0, submit.stderr
    _wait_running(ws, 2)
    tasks = _jobs_of(ws)
    assert len(tasks) == 2
    cancelled_task, cancelled = sorted(tasks.items())[0]
    SlurmScheduler().cancel([cancelled_task])  # scancel
    deadline = time.monotonic() + 240  # the other task runs out of its 1-minute limit
    while subprocess.run(["squeue", "-h"], capture_output=True, text=True).stdout.strip():
        assert time.monotonic() < deadline, "the over-time task was never stopped"
        time.sleep(2)
    states = _statuses(ws)
    assert all(v["state"] == "failed" and v["reason"] == "terminated" for v in states.values()), states
    assert "SIGTERM" in states[cancelled]["error"]
    status = cluster_campaign("status", str(sweep), "--workspace", str(ws))
    assert status.returncode == 1 and "failed: terminated (2)" in status.stdout
    again = cluster_campaign("run", str(sweep), "--workspace", str(ws), "--executor", "slurm")  # written, not submitted
    assert again.returncode == 0, again.stderr
    assert sorted((ws / "slurm" / "impacts.ids").read_text().split()) == sorted(states)
    assert not (ws / "slurm" / "beds_dry.ids").exists()  # the bed finished: not resubmitted


@pytest.mark.liggghts
@pytest.mark.slurm
@pytest.mark.usefixtures("cluster")
def test_a_convergence_study_runs_on_the_cluster(tmp_path):
    ladder = smoke_ladder_file(tmp_path)
    ws = tmp_path / "ws"
    result = cluster_campaign("converge", str(ladder), "--workspace", str(ws), "--executor", "slurm", "--submit", "--wait")
    assert result.returncode == 0, result.stderr
    assert "submitted impacts: job" in result.stdout and "| coarse |" in result.stdout  # tables after the jobs
    table = pd.read_csv(ws / "tables" / "convergence.csv")
    row = table.query("rung == 'coarse' and observable == 'e_r' and group == 'all'").iloc[0]
    assert row.reference == "fine" and row.n_pairs == 3 and row.cpu_s_per_impact > 0
    runs = pd.read_csv(ws / "tables" / "convergence_runs.csv")
    assert sorted(runs.rung) == ["coarse"] * 3 + ["fine"] * 3
