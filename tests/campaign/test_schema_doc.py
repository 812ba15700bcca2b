"""`campaign schema`: the JSON schema editors complete a sweep file with, and the Markdown reference, both
from campaign/spec.py; the committed copies (docs/guide/) must be what `make docs` would write now."""

from __future__ import annotations

import json

import pytest
from pydantic import BaseModel, Field

from campaign import schema_doc
from campaign.cli import main
from campaign.sweepfile import read_yaml

from ..conftest import ROOT, SWEEPS

jsonschema = pytest.importorskip("jsonschema")

GUIDE = ROOT / "docs" / "guide"


def test_the_committed_reference_and_schema_are_current():
    """Regenerated here and compared: a setting added or changed without `make docs` fails."""
    assert (GUIDE / "sweep_reference.md").read_text() == schema_doc.markdown(), "run `make docs`"
    assert (GUIDE / "sweep.schema.json").read_text() == schema_doc.json_text(), "run `make docs`"


def _validator():
    schema = schema_doc.json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("path", sorted(SWEEPS.glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_sweep_file_is_valid_under_the_editor_schema(path):
    """As an editor sees the file: its own text, `extends:` unresolved."""
    errors = [e.message for e in _validator().iter_errors(read_yaml(path.read_text()))]
    assert errors == []


def _messages(doc) -> list[str]:
    return [e.message for e in _validator().iter_errors(doc)]


def test_the_editor_schema_marks_what_the_validator_refuses():
    good = read_yaml((SWEEPS / "smoke.yaml").read_text())
    assert _messages(good) == []
    assert _messages({**good, "impact": {**good["impact"], "incident_angle": 8}})  # unknown key
    assert _messages({**good, "impact": {**good["impact"], "incident_angle_deg": 95}})  # out of range
    assert _messages({**good, "impact": {**good["impact"], "t_end_s": "0.01"}})  # a string, not a number
    assert _messages({**good, "liquid": {**good["liquid"], "model": "lian"}})  # not a choice
    assert _messages({**good, "impact": {**good["impact"], "incident_velocity_m_s": []}})  # an empty axis


def test_what_is_required_is_required_only_without_extends():
    standalone = read_yaml((SWEEPS / "smoke.yaml").read_text())
    no_seed = {k: v for k, v in standalone.items() if k != "seed"}
    no_repeats = {**standalone, "impact": {k: v for k, v in standalone["impact"].items() if k != "repeats"}}
    assert any("'seed' is a required property" in m for m in _messages(no_seed))
    assert any("'repeats' is a required property" in m for m in _messages(no_repeats))
    assert _messages({"extends": "smoke.yaml", "name": "x", "impact": {"incident_angle_deg": 8}}) == []


def test_an_axis_is_one_number_or_a_list_with_standard_bounds():
    prop = schema_doc.json_schema()["$defs"]["Impact"]["properties"]["incident_angle_deg"]
    number, array = prop["anyOf"]
    assert number == {"exclusiveMinimum": 0, "exclusiveMaximum": 90, "type": "number"}
    assert array["items"] == number and array["minItems"] == 1


def test_describe_field_reads_axes_choices_and_null():
    axis = {"anyOf": [{"type": "number", "minimum": 0}, {"type": "array", "items": {"type": "number"}}]}
    assert schema_doc.describe_field(axis) == ("axis of numbers", ">= 0")
    assert schema_doc.describe_field({"anyOf": [axis, {"type": "null"}]}) == ("axis of numbers or null", ">= 0")
    assert schema_doc.describe_field({"enum": ["a", "b"], "type": "string"}) == ("choice", "`a`, `b`")
    assert schema_doc.describe_field({"type": "integer", "minimum": 1}) == ("integer", ">= 1")
    assert schema_doc.describe_field({"anyOf": [{"$ref": "#/$defs/Rung"}, {"type": "null"}]}) == ("section or null", "")
    assert schema_doc.describe_field({"type": "array", "minItems": 2}) == ("list", "at least 2 items")
    assert schema_doc.describe_field({"type": "object"}) == ("mapping", "")


def test_the_reference_has_a_row_per_setting_with_its_unit_and_default():
    text = schema_doc.markdown()
    row = next(line for line in text.splitlines() if line.startswith("| `impact.incident_angle_deg`"))
    assert "| axis of numbers | `11.5` | > 0, < 90 | deg |" in row
    density = next(line for line in text.splitlines() if line.startswith("| `grains.density_kg_m3`"))
    assert "| kg/m3 |" in density
    assert "| `bed.wet_preparation` | choice | `\"relax_dry\"` | `relax_dry`, `drop_wet` |" in text


def test_every_setting_has_a_description():
    assert schema_doc.undescribed() == []

    class Sloppy(BaseModel):
        said: int = Field(1, description="a setting")
        unsaid: int = 2

    assert schema_doc.undescribed({"s": Sloppy}) == ["s.unsaid"]


def test_the_command_prints_and_writes_both_formats(tmp_path, capsys):
    out = tmp_path / "sweep.schema.json"
    assert main(["schema", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["properties"]["extends"]["type"] == "string"
    assert main(["schema", "--format", "markdown"]) == 0
    assert capsys.readouterr().out == schema_doc.markdown()
    with pytest.raises(SystemExit) as stop:
        main(["schema", "--format", "yaml"])
    assert stop.value.code == 2
    with pytest.raises(ValueError, match="allowed: json, markdown"):
        schema_doc.render("yaml")
