"""The jump of LIGGGHTS' washino capillary force at contact, and the loads that it traps.

washino/capillary/viscous has two branches (src/cohesion_model_washino_capillary_viscous.h): while the
grains overlap it pulls 2 pi rEff gamma cos(theta) (1 - d sqrt(pi rEff / (2 Vb))), Rabinovich's
contact form without his filling-angle term; once apart, 2 pi rEff gamma [cos(theta) / (1 + d / (2 d_sp))
+ sin(b) sin(b + theta)], which keeps it. As d -> 0+ the filling angle b tends to
(2 Vb / pi)^(1/4) / rEff^(3/4), 1.44 rad for the paper's bridge of two mean grains, so the pull just
apart is about twice the pull while touching.

A contact whose separating load (the other forces on the pair, along the line of centres) lies between
the two pulls has no resting state: touching, the load wins and opens it; just apart, the bridge wins
and closes it. Measured on the Debian binary (docs/notebook/2026-12-24-washino.md): such a pair oscillates
across contact within +-3 nm at up to 1e-3 m/s whatever the time step, restitution or viscosity, and
each opening resets its tangential spring, so the contact holds almost no friction. A load below the
band comes to rest; one above it opens the pair. This module gives the band, so a test or a study can
pick loads in and out of it.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from .capillary import washino_force_N

JUST_APART_RATIO = 1e-9
"""The gap at which the separated branch is read, as a fraction of rEff: far below any gap a time step
resolves, so the pull read there is the branch's limit at contact."""


class ContactJump(NamedTuple):
    """washino's pull at contact from both sides, N."""

    touching_n: float
    """the overlapping branch at zero overlap, N"""
    apart_n: float
    """the separated branch just apart, N"""

    def traps(self, separating_load_n: float) -> bool:
        """Whether a pair under this separating load (N, positive pulls the grains apart) can neither
        rest touching nor open: the load lies strictly between the two pulls."""
        low, high = sorted(self)
        return low < separating_load_n < high


def contact_jump(r1_m: float, r2_m: float, volume_m3: float, gamma_n_m: float,
                 alpha_rad: float = 0.0) -> ContactJump:
    """washino's pull on a pair of radii r1_m, r2_m (m) with a bridge of volume_m3 (m^3), surface tension
    gamma_n_m (N/m) and effective contact angle alpha_rad (rad), on both sides of contact, N."""
    r_eff = r1_m * r2_m / (r1_m + r2_m)
    touching = float(washino_force_N(r1_m, r2_m, 0.0, volume_m3, gamma_n_m, alpha_rad))
    apart = float(washino_force_N(r1_m, r2_m, JUST_APART_RATIO * r_eff, volume_m3, gamma_n_m, alpha_rad))
    return ContactJump(touching, apart)


def limit_filling_angle_rad(r1_m: float, r2_m: float, volume_m3: float) -> float:
    """The separated branch's filling angle as the gap closes, rad: (2 V / pi)^(1/4) / rEff^(3/4)."""
    r_eff = r1_m * r2_m / (r1_m + r2_m)
    return (2.0 * volume_m3 / math.pi) ** 0.25 / r_eff ** 0.75
