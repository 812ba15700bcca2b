"""What made a run, beyond its settings: the tool's commit, its Python dependencies, the binary's bytes.

Every statepoint records this block (campaign/execution.py `provenance`), so two runs whose numbers
differ can be told apart by what ran them: a tool edited but not committed (`campaign_dirty`), another
numpy, a rebuilt LIGGGHTS of the same banner. It is gathered once per process (`functools.cache`): git,
dpkg-query and hashing the binary cost tens of milliseconds, a campaign has thousands of runs, and none of
it changes while the process lives. Anything that cannot be read (no git, not a checkout, not a Debian
package) is null, never an error: provenance must not stop a campaign.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.metadata
import shutil
import subprocess
from pathlib import Path
from typing import Any

DEPENDENCIES = ("numpy", "pandas", "scipy", "pydantic", "jinja2", "meshio", "pyyaml")
"""The distributions whose versions every statepoint records: those the decks and the numbers rest on."""

DEBIAN_PACKAGE = "liggghts"

PACKAGE_DIR = Path(__file__).resolve().parent


def _command(*args: str, cwd: Path | None = None) -> str | None:
    """A command's stdout, stripped; None when it is absent, fails or hangs."""
    if shutil.which(args[0]) is None:
        return None
    try:
        done = subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


def tool_commit(package_dir: Path = PACKAGE_DIR) -> dict[str, Any]:
    """The checkout's commit and whether its tracked files differ from it, when this package is tracked
    by git (an editable install, or a run from the source folder); both None for an installed wheel,
    even one in a virtual environment inside some other checkout (its files are not tracked there)."""
    tracked = _command("git", "ls-files", "--error-unmatch", "__init__.py", cwd=package_dir)
    commit = _command("git", "rev-parse", "HEAD", cwd=package_dir) if tracked else None
    if commit is None:
        return {"campaign_commit": None, "campaign_dirty": None}
    changes = _command("git", "status", "--porcelain", "--untracked-files=no", cwd=package_dir)
    return {"campaign_commit": commit, "campaign_dirty": None if changes is None else changes != ""}


def dependency_versions(names: tuple[str, ...] = DEPENDENCIES) -> dict[str, str | None]:
    """Each distribution's installed version (importlib.metadata), None where it is not installed."""
    versions: dict[str, str | None] = {}
    for name in names:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def sha256_of(path: str | Path) -> str | None:
    """The file's sha256, None when it cannot be read."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as f:
            for block in iter(lambda: f.read(1 << 20), b""):
                h.update(block)
    except OSError:
        return None
    return h.hexdigest()


def binary_record(binary: str) -> dict[str, Any]:
    """The binary's resolved path, its sha256 and the Debian package's version (None off Debian, or for
    a binary of one's own build that dpkg does not know)."""
    resolved = str(Path(binary).resolve())
    return {"binary_path": resolved, "binary_sha256": sha256_of(resolved),
            "binary_package_version": _command("dpkg-query", "-W", "-f=${Version}", DEBIAN_PACKAGE) or None}


@functools.cache
def gathered(binary: str) -> dict[str, Any]:
    """This process's provenance for runs of `binary`, gathered on the first call."""
    return {**tool_commit(), "dependencies": dependency_versions(), **binary_record(binary)}
