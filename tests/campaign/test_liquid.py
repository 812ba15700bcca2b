"""campaign.liquid: every field of the capillary block, for both LIGGGHTS models, both bridge-volume
mappings and both cohesion settings, against the module's stated mappings and analysis.capillary."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis import capillary as cap
from campaign import physics
from campaign.liquid import REACH_MARGIN, capillary_block, intended_bridge_volume_m3

R_MEAN, R_MIN, R_MAX = 1.25e-4, 1.0e-4, 1.5e-4  # diameters: mean 0.25 mm, std 0.025 mm, truncated at 2 sigma
RHO, RHO_L, W, Z = 2650.0, 1000.0, 0.02, 4.0


def _point(model="washino", volume="paper", cohesion="physical", angle=20.0, geometry="monolayer", bond=None):
    liquid = {"moisture": W, "model": model, "bridge_volume": volume, "coordination": Z,
              "surface_tension_n_m": 0.072, "contact_angle_deg": angle, "viscosity_pa_s": 0.001,
              "density_kg_m3": RHO_L, "cohesion": cohesion, "target_bond_number": bond, "transfer": "frozen",
              "min_separation_ratio": 1.01}
    grains = {"count": 100, "diameter_mean_m": 2 * R_MEAN, "diameter_std_m": 2.5e-5, "truncation_sigma": 2.0,
              "density_kg_m3": RHO}
    return {"liquid": liquid, "grains": grains, "shortcuts": {"geometry": geometry}}


def _intended(volume, r1, r2):
    """The module docstring's two mappings: paper 0.1 (V1 + V2); moisture w rho_s/rho_l (V1 + V2) / Z."""
    v = 4.0 / 3.0 * math.pi * (r1**3 + r2**3)
    return 0.1 * v if volume == "paper" else W * RHO / RHO_L * v / Z


def _model_volume(model, slc, f, r1, r2):
    if model == "washino":
        return cap.washino_bridge_volume_m3(r1, r2, slc, slc, f)
    return cap.easo_bridge_volume_m3(r1, r2, slc, slc)


def test_a_dry_point_has_no_block():
    p = _point()
    p["liquid"]["moisture"] = 0.0
    assert capillary_block(p) is None


@pytest.mark.parametrize("volume", ["paper", "moisture"])
def test_intended_volume_of_each_mapping(volume):
    p = _point(volume=volume)
    assert intended_bridge_volume_m3(p["liquid"], RHO, R_MIN, R_MAX) == pytest.approx(_intended(volume, R_MIN, R_MAX))


@pytest.mark.parametrize("volume", ["paper", "moisture"])
def test_washino_inputs_make_every_pair_exact(volume):
    b = capillary_block(_point("washino", volume))
    if volume == "paper":
        assert (b.liquid_content, b.lb_volume_fraction) == (0.1, 1.0)
    else:
        assert b.liquid_content == pytest.approx(W * RHO / RHO_L)
        assert b.lb_volume_fraction == pytest.approx(1.0 / Z)
    for r1, r2 in ((R_MIN, R_MAX), (R_MEAN, R_MEAN), (R_MAX, R_MAX)):
        v = _model_volume("washino", b.liquid_content, b.lb_volume_fraction, r1, r2)
        assert v == pytest.approx(_intended(volume, r1, r2), rel=1e-8)
    assert b.bridge_volume_mean_m3 == pytest.approx(_intended(volume, R_MEAN, R_MEAN), rel=1e-8)
    assert b.easo_volume_ratio_extreme is None


@pytest.mark.parametrize("volume", ["paper", "moisture"])
def test_easo_inputs_make_the_mean_pair_exact(volume):
    b = capillary_block(_point("easo", volume))
    assert b.lb_volume_fraction is None
    assert b.bridge_volume_mean_m3 == pytest.approx(_intended(volume, R_MEAN, R_MEAN), rel=1e-10)
    extreme = cap.easo_bridge_volume_m3(R_MIN, R_MAX, b.liquid_content, b.liquid_content)
    assert b.easo_volume_ratio_extreme == pytest.approx(extreme / _intended(volume, R_MIN, R_MAX), rel=1e-10)
    assert b.easo_volume_ratio_extreme != pytest.approx(1.0, rel=1e-3)  # unequal pairs do deviate


@pytest.mark.parametrize("model", ["washino", "easo"])
def test_reach_covers_every_pair_of_the_bed(model):
    """maxSeparationDistanceRatio = 1 + 1.05 max S_c/(Ri+Rj) over the bed's radii, and no more."""
    b = capillary_block(_point(model, "moisture"))
    alpha = math.radians(20.0)
    radii = np.linspace(R_MIN, R_MAX, 41)
    ratios = [cap.rupture_distance_m(_model_volume(model, b.liquid_content, b.lb_volume_fraction, r1, r2), alpha)
              / (r1 + r2) for r1 in radii for r2 in radii]
    assert b.rupture_distance_max_ratio == pytest.approx(max(ratios), rel=1e-9)
    assert b.max_separation_ratio == pytest.approx(1.0 + REACH_MARGIN * max(ratios), rel=1e-9)
    same = [cap.rupture_distance_m(_model_volume(model, b.liquid_content, b.lb_volume_fraction, r, r), alpha) / (2 * r)
            for r in (R_MIN, R_MAX)]
    assert all(s < b.rupture_distance_max_ratio for s in same)  # the unequal pair reaches farthest


@pytest.mark.parametrize("model", ["washino", "easo"])
def test_mean_pair_numbers_with_the_physical_surface_tension(model):
    b = capillary_block(_point(model, "paper", angle=20.0))
    alpha = math.radians(20.0)
    v = b.bridge_volume_mean_m3
    assert b.rupture_distance_mean_m == pytest.approx(cap.rupture_distance_m(v, alpha), rel=1e-12)
    assert b.rupture_distance_mean_m > cap.rupture_distance_m(v, 0.0)
    # washino's force just above contact (its separated branch), easo's at contact
    if model == "washino":
        force = cap.washino_force_N(R_MEAN, R_MEAN, 1e-9 * R_MEAN, v, 0.072, alpha)
        assert force > 1.5 * cap.washino_force_N(R_MEAN, R_MEAN, 0.0, v, 0.072, alpha)  # not the overlap branch
    else:
        force = cap.easo_force_N(R_MEAN, R_MEAN, 0.0, v, 0.072, alpha)
    assert b.contact_force_mean_n == pytest.approx(force, rel=1e-6)
    weight = physics.sphere_mass_kg(2 * R_MEAN, RHO) * physics.G_M_S2
    assert b.bond_number == pytest.approx(force / weight, rel=1e-6)
    assert b.surface_tension_n_m == b.physical_surface_tension_n_m == 0.072
    assert (b.model, b.contact_angle_deg, b.viscosity_pa_s, b.min_separation_ratio, b.transfer) == (
        model, 20.0, 0.001, 1.01, "frozen")
    assert b.contact_angle_input_deg == pytest.approx(math.degrees(math.sqrt(2 * alpha)))


@pytest.mark.parametrize("model", ["washino", "easo"])
@pytest.mark.parametrize("geometry", ["monolayer", "disks"])
def test_bond_number_cohesion_scales_the_surface_tension(model, geometry):
    b = capillary_block(_point(model, "moisture", cohesion="bond_number", bond=3.0, geometry=geometry))
    assert b.bond_number == pytest.approx(3.0, rel=1e-12)
    assert b.physical_surface_tension_n_m == 0.072
    weight = physics.grain_mass_kg(2 * R_MEAN, RHO, geometry) * physics.G_M_S2
    assert b.contact_force_mean_n == pytest.approx(3.0 * weight, rel=1e-12)
    physical = capillary_block(_point(model, "moisture", geometry=geometry))
    assert b.surface_tension_n_m == pytest.approx(0.072 * 3.0 / physical.bond_number, rel=1e-9)


def test_zero_contact_angle_is_entered_as_zero():
    b = capillary_block(_point(angle=0.0))
    assert b.contact_angle_input_deg == 0.0 and b.contact_angle_deg == 0.0


# ------------------------------------------------- tests written against the survivors of the second run


@pytest.mark.parametrize("model", ["washino", "easo"])
@pytest.mark.parametrize("volume", ["paper", "moisture"])
def test_the_reach_of_equal_grains_is_their_own_rupture_distance(model, volume):
    """With one grain size (std 0) every pair is the mean pair: the reach is 1 + 1.05 S_c / (2R), S_c of
    the bridge the mapping means for two grains of radius R."""
    point = _point(model, volume)
    point["grains"]["diameter_std_m"] = 0.0
    b = capillary_block(point)
    alpha = math.radians(20.0)
    s_c = cap.rupture_distance_m(_intended(volume, R_MEAN, R_MEAN), alpha)
    assert b.rupture_distance_max_ratio == pytest.approx(s_c / (2 * R_MEAN), rel=1e-9)
    assert b.max_separation_ratio == pytest.approx(1.0 + REACH_MARGIN * s_c / (2 * R_MEAN), rel=1e-9)
