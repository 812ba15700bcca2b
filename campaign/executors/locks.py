"""The locks that keep a workspace to one writer: array tasks share the workspace's lock, which a local
`campaign run` (and the writing of job scripts) holds alone, and each run has a lock of its own."""

from __future__ import annotations

import errno
import fcntl
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TextIO

from ..workspace import Workspace


@contextmanager
def file_lock(path: Path, exclusive: bool, err: TextIO) -> Iterator[bool]:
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


def workspace_lock(ws: Workspace, exclusive: bool, err: TextIO):
    """The same .lock as Workspace.lock(): array tasks share it, a local `campaign run` excludes them."""
    return file_lock(ws.root / ".lock", exclusive, err)


def run_lock(ws: Workspace, run_id: str, err: TextIO):
    """One process per run: a run submitted twice is not run twice at once."""
    return file_lock(ws.root / ".locks" / f"{run_id}.lock", True, err)
