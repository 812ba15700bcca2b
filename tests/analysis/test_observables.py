"""analysis/observables: the registry every list of observables reads, the generated definitions, and the
tables' data dictionary (analysis/datadict.py)."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import analysis.splash as splash
from analysis import convergence, convergence_summary, datadict, report, tables
from analysis.figures import summary as figure_summary
from analysis.observables import FAMILIES, REGISTRY, Family, Observable, Plot, get, measure, names
from analysis.observables.base import observable
from studies import bed_check, bed_sharing, reproduction
from tests.analysis.test_splash import make_run

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
from splice_block import splice  # noqa: E402


def test_guide_definitions_block_is_the_generated_one():
    """`make docs` splices it into docs/guide/splash_definitions.md; an observable added without running it
    fails here."""
    guide = (ROOT / "docs" / "guide" / "splash_definitions.md").read_text()
    assert splice(guide, "splash_definitions", splash.definitions_markdown()) == guide


def test_splash_docstring_carries_every_family_and_column():
    for family in FAMILIES:
        assert f"**{family.title}**" in splash.__doc__
    for name in REGISTRY:
        assert f"`{name}`" in splash.__doc__


def test_every_number_of_a_run_is_declared_and_every_declared_one_computed(tmp_path):
    out = splash.analyse_impact(make_run(tmp_path))
    scalars = {k for k, v in out.items() if not isinstance(v, (list, dict))} - {"analysis_code", "geometry"}
    assert scalars == set(REGISTRY)


def test_a_family_that_computes_an_undeclared_number_is_refused():
    class Sloppy(Family):
        observables = (observable("a_s", "s", "a", "declared"),)

        def compute(self, ctx):
            return {"a_s": 1.0, "b_m": 2.0}

    with pytest.raises(KeyError, match="b_m"):
        Sloppy().values(None)


def test_places_are_checked():
    with pytest.raises(ValueError, match="unknown places"):
        Observable("x", "1", "x", "d", frozenset({"everywhere"}))
    with pytest.raises(ValueError, match="needs a Plot"):
        Observable("x", "1", "x", "d", frozenset({"figures"}))
    with pytest.raises(ValueError, match="unknown places"):
        names("nowhere")


def test_the_lists_are_the_registry():
    assert tables.OBSERVABLES == ["e_r", "n_ej", "v_ej", "energy_ratio"]
    assert set(names("summary")) - set(tables.OBSERVABLES) <= set(tables.MORE_OBSERVABLES)
    assert {"ke_end_incident_j", "ke_end_airborne_j", "ke_end_bed_j"} <= set(tables.MORE_OBSERVABLES)
    assert convergence.CONVERGENCE_OBSERVABLES == names("convergence")
    assert list(convergence_summary.HEADLINE_OBSERVABLES) == names("headline")
    assert [o for o, _ in report._OBS_COLUMNS] == names("report")
    assert figure_summary._OBS == {n: get(n).plot for n in names("figures")}
    studies = [*reproduction.RESULT_OBSERVABLES, *reproduction.DIFF_OBSERVABLES, *bed_sharing.OBSERVABLES,
               *bed_check.SPLASH]
    assert set(studies) <= set(REGISTRY)


def test_headers_keep_the_words_the_docs_are_parsed_by():
    """docs/reproduction.md's table is read back by studies/campaign_shift.py by these headers."""
    assert list(reproduction.RESULT_OBSERVABLES.values()) == ["e_r (–)", "N_ej (grains)", "V_ej launch (m/s)", "P (–)"]
    assert get("energy_ratio").header(long=True) == "P = E_in / E_end (–)"
    assert convergence_summary.HEADLINE_OBSERVABLES["ke_end_j"] == ("E_end", "J")


def test_every_summarised_observable_gets_its_statistics():
    rng = np.random.default_rng(1)
    runs = pd.DataFrame({name: rng.random(6) for name in REGISTRY})
    runs["incident_velocity"], runs["moisture"] = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0], 0.0
    out = tables.summary_table(runs)
    for name in names("paper", "summary"):
        assert f"{name}_mean" in out and f"{name}_ci95_high" in out
    assert "ke_in_j_mean" not in out  # not shown in "summary"


def test_units_are_si_and_definitions_given():
    allowed = {"1", "s", "m", "m2", "m/s", "deg", "J", "N"}
    for o in REGISTRY.values():
        assert o.unit in allowed, o.name
        assert o.definition and o.label, o.name
        assert datadict.unit_of_name(o.name) in ("", o.unit) or o.name.endswith("_n"), o.name


def test_describe_reads_the_registry_the_definitions_and_the_names():
    assert datadict.describe("e_r") == ("1", get("e_r").definition)
    unit, text = datadict.describe("v_ej_launch_ci95_low")
    assert unit == "m/s" and text.startswith("95% interval's lower end") and get("v_ej_launch").definition in text
    assert datadict.describe("n_ej_count")[0] == "1"
    assert datadict.describe("analysis.lift_height_diameters")[0] == "<d>"
    assert "pulled back" in datadict.describe("analysis.lift_height_diameters")[1]
    assert datadict.describe("impact.incident_velocity_m_s")[0] == "m/s"
    assert datadict.describe("material.youngs_modulus_pa")[0] == "Pa"
    assert datadict.describe("derived.timestep_s") == ("s", datadict.PREFIXES["derived."])
    assert datadict.describe("pulled_back")[0] == "1"


def test_write_tables_writes_the_dictionary_of_what_it_wrote(tmp_path):
    written = tables.write_tables([], tmp_path)
    frame = pd.read_csv(tmp_path / "columns.csv", keep_default_na=False)
    assert list(frame.columns) == datadict.COLUMNS
    for name, table in written.items():
        assert frame[frame.table == name].column.tolist() == [str(c) for c in table.columns]
    assert frame.set_index("column").loc["n_ej", "unit"] == "1"


def test_markdown_escapes_pipes_and_keeps_every_row():
    frame = pd.DataFrame({"column": ["energy_ratio", "x"], "unit": ["1", ""],
                          "definition": [get("energy_ratio").definition, "d"], "table": ["runs", "beds"]})
    text = datadict.markdown(frame)
    assert "## runs" in text and "## beds" in text and "\\|v_i\\|" in text
    assert text.count("| `") == 2


def test_measure_is_the_families_in_order(tmp_path):
    from analysis.observables import ImpactContext

    ctx = ImpactContext(make_run(tmp_path))
    out = measure(ctx)
    declared = [o.name for f in FAMILIES for o in f.observables]
    assert list(out) == [n for n in declared if n in out]
    assert ctx.memo("ejecta", lambda: None) is not None  # made once, by the ejecta family
    assert math.isfinite(out["ke_end_j"])


def test_plot_spec_is_the_figures_one():
    assert isinstance(get("energy_ratio").plot, Plot) and get("energy_ratio").plot.reference[0] == 1.0


def _ejecta_of(ctx, returned, pulled_back):
    from analysis.observables.ejecta import EJECTA_COLUMNS

    n = len(returned)
    table = pd.DataFrame({c: np.full(n, 0.1) for c in EJECTA_COLUMNS})
    table["ejected"], table["returned"], table["pulled_back"] = True, returned, pulled_back
    ctx.memo("ejecta", lambda: table)


def test_returned_fraction_is_returned_over_left(tmp_path):
    """Two of four came back, one of them pulled back: 1/2, neither 1/4 nor 1/1."""
    from analysis.observables import ImpactContext
    from analysis.observables.ejecta import Ejecta

    ctx = ImpactContext(make_run(tmp_path))
    _ejecta_of(ctx, [True, True, False, False], [True, False, False, False])
    out = Ejecta().values(ctx)
    assert (out["n_left"], out["n_returned"], out["n_pulled_back"]) == (4, 2, 1)
    assert out["returned_fraction"] == 0.5
    assert "returned_fraction" in tables.MORE_OBSERVABLES and get("returned_fraction").unit == "1"


def test_returned_fraction_is_nan_when_none_left(tmp_path):
    from analysis.observables import ImpactContext
    from analysis.observables.ejecta import Ejecta

    ctx = ImpactContext(make_run(tmp_path))
    _ejecta_of(ctx, [], [])
    out = Ejecta().values(ctx)
    assert out["n_left"] == 0 and math.isnan(out["returned_fraction"])
    assert splash.analyse_impact(ctx.run_dir)["returned_fraction"] == 0.0  # the scene: 1 left, none back
