"""Run ids: the hash of what a run is, stable across processes, machines and versions of the tool.

A point's id is the md5 of the sorted-key JSON of its normalised settings (every number a float, so 1
and 1.0 are the same point), as signac does, without the settings at their schema default: a setting
added later with a default that keeps today's behaviour re-keys no workspace. Changing a default is
therefore a breaking change, pinned by tests/campaign/test_plan.py.
"""

from __future__ import annotations

import hashlib
import json
from typing import Any

import numpy as np

from .spec import ID_NEUTRAL_VALUES, schema_defaults


def _normalise(value: Any) -> Any:
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, dict):
        return {k: _normalise(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_normalise(v) for v in value]
    raise TypeError(f"cannot hash {value!r}")


_DEFAULTS = {s: {k: _normalise(v) for k, v in block.items()} for s, block in schema_defaults().items()}
for (_section, _field), _value in ID_NEUTRAL_VALUES.items():
    _DEFAULTS[_section][_field] = _normalise(_value)


def identity(point: dict[str, Any]) -> dict[str, Any]:
    """The normalised point without the settings at their schema default (spec.schema_defaults), or at
the value spec.ID_NEUTRAL_VALUES names for them."""
    out = {}
    for key, value in _normalise(point).items():
        defaults = _DEFAULTS.get(key)
        if defaults is not None and isinstance(value, dict):
            value = {k: v for k, v in value.items() if k not in defaults or defaults[k] != v}
        out[key] = value
    return out


def point_id(point: dict[str, Any]) -> str:
    """md5 of the sorted-key JSON of the point's identity, as signac does; 16 hex digits."""
    text = json.dumps(identity(point), sort_keys=True, separators=(",", ":"))
    return hashlib.md5(text.encode()).hexdigest()[:16]


def derived_seed(base: int, stream: int, index: int) -> int:
    """A 31-bit seed for one bed or impact point, independent across streams and indices."""
    return int(np.random.SeedSequence([base, stream, index]).generate_state(1, dtype=np.uint32)[0] >> 1)


