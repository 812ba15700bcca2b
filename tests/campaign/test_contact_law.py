"""numerics.contact_law: the paper's linear law on disks through hooke/stiffness, beside LIGGGHTS' hooke."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from campaign import contact_law, physics
from campaign.derive import derive_numerics, numerics_problems
from campaign.plan import make_plan
from campaign.render import bed_context, impact_context, render
from campaign.spec import parse_sweep

RHO_KG_M3 = 2650.0
MEAN_PAIR = physics.Pair(1.25e-4, 1.25e-4, RHO_KG_M3, "disks")


def linear_disks(sweep_dict: dict, youngs_pa: float | None = 7.0e6, policy: str = "reduced") -> dict:
    data = copy.deepcopy(sweep_dict)
    data["shortcuts"] = {"geometry": "disks"}
    data["numerics"] = {"contact_law": "linear_paper", "stiffness_policy": policy}
    if youngs_pa is not None:
        data["numerics"]["reduced_youngs_modulus_pa"] = youngs_pa
    return data


def test_the_paper_spring_is_e_min_over_sum_per_metre():
    # the figure: 3.5e10 N/m for the mean pair at 70 GPa; a 0.15/0.35 mm pair has 0.3 E
    assert contact_law.paper_pair_kn_n_m(1.25e-4, 1.25e-4, 7.0e10) == pytest.approx(3.5e10)
    assert contact_law.paper_pair_kn_n_m(0.75e-4, 1.75e-4, 7.0e10) == pytest.approx(0.3 * 7.0e10)
    assert physics.normal_stiffness_n_m(MEAN_PAIR, 7.0e10, 0.3, 7.0, "linear_paper") == pytest.approx(3.5e10)
    # hooke on the same disks: the mass-derived spring the issue found (2.0e6 N/m)
    assert physics.normal_stiffness_n_m(MEAN_PAIR, 7.0e10, 0.3, 7.0) == pytest.approx(2.0e6, rel=0.05)
    with pytest.raises(ValueError, match="numerics.contact_law"):
        physics.normal_stiffness_n_m(MEAN_PAIR, 7.0e10, 0.3, 7.0, "hertz")


def test_the_damping_gives_the_mean_pair_the_set_restitution_and_other_pairs_their_own():
    spring = contact_law.linear_spring(7.0e6, MEAN_PAIR, 0.9)
    assert spring.kt_n_m == spring.kn_n_m and spring.gammat_per_s == spring.gamman_per_s
    assert contact_law.pair_restitution(MEAN_PAIR, spring) == pytest.approx(0.9, rel=1e-12)
    small = physics.Pair(0.75e-4, 0.75e-4, RHO_KG_M3, "disks")
    large = physics.Pair(1.75e-4, 1.75e-4, RHO_KG_M3, "disks")
    # damping per unit mass: a lighter pair is less damped (zeta ~ sqrt(meff)), a heavier one more
    assert contact_law.pair_restitution(small, spring) > 0.9 > contact_law.pair_restitution(large, spring)


def test_one_spring_costs_nothing_on_equal_grains_and_is_measured_on_a_spread():
    equal = contact_law.pair_error(np.full(5, 2.5e-4), RHO_KG_M3, 7.0e6, 0.9, 2.5e-4)
    assert equal.kn_rel_error_max == pytest.approx(0.0, abs=1e-12)
    assert equal.restitution_pair_min == pytest.approx(0.9) and equal.restitution_pair_max == pytest.approx(0.9)
    sizes = contact_law.size_quantiles_m(2.5e-4, 5.0e-5, 2.0)
    assert sizes.min() > 1.5e-4 and sizes.max() < 3.5e-4 and np.median(sizes) == pytest.approx(2.5e-4)
    spread = contact_law.pair_error(sizes, RHO_KG_M3, 7.0e6, 0.9, 2.5e-4)
    # the extreme pair's own spring is 0.3 E against 0.5 E used: at most 0.5/0.3 - 1 = 2/3 off
    assert 0.05 < spread.kn_rel_error_mean < spread.kn_rel_error_max < 2 / 3
    assert spread.kn_pair_mean_n_m < spread.kn_used_n_m  # unequal pairs are softer than equal ones
    assert spread.restitution_pair_min < 0.9 < spread.restitution_pair_max


def test_the_stiffness_policy_picks_the_linear_spring_by_its_overlap(sweep_dict):
    data = linear_disks(sweep_dict, youngs_pa=None, policy="max_overlap")
    data["numerics"]["max_overlap_fraction"] = 0.1
    point = make_plan(parse_sweep(data)).impacts[0].point
    num = derive_numerics(point)
    assert num.max_overlap_fraction == pytest.approx(0.1, rel=1e-9)
    vc = num.characteristic_velocity_m_s
    kn = MEAN_PAIR.meff_kg * vc**2 / (0.1 * 2.5e-4) ** 2
    assert num.kn_mean_pair_n_m == pytest.approx(kn, rel=1e-9)
    assert num.paper_kn_fraction == pytest.approx(num.youngs_modulus_pa / point["material"]["youngs_modulus_pa"])
    assert num.spring["kn_n_m"] == pytest.approx(kn) and num.pair_error["kn_rel_error_mean"] > 0
    hooke = derive_numerics({**point, "numerics": {**point["numerics"], "contact_law": "hooke"}})
    assert hooke.spring is None and hooke.pair_error is None and hooke.kn_mean_pair_n_m != pytest.approx(kn)


def test_a_reduced_linear_spring_is_that_fraction_of_the_paper_one(sweep_dict):
    point = make_plan(parse_sweep(linear_disks(sweep_dict, 7.0e7))).impacts[0].point
    num = derive_numerics(point)
    assert num.paper_kn_fraction == pytest.approx(7.0e7 / point["material"]["youngs_modulus_pa"])
    assert num.kn_mean_pair_n_m == pytest.approx(3.5e7)
    dmin = 2.5e-4 - 2.0 * 2.5e-5  # smoke's grains: the smallest pair sets the time step
    small = physics.Pair(dmin / 2, dmin / 2, RHO_KG_M3, "disks")
    t_c = math.sqrt(small.meff_kg / 3.5e7) * physics.damping_ratio_factor(0.9)
    assert num.contact_time_min_s == pytest.approx(t_c, rel=1e-9)


def test_the_linear_law_is_refused_on_spheres_and_taken_on_disks(sweep_dict):
    disks = make_plan(parse_sweep(linear_disks(sweep_dict))).impacts[0].point
    assert numerics_problems(disks) == []
    spheres = {**disks, "shortcuts": {**disks["shortcuts"], "geometry": "monolayer"}}
    problems = numerics_problems(spheres)
    assert any(p.startswith("numerics.contact_law: linear_paper") and "disks" in p for p in problems)


def test_decks_of_the_linear_law_give_hooke_stiffness_its_springs(sweep_dict):
    data = linear_disks(sweep_dict, 7.0e7)
    data["bed"]["settle_youngs_modulus_pa"] = 7.0e5 * 10  # relaxed from a base bed 10x softer
    plan = make_plan(parse_sweep(data))
    num = derive_numerics(plan.impacts[0].point)
    deck = render("impact.in.j2", impact_context(**plan.impacts[0].deck_inputs()))
    assert "pair_style gran model hooke/stiffness tangential history" in deck
    assert "wall/gran model hooke/stiffness" in deck and "youngsModulus" not in deck
    assert f"kn peratomtypepair 1 {num.spring['kn_n_m']:.10g}" in deck
    assert f"gamman peratomtypepair 1 {num.spring['gamman_per_s']:.10g}" in deck
    beds = [render("bed.in.j2", bed_context(**b.deck_inputs())) for b in plan.beds]
    assert all("youngsModulus" not in b and "model hooke/stiffness" in b for b in beds)
    assert any("kn peratomtypepair 1 3500000\n" in b for b in beds)  # the soft base bed
    hooke = render("impact.in.j2", impact_context(**make_plan(parse_sweep(sweep_dict)).impacts[0].deck_inputs()))
    assert "pair_style gran model hooke tangential history" in hooke and "kn peratomtypepair" not in hooke


COLLISION_2D = """{% include "partials/header.j2" %}
region box block 0.0 {{ length_m | num }} 0.0 {{ height_m | num }} -0.5 0.5 units box
create_box 1 box
{% include "partials/contact.j2" %}
create_atoms 1 single {{ xa_m | num }} {{ y_m | num }} 0.0 units box
create_atoms 1 single {{ xb_m | num }} {{ y_m | num }} 0.0 units box
set atom 1 diameter {{ da_m | num }} density {{ density_kg_m3 | num }} vx {{ speed_m_s | num }}
set atom 2 diameter {{ db_m | num }} density {{ density_kg_m3 | num }} vx {{ -speed_m_s }}
unfix gravi
fix integr all nve/sphere
variable va equal vx[1]
variable vb equal vx[2]
run {{ steps }}
print "RESULT ${va} ${vb}"
"""
"""Two disks head-on on the linear law's deck: the same header and contact partials as every bed and
impact deck, so the hooke/stiffness block under test is the one the campaign renders."""


def collide_disks(workdir, point: dict, d_a_m: float, d_b_m: float, speed_m_s: float = 0.5) -> float:
    """The restitution LIGGGHTS gives two disks of these diameters meeting head-on."""
    from campaign.render import base_context

    num = derive_numerics(point)
    contact_m, length_m = (d_a_m + d_b_m) / 2, 20 * d_b_m
    gap_m = 0.2 * contact_m
    ctx = base_context(point, num, "linear-collision")
    ctx["capillary"] = None
    ctx.update(length_m=length_m, height_m=10 * d_b_m, y_m=5 * d_b_m, xa_m=length_m / 2 - contact_m / 2 - gap_m / 2,
               xb_m=length_m / 2 + contact_m / 2 + gap_m / 2, da_m=d_a_m, db_m=d_b_m, speed_m_s=speed_m_s,
               density_kg_m3=point["grains"]["density_kg_m3"],
               steps=int((gap_m / (2 * speed_m_s) + 5 * num.contact_time_min_s * 3) / num.timestep_s))
    va, vb = run_two_disks(workdir, COLLISION_2D, ctx)
    return (vb - va) / (2 * speed_m_s)  # they met at -2 speed_m_s


def run_two_disks(workdir, template: str, ctx: dict) -> tuple[float, float]:
    """Render a two-disk deck, run it, and read the two numbers its RESULT line prints."""
    from campaign.process import run_liggghts
    from campaign.render import environment

    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.collision").write_text(environment().from_string(template).render(**ctx))
    result = run_liggghts(workdir, "in.collision")
    assert result.error is None, result.error
    line = next(x for x in (workdir / "log.liggghts").read_text().splitlines() if x.startswith("RESULT"))
    a, b = (float(v) for v in line.split()[1:])
    return a, b


@pytest.mark.liggghts
@pytest.mark.parametrize("pair", ["mean", "extreme"])
def test_liggghts_gives_each_disk_pair_the_restitution_the_one_damping_predicts(pair, sweep_dict, tmp_path):
    # catches a rendered gamman that is not per unit mass (LIGGGHTS multiplies it by meff), a spring that is
    # not the linear one, and a per-pair restitution (contact_law.pair_restitution, the pair error the
    # statepoint states) that is not what the binary does: the extreme pair's differs from the set 0.9
    data = linear_disks(sweep_dict, 7.0e7)
    data["grains"]["diameter_std_m"] = 5.0e-5
    data["numerics"]["timestep_fraction"] = 0.05
    point = make_plan(parse_sweep(data)).impacts[0].point
    d_a, d_b = (2.5e-4, 2.5e-4) if pair == "mean" else (1.5e-4, 3.5e-4)
    e = collide_disks(tmp_path, point, d_a, d_b)
    spring = contact_law.LinearSpring(**derive_numerics(point).spring)
    predicted = contact_law.pair_restitution(physics.Pair(d_a / 2, d_b / 2, RHO_KG_M3, "disks"), spring)
    tol = physics.RESTITUTION_TOLERANCE_AT_TENTH / 2  # dt = t_c/20 (measured: within 1e-4 of the prediction)
    assert e == pytest.approx(predicted, rel=tol)
    if pair == "extreme":
        assert abs(predicted / 0.9 - 1) > 1.5 * tol  # the test tells the pair's own from the set restitution


def test_validate_and_the_dry_run_say_the_spring(tmp_path, capsys):
    from campaign.cli import main

    from ..conftest import SWEEPS

    assert main(["validate", str(SWEEPS / "dun2022_disks.yaml")]) == 0
    said = capsys.readouterr().out
    assert "contact law linear_paper, k_n 3.5e+07 N/m for the mean pair (0.001 of the paper's k_n)" in said
    assert "one k_n for every pair: |k_n/k_pair - 1| mean 0.122" in said
    assert main(["run", str(SWEEPS / "dun2022_disks_hooke.yaml"), "--dry-run", "--workspace", str(tmp_path / "ws")]) == 0
    said = capsys.readouterr().out
    # the first disks regime: the paper's E under hooke, 5.8e-5 of the paper's spring, overlapping 0.158 <d>
    assert "largest overlap 0.158 <d>" in said and "contact law hooke, k_n 2.04e+06 N/m" in said
    assert "(5.83e-05 of the paper's k_n)" in said and "one k_n for every pair" not in said
