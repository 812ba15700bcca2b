"""Checksums of the files a run made: content, not size, tells whether a file is still the one made.

A dump edited in place keeps its size; a size-only record let such an edit reach the tables at the next
re-analysis. Workspaces of earlier versions recorded sizes only: such a record is still checked by size.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Any

from analysis.files import STATEPOINT

CHECKSUM = "sha256"
"""hashlib's SHA-256: with the CPU's SHA extensions 1.1 GB/s here, three times blake2b (0.37 GB/s)."""

_digests: dict[tuple[str, int, int, int, int], str] = {}
"""Digests this process has computed, by path and the file's inode, size, mtime and ctime (ns): a file
is read once per command however often its run is asked about. Any write changes the ctime, which no
user-space call can set back."""


def file_digest(path: Path) -> str:
    """The SHA-256 of a file's content, hex."""
    st = Path(path).stat()
    key = (str(path), st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
    if (known := _digests.get(key)) is None:
        with open(path, "rb") as fh:
            known = hashlib.file_digest(fh, CHECKSUM).hexdigest()
        _digests[key] = known
    return known


def file_record(path: Path) -> dict[str, Any]:
    """What a finished run records of one file it made: its size in bytes and its checksum."""
    return {"bytes": Path(path).stat().st_size, CHECKSUM: file_digest(path)}


def fingerprint(run_dir: Path, names: tuple[str, ...]) -> dict[str, dict[str, Any]]:
    """The records of a finished run's outputs (those it wrote) and of its statepoint.json."""
    return {n: file_record(run_dir / n) for n in (*names, STATEPOINT) if (run_dir / n).exists()}


def file_problem(path: Path, record: Any) -> str | None:
    """Why a file is not the one recorded (None: it is). A bare integer is an older record: a size."""
    if not path.exists():
        return f"{path.name} is missing"
    size = path.stat().st_size
    recorded = record if isinstance(record, int) else (record or {}).get("bytes")
    if size != recorded:
        return f"{path.name} changed ({recorded} bytes when the run finished, {size} now)"
    if isinstance(record, dict) and record.get(CHECKSUM) != file_digest(path):
        return f"{path.name} changed (same size, other content: its {CHECKSUM} differs from the one recorded)"
    return None
