"""The force network at t_end: compression and tension between grains, and the tension chains."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..contacts import PAIR_KEYWORDS, contact_frame, network_stats, read_contact_snapshots
from ..dumps import pair_gran_local_columns
from ..files import DUMP_PAIRS
from ..plane import to_plane
from .base import DIMENSIONLESS, Family, observable
from .context import ImpactContext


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


def _contacts(name: str, label: str, definition: str, *shown: str):
    return observable(name, DIMENSIONLESS, label, definition, *shown, display_unit="contacts")


def _force(name: str, label: str, definition: str, *shown: str):
    return observable(name, "N", label, definition, *shown)


class ForceNetwork(Family):
    title = "Contact network"
    text = (
        "the per-contact dump at the last snapshot: the normal force projected on the line of centres, > 0 "
        "compression, < 0 tension (liquid bridges, also between grains that do not touch: "
        "`n_bridges_apart`; in a dry bed the only \"tension\" is the dashpot pulling while a contact "
        "unloads); counts, total and mean magnitude of each; tension chains are connected clusters of "
        "tension contacts, their length the number of grains in a cluster, averaged over the clusters within "
        "`analysis.chain_window_diameters` ({chain_window_diameters:g} <d>) of the impact point. The totals "
        "over the whole bed count only the contacts a run integrates: frozen grains have none among "
        "themselves, so a run with frozen grains has most of the bed's contacts missing (92% of the dry "
        "compression of a faithful impact lies where the dun2022 defaults freeze). The network under the "
        "crater (`compression_near_crater_n`, `tension_near_crater_n`: the contacts within the chain window "
        "along the bed and within half of it below the bed's highest contact) is integrated in every rung. "
        "A run without a per-contact dump has none of these columns.")
    observables = (
        _contacts("n_compression", "N_compression", "contacts in compression at t_end", "summary"),
        _contacts("n_tension", "N_tension", "contacts in tension at t_end", "summary"),
        _force("compression_total_n", "compression (sum)", "sum of the compressive normal forces", "convergence"),
        _force("tension_total_n", "tension (sum)", "sum of the tensile normal forces' magnitudes", "convergence"),
        _force("compression_mean_n", "compression (mean)", "mean compressive normal force; NaN without one"),
        _force("tension_mean_n", "tension (mean)", "mean tensile normal force's magnitude; NaN without one"),
        _contacts("n_bridges_apart", "N_bridges apart", "tension contacts between grains that do not touch"),
        _force("compression_near_crater_n", "compression under the crater",
               "compression summed over the contacts under the crater", "convergence", "headline"),
        _force("tension_near_crater_n", "tension under the crater",
               "tension summed over the contacts under the crater", "convergence", "headline"),
        observable("n_tension_chains_near_crater", DIMENSIONLESS, "tension chains",
                   "tension chains within the chain window of the impact point", display_unit="chains"),
        observable("tension_chain_mean_grains", DIMENSIONLESS, "tension chain length",
                   "mean number of grains of the tension chains near the crater; NaN without one",
                   "summary", "convergence", display_unit="grains"),
        observable("tension_chain_max_grains", DIMENSIONLESS, "longest tension chain",
                   "grains of the longest tension chain near the crater", display_unit="grains"),
    )

    def compute(self, ctx: ImpactContext) -> dict[str, Any]:
        return contact_network_stats(ctx.run_dir, ctx.length_m, ctx.target_x_m,
                                     ctx.diameters("chain_window_diameters"), ctx.geometry)
