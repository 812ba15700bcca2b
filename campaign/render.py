"""Plan entries to LIGGGHTS decks through the Jinja templates, with only numbers and enumerations.

The render context is built here from validated settings and derived numerics; `deck_safe` checks it
before rendering, so no free text from a sweep file can reach a deck (LIGGGHTS has a `shell` command).
"""

from __future__ import annotations

import functools
import hashlib
import math
import re
from typing import Any

import jinja2
import jinja2.meta
import numpy as np

from . import physics
from .derive import (  # noqa: F401  (stiffness_stages_pa: tests/campaign/test_shortcuts.py imports it from here)
    SETTLE_CHUNK_S,
    DerivedNumerics,
    derive_numerics,
    diameter_range_m,
    drop_time_s,
    impact_steps,
    relaxation_rest_speed_m_s,
    sleep_settings,
    spring_record,
    stage_timesteps,
    steps_for,
    stiffness_stages_pa,
)
from .errors import EnvironmentProblem
from .liquid import capillary_block
from .resources import template_dir
from .settings import Point, PointLike, as_point

TEMPLATE_DIR = template_dir()
"""The templates of this process (campaign/resources.py: CAMPAIGN_TEMPLATES, else the package data)."""

_ENUM = re.compile(r"[a-z0-9][a-z0-9_/]*")
"""An enumeration-like word, matched whole (fullmatch: `match` with `$` lets a trailing newline through)."""


def _num(value: Any) -> str:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"deck value must be a number, got {value!r}")
    if not math.isfinite(float(value)):
        raise ValueError(f"deck value must be finite, got {value!r}")
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    return format(float(value), ".10g")


def deck_safe(context: Any, where: str = "context") -> None:
    """Refuse any string in a render context that is not an enumeration-like word."""
    if isinstance(context, dict):
        for key, value in context.items():
            deck_safe(value, f"{where}.{key}")
    elif isinstance(context, (list, tuple)):
        for i, value in enumerate(context):
            deck_safe(value, f"{where}[{i}]")
    elif isinstance(context, str):
        if not _ENUM.fullmatch(context):
            raise ValueError(f"{where}: {context!r} is not allowed in a deck (numbers and enumerations only)")


@functools.lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    """One environment per process: it keeps the compiled templates (re-read when a file changes), and
    compiling them again for every deck was a quarter of the tool's own work per impact."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters["num"] = _num
    return env


RUN_TEMPLATES = ("bed.in.j2", "impact.in.j2", "partials/*.j2")
"""The templates campaign runs are made of (validation and benchmark decks are not)."""


RUN_DECKS = ("bed.in.j2", "impact.in.j2")


def require_templates() -> None:
    """Every deck template and every partial it includes can be loaded, or EnvironmentProblem (exit 3)
    with the reason, before any run starts: a package installed without them (a wheel that left out
    templates/) otherwise started the campaign and failed every run with TemplateNotFound."""
    env = environment()
    todo, seen = list(RUN_DECKS), set()
    try:
        while todo:
            name = todo.pop()
            if name in seen:
                continue
            seen.add(name)
            source, _, _ = env.loader.get_source(env, name)
            todo += [n for n in jinja2.meta.find_referenced_templates(env.parse(source)) if n is not None]
    except jinja2.TemplateNotFound as exc:
        raise EnvironmentProblem(f"the deck template {exc.name} is not in {TEMPLATE_DIR} (a package installed "
                                 "without its templates?); set CAMPAIGN_TEMPLATES to a folder that holds "
                                 "them, or install the package from its source folder") from None
    except jinja2.TemplateSyntaxError as exc:
        raise EnvironmentProblem(f"the deck template {exc.name} cannot be read: {exc.message} (line {exc.lineno})") from None


def template_hash() -> str:
    """sha256 over the run templates, recorded with each run so a changed template is visible."""
    h = hashlib.sha256()
    for path in sorted(p for pattern in RUN_TEMPLATES for p in TEMPLATE_DIR.glob(pattern)):
        h.update(path.relative_to(TEMPLATE_DIR).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


CONTACT_MODELS = {"hooke": "hooke", "linear_paper": "hooke/stiffness"}
"""The LIGGGHTS normal model of each contact law (numerics.contact_law)."""


def contact_context(point: PointLike, num: DerivedNumerics) -> dict[str, Any]:
    m = as_point(point).material
    return {
        "law": num.contact_law,
        "model": CONTACT_MODELS[num.contact_law],
        "spring": num.spring,
        "youngs_modulus_pa": num.youngs_modulus_pa,
        "poissons_ratio": m.poissons_ratio,
        "restitution_coefficient": m.restitution_coefficient,
        "friction_coefficient": m.friction_coefficient,
        "characteristic_velocity_m_s": num.characteristic_velocity_m_s,
        "hard_particles": num.hard_particles,
        "tangential_stiffness": m.tangential_stiffness,
        "tangential_damping": m.tangential_damping,
    }



def capillary_context(point: PointLike) -> dict[str, Any] | None:
    """The liquid-bridge block for wet points; None keeps a dry deck free of any cohesion model."""
    block = capillary_block(point)
    return None if block is None else block.as_record()


PLANES = {
    "monolayer": {"disks": False, "up": "z", "normal": "y", "down_vector": [0.0, 0.0, -1.0]},
    "disks": {"disks": True, "up": "y", "normal": "z", "down_vector": [0.0, -1.0, 0.0]},
}
"""The axes of each geometry in LIGGGHTS: which one points up and which is normal to the plane of motion
(LIGGGHTS' 2D is the x-y plane; the monolayer moves in x-z). The tool's own frames are always x-z
(analysis/plane.py maps the disks' dumps)."""


def base_context(point: PointLike, num: DerivedNumerics, run_id: str) -> dict[str, Any]:
    """What the shared partials (header, contact, capillary, liquid_state) need, for any deck."""
    point = as_point(point)
    return {
        "run_id": run_id,
        "plane": PLANES[point.shortcuts.geometry],
        "contact": contact_context(point, num),
        "numerics": {"timestep_s": num.timestep_s, "skin_m": num.skin_m},
        "capillary": capillary_context(point),
        "gravity_m_s2": physics.G_M_S2,
    }


def _cooling_loop(point: Point, dt: float, chunk_s: float) -> dict[str, Any]:
    """One settling loop: steps between two checks, how many checks fit bed.settle_max_time_s, and the
    checks' interval, s (what a mean speed over it divides the displacement by)."""
    steps = steps_for(chunk_s, dt)
    return {"chunk_steps": steps, "chunk_s": steps * dt,
            "max_chunks": max(1, math.ceil(point.bed.settle_max_time_s / chunk_s))}


WAKE_DRAG_FACTOR = 10.0
"""The drag on a base bed woken from its sleepers (bed.cooling_sleep_speed_m_s), in units of the cooling's: the
woken bed only has to shed what the tangential springs its sleepers lost give back, as a relaxation from a
parent does under its own drag (dun2022: relax_cooling_time_s = cooling_time_s/10)."""


def rest_measure(point: PointLike) -> str:
    """What a bed's settling checks compare with its rest speed (spec.REST_MEASURES): a wet bed's
    bed.wet_rest_measure; a dry bed's is always the speed at the check."""
    point = as_point(point)
    return point.bed.wet_rest_measure if point.wet else "speed"


def bed_context(point: PointLike, run_id: str, seed: int, parent_point: PointLike | None = None,
                num: DerivedNumerics | None = None) -> dict[str, Any]:
    """A bed is dropped from its loose packing, or relaxed from a parent bed (of parent_point): wetted
    (same E), or brought to a higher E in stages; then cooled by a drag until every grain is slower
    than the threshold, and checked to stay so without the drag. The inputs are plain values
    (runs.BedRun.deck_inputs), so the renderer knows nothing of runs."""
    point = as_point(point)
    relax = parent_point is not None
    num = num or derive_numerics(point, relaxed=relax)
    b, g = point.bed, point.grains
    dt = num.timestep_s
    mean_mass = physics.grain_mass_kg(g.diameter_mean_m, g.density_kg_m3, point.shortcuts.geometry)
    cooling_time = b.relax_cooling_time_s if relax else b.cooling_time_s
    rest_speed = relaxation_rest_speed_m_s(point) if relax else b.settle_velocity_m_s
    stages = []
    if relax:
        parent_e = derive_numerics(parent_point).youngs_modulus_pa
        for youngs, stage_dt in stage_timesteps(point, num, parent_e):
            stages.append({"youngs_modulus_pa": youngs, "timestep_s": stage_dt,
                           "spring": spring_record(point, youngs).get("spring"),
                           **_cooling_loop(point, stage_dt, cooling_time)})
    ctx = base_context(point, num, run_id)
    ctx.update({
        "seed": seed,
        "n_grains": g.count,
        "settle": {
            "velocity_m_s": rest_speed,
            "max_time_s": b.settle_max_time_s,
            "cooling_time_s": cooling_time,
            "cooling_gamma_kg_s": mean_mass / cooling_time,
            # the relaxations from a parent keep the drag on every grain: theirs are all in contact
            "cooling_drag": "all" if relax else b.cooling_drag,
            # a grain touching the floor (or within the neighbour skin of it) has its centre below
            "floor_band_m": diameter_range_m(g)[1] / 2.0 + num.skin_m,
            **_cooling_loop(point, dt, min(SETTLE_CHUNK_S, cooling_time)),
            "drop_steps": steps_for(drop_time_s(point), dt),
            "relax_from_parent": relax,
            "rest_measure": rest_measure(point),
            "preparation": b.preparation,
            "sleep": None if relax or b.cooling_sleep_speed_m_s is None else {
                "speed_m_s": b.cooling_sleep_speed_m_s,
                "wake_gamma_kg_s": WAKE_DRAG_FACTOR * mean_mass / cooling_time},
            "density_kg_m3": g.density_kg_m3,
            "stiffness_stages": stages,
        },
    })
    return ctx


def target_x_m(point: PointLike, seed: int) -> float:
    """A repeat's seeded impact point (seed: the impact's): uniform within the target window around
    the bed centre, m."""
    point = as_point(point)
    dmean = point.grains.diameter_mean_m
    length = point.bed.length_diameters * dmean
    half = point.impact.target_window_diameters * dmean / 2.0
    return length / 2.0 + np.random.default_rng(seed).uniform(-half, half)


def output_context(point: PointLike, dt: float) -> dict[str, Any]:
    """Dump intervals in steps (the full dump's divides the run, so its last snapshot is t_end)."""
    out = as_point(point).output
    return {"motion_threshold_m_s": out.motion_threshold_m_s,
            "full_every": steps_for(out.full_dump_interval_s, dt),
            "motion_every": steps_for(out.motion_dump_interval_s, dt),
            "pair_every": (None if out.pair_dump_interval_s is None
                           else steps_for(out.pair_dump_interval_s, dt))}


def impact_context(point: PointLike, run_id: str, bed_id: str, seed: int,
                   num: DerivedNumerics | None = None) -> dict[str, Any]:
    """The impact deck's numbers; the launch is aimed at this repeat's target point (of its seed).
    The inputs are plain values (runs.ImpactRun.deck_inputs); `num` when the caller has derived them.

    The deck finds the surface height at the target on the bed it reads (the top of the grains within
    the surface window), so the rendered deck depends on the settings alone and any settled bed fits.
    The flight time, and so the launch x, depend only on the launch height above that surface.
    """
    point = as_point(point)
    num = num or derive_numerics(point)
    g, imp = point.grains, point.impact
    dmean = g.diameter_mean_m
    length = point.bed.length_diameters * dmean
    target_x = target_x_m(point, seed)
    height = imp.launch_height_diameters * dmean
    launch = physics.ballistic_launch(target_x, 0.0, height, imp.incident_diameter_m / 2,
                                      imp.incident_velocity_m_s, imp.incident_angle_deg)
    output = output_context(point, num.timestep_s)
    # whole full-dump intervals, so the last snapshot is t_end (or just after it)
    steps = impact_steps(imp.t_end_s, output["full_every"], num.timestep_s)
    window = point.analysis.surface_window_diameters * dmean
    ctx = base_context(point, num, run_id)
    ctx.update({
        "bed_id": bed_id,
        "n_grains": g.count,
        "incident": {"id": g.count + 1, "x_m": float(np.mod(launch.x_m, length)), "height_m": height,
                     "vx_m_s": launch.vx_m_s, "vz_m_s": launch.vz_m_s, "diameter_m": imp.incident_diameter_m,
                     "density_kg_m3": g.density_kg_m3, "speed_m_s": imp.incident_velocity_m_s,
                     "angle_deg": imp.incident_angle_deg},
        "aim": {"x_lo_m": target_x - window / 2, "x_hi_m": target_x + window / 2},
        "impact": {"steps": steps, "box_margin_m": 2 * dmean, "bed_length_m": length,
                   **frozen_context(point, target_x, length),
                   "flight": flight_context(point, num, ctx["capillary"]),
                   "sleep": sleep_context(point, num.timestep_s, launch.flight_time_s, steps)},
        "output": output,
    })
    ctx["derived"] = {"target_x_m": target_x, "launch": {k: v for k, v in launch.__dict__.items() if k != "z_m"},
                      "bed_length_m": length, "timestep_s": num.timestep_s, "steps": steps,
                      "dump_last_steps": dump_last_steps(output, steps)}
    return ctx


def dump_last_steps(output: dict[str, Any], steps: int) -> dict[str, list[int]]:
    """Each dump's planned last step and interval: a dump writes on multiples of its interval."""
    plan = {"dump.full": output["full_every"], "dump.motion": output["motion_every"],
            "dump.incident": output["motion_every"], "dump.pairs": output["pair_every"]}
    return {name: [steps - steps % every, every] for name, every in plan.items() if every}


def periodic_stretch(center_m: float, half_m: float, length_m: float) -> list[list[float]]:
    """The x-intervals within half_m of center_m on a periodic bed of length_m: one, or two where the
    stretch wraps; [] when it covers the whole bed."""
    if 2 * half_m >= length_m:
        return []
    lo, hi = center_m - half_m, center_m + half_m
    out = [[max(lo, 0.0), min(hi, length_m)]]
    if lo < 0:
        out.append([lo + length_m, length_m])
    if hi > length_m:
        out.append([0.0, hi - length_m])
    return out


def frozen_context(point: PointLike, target_x_m: float, length_m: float) -> dict[str, Any]:
    """Which bed grains the impact deck freezes: deeper than a depth below the top grain, and farther
    than a distance from the impact point along x; the mobile stretch as one or two x-intervals, since x
    is periodic. With a frozen shell, the frozen grains beyond it are left out of the impact (`trim`)."""
    point = as_point(point)
    sc, dmean = point.shortcuts, point.grains.diameter_mean_m
    depth, distance = sc.frozen_depth_diameters, sc.frozen_distance_diameters
    near = [] if distance is None else periodic_stretch(target_x_m, distance * dmean, length_m)
    freezes = depth is not None or bool(near)
    return {"frozen_depth_m": None if depth is None else depth * dmean, "mobile_x_m": near,
            "freezes": freezes, "trim": trim_context(point, target_x_m, length_m) if freezes else None}


def trim_context(point: PointLike, target_x_m: float, length_m: float) -> dict[str, Any] | None:
    """The frozen grains no mobile grain can touch, which the deck deletes (None: every frozen grain
    stays): deeper than the shell below the frozen depth, or farther than the shell beyond the mobile
    stretch and deeper than the shell below the top grain, so what lands beyond the stretch still lands
    on the bed's frozen surface."""
    point = as_point(point)
    sc, dmean = point.shortcuts, point.grains.diameter_mean_m
    shell = sc.frozen_shell_diameters
    if shell is None:
        return None
    depth, distance = sc.frozen_depth_diameters, sc.frozen_distance_diameters
    kept_x = [] if distance is None else periodic_stretch(target_x_m, (distance + shell) * dmean, length_m)
    deep = None if depth is None else (depth + shell) * dmean
    if deep is None and not kept_x:
        return None
    return {"shell_m": shell * dmean, "deep_m": deep, "kept_x_m": kept_x}


def sleep_context(point: PointLike, timestep_s: float, flight_time_s: float,
                  end_step: int) -> dict[str, Any] | None:
    """The step on which the grains at rest fall asleep, and the steps of the later looks; None when none
    sleep (also when that is past the end). Steps count from the launch (the deck's reset_timestep), so
    the first is `sleep_after_impact_s` after the exact flight time to the surface, whatever step the
    closed-form flight starts on; then every `sleep_again_every_s` before the end."""
    point = as_point(point)
    chosen = sleep_settings(point)
    after = chosen["sleep_after_impact_s"]
    if after is None:
        return None
    step = steps_for(flight_time_s + after, timestep_s)
    if step >= end_step:
        return None
    every = point.shortcuts.sleep_again_every_s
    looks = [step]
    if every is not None:
        gap = max(1, steps_for(every, timestep_s))
        looks += list(range(step + gap, end_step, gap))[:MAX_LOOKS - 1]
    bury = point.shortcuts.bury_sleepers_diameters
    return {"speed_m_s": chosen["sleep_speed_m_s"], "after_impact_s": after, "step": step, "every_s": every,
            "looks": looks, "bury_m": None if bury is None else bury * point.grains.diameter_mean_m,
            "stop_spin": point.shortcuts.sleepers_spin == "stopped"}


MAX_LOOKS = 8
"""Looks at most in one impact: each makes two groups of LIGGGHTS' 32 (the deck uses 15 of its own)."""


FLIGHT_CLEARANCE_DIAMETERS = 0.5
"""The closed-form flight ends this far (in <d>) above the bed's highest grain top, plus a wet bed's
largest bridge reach: the incident grain cannot touch nor bridge to any grain before that."""


def flight_context(point: PointLike, num: DerivedNumerics, capillary: dict[str, Any] | None) -> dict[str, Any] | None:
    """What the deck needs to start the incident grain at the end of its exact free flight; None when
    LIGGGHTS integrates the flight."""
    point = as_point(point)
    if point.shortcuts.flight != "closed_form":
        return None
    incident_diameter_m = point.impact.incident_diameter_m
    clearance = FLIGHT_CLEARANCE_DIAMETERS * point.grains.diameter_mean_m
    if capillary is not None:
        reach = capillary["max_separation_ratio"] - 1.0
        clearance += reach * (incident_diameter_m + num.diameter_max_m) / 2
    return {"clearance_m": clearance, "radius_m": incident_diameter_m / 2, "timestep_s": num.timestep_s}


def render(template: str, context: dict[str, Any]) -> str:
    deck_context = {k: v for k, v in context.items() if k != "derived"}
    deck_safe(deck_context)
    return environment().get_template(template).render(**deck_context)
