"""Tests for analysis.capillary: the reference liquid-bridge force laws.

The expected values come from outside the code under test:
* analytic limits (Derjaguin contact force, rupture formula by hand),
* an independent numerical quadrature of the solved meniscus and an
  independent check of the contact-angle geometry,
* numbers measured with the real LIGGGHTS binary and recorded in
  /work/shared/notes/liggghts-3.8.0-facts.md (section 1, 8),
* Willett et al. 2000's published closed-form fit (an independent
  Laplace-Young solution, different from the toroidal approximation).
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest
from scipy.integrate import quad

from analysis import capillary as cap

R = 1e-3  # m
GAMMA = 0.072  # N/m
UNIT = 2 * math.pi * R * GAMMA  # 2 pi R gamma (N), equal spheres


# ---------------------------------------------------------------------------
# simple formulas
# ---------------------------------------------------------------------------


def test_rupture_distance_values():
    # S_c = (1 + alpha/2) V^(1/3), evaluated by hand
    assert cap.rupture_distance_m(1e-9) == pytest.approx(1e-3, rel=1e-12)
    assert cap.rupture_distance_m(8e-9, math.pi / 6) == pytest.approx(2e-3 * (1 + math.pi / 12), rel=1e-12)
    assert cap.rupture_distance_m(0.0) == 0.0
    # paper volume for R1 = R2 = 1 mm: facts file quotes S_c = 0.943 mm
    v = cap.paper_bridge_volume_m3(R, R)
    assert v == pytest.approx(0.8 / 3 * math.pi * 1e-9, rel=1e-12)
    assert cap.rupture_distance_m(v) == pytest.approx(0.943e-3, abs=0.5e-6)
    np.testing.assert_allclose(cap.rupture_distance_m(np.array([1e-9, 8e-9])), [1e-3, 2e-3], rtol=1e-12)


def test_paper_volume_and_radii():
    assert cap.paper_bridge_volume_m3(1e-3, 0.5e-3) == pytest.approx(0.4 / 3 * math.pi * 1.125e-9, rel=1e-12)
    assert cap.derjaguin_radius_m(1e-3, 0.5e-3) == pytest.approx(2 / 3 * 1e-3, rel=1e-12)
    assert cap.liggghts_reduced_radius_m(1e-3, 0.5e-3) == pytest.approx(1 / 3 * 1e-3, rel=1e-12)


def test_contact_force_values():
    assert cap.contact_force_N(R, R, GAMMA) == pytest.approx(4.523893421e-4, rel=1e-9)
    # unequal spheres: R' = 2/3 mm; alpha = 60 deg halves it
    assert cap.contact_force_N(1e-3, 0.5e-3, 1.0, math.pi / 3) == pytest.approx(
        2 * math.pi * (2e-3 / 3) * 0.5, rel=1e-12
    )


def test_bond_number():
    d, rho = 1e-3, 2650.0
    weight = rho * math.pi / 6 * d**3 * 9.81
    assert cap.bond_number(weight, d, rho) == pytest.approx(1.0, rel=1e-12)
    # facts file, section 8: 1.7e-5 N is "about 79 weights of a mean grain"
    # (<d> = 0.25 mm, 2650 kg/m^3)
    assert cap.bond_number(1.7e-5, 0.25e-3, 2650.0) == pytest.approx(79.9, abs=1.0)
    with pytest.raises(ValueError):
        cap.bond_number(1e-5, -1e-3, 2650.0)


# ---------------------------------------------------------------------------
# toroidal (paper) model
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "r1, r2, alpha",
    [(1e-3, 1e-3, 0.0), (1e-3, 0.5e-3, 0.0), (0.3e-3, 1e-3, 0.3)],
)
def test_contact_limit_vanishing_bridge(r1, r2, alpha):
    """V -> 0 at S = 0 gives 2 pi gamma R' cos(alpha), R' = 2 R1 R2/(R1+R2).

    The deviation shrinks like V^(1/4) (like the filling angle); at
    V = 1e-12 R^3 it must be below 1e-3 and decrease with V.
    """
    f0 = 2 * math.pi * GAMMA * (2 * r1 * r2 / (r1 + r2)) * math.cos(alpha)
    rmax = max(r1, r2)
    errs = []
    for vstar in (1e-6, 1e-9, 1e-12):
        f = cap.toroidal_force_N(r1, r2, 0.0, vstar * rmax**3, GAMMA, alpha)
        errs.append(abs(f / f0 - 1))
    assert errs[-1] < 1e-3
    assert errs[0] > errs[1] > errs[2]
    # and the exact V = 0 case returns the limit itself
    assert cap.toroidal_force_N(r1, r2, 0.0, 0.0, GAMMA, alpha) == pytest.approx(f0, rel=1e-12)
    assert cap.toroidal_force_N(r1, r2, 1e-9, 0.0, GAMMA, alpha) == 0.0


def test_facts_table_toroidal_easo_washino():
    """Facts file table: F/(2 pi R gamma), equal spheres, theta = 0, V = 0.838 R^3.

    The table is rounded to two decimals, hence 0.01 absolute.
    """
    v = 0.1 * 4 / 3 * math.pi * (2 * R**3)
    assert v / R**3 == pytest.approx(0.838, abs=1e-3)
    sc = cap.rupture_distance_m(v)
    table = {  # S/S_c: (toroidal, easo, washino as coded)
        0.0: (0.60, 0.85, 0.50),
        0.2: (0.56, 0.68, 0.88),
        0.6: (0.42, 0.45, 0.66),
        0.95: (0.31, 0.31, 0.51),
    }
    for x, (tor, eas, was) in table.items():
        s = x * sc
        assert cap.toroidal_force_N(R, R, s, v, GAMMA) / UNIT == pytest.approx(tor, abs=0.01)
        assert cap.easo_force_N(R, R, s, v, GAMMA) / UNIT == pytest.approx(eas, abs=0.01)
        assert cap.washino_force_N(R, R, s, v, GAMMA) / UNIT == pytest.approx(was, abs=0.01)


def test_swap_symmetry():
    v = 0.4e-9
    for s in (0.0, 1e-4, 5e-4):
        a = cap.solve_toroidal_bridge(1e-3, 0.7e-3, s, v, GAMMA, 0.2)
        b = cap.solve_toroidal_bridge(0.7e-3, 1e-3, s, v, GAMMA, 0.2)
        assert a.force_N == pytest.approx(b.force_N, rel=1e-10)
        assert a.phi1 == pytest.approx(b.phi2, rel=1e-9)
        assert a.phi2 == pytest.approx(b.phi1, rel=1e-9)
        assert a.s1 == pytest.approx(b.s2, rel=1e-8, abs=1e-15)
        assert a.rho1 == pytest.approx(b.rho1, rel=1e-9)
        assert a.rho2 == pytest.approx(b.rho2, rel=1e-9)
        assert a.s1 + a.s2 == pytest.approx(s, abs=1e-15)


def test_zero_past_rupture_distance():
    v = cap.paper_bridge_volume_m3(R, 0.8 * R)
    sc = cap.rupture_distance_m(v, 0.1)
    assert cap.toroidal_force_N(R, 0.8 * R, sc * (1 + 1e-9), v, GAMMA, 0.1) == 0.0
    assert cap.toroidal_force_N(R, 0.8 * R, 3 * sc, v, GAMMA, 0.1) == 0.0
    assert cap.toroidal_force_N(R, 0.8 * R, sc, v, GAMMA, 0.1) > 0.0
    # the geometric solution itself still exists just beyond S_c
    assert cap.solve_toroidal_bridge(R, 0.8 * R, 1.1 * sc, v, GAMMA, 0.1).force_N > 0.0


@pytest.mark.parametrize("ratio, vstar", [(1.0, 0.838), (1.0, 1e-3), (0.8, 0.5), (0.7, 0.01)])
def test_force_decreases_with_separation(ratio, vstar):
    v = vstar * R**3
    sc = cap.rupture_distance_m(v)
    f = cap.toroidal_force_curve_N(R, ratio * R, np.linspace(0, sc, 40), v, GAMMA)
    assert np.all(f > 0)
    assert np.all(np.diff(f) < 0)


def _independent_volume_and_checks(b: cap.ToroidalBridge):
    """Rebuild the bridge from its solved parameters only and check it.

    Returns the liquid volume by numerical quadrature of
    pi (r_meniscus(z)^2 - r_sphere(z)^2) between the two contact planes,
    with the meniscus built directly as a circle of radius rho1 centred at
    (rho1 + rho2, 0) and the spheres placed at -(s1 + R1) and +(s2 + R2).
    Also asserts that each contact point lies on its sphere and on the arc,
    and that the angle between the two surface normals there is alpha.
    """
    c1 = -(b.s1 + b.r1)
    c2 = b.s2 + b.r2
    arc_c = np.array([b.rho1 + b.rho2, 0.0])
    # contact points from the filling angles (polar angle from the inner apex)
    p1 = np.array([b.r1 * math.sin(b.phi1), c1 + b.r1 * math.cos(b.phi1)])
    p2 = np.array([b.r2 * math.sin(b.phi2), c2 - b.r2 * math.cos(b.phi2)])
    for p, c, rad in ((p1, c1, b.r1), (p2, c2, b.r2)):
        assert np.linalg.norm(p - arc_c) == pytest.approx(b.rho1, rel=1e-9)
        n_solid = (p - np.array([0.0, c])) / rad  # out of the sphere, into the liquid
        n_liquid = (arc_c - p) / b.rho1  # out of the liquid through the meniscus
        ang = math.acos(max(-1.0, min(1.0, float(n_solid @ n_liquid))))
        assert ang == pytest.approx(b.alpha, abs=1e-7)

    def r_men(z):
        return arc_c[0] - math.sqrt(b.rho1**2 - z**2)

    def r_sph_sq(z):
        return max(b.r1**2 - (z - c1) ** 2, 0.0) * (z <= -b.s1) + max(b.r2**2 - (z - c2) ** 2, 0.0) * (z >= b.s2)

    z_lo, z_hi = p1[1], p2[1]
    pts = [x for x in (-b.s1, b.s2) if z_lo < x < z_hi]
    val, _ = quad(lambda z: math.pi * (r_men(z) ** 2 - r_sph_sq(z)), z_lo, z_hi, points=pts or None,
                  epsabs=0, epsrel=1e-11, limit=200)
    return val


@pytest.mark.parametrize(
    "r2, s_frac, vstar, alpha",
    [(1e-3, 0.0, 0.838, 0.0), (1e-3, 0.5, 0.838, 0.0), (0.6e-3, 0.3, 0.2, 0.4),
     (0.3e-3, 0.0, 1e-3, 0.0), (1e-3, 0.9, 1e-4, 0.7)],
)
def test_volume_constraint_by_quadrature(r2, s_frac, vstar, alpha):
    v = vstar * R**3
    s = s_frac * cap.rupture_distance_m(v, alpha)
    b = cap.solve_toroidal_bridge(R, r2, s, v, GAMMA, alpha)
    assert _independent_volume_and_checks(b) == pytest.approx(v, rel=1e-7)
    # the gorge force is eq (5) with eq (4)'s H
    h = (b.rho2 - b.rho1) / (2 * b.rho1 * b.rho2)
    assert b.H == pytest.approx(h, rel=1e-12)
    assert b.force_N == pytest.approx(math.pi * GAMMA * b.rho2 * (1 + b.rho2 / b.rho1), rel=1e-12)
    assert b.pressure_deficit_Pa == pytest.approx(GAMMA * (1 / b.rho1 - 1 / b.rho2), rel=1e-10)


def test_toroidal_against_willett_fit():
    """Toroidal vs Willett 2000's Laplace-Young fit, equal spheres, theta = 0.

    The toroidal approximation is known to be within ~10 % of Laplace-Young;
    here it stays within 8 % (measured: <= 6.7 %) for V* = 1e-4..0.1 and
    S <= 0.6 S_c.
    """
    for vstar in (1e-4, 1e-3, 1e-2, 0.1):
        v = vstar * R**3
        sc = cap.rupture_distance_m(v)
        for x in (0.0, 0.1, 0.3, 0.6):
            tor = cap.toroidal_force_N(R, R, x * sc, v, GAMMA)
            wil = cap.willett_closed_form_force_N(R, R, x * sc, v, GAMMA)
            assert tor == pytest.approx(wil, rel=0.08), (vstar, x)


def test_toroidal_invalid_input():
    with pytest.raises(ValueError, match="volume"):
        cap.toroidal_force_N(R, R, 0.0, -1e-12, GAMMA)
    with pytest.raises(ValueError, match="radii"):
        cap.toroidal_force_N(-R, R, 0.0, 1e-12, GAMMA)
    with pytest.raises(ValueError, match="separation"):
        cap.toroidal_force_N(R, R, -1e-6, 1e-12, GAMMA)
    with pytest.raises(ValueError, match="contact angle"):
        cap.toroidal_force_N(R, R, 0.0, 1e-12, GAMMA, 30.0)  # degrees by mistake
    with pytest.raises(ValueError, match="surface tension"):
        cap.toroidal_force_N(R, R, 0.0, 1e-12, -GAMMA)
    with pytest.raises(ValueError, match="volume"):
        cap.solve_toroidal_bridge(R, R, 0.0, 0.0, GAMMA)


def test_concave_limit_for_unequal_paper_volume():
    """Paper volume on a small grain next to a big one: no pendular toroid.

    Below a size ratio of ~0.58 at contact the bridge exceeds the concave
    toroidal maximum; the solver must say so rather than return garbage.
    """
    for q, ok in ((0.6, True), (0.5, False)):
        v = cap.paper_bridge_volume_m3(R, q * R)
        assert (v <= cap.toroidal_max_volume_m3(R, q * R, 0.0)) is ok
    with pytest.raises(ValueError, match="concave"):
        cap.toroidal_force_N(R, 0.5 * R, 0.0, cap.paper_bridge_volume_m3(R, 0.5 * R), GAMMA)
    v = cap.paper_bridge_volume_m3(R, 0.5 * R)
    f = cap.toroidal_force_curve_N(R, 0.5 * R, [0.0, 0.5 * cap.rupture_distance_m(v)], v, GAMMA, invalid="nan")
    assert math.isnan(f[0]) and f[1] > 0


# ---------------------------------------------------------------------------
# published closed forms
# ---------------------------------------------------------------------------


def test_willett_simple_form_conventions():
    # MercuryDPM's LiquidBridgeWillet writes the same law with the full gap:
    # F = 2 pi R gamma cos(theta) / (1 + 1.05 s + 2.5 s^2), s = S sqrt(R/V).
    r1, r2, v, th = 1e-3, 0.5e-3, 1e-11, 0.3
    rp = 2 * r1 * r2 / (r1 + r2)
    for s in (0.0, 1e-5, 1e-4):
        ss = s * math.sqrt(rp / v)
        expect = 2 * math.pi * rp * GAMMA * math.cos(th) / (1 + 1.05 * ss + 2.5 * ss**2)
        assert cap.willett_force_N(r1, r2, s, v, GAMMA, th) == pytest.approx(expect, rel=1e-12)
    assert cap.willett_force_N(r1, r2, 1.01 * cap.rupture_distance_m(v, th), v, GAMMA, th) == 0.0


def test_willett_closed_form_contact_limit():
    # at S = 0, F* = exp(f1); for theta = 0, V* = 1e-3 (ln V* = -6.9078):
    # f1 = -0.44507 + 0.772978 - 0.577424 + 0.164809 = -0.084707 (by hand)
    lnv = math.log(1e-3)
    f1 = -0.44507 - 0.1119 * lnv - 0.012101 * lnv**2 - 0.0005 * lnv**3
    assert f1 == pytest.approx(-0.084707, abs=2e-6)
    assert cap.willett_closed_form_force_N(R, R, 0.0, 1e-3 * R**3, GAMMA) / UNIT == pytest.approx(math.exp(f1), rel=1e-12)
    # tends to 1 for small bridges
    assert cap.willett_closed_form_force_N(R, R, 0.0, 1e-5 * R**3, GAMMA) / UNIT == pytest.approx(1.0, abs=0.01)


def test_rabinovich_limits_and_washino_relation():
    v = 1e-10
    # at D = 0: cos(theta) + sin(b) sin(theta + b), b^4 = 2V/(pi R^3)
    th = 0.2
    b0 = (2 * v / (math.pi * R**3)) ** 0.25
    expect = UNIT * (math.cos(th) + math.sin(b0) * math.sin(th + b0))
    assert cap.rabinovich_force_N(R, R, 0.0, v, GAMMA, th) == pytest.approx(expect, rel=1e-12)
    assert cap.rabinovich_force_N(R, R, 1e-12, v, GAMMA, th) == pytest.approx(expect, rel=1e-6)
    # washino as coded = Rabinovich with R replaced by rEff = R1R2/(R1+R2),
    # i.e. Rabinovich evaluated for two spheres of radius rEff
    reff = 1e-3 * 0.4e-3 / 1.4e-3
    for d in (1e-6, 5e-5, 2e-4):
        assert cap.washino_force_N(1e-3, 0.4e-3, d, v, GAMMA, th) == pytest.approx(
            cap.rabinovich_force_N(reff, reff, d, v, GAMMA, th), rel=1e-12
        )


# ---------------------------------------------------------------------------
# LIGGGHTS easo / washino as coded (numbers measured with the binary)
# ---------------------------------------------------------------------------


def test_easo_volume_rule():
    v = cap.easo_bridge_volume_m3(R, R, 0.1, 0.1)
    vl = 0.1 * 4 / 3 * math.pi * R**3
    assert v / vl == pytest.approx(2 * 0.0669873, rel=1e-6)  # each grain gives 0.0669873
    assert cap.rupture_distance_m(v) == pytest.approx(0.383e-3, abs=0.5e-6)  # facts: 0.383 mm
    # slc = 1.4928 reproduces the paper volume for equal spheres, and
    # 0.986, 0.94, 0.86, 0.74 of it for size ratios 0.9 .. 0.6 (facts file)
    for q, frac in ((1.0, 1.0), (0.9, 0.986), (0.8, 0.94), (0.7, 0.86), (0.6, 0.74)):
        ratio = cap.easo_bridge_volume_m3(R, q * R, 1.4928, 1.4928) / cap.paper_bridge_volume_m3(R, q * R)
        assert ratio == pytest.approx(frac, abs=0.005)


def test_easo_force_measured_value():
    # facts: R = 1 mm, gamma = 0.072, slc = 0.1, d = 40 um -> F = 3.221431e-4 N
    v = cap.easo_bridge_volume_m3(R, R, 0.1, 0.1)
    assert cap.easo_force_N(R, R, 40e-6, v, GAMMA) == pytest.approx(3.221431e-4, rel=2e-7)
    # 30 deg input: Debian's buggy effective angle gives 3.19093e-4 N, the
    # intended 0.5 (ti + tj) would give 2.805e-4 N
    a_bug = cap.liggghts_effective_contact_angle_rad(30.0, 30.0)
    a_fix = cap.liggghts_effective_contact_angle_rad(30.0, 30.0, debian_bug=False)
    assert cap.easo_force_N(R, R, 40e-6, v, GAMMA, a_bug) == pytest.approx(3.19093e-4, rel=2e-6)
    assert cap.easo_force_N(R, R, 40e-6, v, GAMMA, a_fix) == pytest.approx(2.805e-4, rel=1e-3)
    # overlap uses d = 0; rupture at S_c
    assert cap.easo_force_N(R, R, -1e-5, v, GAMMA) == cap.easo_force_N(R, R, 0.0, v, GAMMA)
    sc = cap.rupture_distance_m(v)
    assert cap.easo_force_N(R, R, sc, v, GAMMA) == 0.0
    assert cap.easo_force_N(R, R, sc * (1 - 1e-9), v, GAMMA) > 0.0
    # vectorised over separations
    f = cap.easo_force_N(R, R, np.array([-1e-5, 0.0, 1e-4, 1e-3]), v, GAMMA)
    assert f.shape == (4,) and f[0] == f[1] > f[2] > f[3] == 0.0


def test_easo_contact_force_in_prototype():
    # facts section 8: paper volume, gamma = 0.025, mean grain <d> = 0.25 mm:
    # "bridge force at contact 1.7e-5 N"
    r = 0.125e-3
    v = cap.easo_bridge_volume_m3(r, r, 1.4928, 1.4928)
    assert cap.easo_force_N(r, r, 0.0, v, 0.025) == pytest.approx(1.7e-5, rel=0.03)


def test_washino_measured_value():
    # facts: bridge forms on approach; 0.2 mm apart from t = 0 gives 1.2258e-4 N.
    # Inputs reconstructed: R = 1 mm, gamma = 0.072, slc = 0.1, theta = 0,
    # default volume fraction 0.05 (Vb = 0.1 V_grain, S_c = 0.347 mm > 0.2 mm).
    v = cap.washino_bridge_volume_m3(R, R, 0.1, 0.1)
    assert v == pytest.approx(0.05 * 2 * 0.1 * 4 / 3 * math.pi * R**3, rel=1e-9)
    assert cap.washino_force_N(R, R, 0.2e-3, v, GAMMA) == pytest.approx(1.2258e-4, rel=5e-5)
    # lbVolumeFraction 1.0 with slc 0.1 is the paper volume
    assert cap.washino_bridge_volume_m3(R, 0.7 * R, 0.1, 0.1, 1.0) == pytest.approx(
        cap.paper_bridge_volume_m3(R, 0.7 * R), rel=1e-9
    )


def test_washino_branches():
    v = cap.paper_bridge_volume_m3(R, R)
    reff = R / 2
    # at contact: half the Derjaguin force (rEff instead of R)
    assert cap.washino_force_N(R, R, 0.0, v, GAMMA) == pytest.approx(0.5 * UNIT, rel=1e-12)
    d = -2e-6
    expect = 2 * math.pi * reff * GAMMA * (1 - d * math.sqrt(math.pi * reff / (2 * v)))
    assert cap.washino_force_N(R, R, d, v, GAMMA) == pytest.approx(expect, rel=1e-12)
    # the jump just above contact, and zero at S_c
    assert cap.washino_force_N(R, R, 1e-9, v, GAMMA) > 1.9 * cap.washino_force_N(R, R, 0.0, v, GAMMA)
    sc = cap.rupture_distance_m(v)
    assert cap.washino_force_N(R, R, sc, v, GAMMA) == 0.0
    assert cap.washino_force_N(R, R, 0.999 * sc, v, GAMMA) > 0.0
    # LIGGGHTS skips bridges below 1e-17 m^3
    assert cap.washino_force_N(R, R, 0.0, 0.9e-17, GAMMA) == 0.0
    assert cap.easo_force_N(R, R, 0.0, 0.9e-17, GAMMA) == 0.0


def test_liggghts_laws_reject_bad_input():
    with pytest.raises(ValueError):
        cap.easo_force_N(R, R, 0.0, -1e-12, GAMMA)
    with pytest.raises(ValueError):
        cap.washino_force_N(R, 0.0, 0.0, 1e-12, GAMMA)
    with pytest.raises(ValueError):
        cap.easo_bridge_volume_m3(R, R, -0.1, 0.1)
    with pytest.raises(ValueError):
        cap.washino_bridge_volume_m3(R, R, 0.1, 0.1, 1.5)


def test_no_campaign_import():
    import ast
    import pathlib

    tree = ast.parse(pathlib.Path(cap.__file__).read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module.split(".")[0])
    assert names <= {"__future__", "math", "dataclasses", "numpy", "scipy", "constants"}  # analysis.constants: g


# -------------------- folded in from tests/test_mutants_capillary.py (before the tests mirrored the packages)
# analysis.capillary where the mutation run found it unchecked: inputs refused one at a time and at their
# bounds, the toroidal solver's branches, rupture with a contact angle, and the closed forms at theta > 0.


R_SMALL = 1e-4
GAMMA_WATER = 0.072
V = 1e-3 * R_SMALL**3
ALPHA = math.radians(30.0)


def quiet(fn, *args, **kwargs):
    """Call fn with numpy warnings as errors: a 0/0 or log(0) that the code means to avoid shows."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="warn"):
            return fn(*args, **kwargs)


# ------------------------------------------------------------------------------------------ inputs

@pytest.mark.parametrize("call, message", [
    (lambda: cap.derjaguin_radius_m(np.nan, R_SMALL), "radii must be finite (m)"),
    (lambda: cap.derjaguin_radius_m(R_SMALL, np.inf), "radii must be finite (m)"),
    (lambda: cap.derjaguin_radius_m(0.0, R_SMALL), "radii must be > 0 (m)"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, 0.0, np.nan, GAMMA_WATER), "bridge volume must be finite (m^3)"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, 0.0, -V, GAMMA_WATER), "bridge volume must be >= 0 (m^3)"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, 0.0, V, np.nan), "surface tension must be finite (N/m)"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, 0.0, V, -GAMMA_WATER), "surface tension must be >= 0 (N/m)"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, 0.0, V, GAMMA_WATER, np.nan), "contact angle must be finite (rad)"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, 0.0, V, GAMMA_WATER, math.pi / 2), "contact angle must be in [0, pi/2) rad"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, 0.0, V, GAMMA_WATER, 2.0), "contact angle must be in [0, pi/2) rad"),
    (lambda: cap.easo_force_N(R_SMALL, R_SMALL, np.nan, V, GAMMA_WATER), "separation must be finite (m)"),
    (lambda: cap.rupture_distance_m(np.inf), "bridge volume must be finite and >= 0 (m^3)"),
    (lambda: cap.rupture_distance_m(np.nan), "bridge volume must be finite and >= 0 (m^3)"),
    (lambda: cap.rupture_distance_m(V, np.inf), "contact angle must be finite and >= 0 (rad)"),
    (lambda: cap.rupture_distance_m(V, np.nan), "contact angle must be finite and >= 0 (rad)"),
    (lambda: cap.bond_number(np.nan, 2 * R_SMALL, 2650.0), "force must be finite (N)"),
    (lambda: cap.bond_number(1e-6, 0.0, 2650.0), "grain diameter must be > 0 (m)"),
    (lambda: cap.bond_number(1e-6, np.inf, 2650.0), "grain diameter must be > 0 (m)"),
    (lambda: cap.bond_number(1e-6, 2 * R_SMALL, 0.0), "grain density must be > 0 (kg/m^3)"),
    (lambda: cap.bond_number(1e-6, 2 * R_SMALL, np.inf), "grain density must be > 0 (kg/m^3)"),
    (lambda: cap.bond_number(1e-6, 2 * R_SMALL, 2650.0, 0.0), "g must be > 0 (m/s^2)"),
    (lambda: cap.bond_number(1e-6, 2 * R_SMALL, 2650.0, np.inf), "g must be > 0 (m/s^2)"),
    (lambda: cap.liggghts_effective_contact_angle_rad(np.nan, 10.0), "contact angles must be finite (deg)"),
    (lambda: cap.liggghts_effective_contact_angle_rad(10.0, np.inf), "contact angles must be finite (deg)"),
    (lambda: cap.easo_bridge_volume_m3(R_SMALL, R_SMALL, np.nan, 0.1), "liquid fractions (surfaceLiquidContent, volume"),
    (lambda: cap.easo_bridge_volume_m3(R_SMALL, R_SMALL, 0.1, -0.1), "liquid fractions (surfaceLiquidContent, volume"),
    (lambda: cap.washino_bridge_volume_m3(R_SMALL, R_SMALL, 0.1, 0.1, np.nan), "lb_volume_fraction must be in [0, 1]"),
    (lambda: cap.washino_bridge_volume_m3(R_SMALL, R_SMALL, 0.1, 0.1, 1.5), "lb_volume_fraction must be in [0, 1]"),
    (lambda: cap.willett_force_N(R_SMALL, R_SMALL, np.inf, V, GAMMA_WATER), "separation must be finite and >= 0 (m)"),
    (lambda: cap.willett_force_N(R_SMALL, R_SMALL, -1e-6, V, GAMMA_WATER), "separation must be finite and >= 0 (m)"),
    (lambda: cap.willett_force_N(R_SMALL, R_SMALL, 0.0, 0.0, GAMMA_WATER), "bridge volume must be > 0 (m^3)"),
    (lambda: cap.toroidal_force_N(R_SMALL, R_SMALL, np.inf, V, GAMMA_WATER), "separation must be finite and >= 0 (m) for the toroidal"),
    (lambda: cap.toroidal_force_N(R_SMALL, R_SMALL, [0.0, 1e-6], V, GAMMA_WATER), "separation must be a scalar; use toroidal_force_curve_N"),
    (lambda: cap.solve_toroidal_bridge(R_SMALL, R_SMALL, np.inf, V, GAMMA_WATER), "separation must be finite and >= 0 (m) for the toroidal"),
    (lambda: cap.solve_toroidal_bridge(R_SMALL, R_SMALL, 0.0, 0.0, GAMMA_WATER), "bridge volume must be > 0 (m^3) for the toroidal model"),
    (lambda: cap.toroidal_force_curve_N(R_SMALL, R_SMALL, [0.0], V, GAMMA_WATER, invalid="skip"), 'invalid must be "raise" or "nan"'),
    (lambda: cap.toroidal_force_curve_N(R_SMALL, R_SMALL, [0.0, np.inf], V, GAMMA_WATER), "separations must be finite and >= 0 (m)"),
    (lambda: cap.toroidal_force_curve_N(R_SMALL, R_SMALL, [0.0, -1e-6], V, GAMMA_WATER), "separations must be finite and >= 0 (m)"),
    (lambda: cap.toroidal_max_volume_m3(R_SMALL, R_SMALL, np.inf), "separation must be finite and >= 0 (m)"),
])
def test_bad_input_is_refused_by_name(call, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        call()


@pytest.mark.parametrize("name", ["r1", "r2", "separation", "volume", "gamma", "alpha"])
def test_solver_names_the_array_argument(name):
    args = {"r1": R_SMALL, "r2": R_SMALL, "separation": 0.0, "volume": V, "gamma": GAMMA_WATER, "alpha": 0.0}
    args[name] = np.array([args[name], args[name]])
    with pytest.raises(ValueError, match=f"^{name} must be a scalar here; use toroidal_force_curve_N for arrays$"):
        cap.solve_toroidal_bridge(**args)


def test_bounds_that_are_allowed():
    assert cap.easo_force_N(R_SMALL, R_SMALL, 0.0, V, 0.0) == 0.0  # no surface tension, no force
    assert cap.bond_number(9.81, 1.0, 1.0, 1.0) == pytest.approx(9.81 / (math.pi / 6))
    assert cap.easo_bridge_volume_m3(R_SMALL, R_SMALL, 0.0, 0.1) > 0.0  # one dry grain
    assert cap.easo_bridge_volume_m3(R_SMALL, R_SMALL, 0.1, 0.0) > 0.0
    assert cap.washino_bridge_volume_m3(R_SMALL, R_SMALL, 0.1, 0.1, 0.0) == 0.0


# ------------------------------------------------------------------------------- the toroidal bridge

def test_solution_echoes_its_inputs_and_the_default_angle_is_zero():
    b = cap.solve_toroidal_bridge(R_SMALL, 0.8 * R_SMALL, 0.1 * R_SMALL, V, GAMMA_WATER)
    assert (b.r1, b.r2, b.separation, b.volume, b.gamma, b.alpha) == (R_SMALL, 0.8 * R_SMALL, 0.1 * R_SMALL, V, GAMMA_WATER, 0.0)
    assert b.force_N == cap.solve_toroidal_bridge(R_SMALL, 0.8 * R_SMALL, 0.1 * R_SMALL, V, GAMMA_WATER, 0.0).force_N
    assert b.s1 + b.s2 == pytest.approx(0.1 * R_SMALL)


def test_profile_meets_the_spheres_at_their_contact_circles():
    b = cap.solve_toroidal_bridge(R_SMALL, 0.8 * R_SMALL, 0.1 * R_SMALL, V, GAMMA_WATER, ALPHA)
    assert b.profile_radius_m(0.0) == pytest.approx(b.rho2, rel=1e-12)  # the neck
    assert b.profile_radius_m(b.z_contact1_m) == pytest.approx(R_SMALL * math.sin(b.phi1), rel=1e-9)
    assert b.profile_radius_m(b.z_contact2_m) == pytest.approx(0.8 * R_SMALL * math.sin(b.phi2), rel=1e-9)
    z = np.linspace(b.z_contact1_m, b.z_contact2_m, 7)
    r = b.profile_radius_m(z)
    assert r.shape == (7,) and np.all(r >= b.rho2 * (1 - 1e-12))
    # the arc: (r - (rho1 + rho2))^2 + z^2 = rho1^2
    assert np.allclose((r - (b.rho1 + b.rho2)) ** 2 + z**2, b.rho1**2, rtol=1e-9)


def test_near_contact_the_bridge_is_continuous():
    """S = 1e-12 m and 1e-10 m (the neck pinches at filling angles far below 1e-7 rad) give the S = 0 force."""
    v = cap.paper_bridge_volume_m3(R_SMALL, R_SMALL)
    f0 = cap.toroidal_force_N(R_SMALL, R_SMALL, 0.0, v, GAMMA_WATER)
    for s in (1e-12, 1e-10):
        assert cap.toroidal_force_N(R_SMALL, R_SMALL, s, v, GAMMA_WATER) == pytest.approx(f0, rel=1e-6)


def test_too_small_bridges_are_refused_with_the_right_reason():
    with pytest.raises(ValueError, match="too small to resolve"):
        cap.solve_toroidal_bridge(R_SMALL, R_SMALL, 0.0, 1e-45, GAMMA_WATER)
    with pytest.raises(ValueError, match="neck would pinch off"):
        cap.solve_toroidal_bridge(R_SMALL, R_SMALL, 1e-6, 1e-30, GAMMA_WATER)
    with pytest.raises(ValueError, match="neck would pinch off"):
        cap.solve_toroidal_bridge(R_SMALL, R_SMALL, 1.5 * R_SMALL, 1e-15, GAMMA_WATER)


def test_a_concave_limit_without_a_neck_is_refused_with_its_reason(monkeypatch):
    """The guard for a concave limit whose neck is already closed fires only where the closed-form volume has
    lost its precision (contact angles within 0.02 deg of 90 deg, gaps of ~1e4 radii), so the geometry is
    replaced by one whose neck is negative at every angle: the user must still read why, and at which gap."""
    real = cap._bridge_geometry

    def closed_neck(phi, rs, rl, s, alpha):
        phi_s, phi_l, rho1, _, volume = real(phi, rs, rl, s, alpha)
        return phi_s, phi_l, rho1, -1e-9, volume

    monkeypatch.setattr(cap, "_bridge_geometry", closed_neck)
    with pytest.raises(ValueError, match=r"no toroidal bridge with a positive neck at S = 1e-06 m"):
        cap.solve_toroidal_bridge(R_SMALL, R_SMALL, 1e-6, V, GAMMA_WATER)


def test_the_largest_concave_bridge_is_the_limit_of_the_solver():
    for alpha in (0.0, ALPHA):
        vmax = cap.toroidal_max_volume_m3(R_SMALL, 0.7 * R_SMALL, 0.0, alpha)
        b = cap.solve_toroidal_bridge(R_SMALL, 0.7 * R_SMALL, 0.0, vmax, GAMMA_WATER, alpha)  # the limit itself is solved
        assert b.phi2 + alpha == pytest.approx(math.pi / 2, abs=2e-4)  # meniscus normal to the smaller sphere
        with pytest.raises(ValueError, match="concave"):
            cap.solve_toroidal_bridge(R_SMALL, 0.7 * R_SMALL, 0.0, 1.0001 * vmax, GAMMA_WATER, alpha)
    assert cap.toroidal_max_volume_m3(R_SMALL, 0.5 * R_SMALL, 1e-6) == cap.toroidal_max_volume_m3(0.5 * R_SMALL, R_SMALL, 1e-6)
    assert cap.toroidal_max_volume_m3(R_SMALL, 0.5 * R_SMALL, 1e-6, ALPHA) < cap.toroidal_max_volume_m3(R_SMALL, 0.5 * R_SMALL, 1e-6)


def test_force_curve_is_the_pointwise_force():
    seps = [0.0, 0.2 * R_SMALL, 0.5 * R_SMALL]
    curve = cap.toroidal_force_curve_N(R_SMALL, R_SMALL, seps, V, GAMMA_WATER, ALPHA)
    assert curve.dtype == float
    assert list(curve) == [cap.toroidal_force_N(R_SMALL, R_SMALL, s, V, GAMMA_WATER, ALPHA) for s in seps]
    v = cap.paper_bridge_volume_m3(R_SMALL, 0.5 * R_SMALL)
    with pytest.raises(ValueError, match="concave"):
        cap.toroidal_force_curve_N(R_SMALL, 0.5 * R_SMALL, [0.0], v, GAMMA_WATER, invalid="raise")


# ------------------------------------------------------------------------------------------ rupture

def _rupture_cases():
    v = 1e-2 * R_SMALL**3
    return v, cap.rupture_distance_m(v, ALPHA)


@pytest.mark.parametrize("law", [
    cap.willett_force_N, cap.willett_closed_form_force_N, cap.rabinovich_force_N,
    lambda r1, r2, s, v, g, a: cap.toroidal_force_N(r1, r2, s, v, g, a),
    cap.easo_force_N, cap.washino_force_N,
])
def test_rupture_with_a_contact_angle_by_default(law):
    """S_c = (1 + alpha/2) V^(1/3): the bridge acts up to S_c (the closed forms and toroid: at S_c too),
    not beyond, and the defaults apply the rupture."""
    v, sc = _rupture_cases()
    assert law(R_SMALL, R_SMALL, 0.99 * sc, v, GAMMA_WATER, ALPHA) > 0.0
    assert law(R_SMALL, R_SMALL, 1.01 * sc, v, GAMMA_WATER, ALPHA) == 0.0
    if law not in (cap.easo_force_N, cap.washino_force_N):  # LIGGGHTS breaks the bridge at d >= S_c
        assert law(R_SMALL, R_SMALL, sc, v, GAMMA_WATER, ALPHA) > 0.0
    else:
        assert law(R_SMALL, R_SMALL, sc, v, GAMMA_WATER, ALPHA) == 0.0
    assert cap.rupture_distance_m(v, ALPHA) == pytest.approx((1 + ALPHA / 2) * v ** (1 / 3))


def test_closed_forms_default_to_no_contact_angle():
    for law in (cap.willett_force_N, cap.rabinovich_force_N, cap.willett_closed_form_force_N):
        assert law(R_SMALL, R_SMALL, 0.1 * R_SMALL, V, GAMMA_WATER) == law(R_SMALL, R_SMALL, 0.1 * R_SMALL, V, GAMMA_WATER, 0.0)


def test_at_contact_the_closed_forms_compute_cleanly():
    v = cap.paper_bridge_volume_m3(R_SMALL, R_SMALL)
    for law in (cap.willett_closed_form_force_N, cap.rabinovich_force_N, cap.washino_force_N):
        assert math.isfinite(quiet(law, R_SMALL, R_SMALL, 0.0, v, GAMMA_WATER, 0.3))


def test_liggghts_laws_act_from_their_smallest_bridge():
    """LIGGGHTS skips bridges below 1e-17 m^3; a bridge of exactly that volume acts."""
    for law in (cap.easo_force_N, cap.washino_force_N):
        assert law(R_SMALL, R_SMALL, 1e-9, cap.LIGGGHTS_MIN_BRIDGE_VOLUME_M3, GAMMA_WATER) > 0.0
        assert law(R_SMALL, R_SMALL, 1e-9, 0.99 * cap.LIGGGHTS_MIN_BRIDGE_VOLUME_M3, GAMMA_WATER) == 0.0


def test_washino_overlap_branch_with_a_contact_angle():
    reff = R_SMALL * 0.6 * R_SMALL / (1.6 * R_SMALL)
    v, d = 1e-13, -2e-6
    expect = 2 * math.pi * reff * GAMMA_WATER * math.cos(ALPHA) * (1 - d * math.sqrt(math.pi * reff / (2 * v)))
    assert cap.washino_force_N(R_SMALL, 0.6 * R_SMALL, d, v, GAMMA_WATER, ALPHA) == pytest.approx(expect, rel=1e-12)


# ------------------------------------------------------------------------ Willett's closed form, theta > 0

@pytest.mark.parametrize("theta_deg", [0.0, 20.0, 40.0])
@pytest.mark.parametrize("vstar", [1e-3, 1e-2, 0.05, 0.1])
def test_willett_closed_form_agrees_with_the_toroid_over_its_fitted_range(vstar, theta_deg):
    """Willett's fit of Laplace-Young (V* <= 0.1, theta <= 50 deg) and the independent toroidal solution of
    the paper's model agree within the toroid's known error (measured here: 0.985 .. 1.105)."""
    v, a = vstar * R_SMALL**3, math.radians(theta_deg)
    sc = cap.rupture_distance_m(v, a)
    for x in (0.0, 0.1, 0.3, 0.6, 0.9):
        ratio = cap.willett_closed_form_force_N(R_SMALL, R_SMALL, x * sc, v, GAMMA_WATER, a) / cap.toroidal_force_N(
            R_SMALL, R_SMALL, x * sc, v, GAMMA_WATER, a)
        assert 0.97 < ratio < 1.12, (vstar, theta_deg, x)


# ------------------------------------------------- tests written against the survivors of the second run

# Willett et al. 2000 (Langmuir 16, 9396), appendix: f_k = sum_j (c_j0 + c_j1 theta + c_j2 theta^2) (ln V*)^j,
# rows j = 0, 1, 2(, 3); transcribed independently of analysis/capillary.py (the same table is in YADE's
# ViscoelasticCapillarPM.cpp, Willett_numeric_f).
WILLETT_TABLE = {
    "f1": [(-0.44507, 0.050832, -1.1466), (-0.1119, -0.000411, -0.1490), (-0.012101, -0.0036456, -0.01255),
           (-0.0005, -0.0003505, -0.00029076)],
    "f2": [(1.9222, -0.57473, -1.2918), (-0.0668, -0.1201, -0.22574), (-0.0013375, -0.0068988, -0.01137)],
    "f3": [(1.268, -0.01396, -0.23566), (0.198, 0.092, -0.06418), (0.02232, 0.02238, -0.009853),
           (0.0008585, 0.001318, -0.00053)],
    "f4": [(-0.010703, 0.073776, -0.34742), (0.03345, 0.04543, -0.09056), (0.0018574, 0.004456, -0.006257)],
}


def _willett_expected(r, s, v, gamma, theta):
    lnv = math.log(v / r**3)
    f = {k: sum((c0 + c1 * theta + c2 * theta**2) * lnv**j for j, (c0, c1, c2) in enumerate(rows))
         for k, rows in WILLETT_TABLE.items()}
    if s == 0.0:
        return 2 * math.pi * r * gamma * math.exp(f["f1"])
    ln_sp = math.log(0.5 * s * math.sqrt(r / v))
    return 2 * math.pi * r * gamma * math.exp(f["f1"] - f["f2"] * math.exp(f["f3"] * ln_sp + f["f4"] * ln_sp**2))


@pytest.mark.parametrize("vstar", [1e-3, 0.05])
@pytest.mark.parametrize("theta", [0.2, 0.7])
def test_willett_closed_form_is_the_published_table(vstar, theta):
    v = vstar * R_SMALL**3
    sc = cap.rupture_distance_m(v, theta)
    for x in (0.0, 0.3, 0.8):
        got = cap.willett_closed_form_force_N(R_SMALL, R_SMALL, x * sc, v, GAMMA_WATER, theta)
        assert got == pytest.approx(_willett_expected(R_SMALL, x * sc, v, GAMMA_WATER, theta), rel=1e-12, abs=0.0), x


@pytest.mark.parametrize("theta", [0.0, 1.2])
def test_willett_closed_form_at_contact_for_a_tiny_bridge(theta):
    """At S = 0 the inner exponential vanishes for every V* and theta: F = 2 pi R gamma exp(f1), computed
    without a 0 * inf or inf - inf (here f3 and f4 make ln S+ -> -inf meet both signs)."""
    v = 1e-9 * R_SMALL**3
    assert quiet(cap.willett_closed_form_force_N, R_SMALL, R_SMALL, 0.0, v, GAMMA_WATER, theta) == pytest.approx(
        _willett_expected(R_SMALL, 0.0, v, GAMMA_WATER, theta), rel=1e-12, abs=0.0)


def test_the_toroidal_solver_runs_without_warnings():
    b = quiet(cap.solve_toroidal_bridge, R_SMALL, 0.8 * R_SMALL, 0.1 * R_SMALL, V, GAMMA_WATER, ALPHA)
    assert b.force_N > 0.0 and b.phi2 > b.phi1  # the smaller sphere is wetted further round


def test_radii_equal_but_for_rounding_give_the_equal_radius_bridge():
    """R and R (1 + 4e-15) (a unit conversion's rounding): the filling angles' root is flat there and takes
    over 100 solver iterations, but the bridge is the equal-radius one."""
    r, alpha = 1.25e-4, 0.01
    r2 = r * (1 + 4e-15)
    v = 0.999 * cap.toroidal_max_volume_m3(r, r2, 0.0, alpha)
    near = cap.solve_toroidal_bridge(r, r2, 0.0, v, GAMMA_WATER, alpha)
    equal = cap.solve_toroidal_bridge(r, r, 0.0, v, GAMMA_WATER, alpha)
    assert near.force_N == pytest.approx(equal.force_N, rel=1e-8, abs=0.0)
    assert near.phi1 == pytest.approx(equal.phi1, rel=1e-8) and near.phi2 == pytest.approx(equal.phi2, rel=1e-8)


def test_a_bridge_outlives_lians_rupture_distance_until_its_neck_pinches():
    """The toroid exists beyond S_c (the neck pinches at about 2.3-4.6 S_c, see solve_toroidal_bridge): at
    2 S_c it has a positive neck and a force below the one at S_c."""
    sc = cap.rupture_distance_m(V)
    at_sc = cap.solve_toroidal_bridge(R_SMALL, R_SMALL, sc, V, GAMMA_WATER)
    beyond = cap.solve_toroidal_bridge(R_SMALL, R_SMALL, 2 * sc, V, GAMMA_WATER)
    assert beyond.rho2 > 0.0 and 0.0 < beyond.force_N < at_sc.force_N
    with pytest.raises(ValueError, match="neck would pinch off"):
        cap.solve_toroidal_bridge(R_SMALL, R_SMALL, 6 * sc, V, GAMMA_WATER)


def test_the_smallest_bridge_at_a_gap_has_a_pinched_neck_and_no_force():
    """Bisect the volume below which the bridge at S = 1e-5 m would pinch off: the smallest one that is
    solved has a neck of radius 0, no force and an infinite curvature H."""
    r, s = 1.25e-4, 1e-5

    def solvable(v):
        try:
            cap.solve_toroidal_bridge(r, r, s, v, GAMMA_WATER)
        except ValueError as exc:
            assert "neck would pinch off" in str(exc)
            return False
        return True

    lo, hi = 1e-30, 1e-12
    assert not solvable(lo) and solvable(hi)
    while np.nextafter(lo, hi) < hi:
        mid = math.sqrt(lo * hi) if hi > 2 * lo else 0.5 * (lo + hi)
        mid = mid if lo < mid < hi else float(np.nextafter(lo, hi))
        lo, hi = (lo, mid) if solvable(mid) else (mid, hi)
    b = cap.solve_toroidal_bridge(r, r, s, hi, GAMMA_WATER)
    assert b.rho2 == 0.0 and b.force_N == 0.0 and b.H == math.inf


def _meniscus_volume(b):
    """pi r(z)^2 integrated between the contact planes, less the spherical caps inside that slab."""
    slab = quad(lambda z: math.pi * b.profile_radius_m(z) ** 2, b.z_contact1_m, b.z_contact2_m,
                epsabs=0.0, epsrel=1e-13, limit=200)[0]
    caps = 0.0
    for radius, phi in ((b.r1, b.phi1), (b.r2, b.phi2)):
        h = radius * (1.0 - math.cos(phi))
        caps += math.pi * h * h * (3.0 * radius - h) / 3.0
    return slab - caps


def test_a_small_solved_bridge_holds_the_volume_asked_for():
    """The solve finds the filling angle whose bridge holds V: for a small unequal bridge (V* = 1e-9, size
    ratio 0.6) the meniscus integrated numerically holds V to 1e-11."""
    r, alpha = 1.25e-4, 0.3
    v = 1e-9 * r**3
    b = cap.solve_toroidal_bridge(r, 0.6 * r, 0.3 * cap.rupture_distance_m(v, alpha), v, GAMMA_WATER, alpha)
    assert _meniscus_volume(b) == pytest.approx(v, rel=1e-11, abs=0.0)
