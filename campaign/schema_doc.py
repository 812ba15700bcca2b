"""The sweep schema for people and editors: the JSON schema an editor completes a sweep file with, and the
Markdown reference (docs/guide/sweep_reference.md), both made from campaign/spec.py's pydantic models.

The models are the one source: a field's type, default, bounds, choices and description are read from
pydantic's `model_json_schema`, so the reference cannot say what the validator does not do. The unit of
a setting is the one its name declares (`_m_s`, `_pa`, `_diameters`: analysis.datadict.unit_of_name).
Four things are put right for editors here: `extends:` (read by campaign/sweepfile.py before
validation, so no model field) is added; a file that extends another need not repeat what that one
gives, so what is required (at the top and in each section) is required only without `extends:`; an
axis may be one number as well as a list (the validator makes a list of it); and the bounds of an
axis's numbers, which pydantic writes as `ge`/`lt` beside a before-validator, become the standard
`minimum`/`exclusiveMaximum`.
"""

from __future__ import annotations

import json
from typing import Any

from pydantic.fields import FieldInfo

from analysis.datadict import unit_of_name

from .roles import NOT_BASE_BED, NOT_BED, NOT_RUN, RUNG, RUNG_RESTRICTABLE, SLEEP_ONLY, WET_ONLY
from .spec import (
    SECTION_MODELS,
    AdaptiveRule,
    Convergence,
    Rung,
    Screen,
    ScreenCalibration,
    ScreenParameter,
    ScreenTarget,
    Sweep,
)

SCHEMA_ID = "https://campaign.invalid/sweep.schema.json"
"""The `$id` the written schema carries: a name, never fetched (.invalid is reserved for that)."""

EXTENDS = {"type": "string", "description": "another sweep file (a path relative to this one, inside its "
           "folder) this one starts from, changing only what this file sets, section by section"}

STANDARD_BOUNDS = {"ge": "minimum", "gt": "exclusiveMinimum", "le": "maximum", "lt": "exclusiveMaximum"}
"""pydantic's constraint names as JSON Schema spells them."""

SIGNS = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}

NUMBERS = ("number", "integer")


def _is_axis(node: dict[str, Any]) -> bool:
    return node.get("type") == "array" and node.get("items", {}).get("type") in NUMBERS


def _for_editors(node: Any) -> Any:
    """A copy of a schema node with standard bounds, every axis a number or a non-empty list of them."""
    if isinstance(node, list):
        return [_for_editors(n) for n in node]
    if not isinstance(node, dict):
        return node
    out = {STANDARD_BOUNDS.get(k, k): _for_editors(v) for k, v in node.items()}
    if _is_axis(out):
        kept = {k: v for k, v in out.items() if k not in ("type", "items", "minItems")}
        array = {"type": "array", "items": out["items"], "minItems": out.get("minItems", 1)}
        return {**kept, "anyOf": [out["items"], array]}
    return out


def _required_unless_extends(schema: dict[str, Any]) -> dict[str, Any]:
    """The top level's and each section's `required`, moved under `if extends is absent`."""
    defs = schema["$defs"]
    sections = {name: defs[model.__name__].pop("required") for name, model in SECTION_MODELS.items()
                if "required" in defs[model.__name__]}
    required = schema.pop("required", [])
    schema["if"] = {"required": ["extends"]}
    schema["else"] = {"required": required,
                      "properties": {name: {"required": fields} for name, fields in sections.items()}}
    return schema


def json_schema() -> dict[str, Any]:
    """The sweep file's JSON schema (draft 2020-12), as editors read it."""
    schema = _for_editors(Sweep.model_json_schema())
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "$id": SCHEMA_ID, **schema}
    schema["properties"] = {"extends": EXTENDS, **schema["properties"]}
    return _required_unless_extends(schema)


def json_text() -> str:
    """The JSON schema as the committed file holds it, keys in the fields' own order."""
    return json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"


def _bounds(node: dict[str, Any]) -> str:
    return ", ".join(f"{sign} {node[key]:g}" for key, sign in SIGNS.items() if key in node)


def _alternative(node: dict[str, Any]) -> tuple[str, str]:
    """(type, allowed values) of one alternative of a field's schema."""
    if "enum" in node or "const" in node:
        return "choice", ", ".join(f"`{v}`" for v in node.get("enum", [node.get("const")]))
    kind = node.get("type", "object")
    if kind == "array":
        return "list", (f"at least {node['minItems']} items" if node.get("minItems") else "")
    if kind == "object":
        return "mapping", ""
    if kind == "string" and "pattern" in node:
        return "string", f"pattern `{node['pattern']}`"
    return kind, _bounds(node)


def describe_field(prop: dict[str, Any]) -> tuple[str, str]:
    """(type, allowed) of one field: an axis reads 'axis of numbers', a null alternative 'or null'."""
    alternatives = prop.get("anyOf") or prop.get("oneOf") or [prop]  # oneOf: a tagged union (impact.repeats)
    options = [o for o in alternatives if o.get("type") != "null"]
    nullable = len(options) < len(alternatives)
    if len(options) == 1 and "anyOf" in options[0]:  # an axis that may be null
        options = options[0]["anyOf"]
    if len(options) == 2 and _is_axis(options[1]):
        kind, allowed = f"axis of {options[0]['type']}s", _bounds(options[0])
    elif len(options) == 1 and "$ref" in options[0]:
        kind, allowed = "section", ""
    else:
        kinds = [_alternative(o) for o in options]
        kind, allowed = " or ".join(k for k, _ in kinds), "; ".join(a for _, a in kinds if a)
    return (f"{kind} or null" if nullable else kind), allowed


def undescribed(models: dict[str, type] | None = None) -> list[str]:
    """The fields (section.field) without a description: the reference would leave a user guessing. A
    section is described by its model's docstring."""
    models = models or {"": Sweep, **SECTION_MODELS, "impact.repeats.adaptive": AdaptiveRule,
                        "convergence": Convergence, "convergence.rungs[]": Rung}
    return [f"{prefix}.{name}".lstrip(".") for prefix, model in models.items()
            for name, field in model.model_fields.items()
            if not (field.description or getattr(field.annotation, "__doc__", None) in SECTION_DOCS)]


SECTION_DOCS = {model.__doc__ for model in SECTION_MODELS.values() if model.__doc__}


def _default(field: FieldInfo | None) -> str:
    if field is None or (not field.is_required() and field.get_default(call_default_factory=True) is None):
        return "`null`"
    if field.is_required():
        return "required"
    value = field.get_default(call_default_factory=True)
    if hasattr(value, "model_dump"):
        return "its section's defaults"
    return f"`{json.dumps(value)}`"


ROLE_NOTES = {WET_ONLY: "read on wet beds only (dry runs' ids leave it out)",
              SLEEP_ONLY: "read only when grains fall asleep (the ids of runs without sleep leave it out)",
              NOT_BED: "impacts that differ only in it share their beds",
              NOT_BASE_BED: "unused by a base bed", NOT_RUN: "changes no simulation",
              RUNG: "a convergence rung may set it", RUNG_RESTRICTABLE: "a convergence rung may restrict it"}
"""What a field's own roles (campaign/roles.py) mean to a user, as the reference says them."""


def _described(prop: dict[str, Any]) -> str:
    """A field's description, followed by what its own roles mean."""
    notes = [ROLE_NOTES[r] for r in prop.get("roles", ()) if r in ROLE_NOTES]
    text = prop.get("description", "")
    return f"{text} ({'; '.join(notes)})" if notes else text


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def field_rows(fields: dict[str, FieldInfo | None], props: dict[str, Any], prefix: str) -> list[str]:
    """One Markdown table, a row per field: its type, default, allowed values, unit and description."""
    lines = ["| setting | type | default | allowed | unit | description |", "|---|---|---|---|---|---|"]
    for name, prop in props.items():
        kind, allowed = describe_field(prop)
        unit = unit_of_name(name) if kind.startswith(("axis", "number")) else ""
        cells = [f"`{prefix}{name}`", kind, _default(fields.get(name)), allowed, unit, _described(prop)]
        lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
    return lines


HEADER = """# Sweep file reference

Generated from the schema (campaign/spec.py) by `campaign schema --format markdown` (`make docs`); do not
edit by hand. Every number is SI, its unit in the setting's name (`<d>` is the mean grain diameter). An
*axis* is one number or a list of numbers: each list is an axis of the run matrix (their Cartesian
product). A `null` default means the setting is off, or follows another one, as its description says.
Editors complete a sweep file from the JSON schema, [sweep.schema.json](sweep.schema.json)
(`campaign schema --out sweep.schema.json`; [the tutorial](tutorial.md) shows how to point an editor at it).
"""


def _doc(model: type) -> str:
    return " ".join((model.__doc__ or "").split())


def markdown() -> str:
    """The whole reference: the file's own fields, then one section per block with its docstring."""
    schema = json_schema()
    defs = schema["$defs"]
    top = {k: v for k, v in schema["properties"].items() if k not in SECTION_MODELS}
    out = [HEADER, "## The file", "", _doc(Sweep), "",
           *field_rows({"extends": None, **Sweep.model_fields}, top, ""), ""]
    blocks = [*SECTION_MODELS.items(), ("impact.repeats.adaptive", AdaptiveRule), ("convergence", Convergence),
              ("convergence.rungs[]", Rung), ("screen", Screen), ("screen.parameters.<setting>", ScreenParameter),
              ("screen.targets[]", ScreenTarget), ("screen.calibrate", ScreenCalibration)]
    for name, model in blocks:
        out += [f"## `{name}`", "", _doc(model), "",
                *field_rows(model.model_fields, defs[model.__name__]["properties"], f"{name}."), ""]
    return "\n".join(out).rstrip("\n") + "\n"


FORMATS = {"json": json_text, "markdown": markdown}
"""`campaign schema --format`: what each format prints."""


def render(fmt: str) -> str:
    """The schema in one of FORMATS."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown schema format {fmt!r}; allowed: {', '.join(FORMATS)}")
    return FORMATS[fmt]()
