"""The paper's linear contact law on disks as LIGGGHTS `hooke/stiffness` numbers, and what one spring per
atom-type pair costs a bed whose diameters are a Gaussian.

Dun et al. (2022) eq. 9 use a linear spring k_n = E min(R_i, R_j)/(R_i + R_j) per unit thickness (PFC 2D)
with a dashpot set from the restitution coefficient. LIGGGHTS' `hooke` derives its spring from E and the
pair's mass at a characteristic velocity instead (on unit-thickness disks 70 GPa gives 2.0e6 N/m for the
mean pair, the paper 3.5e10 N/m). `model hooke/stiffness` takes k_n, k_t, gamma_n and gamma_t per
atom-type pair: with one grain type, one spring stands for every pair. It is the mean pair's (every equal
pair's: E x 1 m / 2); `pair_error` says how far each pair of the size distribution is from its own
paper spring and restitution. SI units throughout; springs in N/m per metre of thickness.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy import stats

from . import physics

KT_OVER_KN = 1.0
"""k_t/k_n of the linear law's deck: hooke's own (LIGGGHTS `hooke` without ktToKnUser has k_t = k_n), so the
two laws differ only in the normal spring. The paper's k_t = k_n/(lambda nu) names an empirical lambda
(its ref. 41) without a value."""

SIZE_QUANTILES = 41
"""Diameters at this many mid-quantiles of the truncated Gaussian stand for the size distribution in
`pair_error`: every pair of them, each equally likely (two grains drawn independently)."""


class _Record:
    """A dataclass recorded in statepoints as a plain dict of its fields."""

    def as_record(self) -> dict[str, float]:
        return asdict(self)  # type: ignore[call-overload]


@dataclass(frozen=True)
class LinearSpring(_Record):
    """What `hooke/stiffness` takes for the one type pair: springs N/m, damping per unit mass 1/s
    (LIGGGHTS multiplies gamman and gammat by the pair's effective mass)."""

    kn_n_m: float
    kt_n_m: float
    gamman_per_s: float
    gammat_per_s: float


def paper_pair_kn_n_m(radius_a_m: Any, radius_b_m: Any, youngs_pa: float) -> Any:
    """The paper's spring of a pair (or of arrays of pairs): E min(R_i, R_j)/(R_i + R_j) x 1 m."""
    return youngs_pa * physics.DISK_THICKNESS_M * np.minimum(radius_a_m, radius_b_m) / np.add(radius_a_m, radius_b_m)


def damping_ratio(restitution: float) -> float:
    """zeta of the linear spring-dashpot whose restitution is e: -ln e / sqrt(ln^2 e + pi^2)."""
    return -math.log(restitution) / physics.damping_ratio_factor(restitution)


KT_OVER_KN_OF = {"equal": KT_OVER_KN, "two_sevenths": 2.0 / 7.0}
"""k_t/k_n of each material.tangential_stiffness: hooke's own, or its ktToKnUser's 2/7."""


def linear_spring(youngs_pa: float, mean_pair: physics.Pair, restitution: float,
                  tangential_stiffness: str = "equal", tangential_damping: str = "normal") -> LinearSpring:
    """The deck's spring at this E: the mean pair's k_n, and the damping `hooke` gives that pair,
    gamma_n = sqrt(4 meff k_n ln^2 e / (ln^2 e + pi^2)), entered per unit mass; gamma_t = gamma_n as
    `hooke` (tangential_damping normal), none (off), or the critical 2 sqrt(meff k_t) of the paper's
    formulas (critical), also per unit mass."""
    kn = physics.normal_stiffness_n_m(mean_pair, youngs_pa, 0.0, 0.0, "linear_paper")
    kt = KT_OVER_KN_OF[tangential_stiffness] * kn
    gamma = 2.0 * damping_ratio(restitution) * math.sqrt(kn / mean_pair.meff_kg)
    gamma_t = {"normal": gamma, "off": 0.0, "critical": 2.0 * math.sqrt(kt / mean_pair.meff_kg)}[tangential_damping]
    return LinearSpring(kn_n_m=kn, kt_n_m=kt, gamman_per_s=gamma, gammat_per_s=gamma_t)


def pair_restitution(pair: physics.Pair, spring: LinearSpring) -> float:
    """The normal restitution the deck's one spring and damping give this pair: zeta = meff gamma_n /
    (2 sqrt(meff k_n)), e = exp(-pi zeta / sqrt(1 - zeta^2)); 0 when overdamped."""
    zeta = spring.gamman_per_s * math.sqrt(pair.meff_kg / spring.kn_n_m) / 2.0
    return 0.0 if zeta >= 1.0 else math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))


def size_quantiles_m(mean_m: float, std_m: float, sigma: float, n: int = SIZE_QUANTILES) -> np.ndarray:
    """Diameters at n mid-quantiles of N(mean, std) truncated at +- sigma std (campaign/bedgen.py's draw)."""
    return mean_m + std_m * stats.truncnorm.ppf((np.arange(n) + 0.5) / n, -sigma, sigma)


@dataclass(frozen=True)
class PairError(_Record):
    """One spring and damping for every pair, against each pair's own paper spring (k_n = E min/sum)
    and the set restitution, over the pairs of the size distribution."""

    kn_used_n_m: float
    kn_pair_mean_n_m: float
    kn_pair_min_n_m: float
    kn_rel_error_mean: float
    kn_rel_error_max: float
    restitution_pair_min: float
    restitution_pair_max: float


def pair_error(diameters_m: np.ndarray, density_kg_m3: float, youngs_pa: float, restitution: float,
               mean_diameter_m: float) -> PairError:
    """Over every pair of these diameters (each equally likely): `pairs_error`."""
    a, b = np.meshgrid(np.asarray(diameters_m) / 2.0, np.asarray(diameters_m) / 2.0)
    return pairs_error(a.ravel(), b.ravel(), density_kg_m3, youngs_pa, restitution, mean_diameter_m)


def pairs_error(radii_a_m: np.ndarray, radii_b_m: np.ndarray, density_kg_m3: float, youngs_pa: float,
                restitution: float, mean_diameter_m: float) -> PairError:
    """Over these pairs (a bed's contacts, say): the paper's k_n of each pair against the one used
    (|k_used/k_pair - 1|, mean and largest), and the restitution the one damping gives each pair."""
    a, b = np.asarray(radii_a_m, float), np.asarray(radii_b_m, float)
    mean_pair = physics.Pair(mean_diameter_m / 2, mean_diameter_m / 2, density_kg_m3, "disks")
    spring = linear_spring(youngs_pa, mean_pair, restitution)
    k_pair = paper_pair_kn_n_m(a, b, youngs_pa)
    rel = np.abs(spring.kn_n_m / k_pair - 1.0)
    e = [pair_restitution(physics.Pair(ra, rb, density_kg_m3, "disks"), spring)
         for ra, rb in zip(a, b)]
    return PairError(kn_used_n_m=spring.kn_n_m, kn_pair_mean_n_m=float(k_pair.mean()),
                     kn_pair_min_n_m=float(k_pair.min()), kn_rel_error_mean=float(rel.mean()),
                     kn_rel_error_max=float(rel.max()), restitution_pair_min=float(min(e)),
                     restitution_pair_max=float(max(e)))


def spring_text(num: Any) -> str:
    """One line on a point's normal spring for `campaign validate` and `run --dry-run` (num: its
    derive.DerivedNumerics): the law, k_n of the mean pair, its fraction of the paper's, and for the
    linear law what its one spring costs the size distribution's pairs."""
    law, kn = num.contact_law, num.kn_mean_pair_n_m
    text = f"contact law {law}, k_n {kn:.3g} N/m for the mean pair"
    fraction = getattr(num, "paper_kn_fraction", None)
    if fraction is not None:
        text += f" ({fraction:.3g} of the paper's k_n)"
    err = getattr(num, "pair_error", None)
    if err:
        text += (f"; one k_n for every pair: |k_n/k_pair - 1| mean {err['kn_rel_error_mean']:.3g}, largest "
                 f"{err['kn_rel_error_max']:.3g}, pair restitution {err['restitution_pair_min']:.3g}-"
                 f"{err['restitution_pair_max']:.3g} over the size distribution's pairs")
    return text
