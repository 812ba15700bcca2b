"""campaign.spec helpers the mutation run found unchecked: how values are quoted in messages, the axis and
analysis-field builders, which settings a convergence rung may change, and errors naming the file."""

from __future__ import annotations

import copy

import pytest
import yaml
from pydantic import BaseModel, ValidationError

from analysis.definitions import DEFINITIONS
from campaign.errors import SpecError
from campaign.plan import make_plan
from campaign.spec import (
    SECTIONS,
    _definition,
    _grouped,
    axis,
    expand_rungs,
    is_rung_setting,
    load_sweep,
    matrix_size,
    parse_sweep,
    quoted,
)


def test_quoted_values_are_short():
    assert quoted(list(range(10))) == "[0, 1, 2, 3, ...]"  # four elements
    assert quoted({i: i for i in range(6)}) == "{0: 0, 1: 1, 2: 2, 3: 3, ...}"
    assert quoted([[[[1]]]]) == "[[[...]]]"  # two levels
    exact = quoted("a" * 58)  # 58 characters and two quotes: exactly the limit, kept whole
    assert exact == repr("a" * 58) and len(exact) == 60
    long = quoted(["x" * 50, "y" * 50])
    assert len(long) == 63 and long.endswith("...") and long.startswith("['xxxx")
    assert len(quoted("z" * 500)) <= 60
    short = quoted(["w" * 30] * 3, limit=20)
    assert len(short) == 23 and short.endswith("...")


def test_an_axis_is_a_number_or_a_non_empty_list_bounded_elementwise():
    class M(BaseModel):
        a: axis(float, ge=0.0)

    assert M(a=1.5).a == [1.5]
    assert M(a=[0.0, 2.0]).a == [0.0, 2.0]
    assert M(a=(1.0,)).a == [1.0]
    with pytest.raises(ValidationError):
        M(a=[])
    with pytest.raises(ValidationError):
        M(a=[1.0, -1.0])


def test_analysis_fields_take_their_default_and_meaning_from_the_definitions():
    for name, (default, meaning) in DEFINITIONS.items():
        field = _definition(name)
        assert field.default == default and field.description == meaning


@pytest.mark.parametrize("key, expected", [
    ("numerics.timestep_fraction", True), ("shortcuts.geometry", True), ("output.full_dump_interval_s", True),
    ("bed.cooling_time_s", True), ("bed.settle_youngs_modulus_pa", True), ("bed.count", False),
    ("bed.length_diameters", False), ("grains.diameter_mean_m", False), ("impact.cooling_time_s", False),
    ("liquid.moisture", False),
])
def test_which_settings_a_rung_may_change(key, expected):
    assert is_rung_setting(key) is expected


def test_a_sweep_without_a_ladder_has_no_rungs(sweep_dict):
    assert expand_rungs(parse_sweep(sweep_dict)) == []


def test_whole_file_errors_name_the_file(tmp_path, sweep_dict):
    listing = tmp_path / "list.yaml"
    listing.write_text("- 1\n- 2\n")
    with pytest.raises(SpecError) as err:
        load_sweep(listing)
    assert err.value.messages == [f"{listing}: the sweep file must be a mapping of settings"]
    huge = dict(sweep_dict)
    huge["impact"] = {**sweep_dict["impact"], "incident_velocity_m_s": [1.0 + k / 1000 for k in range(1001)]}
    huge["liquid"] = {**sweep_dict["liquid"], "moisture": [k / 10000 for k in range(1001)]}
    big = tmp_path / "big.yaml"
    big.write_text(yaml.safe_dump(huge))
    with pytest.raises(SpecError) as err:
        load_sweep(big)
    assert err.value.messages[0].startswith(f"{big}: the sweep means 1,002,001 impacts")


# ------------------------------------------------- tests written against the survivors of the second run


def _refusal(data) -> list[str]:
    with pytest.raises(SpecError) as err:
        parse_sweep(data)
    return err.value.messages


def test_a_non_finite_value_is_quoted_back(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["impact"]["incident_velocity_m_s"] = [2.0, float("inf")]
    assert _refusal(data) == ["impact.incident_velocity_m_s.1: expected a finite number, got inf"]


def test_an_unknown_key_deep_in_the_ladder_is_named(sweep_dict):
    """convergence is optional (Convergence | None): an unknown key in one of its rungs is still an error
    naming the key, not a crash while looking for the allowed names."""
    data = copy.deepcopy(sweep_dict)
    data["convergence"] = {"faithful": "a", "rungs": [{"name": "a", "colour": 1}, {"name": "b"}]}
    messages = _refusal(data)
    assert len(messages) == 1 and messages[0].startswith("convergence.rungs.0.colour: unknown setting")


def test_the_largest_sweep_planned_is_a_million_impacts(sweep_dict):
    """'the tool plans at most 1,000,000': exactly a million (4 cases x 250,000 repeats) is accepted."""
    data = copy.deepcopy(sweep_dict)
    data["impact"]["repeats"] = 250_000
    assert matrix_size(parse_sweep(data)) == 1_000_000
    data["impact"]["repeats"] = 250_001
    assert _refusal(data)[0].endswith("the sweep means 1,000,004 impacts (the product of its axes times the "
                                      "repeats); the tool plans at most 1,000,000: split it into several sweeps")


def test_matrix_size_is_the_number_of_impacts_planned(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["impact"]["repeats"] = 3
    data["extra_cases"] = [{"impact.incident_velocity_m_s": 3.0}]
    sweep = parse_sweep(data)
    assert matrix_size(sweep) == (2 * 2 + 1) * 3 == len(make_plan(sweep).impacts)


def test_at_most_three_messages_per_field_and_every_field_named(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["impact"]["incident_velocity_m_s"] = [f"v{k}" for k in range(10)]  # ten different bad values
    data["liquid"]["moisture"] = [-0.1, -0.2, -0.3]  # exactly three
    data["grains"]["density_kg_m3"] = -1.0
    messages = _refusal(data)
    velocity = [m for m in messages if m.startswith("impact.incident_velocity_m_s.")]
    assert velocity == [f"impact.incident_velocity_m_s.{k}: expected a number, got 'v{k}'" for k in range(3)]
    assert "impact.incident_velocity_m_s: ... and 7 more values like these" in messages
    assert [m for m in messages if m.startswith("liquid.moisture")] == [
        f"liquid.moisture.{k}: Input should be greater than or equal to 0" for k in range(3)]
    assert [m for m in messages if m.startswith("grains.")] == [
        "grains.density_kg_m3.0: Input should be greater than or equal to 100"]
    assert len(messages) == 3 + 1 + 3 + 1


def test_a_repeated_message_is_given_once_and_the_rest_kept():
    assert _grouped(["a: x", "a: x", "b: y", "a.1: z"]) == ["a: x", "b: y", "a.1: z"]


def test_extra_cases_with_unknown_sections_are_refused_and_the_others_still_checked(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["extra_cases"] = [{"colour.hue": 1}, {"liquid.moisture": -1.0}]
    messages = _refusal(data)
    assert messages[0].startswith("extra_cases.0.colour.hue: unknown setting; use section.field with a section of")
    assert messages[1:] == ["extra_cases.1.liquid.moisture.0: Input should be greater than or equal to 0"]


def test_each_extra_case_is_checked_on_its_own(sweep_dict):
    """A setting of one extra case does not leak into the next one: the second case is the reduced policy
    with the sweep's modulus, valid, although the first case cleared the modulus."""
    data = copy.deepcopy(sweep_dict)
    data["extra_cases"] = [{"numerics.stiffness_policy": "paper", "numerics.reduced_youngs_modulus_pa": None},
                           {"numerics.stiffness_policy": "reduced"}]
    sweep = parse_sweep(data)
    assert sweep.extra_cases == [{"numerics.stiffness_policy": "paper", "numerics.reduced_youngs_modulus_pa": None},
                                 {"numerics.stiffness_policy": "reduced"}]


def test_a_rung_naming_an_unknown_section_is_refused(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["convergence"] = {"faithful": "a", "rungs": [{"name": "a"}, {"name": "b", "settings": {"colour.hue": 1}}]}
    assert _refusal(data) == ["convergence.rungs.1.settings.colour.hue: unknown setting; use section.field "
                              "with a section of " + ", ".join(SECTIONS)]


def test_every_rung_that_does_not_validate_is_reported(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data["convergence"] = {"faithful": "a", "rungs": [
        {"name": "a", "settings": {"numerics.timestep_fraction": -1.0}},
        {"name": "a", "settings": {"output.full_dump_interval_s": -1.0}}]}
    messages = _refusal(data)
    assert "convergence.rungs: the rung name 'a' is used twice" in messages
    assert any(m.startswith("convergence.rungs.a.numerics.timestep_fraction") for m in messages)
    assert any(m.startswith("convergence.rungs.a.output.full_dump_interval_s") for m in messages)
