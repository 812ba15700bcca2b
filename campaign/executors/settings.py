"""A scheduler's settings as a dataclass whose fields make its command-line flags.

As snakemake's executor settings: each field declares its flag's help and metavar (`setting`), the flag
is `--<scheduler>-<field>` (underscores as dashes) with `<scheduler>_<field>` as its argparse dest, and
the values given become the dataclass, whose defaults fill what was not given. Every flag's argparse
default is None, so that a flag given to another executor can be named and refused.

A scheduler with settings also takes `--<scheduler>-profile FILE`, the same settings in a YAML file
(executors/profile.py), which the flags override; its Settings may name `profile_aliases`, keys that
stand for one option of a repeatable field.
"""

from __future__ import annotations

import argparse
from dataclasses import field, fields
from pathlib import Path
from typing import Any

from ..errors import UsageError
from .profile import merged, read_profile


def setting(help: str, metavar: str, type: type = str, default: Any = None, repeat: bool = False) -> Any:
    """A settings field: its default, and what its flag shows in `--help`; `repeat`: the flag may be
    given again and again, and the field holds every value given, in order (a tuple; default empty)."""
    return field(default=() if repeat else default,
                 metadata={"help": help, "metavar": metavar, "type": type, "repeat": repeat})


def flag(prefix: str, name: str) -> str:
    return f"--{prefix}-{name.replace('_', '-')}"


def _dest(prefix: str, name: str) -> str:
    return f"{prefix}_{name}"


def add_flags(parser: argparse.ArgumentParser, prefix: str, settings_type: type) -> None:
    """One flag per field of `settings_type`, and --<prefix>-profile when it has any."""
    if fields(settings_type):
        parser.add_argument(flag(prefix, "profile"), dest=_dest(prefix, "profile"), metavar="FILE", type=Path,
                            default=None, help="a site profile: these settings in a YAML file (keys as the flags "
                            "without --" + prefix + "-); the flags given override it")
    for f in fields(settings_type):
        meta = f.metadata
        parser.add_argument(flag(prefix, f.name), dest=_dest(prefix, f.name), metavar=meta["metavar"],
                            type=meta["type"], default=None, help=meta["help"],
                            action="append" if meta.get("repeat") else "store")


def given_flags(args: argparse.Namespace, prefix: str, settings_type: type) -> list[str]:
    """The flags of `settings_type` the command line gave, as the user wrote them."""
    names = ["profile", *(f.name for f in fields(settings_type))] if fields(settings_type) else []
    return [flag(prefix, name) for name in names if getattr(args, _dest(prefix, name), None) is not None]


def settings_from(args: argparse.Namespace, prefix: str, settings_type: type) -> Any:
    """The settings the command line gave, over those of its profile file, the dataclass's defaults for
    the others."""
    given = {f.name: getattr(args, _dest(prefix, f.name), None) for f in fields(settings_type)}
    given = {k: tuple(v) if isinstance(v, list) else v for k, v in given.items() if v is not None}
    path = getattr(args, _dest(prefix, "profile"), None)
    if path is not None:
        profile = read_profile(path, settings_type, flag(prefix, "profile"),
                               getattr(settings_type, "profile_aliases", None))
        _refuse_bad_profile(settings_type(**profile), prefix, path)
        given = merged(profile, given, settings_type)
    return settings_type(**given)


def _refuse_bad_profile(settings: Any, prefix: str, path: Path) -> None:
    """The profile's own problems, each naming the file and its key rather than the flag."""
    problems = settings.problems() if hasattr(settings, "problems") else []
    if problems:
        names = sorted((f.name for f in fields(settings)), key=len, reverse=True)
        relabel = {flag(prefix, n): n for n in names}
        lines = []
        for line in problems:
            head = next((f for f in relabel if line.startswith(f + " ")), None)
            lines.append(f"  - {relabel[head]}{line[len(head):]}" if head else f"  - {line}")
        raise UsageError([f"{flag(prefix, 'profile')} {path}: the profile cannot be used:", *lines])
