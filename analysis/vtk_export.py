"""A run's full snapshots as VTK files a ParaView user can open as one time series (.pvd)."""

from __future__ import annotations

from pathlib import Path

from .dumps import write_vtk
from .files import read_statepoint
from .full_frames import read_full_frames
from .recorded import RecordedRun


def export_run_vtk(run_dir: Path, out_dir: Path) -> Path:
    """One .vtu per full snapshot (grains as points with radius, velocity, mass) and a .pvd index
    whose times are seconds after launch; returns the .pvd path (open it in ParaView, Point Gaussian
    representation scaled by `radius`)."""
    run_dir, out_dir = Path(run_dir), Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    dt = RecordedRun.of(read_statepoint(run_dir)).timestep_s
    entries = []
    for snap in read_full_frames(run_dir):
        name = f"full_{snap.timestep:09d}.vtu"
        write_vtk(out_dir / name, snap.atoms)
        entries.append(f'    <DataSet timestep="{snap.timestep * dt:.9g}" part="0" file="{name}"/>')
    pvd = out_dir / "impact.pvd"
    pvd.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
                   + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    return pvd
