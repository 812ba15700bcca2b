"""Study scripts that use the library but are not part of it: the capillary pull-apart validation
(`make validate`), the reference decks of liggghts_inputs/ (`make inputs`), the reproduction report,
the bed check, the bed-sharing study and the incident grain's flight behind a rung's E_end."""

from __future__ import annotations

import sys
from pathlib import Path


def emit(text: str, out: Path | None) -> int:
    """A study's Markdown to the file the user named, else to stdout; the exit code of a study that ran."""
    if out:
        out.write_text(text)
    else:
        sys.stdout.write(text)
    return 0
