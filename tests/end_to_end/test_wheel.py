"""The package as a user installs it: a wheel built from the sources, installed into a new virtual
environment, runs the smoke campaign from a folder outside the checkout (issue 29, item 1).

The wheel is built offline (`pip wheel --no-deps --no-build-isolation`, setuptools from this venv) from a
copy of only what pyproject.toml packages, so the build leaves nothing in the checkout and a file the
wheel needs but does not list fails here. The new environment sees this venv's dependencies through a
.pth line (what `--system-site-packages` does for a system Python), so nothing is downloaded; `campaign`
itself is the wheel's, and the test checks that it is.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pandas as pd
import pytest

from campaign import __version__

from ..conftest import ROOT, SWEEPS

PACKAGED = ("pyproject.toml", "README.md", "LICENSE", "campaign", "analysis", "templates")
"""What the wheel is built from: the two packages, the templates mapped into campaign, the metadata."""


def _run(*args, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    done = subprocess.run([str(a) for a in args], cwd=cwd, capture_output=True, text=True, timeout=600, env=env)
    assert done.returncode == 0, f"{args}\n{done.stdout}\n{done.stderr}"
    return done


def _build_wheel(tmp: Path) -> Path:
    src = tmp / "src"
    src.mkdir()
    for name in PACKAGED:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(ROOT / name, src / name)
    _run(sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "--no-build-isolation", "-w", tmp / "dist",
         src, cwd=tmp)
    (wheel,) = (tmp / "dist").glob("campaign-*.whl")
    return wheel


def _install(wheel: Path, tmp: Path) -> Path:
    venv = tmp / "venv"
    _run(sys.executable, "-m", "venv", "--without-pip", venv, cwd=tmp)
    python = venv / "bin" / "python"
    _run(sys.executable, "-m", "pip", "--python", python, "install", "-q", "--no-deps", "--no-index", wheel, cwd=tmp)
    site = Path(_run(python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])", cwd=tmp).stdout.strip())
    (site / "zz_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return venv


@pytest.mark.liggghts
def test_a_wheel_installed_elsewhere_runs_the_smoke_campaign(tmp_path):
    wheel = _build_wheel(tmp_path)
    names = zipfile.ZipFile(wheel).namelist()
    assert {n.split("/")[0] for n in names if not n.startswith("campaign-")} == {"campaign", "analysis"}
    assert {"campaign/templates/bed.in.j2", "campaign/templates/partials/contact.j2",
            "campaign/templates/slurm/array.sh.j2", "analysis/templates/report.html.j2"} <= set(names)

    venv = _install(wheel, tmp_path)
    user = tmp_path / "elsewhere"
    (user / "sweeps").mkdir(parents=True)
    shutil.copy2(SWEEPS / "smoke.yaml", user / "sweeps" / "smoke.yaml")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "CAMPAIGN_TEMPLATES")}
    cli = venv / "bin" / "campaign"
    assert _run(cli, "--version", cwd=user, env=env).stdout.strip() == f"campaign {__version__}"
    where = _run(venv / "bin" / "python", "-c", "import campaign.render as r; print(r.__file__, r.TEMPLATE_DIR)",
                 cwd=user, env=env).stdout.split()
    assert all(Path(p).is_relative_to(venv) for p in where), where

    _run(cli, "run", "sweeps/smoke.yaml", "-j", "2", cwd=user, env=env)
    tables = user / "runs" / "smoke" / "tables"
    runs = pd.read_csv(tables / "runs.csv")
    assert len(runs) == 4 and runs.e_r.notna().all()
    assert len(pd.read_parquet(tables / "runs.parquet")) == 4
    assert len(pd.read_csv(tables / "summary.csv")) == 4
