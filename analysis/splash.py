"""Splash statistics of one impact, from its dumps and statepoint.json.

Definitions (the same words stand in the README):

- Time t = 0 is the launch. The pre-impact surface z_s(x) is the top of the bed grains in the first
  full snapshot (analysis/surface.py, window `surface_window_diameters` <d>).
- Incident grain. Contact begins at the first sample whose velocity departs from the drag-free
  flight by more than 1% of V_in; the impact velocity is the last sample before it. The grain has
  *left the bed* at the first later sample where its centre is more than h_ej =
  `ejection_height_diameters` <d> above z_s at its x and it moves upward. Its speed and angle there
  are the rebound speed and angle; e_r = rebound speed / impact speed. A grain that never leaves
  the bed before t_end is *trapped*: e_r is NaN and `rebounded` is false.
- Ejecta. A bed grain has *left the surface* at the first sample where its centre is more than
  h_lift = `lift_height_diameters` <d> above z_s at its current x while it moves up; it is *ejected*
  at the first sample where its centre is more than h_ej above z_s while it moves up. Its ejection
  speed and angle are taken at that sample (speed at the height h_ej, not the contact-exit speed,
  which is at most sqrt(v^2 + 2 g h_ej) and differs by < 2% at 0.3 m/s for h_ej = 0.25 mm). A grain
  that left the surface and came back below h_lift (moving down) before t_end has *returned*
  (n_returned); it was *pulled back* (n_pulled_back, reported apart) when it returned sooner than 0.8
  of its free flight 2 vz/g from the moment it left: gravity alone cannot do that, a liquid bridge (or
  a collision) did. N_ej (`n_ej`) counts the ejected ones.
- V_ej, three readings of the paper, all reported: `v_ej_launch` (ejected grains at the h_ej
  crossing), `v_ej_all_left` (every grain that left the surface, pulled-back ones included, at the
  h_lift crossing), `v_ej_t_end` (the ejected grains' speed at t_end); `v_ej` is the one
  `ejection_speed_definition` names.
- Crater: surface profiles before (first snapshot) and after (last snapshot, grains still above
  h_lift left out); the crater is the connected stretch around the impact point where the surface
  fell by more than `crater_depth_diameters` <d>: its width, depth (largest fall) and area (integral of
  the fall over the width, m2 in the plane).
- Excavated area (`crater_excavated_area_m2`): the fall of the surface, where it fell, integrated over the
  `crater_span_diameters` around the impact point. The crater area above depends on a threshold and on
  connectedness, so one bin crossing the threshold cuts or joins the crater and the area jumps between
  two runs that differ in rounding; the excavated area has neither and moves by what the bins move.
- Contact network (per-contact dump at the last snapshot): the normal force projected on the line
  of centres, > 0 compression, < 0 tension (liquid bridges); counts, total and mean magnitude of
  each; tension chains are connected clusters of tension contacts, their length the number of
  grains in a cluster, averaged over the clusters within `chain_window_diameters` of the impact point.
  The totals over the whole bed count only the contacts a run integrates: frozen grains have none among
  themselves, so a run with frozen grains has most of the bed's contacts missing (92% of the dry
  compression of a faithful impact lies where the dun2022 defaults freeze). The network under the
  crater (`compression_near_crater_n`, `tension_near_crater_n`: the contacts within the chain window
  along the bed and within half of it below the bed's highest contact) is integrated in every rung.
- Energy ratio P = m_in V_in^2 / sum_i m_i |v_i|^2 over all grains (incident included) at the last
  full snapshot (t_end), as the paper defines it: kinetic energy before over kinetic energy after.
  E_end (`ke_end_j`) is also given in three parts that sum to it: the incident grain's
  (`ke_end_incident_j`), the bed grains' still in flight above h_lift (`ke_end_airborne_j`) and the
  rest of the bed's (`ke_end_bed_j`).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .constants import G_M_S2
from .contacts import PAIR_KEYWORDS, contact_frame, network_stats, read_contact_snapshots
from .definitions import definitions
from .dumps import pair_gran_local_columns, read_dump, read_dump_stacked
from .files import DUMP_FULL, DUMP_INCIDENT, DUMP_MOTION, DUMP_PAIRS, read_statepoint
from .kinematics import grain_kinetic_energies_j, grain_speeds_m_s, kinetic_energy_j
from .plane import geometry_of, to_plane
from .surface import SurfaceProfile, surface_profile
from .version import analysis_code_hash

DEPARTURE_TOLERANCE = 0.01
"""Relative velocity change that marks the incident grain's first contact."""


def _stack(path: Path, dt_s: float, geometry: str = "monolayer") -> pd.DataFrame:
    """All snapshots of a dump as one long frame with a time column, in the monolayer's axes."""
    stacked = read_dump_stacked(path)
    if stacked.empty:
        raise ValueError(f"{path}: no snapshots")
    frame = to_plane(stacked.drop(columns="timestep"), geometry)  # drop made a new frame: no copy needed
    frame["time"] = stacked.timestep.to_numpy() * dt_s
    return frame


def pre_impact_surface(first_full: pd.DataFrame, incident_id: int, length_m: float,
                       window_m: float) -> SurfaceProfile:
    bed = first_full[first_full.id != incident_id]
    return surface_profile(bed.x.to_numpy(), bed.z.to_numpy(), bed.radius.to_numpy(), length_m, window_m)


def incident_stats(track: pd.DataFrame, surface: SurfaceProfile, launch: dict[str, float],
                   height_m: float, speed_in_m_s: float) -> dict[str, Any]:
    """Impact and rebound of the incident grain from its sampled trajectory (see module docstring)."""
    track = track.sort_values("time")
    t = track.time.to_numpy()
    vx, vz = track.vx.to_numpy(), track.vz.to_numpy()
    vx_free = np.full_like(t, launch["vx_m_s"])
    vz_free = launch["vz_m_s"] - G_M_S2 * t
    departed = np.hypot(vx - vx_free, vz - vz_free) > DEPARTURE_TOLERANCE * speed_in_m_s
    out: dict[str, Any] = {"impact_time_s": math.nan, "impact_speed_m_s": math.nan,
                           "impact_angle_deg": math.nan, "rebounded": False, "e_r": math.nan,
                           "rebound_speed_m_s": math.nan, "rebound_angle_deg": math.nan,
                           "rebound_time_s": math.nan}
    if not departed.any():
        return out
    k = int(np.argmax(departed))
    j = max(k - 1, 0)
    v_imp = math.hypot(vx[j], vz[j])
    out.update(impact_time_s=float(t[k]), impact_speed_m_s=v_imp,
               impact_angle_deg=math.degrees(math.atan2(-vz[j], vx[j])))
    above = (track.z.to_numpy() - surface.at(track.x.to_numpy()) > height_m) & (vz > 0)
    above[: k + 1] = False
    if above.any():
        r = int(np.argmax(above))
        v_reb = math.hypot(vx[r], vz[r])
        out.update(rebounded=True, e_r=v_reb / v_imp, rebound_speed_m_s=v_reb,
                   rebound_angle_deg=math.degrees(math.atan2(vz[r], vx[r])), rebound_time_s=float(t[r]))
    return out


EJECTA_COLUMNS = ["id", "diameter_m", "ejection_time_s", "ejection_speed_m_s", "ejection_angle_deg",
                  "max_height_m", "left_time_s", "left_speed_m_s", "ejected", "returned", "return_time_s",
                  "pulled_back", "speed_t_end_m_s"]

PULL_BACK_FRACTION = 0.8
"""A grain back below h_lift sooner than this fraction of its free flight (2 vz/g from the moment
it left) was pulled back: by a liquid bridge (or a collision), not by gravity alone."""


def _first_rows(ids: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ids, row of each id's first row where mask holds), ids ascending, in rows ordered by time."""
    rows = np.nonzero(mask)[0]
    first_ids, k = np.unique(ids[rows], return_index=True)
    return first_ids, rows[k]


def ejecta_table(motion: pd.DataFrame, surface: SurfaceProfile, incident_id: int, eject_height_m: float,
                 lift_height_m: float | None = None, final: pd.DataFrame | None = None) -> pd.DataFrame:
    """One row per bed grain that left the surface (module docstring): when and how fast it left,
    whether it was ejected (cleared eject_height_m) and whether it was pulled back by t_end.

    On numpy arrays in time order: a grain's first sample above a height is its first row there. With
    pandas group-bys this table was a fifth of the campaign's own work per impact."""
    lift = eject_height_m if lift_height_m is None else lift_height_m
    m = motion[motion.id.to_numpy() != incident_id]
    if m.empty:
        return pd.DataFrame(columns=EJECTA_COLUMNS)
    order = np.argsort(m.time.to_numpy(), kind="stable")
    ids, t, x, z, vx, vz, radius = (m[c].to_numpy()[order] for c in ("id", "time", "x", "z", "vx", "vz", "radius"))
    height = z - surface.at(x)
    left_ids, li = _first_rows(ids, (height > min(lift, eject_height_m)) & (vz > 0))
    if left_ids.size == 0:
        return pd.DataFrame(columns=EJECTA_COLUMNS)
    ejected_ids, ei = _first_rows(ids, (height > eject_height_m) & (vz > 0))
    ejected = np.isin(left_ids, ejected_ids)
    at_ejection = np.searchsorted(left_ids, ejected_ids)

    def where_ejected(values: np.ndarray) -> np.ndarray:
        out = np.full(left_ids.size, np.nan)
        out[at_ejection] = values
        return out

    mine = np.isin(ids, left_ids)  # every sample of the grains that left
    grain = np.searchsorted(left_ids, ids[mine])
    peak = np.full(left_ids.size, -np.inf)
    np.maximum.at(peak, grain, height[mine])
    t_left = t[li]
    # back below h_lift, moving down, after having left: the first such sample is the return
    back = (t[mine] > t_left[grain]) & (height[mine] < lift) & (vz[mine] < 0)
    back_ids, bi = _first_rows(ids[mine], back)
    t_return = np.full(left_ids.size, np.nan)
    t_return[np.searchsorted(left_ids, back_ids)] = t[mine][bi]
    returned = ~np.isnan(t_return)
    speed_t_end = np.full(left_ids.size, np.nan)
    if final is not None:  # grains at rest are not in the motion dump: use the last full snapshot
        f = final.set_index("id").reindex(left_ids)
        speed_t_end = grain_speeds_m_s(f)
        returned = returned | (f.z.to_numpy() - surface.at(f.x.to_numpy()) < lift)
    free_flight = 2.0 * vz[li] / G_M_S2
    table = pd.DataFrame({
        "id": left_ids.astype("int64"),
        "diameter_m": 2.0 * radius[li],
        "ejection_time_s": where_ejected(t[ei]),
        "ejection_speed_m_s": where_ejected(np.hypot(vx[ei], vz[ei])),
        "ejection_angle_deg": where_ejected(np.degrees(np.arctan2(vz[ei], vx[ei]))),
        "max_height_m": peak,
        "left_time_s": t_left,
        "left_speed_m_s": np.hypot(vx[li], vz[li]),
        "ejected": ejected,
        "returned": returned,
        "return_time_s": t_return,
        "pulled_back": returned & ((t_return - t_left) < PULL_BACK_FRACTION * free_flight),
        "speed_t_end_m_s": speed_t_end,
    })
    return table[EJECTA_COLUMNS]


def ejection_summary(ejecta: pd.DataFrame, definition: str = "launch") -> dict[str, Any]:
    """N_ej, pulled-back grains and V_ej under each reading (module docstring)."""
    ej = ejecta[ejecta.ejected.astype(bool)] if len(ejecta) else ejecta

    def mean(series: pd.Series) -> float:
        series = pd.to_numeric(series, errors="coerce").dropna()
        return float(series.mean()) if len(series) else math.nan

    speeds = {
        "launch": mean(ej.ejection_speed_m_s) if len(ej) else math.nan,
        "all_left": mean(ejecta.left_speed_m_s) if len(ejecta) else math.nan,
        "t_end": mean(ej.speed_t_end_m_s) if len(ej) else math.nan,
    }
    return {
        "n_ej": int(len(ej)),
        "n_left": int(len(ejecta)),
        "n_returned": int(ejecta.returned.astype(bool).sum()) if len(ejecta) else 0,
        "n_pulled_back": int(ejecta.pulled_back.astype(bool).sum()) if len(ejecta) else 0,
        "n_ej_pulled_back": int((ej.pulled_back.astype(bool)).sum()) if len(ej) else 0,
        "v_ej": speeds[definition],
        "v_ej_launch": speeds["launch"],
        "v_ej_all_left": speeds["all_left"],
        "v_ej_t_end": speeds["t_end"],
        "ejection_angle_deg": mean(ej.ejection_angle_deg) if len(ej) else math.nan,
    }


def crater(before: SurfaceProfile, after: SurfaceProfile, target_x_m: float, depth_threshold_m: float) -> dict[str, Any]:
    """Width, depth and area of the connected stretch around target_x where the surface fell."""
    fall = before.z_m - after.z_m
    n = fall.size
    width_bin = before.bin_width_m
    i0 = int(np.argmin(np.abs(np.mod(before.x_m - target_x_m + before.length_m / 2, before.length_m)
                               - before.length_m / 2)))
    # start from the deepest bin within 2 bins of the target (the crater may sit just beside it)
    near = [(i0 + k) % n for k in range(-2, 3)]
    start = max(near, key=lambda i: fall[i])
    out = {"crater_width_m": 0.0, "crater_depth_m": 0.0, "crater_area_m2": 0.0, "crater_centre_x_m": math.nan,
           "rim_height_m": float(max(0.0, -fall.min()))}
    if fall[start] <= depth_threshold_m:
        return out
    members = [start]
    for step in (1, -1):
        i = (start + step) % n
        while fall[i] > depth_threshold_m and i != start and len(members) < n:
            members.append(i)
            i = (i + step) % n
    members = sorted(set(members))
    seg = fall[members]
    out.update(crater_width_m=len(members) * width_bin, crater_depth_m=float(seg.max()),
               crater_area_m2=float(np.sum(seg) * width_bin),
               crater_centre_x_m=float(before.x_m[members[int(np.argmax(seg))]]))
    return out


def excavated_area_m2(before: SurfaceProfile, after: SurfaceProfile, target_x_m: float, span_m: float) -> float:
    """The surface's fall where it fell, integrated over the bins within span_m/2 of target_x (periodic)."""
    gap = np.abs(np.mod(before.x_m - target_x_m + before.length_m / 2, before.length_m) - before.length_m / 2)
    fall = np.clip(before.z_m - after.z_m, 0.0, None)
    return float(np.sum(fall[gap <= span_m / 2]) * before.bin_width_m)


def airborne(frame: pd.DataFrame, before: SurfaceProfile, lift_height_m: float) -> np.ndarray:
    """Which grains are in flight: centre more than h_lift (m) above the pre-impact surface at their x."""
    return (frame.z.to_numpy() - before.at(frame.x.to_numpy())) > lift_height_m


def surface_after(last: pd.DataFrame, before: SurfaceProfile, incident_id: int, lift_height_m: float) -> SurfaceProfile:
    """The bed's surface at t_end, leaving out grains still in flight (above h_lift over z_s)."""
    bed = last[last.id != incident_id]
    bed = bed[~airborne(bed, before, lift_height_m)]
    return surface_profile(bed.x.to_numpy(), bed.z.to_numpy(), bed.radius.to_numpy(), before.length_m,
                           before.window_m, before.bin_width_m)


def kinetic_energy_parts_j(last: pd.DataFrame, before: SurfaceProfile, incident_id: int,
                           lift_height_m: float) -> dict[str, float]:
    """E_end split three ways, J: the incident grain, the bed grains still in flight (above h_lift over
    z_s), and the bed itself. P and E_end are read at a fixed t_end while the incident grain and the
    ejecta are mid-flight, so the split says which of them a difference in E_end between two settings
    comes from (a setting that left the bed ringing would show in the third part)."""
    incident = (last.id == incident_id).to_numpy()
    flying = airborne(last, before, lift_height_m) & ~incident
    ke = grain_kinetic_energies_j(last)
    return {"ke_end_incident_j": float(ke[incident].sum()), "ke_end_airborne_j": float(ke[flying].sum()),
            "ke_end_bed_j": float(ke[~incident & ~flying].sum())}


def energy_ratio(ke_in_j: float, ke_end_j: float, speeds_m_s: np.ndarray, rest_speed_m_s: float | None) -> float:
    """The paper's P = m_in V_in^2 / sum m_i v_i^2 at t_end, or NaN when the bed is at rest then: no grain
    faster than the run's own speed at rest (`rest_speed_m_s`, m/s: the speed below which the impact put
    grains to sleep, or the paper's settling criterion in a run where none sleeps). What such a bed still
    holds is a grain creeping or rounding, or once grains sleep nothing at all: P of such a run is 1e5..1e24
    or infinite, set by what is left over, not by the impact. None: only a bed holding no energy is at rest."""
    if ke_end_j <= 0.0:
        return math.nan
    if rest_speed_m_s is not None and (len(speeds_m_s) == 0 or float(np.max(speeds_m_s)) <= rest_speed_m_s):
        return math.nan
    return ke_in_j / ke_end_j


def rest_speed_m_s(statepoint: dict[str, Any]) -> float | None:
    """The speed below which a run's grains are at rest, m/s: the speed its impact put grains to sleep at
    (shortcuts.sleep_speed_m_s as the run used it), else the bed's settling criterion."""
    shortcuts = statepoint.get("shortcuts") or {}
    if shortcuts.get("sleep_after_impact_s") is not None and shortcuts.get("sleep_speed_m_s") is not None:
        return shortcuts["sleep_speed_m_s"]
    return statepoint["point"].get("bed", {}).get("settle_velocity_m_s")


def analyse_impact(run_dir: Path, analysis: dict[str, Any] | None = None, full: list | None = None) -> dict[str, Any]:
    """Every per-impact number of the splash, plus its per-ejectum rows under 'ejecta'.

    `analysis` overrides the definitions the run was made with (the sweep's `analysis:` block), so
    finished runs can be re-read under new definitions without rerunning LIGGGHTS. `full`: the frames
    of dump.full, when the caller has read them already (the runner's checks have; they found no NaN).
    """
    run_dir = Path(run_dir)
    sp = read_statepoint(run_dir)
    dt = sp["numerics"]["timestep_s"]
    point = sp["point"]
    an = definitions({**point["analysis"], **(analysis or {})})
    dmean = point["grains"]["diameter_mean_m"]
    inc_id = int(sp["incident"]["id"])
    h_ej = an["ejection_height_diameters"] * dmean
    h_lift = an["lift_height_diameters"] * dmean
    geometry = geometry_of(sp)
    full = read_dump(run_dir / DUMP_FULL) if full is None else full
    first, last = to_plane(full[0].atoms, geometry), to_plane(full[-1].atoms, geometry)
    length = sp["derived"]["bed_length_m"]
    surface = pre_impact_surface(first, inc_id, length, an["surface_window_diameters"] * dmean)
    v_in = point["impact"]["incident_velocity_m_s"]
    inc = incident_stats(_stack(run_dir / DUMP_INCIDENT, dt, geometry), surface, sp["derived"]["launch"], h_ej, v_in)
    motion = _stack(run_dir / DUMP_MOTION, dt, geometry)
    ejecta = ejecta_table(motion, surface, inc_id, h_ej, h_lift, last)
    m_in = float(first.loc[first.id == inc_id, "mass"].iloc[0])
    ke_in = 0.5 * m_in * v_in**2
    ke_end = kinetic_energy_j(last)
    target = sp["derived"]["target_x_m"]
    crater_window = an["crater_window_diameters"] * dmean
    fine_before = pre_impact_surface(first, inc_id, length, crater_window)
    after = surface_after(last, fine_before, inc_id, h_lift)
    result: dict[str, Any] = {
        "analysis": an,
        "analysis_code": analysis_code_hash(),
        **inc,
        **ejection_summary(ejecta, an["ejection_speed_definition"]),
        "energy_ratio": energy_ratio(ke_in, ke_end, grain_speeds_m_s(last), rest_speed_m_s(sp)),
        "ke_in_j": ke_in,
        "ke_end_j": ke_end,
        **kinetic_energy_parts_j(last, fine_before, inc_id, h_lift),
        "t_end_s": full[-1].timestep * dt,
        **crater(fine_before, after, target, an["crater_depth_diameters"] * dmean),
        "crater_excavated_area_m2": excavated_area_m2(fine_before, after, target, an["crater_span_diameters"] * dmean),
        **contact_network_stats(run_dir, length, target, an["chain_window_diameters"] * dmean, geometry),
        "kinetic_energy_j": [[s.timestep * dt, kinetic_energy_j(s.atoms)] for s in full],
        "geometry": geometry,
        "surface_before": {"x_m": fine_before.x_m.tolist(), "z_m": fine_before.z_m.tolist()},
        "surface_after": {"x_m": after.x_m.tolist(), "z_m": after.z_m.tolist()},
        "ejecta": ejecta.to_dict(orient="records"),
    }
    return result


def contact_network_stats(run_dir: Path, length_m: float, target_x_m: float, window_m: float,
                          geometry: str = "monolayer") -> dict[str, Any]:
    """Compression/tension statistics of the last per-contact snapshot, if the run wrote one."""
    path = Path(run_dir) / DUMP_PAIRS
    if not path.exists():
        return {}
    snaps = read_contact_snapshots(path, columns=pair_gran_local_columns(PAIR_KEYWORDS), last_only=True)
    if not snaps:
        return {}
    return network_stats(contact_frame(to_plane(snaps[-1].entries, geometry), length_m), length_m, target_x_m, window_m)
