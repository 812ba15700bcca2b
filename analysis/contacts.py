"""The contact network of one snapshot: compression and tension, and chains of liquid-bridge tension.

Rows come from `compute pair/gran/local pos id force force_normal force_tangential delta` (see
analysis/dumps.py for the column names). LIGGGHTS gives the force on atom id1 from id2; projected on
the unit vector from id2 to id1 it is positive when the pair pushes apart (compression) and negative
when a liquid bridge pulls the grains together (tension). Bridges between grains that do not touch
are included (delta < 0).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .dumps import LocalSnapshot, pair_gran_local_columns, read_dump, read_last_local_snapshot, read_local_dump
from .files import DUMP_SLEEPER_IDS, DUMP_SLEEPERS

PAIR_KEYWORDS: tuple[str, ...] = ("pos", "id", "force", "force_normal", "force_tangential", "delta")
"""The keywords of the impact deck's pair/gran/local compute (templates/partials/contact.j2)."""


def contact_frame(entries: pd.DataFrame, box_length_m: float | None = None) -> pd.DataFrame:
    """x1 z1 x2 z2 (centres, m; x2 as the periodic image nearest x1), id1 id2 where present, fn (signed
    normal force, N: > 0 compression, < 0 tension), f_abs (|F|, N) and delta (overlap, m)."""
    need = ["x1", "z1", "x2", "z2"]
    missing = [c for c in need if c not in entries.columns]
    if missing:
        raise KeyError(f"contact entries lack columns {missing} (have {list(entries.columns)})")
    out = entries[need].astype(float).copy()
    dx = out["x1"].to_numpy() - out["x2"].to_numpy()
    if box_length_m:
        dx = np.mod(dx + box_length_m / 2.0, box_length_m) - box_length_m / 2.0
        out["x2"] = out["x1"].to_numpy() - dx
    dz = out["z1"].to_numpy() - out["z2"].to_numpy()
    cols = set(entries.columns)
    dy = (entries["y1"].to_numpy(float) - entries["y2"].to_numpy(float)) if {"y1", "y2"} <= cols else 0.0
    dist = np.sqrt(dx**2 + dy**2 + dz**2)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = (dx / dist, dy / dist, dz / dist)
    if "fn" in cols:
        fn = entries["fn"].to_numpy(dtype=float)
    else:
        prefix = "fn" if {"fnx", "fnz"} <= cols else "f"
        if not {f"{prefix}x", f"{prefix}z"} <= cols:
            raise KeyError("contact entries have neither fn nor fnx/fnz nor fx/fz columns")
        fy = entries[f"{prefix}y"].to_numpy(float) if f"{prefix}y" in cols else 0.0
        fn = entries[f"{prefix}x"].to_numpy(float) * n[0] + fy * n[1] + entries[f"{prefix}z"].to_numpy(float) * n[2]
        fn = np.where(np.isfinite(fn), fn, 0.0)
    out["fn"] = fn
    if {"fx", "fz"} <= cols:
        fy = entries["fy"].to_numpy(float) if "fy" in cols else 0.0
        out["f_abs"] = np.sqrt(entries["fx"].to_numpy(float) ** 2 + fy**2 + entries["fz"].to_numpy(float) ** 2)
    else:
        out["f_abs"] = np.abs(fn)
    for col in ("id1", "id2", "delta"):
        if col in cols:
            out[col] = entries[col].to_numpy()
    return out


def tension_chains(contacts: pd.DataFrame) -> list[np.ndarray]:
    """Connected clusters of tension contacts, each as the array of its grain ids."""
    t = contacts[contacts.fn < 0]
    if t.empty or not {"id1", "id2"} <= set(t.columns):
        return []
    ids, inverse = np.unique(np.concatenate([t.id1.to_numpy(), t.id2.to_numpy()]), return_inverse=True)
    k = len(t)
    graph = coo_matrix((np.ones(k), (inverse[:k], inverse[k:])), shape=(ids.size, ids.size))
    count, labels = connected_components(graph, directed=False)
    return [ids[labels == c] for c in range(count)]


def under_crater(near: pd.DataFrame, contacts: pd.DataFrame, window_m: float) -> dict[str, float]:
    """Compression and tension summed over the contacts under the crater: those `near` it along the bed
    whose midpoint is within window_m / 2 below the bed's highest contact (`contacts`, the whole bed).
    Every rung integrates these grains (the frozen shortcuts start 20 <d> deep and 25 <d> away), so
    unlike the whole bed's totals they compare across rungs."""
    if contacts.empty:
        return {"compression_near_crater_n": 0.0, "tension_near_crater_n": 0.0}
    top = max(contacts.z1.max(), contacts.z2.max())
    box = near[(near.z1 + near.z2) / 2.0 >= top - window_m / 2.0]
    return {"compression_near_crater_n": float(box.fn[box.fn > 0].sum()),
            "tension_near_crater_n": float(-box.fn[box.fn < 0].sum())}


def network_stats(contacts: pd.DataFrame, length_m: float, target_x_m: float, window_m: float) -> dict[str, Any]:
    """Counts, total and mean magnitudes of compression and tension; tension chains near the crater."""
    comp = contacts[contacts.fn > 0]
    tens = contacts[contacts.fn < 0]
    out: dict[str, Any] = {
        "n_compression": int(len(comp)),
        "n_tension": int(len(tens)),
        "compression_total_n": float(comp.fn.sum()),
        "tension_total_n": float(-tens.fn.sum()),
        "compression_mean_n": float(comp.fn.mean()) if len(comp) else math.nan,
        "tension_mean_n": float(-tens.fn.mean()) if len(tens) else math.nan,
        "n_bridges_apart": int((contacts.delta < 0).sum()) if "delta" in contacts else 0,
    }
    mid = (contacts.x1 + contacts.x2) / 2.0
    offset = np.mod(mid - target_x_m + length_m / 2.0, length_m) - length_m / 2.0
    near = contacts[np.abs(offset) <= window_m / 2.0]
    out.update(under_crater(near, contacts, window_m))
    chains = tension_chains(near)
    out["n_tension_chains_near_crater"] = len(chains)
    out["tension_chain_mean_grains"] = float(np.mean([c.size for c in chains])) if chains else math.nan
    out["tension_chain_max_grains"] = int(max((c.size for c in chains), default=0))
    return out


def with_sleepers(snapshots: list[LocalSnapshot], sleepers: LocalSnapshot | list[LocalSnapshot],
                  sleeper_ids: np.ndarray | list[np.ndarray]) -> list[LocalSnapshot]:
    """Each contact snapshot after the grains fell asleep, completed with the contacts among them: those
    leave the contact dumps when they fall asleep (frozen grains have no contacts among themselves) and
    were written then, as they stood; frozen grains do not move, so they stand so at every later time.
    The contacts among the grains frozen from the start are in neither. `sleepers` has id1 and id2; its
    columns are the snapshots' in number and order.

    With several looks, look k's snapshot and ids come k-th: its ids are every sleeper so far, and its
    contacts lack those among the earlier sleepers (already frozen, so no longer computed), which the
    earlier looks hold. Each contact is therefore added once, from the look that froze it."""
    looks = [sleepers] if isinstance(sleepers, LocalSnapshot) else list(sleepers)
    ids = [sleeper_ids] if isinstance(sleeper_ids, np.ndarray) else list(sleeper_ids)
    if len(looks) != len(ids):
        raise ValueError(f"{len(looks)} sleeper contact snapshots but {len(ids)} lists of sleeper ids")
    frozen_at = []
    for look, who in zip(looks, ids):
        both = look.entries.id1.isin(who) & look.entries.id2.isin(who)
        frozen_at.append((look.timestep, look.entries[both.to_numpy()]))
    out = []
    for snap in snapshots:
        extra = [frozen for step, frozen in frozen_at if snap.timestep > step and len(frozen)]
        for frozen in extra:
            if frozen.shape[1] != snap.entries.shape[1]:
                raise ValueError(f"the sleepers' contacts have {frozen.shape[1]} columns, the snapshot "
                                 f"{snap.entries.shape[1]}")
        if extra:
            added = [f.set_axis(snap.entries.columns, axis=1) for f in extra]
            snap = dataclasses.replace(snap, entries=pd.concat([snap.entries, *added], ignore_index=True))
        out.append(snap)
    return out


def read_contact_snapshots(pairs_path: Path | str, columns: Sequence[str] | None = None,
                           last_only: bool = False) -> list[LocalSnapshot]:
    """The snapshots of a contact dump, completed with the sleepers' contacts when the run froze grains
    at rest (dump.sleepers and dump.sleeperids beside it); otherwise the dump as it is. `last_only`: only
    the last snapshot (the splash's network at t_end), so the earlier ones are not completed for nothing."""
    pairs_path = Path(pairs_path)
    snaps = read_last_local_snapshot(pairs_path, columns) if last_only else read_local_dump(pairs_path, columns)
    sleepers, ids = pairs_path.with_name(DUMP_SLEEPERS), pairs_path.with_name(DUMP_SLEEPER_IDS)
    if not snaps or not sleepers.exists():
        return snaps
    looks = read_local_dump(sleepers, pair_gran_local_columns(PAIR_KEYWORDS))  # what the deck writes
    who = [frame.atoms.id.to_numpy() for frame in read_dump(ids)]
    return with_sleepers(snaps, looks, who)
