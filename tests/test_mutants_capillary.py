"""analysis.capillary where the mutation run found it unchecked: inputs refused one at a time and at their
bounds, the toroidal solver's branches, rupture with a contact angle, and the closed forms at theta > 0."""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
import pytest
from scipy.integrate import quad

from analysis import capillary as cap

R = 1e-4
GAMMA = 0.072
V = 1e-3 * R**3
ALPHA = math.radians(30.0)


def quiet(fn, *args, **kwargs):
    """Call fn with numpy warnings as errors: a 0/0 or log(0) that the code means to avoid shows."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="warn"):
            return fn(*args, **kwargs)


# ------------------------------------------------------------------------------------------ inputs

@pytest.mark.parametrize("call, message", [
    (lambda: cap.derjaguin_radius_m(np.nan, R), "radii must be finite (m)"),
    (lambda: cap.derjaguin_radius_m(R, np.inf), "radii must be finite (m)"),
    (lambda: cap.derjaguin_radius_m(0.0, R), "radii must be > 0 (m)"),
    (lambda: cap.easo_force_N(R, R, 0.0, np.nan, GAMMA), "bridge volume must be finite (m^3)"),
    (lambda: cap.easo_force_N(R, R, 0.0, -V, GAMMA), "bridge volume must be >= 0 (m^3)"),
    (lambda: cap.easo_force_N(R, R, 0.0, V, np.nan), "surface tension must be finite (N/m)"),
    (lambda: cap.easo_force_N(R, R, 0.0, V, -GAMMA), "surface tension must be >= 0 (N/m)"),
    (lambda: cap.easo_force_N(R, R, 0.0, V, GAMMA, np.nan), "contact angle must be finite (rad)"),
    (lambda: cap.easo_force_N(R, R, 0.0, V, GAMMA, math.pi / 2), "contact angle must be in [0, pi/2) rad"),
    (lambda: cap.easo_force_N(R, R, 0.0, V, GAMMA, 2.0), "contact angle must be in [0, pi/2) rad"),
    (lambda: cap.easo_force_N(R, R, np.nan, V, GAMMA), "separation must be finite (m)"),
    (lambda: cap.rupture_distance_m(np.inf), "bridge volume must be finite and >= 0 (m^3)"),
    (lambda: cap.rupture_distance_m(np.nan), "bridge volume must be finite and >= 0 (m^3)"),
    (lambda: cap.rupture_distance_m(V, np.inf), "contact angle must be finite and >= 0 (rad)"),
    (lambda: cap.rupture_distance_m(V, np.nan), "contact angle must be finite and >= 0 (rad)"),
    (lambda: cap.bond_number(np.nan, 2 * R, 2650.0), "force must be finite (N)"),
    (lambda: cap.bond_number(1e-6, 0.0, 2650.0), "grain diameter must be > 0 (m)"),
    (lambda: cap.bond_number(1e-6, np.inf, 2650.0), "grain diameter must be > 0 (m)"),
    (lambda: cap.bond_number(1e-6, 2 * R, 0.0), "grain density must be > 0 (kg/m^3)"),
    (lambda: cap.bond_number(1e-6, 2 * R, np.inf), "grain density must be > 0 (kg/m^3)"),
    (lambda: cap.bond_number(1e-6, 2 * R, 2650.0, 0.0), "g must be > 0 (m/s^2)"),
    (lambda: cap.bond_number(1e-6, 2 * R, 2650.0, np.inf), "g must be > 0 (m/s^2)"),
    (lambda: cap.liggghts_effective_contact_angle_rad(np.nan, 10.0), "contact angles must be finite (deg)"),
    (lambda: cap.liggghts_effective_contact_angle_rad(10.0, np.inf), "contact angles must be finite (deg)"),
    (lambda: cap.easo_bridge_volume_m3(R, R, np.nan, 0.1), "liquid fractions (surfaceLiquidContent, volume"),
    (lambda: cap.easo_bridge_volume_m3(R, R, 0.1, -0.1), "liquid fractions (surfaceLiquidContent, volume"),
    (lambda: cap.washino_bridge_volume_m3(R, R, 0.1, 0.1, np.nan), "lb_volume_fraction must be in [0, 1]"),
    (lambda: cap.washino_bridge_volume_m3(R, R, 0.1, 0.1, 1.5), "lb_volume_fraction must be in [0, 1]"),
    (lambda: cap.willett_force_N(R, R, np.inf, V, GAMMA), "separation must be finite and >= 0 (m)"),
    (lambda: cap.willett_force_N(R, R, -1e-6, V, GAMMA), "separation must be finite and >= 0 (m)"),
    (lambda: cap.willett_force_N(R, R, 0.0, 0.0, GAMMA), "bridge volume must be > 0 (m^3)"),
    (lambda: cap.toroidal_force_N(R, R, np.inf, V, GAMMA), "separation must be finite and >= 0 (m) for the toroidal"),
    (lambda: cap.toroidal_force_N(R, R, [0.0, 1e-6], V, GAMMA), "separation must be a scalar; use toroidal_force_curve_N"),
    (lambda: cap.solve_toroidal_bridge(R, R, np.inf, V, GAMMA), "separation must be finite and >= 0 (m) for the toroidal"),
    (lambda: cap.solve_toroidal_bridge(R, R, 0.0, 0.0, GAMMA), "bridge volume must be > 0 (m^3) for the toroidal model"),
    (lambda: cap.toroidal_force_curve_N(R, R, [0.0], V, GAMMA, invalid="skip"), 'invalid must be "raise" or "nan"'),
    (lambda: cap.toroidal_force_curve_N(R, R, [0.0, np.inf], V, GAMMA), "separations must be finite and >= 0 (m)"),
    (lambda: cap.toroidal_force_curve_N(R, R, [0.0, -1e-6], V, GAMMA), "separations must be finite and >= 0 (m)"),
    (lambda: cap.toroidal_max_volume_m3(R, R, np.inf), "separation must be finite and >= 0 (m)"),
])
def test_bad_input_is_refused_by_name(call, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        call()


@pytest.mark.parametrize("name", ["r1", "r2", "separation", "volume", "gamma", "alpha"])
def test_solver_names_the_array_argument(name):
    args = {"r1": R, "r2": R, "separation": 0.0, "volume": V, "gamma": GAMMA, "alpha": 0.0}
    args[name] = np.array([args[name], args[name]])
    with pytest.raises(ValueError, match=f"^{name} must be a scalar here; use toroidal_force_curve_N for arrays$"):
        cap.solve_toroidal_bridge(**args)


def test_bounds_that_are_allowed():
    assert cap.easo_force_N(R, R, 0.0, V, 0.0) == 0.0  # no surface tension, no force
    assert cap.bond_number(9.81, 1.0, 1.0, 1.0) == pytest.approx(9.81 / (math.pi / 6))
    assert cap.easo_bridge_volume_m3(R, R, 0.0, 0.1) > 0.0  # one dry grain
    assert cap.easo_bridge_volume_m3(R, R, 0.1, 0.0) > 0.0
    assert cap.washino_bridge_volume_m3(R, R, 0.1, 0.1, 0.0) == 0.0


# ------------------------------------------------------------------------------- the toroidal bridge

def test_solution_echoes_its_inputs_and_the_default_angle_is_zero():
    b = cap.solve_toroidal_bridge(R, 0.8 * R, 0.1 * R, V, GAMMA)
    assert (b.r1, b.r2, b.separation, b.volume, b.gamma, b.alpha) == (R, 0.8 * R, 0.1 * R, V, GAMMA, 0.0)
    assert b.force_N == cap.solve_toroidal_bridge(R, 0.8 * R, 0.1 * R, V, GAMMA, 0.0).force_N
    assert b.s1 + b.s2 == pytest.approx(0.1 * R)


def test_profile_meets_the_spheres_at_their_contact_circles():
    b = cap.solve_toroidal_bridge(R, 0.8 * R, 0.1 * R, V, GAMMA, ALPHA)
    assert b.profile_radius_m(0.0) == pytest.approx(b.rho2, rel=1e-12)  # the neck
    assert b.profile_radius_m(b.z_contact1_m) == pytest.approx(R * math.sin(b.phi1), rel=1e-9)
    assert b.profile_radius_m(b.z_contact2_m) == pytest.approx(0.8 * R * math.sin(b.phi2), rel=1e-9)
    z = np.linspace(b.z_contact1_m, b.z_contact2_m, 7)
    r = b.profile_radius_m(z)
    assert r.shape == (7,) and np.all(r >= b.rho2 * (1 - 1e-12))
    # the arc: (r - (rho1 + rho2))^2 + z^2 = rho1^2
    assert np.allclose((r - (b.rho1 + b.rho2)) ** 2 + z**2, b.rho1**2, rtol=1e-9)


def test_near_contact_the_bridge_is_continuous():
    """S = 1e-12 m and 1e-10 m (the neck pinches at filling angles far below 1e-7 rad) give the S = 0 force."""
    v = cap.paper_bridge_volume_m3(R, R)
    f0 = cap.toroidal_force_N(R, R, 0.0, v, GAMMA)
    for s in (1e-12, 1e-10):
        assert cap.toroidal_force_N(R, R, s, v, GAMMA) == pytest.approx(f0, rel=1e-6)


def test_too_small_bridges_are_refused_with_the_right_reason():
    with pytest.raises(ValueError, match="too small to resolve"):
        cap.solve_toroidal_bridge(R, R, 0.0, 1e-45, GAMMA)
    with pytest.raises(ValueError, match="neck would pinch off"):
        cap.solve_toroidal_bridge(R, R, 1e-6, 1e-30, GAMMA)
    with pytest.raises(ValueError, match="neck would pinch off"):
        cap.solve_toroidal_bridge(R, R, 1.5 * R, 1e-15, GAMMA)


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
        cap.solve_toroidal_bridge(R, R, 1e-6, V, GAMMA)


def test_the_largest_concave_bridge_is_the_limit_of_the_solver():
    for alpha in (0.0, ALPHA):
        vmax = cap.toroidal_max_volume_m3(R, 0.7 * R, 0.0, alpha)
        b = cap.solve_toroidal_bridge(R, 0.7 * R, 0.0, vmax, GAMMA, alpha)  # the limit itself is solved
        assert b.phi2 + alpha == pytest.approx(math.pi / 2, abs=2e-4)  # meniscus normal to the smaller sphere
        with pytest.raises(ValueError, match="concave"):
            cap.solve_toroidal_bridge(R, 0.7 * R, 0.0, 1.0001 * vmax, GAMMA, alpha)
    assert cap.toroidal_max_volume_m3(R, 0.5 * R, 1e-6) == cap.toroidal_max_volume_m3(0.5 * R, R, 1e-6)
    assert cap.toroidal_max_volume_m3(R, 0.5 * R, 1e-6, ALPHA) < cap.toroidal_max_volume_m3(R, 0.5 * R, 1e-6)


def test_force_curve_is_the_pointwise_force():
    seps = [0.0, 0.2 * R, 0.5 * R]
    curve = cap.toroidal_force_curve_N(R, R, seps, V, GAMMA, ALPHA)
    assert curve.dtype == float
    assert list(curve) == [cap.toroidal_force_N(R, R, s, V, GAMMA, ALPHA) for s in seps]
    v = cap.paper_bridge_volume_m3(R, 0.5 * R)
    with pytest.raises(ValueError, match="concave"):
        cap.toroidal_force_curve_N(R, 0.5 * R, [0.0], v, GAMMA, invalid="raise")


# ------------------------------------------------------------------------------------------ rupture

def _rupture_cases():
    v = 1e-2 * R**3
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
    assert law(R, R, 0.99 * sc, v, GAMMA, ALPHA) > 0.0
    assert law(R, R, 1.01 * sc, v, GAMMA, ALPHA) == 0.0
    if law not in (cap.easo_force_N, cap.washino_force_N):  # LIGGGHTS breaks the bridge at d >= S_c
        assert law(R, R, sc, v, GAMMA, ALPHA) > 0.0
    else:
        assert law(R, R, sc, v, GAMMA, ALPHA) == 0.0
    assert cap.rupture_distance_m(v, ALPHA) == pytest.approx((1 + ALPHA / 2) * v ** (1 / 3))


def test_closed_forms_default_to_no_contact_angle():
    for law in (cap.willett_force_N, cap.rabinovich_force_N, cap.willett_closed_form_force_N):
        assert law(R, R, 0.1 * R, V, GAMMA) == law(R, R, 0.1 * R, V, GAMMA, 0.0)


def test_at_contact_the_closed_forms_compute_cleanly():
    v = cap.paper_bridge_volume_m3(R, R)
    for law in (cap.willett_closed_form_force_N, cap.rabinovich_force_N, cap.washino_force_N):
        assert math.isfinite(quiet(law, R, R, 0.0, v, GAMMA, 0.3))


def test_liggghts_laws_act_from_their_smallest_bridge():
    """LIGGGHTS skips bridges below 1e-17 m^3; a bridge of exactly that volume acts."""
    for law in (cap.easo_force_N, cap.washino_force_N):
        assert law(R, R, 1e-9, cap.LIGGGHTS_MIN_BRIDGE_VOLUME_M3, GAMMA) > 0.0
        assert law(R, R, 1e-9, 0.99 * cap.LIGGGHTS_MIN_BRIDGE_VOLUME_M3, GAMMA) == 0.0


def test_washino_overlap_branch_with_a_contact_angle():
    reff = R * 0.6 * R / (1.6 * R)
    v, d = 1e-13, -2e-6
    expect = 2 * math.pi * reff * GAMMA * math.cos(ALPHA) * (1 - d * math.sqrt(math.pi * reff / (2 * v)))
    assert cap.washino_force_N(R, 0.6 * R, d, v, GAMMA, ALPHA) == pytest.approx(expect, rel=1e-12)


# ------------------------------------------------------------------------ Willett's closed form, theta > 0

@pytest.mark.parametrize("theta_deg", [0.0, 20.0, 40.0])
@pytest.mark.parametrize("vstar", [1e-3, 1e-2, 0.05, 0.1])
def test_willett_closed_form_agrees_with_the_toroid_over_its_fitted_range(vstar, theta_deg):
    """Willett's fit of Laplace-Young (V* <= 0.1, theta <= 50 deg) and the independent toroidal solution of
    the paper's model agree within the toroid's known error (measured here: 0.985 .. 1.105)."""
    v, a = vstar * R**3, math.radians(theta_deg)
    sc = cap.rupture_distance_m(v, a)
    for x in (0.0, 0.1, 0.3, 0.6, 0.9):
        ratio = cap.willett_closed_form_force_N(R, R, x * sc, v, GAMMA, a) / cap.toroidal_force_N(
            R, R, x * sc, v, GAMMA, a)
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
    v = vstar * R**3
    sc = cap.rupture_distance_m(v, theta)
    for x in (0.0, 0.3, 0.8):
        got = cap.willett_closed_form_force_N(R, R, x * sc, v, GAMMA, theta)
        assert got == pytest.approx(_willett_expected(R, x * sc, v, GAMMA, theta), rel=1e-12, abs=0.0), x


@pytest.mark.parametrize("theta", [0.0, 1.2])
def test_willett_closed_form_at_contact_for_a_tiny_bridge(theta):
    """At S = 0 the inner exponential vanishes for every V* and theta: F = 2 pi R gamma exp(f1), computed
    without a 0 * inf or inf - inf (here f3 and f4 make ln S+ -> -inf meet both signs)."""
    v = 1e-9 * R**3
    assert quiet(cap.willett_closed_form_force_N, R, R, 0.0, v, GAMMA, theta) == pytest.approx(
        _willett_expected(R, 0.0, v, GAMMA, theta), rel=1e-12, abs=0.0)


def test_the_toroidal_solver_runs_without_warnings():
    b = quiet(cap.solve_toroidal_bridge, R, 0.8 * R, 0.1 * R, V, GAMMA, ALPHA)
    assert b.force_N > 0.0 and b.phi2 > b.phi1  # the smaller sphere is wetted further round


def test_radii_equal_but_for_rounding_give_the_equal_radius_bridge():
    """R and R (1 + 4e-15) (a unit conversion's rounding): the filling angles' root is flat there and takes
    over 100 solver iterations, but the bridge is the equal-radius one."""
    r, alpha = 1.25e-4, 0.01
    r2 = r * (1 + 4e-15)
    v = 0.999 * cap.toroidal_max_volume_m3(r, r2, 0.0, alpha)
    near = cap.solve_toroidal_bridge(r, r2, 0.0, v, GAMMA, alpha)
    equal = cap.solve_toroidal_bridge(r, r, 0.0, v, GAMMA, alpha)
    assert near.force_N == pytest.approx(equal.force_N, rel=1e-8, abs=0.0)
    assert near.phi1 == pytest.approx(equal.phi1, rel=1e-8) and near.phi2 == pytest.approx(equal.phi2, rel=1e-8)


def test_a_bridge_outlives_lians_rupture_distance_until_its_neck_pinches():
    """The toroid exists beyond S_c (the neck pinches at about 2.3-4.6 S_c, see solve_toroidal_bridge): at
    2 S_c it has a positive neck and a force below the one at S_c."""
    sc = cap.rupture_distance_m(V)
    at_sc = cap.solve_toroidal_bridge(R, R, sc, V, GAMMA)
    beyond = cap.solve_toroidal_bridge(R, R, 2 * sc, V, GAMMA)
    assert beyond.rho2 > 0.0 and 0.0 < beyond.force_N < at_sc.force_N
    with pytest.raises(ValueError, match="neck would pinch off"):
        cap.solve_toroidal_bridge(R, R, 6 * sc, V, GAMMA)


def test_the_smallest_bridge_at_a_gap_has_a_pinched_neck_and_no_force():
    """Bisect the volume below which the bridge at S = 1e-5 m would pinch off: the smallest one that is
    solved has a neck of radius 0, no force and an infinite curvature H."""
    r, s = 1.25e-4, 1e-5

    def solvable(v):
        try:
            cap.solve_toroidal_bridge(r, r, s, v, GAMMA)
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
    b = cap.solve_toroidal_bridge(r, r, s, hi, GAMMA)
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
    b = cap.solve_toroidal_bridge(r, 0.6 * r, 0.3 * cap.rupture_distance_m(v, alpha), v, GAMMA, alpha)
    assert _meniscus_volume(b) == pytest.approx(v, rel=1e-11, abs=0.0)
