"""Finding the Debian LIGGGHTS binary and reading its version banner, once per campaign."""

from __future__ import annotations

import functools
import os
import shutil
import subprocess
import tempfile

from .errors import BinaryMissing

__all__ = ["BinaryMissing", "child_environment", "liggghts_path", "private_mpi_session", "stdbuf_prefix",
           "version_banner"]

INSTALL_HINT = (
    "install it with: sudo apt-get install -y --no-install-recommends liggghts "
    "(Debian/Ubuntu; without --no-install-recommends it also pulls in ParaView), "
    "or point CAMPAIGN_LIGGGHTS at a LIGGGHTS 3.8 binary"
)


def liggghts_path() -> str:
    """The LIGGGHTS binary (CAMPAIGN_LIGGGHTS, else `liggghts` on PATH), refused unless its `-h` prints
    LIGGGHTS's banner: a wrong binary would fail every run instead of stopping before the first."""
    name = os.environ.get("CAMPAIGN_LIGGGHTS", "liggghts")
    path = shutil.which(name)
    if path is None:
        raise BinaryMissing(f"LIGGGHTS binary '{name}' not found on PATH; {INSTALL_HINT}")
    if not version_banner(path).startswith("LIGGGHTS"):
        raise BinaryMissing(f"{path} is not a LIGGGHTS binary: `{name} -h` printed no LIGGGHTS banner; {INSTALL_HINT}")
    return path


def stdbuf_prefix() -> list[str]:
    """LIGGGHTS loses its ERROR lines when stdout is a pipe or file unless it is line-buffered."""
    stdbuf = shutil.which("stdbuf")
    return [stdbuf, "-oL", "-eL"] if stdbuf else []


SINGLETON_MPI = {"OMPI_MCA_ess_singleton_isolated": "1", "OMPI_MCA_pml": "ob1"}
"""The Debian binary is linked to Open MPI: started without mpirun, it spawns an `orted` daemon first,
0.5 s of wall per run with the cores idle (0.35 s isolated, Open MPI 4.1 here). A one-process run
needs no daemon, and no network transport: choosing one (Open MPI tries UCX and libfabric's OFI, which
probe for fast interconnects) was most of what was left, 0.27 s against 0.06 s per start with pml ob1
(the shared-memory and TCP layer; a one-process run sends nothing through it, and its dumps are the same
to the byte). A user's own setting of either variable wins."""


def child_environment(mpi_session_base: str | None = None) -> dict[str, str]:
    """The environment one LIGGGHTS process of a campaign starts with.

    `mpi_session_base` is a directory of this process's own for Open MPI's session files. Without one
    every singleton uses the same /tmp/ompi.<host>.<uid>/jf.0/1 tree, which the first to exit removes:
    a run starting then fails in MPI_Init ("A call to mkdir was unable to create the desired directory",
    no ERROR line; seen once in a CI run of the test suite on 2026-12-18, in a test that starts many
    short runs two at a time)."""
    own = {"OMPI_MCA_orte_tmpdir_base": mpi_session_base} if mpi_session_base else {}
    return {**SINGLETON_MPI, **own, **os.environ}


def private_mpi_session() -> tempfile.TemporaryDirectory:
    """A directory of one LIGGGHTS process's own for Open MPI's session files (child_environment), removed
    when the process is done."""
    return tempfile.TemporaryDirectory(prefix="campaign-mpi-", ignore_cleanup_errors=True)


@functools.lru_cache(maxsize=4)
def version_banner(path: str) -> str:
    try:
        with private_mpi_session() as session:
            out = subprocess.run([path, "-log", "none", "-h"], capture_output=True, text=True, timeout=30,
                                 env=child_environment(session)).stdout
    except (OSError, subprocess.TimeoutExpired) as exc:
        return f"unknown ({exc})"
    for line in out.splitlines():
        if line.startswith("LIGGGHTS"):
            return line.strip()
    return "unknown"
