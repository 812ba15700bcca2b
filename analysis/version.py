"""Which version of the analysis code made a splash.json: the hash of the analysis package's source.

`campaign report` re-reads an impact's dumps only when its splash.json was made under other
definitions or by other analysis code, so a report right after a campaign (what `make sweep` does)
does not parse 280 impacts' dumps a second time, and a changed parser still reaches every run.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent


@functools.lru_cache(maxsize=1)
def analysis_code_hash() -> str:
    """md5 of every .py file of the analysis package (path and content, in path order); 16 hex digits.
    Figures and the report page count too: a change there re-reads the dumps once, which is safe."""
    digest = hashlib.md5()
    for path in sorted(PACKAGE.rglob("*.py")):
        digest.update(path.relative_to(PACKAGE).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]
