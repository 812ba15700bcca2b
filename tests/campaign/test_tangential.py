"""material.tangential_stiffness and material.tangential_damping: the tangential spring and dashpot the
paper leaves unstated, on LIGGGHTS hooke (its own keywords) and on the linear law (numbers)."""

from __future__ import annotations

import copy

import pytest

from campaign import contact_law, physics
from campaign.derive import derive_numerics, numerics_problems
from campaign.plan import make_plan
from campaign.render import impact_context, render
from campaign.spec import parse_sweep

from .test_contact_law import COLLISION_2D, linear_disks, run_two_disks

OBLIQUE_2D = COLLISION_2D.replace(
    "vx {{ speed_m_s | num }}\n", "vx {{ speed_m_s | num }} vy {{ 0.2 * speed_m_s }}\n").replace(
    "vx {{ -speed_m_s }}\n", "vx {{ -speed_m_s }} vy {{ -0.2 * speed_m_s }}\n").replace(
    "variable va equal vx[1]\nvariable vb equal vx[2]\n", "variable va equal vy[1]\nvariable vb equal omegaz[1]\n")
"""Two disks meeting with a tangential relative speed of 0.4 of the normal one: stuck at mu 0.3 for
most of the contact, so the outgoing tangential speed and spin are the tangential spring's and dashpot's."""


def deck_lines(sweep_dict: dict, law: str, stiffness: str, damping: str) -> list[str]:
    data = linear_disks(sweep_dict, 7.0e7) if law == "linear_paper" else copy.deepcopy(sweep_dict)
    data.setdefault("material", {}).update(tangential_stiffness=stiffness, tangential_damping=damping)
    impact = make_plan(parse_sweep(data)).impacts[0]
    text = render("impact.in.j2", impact_context(impact.point, impact.id, impact.bed.id, impact.seed))
    return [x for x in text.splitlines() if x.startswith(("pair_style gran", "fix floor all wall/gran"))]


def test_hooke_takes_its_own_keywords_last_and_the_linear_law_none(sweep_dict):
    pair, wall = deck_lines(sweep_dict, "hooke", "two_sevenths", "off")
    assert pair.endswith("tangential history ktToKnUser on tangential_damping off")
    assert wall.endswith("plane 0.0 ktToKnUser on tangential_damping off")
    assert all("ktToKnUser" not in x and "tangential_damping" not in x
               for x in deck_lines(sweep_dict, "hooke", "equal", "normal"))
    assert all("ktToKnUser" not in x for x in deck_lines(sweep_dict, "linear_paper", "two_sevenths", "off"))


def test_the_linear_law_s_tangential_numbers():
    pair = physics.Pair(1.25e-4, 1.25e-4, 2650.0, "disks")
    base = contact_law.linear_spring(7e7, pair, 0.9)
    soft = contact_law.linear_spring(7e7, pair, 0.9, "two_sevenths", "critical")
    assert base.kt_n_m == base.kn_n_m and base.gammat_per_s == base.gamman_per_s
    assert soft.kt_n_m == pytest.approx(2 / 7 * base.kn_n_m)
    assert soft.gammat_per_s == pytest.approx(2 * (soft.kt_n_m / pair.meff_kg) ** 0.5)
    assert contact_law.linear_spring(7e7, pair, 0.9, "equal", "off").gammat_per_s == 0.0
    # hooke's own dashpot at e = 0.9 is 0.034 of critical: the paper's is about 30 times it
    assert 25 < contact_law.linear_spring(7e7, pair, 0.9, "equal", "critical").gammat_per_s / base.gammat_per_s < 35


def test_a_critical_tangential_dashpot_on_hooke_is_refused_naming_the_field(sweep_dict):
    data = copy.deepcopy(sweep_dict)
    data.setdefault("material", {})["tangential_damping"] = "critical"
    problems = numerics_problems(make_plan(parse_sweep(data)).impacts[0].point)
    assert any(p.startswith("material.tangential_damping: critical needs numerics.contact_law: linear_paper")
               for p in problems), problems


def oblique(workdir, point: dict) -> tuple[float, float]:
    """(tangential speed, spin) of disk 1 after the oblique collision, on the campaign's contact partial."""
    from campaign.render import base_context

    num = derive_numerics(point)
    d, speed = 2.5e-4, 0.5
    ctx = base_context(point, num, "oblique")
    ctx["capillary"] = None
    ctx.update(length_m=20 * d, height_m=10 * d, y_m=5 * d, xa_m=10 * d - 0.6 * d, xb_m=10 * d + 0.6 * d, da_m=d,
               db_m=d, speed_m_s=speed, density_kg_m3=2650.0,
               steps=int((0.2 * d / (2 * speed) + 15 * num.contact_time_min_s) / num.timestep_s))
    return run_two_disks(workdir, OBLIQUE_2D, ctx)


@pytest.mark.liggghts
@pytest.mark.parametrize("law", ["hooke", "linear_paper"])
def test_each_tangential_setting_changes_what_the_binary_does(law, sweep_dict, tmp_path):
    # catches keywords the binary ignores or refuses where they are written, and numbers not rendered
    data = linear_disks(sweep_dict, 7.0e7)
    data["numerics"]["contact_law"] = law
    data["numerics"]["timestep_fraction"] = 0.05
    settings = [("equal", "normal"), ("two_sevenths", "normal"), ("equal", "off")]
    settings += [("equal", "critical")] if law == "linear_paper" else []
    out = {}
    for stiffness, damping in settings:
        data.setdefault("material", {}).update(tangential_stiffness=stiffness, tangential_damping=damping)
        point = make_plan(parse_sweep(data)).impacts[0].point
        out[stiffness, damping] = oblique(tmp_path / f"{stiffness}-{damping}", point)
    values = list(out.values())
    assert all(abs(a[0] - b[0]) > 1e-4 * 0.1 for i, a in enumerate(values) for b in values[i + 1:]), out
    assert all(abs(v[1]) > 100 for v in values)  # every disk leaves spinning: the tangential force acted
