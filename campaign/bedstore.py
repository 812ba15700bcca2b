"""A store of finished beds shared by every workspace of a user: a bed is settled once, whichever sweep asks.

A bed's id is the hash of everything that defines it (campaign/identity.py: its point, the sweep seed
and its index), so two workspaces whose beds have one id need the same bed. A finished bed is published
into the store as `<store>/<bed_id>/` (its folder's files, status.json with the sha256 of each output
among them); a workspace that needs a bed of that id takes it from the store (a hard link where the
store and the workspace share a filesystem, a copy elsewhere) instead of running LIGGGHTS.

- Publishing copies into a temporary folder `<store>/.tmp.<bed_id>.<pid>.<random>`, checks the copy
  against the bed's own record (statepoint against the plan's bed, every output's sha256), and renames
  it into place: an entry is whole or absent, never half-written.
- Taking checks the entry in the same way first, and the workspace's copy again after: a damaged
  entry (an output changed or missing, a statepoint of another bed, a status that is not done) is
  removed and the bed settled again, then published anew.
- One lock per bed id (`<store>/.locks/<bed_id>.lock`, campaign/executors/locks.py) is held while a
  bed is taken, or settled and published: of two campaigns that need the same bed at once, one settles
  it and the other waits, then takes the winner's copy.

The taken bed's status.json keeps the record of the run that made it (its wall and CPU seconds, its
packing) and adds `from_store` (FROM_STORE): the store, when it was taken, how (linked or copied) and in
how many seconds; its `tool_time_s` is the taking's. `campaign status` counts the beds taken.
"""

from __future__ import annotations

import os
import secrets
import shutil
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from analysis.files import DONE, STATUS, read_json, read_status

from .errors import UsageError
from .executors.locks import file_lock
from .integrity import folder_damage
from .process import stopping

if TYPE_CHECKING:
    from .runs import BedRun
    from .workspace import Workspace

ENV = "CAMPAIGN_BED_STORE"
"""The environment setting that names the store when `--bed-store` is not given."""
DISABLED = "none"
"""`--bed-store none` (or CAMPAIGN_BED_STORE=none): no store; every bed is settled in its workspace."""
FROM_STORE = "from_store"
"""The key of a taken bed's status.json that says it came from the store, and how."""
LOCK_POLL_S = 0.5
"""How often a campaign waiting for another's bed asks for its lock again, s (a Ctrl-C stops the wait)."""


def default_root() -> Path:
    """The per-user cache: $XDG_CACHE_HOME/campaign/beds, else ~/.cache/campaign/beds."""
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache) / "campaign" / "beds"


def resolve_store(flag: str | None) -> BedStore | None:
    """The store a command uses: `--bed-store` (a folder, or none), else CAMPAIGN_BED_STORE, else the
    per-user default. None: disabled."""
    given, where = (flag, "--bed-store") if flag is not None else (os.environ.get(ENV), ENV)
    if given is None:
        return BedStore(default_root())
    if not given.strip():
        raise UsageError(f"{where} is empty: give the store's folder, or '{DISABLED}' to settle every bed here")
    if given.strip().lower() == DISABLED:
        return None
    return BedStore(Path(given).expanduser().absolute())


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def _files(folder: Path) -> list[Path]:
    """A bed folder's regular files (not its parent.data link, which points into its workspace)."""
    return sorted(p for p in folder.iterdir() if p.is_file() and not p.is_symlink())


def _put(src: Path, dst: Path, link: bool) -> bool:
    """dst made from src: a hard link if `link` and the filesystem allows it, else a copy; True if linked."""
    if link:
        try:
            os.link(src, dst)
            return True
        except OSError:
            pass
    shutil.copy2(src, dst)
    return False


@dataclass(frozen=True)
class BedStore:
    root: Path

    def entry(self, bed_id: str) -> Path:
        return self.root / bed_id

    @contextmanager
    def claim(self, bed_id: str) -> Iterator[None]:
        """Hold the bed id's lock, waiting while another campaign holds it (it settles that bed)."""
        path = self.root / ".locks" / f"{bed_id}.lock"
        while True:
            with file_lock(path, True, sys.stderr) as got:
                if got:
                    yield
                    return
            if stopping():
                raise InterruptedError(f"stopped while waiting for bed {bed_id} in the bed store {self.root}")
            time.sleep(LOCK_POLL_S)

    def problem(self, bed: BedRun) -> str | None:
        """Why the store's entry of this bed cannot be taken (None: it can); 'absent' when there is none."""
        folder = self.entry(bed.id)
        if not (folder / STATUS).exists():
            return "absent" if not folder.exists() else f"{STATUS} is missing (a partial entry)"
        status = read_status(folder)
        if status.get("state") != DONE:
            return f"its {STATUS} says {status.get('state')!r}, not done"
        return folder_damage(bed, folder, status)

    def discard(self, bed_id: str, why: str) -> None:
        """Remove a damaged entry (renamed aside first, so no taker sees half of it)."""
        folder = self.entry(bed_id)
        aside = self.root / f".trash.{bed_id}.{os.getpid()}.{secrets.token_hex(4)}"
        print(f"campaign: bed store: entry {bed_id} is damaged ({why}); removed, the bed is settled again",
              file=sys.stderr)
        os.rename(folder, aside)
        shutil.rmtree(aside, ignore_errors=True)

    def take(self, ws: Workspace, bed: BedRun) -> dict[str, Any] | None:
        """The bed's folder in `ws` made from the store's entry, and its status (None: not in the store,
        or the entry was damaged and is removed). Caller holds `claim(bed.id)`."""
        why = self.problem(bed)
        if why == "absent":
            return None
        if why is not None:
            self.discard(bed.id, why)
            return None
        started = time.monotonic()
        run_dir = bed.folder(ws)
        ws.reset(run_dir)
        ws.reset_at.pop(run_dir, None)
        linked = [_put(src, run_dir / src.name, link=True) for src in _files(self.entry(bed.id))]
        stored = read_status(run_dir)
        if (copy_problem := folder_damage(bed, run_dir, stored)) is not None:
            ws.reset(run_dir)
            self.discard(bed.id, f"the workspace's copy: {copy_problem}")
            return None
        record = {"store": str(self.root), "taken": _now(), "linked": all(linked),
                  "take_wall_s": round(time.monotonic() - started, 4), "settled": stored.get("finished"),
                  "settled_on": stored.get("host")}
        status = {**stored, FROM_STORE: record, "tool_time_s": record["take_wall_s"]}
        ws.set_status(run_dir, **status)  # by rename: the store's status.json keeps its own record
        return status

    def publish(self, bed: BedRun, run_dir: Path) -> bool:
        """Put a bed just settled into the store (copied, checked, renamed into place); True if it is
        there now. A store that cannot be written (full, read-only) is a note, never a failed bed."""
        status = read_status(run_dir)
        if status.get("state") != DONE or FROM_STORE in status:
            return False
        tmp = self.root / f".tmp.{bed.id}.{os.getpid()}.{secrets.token_hex(4)}"
        try:
            tmp.mkdir(parents=True)
            for src in _files(run_dir):
                _put(src, tmp / src.name, link=False)
            if (why := folder_damage(bed, tmp, read_json(tmp / STATUS))) is not None:
                raise OSError(f"the copy does not match its record ({why})")
            if self.entry(bed.id).exists():
                self.discard(bed.id, self.problem(bed) or "replaced by a fresh settle")
            os.rename(tmp, self.entry(bed.id))
            return True
        except OSError as exc:
            print(f"campaign: bed store {self.root}: bed {bed.id} not published ({exc})", file=sys.stderr)
            return False
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
