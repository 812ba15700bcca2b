"""The sweep schema: every bad input is one clear message naming the field, exit code 2."""

from __future__ import annotations

import copy

import pytest
import yaml
from pydantic import BaseModel, ValidationError

from analysis.definitions import DEFINITIONS
from campaign.cli import main
from campaign.plan import make_plan
from campaign.spec import (
    SECTIONS,
    SpecError,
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

from ..conftest import SWEEPS


@pytest.mark.parametrize("name", ["smoke", "demo", "dun2022"])
def test_shipped_sweeps_are_valid(name):
    sweep = load_sweep(SWEEPS / f"{name}.yaml")
    assert sweep.name == name


def _errors(data) -> list[str]:
    with pytest.raises(SpecError) as exc:
        parse_sweep(data)
    return exc.value.messages


@pytest.mark.parametrize(
    "section, field, value, expected",
    [
        ("impact", "incident_velocity_m_s", [-1.0], "impact.incident_velocity_m_s.0: Input should be greater than or equal to 0.01"),
        ("impact", "incident_angle_deg", 90, "impact.incident_angle_deg.0: Input should be less than 90"),
        ("impact", "incident_angle_deg", 0, "impact.incident_angle_deg.0: Input should be greater than 0"),
        ("liquid", "moisture", [0.0, 0.5], "liquid.moisture.1: Input should be less than or equal to 0.3"),
        ("liquid", "moisture", [-0.01], "liquid.moisture.0: Input should be greater than or equal to 0"),
        ("impact", "repeats", 0, "impact.repeats: Input should be greater than or equal to 1"),
        ("impact", "incident_velocity_m_s", [], "impact.incident_velocity_m_s: must not be empty"),
        ("impact", "incident_velocity_m_s", "fast", "impact.incident_velocity_m_s.0: expected a number, got 'fast'"),
        ("grains", "count", 10.5, "grains.count.0: expected a whole number, got 10.5"),
        ("material", "restitution_coefficient", True, "expected a number, got True"),
    ],
)
def test_bad_values_name_the_field(sweep_dict, section, field, value, expected):
    data = copy.deepcopy(sweep_dict)
    data.setdefault(section, {})[field] = value
    messages = _errors(data)
    assert any(expected in m for m in messages), messages


def test_unknown_key_lists_the_allowed_ones(sweep_dict):
    sweep_dict["impact"]["incident_speed"] = 3
    (message,) = _errors(sweep_dict)
    assert message.startswith("impact.incident_speed: unknown setting; allowed here:")
    assert "incident_velocity_m_s" in message and "repeats" in message


def test_unknown_top_level_key(sweep_dict):
    sweep_dict["wind"] = 1
    (message,) = _errors(sweep_dict)
    assert message.startswith("wind: unknown setting; allowed here:") and "grains" in message


def test_all_problems_reported_at_once(sweep_dict):
    sweep_dict["impact"]["repeats"] = 0
    sweep_dict["liquid"]["moisture"] = 2
    sweep_dict["bogus"] = 1
    assert len(_errors(sweep_dict)) == 3


def test_missing_required_setting(sweep_dict):
    del sweep_dict["impact"]["repeats"]
    assert _errors(sweep_dict) == ["impact.repeats: required setting is missing"]


def test_policy_needs_its_number(sweep_dict):
    del sweep_dict["numerics"]["reduced_youngs_modulus_pa"]
    (message,) = _errors(sweep_dict)
    assert "numerics.reduced_youngs_modulus_pa: required when numerics.stiffness_policy is 'reduced'" in message


def test_bond_number_cohesion_needs_target(sweep_dict):
    sweep_dict["liquid"]["cohesion"] = "bond_number"
    (message,) = _errors(sweep_dict)
    assert "liquid.target_bond_number: required" in message


def test_enumeration_lists_choices(sweep_dict):
    sweep_dict["liquid"]["model"] = "pfc"
    (message,) = _errors(sweep_dict)
    assert message.startswith("liquid.model:") and "'easo'" in message and "'washino'" in message


def test_extra_cases_are_checked(sweep_dict):
    sweep_dict["extra_cases"] = [{"impact.incident_velocity_m_s": -2}, {"impact.nope": 1}]
    messages = _errors(sweep_dict)
    assert any(m.startswith("extra_cases.0.impact.incident_velocity_m_s.0: Input should be greater than or equal to 0.01") for m in messages)
    assert any(m.startswith("extra_cases.1.impact.nope: unknown setting") for m in messages)


def test_yaml_exponents_without_dot_are_numbers(tmp_path, sweep_dict):
    sweep_dict["numerics"]["reduced_youngs_modulus_pa"] = "@E@"
    text = yaml.safe_dump(sweep_dict).replace("'@E@'", "5e6")
    path = tmp_path / "s.yaml"
    path.write_text(text)
    assert load_sweep(path).numerics.reduced_youngs_modulus_pa == [5e6]


def test_cli_exit_code_2_and_message(tmp_path, sweep_dict, capsys):
    sweep_dict["impact"]["incident_angle_deg"] = 120
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(sweep_dict))
    assert main(["run", str(path), "--workspace", str(tmp_path / "ws")]) == 2
    err = capsys.readouterr().err
    assert "impact.incident_angle_deg.0: Input should be less than 90" in err
    assert not (tmp_path / "ws").exists()


def test_cli_refuses_unstable_timestep_before_running(tmp_path, sweep_dict, capsys):
    sweep_dict["numerics"]["timestep_fraction"] = 0.3
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(sweep_dict))
    assert main(["run", str(path), "--workspace", str(tmp_path / "ws")]) == 2
    err = capsys.readouterr().err
    assert "numerics.timestep_fraction: 0.3 of the smallest contact time" in err
    assert "above the stable limit 0.25" in err
    assert not (tmp_path / "ws").exists()


def test_extra_case_may_set_several_fields_of_one_block(sweep_dict):
    sweep_dict["extra_cases"] = [{"liquid.moisture": 0.03, "liquid.cohesion": "bond_number",
                                  "liquid.target_bond_number": 1.0}]
    assert parse_sweep(sweep_dict).extra_cases[0]["liquid.cohesion"] == "bond_number"


@pytest.mark.parametrize("case, expected", [
    ({"impact.repeats": 2.5}, "extra_cases.0.impact.repeats: expected a whole number"),
    ({"grains.count": "many"}, "extra_cases.0.grains.count.0: expected a whole number"),
    ({"numerics.stiffness_policy": "paper", "numerics.timestep_fraction": -1},
     "extra_cases.0.numerics.timestep_fraction.0: Input should be greater than or equal to 0.001"),
    ({"bed.count": 3}, "extra_cases.0.bed.count: not allowed in an extra case"),
    ({"liquid.cohesion": "bond_number"}, "liquid.target_bond_number: required"),
])
def test_extra_cases_validated_as_whole_sweeps(sweep_dict, case, expected):
    sweep_dict["extra_cases"] = [case]
    messages = _errors(sweep_dict)
    assert any(expected in m for m in messages), messages


def test_extra_case_values_are_the_validated_ones(sweep_dict):
    sweep_dict["extra_cases"] = [{"impact.repeats": 2.0, "grains.count": 150.0}]
    case = parse_sweep(sweep_dict).extra_cases[0]
    assert case == {"impact.repeats": 2, "grains.count": 150}
    assert isinstance(case["grains.count"], int)


@pytest.mark.parametrize("section, field, value, expected", [
    ("impact", "launch_height_diameters", 0.3, "impact.launch_height_diameters: the incident grain would start inside"),
    ("impact", "target_window_diameters", 30, "impact.target_window_diameters: the impact points"),
    ("impact", "t_end_s", 0.001, "impact.t_end_s: 0.001 s ends before the incident grain reaches the bed"),
    ("output", "full_dump_interval_s", 0.5, "output.full_dump_interval_s: longer than impact.t_end_s"),
    ("bed", "cooling_time_s", 1e-6, "bed.cooling_time_s: 1e-06 s is under 20 time steps"),
    ("bed", "length_diameters", 2.1, "bed.length_diameters: the bed"),
])
def test_runs_that_cannot_work_are_refused_before_running(tmp_path, sweep_dict, capsys, section, field, value, expected):
    sweep_dict[section][field] = value
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(sweep_dict))
    assert main(["validate", str(path)]) == 2
    assert expected in capsys.readouterr().err


def test_too_soft_for_the_speed_is_refused(tmp_path, sweep_dict, capsys):
    sweep_dict["impact"]["incident_velocity_m_s"] = [2.0, 40.0]
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(sweep_dict))
    assert main(["validate", str(path)]) == 2
    assert "at V_in = 40 m/s the incident grain would overlap" in capsys.readouterr().err


def _write(path, text):
    path.write_text(text)
    return path


def test_extends_changes_only_what_the_variant_gives(tmp_path):
    from campaign.sweepfile import read_sweep_file

    base = (SWEEPS / "smoke.yaml").read_text()
    _write(tmp_path / "base.yaml", base)
    variant = _write(tmp_path / "variant.yaml", "extends: base.yaml\nname: variant\n"
                     "impact: {incident_velocity_m_s: [9]}\nshortcuts: {geometry: disks}\n")
    plain = read_sweep_file(tmp_path / "base.yaml")
    data = read_sweep_file(variant)
    assert data["name"] == "variant" and data["impact"]["incident_velocity_m_s"] == [9]
    assert data["shortcuts"]["geometry"] == "disks"
    # every other key of a changed section, and every other section, is the base's
    assert {k: v for k, v in data["impact"].items() if k != "incident_velocity_m_s"} == \
        {k: v for k, v in plain["impact"].items() if k != "incident_velocity_m_s"}
    assert data["grains"] == plain["grains"] and data["liquid"] == plain["liquid"]
    parse_sweep(data)


@pytest.mark.parametrize("text, needle", [
    ("extends: base.yaml\n", "needs its own name"),
    ("extends: missing.yaml\nname: v\n", "is not a file"),
    ("extends: 3\nname: v\n", "must be the path"),
    ("extends: loop.yaml\nname: v\n", "leads back"),
])
def test_extends_refusals_name_the_field(tmp_path, text, needle):
    from campaign.sweepfile import read_sweep_file

    _write(tmp_path / "base.yaml", (SWEEPS / "smoke.yaml").read_text())
    _write(tmp_path / "loop.yaml", "extends: loop.yaml\nname: loop\n")
    with pytest.raises(SpecError) as err:
        read_sweep_file(_write(tmp_path / "v.yaml", text))
    assert needle in str(err.value) and "extends" in str(err.value)


@pytest.mark.parametrize("name", ["smoke\n", "smoke\r", "smoke\n\n"])
def test_a_name_with_a_trailing_newline_is_refused(sweep_dict, name):
    """The name patterns must hold for the whole string: a `$` that also matched before a final newline
    would let "smoke\\n" become a workspace folder (and a rung name a table row) holding a line break."""
    sweep_dict["name"] = name
    assert any(m.startswith("name: String should match pattern") for m in _errors(sweep_dict))
    ladder = copy.deepcopy(sweep_dict)
    ladder["name"] = "smoke"
    ladder["convergence"] = {"faithful": "a", "rungs": [{"name": "a"}, {"name": name}]}
    assert any(m.startswith("convergence.rungs.1.name: String should match pattern") for m in _errors(ladder))


def test_extends_into_a_loop_of_symbolic_links_is_a_clear_error(tmp_path):
    """A file that is a link to itself, or two links to each other: pathlib raises RuntimeError (OSError
    from 3.13) on resolving them, which reached the user as a traceback."""
    from campaign.sweepfile import read_sweep_file

    (tmp_path / "self.yaml").symlink_to("self.yaml")
    (tmp_path / "a.yaml").symlink_to("b.yaml")
    (tmp_path / "b.yaml").symlink_to("a.yaml")
    for target in ("self.yaml", "a.yaml"):
        variant = _write(tmp_path / "v.yaml", f"extends: {target}\nname: v\n")
        with pytest.raises(SpecError) as err:
            read_sweep_file(variant)
        assert f"extends: {target} is a symbolic link that leads back to itself" in str(err.value)


@pytest.mark.parametrize("target, needle", [
    ("/etc/hostname", "is not a relative path"),
    ("{outside}", "is not a relative path"),
    ("../outside/base.yaml", "leads out of the sweep's folder"),
    ("sub/../../outside/base.yaml", "leads out of the sweep's folder"),
    ("link.yaml", "leads out of the sweep's folder"),  # a link inside the folder to a file outside it
    ("inner/deeper.yaml", "leads out of the sweep's folder"),  # a base of the chain extending out of it
])
def test_extends_stays_inside_the_folder_of_the_sweep_file_given(tmp_path, target, needle):
    """The docs say "relative to this one": an absolute path, or one that leaves the folder of the sweep
    file on the command line (symbolic links resolved), would let a sweep file read any file of the user
    (and, run as root, /etc/shadow) into its error messages."""
    from campaign.sweepfile import read_sweep_file

    outside = tmp_path / "outside" / "base.yaml"
    outside.parent.mkdir()
    _write(outside, (SWEEPS / "smoke.yaml").read_text())
    home = tmp_path / "home"
    (home / "inner").mkdir(parents=True)
    (home / "link.yaml").symlink_to(outside)
    _write(home / "inner" / "deeper.yaml", "extends: ../../outside/base.yaml\nname: deeper\n")
    variant = _write(home / "v.yaml", f"extends: {target.format(outside=outside)}\nname: v\n")
    with pytest.raises(SpecError) as err:
        read_sweep_file(variant)
    assert needle in str(err.value) and "extends" in str(err.value)


def test_extends_inside_the_folder_and_its_subfolders_still_works(tmp_path):
    from campaign.sweepfile import read_sweep_file

    (tmp_path / "bases").mkdir()
    _write(tmp_path / "bases" / "smoke.yaml", (SWEEPS / "smoke.yaml").read_text())
    _write(tmp_path / "bases" / "mid.yaml", "extends: ../bases/./smoke.yaml\nname: mid\n")
    data = read_sweep_file(_write(tmp_path / "v.yaml", "extends: bases/mid.yaml\nname: v\n"))
    assert data["name"] == "v" and data["grains"]["count"] == 120
    parse_sweep(data)


SECRET = "hunter2-do-not-print"


@pytest.mark.parametrize("base_text, kind", [
    (f"name: [{SECRET}\n", "line 2, column 1"),  # the YAML error's snippet quoted the line
    (f"{SECRET}: 1\n{SECRET}: 2\n", "line 2, column 1: a key is given twice"),
    (f"a: *{SECRET}\n", "line 1, column 4: found undefined alias"),
    (f"a: \"\\q{SECRET}\"\n", "line 1, column 6"),
    (f"a: !{SECRET} x\n", "line 1, column 4"),
    (f"a: 0{123}\nb: {SECRET}\n", "line 1, column 4: an integer with a leading zero"),
    (f"\t{SECRET}: 1\n", "line 1, column 1"),
    (f"a: {SECRET}\x07\n", "a character YAML does not accept"),
    (f"- {SECRET}\n", "is not a sweep file"),
])
def test_an_extended_files_content_is_never_quoted_in_an_error(tmp_path, base_text, kind):
    """Only the user's own top-level file is quoted: of a file the chain reads, an error gives the line,
    the column and the kind of problem (PyYAML's message quoted the file line by line)."""
    from campaign.sweepfile import read_sweep_file

    _write(tmp_path / "base.yaml", base_text)
    with pytest.raises(SpecError) as err:
        read_sweep_file(_write(tmp_path / "v.yaml", "extends: base.yaml\nname: v\n"))
    text = str(err.value)
    assert SECRET not in text and kind in text and "base.yaml" in text, text


def test_the_users_own_file_is_still_quoted(tmp_path):
    from campaign.sweepfile import read_sweep_file

    with pytest.raises(SpecError) as err:
        read_sweep_file(_write(tmp_path / "v.yaml", f"name: [{SECRET}\n"))
    assert SECRET in str(err.value) and "not valid YAML" in str(err.value)


# -------------------- folded in from tests/test_mutants_spec.py (before the tests mirrored the packages)
# campaign.spec helpers the mutation run found unchecked: how values are quoted in messages, the axis and
# analysis-field builders, which settings a convergence rung may change, and errors naming the file.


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
