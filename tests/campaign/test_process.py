"""Waiting for one LIGGGHTS process and the environment it starts with (campaign/process.py, binary.py).

Pure parts, with a shell for a child: the wait must reap the child with its own exit code and CPU time,
by the pidfd and by the fallback for kernels without one; no timing is asserted.
"""

from __future__ import annotations

import os
import subprocess

import pytest

from campaign import binary, process


@pytest.fixture(params=["pidfd", "fallback"])
def waiter(request, monkeypatch):
    if request.param == "fallback":
        def no_pidfd(pid):
            raise OSError("no pidfd here")
        monkeypatch.setattr(os, "pidfd_open", no_pidfd)
    return request.param


@pytest.mark.parametrize("code", [0, 3])
def test_the_wait_reaps_the_child_with_its_exit_code_and_cpu_time(waiter, code):
    proc = subprocess.Popen(["sh", "-c", f"i=0; while [ $i -lt 20000 ]; do i=$((i+1)); done; exit {code}"])
    usage, peak_mb = process._wait_with_usage(proc)
    assert proc.returncode == code
    assert usage is not None and usage.ru_utime + usage.ru_stime > 0
    assert peak_mb is None or peak_mb > 0
    with pytest.raises(ChildProcessError):  # reaped: nothing left to wait for
        os.waitpid(proc.pid, 0)


def test_a_killed_child_reports_its_signal(waiter):
    proc = subprocess.Popen(["sh", "-c", "kill -9 $$"])
    process._wait_with_usage(proc)
    assert proc.returncode == -9


def test_the_child_starts_without_an_mpi_daemon_unless_the_user_says_otherwise(monkeypatch):
    monkeypatch.delenv("OMPI_MCA_ess_singleton_isolated", raising=False)
    assert binary.child_environment()["OMPI_MCA_ess_singleton_isolated"] == "1"
    monkeypatch.setenv("OMPI_MCA_ess_singleton_isolated", "0")
    assert binary.child_environment()["OMPI_MCA_ess_singleton_isolated"] == "0"
    monkeypatch.delenv("OMPI_MCA_pml", raising=False)
    assert binary.child_environment()["OMPI_MCA_pml"] == "ob1"  # no probing for interconnects
    monkeypatch.setenv("OMPI_MCA_pml", "ucx")
    assert binary.child_environment()["OMPI_MCA_pml"] == "ucx"
    monkeypatch.setenv("CAMPAIGN_TEST_MARKER", "kept")
    assert binary.child_environment()["CAMPAIGN_TEST_MARKER"] == "kept"


def test_each_child_gets_its_own_mpi_session_directory_unless_the_user_sets_one(monkeypatch):
    monkeypatch.delenv("OMPI_MCA_orte_tmpdir_base", raising=False)
    assert "OMPI_MCA_orte_tmpdir_base" not in binary.child_environment()
    assert binary.child_environment("/tmp/own")["OMPI_MCA_orte_tmpdir_base"] == "/tmp/own"
    monkeypatch.setenv("OMPI_MCA_orte_tmpdir_base", "/scratch/mine")
    assert binary.child_environment("/tmp/own")["OMPI_MCA_orte_tmpdir_base"] == "/scratch/mine"


@pytest.mark.liggghts
def test_two_runs_at_once_have_private_mpi_sessions_removed_after_them(tmp_path, monkeypatch):
    """Open MPI singletons share /tmp/ompi.<host>.<uid>/jf.0/1 by default, which the first to exit
    removes; each run has a directory of its own instead, gone when the run is."""
    import tempfile
    import threading
    from pathlib import Path
    monkeypatch.delenv("OMPI_MCA_orte_tmpdir_base", raising=False)
    dirs = [tmp_path / f"run{i}" for i in range(2)]
    results = {}
    for d in dirs:
        d.mkdir()
        (d / "in.t").write_text("units si\nshell printenv OMPI_MCA_orte_tmpdir_base > mpi_base.txt\nshell sleep 0.3\n")
    threads = [threading.Thread(target=lambda d=d: results.update({d: process.run_liggghts(d, "in.t")})) for d in dirs]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    bases = [(d / "mpi_base.txt").read_text().strip() for d in dirs]
    assert all(results[d].returncode == 0 and results[d].error is None for d in dirs), results
    assert len(set(bases)) == 2 and all(Path(b).parent == Path(tempfile.gettempdir()) for b in bases)
    assert all(Path(b).name.startswith("campaign-mpi-") and not Path(b).exists() for b in bases)
