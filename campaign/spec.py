"""The sweep schema: what a sweep file may say, validated as a whole before anything runs.

Every numeric setting is an *axis*: a single number or a non-empty list of numbers. Lists become axes
of the run matrix (their Cartesian product); `extra_cases` adds explicit points on top. Enumerations
(policies, definitions) are single choices here and may be changed per extra case. All numbers are
SI; the unit is in each field name. Only these typed numbers and enumerations ever reach a deck.
"""

from __future__ import annotations

import itertools
import math
import re
import reprlib
from pathlib import Path
from typing import Annotated, Any, ClassVar, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)

from analysis.definitions import DEFINITIONS, SPEED_DEFINITIONS
from analysis.plane import DEFAULT_GEOMETRY, GEOMETRIES

from .errors import SpecError
from .roles import NOT_BASE_BED, NOT_BED, NOT_RUN, RUNG, RUNG_RESTRICTABLE, SLEEP_ONLY, WET_ONLY, roles
from .sweepfile import read_sweep_file, read_yaml  # noqa: F401  (read_yaml: the tests' loader)

__all__ = ["SpecError", "Sweep", "load_sweep", "parse_sweep"]


def _as_list(value: Any) -> Any:
    """Let an axis be written as one number or as a list of numbers."""
    if isinstance(value, (list, tuple)):
        return list(value)
    return [value]


def quoted(value: Any, limit: int = 60) -> str:
    """A value as an error message may quote it: never longer than `limit` characters."""
    short = reprlib.Repr()
    short.maxlevel, short.maxlist, short.maxdict, short.maxstring, short.maxother = 2, 4, 4, limit, limit
    text = short.repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


def _strict_number(value: Any) -> Any:
    """Refuse booleans and strings where a number is meant ("5" is not 5 m/s)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"expected a number, got {quoted(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"expected a finite number, got {quoted(value)}")
    return value


def _strict_int(value: Any) -> Any:
    if isinstance(value, bool) or not isinstance(value, int):
        if isinstance(value, float) and value.is_integer():
            return int(value)
        raise ValueError(f"expected a whole number, got {quoted(value)}")
    return value


Num = Annotated[float, BeforeValidator(_strict_number)]
Whole = Annotated[int, BeforeValidator(_strict_int)]


def axis(elem: Any, **bounds: float) -> Any:
    """An axis of numbers obeying `bounds` (pydantic's gt/ge/lt/le) on every element."""
    return Annotated[
        list[Annotated[elem, Field(**bounds)]], BeforeValidator(_as_list), Field(min_length=1)
    ]


class Section(BaseModel):
    """Base of every schema block: unknown keys are errors, and models are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True, validate_default=True)
    section_roles: ClassVar[tuple[str, ...]] = ()
    """Roles (campaign/roles.py) every field of the section has, besides its own."""


class Grains(Section):
    """The bed's grains: spheres with a truncated Gaussian distribution of diameters (paper Fig. 3)."""

    count: axis(Whole, ge=2, le=1_000_000) = Field(
        description="number of bed grains (at most a million: one run's memory and a day of LIGGGHTS)")
    diameter_mean_m: axis(Num, ge=1.0e-6, le=0.1) = Field(
        description="mean diameter <d>, m (1 um to 10 cm: below a micrometre a grain is a powder ruled by "
        "van der Waals forces, and its mass underflows the contact arithmetic)")
    diameter_std_m: axis(Num, ge=0) = Field(description="standard deviation of the diameter, m")
    truncation_sigma: axis(Num, gt=0, le=5) = Field(
        2.0, description="diameters are drawn within mean +- this many standard deviations"
    )
    density_kg_m3: axis(Num, ge=100, le=25_000) = Field(
        2650.0, description="grain density, kg/m3 (100 to 25000: from cork to osmium)")


class Material(Section):
    """Contact parameters of the linear spring-dashpot (LIGGGHTS `hooke`) model."""

    youngs_modulus_pa: axis(Num, gt=0, le=1.0e12) = Field(
        7.0e10,
        description="the physical Young's modulus, Pa (what the stiffness policy starts from); at most 1e12 "
        "Pa, about diamond's: no sand grain is stiffer",
    )
    poissons_ratio: axis(Num, gt=0, lt=0.5) = Field(0.3, description="Poisson's ratio")
    friction_coefficient: axis(Num, ge=0, le=10) = Field(0.3, description="Coulomb friction mu")
    restitution_coefficient: axis(Num, gt=0, le=1) = Field(
        0.9, description="normal restitution of a binary collision (sets the dashpot)"
    )
    tangential_stiffness: Literal["equal", "two_sevenths"] = Field(
        "equal",
        description="k_t/k_n: equal, LIGGGHTS hooke's own k_t = k_n; two_sevenths, k_t = 2/7 k_n (hooke's "
        "ktToKnUser on; on the linear law, the deck's k_t), the ratio at which a sphere's tangential and "
        "normal contact oscillations share one period. The paper's k_t = k_n/(lambda nu) names an empirical "
        "lambda without a value",
    )
    tangential_damping: Literal["normal", "off", "critical"] = Field(
        "normal",
        description="the tangential dashpot: normal, gamma_t = gamma_n (hooke's default, a damping ratio of "
        "0.034 at e = 0.9); off, none (hooke's tangential_damping off); critical, gamma_t = 2 sqrt(m_eff k_t), "
        "the paper's formulas, about 30 times hooke's at e = 0.9: numerics.contact_law linear_paper only "
        "(hooke derives gamma_t from e and cannot be given one)",
    )


LOOSE_PACKING_VERSIONS = (1,)
"""The loose-packing generators campaign/bedgen.py has (bed.loose_packing_version)."""

BED_PREPARATIONS = ("drop", "deposit")
COOLING_DRAGS = ("all", "in_contact", "in_contact_or_rising")
"""bed.cooling_drag: the grains the base bed's cooling drag acts on (templates/partials/cooling_drag.j2)."""
"""How a base bed is made: dropped from its loose packing, or deposited grain by grain (bed.preparation)."""

REST_MEASURES = ("speed", "mean_speed")
"""What a wet bed's settling checks compare with the rest speed (bed.wet_rest_measure): each grain's speed
at the check, or its mean speed over the check's interval (displacement / interval)."""

ID_NEUTRAL_VALUES = {("bed", "loose_packing_version"): 1, ("bed", "preparation"): "drop",
                     ("shortcuts", "sleepers_spin"): "kept"}
"""Settings whose run ids leave out this value rather than their default: the value every workspace's
ids were made with before the setting existed, which a later default must not take over."""


class Bed(Section):
    """The settled bed: a periodic strip of grains dropped and cooled until at rest."""

    length_diameters: axis(Num, gt=2) = Field(100.0, description="periodic length in x, in <d>")
    count: Whole = Field(1, ge=1, description="distinct settled beds; repeat r uses bed r mod count",
                         json_schema_extra=roles(NOT_BED))
    settle_velocity_m_s: axis(Num, gt=0) = Field(
        1.0e-5, description="settling ends when every grain is slower than this, m/s",
        json_schema_extra=roles(RUNG),
    )
    relax_velocity_m_s: axis(Num, gt=0) | None = Field(
        None,
        description="shortcut: a bed made from a parent bed (brought to the impact's stiffness, or wetted) "
        "is relaxed until every grain is slower than this, m/s, instead of settle_velocity_m_s; the dropped "
        "base bed still settles to settle_velocity_m_s. A relaxation's last stretch is one or a few grains "
        "creeping at 1e-5 to 1e-3 m/s, slower than impacts put grains to sleep "
        "(shortcuts.sleep_speed_m_s). null: settle_velocity_m_s",
        json_schema_extra=roles(NOT_BASE_BED, RUNG),
    )
    wet_relax_velocity_m_s: axis(Num, gt=0) | None = Field(
        None,
        description="shortcut: on a wet bed made from its dry parent (wet_preparation relax_dry), the speed "
        "below which the wetting relaxation ends, m/s, instead of relax_velocity_m_s; the dry beds keep "
        "theirs. null: relax_velocity_m_s",
        json_schema_extra=roles(WET_ONLY, RUNG),
    )
    settle_max_time_s: axis(Num, gt=0) = Field(
        2.0, description="simulated time after which an unsettled bed is a failed run, s"
    )
    cooling_time_s: axis(Num, gt=0) = Field(
        2.0e-3,
        description="relaxation time of the viscous 'grain cooling' drag applied while settling, s",
        json_schema_extra=roles(RUNG),
    )
    cooling_drag: Literal[COOLING_DRAGS] = Field(
        "all",
        description="shortcut: the grains the base bed's cooling drag (cooling_time_s) acts on. all: every grain "
        "(fix viscous); in_contact: only a grain within the deck's neighbour skin of another grain or of the floor "
        "(compute contact/atom skin, the drag by fix addforce), so a grain thrown off the bed falls at g and lands "
        "before it is cooled; in_contact_or_rising: also a grain moving up, so a bounced grain is stopped on its "
        "way up. The drag is the same force per grain in each, gamma = m(<d>)/cooling_time_s times its velocity "
        "(a grain of the mean diameter relaxes in cooling_time_s, one of mass m in cooling_time_s m/m(<d>)). Under "
        "all, a small grain flying above the bed sinks at m g/gamma (0.014-0.018 m/s on dun2022) and held 2 of 5 "
        "dun2022 base beds above settle_velocity_m_s for 27-31k steps. Measured on dun2022 seeds paired with the "
        "current beds (docs/notebook (beds in seconds)): in_contact_or_rising with drop_time_factor "
        "1.0 took 18% fewer steps per base bed (n=4) but no less CPU (the mask costs 31% more per cooling step), "
        "its relaxations were longer on 2 of 4 seeds, and N_ej over V_in 1, 4, 7 m/s fell by 22% [0.6%, 43%] "
        "(24 pairs); so all stays the default. The relaxations from a parent bed keep "
        "their drag on every grain (relax_cooling_time_s). ids leave out all, the drag of every bed made before "
        "this setting existed",
        json_schema_extra=roles(RUNG),
    )
    cooling_sleep_speed_m_s: axis(Num, gt=0, le=1) | None = Field(
        None,
        description="shortcut: during the base bed's cooling (after the drop, or on the deposit), at every check "
        "each grain slower than this (m/s) that touches another is held still: velocity and spin zeroed, not "
        "integrated, no contacts with other sleepers, so the few grains still moving cost LIGGGHTS their own "
        "work, not the bed's. Once every grain still awake is below settle_velocity_m_s, all are woken and "
        "cooled again under a drag ten times the cooling's (relaxation time cooling_time_s/10) until every grain is below "
        "settle_velocity_m_s with all of them integrated, then the quiet check: the bed is at rest by the same "
        "test as without sleepers. Waking costs a few checks: LIGGGHTS drops the tangential springs of the "
        "pairs it stopped computing, as a relaxation from a parent's data file does for all of them. "
        "null: every grain is integrated throughout",
        json_schema_extra=roles(RUNG),
    )
    drop_height_diameters: axis(Num, ge=0) = Field(
        2.0, description="gap between the floor and the lowest grain at the start of the drop, in <d>",
        json_schema_extra=roles(RUNG),
    )
    drop_time_factor: axis(Num, ge=0.5, le=10) = Field(
        2.0,
        description="the free drop lasts this many free-fall times of the loose packing's top (s per s); "
        "then the cooling drag takes over. The column has landed well before 1 (its kinetic energy is "
        "below 1% of its peak at 0.6 on a 5000-grain bed); what is left moving then are surface grains "
        "rolling, which the drag stops sooner than a longer drop would",
        json_schema_extra=roles(RUNG),
    )
    settle_youngs_modulus_pa: axis(Num, ge=5.0e6, le=1.0e12) | None = Field(
        None,
        description="shortcut: E at which the loose packing is dropped and cooled, Pa; the settled bed is "
        "then relaxed in stiffness stages (x10 each) to the impact's E. A soft settle is cheap, and every "
        "stiffness then starts from the same packing, so runs that differ in E are paired on the same "
        "grains; null: settle at the impact's E",
        json_schema_extra=roles(RUNG),
    )
    settle_characteristic_velocity_m_s: axis(Num, ge=0.01, le=1000) | None = Field(
        None,
        description="shortcut, with settle_youngs_modulus_pa: the characteristic velocity of the base bed's "
        "hooke spring (the Hertz-equivalent one at this speed), m/s. The drop's grains land at under 1 m/s, "
        "so a spring sized for the largest V_in is stiffer than the drop needs, and the time step of the "
        "drop and the cooling scales as v^(-1/5); the relaxation brings the bed to the impact's spring. "
        "Measured on the dun2022 beds at 1 m/s (docs/guide/modelling_choices.md, 'Base bed spring'): base beds 10-22% cheaper, the "
        "packing 1-3% denser; not used there. null: the impact's (numerics.characteristic_velocity_m_s)",
        json_schema_extra=roles(RUNG),
    )
    settle_timestep_fraction: axis(Num, ge=0.001, le=0.25) = Field(
        0.1,
        description="time step of every bed-preparation stage (drop, cooling, stiffness and wet relaxation) "
        "as a fraction of its smallest contact time; apart from the impact's own, so impacts that differ "
        "only in numerics.timestep_fraction share their beds",
        json_schema_extra=roles(RUNG),
    )
    relax_timestep_fraction: axis(Num, ge=0.001, le=0.25) | None = Field(
        None,
        description="shortcut: time step of a relaxation from a parent bed (the stiffness stages and the "
        "wetting) as a fraction of its smallest contact time; the dropped base bed keeps "
        "settle_timestep_fraction. A relaxation starts from a bed at rest and its grains move by less than "
        "an overlap, so the chaotic drop that made the bed is not redone at the larger step. "
        "null: settle_timestep_fraction",
        json_schema_extra=roles(NOT_BASE_BED, RUNG),
    )
    relax_cooling_time_s: axis(Num, gt=0) = Field(
        5.0e-4,
        description="relaxation time of the viscous drag while a settled bed is relaxed to a new stiffness "
        "or wetted, s: the grains only have to shed the energy of changed overlaps, not a drop",
        json_schema_extra=roles(NOT_BASE_BED, RUNG),
    )
    wet_preparation: Literal["relax_dry", "drop_wet"] = Field(
        "relax_dry",
        description="relax_dry: a wet bed is the dry bed of the same seed, wetted and cooled again under "
        "cohesion (same packing at every w, so moisture is compared on the same grains); drop_wet: "
        "the loose packing is dropped and settled wet",
        json_schema_extra=roles(WET_ONLY),
    )
    wet_rest_measure: Literal[REST_MEASURES] = Field(
        "speed",
        description="what a wet bed's settling checks hold below the rest speed (wet_relax_velocity_m_s, "
        "relax_velocity_m_s or settle_velocity_m_s), m/s: speed, every grain's speed at the check's last step; "
        "mean_speed, every grain's displacement over the check's interval (bed.relax_cooling_time_s or "
        "cooling_time_s, at most 1 ms) divided by that interval. washino's capillary force jumps at contact "
        "(about x2 for the paper's bridge volume: its touching branch leaves out the filling-angle term), "
        "and a contact whose separating load falls between the two branches never comes to rest: it "
        "oscillates across contact within +-3 nm at up to 1e-3 m/s, whatever the time step "
        "(docs/guide/wet_rest.md), so speed never passes where mean_speed does. The dry beds "
        "keep speed",
        json_schema_extra=roles(WET_ONLY),
    )
    loose_packing_version: Literal[LOOSE_PACKING_VERSIONS] = Field(
        1,
        description="which version of the generator draws the seeded grains a base bed starts from: the loose "
        "packing it drops from (campaign/bedgen.py: 1, rows of grains with random gaps), or, with preparation "
        "deposit, the deposition (campaign/deposit.py: 1, Visscher-Bolsterli in the plane). A changed "
        "generator is a new version, never a change of 1, so a bed id always means the same grains "
        "(tests/campaign/test_bedgen.py and test_deposit.py pin version 1's grains); ids leave out version 1, "
        "the generator of every bed made before this setting existed",
    )
    preparation: Literal[BED_PREPARATIONS] = Field(
        "drop",
        description="how a base bed is made: drop, its loose packing falls onto the floor and is cooled by the "
        "drag until at rest (drop_height_diameters, drop_time_factor, cooling_time_s); deposit, "
        "the same seeded diameters are placed one at a time by a geometric deposition (each falls at a seeded "
        "x and rolls to its first resting place on two grains below, or the floor), then the binary relaxes "
        "the packing under gravity with the cooling drag and the quiet stage, without a drop "
        "(drop_height_diameters and drop_time_factor unused). Measured on 10 dun2022 beds per method (docs/notebook, "
        "bed preparation): deposited beds are looser (porosity +0.017) and 2.7x as rough at the surface, no "
        "splash number shown to differ, at no lower CPU per bed chain; so drop stays the default. "
        "A bed made from a parent bed (wetted, or "
        "brought to another stiffness) is made from that bed, so it inherits its parent's preparation. "
        "ids leave out drop, the preparation of every bed made before this setting existed; deposit keys "
        "new beds",
    )


ADAPTIVE_OBSERVABLES = ("e_r", "n_ej", "v_ej", "energy_ratio")
"""The per-impact numbers an adaptive rule may watch: the paper's (analysis.tables.OBSERVABLES)."""


class AdaptiveRule(Section):
    """Impact points added round by round under a group-sequential rule fixed before the first run: a
    case stops once the repeated 95% interval (O'Brien-Fleming-type alpha spending) of every watched
    observable's mean is within `target_relative_half_width` of it, or at `max_points`."""

    max_points: Whole = Field(ge=2, le=100_000, description="the most impact points a case may get")
    rounds: Whole = Field(ge=1, le=50, description="looks at the data: round k brings a case to "
                          "ceil(max_points k / rounds) points, each round's new points on new beds")
    target_relative_half_width: Num = Field(
        0.1, gt=0, lt=1, description="stop a case when every watched interval's half-width is at most this "
        "fraction of its mean (dimensionless)")
    observables: list[Literal[ADAPTIVE_OBSERVABLES]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: ["n_ej", "e_r"], min_length=1,
        description="the per-impact numbers whose intervals decide when a case stops: e_r, n_ej, v_ej, energy_ratio")
    alpha: Num = Field(0.05, gt=0, lt=0.5, description="two-sided error spent over all looks (dimensionless)")
    stop_on: Literal["precision", "verdicts"] = Field(
        "precision", description="precision: each case stops on its own once every watched observable's "
        "repeated interval is within target_relative_half_width of its mean; verdicts: every case goes on "
        "until each watched claim of the paper (`claims`) is decided (reproduced or contradicted) in the "
        "claims table read at the round's repeated-interval coverage, or max_points")
    claims: list[str] | None = Field(
        None, min_length=1, description="with stop_on verdicts: the ids of analysis.claims' rows (the "
        "claim column of tables/claims.csv) the campaign waits for; null: every row that a campaign can "
        "decide (the visual statements left out)")

    @model_validator(mode="after")
    def _rounds_fit(self) -> AdaptiveRule:
        if self.rounds > self.max_points:
            raise ValueError(f"rounds ({self.rounds}) must not exceed max_points ({self.max_points}): "
                             "every round adds at least one point")
        if self.claims is not None:
            from analysis.claims import CLAIMS

            known = [c.id for c in CLAIMS]
            unknown = [c for c in self.claims if c not in known]
            if unknown:
                raise ValueError(f"claims {unknown} are not claim ids; allowed: {', '.join(known)}")
            if self.stop_on != "verdicts":
                raise ValueError("claims is read only with stop_on: verdicts")
        return self


class AdaptiveRepeats(Section):
    """`repeats: {adaptive: {...}}`: the number of impact points per case is decided by the data."""

    adaptive: AdaptiveRule


REPEATS_COUNT, REPEATS_ADAPTIVE = "fixed-count", "adaptive-rule"
UNION_TAGS = {REPEATS_COUNT, REPEATS_ADAPTIVE}
"""The tags of `impact.repeats`' two forms: pydantic puts them in an error's location, the messages leave
them out (the user wrote `impact.repeats`, not a tag)."""


def _repeats_kind(value: Any) -> str:
    """A mapping is an adaptive rule, anything else a count: one form's errors, never both forms'."""
    return REPEATS_ADAPTIVE if isinstance(value, (dict, AdaptiveRepeats)) else REPEATS_COUNT


class Impact(Section):
    """The incident grain: launched above the surface at an angle, tracked until t_end."""

    section_roles: ClassVar[tuple[str, ...]] = (NOT_BED,)

    incident_velocity_m_s: axis(Num, ge=0.01, le=100) = Field(
        description="launch speed V_in, m/s; at least 0.01, the slowest characteristic velocity a spring takes "
        "(the largest V_in is the spring's own unless numerics.characteristic_velocity_m_s is given)",
        json_schema_extra=roles(RUNG_RESTRICTABLE),
    )
    incident_angle_deg: axis(Num, gt=0, lt=90) = Field(
        11.5, description="launch angle below the horizontal, degrees"
    )
    launch_height_diameters: axis(Num, gt=0) = Field(
        10.0, description="height of the incident grain's centre above the local surface, in <d>"
    )
    incident_diameter_m: axis(Num, gt=0) | None = Field(
        None, description="incident grain diameter, m; null means the mean diameter"
    )
    t_end_s: axis(Num, gt=0) = Field(0.05, description="simulated time after launch, s")
    repeats: Annotated[
        Annotated[Annotated[int, Field(ge=1), BeforeValidator(_strict_int)], Tag(REPEATS_COUNT)]
        | Annotated[AdaptiveRepeats, Tag(REPEATS_ADAPTIVE)],
        Discriminator(_repeats_kind),
    ] = Field(
        description="impacts per case, each at a seeded impact point; or {adaptive: {...}}: points added round "
        "by round on new beds until each case's interval is precise enough (analysis/sequential.py)",
        json_schema_extra=roles(NOT_RUN, RUNG_RESTRICTABLE))
    target_window_diameters: axis(Num, ge=0) = Field(
        20.0, description="impact points are uniform within this window around the bed centre, in <d>"
    )


class Liquid(Section):
    """The pore liquid (water) that forms bridges between grains; w = 0 is a dry bed.

    Defaults are the paper's liquid (Section 2.3): gamma 0.025 N/m, contact angle 0, viscosity
    10 mPa s, density 1000 kg/m3. For w = 0 none of this reaches a deck (no cohesion model at all).
    """

    moisture: axis(Num, ge=0, le=0.3) = Field(
        0.0, description="mass moisture content w, kg water per kg sand",
        json_schema_extra=roles(RUNG_RESTRICTABLE),
    )
    model: Literal["easo", "washino"] = Field(
        "easo",
        description="LIGGGHTS capillary law: easo (Soulie 2006 fit, bridge forms on contact) or washino "
        "(Rabinovich 2005 variant, bridge forms on approach within S_c)",
    )
    bridge_volume: Literal["paper", "moisture"] = Field(
        "moisture",
        description="paper: V = 0.4/3 pi (R1^3 + R2^3) for every wet case, whatever w; moisture: each "
        "grain's liquid w rho_s/rho_l V_grain shared among `coordination` bridges",
    )
    coordination: axis(Num, gt=0, le=12) = Field(
        4.0, description="bridges that share one grain's liquid in the moisture mapping"
    )
    surface_tension_n_m: axis(Num, gt=0, le=1.0) = Field(0.025, description="liquid surface tension gamma, N/m")
    contact_angle_deg: axis(Num, ge=0, lt=90) = Field(0.0, description="solid-liquid contact angle, degrees")
    viscosity_pa_s: axis(Num, ge=0, le=1.0e3) = Field(
        0.01, description="liquid dynamic viscosity, Pa s; 0: bridges without a viscous force (capillary only)"
    )
    viscosity_scaling: Literal["none", "with_surface_tension"] = Field(
        "none",
        description="none: the viscosity as given; with_surface_tension: the viscosity is scaled by the "
        "same factor as the surface tension (cohesion: bond_number), so the capillary number eta v / gamma "
        "of every Bond number is the physical liquid's",
    )
    density_kg_m3: axis(Num, gt=0, le=25000) = Field(1000.0, description="liquid density, kg/m3")
    cohesion: Literal["physical", "bond_number"] = Field(
        "physical",
        description="physical: the surface tension as given; bond_number: the surface tension is scaled "
        "so that the bridge force at contact of two mean grains is target_bond_number grain weights",
    )
    target_bond_number: axis(Num, gt=0, le=1.0e6) | None = Field(
        None, description="bridge force at contact over a mean grain's weight, for cohesion: bond_number"
    )
    transfer: Literal["frozen", "free"] = Field(
        "frozen",
        description="frozen: each grain keeps its liquid (fix_modify liquidtransfer integrate stop); free: "
        "LIGGGHTS moves liquid when bridges break",
    )
    min_separation_ratio: axis(Num, ge=0.01, le=2) = Field(
        1.01,
        description="LIGGGHTS minSeparationDistanceRatio: the viscous force 6 pi eta rEff v / max(ratio, gap/rEff) "
        "is capped below this gap/rEff (1.01: about Stokes drag, no lubrication rise; 0.01: lubrication up to "
        "100x Stokes, whose stiffer drag `campaign validate` checks against the time step)",
    )

    @model_validator(mode="after")
    def _bond_target(self) -> Liquid:
        if self.cohesion == "bond_number" and self.target_bond_number is None:
            raise ValueError("liquid.target_bond_number: required when liquid.cohesion is 'bond_number' (a number > 0)")
        if self.viscosity_scaling == "with_surface_tension" and self.cohesion != "bond_number":
            raise ValueError("liquid.viscosity_scaling: with_surface_tension scales the viscosity with the surface "
                             "tension that cohesion: bond_number scales; with cohesion: physical nothing is scaled "
                             "(allowed: none, or set cohesion: bond_number)")
        return self


class Numerics(Section):
    """Integration and stiffness settings: the price/accuracy knobs, recorded with every run."""

    section_roles: ClassVar[tuple[str, ...]] = (RUNG,)

    stiffness_policy: Literal["paper", "reduced", "max_overlap"] = Field(
        "max_overlap",
        description="paper: the physical E; reduced: reduced_youngs_modulus_pa; "
        "max_overlap: the E at which the largest-V_in impact on a mean grain overlaps "
        "max_overlap_fraction of <d>",
    )
    contact_law: Literal["hooke", "linear_paper"] = Field(
        "hooke",
        description="hooke: LIGGGHTS' `hooke`, the Hertz-equivalent spring of each pair at "
        "characteristic_velocity_m_s (on unit-thickness disks 70 GPa gives 2.0e6 N/m for the mean pair); "
        "linear_paper: the paper's linear law k_n = E min(R_i,R_j)/(R_i+R_j) per metre of thickness (3.5e10 "
        "N/m at 70 GPa), through `hooke/stiffness` with the mean pair's k_n, k_t = k_n and hooke's damping "
        "of the mean pair for every pair (the pairs' error is in each statepoint's numerics); disks only. "
        "The E it is taken at is the stiffness policy's, so reduced_youngs_modulus_pa / E is the fraction "
        "of the paper's k_n",
    )
    reduced_youngs_modulus_pa: axis(Num, ge=5.0e6, le=1.0e12) | None = Field(
        None, description="E used when stiffness_policy is reduced, Pa (LIGGGHTS' floor is 5e6)"
    )
    max_overlap_fraction: axis(Num, ge=0.001, le=0.2) = Field(
        0.05, description="target largest overlap over <d> for stiffness_policy max_overlap (0.001: E already past the schema's 1e12 Pa)"
    )
    characteristic_velocity_m_s: axis(Num, ge=0.01, le=1000) | None = Field(
        None, description="LIGGGHTS hooke characteristicVelocity, m/s; null: the sweep's largest V_in"
    )
    timestep_fraction: axis(Num, ge=0.001) = Field(
        0.1, description="time step as a fraction of the smallest pair's contact time",
        json_schema_extra=roles(NOT_BED),
    )
    neighbor_skin_diameters: axis(Num, gt=0, le=2) = Field(
        0.2, description="neighbour-list skin, in <d>",
        json_schema_extra=roles(NOT_BED),
    )


class Output(Section):
    """How often the impact writes what the analysis needs."""

    section_roles: ClassVar[tuple[str, ...]] = (NOT_BED, RUNG)

    full_dump_interval_s: axis(Num, gt=0) = Field(
        5.0e-3, description="interval of snapshots of every grain, s"
    )
    motion_dump_interval_s: axis(Num, gt=0) = Field(
        1.0e-4, description="interval of snapshots of moving grains (ejecta, incident grain), s"
    )
    motion_threshold_m_s: axis(Num, gt=0) = Field(
        0.01, description="a grain is 'moving' (in the motion dump) above this speed, m/s"
    )
    pair_dump_interval_s: axis(Num, gt=0) | None = Field(
        0.025,
        description="interval of the per-contact force dumps (compression and tension chains), s; "
        "null: none",
    )


def _definition(name: str) -> Any:
    """A field of the analysis block, its default and meaning from analysis/definitions.py."""
    default, meaning = DEFINITIONS[name]
    return Field(default, description=meaning)


class Analysis(Section):
    """Definitions of the splash observables (analysis/splash.py); defaults and meanings are
    analysis/definitions.py's."""

    section_roles: ClassVar[tuple[str, ...]] = (NOT_BED, NOT_RUN)

    ejection_height_diameters: axis(Num, gt=0) = _definition("ejection_height_diameters")
    surface_window_diameters: axis(Num, gt=0) = _definition("surface_window_diameters")
    lift_height_diameters: axis(Num, gt=0) = _definition("lift_height_diameters")
    rise_diameters: axis(Num, gt=0) = _definition("rise_diameters")
    ejection_speed_definition: Literal[SPEED_DEFINITIONS] = _definition("ejection_speed_definition")
    crater_depth_diameters: axis(Num, gt=0) = _definition("crater_depth_diameters")
    crater_window_diameters: axis(Num, gt=0) = _definition("crater_window_diameters")
    crater_span_diameters: axis(Num, gt=0) = _definition("crater_span_diameters")
    chain_window_diameters: axis(Num, gt=0) = _definition("chain_window_diameters")


class Shortcuts(Section):
    """Modelling shortcuts; each is recorded with every run and its effect is measured."""

    section_roles: ClassVar[tuple[str, ...]] = (RUNG,)

    geometry: Literal[GEOMETRIES] = Field(
        DEFAULT_GEOMETRY,
        description="monolayer: spheres whose centres stay in the plane y = 0 (x periodic, floor wall), "
        "the 3D stand-in for the paper's 2D disks, with sphere masses; disks: LIGGGHTS `dimension 2` "
        "with `fix enforce2d`, disks of unit thickness as PFC 2D's balls (masses, energies and forces "
        "per metre of thickness, a bridge force ~1% of a grain's weight)",
    )
    frozen_depth_diameters: axis(Num, gt=0) | None = Field(
        None,
        description="grains whose centre is deeper than this below the highest bed grain's are frozen "
        "during the impact (not integrated, no contacts among themselves), in <d>; null: no freezing",
        json_schema_extra=roles(NOT_BED),
    )
    frozen_distance_diameters: axis(Num, gt=0) | None = Field(
        None,
        description="bed grains whose centre is farther than this from the impact point along x "
        "(periodic) are frozen during the impact, in <d>; null: no freezing by distance",
        json_schema_extra=roles(NOT_BED),
    )
    frozen_shell_diameters: axis(Num, gt=0) | None = Field(
        None,
        description="frozen grains farther than this (in <d>) from the mobile grains are left out of the "
        "impact: deeper than the frozen depth plus this, or farther along x than the frozen distance plus "
        "this and deeper than this below the highest bed grain (the frozen surface stays for landing "
        "ejecta); frozen grains touch only mobile ones, so these touch nothing; null: all stay",
        json_schema_extra=roles(NOT_BED),
    )
    flight: Literal["simulated", "closed_form"] = Field(
        "simulated",
        description="simulated: LIGGGHTS integrates the incident grain from its launch; closed_form: the "
        "free flight down to half a grain above the bed's highest grain is computed exactly (gravity "
        "only) and the simulation starts there, with t = 0 still the launch",
        json_schema_extra=roles(NOT_BED),
    )
    sleep_after_impact_s: axis(Num, gt=0, le=1) | None = Field(
        None,
        description="seconds after the incident grain reaches the surface (its exact flight time) at which "
        "the grains at rest fall asleep: every grain slower than `sleep_speed_m_s` that touches another is "
        "frozen for the rest of the impact (not integrated, no contacts with other frozen grains; what still "
        "moves meets it as a rigid grain). The contacts it freezes are written first (dump.sleepers, with the "
        "sleepers' ids in dump.sleeperids), and the analysis adds them to every later contact snapshot: frozen "
        "grains do not move. The splash is over by then; the rest of t_end only lets it land. null: none sleep",
        json_schema_extra=roles(NOT_BED),
    )
    sleep_speed_m_s: axis(Num, gt=0, le=1) = Field(
        1.0e-3, description="speed (m/s) below which a grain in contact counts as at rest and falls asleep",
        json_schema_extra=roles(NOT_BED),
    )
    sleep_again_every_s: axis(Num, gt=0, le=1) | None = Field(
        None,
        description="after the first look, the grains still awake are looked at again every this many "
        "seconds until t_end (8 looks at most): those at rest then fall asleep too, their contacts written "
        "first (dump.sleepers and dump.sleeperids get one snapshot per look). A sleeper never wakes: "
        "LIGGGHTS drops the contact history of a pair it stops computing, so a woken pair would lose its "
        "liquid bridge. For a dry bed, which still rings at the first look. null: one look",
        json_schema_extra=roles(NOT_BED),
    )
    sleepers_spin: Literal["stopped", "kept"] = Field(
        "stopped",
        description="stopped: a grain that falls asleep loses its spin with its velocity. kept: it keeps the "
        "angular velocity it had, which LIGGGHTS no longer integrates, so its surface slides under every "
        "awake grain it touches for the rest of the impact: each such contact's tangential spring grows "
        "until it slips, a friction force that no grain at rest has. Every impact made before this setting "
        "existed kept the spin (their ids read as kept); kept is there only to redo them",
        json_schema_extra=roles(NOT_BED, SLEEP_ONLY),
    )
    bury_sleepers_diameters: axis(Num, ge=2, le=100) | None = Field(
        None,
        description="at every look, the sleepers whose centre is deeper than this (in <d>) below both the "
        "bed's surface at the impact point before the impact and the lowest grain still awake are taken out "
        "of the impact: every grain that still moves is this far above them, behind the sleepers between, so "
        "nothing can touch them again, and they only cost LIGGGHTS its per-grain work on every step. They "
        "are written first (dump.buried, the columns of dump.full), and the analysis adds them to every "
        "later full snapshot: sleepers do not move. At least 2 <d>: beyond a contact of the largest grains "
        "and a liquid bridge's reach. null: every sleeper stays",
        json_schema_extra=roles(NOT_BED),
    )
    wet_sleep_after_impact_s: axis(Num, gt=0, le=1) | None = Field(
        None,
        description="on a wet bed (w > 0), the time of the first look instead of sleep_after_impact_s, s "
        "after the incident grain reaches the surface: the liquid bridges' viscous force quiets a wet bed "
        "sooner than a dry one, which still rings at 10 ms. Dry runs never read it (their ids do not change "
        "with it). null: sleep_after_impact_s",
        json_schema_extra=roles(NOT_BED, WET_ONLY),
    )
    wet_sleep_speed_m_s: axis(Num, gt=0, le=1) | None = Field(
        None,
        description="on a wet bed (w > 0), the speed below which a grain in contact falls asleep instead of "
        "sleep_speed_m_s, m/s. null: sleep_speed_m_s",
        json_schema_extra=roles(NOT_BED, WET_ONLY),
    )

    @model_validator(mode="after")
    def _spin_needs_sleep(self) -> Shortcuts:
        after = self.sleep_after_impact_s
        if self.sleepers_spin == "kept" and all(a is None for a in (after if isinstance(after, list) else [after])):
            raise ValueError("shortcuts.sleepers_spin: kept is the spin of grains that fall asleep, and none do; set "
                             "shortcuts.sleep_after_impact_s too, or leave sleepers_spin at stopped")
        return self


SECTION_MODELS: dict[str, type[Section]] = {
    "grains": Grains, "material": Material, "bed": Bed, "impact": Impact, "liquid": Liquid,
    "numerics": Numerics, "output": Output, "analysis": Analysis, "shortcuts": Shortcuts}
"""The blocks whose numeric fields form the run matrix, in the order they are listed in a point."""


def field_roles(section: str, field: str) -> frozenset[str]:
    """A setting's roles (campaign/roles.py): its own (on its Field) and its section's."""
    model = SECTION_MODELS[section]
    extra = model.model_fields[field].json_schema_extra
    own = extra.get("roles", ()) if isinstance(extra, dict) else ()
    return frozenset(model.section_roles) | frozenset(own)


def fields_with(role: str, sections: tuple[str, ...] | None = None) -> tuple[tuple[str, str], ...]:
    """Every (section, field) with `role`, in schema order; `sections` to look in those only."""
    return tuple((s, f) for s, model in SECTION_MODELS.items() if sections is None or s in sections
                 for f in model.model_fields if role in field_roles(s, f))


def sections_with(role: str) -> tuple[str, ...]:
    """The sections whose every field has `role` by the section's own declaration."""
    return tuple(s for s, model in SECTION_MODELS.items() if role in model.section_roles)


RUNG_PHYSICAL_AXES = tuple(f"{s}.{f}" for s, f in fields_with(RUNG_RESTRICTABLE))
"""Physical settings a convergence rung may restrict (to run an expensive rung on fewer points)."""

RUNG_BED_FIELDS = tuple(f for _, f in fields_with(RUNG, ("bed",)))
"""Bed-preparation settings a rung may change: how a bed is made, not what it is made of."""


def is_rung_setting(key: str) -> bool:
    """A numerical setting (numerics, shortcuts, output, bed preparation): what rungs of a convergence
    ladder differ in, while the physical point (grains, material, impact, liquid) stays the same."""
    section, _, field = key.partition(".")
    model = SECTION_MODELS.get(section)
    if model is None:
        return False
    return RUNG in model.section_roles or (field in model.model_fields and RUNG in field_roles(section, field))


class Rung(Section):
    """One rung of a convergence ladder: numerical settings over the sweep's, and the rung it is
    compared with (the faithful rung unless said)."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}$", description="rung name")
    settings: dict[str, Any] = Field(
        default_factory=dict,
        description="dotted numerical settings (numerics, shortcuts, output, bed preparation) over the "
        "sweep's; a list makes one rung per value (per combination, for several lists). A rung may also "
        "restrict " + ", ".join(RUNG_PHYSICAL_AXES) + " to run an expensive rung on fewer points",
    )
    compare_to: str | None = Field(
        None, description="name of the rung whose impacts this one is paired with; null: the faithful rung"
    )
    like: str | None = Field(
        None, description="name of an earlier rung whose settings this one starts from (its own settings "
        "over them), so a rung that adds one cut to another need not repeat the other's settings"
    )


class Convergence(Section):
    """A ladder of numerical settings run on the same impacts (`campaign converge`)."""

    faithful: str = Field(description="name of the most faithful rung, the reference of the ladder")
    rungs: list[Rung] = Field(min_length=2, description="the rungs, the faithful one among them")


SCREEN_OBSERVABLES = ADAPTIVE_OBSERVABLES
"""The per-impact numbers a screen reads (the paper's: analysis.tables.OBSERVABLES)."""

SCREEN_STATISTICS = ("mean", "slope", "wet_change")
"""What a screen target reads from a parameter set's impacts (campaign/screen_stats.py)."""


class ScreenParameter(Section):
    """One setting a screen varies: a continuous range (Morris) or two discrete levels (fractional
    factorial), with where the range comes from."""

    range: list[Num] | None = Field(
        None, min_length=2, max_length=2,
        description="continuous: [low, high] in the setting's own unit (its field name says it); the Morris "
        "grid spans it in `screen.levels` steps")
    levels: list[Any] | None = Field(
        None, min_length=2, max_length=2,
        description="discrete: the two choices compared by the fractional factorial (values the setting allows)")
    source: str = Field(min_length=1, description="where the range or the levels come from (the paper, a cited "
                        "measurement, a LIGGGHTS default): a screen's verdict is only as good as its ranges")

    @model_validator(mode="after")
    def _one_kind(self) -> ScreenParameter:
        if (self.range is None) == (self.levels is None):
            raise ValueError("give either range: [low, high] (continuous) or levels: [a, b] (discrete), not both")
        if self.range is not None and not self.range[0] < self.range[1]:
            raise ValueError(f"range: low must be below high, got {self.range}")
        if self.levels is not None and self.levels[0] == self.levels[1]:
            raise ValueError(f"levels: the two levels must differ, got {quoted(self.levels)}")
        return self


class ScreenTarget(Section):
    """A number the paper states, read from each parameter set's impacts, with the precision it is stated
    to: the ranking's distance is sum(((value outside [low, high]) / precision)^2)^0.5."""

    name: str = Field(pattern=r"^[A-Za-z][A-Za-z0-9_]{0,63}$", description="column name of the target")
    observable: Literal[SCREEN_OBSERVABLES] = Field(  # type: ignore[valid-type]
        description="the per-impact number read: e_r, n_ej, v_ej (m/s), energy_ratio")
    statistic: Literal[SCREEN_STATISTICS] = Field(
        "mean", description="mean: the mean over V_in and impact points at `moisture`; slope: the least-squares "
        "slope against V_in at `moisture` (the observable's unit per m/s); wet_change: the mean at `moisture` "
        "over the dry mean, minus 1 (dimensionless)")
    moisture: Num = Field(0.0, ge=0, le=0.3, description="the w (kg/kg) the target is read at; one of the "
                          "sweep's liquid.moisture values (the dry one, 0, must be there for wet_change)")
    low: Num | None = Field(None, description="lowest value the paper allows (the statistic's unit); null: none")
    high: Num | None = Field(None, description="highest value the paper allows (the statistic's unit); null: none")
    precision: Num = Field(gt=0, description="the precision the paper states the number to (the statistic's "
                           "unit): a miss is counted in these, so the target's weight is 1/precision")

    @model_validator(mode="after")
    def _bounds(self) -> ScreenTarget:
        if self.low is None and self.high is None:
            raise ValueError("give low, high or both: a target without bounds ranks nothing")
        if self.low is not None and self.high is not None and self.low > self.high:
            raise ValueError(f"low ({self.low}) is above high ({self.high})")
        return self


class ScreenCalibration(Section):
    """`campaign calibrate`: a Bayesian calibration of two or three of the screened ranges against the
    screen's targets (analysis/calibration.py): rounds of parameter sets, the first space-filling, the
    next drawn from the posterior so far. Every setting it does not calibrate keeps the sweep's value."""

    parameters: list[str] = Field(min_length=1, max_length=4, description="screened settings with a range "
                                  "(screen.parameters) to calibrate; the screen's table says which matter")
    rounds: Whole = Field(3, ge=1, le=10, description="rounds of parameter sets; each after the first is "
                          "drawn from the posterior of every set run before it")
    sets_per_round: Whole = Field(6, ge=2, le=64, description="parameter sets per round")
    candidates: Whole = Field(4096, ge=256, le=65536, description="the scrambled-Sobol cloud the posterior "
                              "is weighted on (its resolution over the box)")


class Screen(Section):
    """`campaign screen`: which unstated choices move the numbers (Morris elementary effects for ranges,
    a 2-level fractional factorial for discrete choices), and which parameter set comes nearest the
    paper's targets. Every design row runs the sweep's own points on the same beds seeds and impact points."""

    parameters: dict[str, ScreenParameter] = Field(
        min_length=1, description="dotted setting (section.field) -> its range or levels and their source")
    trajectories: Whole = Field(4, ge=2, le=100, description="Morris trajectories r: the continuous part "
                                "runs r (k + 1) parameter sets for k ranges")
    levels: Whole = Field(4, ge=2, le=20, description="Morris grid levels p (an even number keeps every step "
                          "the same size, p / (2 (p - 1)) of the range)")
    observables: list[Literal[SCREEN_OBSERVABLES]] = Field(  # type: ignore[valid-type]
        default_factory=lambda: ["e_r", "n_ej", "v_ej"], min_length=1,
        description="per-impact numbers whose mean per moisture is screened besides the targets")
    targets: list[ScreenTarget] = Field(default_factory=list, description="the paper's numbers the "
                                        "parameter sets are ranked against (tables/screen_ranking.csv)")
    bootstrap: Whole = Field(200, ge=10, le=10_000, description="bootstrap resamples of the impact points "
                             "for the intervals of mu*, mu and sigma")
    calibrate: ScreenCalibration | None = Field(None, description="the ranges `campaign calibrate` "
                                                "calibrates against the targets, and its rounds")

    @model_validator(mode="after")
    def _even_levels(self) -> Screen:
        if self.levels % 2:
            raise ValueError(f"levels: {self.levels} is odd; an even p keeps every Morris step the same size")
        names = [t.name for t in self.targets]
        if len(set(names)) < len(names):
            raise ValueError(f"targets: names must be unique, got {names}")
        if self.calibrate is not None:
            ranges = [k for k, p in self.parameters.items() if p.range is not None]
            wrong = [k for k in self.calibrate.parameters if k not in ranges]
            if wrong:
                raise ValueError(f"calibrate.parameters: {wrong} are not screened ranges; calibrate some of "
                                 f"{ranges}")
            if len(set(self.calibrate.parameters)) < len(self.calibrate.parameters):
                raise ValueError(f"calibrate.parameters: names must be unique, got {self.calibrate.parameters}")
            if not self.targets:
                raise ValueError("calibrate: needs targets (the paper's numbers the posterior is conditioned on)")
        return self


class Sweep(Section):
    """A whole campaign: base settings, their axes, repeats, and explicit extra cases."""

    name: str = Field(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$", description="workspace folder name")
    description: str = Field("", description="free text on what the campaign is for; kept in sweep.json, read by nothing")
    seed: Whole = Field(ge=0, description="base seed; every bed and impact seed derives from it")
    grains: Grains
    material: Material = Material()
    bed: Bed = Bed()
    impact: Impact
    liquid: Liquid = Liquid()
    numerics: Numerics = Numerics()
    output: Output = Output()
    analysis: Analysis = Analysis()
    shortcuts: Shortcuts = Shortcuts()
    convergence: Convergence | None = Field(
        None, description="a ladder of numerical settings for `campaign converge` (ignored by `campaign run`)"
    )
    screen: Screen | None = Field(
        None, description="parameters to screen and the targets to rank their sets against, for "
        "`campaign screen` (campaign/screen.py); every command then plans the screen's design")
    extra_cases: list[dict[str, Any]] = Field(
        default_factory=list,
        description="explicit points: each maps dotted setting names to one value, over the first "
        "value of every axis",
    )

    @field_validator("extra_cases")
    @classmethod
    def _extra_cases_scalar(cls, cases: list[dict[str, Any]]) -> list[dict[str, Any]]:
        for i, case in enumerate(cases):
            if not case:
                raise ValueError(f"extra case {i} is empty")
            for key, value in case.items():
                if isinstance(value, (list, dict)):
                    raise ValueError(f"extra case {i}: {key} must be one value, not {quoted(value)}")
        return cases

    @model_validator(mode="after")
    def _consistent(self) -> Sweep:
        n = self.numerics
        if n.stiffness_policy == "reduced" and n.reduced_youngs_modulus_pa is None:
            raise ValueError(
                "numerics.reduced_youngs_modulus_pa: required when numerics.stiffness_policy is "
                "'reduced' (a number >= 5e6 Pa)"
            )
        return self


SECTIONS = tuple(SECTION_MODELS)
"""The blocks whose numeric fields form the run matrix, in the order they are listed in a point."""


def schema_defaults() -> dict[str, dict[str, Any]]:
    """section -> field -> default, for every setting of the run matrix that has a default.

    Run ids leave out settings at these values, so a new setting added with a default that keeps
    today's behaviour re-keys no workspace; changing a default is therefore a breaking change (pinned
    by tests/campaign/test_plan.py).
    """
    out: dict[str, dict[str, Any]] = {}
    for section in SECTIONS:
        model = Sweep.model_fields[section].annotation
        out[section] = {name: f.default for name, f in model.model_fields.items() if not f.is_required()}
    return out


def _field_names(model: type[BaseModel]) -> list[str]:
    return sorted(model.model_fields)


def _explain(err: dict[str, Any], root: type[BaseModel]) -> str:
    """One line for one pydantic error: the dotted field, what was wrong, and what is allowed."""
    loc = [str(p) for p in err["loc"] if not str(p).startswith("function-") and str(p) not in UNION_TAGS]
    path = ".".join(loc) if loc else "(top level)"
    kind = err["type"]
    msg = err["msg"].removeprefix("Value error, ")
    if kind == "extra_forbidden":
        owner: type[BaseModel] | None = root
        for part in loc[:-1]:
            field = owner.model_fields.get(part) if owner else None
            ann = field.annotation if field else None
            owner = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
        allowed = ", ".join(_field_names(owner)) if owner else "see the schema"
        return f"{path}: unknown setting; allowed here: {allowed}"
    if kind == "missing":
        return f"{path}: required setting is missing"
    if kind == "too_short":
        return f"{path}: must not be empty (give a number or a non-empty list)"
    return f"{path}: {msg}"


def parse_sweep(data: Any, source: str = "<sweep>") -> Sweep:
    """Validate a whole sweep mapping; every problem is reported at once as a SpecError."""
    if not isinstance(data, dict):
        raise SpecError([f"{source}: the sweep file must be a mapping of settings"])
    try:
        sweep = Sweep.model_validate(data)
    except ValidationError as exc:
        raise SpecError(_grouped([_explain(err, Sweep) for err in exc.errors()])) from None
    cases, problems = _validated_extra_cases(sweep)
    problems += rung_problems(sweep)
    problems += screen_problems(sweep)
    if problems:
        raise SpecError(_grouped(problems))
    if (size := matrix_size(sweep)) > MAX_IMPACTS:
        raise SpecError(f"{source}: the sweep means {size:,} impacts (the product of its axes times the repeats); "
                        f"the tool plans at most {MAX_IMPACTS:,}: split it into several sweeps")
    return sweep.model_copy(update={"extra_cases": cases})


MAX_IMPACTS = 1_000_000
"""Impacts one sweep may mean; a 100,000-impact sweep plans in seconds (make bench), a billion would not."""

MESSAGES_PER_FIELD = 3


def _grouped(lines: list[str]) -> list[str]:
    """One message per problem, but at most MESSAGES_PER_FIELD for the elements of one axis."""
    out: list[str] = []
    counts: dict[str, int] = {}
    for line in lines:
        if line in out:
            continue
        field = re.sub(r"\.\d+(?=[.:]|$)", "", line.split(":", 1)[0])
        counts[field] = counts.get(field, 0) + 1
        if counts[field] <= MESSAGES_PER_FIELD:
            out.append(line)
    out += [f"{f}: ... and {n - MESSAGES_PER_FIELD} more values like these" for f, n in counts.items()
            if n > MESSAGES_PER_FIELD]
    return out


def matrix_size(sweep: Sweep) -> int:
    """How many impacts the sweep means, counted without building its points."""
    size = 1
    for section in SECTIONS:
        for value in getattr(sweep, section).model_dump().values():
            if isinstance(value, list) and len(value) > 1:
                size *= len(value)
    return (size + len(sweep.extra_cases)) * most_points(sweep.impact.repeats)


def adaptive_rule(repeats: int | AdaptiveRepeats | dict[str, Any]) -> AdaptiveRule | None:
    """The adaptive rule of an `impact.repeats` value, typed or as a planned point holds it (a dict);
    None for a fixed count."""
    if isinstance(repeats, AdaptiveRepeats):
        return repeats.adaptive
    if isinstance(repeats, dict):
        return AdaptiveRepeats.model_validate(repeats).adaptive
    return None


def most_points(repeats: int | AdaptiveRepeats | dict[str, Any]) -> int:
    """The most impact points a case can get: its repeats, or an adaptive rule's max_points."""
    rule = adaptive_rule(repeats)
    return repeats if rule is None else rule.max_points


EXTRA_CASE_FORBIDDEN = {"bed.count": "the number of beds is one for the whole sweep"}


def _validated_extra_cases(sweep: Sweep) -> tuple[list[dict[str, Any]], list[str]]:
    """Each extra case applied to the whole sweep and validated as a whole sweep (field rules and
    cross-field rules alike); returns the cases with their validated values, and the problems."""
    problems: list[str] = []
    cases: list[dict[str, Any]] = []
    base = sweep.model_dump()
    base["extra_cases"] = []
    for i, case in enumerate(sweep.extra_cases):
        data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
        ok = True
        for key, value in case.items():
            section, _, field = key.partition(".")
            if key in EXTRA_CASE_FORBIDDEN:
                problems.append(f"extra_cases.{i}.{key}: not allowed in an extra case ({EXTRA_CASE_FORBIDDEN[key]})")
                ok = False
            elif section not in SECTIONS or field not in type(getattr(sweep, section)).model_fields:
                problems.append(
                    f"extra_cases.{i}.{key}: unknown setting; use section.field with a section of "
                    f"{', '.join(SECTIONS)}"
                )
                ok = False
            else:
                data[section][field] = value
        if not ok:
            continue
        try:
            checked = Sweep.model_validate(data)
        except ValidationError as exc:
            for err in exc.errors():
                problems.append(f"extra_cases.{i}.{_explain(err, Sweep)}")
            continue
        validated = {}
        for key in case:
            section, _, field = key.partition(".")
            value = getattr(getattr(checked, section), field)
            validated[key] = value[0] if isinstance(value, list) else value
        cases.append(validated)
    return cases, problems


def _overlay(sweep: Sweep, settings: dict[str, Any]) -> dict[str, Any]:
    """The sweep as data with dotted settings replaced (no convergence block, no extra cases)."""
    data = sweep.model_dump()
    data["convergence"] = None
    data["extra_cases"] = []
    for key, value in settings.items():
        section, _, field = key.partition(".")
        data[section] = {**data[section], field: value}
    return data


def expand_rungs(sweep: Sweep) -> list[tuple[str, str | None, dict[str, Any]]]:
    """(name, compare_to, settings) of every rung, list-valued numerical settings expanded into one
    rung per combination, named `name[field=value,...]`."""
    out = []
    declared: dict[str, dict[str, Any]] = {}
    for rung in sweep.convergence.rungs if sweep.convergence else []:
        own = {**declared.get(rung.like or "", {}), **rung.settings}
        declared[rung.name] = own
        lists = {k: v for k, v in own.items() if is_rung_setting(k) and isinstance(v, list)}
        fixed = {k: v for k, v in own.items() if k not in lists}
        if not lists:
            out.append((rung.name, rung.compare_to, fixed))
            continue
        for combo in itertools.product(*lists.values()):
            label = ",".join(f"{k.partition('.')[2]}={v}" for k, v in zip(lists, combo))
            out.append((f"{rung.name}[{label}]", rung.compare_to, {**fixed, **dict(zip(lists, combo))}))
    return out


def rung_sweep(sweep: Sweep, settings: dict[str, Any]) -> Sweep:
    """The whole sweep one rung runs: the base sweep with the rung's settings, validated as a sweep."""
    return Sweep.model_validate(_overlay(sweep, settings))


def rung_problems(sweep: Sweep) -> list[str]:
    """Every rung must name real settings, change only numerical ones (or restrict the physical axes),
    and validate as a whole sweep; names must be unique and every reference must exist."""
    conv = sweep.convergence
    if conv is None:
        return []
    problems = []
    for i, rung in enumerate(conv.rungs):
        earlier = [r.name for r in conv.rungs[:i]]
        if rung.like is not None and rung.like not in earlier:
            problems.append(f"convergence.rungs.{i}.like: {rung.like!r} is not an earlier rung's name "
                            f"(earlier rungs: {', '.join(earlier) or 'none'})")
        for key in rung.settings:
            section, _, field = key.partition(".")
            if section not in SECTIONS or field not in type(getattr(sweep, section)).model_fields:
                problems.append(f"convergence.rungs.{i}.settings.{key}: unknown setting; use section.field "
                                f"with a section of {', '.join(SECTIONS)}")
            elif not is_rung_setting(key) and key not in RUNG_PHYSICAL_AXES:
                problems.append(f"convergence.rungs.{i}.settings.{key}: a rung changes numerical settings only "
                                "(numerics, shortcuts, output, bed preparation) or restricts "
                                f"{', '.join(RUNG_PHYSICAL_AXES)}, so that its impacts pair with the other rungs'")
    if problems:
        return problems
    names: list[str] = []
    for name, _, settings in expand_rungs(sweep):
        if name in names:
            problems.append(f"convergence.rungs: the rung name {name!r} is used twice")
        names.append(name)
        try:
            rung_sweep(sweep, settings)
        except ValidationError as exc:
            problems += [f"convergence.rungs.{name}.{_explain(e, Sweep)}" for e in exc.errors()]
    if conv.faithful not in names:
        problems.append(f"convergence.faithful: {conv.faithful!r} is not a rung name (rungs: {', '.join(names)})")
    for rung in conv.rungs:
        if rung.compare_to is not None and rung.compare_to not in names:
            problems.append(f"convergence.rungs.{rung.name}.compare_to: {rung.compare_to!r} is not a rung name")
    return problems


def load_sweep(path: str | Path) -> Sweep:
    """Read (campaign/sweepfile.py) and validate a sweep file."""
    return parse_sweep(read_sweep_file(path), str(path))


def screen_problems(sweep: Sweep) -> list[str]:
    """Every screened parameter must be a real setting that changes a run, and each end of its range or
    each level must validate as a whole sweep; targets must be read at the sweep's moistures."""
    screen = sweep.screen
    if screen is None:
        return []
    if adaptive_rule(sweep.impact.repeats) is not None or sweep.convergence is not None or sweep.extra_cases:
        return ["screen: a screen runs a fixed number of impact points per case on its own design: "
                "drop impact.repeats.adaptive, convergence and extra_cases"]
    problems = []
    for key, param in screen.parameters.items():
        problems += _screen_parameter_problems(sweep, key, param)
    moistures = set(sweep.liquid.moisture)
    for i, target in enumerate(screen.targets):
        if target.moisture not in moistures:
            problems.append(f"screen.targets.{i}.moisture: {target.moisture} is not one of liquid.moisture "
                            f"{sorted(moistures)}")
        if target.statistic == "wet_change" and (0.0 not in moistures or target.moisture == 0):
            problems.append(f"screen.targets.{i}: wet_change needs 0 and a wet w among liquid.moisture")
        if target.statistic == "slope" and len(sweep.impact.incident_velocity_m_s) < 2:
            problems.append(f"screen.targets.{i}: a slope needs two or more impact.incident_velocity_m_s")
    return problems


def _screen_parameter_problems(sweep: Sweep, key: str, param: ScreenParameter) -> list[str]:
    where = f"screen.parameters.{key}"
    section, _, field = key.partition(".")
    if section not in SECTIONS or field not in type(getattr(sweep, section)).model_fields:
        return [f"{where}: unknown setting; use section.field with a section of {', '.join(SECTIONS)}"]
    if NOT_RUN in field_roles(section, field):
        return [f"{where}: changes no impact's simulation (a definition applied to the dumps or a count of "
                "runs): runs of two parameter sets would be one run; screen settings that change a run"]
    if key in sweep_axes_keys(sweep):
        return [f"{where}: is an axis of the sweep (a list): a screened setting takes one value per parameter set"]
    problems = []
    for value in screen_values(param, sweep.screen.levels):
        try:
            rung_sweep(sweep, {key: value})
        except ValidationError as exc:
            problems += [f"{where}: {quoted(value)} is not allowed: {_explain(e, Sweep)}" for e in exc.errors()]
    return problems


def screen_values(param: ScreenParameter, grid_levels: int) -> list[Any]:
    """Every value a parameter takes in a screen: a range's Morris grid (p points, ends included), or
    its levels. The design (campaign/screen_design.py) uses the same grid, so each is checked here."""
    if param.range is None:
        return list(param.levels)
    low, high = param.range
    return [low + i / (grid_levels - 1) * (high - low) for i in range(grid_levels)]


def sweep_axes_keys(sweep: Sweep) -> set[str]:
    """The dotted settings the sweep gives as lists of two or more values."""
    return {f"{s}.{f}" for s in SECTIONS for f, v in getattr(sweep, s).model_dump().items()
            if isinstance(v, list) and len(v) > 1}
