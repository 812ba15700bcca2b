"""Where the deck and job templates are: `CAMPAIGN_TEMPLATES` when set, else the package data.

The templates are the package `campaign.templates` (the checkout's top-level templates/ folder, mapped
into the package by pyproject.toml), found with importlib.resources so that a wheel, `pip install .` and an
editable install all read the same files; a path next to this module would miss them in a wheel.
"""

from __future__ import annotations

import importlib.resources
import os
from pathlib import Path

PACKAGE = "campaign.templates"


def template_dir() -> Path:
    """The folder the Jinja loaders read. A package that cannot be found gives a path that does not
    exist, which render.require_templates reports (exit 3) before any run starts."""
    override = os.environ.get("CAMPAIGN_TEMPLATES")
    if override:
        return Path(override)
    try:
        return Path(str(importlib.resources.files(PACKAGE)))
    except ModuleNotFoundError:
        return Path(__file__).resolve().parent / "templates"
