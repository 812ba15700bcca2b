"""The screen: its design (Morris steps, a balanced factorial), its plan (paired, beds shared where they
may be), its refusals, and the effects and ranking on constructed results."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from analysis.screen import Quantity, Target, cube, effect_summary, miss, quantity_values, ranking
from campaign.screen import screen_plan
from campaign.screen_design import FACTORIAL, MORRIS, design
from campaign.screen_run import best_sweep
from campaign.spec import SpecError, parse_sweep, read_yaml

from ..conftest import SWEEPS

SCREEN = {
    "trajectories": 3, "levels": 4, "bootstrap": 20,
    "parameters": {
        "material.restitution_coefficient": {"range": [0.5, 0.9], "source": "test"},
        "numerics.timestep_fraction": {"range": [0.05, 0.2], "source": "test"},
        "liquid.model": {"levels": ["easo", "washino"], "source": "test"},
        "liquid.bridge_volume": {"levels": ["paper", "moisture"], "source": "test"},
        "liquid.transfer": {"levels": ["frozen", "free"], "source": "test"},
    },
    "targets": [{"name": "dry_e_r", "observable": "e_r", "low": 0.5, "high": 0.6, "precision": 0.05}],
}


def _sweep(screen=None, **changes):
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["screen"] = copy.deepcopy(SCREEN if screen is None else screen)
    for key, value in changes.items():
        section, _, field = key.partition(".")
        data[section][field] = value
    return parse_sweep(data)


def test_morris_rows_differ_in_one_parameter_at_a_time():
    rows = [r for r in design(_sweep()) if r.part == MORRIS]
    assert len(rows) == 3 * (2 + 1)
    for t in range(3):
        traj = [r for r in rows if r.group == t]
        for a, b in zip(traj[:-1], traj[1:]):
            changed = [k for k in a.settings if a.settings[k] != b.settings[k]]
            assert len(changed) == 1 and abs(abs(a.unit[changed[0]] - b.unit[changed[0]]) - 2 / 3) < 1e-12
        moved = {k for a, b in zip(traj[:-1], traj[1:]) for k in a.settings if a.settings[k] != b.settings[k]}
        assert moved == {"material.restitution_coefficient", "numerics.timestep_fraction"}  # each once


def test_fractional_factorial_is_balanced_and_its_columns_orthogonal():
    rows = [r for r in design(_sweep()) if r.part == FACTORIAL]
    unit = np.array([[r.unit[k] for k in ("liquid.model", "liquid.bridge_volume", "liquid.transfer")] for r in rows])
    assert len(rows) >= 4 and (unit.sum(axis=0) == len(rows) / 2).all()  # each level in half the rows
    signed = 2 * unit - 1
    assert (signed.T @ signed == len(rows) * np.eye(3)).all()  # main effects not aliased with each other
    assert {r.settings["liquid.model"] for r in rows} == {"easo", "washino"}


def test_design_is_fixed_by_the_seed():
    assert [r.settings for r in design(_sweep())] == [r.settings for r in design(_sweep())]


def test_rows_share_impact_points_and_only_bed_neutral_rows_share_beds():
    sp = screen_plan(_sweep())
    by_row = sp.membership.merge(pd.DataFrame([{"run_id": i.id, "seed": i.seed, "bed": i.bed.id}
                                               for i in sp.plan.impacts]), on="run_id")
    assert by_row.groupby("repeat").seed.nunique().eq(1).all()  # every row: the same impact points
    rows = {r.index: r for r in sp.rows if r.part == MORRIS}
    dry = by_row[(by_row.moisture == 0) & by_row.row.isin(rows)]
    beds = dry.groupby("row").bed.first()
    for a, b in zip(beds.index[:-1], beds.index[1:]):
        changed = {k for k in rows[a].settings if rows[a].settings[k] != rows[b].settings[k]}
        if changed == {"numerics.timestep_fraction"}:  # NOT_BED: the same bed
            assert beds[a] == beds[b]
        if "material.restitution_coefficient" in changed:
            assert beds[a] != beds[b]
    assert len(sp.plan.impacts) == len({i.id for i in sp.plan.impacts})


@pytest.mark.parametrize(("change", "message"), [
    ({"grains.colour": {"range": [0, 1], "source": "x"}}, "screen.parameters.grains.colour: unknown setting"),
    ({"material.restitution_coefficient": {"range": [0.5, 1.5], "source": "x"}},
     "screen.parameters.material.restitution_coefficient: 1.5 is not allowed"),
    ({"liquid.model": {"levels": ["easo", "rabinovich"], "source": "x"}},
     "screen.parameters.liquid.model: 'rabinovich' is not allowed"),
    ({"analysis.ejection_height_diameters": {"range": [1, 2], "source": "x"}}, "changes no impact's simulation"),
    ({"impact.incident_velocity_m_s": {"range": [1, 2], "source": "x"}}, "is an axis of the sweep"),
    ({"grains.count": {"range": [100, 200], "source": "x"}},  # p = 4: 133.33 grains
     "screen.parameters.grains.count: 133.33"),
    ({"material.friction_coefficient": {"range": [0.1, 0.5], "levels": [0.1, 0.5], "source": "x"}},
     "give either range"),
])
def test_bad_parameters_are_refused_naming_the_field(change, message):
    screen = {**SCREEN, "parameters": change}
    with pytest.raises(SpecError) as err:
        _sweep(screen)
    assert any(message in m for m in err.value.messages), err.value.messages


def test_a_good_parameter_is_accepted_and_a_target_off_the_sweep_refused():
    assert _sweep().screen.parameters["liquid.model"].levels == ["easo", "washino"]
    whole = _sweep({**SCREEN, "parameters": {"grains.count": {"range": [100, 400], "source": "x"}}})
    assert {r.settings["grains.count"] for r in design(whole)} <= {100, 200, 300, 400}
    bad = {**SCREEN, "targets": [{**SCREEN["targets"][0], "moisture": 0.02}]}
    with pytest.raises(SpecError, match=r"screen\.targets\.0\.moisture"):
        _sweep(bad)


def _constructed(effects):
    """A design and one impact per (row, repeat) whose e_r is `effects(unit)` plus noise on the repeat."""
    sweep = _sweep({**SCREEN, "trajectories": 10, "parameters": {
        f"material.{k}": {"range": [0.1, 0.4], "source": "x"}
        for k in ("friction_coefficient", "restitution_coefficient", "poissons_ratio")}})
    rows = design(sweep)
    frame = pd.DataFrame([{"row": r.index, "repeat": k, "incident_velocity_m_s": 1.0, "moisture": 0.0,
                           "e_r": effects(r.unit) + 0.01 * k} for r in rows for k in range(3)])
    d = pd.DataFrame([{"row": r.index, "part": r.part, "trajectory": r.group,
                       **{f"u.{k}": v for k, v in r.unit.items()}} for r in rows])
    return cube(frame, ["e_r"], len(rows)), d


def test_mu_star_and_sigma_order_a_linear_an_inert_and_an_interacting_parameter():
    lin, inert, inter = (f"material.{k}" for k in ("friction_coefficient", "poissons_ratio", "restitution_coefficient"))
    c, d = _constructed(lambda u: 2.0 * u[lin] + 3.0 * (u[inter] - 0.5) * (u[lin] - 0.5))
    y = np.nanmean(c.values["e_r"][:, :, 0, 0], axis=1)
    s_lin, s_inert, s_inter = (effect_summary(d, y, p, MORRIS) for p in (lin, inert, inter))
    assert s_inert[0] == 0 and s_inert[2] == 0
    assert s_lin[0] > s_inter[0] > 0  # mu*: the linear one matters most
    assert s_inter[2] > s_lin[2] > 0  # sigma: the interacting one's effect depends most on the others
    assert s_inter[2] > 0.5 and s_inter[2] > 3 * abs(s_inter[1])  # interacting: sigma large, mu near 0
    assert abs(s_lin[1] - 2.0) < 1.0  # its slope, give or take the interaction sampled on its steps


def test_ranking_puts_the_set_inside_the_targets_first():
    design_ = pd.DataFrame({"row": [0, 1, 2], "part": "morris", "trajectory": 0, "u.x": [0, 1, 0]})
    frame = pd.DataFrame([{"row": r, "repeat": 0, "incident_velocity_m_s": v, "moisture": 0.0,
                           "e_r": er, "v_ej": vej}
                          for r, er, vej in [(0, 0.9, 0.3), (1, 0.55, 0.31), (2, 0.45, 0.5)] for v in (1.0, 2.0)])
    c = cube(frame, ["e_r", "v_ej"], 3)
    targets = [Target(Quantity("dry_e_r", "e_r", "mean", 0.0), 0.5, 0.6, 0.05),
               Target(Quantity("dry_v_ej", "v_ej", "mean", 0.0), 0.3, 0.3, 0.05)]
    ranked = ranking(c, design_, targets)
    assert list(ranked.row) == [1, 2, 0]
    assert ranked.distance.iloc[0] == pytest.approx(0.2)  # v_ej 0.31 misses 0.3 by 0.2 precisions
    assert miss(0.55, targets[0]) == 0 and miss(0.7, targets[0]) == pytest.approx(2.0)


def test_best_set_is_a_sweep_file_plan_accepts(tmp_path):
    path = tmp_path / "s.yaml"
    data = read_yaml((SWEEPS / "smoke.yaml").read_text())
    data["screen"] = SCREEN
    import yaml

    path.write_text(yaml.safe_dump(data))
    sweep = parse_sweep(data)
    best = best_sweep(path, sweep, {"liquid.model": "washino", "material.restitution_coefficient": 0.6})
    again = parse_sweep(best)
    assert again.screen is None and again.liquid.model == "washino"
    assert again.material.restitution_coefficient == [0.6] and again.name == "smoke_best"


def test_slope_and_wet_change_read_what_they_say():
    frame = pd.DataFrame([{"row": 0, "repeat": k, "incident_velocity_m_s": v, "moisture": w,
                           "n_ej": (2.0 * v + 1) * (0.5 if w else 1.0)}
                          for k in range(2) for v in (1.0, 2.0, 4.0) for w in (0.0, 0.03)])
    c = cube(frame, ["n_ej"], 1)
    every = np.arange(2)
    assert quantity_values(c, Quantity("s", "n_ej", "slope", 0.0), every)[0] == pytest.approx(2.0)
    assert quantity_values(c, Quantity("s", "n_ej", "slope", 0.03), every)[0] == pytest.approx(1.0)
    assert quantity_values(c, Quantity("c", "n_ej", "wet_change", 0.03), every)[0] == pytest.approx(-0.5)
    assert np.isnan(quantity_values(c, Quantity("m", "n_ej", "mean", 0.02), every)[0])  # not a moisture run


def test_run_one_finds_every_run_of_the_screen():
    """A scheduler's array task (`campaign run-one`) asks for a screen's runs by id: they must be planned."""
    from campaign.converge import runnable_plan
    from campaign.plan import make_plan

    sweep = _sweep()
    ids = {i.id for i in screen_plan(sweep).plan.impacts}
    assert ids <= {i.id for i in runnable_plan(sweep).impacts}
    assert not ids <= {i.id for i in make_plan(sweep).impacts}  # the sweep's own plan is not the screen's


def test_tables_of_a_design_with_ranges_and_levels_from_constructed_runs():
    """Every set's impacts get an e_r that grows with the restitution and drops with washino: the table
    says so, the factorial's main effect for liquid.model and a Morris mu* for the range."""
    from campaign.screen_run import results

    sp = screen_plan(_sweep())
    runs = sp.plan.impacts
    e = {i.id: i.point["material"]["restitution_coefficient"] - 0.2 * (i.point["liquid"].get("model") == "washino")
         for i in runs}
    frame = pd.DataFrame({"run_id": list(e), "e_r": list(e.values()), "n_ej": 1.0, "v_ej": 0.3})
    out = results(sp, frame)
    table = out["screen"].set_index(["parameter", "quantity"])
    assert table.loc[("material.restitution_coefficient", "e_r_w0.03"), "mu"] == pytest.approx(0.4)
    assert table.loc[("liquid.model", "e_r_w0.03"), "mu"] == pytest.approx(-0.2)
    assert table.loc[("liquid.model", "dry_e_r"), "mu"] == pytest.approx(0.0)  # a dry run has no capillary law
    assert table.loc[("liquid.transfer", "e_r_w0.03"), "mu_star"] == pytest.approx(0.0)
    assert len(out["screen_ranking"]) == len(sp.rows)
