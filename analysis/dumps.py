"""Readers (and a VTK writer) for LIGGGHTS 3.8.0 output.

Text dumps
    ``dump custom`` (several snapshots per file): :func:`iter_dump`, :func:`read_dump`,
    :func:`read_dump_at`.  ``dump local`` (e.g. of ``compute pair/gran/local``):
    :func:`iter_local_dump`, :func:`read_local_dump`, with
    :func:`pair_gran_local_columns` to name the columns of a pair/gran/local compute.

VTK
    :func:`read_vtk` reads one ``dump custom/vtk`` or ``dump atom/vtk`` snapshot (legacy
    ``.vtk`` or XML ``.vtu``) through meshio; :func:`write_vtk` writes atoms as a ``.vtu``.

All readers stream the file, parse each block of atom/entry lines in one call to
numpy's C parser, and raise :class:`DumpFormatError` (file and 1-based line number) on
anything that does not match the LIGGGHTS layout, rather than return a wrong number.

Facts checked on the Debian ``liggghts`` 3.8.0 binary (see tests/fixtures/dumps/):

* ``dump custom`` rows are not sorted by id (the readers sort them); values are
  written with ``%g`` (6 significant digits) unless ``dump_modify format`` is used.
* ``compute pair/gran/local`` columns come in a fixed order whatever the keyword order:
  pos, vel, id, force, force_normal, force_tangential, torque, history, contactArea,
  delta, contactPoint (heatFlux last). ``force`` is the force on atom ``id1`` from
  atom ``id2``; ``force_normal`` is its projection on the line of centres.
* ``dump custom/vtk`` to ``*.vtk`` writes legacy VTK 5.1 ASCII POLYDATA (which meshio
  cannot read as such; :func:`read_vtk` converts it), to ``*.vtu`` XML UnstructuredGrid,
  to ``*.vtp`` XML PolyData (not readable by meshio). ``dump atom/vtk`` writes XML
  UnstructuredGrid even when the file is called ``*.vtk``. Point coordinates are
  stored as float32 in every flavour; legacy ``.vtk`` point data has 11 significant
  digits, ``.vtu`` point data full double precision.

This module must not import the ``campaign`` package.
"""

from __future__ import annotations

import dataclasses
import gzip
import io
import itertools
import os
import re
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO

import numpy as np
import pandas as pd

__all__ = [
    "DumpFormatError",
    "TimestepNotFoundError",
    "Snapshot",
    "LocalSnapshot",
    "iter_dump",
    "read_dump",
    "read_dump_at",
    "iter_local_dump",
    "read_local_dump",
    "pair_gran_local_columns",
    "PAIR_GRAN_LOCAL_ORDER",
    "read_vtk",
    "write_vtk",
]

PathLike = str | os.PathLike


# --------------------------------------------------------------------------- errors


class DumpFormatError(ValueError):
    """A LIGGGHTS output file does not have the expected layout.

    ``path`` is the file, ``line`` the 1-based line number where the problem was
    found (``None`` when no line applies, e.g. for binary VTK files).
    """

    def __init__(self, path: PathLike, line: int | None, message: str):
        self.path = str(path)
        self.line = line
        self.message = message
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")

    def __reduce__(self):  # keep it picklable (multiprocessing) despite the signature
        return (type(self), (self.path, self.line, self.message))


class TimestepNotFoundError(KeyError):
    """The requested timestep is not in the dump; ``available`` lists those that are."""

    def __init__(self, path: PathLike, timestep: int, available: Sequence[int]):
        self.path = str(path)
        self.timestep = timestep
        self.available = list(available)
        super().__init__(self._text())

    def _text(self) -> str:
        av = self.available
        if not av:
            listed = "none (the file has no snapshot)"
        elif len(av) <= 20:
            listed = ", ".join(map(str, av))
        else:
            listed = ", ".join(map(str, av[:10])) + f", ... ({len(av)} in all) ..., " + ", ".join(
                map(str, av[-5:])
            )
        return f"{self.path}: no snapshot at timestep {self.timestep}; available timesteps: {listed}"

    def __str__(self) -> str:  # KeyError would otherwise print the repr of the message
        return self._text()

    def __reduce__(self):
        return (type(self), (self.path, self.timestep, self.available))


# --------------------------------------------------------------------------- results


@dataclass(frozen=True, eq=False)
class Snapshot:
    """One snapshot of a ``dump custom`` file.

    ``atoms`` has one row per atom, columns named exactly as in the ``ITEM: ATOMS``
    header; ``id`` and ``type`` are int64, every other column float64; rows sorted by
    ``id`` (file order if there is no ``id`` column).  ``box_m`` is (3, 2): lo/hi per
    axis in metres (``units si``).  ``boundary`` holds the box's boundary flags as
    written in the header (e.g. ``("pp", "ff", "ff")``), empty if absent.
    """

    timestep: int
    box_m: np.ndarray
    atoms: pd.DataFrame
    boundary: tuple[str, ...] = ()

    @property
    def natoms(self) -> int:
        return len(self.atoms)


@dataclass(frozen=True, eq=False)
class LocalSnapshot:
    """One snapshot of a ``dump local`` file; ``entries`` has one row per entry
    (pair contact for pair/gran/local), in file order.  Columns ``id1``, ``id2``,
    ``periodic`` and ``index`` are int64, everything else float64."""

    timestep: int
    box_m: np.ndarray
    entries: pd.DataFrame
    boundary: tuple[str, ...] = ()

    @property
    def nentries(self) -> int:
        return len(self.entries)


# --------------------------------------------------------------------------- pair/gran/local

#: Output order of ``compute pair/gran/local`` in LIGGGHTS 3.8.0, independent of the
#: order in which the keywords are given (verified on the binary for all but heatFlux,
#: which needs fix heat/gran/conduction and is always written last by the source).
PAIR_GRAN_LOCAL_ORDER: tuple[str, ...] = (
    "pos",
    "vel",
    "id",
    "force",
    "force_normal",
    "force_tangential",
    "torque",
    "history",
    "contactArea",
    "delta",
    "contactPoint",
    "heatFlux",
)

_PGL_NAMES: dict[str, tuple[str, ...]] = {
    "pos": ("x1", "y1", "z1", "x2", "y2", "z2"),
    "vel": ("vx1", "vy1", "vz1", "vx2", "vy2", "vz2"),
    "id": ("id1", "id2", "periodic"),
    "force": ("fx", "fy", "fz"),
    "force_normal": ("fnx", "fny", "fnz"),
    "force_tangential": ("ftx", "fty", "ftz"),
    "torque": ("tqx", "tqy", "tqz"),
    "contactArea": ("contact_area",),
    "delta": ("delta",),
    "contactPoint": ("cpx", "cpy", "cpz"),
    "heatFlux": ("heat_flux",),
}

#: Keywords output when ``compute pair/gran/local`` is given none (25 columns with
#: ``tangential history``).
PAIR_GRAN_LOCAL_DEFAULT: tuple[str, ...] = (
    "pos",
    "vel",
    "id",
    "force",
    "torque",
    "history",
    "contactArea",
)

_INT_LOCAL_COLUMNS = frozenset({"id1", "id2", "periodic", "index"})
_INT_ATOM_COLUMNS = frozenset({"id", "type"})


def _history_names(history_size: int) -> tuple[str, ...]:
    if history_size == 3:  # tangential history: the tangential spring displacement
        return ("shearx", "sheary", "shearz")
    if history_size == 4:  # + capillary cohesion (easo/washino): bridge flag first
        return ("bridge", "shearx", "sheary", "shearz")
    return tuple(f"history{k}" for k in range(1, history_size + 1))


def pair_gran_local_columns(keywords: Sequence[str], history_size: int = 3) -> list[str]:
    """Column names of ``compute pair/gran/local <keywords>`` as ``dump local`` writes
    them (``c_ID[1]`` ... ``c_ID[n]``), in LIGGGHTS' fixed output order.

    ``keywords`` may be given in any order (duplicates are ignored); an empty list
    means LIGGGHTS' default set (pos vel id force torque history contactArea).
    ``history_size`` is the number of history values of the pair style: 3 for
    ``tangential history`` (named shearx/y/z), 4 when a capillary cohesion model
    (easo/washino) is added (bridge, shearx/y/z); other sizes are named history1...

    Meaning: x1..z2 are the centres of atoms id1 and id2 (remapped into the box),
    ``periodic`` is 1 for a contact across a periodic boundary, fx/fy/fz is the force
    on atom id1 from id2, fn*/ft* its components along/across the line of centres,
    ``delta`` the overlap r1 + r2 - distance (negative for a non-touching capillary
    bridge), cp* the contact point.
    """
    if isinstance(keywords, str):
        keywords = keywords.split()
    given = set()
    for kw in keywords:
        if kw not in PAIR_GRAN_LOCAL_ORDER:
            raise ValueError(
                f"unknown compute pair/gran/local keyword {kw!r}; LIGGGHTS 3.8.0 knows "
                + " ".join(PAIR_GRAN_LOCAL_ORDER)
            )
        given.add(kw)
    if not given:
        given = set(PAIR_GRAN_LOCAL_DEFAULT)
    if history_size < 0:
        raise ValueError("history_size must be >= 0")
    names: list[str] = []
    for kw in PAIR_GRAN_LOCAL_ORDER:
        if kw in given:
            names.extend(_history_names(history_size) if kw == "history" else _PGL_NAMES[kw])
    return names


# --------------------------------------------------------------------------- text parsing


def _open_text(path: PathLike) -> IO[str]:
    p = str(path)
    if p.endswith(".gz"):
        return gzip.open(p, "rt", encoding="latin-1", newline=None)
    return open(p, encoding="latin-1", newline=None)


class _Reader:
    """Line reader that knows the 1-based number of the last line it returned."""

    def __init__(self, f: IO[str], path: PathLike):
        self.f = f
        self.path = path
        self.lineno = 0

    def readline(self) -> str | None:
        line = self.f.readline()
        if line == "":
            return None
        self.lineno += 1
        return line

    def expect(self, what: str) -> str:
        line = self.readline()
        if line is None:
            raise DumpFormatError(
                self.path, self.lineno + 1, f"file ends here, expected {what} (truncated file?)"
            )
        return line.rstrip("\r\n")

    def expect_item(self, item: str) -> str:
        """Read an ``ITEM: <item>...`` line; return what follows ``<item>``."""
        line = self.expect(f"'ITEM: {item}'")
        if not line.startswith(f"ITEM: {item}"):
            got = line.strip()
            hint = " (a data line: more lines than the NUMBER OF ... header said?)" if not got.startswith(
                "ITEM:"
            ) else ""
            raise DumpFormatError(
                self.path, self.lineno, f"expected 'ITEM: {item}', got {_short(got)}{hint}"
            )
        return line[len(f"ITEM: {item}"):]

    def expect_int(self, what: str) -> int:
        line = self.expect(what)
        tok = line.split()
        if len(tok) != 1:
            raise DumpFormatError(self.path, self.lineno, f"expected {what} (one integer), got {_short(line)}")
        try:
            return int(tok[0])
        except ValueError:
            raise DumpFormatError(
                self.path, self.lineno, f"expected {what} (one integer), got {_short(line)}"
            ) from None

    def read_block(self, n: int) -> list[str]:
        lines = list(itertools.islice(self.f, n))
        self.lineno += len(lines)
        return lines


def _short(s: str, n: int = 60) -> str:
    s = s.strip()
    return repr(s if len(s) <= n else s[: n - 3] + "...")


def _read_box(r: _Reader) -> tuple[np.ndarray, tuple[str, ...]]:
    rest = r.expect_item("BOX BOUNDS").split()
    if any(t in ("xy", "xz", "yz") for t in rest):
        raise DumpFormatError(r.path, r.lineno, "triclinic boxes are not supported (orthogonal box expected)")
    if len(rest) not in (0, 3):
        raise DumpFormatError(r.path, r.lineno, f"expected 3 boundary flags after 'BOX BOUNDS', got {rest}")
    box = np.empty((3, 2), dtype=np.float64)
    for k, axis in enumerate("xyz"):
        line = r.expect(f"the {axis} bounds of the box ('lo hi')")
        tok = line.split()
        try:
            if len(tok) != 2:
                raise ValueError
            box[k] = [float(tok[0]), float(tok[1])]
        except ValueError:
            raise DumpFormatError(
                r.path, r.lineno, f"expected the {axis} bounds of the box ('lo hi'), got {_short(line)}"
            ) from None
        if not np.all(np.isfinite(box[k])) or box[k, 0] > box[k, 1]:
            raise DumpFormatError(r.path, r.lineno, f"invalid {axis} bounds of the box: {_short(line)}")
    box.setflags(write=False)
    return box, tuple(rest)


def _parse_block(
    r: _Reader,
    lines: list[str],
    first_line: int,
    columns: Sequence[str],
    what: str,
    allow_nan: bool,
) -> np.ndarray:
    """Parse ``lines`` (all present) into an (n, len(columns)) float64 array."""
    n, ncol = len(lines), len(columns)
    if n == 0:
        return np.empty((0, ncol), dtype=np.float64)
    arr = _finite_numbers(lines, ncol)
    if arr is None and ncol > 0:  # not a clean block: numpy's stricter parser, then the diagnosis
        try:
            arr = np.loadtxt(lines, dtype=np.float64, comments=None, ndmin=2)
        except ValueError:
            arr = None
        if arr is not None and arr.shape != (n, ncol):
            arr = None
    if arr is None:
        _diagnose(r, lines, first_line, columns, what)
        raise DumpFormatError(r.path, first_line, f"could not parse the block of {n} {what} lines")
    if not allow_nan and not np.isfinite(arr).all():
        bad = int(np.nonzero(~np.isfinite(arr).all(axis=1))[0][0])
        col = int(np.nonzero(~np.isfinite(arr[bad]))[0][0])
        raise DumpFormatError(
            r.path,
            first_line + bad,
            f"non-finite value {lines[bad].split()[col]!r} in column {columns[col]!r} "
            "(the simulation blew up?); pass allow_nan=True to read it anyway",
        )
    return arr


def _finite_numbers(lines: list[str], ncol: int) -> np.ndarray | None:
    """The (len(lines), ncol) array of a block of whitespace-separated finite numbers, by pandas' C
    parser (several times numpy's loadtxt); None for anything else (a short or long row, a word, a
    non-finite value), which the strict path then parses or diagnoses."""
    if not lines or ncol == 0:
        return None
    text = "".join(lines) if lines[0].endswith("\n") else "\n".join(lines)
    try:
        arr = pd.read_csv(io.StringIO(text), sep=r"\s+", header=None, dtype=np.float64, engine="c").to_numpy()
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError):
        return None
    if arr.shape != (len(lines), ncol) or not np.isfinite(arr).all():
        return None
    return arr


def _diagnose(r: _Reader, lines: list[str], first_line: int, columns: Sequence[str], what: str) -> None:
    """Find the first bad line of a block that the fast parser refused; raise on it."""
    ncol = len(columns)
    for k, line in enumerate(lines):
        lineno = first_line + k
        tok = line.split()
        if line.startswith("ITEM:"):
            raise DumpFormatError(
                r.path,
                lineno,
                f"expected {what} line {k + 1} of {len(lines)}, got {_short(line)} "
                "(snapshot cut short, or NUMBER OF ... larger than the lines written)",
            )
        if len(tok) != ncol:
            raise DumpFormatError(
                r.path, lineno, f"expected {ncol} values on this {what} line ({' '.join(columns)}), got {len(tok)}"
            )
        for j, t in enumerate(tok):
            try:
                float(t)
            except ValueError:
                raise DumpFormatError(
                    r.path, lineno, f"non-numeric value {t!r} in column {columns[j]!r}"
                ) from None


def _check_integers(r: _Reader, arr: np.ndarray, first_line: int, columns: Sequence[str], int_columns) -> None:
    """Integer columns must hold integers (checked in file order, for the line number)."""
    for j, c in enumerate(columns):
        if c in int_columns:
            col = arr[:, j]
            bad = np.nonzero(col != np.trunc(col))[0]
            if bad.size:
                raise DumpFormatError(
                    r.path, first_line + int(bad[0]), f"column {c!r} must hold integers, got {float(col[bad[0]])!r}"
                )


def _to_frame(arr: np.ndarray, columns: Sequence[str], int_columns: frozenset[str]) -> pd.DataFrame:
    data: dict[str, np.ndarray] = {}
    for j, c in enumerate(columns):
        col = arr[:, j]
        data[c] = col.astype(np.int64) if c in int_columns else np.ascontiguousarray(col)
    return pd.DataFrame(data, columns=list(columns))


def _sort_by_id(r: _Reader, arr: np.ndarray, first: int, j: int) -> np.ndarray:
    order = np.argsort(arr[:, j], kind="stable")
    ids = arr[order, j]
    dup = np.nonzero(ids[1:] == ids[:-1])[0]
    if dup.size:
        bad_id = ids[dup[0]]
        rows = np.nonzero(arr[:, j] == bad_id)[0]
        raise DumpFormatError(r.path, first + int(rows[1]), f"atom id {bad_id:g} appears twice in this snapshot")
    if np.array_equal(order, np.arange(len(order))):
        return arr
    return arr[order]


def _check_columns(r: _Reader, columns: Sequence[str], what: str) -> None:
    seen = set()
    for c in columns:
        if c in seen:
            raise DumpFormatError(r.path, r.lineno, f"column {c!r} appears twice in the {what} header")
        seen.add(c)


@dataclass(frozen=True)
class _Kind:
    """The items that tell an atoms dump from a local (pair) dump."""

    count_item: str
    data_item: str
    what: str
    other: str
    reader: str

    @classmethod
    def of(cls, kind: str) -> _Kind:
        if kind == "atoms":
            return cls("NUMBER OF ATOMS", "ATOMS", "atom", "NUMBER OF ENTRIES", "iter_local_dump")
        return cls("NUMBER OF ENTRIES", "ENTRIES", "entry", "NUMBER OF ATOMS", "iter_dump")


def _header(r: _Reader, path: PathLike, k: _Kind) -> tuple[int, int, int] | None:
    """ITEM: TIMESTEP and the count item of the next snapshot: (timestep, count, count line), or None
    at the end of the file (blank lines are tolerated only there)."""
    line = r.readline()
    if line is None:
        return None
    if line.strip() == "":
        if r.f.read().strip() == "":
            return None
        raise DumpFormatError(path, r.lineno, "unexpected blank line, expected 'ITEM: TIMESTEP'")
    if not line.startswith("ITEM: TIMESTEP"):
        raise DumpFormatError(path, r.lineno, f"expected 'ITEM: TIMESTEP', got {_short(line)}")
    timestep = r.expect_int("the timestep")
    line = r.expect(f"'ITEM: {k.count_item}'")
    if line.startswith(f"ITEM: {k.other}"):
        raise DumpFormatError(path, r.lineno, f"expected 'ITEM: {k.count_item}', got 'ITEM: {k.other}': wrong "
                              f"kind of dump, use {k.reader}")
    if not line.startswith(f"ITEM: {k.count_item}"):
        raise DumpFormatError(path, r.lineno, f"expected 'ITEM: {k.count_item}', got {_short(line)}")
    n = r.expect_int(f"the {k.count_item.lower()}")
    if n < 0:
        raise DumpFormatError(path, r.lineno, f"negative {k.count_item.lower()}: {n}")
    return timestep, n, r.lineno


def _column_names(r: _Reader, path: PathLike, header: list[str], columns: Sequence[str] | None) -> list[str]:
    if columns is None:
        return header
    if len(columns) != len(header):
        raise DumpFormatError(path, r.lineno, f"{len(header)} columns in the header but {len(columns)} column "
                              f"names given: {' '.join(columns)}")
    return list(columns)


def _data_lines(r: _Reader, path: PathLike, k: _Kind, n: int, count_line: int) -> tuple[list[str], int]:
    """The n data lines of a snapshot, refusing a block cut short by the next snapshot or the file's end."""
    first = r.lineno + 1
    lines = r.read_block(n)
    for j, ln in enumerate(lines):
        if ln.startswith("ITEM:"):
            raise DumpFormatError(path, first + j, f"expected {k.what} line {j + 1} of {n}, got {_short(ln)} "
                                  f"(snapshot cut short, or fewer lines written than the {n} announced at "
                                  f"line {count_line})")
    if len(lines) < n:
        partial = (f"; line {r.lineno} is incomplete (no end of line)"
                   if lines and not lines[-1].endswith("\n") else "")
        raise DumpFormatError(path, r.lineno + 1, f"file ends after {len(lines)} of the {n} {k.what} lines "
                              f"announced at line {count_line} (truncated file){partial}")
    return lines, first


def _iter_snapshots(
    path: PathLike, kind: str, columns: Sequence[str] | None, allow_nan: bool, only: int | None = None,
    raw: bool = False,
):
    """Yield (timestep, box, boundary, frame, header_line) for kind 'atoms'/'local'.

    With ``only`` set, the data lines of snapshots at other timesteps are only
    checked for being complete (frame None), not parsed. With ``raw``, frame is the
    (array, column names) pair: building a DataFrame per snapshot costs more than parsing it."""
    k = _Kind.of(kind)
    int_cols = _INT_ATOM_COLUMNS if kind == "atoms" else _INT_LOCAL_COLUMNS
    with _open_text(path) as f:
        r = _Reader(f, path)
        while (head := _header(r, path, k)) is not None:
            timestep, n, count_line = head
            header_line = count_line - 3
            box, boundary = _read_box(r)
            header = r.expect_item(k.data_item).split()
            _check_columns(r, header, f"ITEM: {k.data_item}")
            names = _column_names(r, path, header, columns)
            lines, first = _data_lines(r, path, k, n, count_line)
            if only is not None and timestep != only:
                yield timestep, box, boundary, None, header_line
                continue
            arr = _parse_block(r, lines, first, names, k.what, allow_nan)
            _check_integers(r, arr, first, names, int_cols)
            if kind == "atoms" and "id" in names:
                arr = _sort_by_id(r, arr, first, names.index("id"))
            yield timestep, box, boundary, ((arr, names) if raw else _to_frame(arr, names, int_cols)), header_line


@dataclass(frozen=True)
class _Blocks:
    """A well-formed dump parsed in one pass: each snapshot's timestep, box, boundary flags and rows
    (`rows` is the start of each snapshot's rows in `arr`, file order, plus the end)."""

    timesteps: np.ndarray
    boxes: np.ndarray
    boundaries: list[tuple[str, ...]]
    names: list[str]
    arr: np.ndarray
    rows: np.ndarray

    def block(self, k: int) -> np.ndarray:
        return self.arr[self.rows[k]:self.rows[k + 1]]


def _snapshot_layout(lines: list[str], count_item: str, data_item: str) -> tuple | None:
    """Where each snapshot of a well-formed dump starts, with its step, count, box flags, the shared
    column header and the boxes (as text rows still: the caller checks them); None at the first
    header out of place, count that does not fit, or column header that changes."""
    steps: list[int] = []
    counts: list[int] = []
    firsts: list[int] = []
    boundaries: list[tuple[str, ...]] = []
    header: list[str] | None = None
    i = 0
    try:
        while i < len(lines):
            if lines[i] != "ITEM: TIMESTEP" or lines[i + 2] != count_item:
                return None
            timestep, n = int(lines[i + 1]), int(lines[i + 3])
            if n < 0 or not lines[i + 4].startswith("ITEM: BOX BOUNDS") or not lines[i + 8].startswith(data_item):
                return None
            flags = tuple(lines[i + 4][len("ITEM: BOX BOUNDS"):].split())
            cols = lines[i + 8][len(data_item):].split()
            if header is None:
                header = cols
            elif cols != header:
                return None
            steps.append(timestep)
            counts.append(n)
            firsts.append(i + 9)
            boundaries.append(flags)
            i += 9 + n
        boxes = np.array([lines[f - 4 + j].split() for f in firsts for j in range(3)], dtype=np.float64)
    except (IndexError, ValueError):
        return None
    if i != len(lines) or header is None or len(set(header)) != len(header):
        return None
    return steps, counts, firsts, boundaries, header, boxes


def _well_formed(path: PathLike, kind: str, columns: Sequence[str] | None = None,
                 last_only: bool = False) -> _Blocks | None:
    """Every snapshot of a dump in one parse of all its data lines, for a file that is well formed; None
    for anything else, which the validating reader (_iter_snapshots) then reads and names the fault of,
    with its line.

    An impact's motion dump has about a thousand snapshots and its full dump a dozen of 5000 grains:
    reading them snapshot by snapshot was most of the campaign's own work. The checks are the validating
    reader's: the headers in order, the counts, finite orthogonal boxes, the same columns in every
    snapshot, numbers only and all finite (a non-finite value, allowed or not, is left to it), integers
    where they must be (an atom twice in a snapshot: _atoms_by_id). `last_only`: only the last snapshot is parsed (the
    others' headers and counts are still checked), and the result holds it alone."""
    k = _Kind.of(kind)
    int_cols = _INT_ATOM_COLUMNS if kind == "atoms" else _INT_LOCAL_COLUMNS
    with _open_text(path) as f:
        text = f.read()
    if not text.endswith("\n"):
        return None
    lines = text.split("\n")[:-1]
    layout = _snapshot_layout(lines, f"ITEM: {k.count_item}", f"ITEM: {k.data_item}")
    if layout is None:
        return None
    steps, counts, firsts, boundaries, header, boxes = layout
    if columns is not None and len(columns) != len(header):
        return None
    if any(len(b) not in (0, 3) or any(t in ("xy", "xz", "yz") for t in b) for b in set(boundaries)):
        return None
    boxes = boxes.reshape(len(steps), 3, 2)
    if not np.all(np.isfinite(boxes)) or np.any(boxes[:, :, 0] > boxes[:, :, 1]):
        return None
    if last_only and steps:
        steps, counts, firsts, boundaries, boxes = steps[-1:], counts[-1:], firsts[-1:], boundaries[-1:], boxes[-1:]
    data = [ln for first, n in zip(firsts, counts) for ln in lines[first:first + n]]
    if any(ln.startswith("ITEM:") for ln in data):
        return None
    names = list(header if columns is None else columns)
    arr = np.empty((0, len(names))) if not data else _finite_numbers(data, len(names))
    if arr is None:
        return None
    for j, c in enumerate(names):
        if c in int_cols and not np.all(arr[:, j] == np.trunc(arr[:, j])):
            return None
    rows = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    return _Blocks(np.array(steps, dtype=np.int64), boxes, boundaries, names, arr, rows)


def _read_only(box: np.ndarray) -> np.ndarray:
    """A box of its own that cannot be changed in place, as the validating reader gives it."""
    box = box.copy()
    box.setflags(write=False)
    return box


def _atoms_by_id(path: PathLike) -> _Blocks | None:
    """An atoms dump from one parse (_well_formed), its rows sorted by id within each snapshot (file order
    without an id column; each snapshot keeps its `rows`); None where the validating reader must read the
    file (and name its fault, an atom twice in a snapshot among them)."""
    blocks = _well_formed(path, "atoms")
    if blocks is None or "id" not in blocks.names:
        return blocks
    block = np.repeat(np.arange(len(blocks.timesteps)), np.diff(blocks.rows))
    ids = blocks.arr[:, blocks.names.index("id")]
    order = np.lexsort((ids, block))
    if np.any((block[order][1:] == block[order][:-1]) & (ids[order][1:] == ids[order][:-1])):
        return None
    return dataclasses.replace(blocks, arr=blocks.arr[order])


def _fast_atom_snapshots(path: PathLike) -> list[Snapshot] | None:
    """read_dump's snapshots from one parse, each sorted by id; None where the validating reader must
    read the file."""
    if (blocks := _atoms_by_id(path)) is None:
        return None
    return [Snapshot(timestep=int(ts), box_m=_read_only(blocks.boxes[k]),
                     atoms=_to_frame(blocks.block(k), blocks.names, _INT_ATOM_COLUMNS),
                     boundary=blocks.boundaries[k]) for k, ts in enumerate(blocks.timesteps)]


# --------------------------------------------------------------------------- dump custom


def iter_dump(path: PathLike, *, allow_nan: bool = False) -> Iterator[Snapshot]:
    """Stream the snapshots of a LIGGGHTS ``dump custom`` text file (``.gz`` too).

    Raises :class:`DumpFormatError` on a malformed or truncated file (after yielding
    the good snapshots before the bad one).  NaN/inf values raise unless
    ``allow_nan`` is true.
    """
    for timestep, box, boundary, frame, _ in _iter_snapshots(path, "atoms", None, allow_nan):
        yield Snapshot(timestep=timestep, box_m=box, atoms=frame, boundary=boundary)


def read_dump(path: PathLike, *, allow_nan: bool = False) -> list[Snapshot]:
    """All snapshots of a ``dump custom`` file, in file order (one parse when the file is well formed)."""
    fast = _fast_atom_snapshots(path)
    return fast if fast is not None else list(iter_dump(path, allow_nan=allow_nan))


def read_dump_stacked(path: PathLike, *, allow_nan: bool = False) -> pd.DataFrame:
    """Every snapshot of a ``dump custom`` file as one long frame with a ``timestep`` column.

    The same rows as concatenating :func:`read_dump`'s frames, in one allocation: an impact's motion
    dump has hundreds of snapshots, and a DataFrame per snapshot was most of the analysis time. An empty
    file gives an empty frame; a snapshot with other columns than the first is a format error."""
    fast = _stacked_well_formed(path)
    if fast is not None:
        return fast
    blocks: list[np.ndarray] = []
    steps: list[np.ndarray] = []
    names: list[str] | None = None
    for timestep, _box, _boundary, (arr, cols), header_line in _iter_snapshots(path, "atoms", None, allow_nan,
                                                                               raw=True):
        if names is None:
            names = list(cols)
        elif list(cols) != names:
            raise DumpFormatError(path, header_line, f"columns {' '.join(cols)} differ from the first "
                                  f"snapshot's {' '.join(names)}")
        blocks.append(arr)
        steps.append(np.full(len(arr), timestep, dtype=np.int64))
    if names is None:
        return pd.DataFrame({"timestep": np.empty(0, np.int64)})
    frame = _to_frame(np.concatenate(blocks), names, _INT_ATOM_COLUMNS)
    frame["timestep"] = np.concatenate(steps)
    return frame


def _stacked_well_formed(path: PathLike) -> pd.DataFrame | None:
    """read_dump_stacked's frame from one parse, sorted by id within each snapshot; None where the
    validating reader must read the file (and name its fault, with its line)."""
    if (blocks := _atoms_by_id(path)) is None:
        return None
    frame = _to_frame(blocks.arr, blocks.names, _INT_ATOM_COLUMNS)
    frame["timestep"] = np.repeat(blocks.timesteps, np.diff(blocks.rows))
    return frame


def read_dump_at(path: PathLike, timestep: int, *, allow_nan: bool = False) -> Snapshot:
    """The (first) snapshot at ``timestep``; atom lines of the other snapshots are
    skipped without parsing.  Raises :class:`TimestepNotFoundError` (a KeyError)
    naming the available timesteps if there is none."""
    timestep = int(timestep)
    seen: list[int] = []
    for ts, box, boundary, frame, _ in _iter_snapshots(path, "atoms", None, allow_nan, only=timestep):
        if ts == timestep:
            return Snapshot(timestep=ts, box_m=box, atoms=frame, boundary=boundary)
        seen.append(ts)
    raise TimestepNotFoundError(path, timestep, seen)


# --------------------------------------------------------------------------- dump local


def iter_local_dump(
    path: PathLike, columns: Sequence[str] | None = None, *, allow_nan: bool = False
) -> Iterator[LocalSnapshot]:
    """Stream the snapshots of a LIGGGHTS ``dump local`` text file.

    Columns are named by ``columns`` when given (its length must match the header,
    e.g. ``pair_gran_local_columns(["pos", "id", ...])``), else as in the
    ``ITEM: ENTRIES`` header (``c_pgl[1]`` ...).  Snapshots with 0 entries are valid
    and give an empty frame with those columns.
    """
    cols = None if columns is None else list(columns)
    if cols is not None and len(set(cols)) != len(cols):
        raise ValueError(f"duplicate column names in {cols}")
    for timestep, box, boundary, frame, _ in _iter_snapshots(path, "local", cols, allow_nan):
        yield LocalSnapshot(timestep=timestep, box_m=box, entries=frame, boundary=boundary)


def read_local_dump(
    path: PathLike, columns: Sequence[str] | None = None, *, allow_nan: bool = False
) -> list[LocalSnapshot]:
    """All snapshots of a ``dump local`` file, in file order (one parse when the file is well formed)."""
    return _local_snapshots(path, columns, allow_nan)


def read_last_local_snapshot(path: PathLike, columns: Sequence[str] | None = None, *,
                             allow_nan: bool = False) -> list[LocalSnapshot]:
    """The last snapshot of a ``dump local`` file as a one-element list ([] for an empty file), parsing
    only its lines when the file is well formed: a contact dump's first snapshot holds every contact of
    the settled bed, and the splash reads the network at t_end alone."""
    return _local_snapshots(path, columns, allow_nan, last_only=True)


def _local_snapshots(path: PathLike, columns: Sequence[str] | None, allow_nan: bool,
                     last_only: bool = False) -> list[LocalSnapshot]:
    cols = None if columns is None else list(columns)
    if (cols is None or len(set(cols)) == len(cols)) and (
            blocks := _well_formed(path, "local", cols, last_only)) is not None:
        return [LocalSnapshot(timestep=int(ts), box_m=_read_only(blocks.boxes[k]),
                              entries=_to_frame(blocks.block(k), blocks.names, _INT_LOCAL_COLUMNS),
                              boundary=blocks.boundaries[k]) for k, ts in enumerate(blocks.timesteps)]
    snaps = list(iter_local_dump(path, columns, allow_nan=allow_nan))
    return snaps[-1:] if last_only else snaps


# --------------------------------------------------------------------------- VTK

_AXES = ("x", "y", "z")


def _sniff_vtk(path: PathLike) -> str:
    with open(path, "rb") as f:
        head = f.read(512)
    if head.lstrip().startswith(b"<"):
        m = re.search(rb'<VTKFile[^>]*type="([A-Za-z]+)"', head)
        kind = m.group(1).decode() if m else "?"
        if kind == "UnstructuredGrid":
            return "vtu"
        raise DumpFormatError(
            path,
            None,
            f"XML VTK file of type {kind!r}: meshio reads only UnstructuredGrid (.vtu); "
            "give dump custom/vtk a *.vtu (or legacy *.vtk) file name",
        )
    if head.startswith(b"# vtk DataFile"):
        return "vtk"
    raise DumpFormatError(path, 1, "not a VTK file (neither '# vtk DataFile' nor XML '<VTKFile')")


def _polydata_as_unstructured(path: PathLike) -> str | None:
    """Return legacy-VTK text with a vertex-only POLYDATA turned into an
    UNSTRUCTURED_GRID (which meshio reads), or None if the file is not POLYDATA."""
    with open(path, "rb") as f:
        raw = f.read()
    try:
        text = raw.decode("latin-1")
    except Exception:  # pragma: no cover
        return None
    lines = text.splitlines()
    if len(lines) < 4 or not lines[3].strip().startswith("DATASET POLYDATA"):
        return None
    if lines[2].strip().upper() != "ASCII":
        raise DumpFormatError(path, 3, "binary legacy VTK POLYDATA is not supported (use ASCII or a .vtu file)")
    m = re.match(r"#\s*vtk DataFile Version\s+(\d+)", lines[0])
    major = int(m.group(1)) if m else 4
    for k, ln in enumerate(lines):
        s = ln.split()
        if s and s[0] in ("LINES", "POLYGONS", "TRIANGLE_STRIPS"):
            raise DumpFormatError(path, k + 1, f"POLYDATA with {s[0]} cannot be read as atoms (vertices only)")
    text = text.replace("DATASET POLYDATA", "DATASET UNSTRUCTURED_GRID", 1)
    vert = re.search(r"^VERTICES\s+(\d+)\s+(\d+)[ \t]*$", text, re.M)
    if vert is None:
        raise DumpFormatError(path, None, "legacy VTK POLYDATA without VERTICES section")
    a = int(vert.group(1))
    ncells = a - 1 if major >= 5 else a
    text = text[: vert.start()] + f"CELLS {vert.group(1)} {vert.group(2)}" + text[vert.end():]
    types = f"CELL_TYPES {ncells}\n" + " ".join(["1"] * ncells) + "\n"
    m2 = re.search(r"^(POINT_DATA|CELL_DATA)\b", text, re.M)
    if m2 is None:
        text = text.rstrip("\n") + "\n" + types
    else:
        text = text[: m2.start()] + types + text[m2.start():]
    return text


def read_vtk(path: PathLike, *, sort_by_id: bool = True) -> pd.DataFrame:
    """One LIGGGHTS VTK particle snapshot as a DataFrame, read through meshio.

    Accepts ``dump custom/vtk`` output as legacy ``.vtk`` (POLYDATA, converted on
    the fly) or XML ``.vtu``, ``dump atom/vtk`` output (XML whatever the suffix) and
    files written by :func:`write_vtk`.  Columns: ``x, y, z`` (the points, float64
    but with the float32 precision LIGGGHTS writes them at), then each point-data
    array; 3-component arrays are split into ``name_x, name_y, name_z`` (e.g. ``v_x``),
    other multi-component ones into ``name_0 ...``.  Integer arrays become int64,
    the rest float64.  Rows are sorted by ``id`` when there is one (LIGGGHTS writes
    them unsorted) unless ``sort_by_id`` is false.
    """
    import meshio  # local import: the text readers do not need it

    fmt = _sniff_vtk(path)
    tmp_name = None
    try:
        if fmt == "vtk":
            converted = _polydata_as_unstructured(path)
            if converted is not None:
                fd, tmp_name = tempfile.mkstemp(suffix=".vtk")
                with os.fdopen(fd, "w", encoding="latin-1") as f:
                    f.write(converted)
        try:
            mesh = meshio.read(tmp_name or str(path), file_format=fmt)
        except DumpFormatError:
            raise
        except Exception as exc:
            raise DumpFormatError(path, None, f"meshio could not read it as {fmt}: {exc}") from exc
    finally:
        if tmp_name is not None:
            os.unlink(tmp_name)

    pts = np.asarray(mesh.points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] not in (2, 3):
        raise DumpFormatError(path, None, f"unexpected points array of shape {pts.shape}")
    n = pts.shape[0]
    data: dict[str, np.ndarray] = {}
    for k in range(pts.shape[1]):
        data[_AXES[k]] = pts[:, k]
    for name, arr in mesh.point_data.items():
        a = np.asarray(arr)
        if a.shape[0] != n:
            raise DumpFormatError(path, None, f"point data {name!r} has {a.shape[0]} values for {n} points")
        dtype = np.int64 if np.issubdtype(a.dtype, np.integer) else np.float64
        if a.ndim == 1 or (a.ndim == 2 and a.shape[1] == 1):
            data[name] = a.reshape(n).astype(dtype)
        elif a.ndim == 2:
            suffixes = _AXES if a.shape[1] == 3 else tuple(str(k) for k in range(a.shape[1]))
            for k, s in enumerate(suffixes):
                data[f"{name}_{s}"] = a[:, k].astype(dtype)
        else:
            flat = a.reshape(n, -1)
            for k in range(flat.shape[1]):
                data[f"{name}_{k}"] = flat[:, k].astype(dtype)
    df = pd.DataFrame(data)
    if sort_by_id and "id" in df.columns:
        df = df.sort_values("id", kind="stable").reset_index(drop=True)
    return df


#: Vectors that :func:`write_vtk` writes by default when all their columns exist.
DEFAULT_VECTOR_COLUMNS: Mapping[str, tuple[str, str, str]] = {
    "v": ("vx", "vy", "vz"),
    "f": ("fx", "fy", "fz"),
    "omega": ("omegax", "omegay", "omegaz"),
}


def _vtk_vectors(atoms: pd.DataFrame, vector_columns: Mapping[str, Sequence[str]] | None) -> dict[str, tuple]:
    """VTK vector name -> its 3 component columns (the defaults whose columns exist, or those asked for)."""
    if vector_columns is None:
        return {k: tuple(v) for k, v in DEFAULT_VECTOR_COLUMNS.items() if all(c in atoms.columns for c in v)}
    vectors = {}
    for name, comps in vector_columns.items():
        comps = tuple(comps)
        if len(comps) != 3:
            raise ValueError(f"vector {name!r} needs 3 component columns, got {comps}")
        miss = [c for c in comps if c not in atoms.columns]
        if miss:
            raise KeyError(f"vector {name!r}: columns {miss} not in the frame")
        vectors[name] = comps
    return vectors


def _vtk_scalars(atoms: pd.DataFrame, scalar_columns: Sequence[str] | None, used: set[str]) -> list[str]:
    """The scalar point-data columns: those asked for, or every other numeric, non-boolean column."""
    if scalar_columns is None:
        return [c for c in atoms.columns if c not in used and pd.api.types.is_numeric_dtype(atoms[c].dtype)
                and not pd.api.types.is_bool_dtype(atoms[c].dtype)]
    scalars = list(scalar_columns)
    miss = [c for c in scalars if c not in atoms.columns]
    if miss:
        raise KeyError(f"scalar columns {miss} not in the frame")
    return scalars


def write_vtk(
    path: PathLike,
    atoms: pd.DataFrame,
    vector_columns: Mapping[str, Sequence[str]] | None = None,
    *,
    position_columns: Sequence[str] = ("x", "y", "z"),
    scalar_columns: Sequence[str] | None = None,
    binary: bool = True,
) -> Path:
    """Write ``atoms`` as a VTK XML UnstructuredGrid (``.vtu``) of vertex cells.

    Each row is a point at ``position_columns``; ``vector_columns`` maps a VTK array
    name to its 3 component columns (default: v, f, omega from vx/vy/vz, fx/fy/fz,
    omegax/y/z, each only if all its columns exist; an explicit mapping must name
    existing columns).  ``scalar_columns`` (default: every other numeric column)
    become scalar point data; integer columns stay integers.  Readable by ParaView
    (Point Gaussian representation, scale by ``radius``) and by :func:`read_vtk`,
    which gives vectors back as ``name_x/_y/_z``.  ``binary`` writes zlib-compressed
    base64 arrays, else ASCII.  Returns the path written.
    """
    import meshio

    path = Path(path)
    if path.suffix != ".vtu":
        raise ValueError(f"write_vtk writes VTK XML UnstructuredGrid: the file name must end in .vtu, got {path}")
    missing = [c for c in position_columns if c not in atoms.columns]
    if missing or len(position_columns) != 3:
        raise KeyError(f"position columns {list(position_columns)} not all in the frame (missing {missing})")
    vectors = _vtk_vectors(atoms, vector_columns)
    scalars = _vtk_scalars(atoms, scalar_columns, set(position_columns) | {c for v in vectors.values() for c in v})
    names = list(vectors) + scalars
    if len(set(names)) != len(names):
        raise ValueError(f"duplicate point-data names: {names}")

    n = len(atoms)
    points = np.ascontiguousarray(atoms[list(position_columns)].to_numpy(dtype=np.float64))
    point_data: dict[str, np.ndarray] = {}
    for name, comps in vectors.items():
        point_data[name] = np.ascontiguousarray(atoms[list(comps)].to_numpy(dtype=np.float64))
    for c in scalars:
        a = atoms[c].to_numpy()
        point_data[str(c)] = a.astype(np.int64) if np.issubdtype(a.dtype, np.integer) else a.astype(np.float64)
    cells = [meshio.CellBlock("vertex", np.arange(n, dtype=np.int64).reshape(n, 1))] if n else []
    mesh = meshio.Mesh(points, cells, point_data=point_data)
    path.parent.mkdir(parents=True, exist_ok=True)
    if binary:
        meshio.write(str(path), mesh, file_format="vtu", binary=True, compression="zlib")
    else:
        meshio.write(str(path), mesh, file_format="vtu", binary=False)
    return path
