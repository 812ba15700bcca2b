"""A campaign's folder on disk: where each run lives, its status, and the lock one campaign holds.

The names and shapes of the files are analysis/files.py's (the file contract, shared with the
analysis). A run is finished exactly when its status.json says "done"; status.json is the last file
written and always by rename, so a killed campaign leaves each run either done or visibly not done.
"""

from __future__ import annotations

import errno
import fcntl
import os
import shutil
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from analysis.files import (
    BEDS,
    DONE,
    FAILED,
    FIGURES,
    RUNNING,
    STATUS,
    TABLES,
    atomic_write_json,
    atomic_write_text,
    impacts_dir,
    read_json,
    read_status,
)

from .errors import WorkspaceBusy, WorkspaceUnusable

if TYPE_CHECKING:
    from .bedstore import BedStore

__all__ = ["DONE", "FAILED", "RUNNING", "Workspace", "atomic_write_json", "atomic_write_text", "read_json",
           "reset_run_dir"]


class Workspace:
    def __init__(self, root: Path, bed_store: BedStore | None = None):
        self.root = Path(root)
        self.bed_store = bed_store
        """Where finished beds are shared with other workspaces (campaign/bedstore.py); None: no store."""
        self.reset_at: dict[Path, float] = {}
        """When each run directory was last reset (time.monotonic), for the tool's own time per run."""

    def bed_dir(self, bed_id: str) -> Path:
        return self.root / BEDS / bed_id

    def impact_dir(self, run_id: str) -> Path:
        return impacts_dir(self.root) / run_id

    @property
    def tables_dir(self) -> Path:
        return self.root / TABLES

    @property
    def figures_dir(self) -> Path:
        return self.root / FIGURES

    @staticmethod
    def status(run_dir: Path) -> dict[str, Any]:
        return read_status(run_dir)

    def is_done(self, run_dir: Path) -> bool:
        return self.status(run_dir).get("state") == DONE

    @staticmethod
    def set_status(run_dir: Path, **status: Any) -> None:
        atomic_write_json(run_dir / STATUS, status)

    def reset(self, run_dir: Path) -> int:
        """Empty a run directory left unfinished; return how many attempts were made before."""
        self.reset_at[run_dir] = time.monotonic()
        return reset_run_dir(run_dir)

    def check_usable(self) -> None:
        """The workspace folder can be made and written into; else WorkspaceUnusable with the reason."""
        if self.root.exists() and not self.root.is_dir():
            raise WorkspaceUnusable(f"{self.root}: the workspace is a file, not a folder; choose another --workspace")
        try:
            self.root.mkdir(parents=True, exist_ok=True)
            probe = self.root / f".probe.{os.getpid()}"
            try:
                probe.write_text("ok")
            finally:
                probe.unlink(missing_ok=True)
        except OSError as exc:
            raise WorkspaceUnusable(f"{self.root}: cannot write into the workspace ({os_reason(exc)}); "
                                    "choose another --workspace") from None

    @contextmanager
    def lock(self) -> Iterator[None]:
        """One campaign process per workspace; the kernel drops the lock if the process dies."""
        self.check_usable()
        fh = open(self.root / ".lock", "w")
        try:
            try:
                fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise WorkspaceBusy(f"{self.root}: another campaign process is using this workspace") from None
            yield
        finally:
            fh.close()


def os_reason(exc: OSError) -> str:
    """An OSError in the words a user acts on."""
    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        return "no space left on the device"
    if exc.errno in (errno.EROFS, errno.EACCES, errno.EPERM):
        return "read-only or not permitted"
    if exc.errno in (errno.ENOTDIR, errno.EEXIST):
        return "a file stands where a folder must be"
    if exc.errno == errno.EISDIR:
        return "a folder stands where a file must be"
    return exc.strerror or str(exc)


def reset_run_dir(run_dir: Path) -> int:
    """Empty a run directory; return how many attempts its status.json counted."""
    previous = read_json(run_dir / STATUS) or {}
    if run_dir.exists():
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True)
    return int(previous.get("attempt", 0))


