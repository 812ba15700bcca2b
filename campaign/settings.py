"""The typed view of a planned point: one frozen model per settings section, made from the sweep schema.

Planning builds each point as a nested dict (section -> field -> value) because that dict is what a run
id hashes and what statepoint.json records (campaign/identity.py; tests/fixtures/frozen_ids.yaml pins
the bytes). Everything that *reads* a point reads this view instead (`point.shortcuts.flight`,
`point.grains.diameter_mean_m`), so a default is written once, on the schema field, never again as a
`.get(field, default)` at the place that reads it.

Each scalar section model is generated from its schema model (spec.SECTION_MODELS) with pydantic's
`create_model`: the same field names, each axis's element type (bounds included), the same defaults.
A new setting therefore reaches this view without a line here.

What a planned dict leaves out reads as its schema default (model_construct fills it in):
- a dry point (w = 0) keeps liquid.moisture alone and drops its wet-only settings (roles.WET_ONLY,
  plan._resolve): they read as their defaults, never as the sweep's values. Nothing reads them on a
  dry point (each is read only when w > 0), and the id never saw them, so reading the sweep's value
  would be a setting that acts without keying the run.
- a bed point (plan.bed_point) leaves out what selects or uses a bed without shaping it (roles.NOT_BED):
  those read as their defaults too, and its `impact`, `output` and `analysis` are None, which is what
  says "a bed" to the code that derives its numbers (derive.timestep_fraction).

The dict was validated when the sweep was, so the view is built without validating again
(model_construct): it costs microseconds, and a run builds it once (runs.BedRun/ImpactRun.settings).
"""

from __future__ import annotations

import types
import typing
from collections.abc import Mapping
from typing import Annotated, Any, Optional, Union, get_args, get_origin

from pydantic import BaseModel, ConfigDict, create_model

from .spec import SECTION_MODELS

BED_ABSENT_SECTIONS = ("impact", "output", "analysis")
"""The sections a bed point has none of (spec: their roles say they never shape a bed)."""


def _scalar_annotation(annotation: Any, metadata: list[Any]) -> Any:
    """The type of one value of a schema field: an axis's element type, `| None` kept, bounds kept."""
    if get_origin(annotation) in (Union, types.UnionType):
        args = [_scalar_annotation(a, []) for a in get_args(annotation)]
        return Optional[args[0]] if len(args) == 2 and type(None) in args else Union[tuple(args)]  # noqa: UP007
    base = get_args(annotation)[0] if get_origin(annotation) is Annotated else annotation
    if get_origin(base) is list:
        return get_args(base)[0]
    return Annotated[(annotation, *metadata)] if metadata else annotation


class ScalarSection(BaseModel):
    """Base of the generated section models: immutable, and nothing but the schema's fields."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def _scalar_model(name: str, schema: type[BaseModel]) -> type[ScalarSection]:
    fields = {field: (_scalar_annotation(info.annotation, info.metadata), info.default if not info.is_required()
                      else ...) for field, info in schema.model_fields.items()}
    return create_model(f"{schema.__name__}Point", __base__=ScalarSection, __doc__=schema.__doc__,
                        __module__=__name__, **fields)


SCALAR_MODELS: dict[str, type[ScalarSection]] = {s: _scalar_model(s, m) for s, m in SECTION_MODELS.items()}
"""section -> its scalar model, in the schema's order."""

Grains, Material, Bed, Impact, Liquid, Numerics, Output, Analysis, Shortcuts = SCALAR_MODELS.values()


class Point(BaseModel):
    """One run's settings, typed; `impact`, `output` and `analysis` are None on a bed's point."""

    model_config = ConfigDict(frozen=True)

    grains: Grains  # type: ignore[valid-type]
    material: Material  # type: ignore[valid-type]
    bed: Bed  # type: ignore[valid-type]
    impact: Impact | None = None  # type: ignore[valid-type]
    liquid: Liquid  # type: ignore[valid-type]
    numerics: Numerics  # type: ignore[valid-type]
    output: Output | None = None  # type: ignore[valid-type]
    analysis: Analysis | None = None  # type: ignore[valid-type]
    shortcuts: Shortcuts  # type: ignore[valid-type]

    @property
    def wet(self) -> bool:
        """Whether the bed holds liquid (w > 0): what every wet-only setting is read under."""
        return self.liquid.moisture > 0

    @property
    def is_bed(self) -> bool:
        """A bed's point: no incident grain, so no impact block."""
        return self.impact is None

    def with_liquid(self, **changes: Any) -> Point:
        """This point with liquid settings replaced (a what-if, as liquid.bridge_volume_problems asks)."""
        return self.model_copy(update={"liquid": self.liquid.model_copy(update=changes)})


assert tuple(Point.model_fields) == tuple(SCALAR_MODELS), "Point must hold every schema section, in order"

PointLike = typing.Union[Point, Mapping[str, Any]]  # noqa: UP007
"""What a function that reads a point takes: the typed point, or the planned dict (as tests pass)."""


_DEFAULTS = {cls: {f: info.default for f, info in cls.model_fields.items() if not info.is_required()}
             for cls in (*SCALAR_MODELS.values(), Point)}
"""Each model's defaults (all immutable: numbers, words, None), for _construct."""


def _construct(cls: type[BaseModel], values: dict[str, Any]) -> Any:
    """pydantic's model_construct for these models, five times quicker: the values are already
    validated and every default is immutable, so the instance is its defaults updated with the values."""
    model = cls.__new__(cls)
    object.__setattr__(model, "__dict__", {**_DEFAULTS[cls], **values})
    object.__setattr__(model, "__pydantic_fields_set__", set(values))
    object.__setattr__(model, "__pydantic_extra__", None)
    object.__setattr__(model, "__pydantic_private__", None)
    return model


def as_section(section: str, block: Any) -> Any:
    """One section's typed view: returned as is when typed, built from a planned dict otherwise."""
    if isinstance(block, ScalarSection):
        return block
    return _construct(SCALAR_MODELS[section], block)


def as_point(point: PointLike) -> Point:
    """The typed view of a point: a Point unchanged, a planned dict (an impact's or a bed's) wrapped."""
    if isinstance(point, Point):
        return point
    return _construct(Point, {s: as_section(s, block) for s, block in point.items() if s in SCALAR_MODELS})
