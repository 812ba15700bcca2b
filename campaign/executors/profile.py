"""A site profile: a scheduler's settings in a YAML file (`--slurm-profile FILE`), so that a cluster's
partition, account, time limits, extra #SBATCH options and setup lines need not be typed each time.

The keys are the settings' names (the flag without `--slurm-`, with '_' or '-'); a scheduler may name
more keys that stand for one of its repeatable options (SLURM: `qos: normal` is `--slurm-extra=--qos=normal`).
Flags given on the command line override the profile: a single value replaces the profile's, an extra
option replaces the profile's option of the same name, setup lines run after the profile's. Every
problem (an unknown key, a value of the wrong type) names the file and the key, before anything is
written.
"""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path
from typing import Any

from ..errors import SpecError, UsageError
from ..sweepfile import read_yaml

MAX_PROFILE_BYTES = 1_000_000
"""A profile is a few lines; a larger file is no profile."""


def _option_name(option: str) -> str:
    return option.split("=", 1)[0]


def _value(source: str, key: str, value: Any, meta: dict) -> Any:
    """The profile's value as the field holds it; UsageError naming the key when it cannot be."""
    if meta.get("repeat"):
        values = [value] if isinstance(value, str) else value
        if not isinstance(values, list) or not all(isinstance(v, str) for v in values):
            raise UsageError(f"{source}: {key}: give a list of strings (or one string), not {value!r}")
        return tuple(values)
    wanted = meta["type"]
    if wanted is int and (isinstance(value, bool) or not isinstance(value, int)):
        raise UsageError(f"{source}: {key}: give a whole number, not {value!r}")
    if wanted is str and not isinstance(value, str):
        raise UsageError(f"{source}: {key}: give a string, not {value!r} (quote a time limit: '01:00:00')")
    return value


def read_profile(path: Path, settings_type: type, flag: str,
                 aliases: dict[str, tuple[str, str]] | None = None) -> dict[str, Any]:
    """The settings a profile file (given with `flag`) holds, by field name; `aliases` maps a key that
    is not a field to (a repeatable field, a format of its one value): SLURM's `qos` to ("extra", "--qos={}")."""
    source = f"{flag} {path}"
    try:
        raw = path.read_bytes()[:MAX_PROFILE_BYTES + 1]
    except OSError as exc:
        raise UsageError(f"{source}: cannot be read ({exc.strerror})") from None
    if len(raw) > MAX_PROFILE_BYTES:
        raise UsageError(f"{source}: larger than {MAX_PROFILE_BYTES} bytes; a profile is a few lines of YAML")
    try:
        data = read_yaml(raw.decode("utf-8", errors="replace")) or {}
    except SpecError as exc:
        raise UsageError([f"{source}: not a profile:", *[f"  {m}" for m in exc.messages]]) from None
    if not isinstance(data, dict):
        raise UsageError(f"{source}: give a mapping of settings (partition: ..., time_impacts: ...), not a "
                         f"{type(data).__name__}")
    meta = {f.name: f.metadata for f in fields(settings_type)}
    aliases = aliases or {}
    given: dict[str, Any] = {}
    for key, value in data.items():
        name = str(key).replace("-", "_")
        if name in aliases:
            field_name, form = aliases[name]
            if not isinstance(value, str | int) or isinstance(value, bool):
                raise UsageError(f"{source}: {key}: give one value, not {value!r}")
            given[field_name] = (*given.get(field_name, ()), form.format(value))
        elif name in meta:
            value = _value(source, str(key), value, meta[name])
            given[name] = (*given.get(name, ()), *value) if meta[name].get("repeat") else value
        else:
            raise UsageError(f"{source}: unknown key {key!r}; the keys are {', '.join([*meta, *aliases])}")
    return given


def merged(profile: dict[str, Any], command_line: dict[str, Any], settings_type: type,
           keyed: tuple[str, ...] = ("extra",)) -> dict[str, Any]:
    """The command line over the profile: a value replaces the profile's; of a repeatable field, the
    `keyed` ones' options (--name=value) replace the profile's of the same name, other lines come after."""
    out = dict(profile)
    repeat = {f.name for f in fields(settings_type) if f.metadata.get("repeat")}
    for name, value in command_line.items():
        if name in repeat and name in profile:
            if name in keyed:
                mine = {_option_name(v) for v in value}
                out[name] = (*(v for v in profile[name] if _option_name(v) not in mine), *value)
            else:
                out[name] = (*profile[name], *value)
        else:
            out[name] = value
    return out
