"""Tests of analysis.figures on a synthetic workspace (tables, dump.full, dump.pairs) made here.

The synthetic bed is a monolayer of spheres on a lattice in the plane y = 0 with a crater
around the impact point, ejecta in the air and the incident grain flying away; the pair dump
holds compressive contacts everywhere and, for wet beds, tensile liquid bridges.
"""

from __future__ import annotations

import ast
import json
import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib import colors as mcolors
from matplotlib import image as mimage
from matplotlib.container import ErrorbarContainer

from analysis import figures as F
from analysis.dumps import pair_gran_local_columns
from analysis.figures import selection, snapshot
from analysis.figures.style import new_figure
from analysis.tables import MIN_VALUES_FOR_INTERVAL, summary_table

from ...analysis.figures import test_figures as H

D = 2.5e-4  # mean grain diameter, m
DT = 1e-6  # timestep, s
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# --------------------------------------------------------------------------- synthetic data


def make_bed(n_x: int = 40, n_rows: int = 10, seed: int = 0) -> pd.DataFrame:
    """A settled bed: staggered rows of grains with radii around D/2 (no overlap)."""
    rng = np.random.default_rng(seed)
    rows = []
    gid = 1
    for j in range(n_rows):
        for i in range(n_x):
            r = D / 2 * rng.uniform(0.8, 0.98)
            x = (i + 0.5 * (j % 2) + 0.25) * D
            z = D / 2 + j * D * math.sqrt(3) / 2
            rows.append((gid, 1, r, 2650 * 4 / 3 * math.pi * r**3, x, 0.0, z, 0.0, 0.0, 0.0, 0.0))
            gid += 1
    return pd.DataFrame(rows, columns="id type radius mass x y z vx vy vz omegay".split())


def splash(bed: pd.DataFrame, target_x: float, length: float, seed: int = 1, wet: bool = False):
    """Late snapshot: a crater at target_x (top grains thrown up as ejecta), the rest at rest."""
    rng = np.random.default_rng(seed)
    late = bed.copy()
    top = late.z.max()
    dx = np.mod(late.x - target_x + length / 2, length) - length / 2
    crater = (np.hypot(dx, late.z - top) < (2.0 if wet else 3.2) * D)
    k = int(crater.sum())
    late.loc[crater, "z"] = top + D * rng.uniform(1.5, 6.0, k)
    late.loc[crater, "x"] = np.mod(late.loc[crater, "x"] + D * rng.uniform(-4, 4, k), length)
    late.loc[crater, "vx"] = rng.normal(0, 0.1, k)
    late.loc[crater, "vz"] = rng.uniform(0.05, 0.4, k)
    nearby = (~crater) & (np.abs(dx) < 6 * D) & (late.z > top - 3 * D)
    late.loc[nearby, "vx"] = rng.normal(0, 0.01, int(nearby.sum()))
    return late


def _write_snapshots(path: Path, snapshots: list[tuple[int, pd.DataFrame]], box, what: str, header: str,
                     int_columns: tuple[str, ...]) -> None:
    """LIGGGHTS text dump snapshots: `what` is ATOMS (dump custom) or ENTRIES (dump local)."""
    with open(path, "w") as f:
        for ts, frame in snapshots:
            count = "ATOMS" if what == "ATOMS" else "ENTRIES"
            f.write(f"ITEM: TIMESTEP\n{ts}\nITEM: NUMBER OF {count}\n{len(frame)}\n")
            f.write("ITEM: BOX BOUNDS pp ff fm\n")
            for lo, hi in box:
                f.write(f"{lo:.10g} {hi:.10g}\n")
            f.write(f"ITEM: {what} {header} \n")
            fmt = ["%d" if str(c) in int_columns else "%.10g" for c in frame.columns]
            np.savetxt(f, frame.to_numpy(dtype=float), fmt=fmt)


def write_dump(path: Path, snapshots: list[tuple[int, pd.DataFrame]], box) -> None:
    _write_snapshots(path, snapshots, box, "ATOMS", "id type radius mass x y z vx vy vz omegay", ("id", "type"))


def make_pairs(atoms: pd.DataFrame, length: float, wet: bool, seed: int = 2) -> pd.DataFrame:
    """pair/gran/local-like rows (PAIR_KEYWORDS columns) for neighbours of ``atoms``:
    compressive contacts growing with depth, and for wet beds also tensile liquid bridges
    (a third of the pairs)."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(seed)
    x, z, r = np.mod(atoms.x.to_numpy(), length), atoms.z.to_numpy(), atoms.radius.to_numpy()
    ids = atoms.id.to_numpy()
    tree = cKDTree(np.column_stack([x, z]), boxsize=[length, 1e9])
    i, j = np.array(sorted(tree.query_pairs(1.15 * D))).T
    dx = np.mod(x[i] - x[j] + length / 2, length) - length / 2
    dz = z[i] - z[j]
    dist = np.hypot(dx, dz)
    depth = np.maximum(z.max() - 0.5 * (z[i] + z[j]), 0.0)
    fn = 2e-7 * (1 + depth / D) * 10 ** rng.uniform(-1, 1.5, i.size)
    if wet:
        bridge = rng.random(i.size) < 0.35
        fn[bridge] = -2e-5 * rng.uniform(0.3, 1.0, int(bridge.sum()))
    nx, nz = dx / dist, dz / dist
    ft = 0.2 * fn * rng.uniform(-1, 1, i.size)
    fnx, fnz, ftx, ftz = fn * nx, fn * nz, ft * nz, -ft * nx
    zero = np.zeros(i.size)
    cols = pair_gran_local_columns(F.PAIR_KEYWORDS)
    data = [x[i], zero, z[i], x[j], zero, z[j], ids[i], ids[j], (np.abs(x[i] - x[j]) > length / 2).astype(int),
            fnx + ftx, zero, fnz + ftz, fnx, zero, fnz, ftx, zero, ftz, r[i] + r[j] - dist]
    return pd.DataFrame(dict(zip(cols, data)))


def write_local_dump(path: Path, snapshots: list[tuple[int, pd.DataFrame]], box) -> None:
    ncol = snapshots[0][1].shape[1] if snapshots else 0
    _write_snapshots(path, snapshots, box, "ENTRIES", " ".join(f"c_pgl[{k + 1}]" for k in range(ncol)),
                     ("id1", "id2", "periodic"))


def write_run(cases: Path, run_id: str, v_in: float, w: float, *, n_x: int = 40, n_rows: int = 10,
              pairs: bool = True, seed: int = 0, target_frac: float = 0.5) -> Path:
    run = cases / run_id
    run.mkdir(parents=True)
    bed = make_bed(n_x, n_rows, seed)
    length = n_x * D
    target = target_frac * length
    top = float((bed.z + bed.radius).max())
    inc_id = int(bed.id.max()) + 1
    inc0 = pd.DataFrame([(inc_id, 1, D / 2, 2650 * 4 / 3 * math.pi * (D / 2) ** 3, np.mod(target - 10 * D, length),
                          0.0, top + 10 * D * 0.2, v_in, 0.0, -0.2 * v_in, 0.0)], columns=bed.columns)
    late = splash(bed, target, length, seed + 1, wet=w > 0)
    inc1 = inc0.copy()
    inc1[["x", "z", "vx", "vz"]] = [np.mod(target + 6 * D, length), top + 30 * D, 0.6 * v_in, 0.2 * v_in]
    box = [(0.0, length), (-D, D), (0.0, top + 40 * D)]
    snaps = [(0, pd.concat([bed, inc0], ignore_index=True)),
             (5000, pd.concat([bed, inc0], ignore_index=True)),
             (10000, pd.concat([late, inc1], ignore_index=True))]
    write_dump(run / "dump.full", snaps, box)
    if pairs:
        write_local_dump(run / "dump.pairs", [(0, make_pairs(snaps[0][1], length, w > 0, seed)),
                                              (10000, make_pairs(snaps[2][1], length, w > 0, seed))], box)
    sp = {"id": run_id, "case_id": f"case-{v_in:g}-{w:g}", "repeat": 0,
          "numerics": {"timestep_s": DT},
          "point": {"grains": {"diameter_mean_m": D},
                    "impact": {"incident_velocity_m_s": v_in}, "liquid": {"moisture": w}},
          "derived": {"target_x_m": target}, "incident": {"id": inc_id}}
    (run / "statepoint.json").write_text(json.dumps(sp))
    (run / "status.json").write_text(json.dumps({"state": "done"}))
    return run


def synthetic_tables(velocities=(1, 2, 3, 4, 5, 6, 7), moistures=(0.0, 0.01, 0.02, 0.03), repeats=3, seed=0):
    rng = np.random.default_rng(seed)
    runs, ejecta = [], []
    for v in velocities:
        for w in moistures:
            for rep in range(repeats):
                rid = f"r{v:g}_{w:g}_{rep}"
                n = int(max(0, rng.poisson(max(0.1, 3 * v * (1 - 20 * w)))))
                speeds = rng.lognormal(np.log(0.3 - 5 * w), 0.5, n)
                trapped = rng.random() < 0.1
                runs.append({"case_id": f"c{v:g}_{w:g}", "run_id": rid, "incident_velocity": float(v),
                             "moisture": float(w), "repeat": rep, "bed_id": "b0",
                             "e_r": np.nan if trapped else 0.5 + 0.02 * v - w + rng.normal(0, 0.05),
                             "n_ej": n, "v_ej": speeds.mean() if n else np.nan,
                             "energy_ratio": 1.5 + 0.1 * v + 5 * w * (v - 4) + rng.normal(0, 0.1),
                             "rebounded": not trapped, "impact_speed_m_s": float(v),
                             "rebound_angle_deg": 30.0, "grains.diameter_mean_m": D,
                             "impact.incident_angle_deg": 11.5})
                for k, s in enumerate(speeds):
                    ejecta.append({"run_id": rid, "case_id": f"c{v:g}_{w:g}", "incident_velocity": float(v),
                                   "moisture": float(w), "repeat": rep, "id": k + 1, "diameter_m": D,
                                   "ejection_time_s": 0.01, "ejection_speed_m_s": s,
                                   "ejection_angle_deg": 60.0, "max_height_m": s**2 / 19.62})
    runs = pd.DataFrame(runs)
    return runs, summary_table(runs), pd.DataFrame(ejecta)


def make_workspace(root: Path, *, pairs: bool = True, velocities=(1, 3, 5, 7),
                   moistures=(0.0, 0.01, 0.03), repeats=3, n_x: int = 40, n_rows: int = 10) -> Path:
    """A workspace: sweep.json, tables/ (runs, summary, ejecta as parquet and csv) and two run
    folders at 5 m/s (dry and the wettest), the runs table pointing at them."""
    ws = root / "ws"
    (ws / "tables").mkdir(parents=True)
    (ws / "sweep.json").write_text(json.dumps({"name": "synthetic <test> campaign", "description": "made by tests"}))
    runs, summary, ejecta = synthetic_tables(velocities, moistures, repeats)
    cases = ws / "cases"
    wmax = max(moistures)
    for w in sorted({min(moistures), wmax}):
        write_run(cases, f"r5_{w:g}_0", 5.0, w, pairs=pairs, n_x=n_x, n_rows=n_rows)
    for name, frame in (("runs", runs), ("summary", summary), ("ejecta", ejecta)):
        frame.to_parquet(ws / "tables" / f"{name}.parquet", index=False)
        frame.to_csv(ws / "tables" / f"{name}.csv", index=False)
    return ws


# --------------------------------------------------------------------------- checks


def assert_png(path, min_in: float = 2.0, max_in: float = 26.0) -> np.ndarray:
    """A valid PNG, each side between min_in and max_in inches at the module's DPI (300 to
    3900 px at 150 dpi), not blank; returns the image."""
    min_px, max_px = min_in * F.DPI, max_in * F.DPI
    path = Path(path)
    assert path.exists(), path
    assert path.read_bytes()[:8] == PNG_MAGIC, f"{path} is not a PNG"
    img = mimage.imread(path)
    h, w = img.shape[:2]
    assert min_px <= w <= max_px and min_px <= h <= max_px, (path, w, h)
    rgb = img[..., :3]
    non_white = np.mean(np.any(rgb < 0.95, axis=-1))
    assert non_white > 0.02, f"{path} is (almost) blank"
    return img


def colour_pixels(img: np.ndarray, colour: str, tol: float = 0.08) -> int:
    target = np.array(mcolors.to_rgb(colour))
    return int(np.sum(np.all(np.abs(img[..., :3] - target) < tol, axis=-1)))


@pytest.fixture
def fast(monkeypatch):
    """Lower resolution for the tests of logic rather than looks (the PNG encoding dominates)."""
    monkeypatch.setattr(F, "DPI", 60)


# --------------------------------------------------------------------------- Figures 7-10


@pytest.fixture(scope="module")
def tables():
    return synthetic_tables()


@pytest.mark.parametrize("func,obs", [(F.fig07_energy_ratio, "energy_ratio"), (F.fig08_restitution, "e_r"),
                                      (F.fig09_ejection_speed, "v_ej"), (F.fig10_ejected_number, "n_ej")])
def test_summary_figures(tmp_path, tables, func, obs, monkeypatch):
    _, summary, _ = tables
    if obs != "energy_ratio":  # one of them at the real resolution is enough for the size check
        monkeypatch.setattr(F, "DPI", 60)
    out = func(summary, tmp_path / f"{obs}.png", d_mean_m=D)
    assert out == tmp_path / f"{obs}.png"
    img = assert_png(out)
    # one colour per moisture level is drawn
    for k in range(summary.moisture.nunique()):
        assert colour_pixels(img, F._SERIES_COLOURS[k]) > 50, (obs, k)


def test_summary_figure_edge_cases(tmp_path, tables, fast):
    runs, summary, _ = tables
    one_w = summary[summary.moisture == 0.0]
    assert_png(F.fig08_restitution(one_w, tmp_path / "one_w.png"))
    one_v = summary[summary.incident_velocity == 5.0]
    assert_png(F.fig10_ejected_number(one_v, tmp_path / "one_v.png", d_mean_m=D))
    nan = summary.copy()
    nan.loc[nan.moisture == 0.03, ["v_ej_mean", "v_ej_ci95_low", "v_ej_ci95_high"]] = np.nan
    nan.loc[0, "v_ej_mean"] = np.inf
    img = assert_png(F.fig09_ejection_speed(nan, tmp_path / "nan.png"))
    assert colour_pixels(img, F._SERIES_COLOURS[0]) > 50
    all_nan = summary.assign(e_r_mean=np.nan, e_r_ci95_low=np.nan, e_r_ci95_high=np.nan)
    assert_png(F.fig08_restitution(all_nan, tmp_path / "all_nan.png"))
    empty = summary.iloc[:0]
    assert_png(F.fig07_energy_ratio(empty, tmp_path / "empty.png"))
    # repeats = 1: no confidence interval at all (as in a smoke campaign)
    one_rep = summary_table(runs[runs.repeat == 0])
    assert one_rep["e_r_ci95_low"].isna().all()
    assert_png(F.fig08_restitution(one_rep, tmp_path / "one_rep.png", d_mean_m=D))


def test_mean_diameter(tables):
    runs, _, _ = tables
    assert F._mean_diameter(runs) == pytest.approx(D)
    mixed = runs.copy()
    mixed.loc[0, "grains.diameter_mean_m"] = 2 * D
    assert F._mean_diameter(mixed) is None  # no single V_in/sqrt(g<d>) axis
    assert F._mean_diameter(None) is None


# --------------------------------------------------------------------------- ejecta histogram


def test_ejecta_hist(tmp_path, tables, fast):
    _, _, ejecta = tables
    img = assert_png(F.fig_ejecta_speed_hist(ejecta, tmp_path / "h.png"))
    bar = 0.55 * np.array(mcolors.to_rgb(F._SERIES_COLOURS[2])) + 0.45  # alpha 0.55 on white
    assert colour_pixels(img, mcolors.to_hex(bar)) > 1000
    # one velocity, one moisture with ejecta (2, too few for a fit) and one without any
    few = ejecta[(ejecta.incident_velocity == 5.0) & (ejecta.moisture == 0.0)].iloc[:2]
    assert_png(F.fig_ejecta_speed_hist(few, tmp_path / "few.png", incident_velocity=5.0,
                                       moisture_levels=[0.0, 0.03]))
    assert_png(F.fig_ejecta_speed_hist(ejecta.iloc[:0], tmp_path / "none.png", moisture_levels=[0.0]))
    assert_png(F.fig_ejecta_speed_hist(None, tmp_path / "none2.png"))


def test_lognormal_fit_recovers_parameters():
    """The fit the histogram shows (lognorm, floc=0) gives back sigma and the median."""
    from scipy import stats

    v = np.random.default_rng(3).lognormal(np.log(0.2), 0.4, 4000)
    s, loc, scale = stats.lognorm.fit(v, floc=0)
    assert loc == 0 and s == pytest.approx(0.4, rel=0.05) and scale == pytest.approx(0.2, rel=0.05)


# --------------------------------------------------------------------------- one run


def test_contact_frame_sign_and_periodic():
    L = 10 * D
    # atom 1 left of atom 2 across the periodic boundary: r1 - r2 points along +x (image)
    e = pd.DataFrame({"x1": [0.2 * D, 3 * D, 3 * D], "z1": [D, D, D], "x2": [L - 0.7 * D, 3 * D, 4.2 * D],
                      "z2": [D, 2 * D, D],
                      # repulsive on 1: along r1 - r2 (+x for the first, -z for the second); attractive third
                      "fnx": [1e-3, 0.0, 2e-5], "fnz": [0.0, -5e-4, 0.0],
                      "fx": [1e-3, 1e-4, 2e-5], "fz": [0.0, -5e-4, 0.0]})
    c = F.contact_frame(e, box_length_m=L)
    assert c.fn.tolist() == pytest.approx([1e-3, 5e-4, -2e-5])
    assert c.f_abs.tolist() == pytest.approx([1e-3, math.hypot(1e-4, 5e-4), 2e-5])
    # without the box length the first pair looks 9.1 D apart along -x: sign flips
    assert F.contact_frame(e).fn.iloc[0] < 0
    # an explicit fn column is kept as is
    assert F.contact_frame(e.assign(fn=[1.0, -1.0, 2.0])).fn.tolist() == [1.0, -1.0, 2.0]
    with pytest.raises(KeyError):
        F.contact_frame(e.drop(columns=["x2"]))


def test_crater_window_centres_on_target_and_unwraps():
    bed = make_bed(40, 10)
    L = 40 * D
    box = np.array([[0, L], [-D, D], [0, 20 * D]])
    # impact near the periodic boundary: the crater straddles x = 0
    late = splash(bed, 0.02 * L, L)
    w = F.crater_window(late, reference=bed, box_m=box, center_x_m=0.02 * L, d_mean_m=D)
    assert w.xc == pytest.approx(0.02 * L)
    assert w.x0 < 0 < w.x1 and w.x1 - w.x0 >= 30 * D - 1e-12 and w.x1 - w.x0 <= L + 1e-12
    assert w.z1 > bed.z.max() + 2 * D  # ejecta in view
    assert w.unwrap([L - D]).item() == pytest.approx(-D)
    # inferred from the grains that moved (no centre given): near the true crater, across the boundary
    w2 = F.crater_window(late, reference=bed, box_m=box, d_mean_m=D)
    off = (w2.xc - 0.02 * L + L / 2) % L - L / 2
    assert abs(off) < 4 * D


def test_run_figures(tmp_path, monkeypatch):
    cases = tmp_path / "cases"
    wet = write_run(cases, "wet", 5.0, 0.03)
    dry = write_run(cases, "dry", 5.0, 0.0, seed=4, target_frac=0.97)
    assert_png(F.fig04_grains_speed(wet, tmp_path / "full_dpi.png"))  # size at the real resolution
    monkeypatch.setattr(F, "DPI", 60)
    for run, w in ((wet, 0.03), (dry, 0.0)):
        view = F.load_run(run)
        assert view.time_s == pytest.approx(10000 * DT) and view.incident_id == 401
        assert F.load_run(run, time_s=0.0041).snapshot.timestep == 5000  # nearest snapshot
        img4 = assert_png(F.fig04_grains_speed(run, tmp_path / f"{run.name}4.png"))
        h, width = img4.shape[:2]
        assert width > h  # the crater window is wider than tall
        if w > 0:
            assert_png(F.fig05_contact_forces(run, tmp_path / f"{run.name}5.png"))
        img6 = assert_png(F.fig06_force_chains(run, tmp_path / f"{run.name}6.png"))
        top = img6[: int(0.6 * img6.shape[0])]  # the axes (the legend is below them)
        assert colour_pixels(top, F.COMPRESSION_COLOUR) > 100
        if w > 0:
            assert colour_pixels(top, F.TENSION_COLOUR) > 100
        else:
            assert colour_pixels(top, F.TENSION_COLOUR) == 0


def test_missing_pair_dump(tmp_path, caplog, fast):
    run = write_run(tmp_path / "cases", "nopairs", 5.0, 0.01, pairs=False)
    with caplog.at_level(logging.WARNING, logger="analysis.figures"):
        assert F.fig05_contact_forces(run, tmp_path / "f5.png") is None
        assert F.fig06_force_chains(run, tmp_path / "f6.png") is None
    assert not (tmp_path / "f5.png").exists() and not (tmp_path / "f6.png").exists()
    assert "no pair dump" in caplog.text
    assert_png(F.fig04_grains_speed(run, tmp_path / "f4.png"))


def test_frame_level_plots_without_atoms_and_empty(tmp_path, fast):
    c = pd.DataFrame({"x1": [0.0, D], "z1": [0.0, 0.0], "x2": [D, 2 * D], "z2": [D, 0.0], "fn": [1e-4, -1e-5]})
    assert_png(F.plot_force_chains(c, tmp_path / "b.png"))
    w = F.Window(0.0, -5 * D, 5 * D, 0.0, 5 * D)
    assert_png(F.plot_contact_forces(c.iloc[:0], tmp_path / "c.png", window=w))


# --------------------------------------------------------------------------- draw_all


def test_draw_all(tmp_path, fast):
    ws = make_workspace(tmp_path)
    paths = F.draw_all(ws)
    names = sorted(p.name for p in paths)
    diagnostics = {F.FIGURE_FILES[k] for k in ("escape_filter", "bridge_ruptures")}  # need a capillary block
    assert names == sorted(set(F.FIGURE_FILES.values()) - diagnostics)
    for p in paths:
        assert p.parent == ws / "figures"
        assert_png(p)
    meta = json.loads((ws / "figures" / F.META_FILE).read_text())
    # default run: V_in closest to 5 m/s, highest moisture, last snapshot
    assert meta["run"]["run_id"] == "r5_0.03_0"
    assert meta["run"]["time_s"] == pytest.approx(0.01)
    assert meta["skipped"] == dict.fromkeys(diagnostics, "no wet runs or no ejecta in tables/")
    runs = pd.read_parquet(ws / "tables" / "runs.parquet")
    assert F.choose_run(ws, runs, "r5_0_0") == ws / "cases" / "r5_0_0"  # a run id
    assert F.choose_run(ws, runs, "c5_0.03") == ws / "cases" / "r5_0.03_0"  # a case id: first repeat with a dump
    assert F.choose_run(ws, runs, v_target=1.0) == ws / "cases" / "r5_0.03_0"  # only runs with a dump count
    with pytest.raises(FileNotFoundError):
        F.draw_all(ws, case_run_id="nonexistent")


def test_draw_all_without_pairs_or_tables(tmp_path, caplog, fast):
    ws = make_workspace(tmp_path, pairs=False, moistures=(0.02,), velocities=(4,))
    (ws / "figures").mkdir()
    (ws / "figures" / F.FIGURE_FILES["force_chains"]).write_bytes(b"stale")
    with caplog.at_level(logging.WARNING, logger="analysis.figures"):
        paths = F.draw_all(ws, time_s=0.0042)
    assert json.loads((ws / "figures" / F.META_FILE).read_text())["run"]["time_s"] == pytest.approx(0.005)
    names = {p.name for p in paths}
    assert F.FIGURE_FILES["contact_forces"] not in names and F.FIGURE_FILES["force_chains"] not in names
    assert not (ws / "figures" / F.FIGURE_FILES["force_chains"]).exists()  # no stale figure left
    # the table's runs (4 m/s) have no dump; draw_all falls back on a run folder that has one
    assert F.FIGURE_FILES["grains_speed"] in names
    assert "no pair dump" in caplog.text
    # no tables at all: only the run figures
    for p in (ws / "tables").iterdir():
        p.unlink()
    paths = F.draw_all(ws)
    assert {p.name for p in paths} == {F.FIGURE_FILES["grains_speed"]}
    meta = json.loads((ws / "figures" / F.META_FILE).read_text())
    assert F.FIGURE_FILES["energy_ratio"] in meta["skipped"]


# -------------------- folded in from tests/test_figures_intervals.py (before the tests mirrored the packages)
# Figures 7-10: a case whose 95% interval cannot be estimated (fewer than three values) is an open
# marker without an error bar, said in the legend; never a t-interval from one or two values.


def _runs(counts: dict[tuple[float, float], int]) -> pd.DataFrame:
    """Runs with e_r for each (V_in, w) case, as many repeats as its count."""
    rng = np.random.default_rng(5)
    rows = []
    for (v, w), n in counts.items():
        for rep in range(n):
            rows.append({"case_id": f"c{v:g}_{w:g}", "run_id": f"r{v:g}_{w:g}_{rep}", "incident_velocity": v,
                         "moisture": w, "repeat": rep, "e_r": 0.5 + 0.02 * v - w + rng.normal(0, 0.03),
                         "n_ej": 3, "v_ej": 0.2, "energy_ratio": 2.0})
    return pd.DataFrame(rows)


def _markers(ax):
    """(x, y, open) of every marker drawn (lines without markers and error-bar caps left out)."""
    caps = {id(cap) for c in ax.containers if isinstance(c, ErrorbarContainer) for cap in c.lines[1]}
    out = []
    for line in ax.lines:
        if line.get_marker() in (None, "None", "none", "") or not len(line.get_xdata()) or id(line) in caps:
            continue
        face = line.get_markerfacecolor()
        is_open = isinstance(face, str) and face in ("white", "none")
        out += [(float(x), float(y), is_open) for x, y in zip(line.get_xdata(), line.get_ydata())]
    return out


def _bars(ax):
    """x of every error bar drawn."""
    xs = []
    for c in ax.containers:
        if isinstance(c, ErrorbarContainer):
            for coll in c.lines[2]:
                xs += [float(seg[0][0]) for seg in coll.get_segments()]
    return xs


def test_open_markers_without_bars_below_three_values():
    # dry: 4, 2, 1 values at V_in 1, 3, 5; wet: 3 values everywhere
    counts = {(1.0, 0.0): 4, (3.0, 0.0): 2, (5.0, 0.0): 1, (1.0, 0.03): 3, (3.0, 0.03): 3, (5.0, 0.03): 3}
    summary = summary_table(_runs(counts))
    assert MIN_VALUES_FOR_INTERVAL == 3
    fig = new_figure((7, 4))
    ax = fig.add_subplot()
    drawn = F.draw_vs_velocity(ax, summary, "e_r")
    assert [(d.filled, d.open) for d in drawn] == [(1, 2), (3, 0)]
    markers = _markers(ax)
    open_x = sorted(round(x) for x, _, o in markers if o)
    filled_x = sorted(round(x) for x, _, o in markers if not o)
    assert open_x == [3, 5] and filled_x == [1, 1, 3, 5]
    bars = sorted(round(x) for x in _bars(ax))
    assert bars == [1, 1, 3, 5]  # a bar at each filled marker, none at the open ones
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("open: no interval" in t and "fewer than 3 values" in t for t in legend)
    assert any("95% CI" in t for t in legend)


def test_no_interval_from_two_values_even_if_the_table_has_one(tmp_path):
    """An older summary with a t-interval from 2 values: drawn open, without its bar."""
    summary = pd.DataFrame({"incident_velocity": [1.0, 3.0], "moisture": [0.0, 0.0], "impacts": [2, 5],
                            "e_r_mean": [0.5, 0.6], "e_r_ci95_low": [0.1, 0.55], "e_r_ci95_high": [0.9, 0.65],
                            "e_r_count": [2, 5]})
    fig = new_figure((7, 4))
    ax = fig.add_subplot()
    (series,) = F.draw_vs_velocity(ax, summary, "e_r")
    assert (series.filled, series.open) == (1, 1)
    assert [round(x) for x in _bars(ax)] == [3]
    assert F.plot_vs_velocity(summary, "e_r", tmp_path / "e_r.png").exists()


def test_all_cases_without_interval_have_no_ci_entry():
    summary = summary_table(_runs({(1.0, 0.0): 1, (3.0, 0.0): 2, (1.0, 0.03): 1}))
    assert summary["e_r_ci95_low"].isna().all()
    fig = new_figure((7, 4))
    ax = fig.add_subplot()
    drawn = F.draw_vs_velocity(ax, summary, "e_r")
    assert sum(d.filled for d in drawn) == 0 and sum(d.open for d in drawn) == 3
    assert _bars(ax) == [] and not any(o is False for *_, o in _markers(ax))
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert not any("95% CI" in t for t in legend) and any("open: no interval" in t for t in legend)


@pytest.mark.parametrize("obs", ["energy_ratio", "n_ej", "v_ej"])
def test_every_summary_figure_marks_missing_intervals(obs):
    summary = summary_table(_runs({(1.0, 0.0): 1, (3.0, 0.0): 4}))
    fig = new_figure((7, 4))
    ax = fig.add_subplot()
    drawn = F.draw_vs_velocity(ax, summary, obs)
    # n_ej and v_ej are constant here (zero spread): the interval is a point, still a "bar"
    assert drawn[0].open == 1 and drawn[0].filled == 1


# -------------------- folded in from tests/test_figures_panels.py (before the tests mirrored the packages)
# Figures 4-6 with one panel per moisture level: which runs (one repeat, V_in nearest 5 m/s), at which
# times (each run's impact time + delay), one shared colour scale, and the record in figures.json; and
# the package's structure (no campaign import, short functions).


@pytest.fixture
def fast_panels(monkeypatch):
    monkeypatch.setattr(F, "DPI", 60)


@pytest.fixture
def drawn(monkeypatch):
    """The matplotlib figures plot_scenes saves, by file name (to count their panels)."""
    figures = {}
    real = snapshot.save

    def keep(fig, out_path, tight=False):
        figures[Path(out_path).name] = fig
        return real(fig, out_path, tight)

    monkeypatch.setattr(snapshot, "save", keep)
    return figures


def _panels_of(fig):
    """The picture axes of a figure (not the colour bar), visible ones only."""
    return [ax for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"]


# (run id, V_in, w, repeat, bed index, impact time) -- repeat 1 has all three moisture levels at 5 m/s,
# repeat 0 lacks w = 0.01; the runs at 3 m/s are complete but farther from 5 m/s
RUNS = [
    ("a_r0_w0", 5.0, 0.0, 0, 0, 0.0010),
    ("b_r0_w3", 5.0, 0.03, 0, 0, 0.0011),
    ("c_r1_w0", 5.0, 0.0, 1, 0, 0.0020),
    ("d_r1_w1", 5.0, 0.01, 1, 0, 0.0023),
    ("e_r1_w3", 5.0, 0.03, 1, 0, 0.0026),
    ("f_v3_w0", 3.0, 0.0, 0, 0, 0.0030),
    ("g_v3_w1", 3.0, 0.01, 0, 0, 0.0030),
    ("h_v3_w3", 3.0, 0.03, 0, 0, 0.0030),
]


def _panel_workspace(root: Path, runs=RUNS, t_end_s: float = 0.02, bed_in_table: bool = False) -> Path:
    """A workspace whose runs table and run folders are RUNS (dumps of tests/analysis/figures/test_figures.py; the
    statepoints carry repeat and bed_index, each splash.json its impact time)."""
    ws = root / "ws"
    (ws / "tables").mkdir(parents=True)
    rows = []
    for k, (rid, v, w, rep, bed, t_imp) in enumerate(runs):
        run = H.write_run(ws / "cases", rid, v, w, n_x=30, n_rows=6, seed=k)
        sp = json.loads((run / "statepoint.json").read_text())
        sp.update(repeat=rep, bed_index=bed)
        (run / "statepoint.json").write_text(json.dumps(sp))
        (run / "splash.json").write_text(json.dumps({"impact_time_s": t_imp, "t_end_s": t_end_s}))
        rows.append({"run_id": rid, "case_id": f"c{v:g}_{w:g}", "incident_velocity": v, "moisture": w,
                     "repeat": rep, "bed_id": f"bed{bed}", "e_r": 0.5, "n_ej": 3, "v_ej": 0.2,
                     "energy_ratio": 2.0, **({"bed_index": bed} if bed_in_table else {})})
    pd.DataFrame(rows).to_parquet(ws / "tables" / "runs.parquet", index=False)
    return ws


def test_panels_same_repeat_one_per_moisture(tmp_path, fast_panels, drawn):
    ws = _panel_workspace(tmp_path)
    panels = F.select_panels(ws, pd.read_parquet(ws / "tables" / "runs.parquet"))
    # V_in 5 m/s, the repeat with every moisture level, one run per w, by ascending w
    assert [p.run_id for p in panels] == ["c_r1_w0", "d_r1_w1", "e_r1_w3"]
    assert {p.repeat for p in panels} == {1} and {p.bed_index for p in panels} == {0}
    assert {p.incident_velocity for p in panels} == {5.0}
    # each at its own impact time + 10 ms
    assert [p.time_s for p in panels] == pytest.approx([0.012, 0.0123, 0.0126])
    assert [p.delay_s for p in panels] == [F.SPLASH_VIEW_DELAY_S] * 3
    # choose_run (the VTK export's run) is one of them: the wettest
    assert F.choose_run(ws, pd.read_parquet(ws / "tables" / "runs.parquet")) == ws / "cases" / "e_r1_w3"

    paths = F.draw_all(ws)
    assert {p.name for p in paths} >= {F.FIGURE_FILES[k] for k in ("grains_speed", "contact_forces", "force_chains")}
    meta = json.loads((ws / "figures" / F.META_FILE).read_text())
    assert [p["run_id"] for p in meta["panels"]] == ["c_r1_w0", "d_r1_w1", "e_r1_w3"]
    assert meta["figures"][F.FIGURE_FILES["grains_speed"]] == ["c_r1_w0", "d_r1_w1", "e_r1_w3"]
    assert [p["requested_time_s"] for p in meta["panels"]] == pytest.approx([0.012, 0.0123, 0.0126])
    assert [p["time_s"] for p in meta["panels"]] == pytest.approx([0.01] * 3)  # the nearest snapshot
    assert [p["after_impact_s"] for p in meta["panels"]] == pytest.approx([0.008, 0.0077, 0.0074])
    assert meta["run"]["run_id"] == "e_r1_w3" and meta["selection"]["moisture_not_shown"] == []

    for kind in ("grains_speed", "contact_forces", "force_chains"):
        axes = _panels_of(drawn[F.FIGURE_FILES[kind]])
        assert len(axes) == 3, kind
        titles = [ax.get_title() for ax in axes]
        assert [t.split(",")[0] for t in titles] == ["w = 0 kg/kg", "w = 0.01 kg/kg", "w = 0.03 kg/kg"]
        assert len({ax.get_xlim() for ax in axes}) == 1 and len({ax.get_ylim() for ax in axes}) == 1  # one window size
    # one colour scale over the panels, where the colour is one quantity (speed, |F|)
    for kind in ("grains_speed", "contact_forces"):
        fig = drawn[F.FIGURE_FILES[kind]]
        norms = {(c.norm.vmin, c.norm.vmax) for ax in _panels_of(fig) for c in ax.collections if c.get_array() is not None}
        assert len(norms) == 1, kind
        assert sum(ax.get_label() == "<colorbar>" for ax in fig.axes) == 1


def test_panel_times_delay_clip_and_explicit(tmp_path, fast_panels):
    ws = _panel_workspace(tmp_path, t_end_s=0.0045)
    runs = pd.read_parquet(ws / "tables" / "runs.parquet")
    # delay after each run's impact, clipped to the run's end
    short = F.select_panels(ws, runs, delay_s=0.002)
    assert [p.time_s for p in short] == pytest.approx([0.004, 0.0043, 0.0045])
    F.draw_all(ws, delay_s=0.002)
    meta = json.loads((ws / "figures" / F.META_FILE).read_text())
    assert [p["time_s"] for p in meta["panels"]] == pytest.approx([0.005] * 3)  # nearest snapshot to each
    # an explicit time is a time after launch, the same for every panel
    F.draw_all(ws, time_s=0.0001)
    meta = json.loads((ws / "figures" / F.META_FILE).read_text())
    assert [p["requested_time_s"] for p in meta["panels"]] == pytest.approx([0.0001] * 3)
    assert [p["time_s"] for p in meta["panels"]] == [0.0] * 3
    assert meta["selection"]["explicit_time_s"] == 0.0001 and meta["selection"]["delay_after_impact_s"] is None
    # no splash.json: the last snapshot
    (ws / "cases" / "c_r1_w0" / "splash.json").unlink()
    assert selection.view_time(ws / "cases" / "c_r1_w0", None) == (None, None, None)


def test_panels_hold_bed_index_fixed(tmp_path, fast_panels):
    """The runs of one repeat on another bed (bed_index from statepoint.json) do not mix in."""
    runs = [r if r[0] != "d_r1_w1" else ("d_r1_w1", 5.0, 0.01, 1, 1, 0.0023) for r in RUNS]
    ws = _panel_workspace(tmp_path, runs)
    panels = F.select_panels(ws, pd.read_parquet(ws / "tables" / "runs.parquet"))
    # repeat 0 / bed 0 and repeat 1 / bed 0 both have two levels: the lowest repeat wins
    assert [p.run_id for p in panels] == ["a_r0_w0", "b_r0_w3"]
    F.draw_all(ws)
    meta = json.loads((ws / "figures" / F.META_FILE).read_text())
    assert meta["selection"]["moisture_not_shown"] == [0.01]
    # a bed_index column of the runs table is used as it is
    ws2 = _panel_workspace(tmp_path / "t", runs, bed_in_table=True)
    assert [p.run_id for p in F.select_panels(ws2, pd.read_parquet(ws2 / "tables" / "runs.parquet"))] == \
        ["a_r0_w0", "b_r0_w3"]


def test_case_run_id_draws_one_run(tmp_path, fast_panels, drawn):
    ws = _panel_workspace(tmp_path)
    runs = pd.read_parquet(ws / "tables" / "runs.parquet")
    (panel,) = F.select_panels(ws, runs, "d_r1_w1")
    assert panel.run_id == "d_r1_w1" and panel.time_s == pytest.approx(0.0123) and panel.repeat == 1
    F.draw_all(ws, case_run_id="d_r1_w1", time_s=0.0042)
    meta = json.loads((ws / "figures" / F.META_FILE).read_text())
    assert [p["run_id"] for p in meta["panels"]] == ["d_r1_w1"] and meta["run"]["time_s"] == pytest.approx(0.005)
    fig = drawn[F.FIGURE_FILES["grains_speed"]]
    (ax,) = _panels_of(fig)
    assert "run d_r1_w1" in ax.get_title() and "Fig. 4" in ax.get_title()  # the single panel as before
    with pytest.raises(FileNotFoundError):
        F.select_panels(ws, runs, "nope")


def test_one_moisture_level_is_one_panel(tmp_path, fast_panels, drawn):
    ws = _panel_workspace(tmp_path, [r for r in RUNS if r[2] == 0.0])
    F.draw_all(ws)
    assert len(_panels_of(drawn[F.FIGURE_FILES["grains_speed"]])) == 1
    assert [p["run_id"] for p in json.loads((ws / "figures" / F.META_FILE).read_text())["panels"]] == ["a_r0_w0"]


def test_panel_drawers_take_an_axes(tmp_path, fast_panels):
    """Each one-impact figure draws into a given Axes, on a scale shared by several panels."""
    from analysis.figures.style import new_figure

    cases = tmp_path / "cases"
    views = [F.load_run(H.write_run(cases, name, 5.0, w, seed=k)) for k, (name, w) in enumerate([("dry", 0.0), ("wet", 0.03)])]
    contacts = [F.run_contacts(v.run_dir, v) for v in views]
    scenes = [F.run_scene(v, contacts=c) for v, c in zip(views, contacts)]
    fig = new_figure((10, 8))
    grid = fig.subplots(3, 2)
    for row, (draw, scale) in zip(grid, ((F.draw_grains_speed, F.speed_scale(scenes)),
                                         (F.draw_contact_forces, F.force_scale(scenes)),
                                         (F.draw_force_chains, F.chain_scale(scenes)))):
        arts = [draw(ax, sc, scale) for ax, sc in zip(row, scenes)]
        assert all(a.notes for a in arts)
    assert all(len(ax.collections) for ax in grid.ravel())
    speeds = F.speed_scale(scenes)
    assert speeds.norm.vmax == max(F.speed_scale([s]).norm.vmax for s in scenes)
    fig.savefig(tmp_path / "grid.png", dpi=40)


def _module_files():
    pkg = Path(F.__file__).parent
    return sorted(pkg.glob("*.py")) + [pkg.parent / "report.py"]


def test_package_modules_standalone_and_short():
    """No module of analysis.figures (nor analysis.report) imports campaign; no function is over 60 lines."""
    names = {p.name for p in Path(F.__file__).parent.glob("*.py")}
    assert {"__init__.py", "style.py", "summary.py", "snapshot.py", "selection.py"} <= names
    for path in _module_files():
        tree = ast.parse(path.read_text())
        imported = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
        imported += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level == 0]
        assert not [m for m in imported if m.split(".")[0] == "campaign"], path
        long = [(n.name, n.end_lineno - n.lineno + 1) for n in ast.walk(tree)
                if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.end_lineno - n.lineno + 1 > 60]
        assert not long, (path, long)


def test_old_names_still_there():
    """Every name the single-module analysis.figures had is still importable from the package."""
    for name in ("G_M_S2", "FIGURE_FILES", "META_FILE", "PAIR_KEYWORDS", "Window", "RunView", "plot_vs_velocity",
                 "fig07_energy_ratio", "fig08_restitution", "fig09_ejection_speed", "fig10_ejected_number",
                 "load_run", "crater_window", "contact_frame", "load_contacts", "plot_grains_speed",
                 "plot_contact_forces", "plot_force_chains", "fig04_grains_speed", "fig05_contact_forces",
                 "fig06_force_chains", "fig_ejecta_speed_hist", "choose_run", "draw_all", "DPI", "STYLE",
                 "COMPRESSION_COLOUR", "TENSION_COLOUR", "_SERIES_COLOURS", "_SERIES_MARKERS", "_mean_diameter"):
        assert hasattr(F, name), name
    from analysis.figures import DPI, choose_run, draw_all  # noqa: F401  (campaign/commands.py, report.py)
