"""Bad sweep files through `campaign run`, as a hostile new user would write them.

Each must end with exit code 2 and a message naming the field (or the file's problem), no traceback,
and nothing created on disk; nothing from a sweep file may reach a deck as free text. A property test
throws random documents and random mutations of the shipped sweeps at the loader: it may only accept
them or raise the clear error.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from campaign.cli import main
from campaign.errors import SpecError
from campaign.executors.base import preflight
from campaign.plan import make_plan
from campaign.spec import SECTIONS, parse_sweep, read_yaml
from campaign.sweepfile import read_sweep_file

from ..conftest import SWEEPS

SMOKE = read_yaml((SWEEPS / "smoke.yaml").read_text())


def mutate(**changes):
    """The smoke sweep with dotted settings set (None at the top level deletes a key)."""
    data = copy.deepcopy(SMOKE)
    for key, value in changes.items():
        section, _, field = key.partition(".")
        if not field:
            if value is None:
                data.pop(section, None)
            else:
                data[section] = value
            continue
        data.setdefault(section, {})
        if isinstance(data[section], dict):
            data[section][field] = value
    return yaml.safe_dump(data, allow_unicode=True)


SMOKE_TEXT = (SWEEPS / "smoke.yaml").read_text()

# (name, file content as text or bytes, a string the error must contain)
CASES: list[tuple[str, str | bytes, str]] = [
    *[(f"unknown key in {s}", mutate(**{f"{s}.no_such_key": 1}), f"{s}.no_such_key: unknown setting")
      for s in SECTIONS if s not in ("grains", "impact")],
    ("unknown key in grains", mutate(**{"grains.colour": "red"}), "grains.colour: unknown setting"),
    ("unknown key in impact", mutate(**{"impact.spin": 3}), "impact.spin: unknown setting"),
    ("unknown top-level key", mutate(sweeep=1), "sweeep: unknown setting"),
    ("missing impact block", mutate(impact=None), "impact: required setting is missing"),
    ("missing grains block", mutate(grains=None), "grains: required setting is missing"),
    ("missing name", mutate(name=None), "name: required setting is missing"),
    ("duplicate key", SMOKE_TEXT.replace("  count: 120\n", "  count: 120\n  count: 240\n"),
     "the key 'count' is given twice"),
    ("duplicate block", SMOKE_TEXT + "impact:\n  incident_velocity_m_s: 9\n  repeats: 1\n", "the key 'impact' is given twice"),
    ("UTF-16 file", SMOKE_TEXT.encode("utf-16"), "UTF-16"),
    ("Latin-1 file", SMOKE_TEXT.replace("tiny end-to-end", "tiny end-to-end \u00e9").encode("latin-1"), "not UTF-8"),
    ("alias bomb", "a: &a [1,1,1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\n"
     "d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\ne: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\n"
     "f: [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]\n" + SMOKE_TEXT, "expands to more than"),
    ("alias bomb in a number field", SMOKE_TEXT.replace("  count: 120\n", "  count: &x [1, 1, 1, 1]\n") , "grains.count"),
    ("deep nesting", "x: " + "[" * 600 + "]" * 600 + "\n", "nests"),
    ("octal-looking integer", SMOKE_TEXT.replace("count: 120", "count: 0144"), "leading zero"),
    ("empty file", "", "must be a mapping"),
    ("only a comment", "# nothing\n", "must be a mapping"),
    ("a list, not a mapping", "- 1\n- 2\n", "must be a mapping"),
    ("a scalar", "42\n", "must be a mapping"),
    ("not YAML", "name: [unclosed\n", "not valid YAML"),
    ("tab indentation", SMOKE_TEXT.replace("  count: 120", "\tcount: 120"), "not valid YAML"),
    ("path traversal in name", mutate(name="../../etc/evil"), "name: String should match pattern"),
    ("slash in name", mutate(name="a/b"), "name: String should match pattern"),
    ("newline in name", mutate(name="ok\nshell rm -rf /"), "name: String should match pattern"),
    ("empty name", mutate(name=""), "name: String should match pattern"),
    ("NaN velocity", mutate(**{"impact.incident_velocity_m_s": float("nan")}), "expected a finite number"),
    ("inf density", mutate(**{"grains.density_kg_m3": float("inf")}), "expected a finite number"),
    ("string for a number", mutate(**{"impact.incident_velocity_m_s": "5"}), "expected a number, got '5'"),
    ("injection in a number", mutate(**{"impact.incident_velocity_m_s": "5\nshell rm -rf /"}), "expected a number"),
    ("injection in an enumeration", mutate(**{"liquid.model": "easo\nshell rm -rf /"}), "liquid.model"),
    ("injection in the geometry", mutate(**{"shortcuts.geometry": "monolayer; shell ls"}), "shortcuts.geometry"),
    ("boolean for a number", mutate(**{"grains.count": True}), "expected a whole number"),
    ("fractional count", mutate(**{"grains.count": 120.5}), "expected a whole number"),
    ("negative velocity", mutate(**{"impact.incident_velocity_m_s": -1.0}), "impact.incident_velocity_m_s"),
    ("zero velocity", mutate(**{"impact.incident_velocity_m_s": 0}), "impact.incident_velocity_m_s"),
    ("empty axis", mutate(**{"impact.incident_velocity_m_s": []}), "must not be empty"),
    ("a billion grains", mutate(**{"grains.count": 1_000_000_000}), "grains.count"),
    ("two grains", mutate(**{"grains.count": 2}), "grains.count: 2 grains do not cover the bed floor"),
    ("density 1e300", mutate(**{"grains.density_kg_m3": 1e300}), "grains.density_kg_m3"),
    ("a grain of 1e-268 m", mutate(**{"grains.diameter_mean_m": 6e-268}), "grains.diameter_mean_m"),
    ("restitution above 1", mutate(**{"material.restitution_coefficient": 5}), "material.restitution_coefficient"),
    ("restitution zero", mutate(**{"material.restitution_coefficient": 0}), "material.restitution_coefficient"),
    ("Poisson 0.5", mutate(**{"material.poissons_ratio": 0.5}), "material.poissons_ratio"),
    ("stiffer than diamond", mutate(**{"material.youngs_modulus_pa": 1e13}), "material.youngs_modulus_pa"),
    ("time step 1e-9", mutate(**{"numerics.timestep_fraction": 1e-9}), "numerics.timestep_fraction"),
    ("time step above the stable limit", mutate(**{"numerics.timestep_fraction": 0.4}), "numerics.timestep_fraction"),
    ("a dump every step", mutate(**{"output.motion_dump_interval_s": 1e-9}), "output.motion_dump_interval_s"),
    ("full dump longer than the run", mutate(**{"output.full_dump_interval_s": 1.0}), "output.full_dump_interval_s"),
    ("t_end before the landing", mutate(**{"impact.t_end_s": 1e-4}), "impact.t_end_s"),
    ("launch inside the bed", mutate(**{"impact.launch_height_diameters": 0.1}), "impact.launch_height_diameters"),
    ("window wider than the bed", mutate(**{"impact.target_window_diameters": 50}), "impact.target_window_diameters"),
    ("angle 90", mutate(**{"impact.incident_angle_deg": 90}), "impact.incident_angle_deg"),
    ("moisture 0.5", mutate(**{"liquid.moisture": 0.5}), "liquid.moisture"),
    ("moisture 5e-324", mutate(**{"liquid.moisture": [5e-324]}), "liquid.moisture: w = 4.94e-324 gives the mean pair a bridge"),
    ("wet grains whose size range reaches zero", mutate(**{"grains.diameter_std_m": 1.0}),
     "grains.truncation_sigma: mean - truncation_sigma * std must be > 0"),
    ("moisture too small for a bridge", mutate(**{"liquid.moisture": [1e-9]}), "below the 1e-17 m^3 under which LIGGGHTS"),
    ("t_end 1e300 s", mutate(**{"impact.t_end_s": 1e300}), "impact.t_end_s: 1e+300 s at the time step"),
    ("t_end past INT_MAX steps", mutate(**{"impact.t_end_s": 1e4}), "more than 2147483647 (INT_MAX"),
    ("settling for 1e300 s", mutate(**{"bed.settle_max_time_s": 1e300}), "bed.settle_max_time_s"),
    ("contact angle 90", mutate(**{"liquid.contact_angle_deg": 90}), "liquid.contact_angle_deg"),
    ("bond number without target", mutate(**{"liquid.cohesion": "bond_number"}), "liquid.target_bond_number"),
    ("reduced without E", mutate(numerics={"stiffness_policy": "reduced"}), "numerics.reduced_youngs_modulus_pa"),
    ("E below LIGGGHTS' floor", mutate(**{"numerics.reduced_youngs_modulus_pa": 1e3}), "numerics.reduced_youngs_modulus_pa"),
    ("bad policy", mutate(**{"numerics.stiffness_policy": "soft"}), "numerics.stiffness_policy"),
    ("bad speed definition", mutate(**{"analysis.ejection_speed_definition": "mean"}), "analysis.ejection_speed_definition"),
    ("zero repeats", mutate(**{"impact.repeats": 0}), "impact.repeats"),
    ("zero beds", mutate(**{"bed.count": 0}), "bed.count"),
    ("negative seed", mutate(seed=-1), "seed"),
    ("five axes of 100 values", mutate(**{"impact.incident_velocity_m_s": [1 + i / 100 for i in range(100)],
                                          "impact.incident_angle_deg": [5 + i / 10 for i in range(100)],
                                          "liquid.moisture": [i / 1000 for i in range(100)],
                                          "material.friction_coefficient": [i / 100 for i in range(100)],
                                          "material.restitution_coefficient": [0.5 + i / 250 for i in range(100)]}),
     "the sweep means 10,000,000,000 impacts"),
    ("a 50,000-value axis of bad values", mutate(**{"impact.incident_velocity_m_s": [-1.0] * 50_000}),
     "and 49997 more values like these"),
    ("extra case with an unknown key", mutate(extra_cases=[{"impact.spin": 1}]), "extra_cases.0.impact.spin"),
    ("extra case with a list", mutate(extra_cases=[{"impact.incident_velocity_m_s": [1, 2]}]), "must be one value"),
    ("extra case changing bed.count", mutate(extra_cases=[{"bed.count": 2}]), "not allowed in an extra case"),
    ("rung changing physics", mutate(convergence={"faithful": "a", "rungs": [
        {"name": "a"}, {"name": "b", "settings": {"material.friction_coefficient": 0.1}}]}), "numerical settings only"),
    ("settle stiffness below the floor", mutate(**{"bed.settle_youngs_modulus_pa": 1.0}), "bed.settle_youngs_modulus_pa"),
]


@pytest.mark.parametrize("name, content, expected", CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_refused_with_the_field_named(tmp_path, capsys, name, content, expected):
    path = tmp_path / "sweep.yaml"
    (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    ws = tmp_path / "ws"
    code = main(["run", str(path), "--workspace", str(ws)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert expected in err, err
    assert "Traceback" not in err and len(err) < 5_000
    assert not ws.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["sweep.yaml"]


def test_at_least_sixty_bad_inputs_are_tried():
    assert len(CASES) >= 60


def _clear_or_accepted(text: str, tmp: Path) -> None:
    """The loader and the planner either accept the text or raise SpecError: nothing else."""
    path = tmp / "s.yaml"
    path.write_text(text)
    try:
        data = read_sweep_file(path)
        plan = make_plan(parse_sweep(data, str(path)))
        preflight(plan)
    except SpecError as exc:
        assert exc.messages and all(len(m) < 2_000 for m in exc.messages)


yaml_scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6), st.floats(allow_nan=True),
                         st.text(max_size=20))
yaml_docs = st.recursive(yaml_scalars, lambda children: st.one_of(
    st.lists(children, max_size=4), st.dictionaries(st.text(max_size=12), children, max_size=4)), max_leaves=25)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(doc=yaml_docs)
def test_random_documents_get_only_the_clear_error(tmp_path, doc):
    _clear_or_accepted(yaml.safe_dump(doc, allow_unicode=True), tmp_path)


SHIPPED = {p.name: read_yaml(p.read_text()) for p in sorted(SWEEPS.glob("*.yaml"))}
FIELDS = [(name, s, f) for name, data in SHIPPED.items() for s in SECTIONS
          if isinstance(data.get(s), dict) for f in data[s]]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(target=st.sampled_from(FIELDS), value=st.one_of(yaml_scalars, st.lists(yaml_scalars, max_size=3)),
       drop=st.booleans())
def test_mutated_shipped_sweeps_get_only_the_clear_error(tmp_path, target, value, drop):
    name, section, field = target
    data = copy.deepcopy(SHIPPED[name])
    if drop:
        del data[section][field]
    else:
        data[section][field] = value
    if isinstance(value, float) and math.isnan(value):
        data[section][field] = value
    _clear_or_accepted(yaml.safe_dump(data, allow_unicode=True), tmp_path)


@pytest.mark.parametrize("word", ["easo\n", "easo\nshell rm -rf /", "easo\r"])
def test_the_deck_guard_refuses_a_word_with_a_line_break(word):
    """deck_safe is the last guard before a deck: an enumeration-like word must be matched whole, so a
    trailing newline (which `match` with `$` accepts) cannot start a LIGGGHTS command of its own."""
    from campaign.render import deck_safe

    deck_safe({"model": "easo", "style": "hooke/stiffness"})
    with pytest.raises(ValueError, match="numbers and enumerations only"):
        deck_safe({"capillary": {"model": word}})


def test_control_characters_in_a_message_are_shown_escaped(tmp_path, capsys):
    """A key, a value and a path that hold an ANSI escape, a carriage return or a line break reach the
    terminal escaped (the terminal would act on them raw); Unicode letters and the layout stay."""
    import unicodedata

    data = read_yaml(mutate(**{"grains.col\x1b[31mour\r": 1, "grains.d\u00e9j\u00e0\nvu": 2,
                               "impact.incident_velocity_m_s": "fast\x1b[2J\rX"}))
    folder = tmp_path / "odd\x1b]0;title\x07\r"
    folder.mkdir()
    path = folder / "sweep.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    raw = sorted({c for c in err if unicodedata.category(c) == "Cc" and c != "\n"})
    assert raw == [], raw
    assert "grains.col\\x1b[31mour\\r: unknown setting" in err
    assert "odd\\x1b]0;title\\x07\\r" in err and "got 'fast\\x1b[2J\\rX'" in err
    assert "d\u00e9j\u00e0" in err  # Unicode letters as they are
    # a line break inside a message stays one, but its continuation cannot start a line of its own
    lines = err.splitlines()
    assert lines[0].startswith("campaign: ") and all(line.startswith(("campaign: ", "  - ", "    ")) for line in lines)
    assert any(line.startswith("    vu: unknown setting") for line in lines)
