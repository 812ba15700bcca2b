"""One generation of a workspace's tables: written into a fresh folder, then put in place whole.

A report writes a dozen tables (runs, summary, claims, ...). Written one by one into tables/, a report
killed between two of them left a new runs.csv beside the claims.csv of an older set of runs, and nothing
said so. Here a command writes its tables into a fresh folder beside tables/; the files of other
producers it does not replace (a convergence study's tables under `campaign report`, a user's own files)
are carried into it, a `generation.json` lists every file with its checksum and the generation that
wrote it, and the folder then takes the place of tables/ in one exchange (Linux renameat2
RENAME_EXCHANGE; elsewhere two renames, which a later generation repairs if a crash fell between them).
A reader therefore sees the old set or the new one, never a mix.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import errno
import os
import shutil
import tempfile
import time
import uuid
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from analysis.files import atomic_write_json, read_json

from .checksums import file_record

MANIFEST = "generation.json"

CAMPAIGN_TABLES = ("runs", "ejecta", "summary", "energy", "beds", "claims", "experiments", "splash_functions",
                   "columns")
"""What `campaign run` and `campaign report` write: a generation of theirs replaces all of these (one
it did not write, e.g. claims after `campaign run`, is dropped rather than left beside newer runs)."""

STUDY_TABLES = ("convergence", "convergence_beds", "convergence_runs", "convergence_summary")
"""What `campaign converge` writes besides the campaign's tables."""

_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _stem(name: str) -> str:
    return name.split(".", 1)[0]


def _exchange(a: Path, b: Path) -> bool:
    """Swap two folders in one step (Linux renameat2 RENAME_EXCHANGE); False where that is not offered."""
    libc_name = ctypes.util.find_library("c")
    if libc_name is None:
        return False
    libc = ctypes.CDLL(libc_name, use_errno=True)
    if not hasattr(libc, "renameat2"):
        return False
    if libc.renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _leftovers(tables_dir: Path, kind: str) -> list[Path]:
    return sorted(tables_dir.parent.glob(f".{tables_dir.name}.{kind}.*"))


def repair(tables_dir: Path) -> None:
    """Undo what a crash left: no tables/ but the previous one set aside (put it back), staging folders."""
    old = _leftovers(tables_dir, "old")
    if not tables_dir.exists() and old:
        os.rename(old[-1], tables_dir)
        old = old[:-1]
    for path in [*old, *_leftovers(tables_dir, "new")]:
        shutil.rmtree(path, ignore_errors=True)


def _carry(old_dir: Path, new_dir: Path, replaced: set[str], manifest: dict) -> None:
    """Bring the files of other producers into the new generation (a hard link: files here are only
    ever replaced by rename, never changed in place), with the generation that wrote them."""
    if not old_dir.is_dir():
        return
    before = (read_json(old_dir / MANIFEST) or {}).get("files") or {}
    for path in sorted(old_dir.iterdir()):
        if path.name == MANIFEST or _stem(path.name) in replaced or (new_dir / path.name).exists():
            continue
        if path.is_dir():
            shutil.copytree(path, new_dir / path.name, symlinks=True)
            continue
        try:
            os.link(path, new_dir / path.name)
        except OSError:
            shutil.copy2(path, new_dir / path.name)
        manifest["files"][path.name] = {**file_record(path),
                                        "generation": (before.get(path.name) or {}).get("generation")}


@contextmanager
def table_generation(tables_dir: Path, replaces: Iterable[str], by: str) -> Iterator[Path]:
    """A fresh folder to write one generation of tables into; on a clean exit it becomes `tables_dir`.

    `replaces`: the table names (file stems) this generation owns; the old folder's other files are
    carried over. Raised exceptions leave `tables_dir` as it was. The caller holds the workspace lock.
    """
    tables_dir = Path(tables_dir)
    tables_dir.parent.mkdir(parents=True, exist_ok=True)
    if tables_dir.exists() and not tables_dir.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "a file stands where the tables folder must be", str(tables_dir))
    repair(tables_dir)
    staging = Path(tempfile.mkdtemp(dir=tables_dir.parent, prefix=f".{tables_dir.name}.new."))
    try:
        yield staging
        generation = f"{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}-{uuid.uuid4().hex[:8]}"
        manifest = {"generation": generation, "written_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                    "by": by, "files": {}}
        for path in sorted(staging.iterdir()):
            if path.is_file():
                manifest["files"][path.name] = {**file_record(path), "generation": generation}
        _carry(tables_dir, staging, set(replaces), manifest)
        atomic_write_json(staging / MANIFEST, manifest)
        os.chmod(staging, 0o755)
        _put_in_place(staging, tables_dir, generation)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _put_in_place(staging: Path, tables_dir: Path, generation: str) -> None:
    if not tables_dir.exists():
        os.rename(staging, tables_dir)
        return
    if _exchange(staging, tables_dir):
        shutil.rmtree(staging, ignore_errors=True)  # now the old generation
        return
    aside = tables_dir.with_name(f".{tables_dir.name}.old.{generation}")
    os.rename(tables_dir, aside)
    os.rename(staging, tables_dir)
    shutil.rmtree(aside, ignore_errors=True)
