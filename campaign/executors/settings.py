"""A scheduler's settings as a dataclass whose fields make its command-line flags.

As snakemake's executor settings: each field declares its flag's help and metavar (`setting`), the flag
is `--<scheduler>-<field>` (underscores as dashes) with `<scheduler>_<field>` as its argparse dest, and
the values given become the dataclass, whose defaults fill what was not given. Every flag's argparse
default is None, so that a flag given to another executor can be named and refused.
"""

from __future__ import annotations

import argparse
from dataclasses import field, fields
from typing import Any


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
    """One flag per field of `settings_type`."""
    for f in fields(settings_type):
        meta = f.metadata
        parser.add_argument(flag(prefix, f.name), dest=_dest(prefix, f.name), metavar=meta["metavar"],
                            type=meta["type"], default=None, help=meta["help"],
                            action="append" if meta.get("repeat") else "store")


def given_flags(args: argparse.Namespace, prefix: str, settings_type: type) -> list[str]:
    """The flags of `settings_type` the command line gave, as the user wrote them."""
    return [flag(prefix, f.name) for f in fields(settings_type)
            if getattr(args, _dest(prefix, f.name), None) is not None]


def settings_from(args: argparse.Namespace, prefix: str, settings_type: type) -> Any:
    """The settings the command line gave, the dataclass's defaults for the others."""
    given = {f.name: getattr(args, _dest(prefix, f.name), None) for f in fields(settings_type)}
    given = {k: tuple(v) if isinstance(v, list) else v for k, v in given.items()}
    return settings_type(**{k: v for k, v in given.items() if v is not None})
