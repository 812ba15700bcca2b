"""campaign.spec helpers the mutation run found unchecked: how values are quoted in messages, the axis and
analysis-field builders, which settings a convergence rung may change, and errors naming the file."""

from __future__ import annotations

import pytest
import yaml
from pydantic import BaseModel, ValidationError

from analysis.definitions import DEFINITIONS
from campaign.errors import SpecError
from campaign.spec import _definition, axis, expand_rungs, is_rung_setting, load_sweep, parse_sweep, quoted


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
