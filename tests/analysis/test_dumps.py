"""Tests of analysis.dumps on real LIGGGHTS 3.8.0 output (tests/fixtures/dumps/, made by
make_fixtures.in with the Debian binary) and on broken copies made here."""

from __future__ import annotations

import gzip
import pickle
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis.dumps import (
    DumpFormatError,
    LocalSnapshot,
    Snapshot,
    TimestepNotFoundError,
    iter_dump,
    iter_local_dump,
    pair_gran_local_columns,
    read_dump,
    read_dump_at,
    read_dump_stacked,
    read_last_local_snapshot,
    read_local_dump,
    read_vtk,
    write_vtk,
)

FIX = Path(__file__).parents[1] / "fixtures" / "dumps"
ATOMS = FIX / "atoms.dump"
PAIRS = FIX / "pairs.dump"
VTK_LEGACY = FIX / "atoms_200.vtk"  # dump custom/vtk, legacy POLYDATA
VTK_XML = FIX / "atoms_200.vtu"  # dump custom/vtk, XML UnstructuredGrid
VTK_ATOM = FIX / "atomvtk_200.vtk"  # dump atom/vtk: XML although named .vtk

ATOM_COLUMNS = "id type radius mass x y z vx vy vz fx fy fz omegax omegay omegaz".split()
TIMESTEPS = list(range(0, 401, 50))
LEAD_KEYWORDS = "pos id force force_normal force_tangential delta".split()
LEAD_COLUMNS = (
    "x1 y1 z1 x2 y2 z2 id1 id2 periodic fx fy fz fnx fny fnz ftx fty ftz delta".split()
)
BOX = np.array([[-1e-3, 1e-3], [-5e-4, 5e-4], [0.0, 2e-3]])
# from scene.data: id -> (type, diameter, density, x, y, z, vx, vy, vz)
SCENE = {
    1: (1, 2.5e-4, 2650, -1.3e-4, 0, 1.25e-4, 0, 0, 0),
    2: (1, 2.5e-4, 2650, 1.3e-4, 0, 1.25e-4, 0, 0, 0),
    3: (1, 2.5e-4, 2650, 0.0, 0, 3.3971e-4, 0, 0, -0.01),
    4: (1, 2.5e-4, 2650, 5.5e-4, 0, 1.25e-4, 0, 0, 0),
    5: (2, 3.0e-4, 2500, 8.5e-4, 0, 6e-4, -1.0, 0, -1.5),
    6: (1, 2.5e-4, 2650, 8.7e-4, 0, 1.25e-4, 0.05, 0, 0),
    7: (1, 2.5e-4, 2650, -8.71e-4, 0, 1.25e-4, -0.05, 0, 0),
}
ENTRIES_PER_STEP = {0: 0, 50: 0, 100: 1, 150: 2, 200: 1, 250: 0, 300: 0, 350: 0, 400: 0}
ATOM_LINES = 16  # lines per snapshot of atoms.dump: 9 header lines + 7 atoms


def _lines(path: Path) -> list[str]:
    return path.read_text().splitlines(keepends=True)


def _write(tmp_path: Path, lines: list[str], name: str = "broken.dump") -> Path:
    p = tmp_path / name
    p.write_text("".join(lines))
    return p


def _error(path: Path, reader=read_dump, **kw) -> DumpFormatError:
    with pytest.raises(DumpFormatError) as info:
        reader(path, **kw)
    err = info.value
    assert err.path == str(path)
    assert str(path) in str(err) and f":{err.line}:" in str(err)
    return err


# --------------------------------------------------------------------------- dump custom


def test_dump_custom_fixture_structure():
    snaps = read_dump(ATOMS)
    assert [s.timestep for s in snaps] == TIMESTEPS
    for s in snaps:
        assert isinstance(s, Snapshot)
        assert s.natoms == 7
        assert list(s.atoms.columns) == ATOM_COLUMNS
        assert s.atoms["id"].tolist() == [1, 2, 3, 4, 5, 6, 7]  # file order is 7 1 2 4 6 3 5
        assert s.atoms["id"].dtype == np.int64 and s.atoms["type"].dtype == np.int64
        assert all(s.atoms[c].dtype == np.float64 for c in ATOM_COLUMNS[2:])
        assert s.box_m.shape == (3, 2) and s.box_m.dtype == np.float64
        np.testing.assert_array_equal(s.box_m, BOX)
        assert s.boundary == ("pp", "ff", "ff")
        assert s.atoms["type"].tolist() == [SCENE[i][0] for i in range(1, 8)]
        np.testing.assert_array_equal(s.atoms["radius"], [SCENE[i][1] / 2 for i in range(1, 8)])
        # planar monolayer stays planar
        assert (s.atoms["y"] == 0).all() and (s.atoms["vy"] == 0).all()


def test_dump_custom_values_by_construction():
    s0 = read_dump(ATOMS)[0]
    a = s0.atoms.set_index("id")
    for i, (_t, d, rho, x, y, z, vx, vy, vz) in SCENE.items():
        mass = rho * 4.0 / 3.0 * np.pi * (d / 2) ** 3
        assert a.loc[i, "mass"] == pytest.approx(mass, rel=1e-5)  # %g: 6 digits
        assert (a.loc[i, "x"], a.loc[i, "y"], a.loc[i, "z"]) == pytest.approx((x, y, z), abs=1e-12)
        assert (a.loc[i, "vx"], a.loc[i, "vy"], a.loc[i, "vz"]) == pytest.approx((vx, vy, vz), abs=1e-12)
    # gravity on an isolated grain: fz = -m g
    assert a.loc[4, "fz"] == pytest.approx(-a.loc[4, "mass"] * 9.81, rel=1e-5)


def test_iter_dump_streams():
    it = iter_dump(ATOMS)
    first = next(it)
    assert first.timestep == 0
    assert sum(1 for _ in it) == len(TIMESTEPS) - 1


def test_read_dump_stacked_is_the_snapshots_concatenated():
    snaps = read_dump(ATOMS)
    stacked = read_dump_stacked(ATOMS)
    expected = pd.concat([s.atoms.assign(timestep=s.timestep) for s in snaps], ignore_index=True)
    pd.testing.assert_frame_equal(stacked, expected)
    assert stacked.id.dtype == np.int64 and sorted(set(stacked.timestep)) == TIMESTEPS


def test_read_dump_stacked_refuses_a_snapshot_with_other_columns_and_reads_an_empty_file(tmp_path):
    lines = _lines(ATOMS)
    second = lines[ATOM_LINES:2 * ATOM_LINES]
    second[8] = second[8].replace(" vx", " wx")
    err = _error(_write(tmp_path, lines[:ATOM_LINES] + second), reader=read_dump_stacked)
    assert "differ from the first snapshot" in str(err)
    assert read_dump_stacked(_write(tmp_path, [], "empty.dump")).empty


def test_read_dump_at():
    s = read_dump_at(ATOMS, 150)
    assert s.timestep == 150 and s.natoms == 7
    full = {x.timestep: x for x in read_dump(ATOMS)}
    pd.testing.assert_frame_equal(s.atoms, full[150].atoms)
    with pytest.raises(TimestepNotFoundError) as info:
        read_dump_at(ATOMS, 151)
    assert isinstance(info.value, KeyError)
    msg = str(info.value)
    assert "151" in msg and str(ATOMS) in msg and "0, 50, 100, 150, 200, 250, 300, 350, 400" in msg
    assert info.value.available == TIMESTEPS


def test_gzipped_dump(tmp_path):
    gz = tmp_path / "atoms.dump.gz"
    with gzip.open(gz, "wb") as f:
        f.write(ATOMS.read_bytes())
    a, b = read_dump(gz), read_dump(ATOMS)
    assert [s.timestep for s in a] == TIMESTEPS
    pd.testing.assert_frame_equal(a[-1].atoms, b[-1].atoms)


def test_compute_and_fix_columns_keep_header_names(tmp_path):
    text = (
        "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp ff ff\n"
        "0 1\n0 2\n0 3\nITEM: ATOMS id type x c_foo[1] f_bar[0] v_ke\n"
        "3 1 0.3 3e-3 0.1 nan\n1 2 0.1 1e-3 0.1 1\n2 1 0.2 -0 0.1 2\n"
    )
    p = tmp_path / "cf.dump"
    p.write_text(text)
    err = _error(p)  # nan is refused by default
    assert err.line == 10 and "v_ke" in str(err)
    (s,) = read_dump(p, allow_nan=True)
    assert list(s.atoms.columns) == ["id", "type", "x", "c_foo[1]", "f_bar[0]", "v_ke"]
    assert s.atoms["id"].tolist() == [1, 2, 3]
    assert s.atoms["c_foo[1]"].tolist() == [1e-3, 0.0, 3e-3]
    assert np.isnan(s.atoms["v_ke"].iloc[2])


def test_empty_and_trailing_blank(tmp_path):
    assert read_dump(_write(tmp_path, [], "empty.dump")) == []
    p = _write(tmp_path, _lines(ATOMS) + ["\n", "\n"])
    assert len(read_dump(p)) == len(TIMESTEPS)
    s = read_dump(
        _write(tmp_path, ["ITEM: TIMESTEP\n", "5\n", "ITEM: NUMBER OF ATOMS\n", "0\n", "ITEM: BOX BOUNDS pp ff ff\n",
                          "0 1\n", "0 1\n", "0 1\n", "ITEM: ATOMS id type x\n"], "zero.dump")
    )
    assert s[0].natoms == 0 and list(s[0].atoms.columns) == ["id", "type", "x"]


# --------------------------------------------------------------------------- broken dump custom


def test_truncated_mid_atoms_at_end(tmp_path):
    lines = _lines(ATOMS)
    cut = 3 * ATOM_LINES + 12  # 4th snapshot (t=150) keeps 3 of its 7 atom lines
    p = _write(tmp_path, lines[:cut])
    err = _error(p)
    assert err.line == cut + 1 and "truncated" in str(err) and "3 of the 7" in str(err)
    assert f"announced at line {3 * ATOM_LINES + 4}" in str(err)
    # the complete snapshots before come out of the stream first
    got = []
    with pytest.raises(DumpFormatError):
        for s in iter_dump(p):
            got.append(s.timestep)
    assert got == [0, 50, 100]


def test_truncated_mid_line(tmp_path):
    lines = _lines(ATOMS)
    n = 2 * ATOM_LINES + 12
    p = _write(tmp_path, lines[: n - 1] + [lines[n - 1][:25]])  # last line cut in the middle
    err = _error(p)
    assert err.line == n + 1 and "truncated" in str(err) and f"line {n} is incomplete" in str(err)
    # the same cut line followed by the rest of the file
    p = _write(tmp_path, lines[: n - 1] + [lines[n - 1][:25] + "\n"] + lines[n:])
    err = _error(p)
    assert err.line == n and "expected 16 values" in str(err)


def test_truncated_in_header(tmp_path):
    p = _write(tmp_path, _lines(ATOMS)[: ATOM_LINES + 6])  # ends after the x bounds
    err = _error(p)
    assert err.line == ATOM_LINES + 7 and "y bounds" in str(err)


def test_snapshot_cut_short_by_next_one(tmp_path):
    lines = _lines(ATOMS)
    del lines[ATOM_LINES + 12]  # one atom line fewer in the t=50 snapshot
    p = _write(tmp_path, lines)
    err = _error(p)
    # the 7th "atom" line is the next ITEM: TIMESTEP
    assert err.line == 2 * ATOM_LINES and "ITEM: TIMESTEP" in str(err)
    assert lines[err.line - 1].startswith("ITEM: TIMESTEP")


def test_number_of_atoms_too_small(tmp_path):
    lines = _lines(ATOMS)
    assert lines[ATOM_LINES + 3] == "7\n"
    lines[ATOM_LINES + 3] = "6\n"
    err = _error(_write(tmp_path, lines))
    assert err.line == 2 * ATOM_LINES and "ITEM: TIMESTEP" in str(err)  # the 7th atom line


def test_number_of_atoms_too_large(tmp_path):
    lines = _lines(ATOMS)
    lines[3] = "8\n"
    err = _error(_write(tmp_path, lines))
    assert err.line == ATOM_LINES + 1  # the ITEM: TIMESTEP taken as 8th atom line


def test_non_numeric_value(tmp_path):
    lines = _lines(ATOMS)
    k = 4 * ATOM_LINES + 13  # 1-based line number of an atom line of t=200
    tok = lines[k - 1].split()
    tok[7] = "abc"  # vx
    lines[k - 1] = " ".join(tok) + " \n"
    err = _error(_write(tmp_path, lines))
    assert err.line == k and "'abc'" in str(err) and "'vx'" in str(err)


def test_dropped_column(tmp_path):
    lines = _lines(ATOMS)
    k = 5 * ATOM_LINES + 10
    tok = lines[k - 1].split()
    del tok[5]
    lines[k - 1] = " ".join(tok) + "\n"
    err = _error(_write(tmp_path, lines))
    assert err.line == k and "expected 16 values" in str(err) and "got 15" in str(err)


def test_missing_item_line(tmp_path):
    lines = _lines(ATOMS)
    k = 2 * ATOM_LINES + 5
    assert lines[k - 1].startswith("ITEM: BOX BOUNDS")
    del lines[k - 1]
    err = _error(_write(tmp_path, lines))
    assert err.line == k and "ITEM: BOX BOUNDS" in str(err)


def test_bad_timestep_and_garbage_between_snapshots(tmp_path):
    lines = _lines(ATOMS)
    lines[ATOM_LINES + 1] = "5O\n"  # letter O
    err = _error(_write(tmp_path, lines))
    assert err.line == ATOM_LINES + 2 and "timestep" in str(err)
    lines = _lines(ATOMS)
    lines.insert(ATOM_LINES, "garbage\n")
    err = _error(_write(tmp_path, lines))
    assert err.line == ATOM_LINES + 1 and "ITEM: TIMESTEP" in str(err)


def test_duplicate_id_and_fractional_type(tmp_path):
    lines = _lines(ATOMS)
    tok = lines[10].split()  # line 11: atom 1
    tok[0] = "7"
    lines[10] = " ".join(tok) + "\n"
    err = _error(_write(tmp_path, lines))
    assert err.line == 11 and "twice" in str(err)
    lines = _lines(ATOMS)
    tok = lines[11].split()
    tok[1] = "1.5"
    lines[11] = " ".join(tok) + "\n"
    err = _error(_write(tmp_path, lines))
    assert err.line == 12 and "'type'" in str(err)


def test_read_dump_at_sees_broken_structure(tmp_path):
    lines = _lines(ATOMS)
    del lines[12]  # t=0 snapshot one atom short
    p = _write(tmp_path, lines)
    with pytest.raises(DumpFormatError) as info:
        read_dump_at(p, 400)
    assert info.value.line == ATOM_LINES


def test_wrong_kind_of_dump():
    err = _error(PAIRS)
    assert err.line == 3 and "iter_local_dump" in str(err)
    err = _error(ATOMS, read_local_dump)
    assert err.line == 3 and "iter_dump" in str(err)


def test_error_pickles():
    e = DumpFormatError("f.dump", 12, "bad")
    e2 = pickle.loads(pickle.dumps(e))
    assert (e2.path, e2.line, str(e2)) == ("f.dump", 12, str(e))
    t = pickle.loads(pickle.dumps(TimestepNotFoundError("f", 3, [1, 2])))
    assert t.available == [1, 2] and "1, 2" in str(t)


# --------------------------------------------------------------------------- dump local


def test_pair_gran_local_columns_for_lead_keywords():
    assert pair_gran_local_columns(LEAD_KEYWORDS) == LEAD_COLUMNS
    assert len(LEAD_COLUMNS) == 19
    # fixed order, whatever the keyword order (checked on the binary)
    assert pair_gran_local_columns(LEAD_KEYWORDS[::-1]) == LEAD_COLUMNS
    assert pair_gran_local_columns(" ".join(LEAD_KEYWORDS)) == LEAD_COLUMNS


def test_pair_gran_local_columns_counts():
    # column counts measured on LIGGGHTS 3.8.0 (largest c_pgl[N] accepted by dump local)
    counts = {"pos": 6, "vel": 6, "id": 3, "force": 3, "force_normal": 3, "force_tangential": 3,
              "torque": 3, "history": 3, "contactArea": 1, "contactPoint": 3, "delta": 1}
    for kw, n in counts.items():
        assert len(pair_gran_local_columns([kw])) == n, kw
    assert len(pair_gran_local_columns([])) == 25  # the default set
    every = pair_gran_local_columns(list(counts))
    assert len(every) == 35
    assert every[-5:] == ["contact_area", "delta", "cpx", "cpy", "cpz"]  # delta before contactPoint
    assert pair_gran_local_columns(["history"], history_size=4) == ["bridge", "shearx", "sheary", "shearz"]
    assert pair_gran_local_columns(["history"], history_size=2) == ["history1", "history2"]
    with pytest.raises(ValueError, match="ms_id"):
        pair_gran_local_columns(["pos", "ms_id"])


def test_local_dump_header_names():
    snaps = read_local_dump(PAIRS)
    assert [s.timestep for s in snaps] == TIMESTEPS
    for s in snaps:
        assert isinstance(s, LocalSnapshot)
        assert list(s.entries.columns) == [f"c_pgl[{k}]" for k in range(1, 20)]
        assert s.nentries == ENTRIES_PER_STEP[s.timestep]
        np.testing.assert_array_equal(s.box_m, BOX)
    # the header has exactly as many columns as the helper names
    assert len(snaps[0].entries.columns) == len(pair_gran_local_columns(LEAD_KEYWORDS))


def test_local_dump_named_columns_values():
    snaps = {s.timestep: s for s in iter_local_dump(PAIRS, pair_gran_local_columns(LEAD_KEYWORDS))}
    empty = snaps[0].entries
    assert len(empty) == 0 and list(empty.columns) == LEAD_COLUMNS
    for s in snaps.values():
        e = s.entries
        assert list(e.columns) == LEAD_COLUMNS
        assert e["id1"].dtype == np.int64 and e["periodic"].dtype == np.int64
        assert e["x1"].dtype == np.float64
        if len(e):
            assert (e["delta"] > 0).all()
            np.testing.assert_allclose(e[["fnx", "fny", "fnz"]].to_numpy() + e[["ftx", "fty", "ftz"]].to_numpy(),
                                       e[["fx", "fy", "fz"]].to_numpy(), rtol=1e-5, atol=1e-12)
    # atoms 6 and 7 meet across the periodic x boundary at t = 100
    p = snaps[100].entries.iloc[0]
    assert (p["id1"], p["id2"], p["periodic"]) == (7, 6, 1)
    assert p["fx"] > 0  # force on id1 (atom 7, right of the image of 6) points to +x
    # atom 3 lands on atoms 1 and 2
    assert sorted(zip(snaps[150].entries["id1"], snaps[150].entries["id2"])) == [(1, 3), (2, 3)]
    assert snaps[150].entries["periodic"].tolist() == [0, 0]
    # the projectile (5) hits atom 4 at t = 200; normal force on id1 points from id2 to id1
    e = snaps[200].entries.iloc[0]
    assert (e["id1"], e["id2"]) == (4, 5)
    n = np.array([e["x2"] - e["x1"], e["y2"] - e["y1"], e["z2"] - e["z1"]])
    fn = np.array([e["fnx"], e["fny"], e["fnz"]])
    assert np.linalg.norm(np.cross(n, fn)) < 1e-4 * np.linalg.norm(n) * np.linalg.norm(fn)
    assert np.dot(n, fn) < 0
    # the overlap agrees with the positions and the radii (1.25e-4 + 1.5e-4)
    assert e["delta"] == pytest.approx(2.75e-4 - np.linalg.norm(n), abs=2e-9)


def test_local_dump_errors(tmp_path):
    err = _error(PAIRS, read_local_dump, columns=LEAD_COLUMNS[:-1])
    assert err.line == 9 and "19 columns in the header but 18" in str(err)
    lines = _lines(PAIRS)
    # drop the last value of the single t=100 entry (line 28)
    assert lines[27].split()[6:9] == ["7", "6", "1"]
    lines[27] = " ".join(lines[27].split()[:-1]) + "\n"
    err = _error(_write(tmp_path, lines), read_local_dump)
    assert err.line == 28 and "expected 19 values" in str(err)
    # an entry cut off the t=150 snapshot
    lines = _lines(PAIRS)
    del lines[38]
    err = _error(_write(tmp_path, lines), read_local_dump)
    assert err.line == 39 and "ITEM: TIMESTEP" in str(err)
    # truncated right after an ENTRIES header that announced 2 entries
    err = _error(_write(tmp_path, _lines(PAIRS)[:37]), read_local_dump)
    assert err.line == 38 and "truncated" in str(err)
    # a fractional particle id
    lines = _lines(PAIRS)
    tok = lines[27].split()
    tok[6] = "7.5"
    lines[27] = " ".join(tok) + "\n"
    err = _error(_write(tmp_path, lines), read_local_dump, columns=LEAD_COLUMNS)
    assert err.line == 28 and "'id1'" in str(err)


# --------------------------------------------------------------------------- VTK


@pytest.mark.parametrize("path", [VTK_LEGACY, VTK_XML])
def test_read_vtk_custom(path):
    df = read_vtk(path)
    assert list(df.columns) == ["x", "y", "z", "id", "type", "mass", "v_x", "v_y", "v_z",
                                "f_x", "f_y", "f_z", "radius", "omega_x", "omega_y", "omega_z"]
    assert df["id"].tolist() == [1, 2, 3, 4, 5, 6, 7] and df["id"].dtype == np.int64
    np.testing.assert_array_equal(df["radius"], [SCENE[i][1] / 2 for i in range(1, 8)])
    ref = read_dump_at(ATOMS, 200).atoms
    for vtk_col, dump_col in [("x", "x"), ("z", "z"), ("v_x", "vx"), ("v_z", "vz"), ("f_z", "fz"),
                              ("omega_y", "omegay"), ("mass", "mass"), ("type", "type")]:
        # points are float32 in every LIGGGHTS VTK flavour; the text dump has 6 digits
        np.testing.assert_allclose(df[vtk_col], ref[dump_col], rtol=1e-5, atol=1e-9, err_msg=vtk_col)
    assert (df["y"] == 0).all()


def test_read_vtk_atom_style():
    df = read_vtk(VTK_ATOM)
    assert df["id"].tolist() == [1, 2, 3, 4, 5, 6, 7]
    assert {"radii", "type", "mass", "velocity_lin_x", "velocity_ang_y", "force_z"} <= set(df.columns)
    np.testing.assert_allclose(df["velocity_lin_x"], read_vtk(VTK_XML)["v_x"], rtol=1e-12)


def test_read_vtk_rejects(tmp_path):
    with pytest.raises(DumpFormatError, match="not a VTK file"):
        read_vtk(ATOMS)
    vtp = tmp_path / "p.vtp"
    vtp.write_text('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1">\n</VTKFile>\n')
    with pytest.raises(DumpFormatError, match="PolyData"):
        read_vtk(vtp)


@pytest.mark.parametrize("binary", [True, False])
def test_write_read_vtk_round_trip(tmp_path, binary):
    atoms = read_dump_at(ATOMS, 200).atoms
    out = write_vtk(tmp_path / "sub" / "a.vtu", atoms, binary=binary)
    assert out.exists() and out.read_bytes().startswith(b"<?xml")
    back = read_vtk(out)
    assert len(back) == len(atoms)
    assert back["id"].dtype == np.int64 and back["id"].tolist() == atoms["id"].tolist()
    for c in ["x", "y", "z", "radius", "mass", "type"]:
        np.testing.assert_array_equal(back[c], atoms[c], err_msg=c)
    for name, comps in {"v": ("vx", "vy", "vz"), "f": ("fx", "fy", "fz"),
                        "omega": ("omegax", "omegay", "omegaz")}.items():
        for axis, c in zip("xyz", comps):
            np.testing.assert_array_equal(back[f"{name}_{axis}"], atoms[c], err_msg=c)
    assert not {"vx", "fx", "omegax"} & set(back.columns)


def test_write_vtk_options(tmp_path):
    atoms = read_dump(ATOMS)[0].atoms
    out = write_vtk(tmp_path / "b.vtu", atoms, vector_columns={"vel": ("vx", "vy", "vz")},
                    scalar_columns=["id", "radius"])
    back = read_vtk(out)
    assert list(back.columns) == ["x", "y", "z", "vel_x", "vel_y", "vel_z", "id", "radius"]
    with pytest.raises(KeyError):
        write_vtk(tmp_path / "c.vtu", atoms, vector_columns={"w": ("wx", "wy", "wz")})
    with pytest.raises(ValueError):
        write_vtk(tmp_path / "c.vtk", atoms)


def test_fixture_files_are_small():
    assert sum(p.stat().st_size for p in FIX.iterdir()) < 100_000


def test_module_does_not_import_campaign():
    import ast

    import analysis.dumps as mod

    tree = ast.parse(Path(mod.__file__).read_text())
    names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    assert not any(x == "campaign" or x.startswith("campaign.") for x in names)


def _corruptions(lines: list[str]) -> dict[str, list[str]]:
    """Broken variants of a good dump, one fault each."""
    second_atom = ATOM_LINES + 10

    def edit(k, new):
        out = list(lines)
        out[k] = new
        return out

    return {
        "truncated": lines[:-3],
        "no final newline": lines[:-1] + [lines[-1].rstrip("\n")],
        "a word": edit(second_atom, lines[second_atom].replace("0.000125", "abc", 1)),
        "nan": edit(second_atom, lines[second_atom].replace("0.000125", "nan", 1)),
        "short row": edit(second_atom, " ".join(lines[second_atom].split()[:-2]) + "\n"),
        "long row": edit(second_atom, lines[second_atom].rstrip("\n") + " 1.0\n"),
        "id twice": edit(second_atom, lines[second_atom - 1]),
        "bad box": edit(ATOM_LINES + 5, "0.001 -0.001\n"),
        "count too high": edit(ATOM_LINES + 3, "8\n"),
        "fractional id": edit(second_atom, "2.5" + lines[second_atom][1:]),
    }


def test_read_dump_stacked_fast_path_refuses_every_fault_as_the_validating_reader_does(tmp_path):
    """read_dump and the stacked reader parse a well-formed file in one pass; any fault sends them to
    the validating reader (iter_dump), so their error is its error, at the same line."""
    lines = _lines(ATOMS)
    validating = lambda path: list(iter_dump(path))  # noqa: E731

    def outcome(reader, path):
        try:
            got = reader(path)
        except DumpFormatError as err:
            return "error", err.line, str(err)
        frame = got if isinstance(got, pd.DataFrame) else pd.concat(
            [s.atoms.assign(timestep=s.timestep) for s in got], ignore_index=True)
        return "read", len(frame), frame.to_csv()

    for name, broken in _corruptions(lines).items():
        path = _write(tmp_path, broken, name.replace(" ", "_") + ".dump")
        assert outcome(read_dump_stacked, path) == outcome(validating, path), name
        assert outcome(read_dump, path) == outcome(validating, path), name
    assert outcome(read_dump, _write(tmp_path, _corruptions(lines)["a word"], "w.dump"))[0] == "error"
    # NaN passes when asked for, through the validating reader; the values are the same as read_dump's
    nan_path = _write(tmp_path, _corruptions(lines)["nan"], "nan_ok.dump")
    stacked = read_dump_stacked(nan_path, allow_nan=True)
    expected = pd.concat([s.atoms.assign(timestep=s.timestep) for s in read_dump(nan_path, allow_nan=True)],
                         ignore_index=True)
    pd.testing.assert_frame_equal(stacked, expected)


def test_block_parser_takes_what_numpy_takes(tmp_path):
    """The fast block parser and numpy's give the same numbers on the same lines."""
    from analysis.dumps import _finite_numbers

    rng = np.random.default_rng(0)
    values = rng.normal(0, 1e-3, (50, 7))
    lines = [" ".join(f"{v:.10g}" for v in row) + " \n" for row in values]
    np.testing.assert_array_equal(_finite_numbers(lines, 7), np.loadtxt(lines, ndmin=2))
    assert _finite_numbers(lines, 6) is None and _finite_numbers(lines[:1] + ["1 2\n"], 7) is None
    assert _finite_numbers(["1 2 inf\n"], 3) is None and _finite_numbers([], 3) is None


def _same_snapshots(got, expected) -> None:
    assert [s.timestep for s in got] == [s.timestep for s in expected]
    for a, b in zip(got, expected):
        np.testing.assert_array_equal(a.box_m, b.box_m)
        assert a.boundary == b.boundary and not a.box_m.flags.writeable
        frame_a, frame_b = (a.atoms, b.atoms) if isinstance(a, Snapshot) else (a.entries, b.entries)
        pd.testing.assert_frame_equal(frame_a, frame_b)


def test_one_parse_readers_give_the_validating_readers_snapshots(tmp_path):
    """read_dump, read_local_dump and read_last_local_snapshot parse a well-formed file in one pass; what
    they give is what the validating readers give, snapshot by snapshot: the same ids in the same order
    (sorted within each snapshot, here from a file written unsorted), boxes, boundary flags and dtypes."""
    lines = _lines(ATOMS)
    shuffled = list(lines)
    shuffled[9:ATOM_LINES] = shuffled[9:ATOM_LINES][::-1]  # the first snapshot's atoms in reverse id order
    path = _write(tmp_path, shuffled, "shuffled.dump")
    got = read_dump(path)
    _same_snapshots(got, list(iter_dump(path)))
    assert list(got[0].atoms.id) == sorted(SCENE) and got[0].atoms.id.dtype == np.int64
    columns = pair_gran_local_columns(LEAD_KEYWORDS)
    every = list(iter_local_dump(PAIRS, columns))
    _same_snapshots(read_local_dump(PAIRS, columns), every)
    _same_snapshots(read_last_local_snapshot(PAIRS, columns), every[-1:])
    _same_snapshots(read_last_local_snapshot(PAIRS), list(iter_local_dump(PAIRS))[-1:])
    pairs = _lines(PAIRS)  # up to the snapshot at step 150, whose 2 contacts are then the last snapshot's
    cut = _write(tmp_path, pairs[:[k for k, ln in enumerate(pairs) if ln.startswith("ITEM: TIMESTEP")][4]], "cut.dump")
    last = read_last_local_snapshot(cut, columns)
    assert last[0].timestep == 150 and last[0].nentries == 2
    _same_snapshots(last, list(iter_local_dump(cut, columns))[-1:])


def test_one_parse_local_readers_refuse_faults_as_the_validating_reader_does(tmp_path):
    """A fault in a local dump sends the one-parse readers to the validating one: the same error at the
    same line, or (a fault in an earlier snapshot, which the last-snapshot reader does not parse) the same
    last snapshot."""
    lines = _lines(PAIRS)
    first_entry = next(k for k, ln in enumerate(lines) if not ln.startswith("ITEM") and len(ln.split()) > 3)
    columns = pair_gran_local_columns(LEAD_KEYWORDS)

    def outcome(reader, path):
        try:
            return "read", [(s.timestep, s.entries.to_csv()) for s in reader(path, columns)]
        except DumpFormatError as err:
            return "error", err.line, str(err)

    broken = {"a word": lines[:first_entry] + [lines[first_entry].replace(" ", " abc ", 1)] + lines[first_entry + 1:],
              "truncated": lines[:-1], "short row": lines[:first_entry] + ["1 2 3\n"] + lines[first_entry + 1:]}
    for name, text in broken.items():
        path = _write(tmp_path, text, name.replace(" ", "_") + ".dump")
        validating = outcome(lambda p, c: list(iter_local_dump(p, c)), path)
        assert outcome(read_local_dump, path) == validating, name
        last = outcome(read_last_local_snapshot, path)
        assert last == validating or (last[0] == "read" and validating[0] == "error"
                                      and last[1] == outcome(read_local_dump, PAIRS)[1][-1:]), name
