"""Readers for the outputs crosscheck compares.

- text dumps (``dump custom``/``atom``/``local``, LIGGGHTS layout ``ITEM: TIMESTEP`` ...);
- legacy VTK (``custom/vtk``, ``mesh/vtk``): meshio where it reads the file, and a small reader of
  the data arrays for ``DATASET POLYDATA``, which LIGGGHTS writes and meshio does not read;
- thermo blocks of a log (header line starting with ``Step`` up to ``Loop time of``);
- numeric tables (``fix ave/time`` files, ``print ... file`` output, ``fix print``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = [
    "DumpFrame",
    "Table",
    "ThermoBlock",
    "VtkData",
    "ReadError",
    "read_dump",
    "read_table",
    "read_thermo",
    "read_vtk",
    "sniff",
]


class ReadError(Exception):
    """A file is not in the format its contents announced."""


def _floats(text: str, count: int | None = None) -> np.ndarray:
    try:
        values = np.array(text.split(), dtype=float)
    except ValueError:
        values = np.array([_float_or_nan(t) for t in text.split()], dtype=float)
    if count is not None and values.size != count:
        raise ReadError(f"expected {count} numbers, found {values.size}")
    return values


def _float_or_nan(token: str) -> float:
    try:
        return float(token)
    except ValueError:
        low = token.lower().lstrip("+-")
        if low in ("nan", "-nan", "inf", "infinity"):
            return float(token.replace("-nan", "nan"))
        return float("nan")


def sniff(path: Path) -> str:
    """``dump``, ``vtk``, ``log``, ``table`` or ``binary`` from a file's name and first bytes."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(65536)
    except OSError:
        return "binary"
    if path.suffix.lower() in (".vtk", ".vtu", ".vtp", ".vtr", ".vts", ".vti") or head.startswith(
        b"# vtk DataFile"
    ):
        return "vtk"
    if b"\0" in head:
        return "binary"
    try:
        text = head.decode("utf-8")
    except UnicodeDecodeError:
        return "binary"
    if text.lstrip().startswith("ITEM: TIMESTEP"):
        return "dump"
    if "Loop time of" in text or re.search(r"^\s*Step\s", text, re.M) or text.startswith("LIGGGHTS ("):
        return "log"
    return "table"


# ---------------------------------------------------------------------------------------------
# text dumps


@dataclass
class DumpFrame:
    step: int
    columns: list[str]  # names from the ITEM: ATOMS (or ENTRIES) line
    data: np.ndarray  # (natoms, ncolumns) float64
    box: np.ndarray  # flattened box bounds
    kind: str = "ATOMS"  # or ENTRIES for dump local


def read_dump(path: Path) -> list[DumpFrame]:
    """Every snapshot of a text dump, in file order."""
    lines = Path(path).read_text(encoding="utf-8", errors="replace").splitlines()
    frames: list[DumpFrame] = []
    i, n = 0, len(lines)
    while i < n:
        line = lines[i].strip()
        if not line:
            i += 1
            continue
        if line != "ITEM: TIMESTEP":
            raise ReadError(f"{path}: line {i + 1}: expected 'ITEM: TIMESTEP', found '{line[:40]}'")
        try:
            step = int(float(lines[i + 1].split()[0]))
        except (IndexError, ValueError):
            raise ReadError(f"{path}: line {i + 2}: bad timestep") from None
        i += 2
        count = None
        box = np.zeros(0)
        while i < n and lines[i].startswith("ITEM:") and not re.match(r"ITEM: (ATOMS|ENTRIES)", lines[i]):
            item = lines[i]
            if item.startswith("ITEM: NUMBER OF"):
                try:
                    count = int(lines[i + 1].split()[0])
                except (IndexError, ValueError):
                    raise ReadError(f"{path}: line {i + 2}: bad count") from None
                i += 2
            elif item.startswith("ITEM: BOX BOUNDS"):
                rows = 3
                box = _floats(" ".join(lines[i + 1 : i + 1 + rows]))
                i += 1 + rows
            else:
                i += 1
        if i >= n:
            raise ReadError(f"{path}: snapshot at step {step} has no ITEM: ATOMS line")
        header = lines[i].split()
        kind = header[1]
        columns = header[2:]
        if count is None:
            raise ReadError(f"{path}: snapshot at step {step} has no NUMBER OF ATOMS")
        body = lines[i + 1 : i + 1 + count]
        if len(body) < count:
            raise ReadError(f"{path}: snapshot at step {step} is truncated")
        ncol = len(columns)
        data = _floats(" ".join(body))
        if ncol and data.size != count * ncol:
            raise ReadError(f"{path}: snapshot at step {step}: rows do not have {ncol} columns")
        frames.append(DumpFrame(step, columns, data.reshape(count, ncol), box, kind))
        i += 1 + count
    return frames


# ---------------------------------------------------------------------------------------------
# VTK


@dataclass
class VtkData:
    points: np.ndarray  # (n, 3)
    point_data: dict[str, np.ndarray] = field(default_factory=dict)  # name -> (n, k)
    cell_data: dict[str, np.ndarray] = field(default_factory=dict)  # name -> (m, k)
    dataset: str = ""
    grid: dict[str, np.ndarray] = field(default_factory=dict)  # X/Y/Z_COORDINATES of a rectilinear grid


def read_vtk(path: Path) -> VtkData:
    """Points and arrays of a VTK file: meshio first, the legacy ASCII reader for POLYDATA."""
    path = Path(path)
    head = b""
    try:
        with open(path, "rb") as fh:
            head = fh.read(1024)
    except OSError as exc:
        raise ReadError(f"{path}: {exc.strerror}") from None
    if head.startswith(b"# vtk DataFile") and b"POLYDATA" in head:
        return _read_legacy_ascii(path)
    try:
        import meshio
    except ImportError:  # pragma: no cover - meshio is a dependency
        return _read_legacy_ascii(path)
    try:
        mesh = meshio.read(str(path))
    except Exception as exc:  # meshio raises many kinds; fall back to the array reader
        if head.startswith(b"# vtk DataFile"):
            return _read_legacy_ascii(path)
        raise ReadError(f"{path}: {exc}") from None
    point_data = {k: _column(np.asarray(v, dtype=float)) for k, v in mesh.point_data.items()}
    cell_data = {}
    for k, blocks in mesh.cell_data.items():
        arrays = [_column(np.asarray(b, dtype=float)) for b in blocks]
        if arrays:
            cell_data[k] = np.concatenate(arrays, axis=0)
    return VtkData(np.asarray(mesh.points, dtype=float), point_data, cell_data, "meshio")


def _column(a: np.ndarray) -> np.ndarray:
    return a.reshape(len(a), -1) if a.ndim != 2 else a


_CELL_SECTIONS = ("VERTICES", "LINES", "POLYGONS", "TRIANGLE_STRIPS", "CELLS", "CELL_TYPES")


def _read_legacy_ascii(path: Path) -> VtkData:
    """The arrays of a legacy ASCII VTK file (versions 2 to 5.1), any dataset type."""
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    if len(lines) < 4 or not lines[0].startswith("# vtk DataFile"):
        raise ReadError(f"{path}: not a legacy VTK file")
    if lines[2].strip().upper() != "ASCII":
        raise ReadError(f"{path}: binary legacy VTK is not supported")
    # line 2 is a free-form title: tokenise what follows it
    tokens = " ".join(lines[3:]).split()
    pos = 0
    out = VtkData(np.zeros((0, 3)))
    current: dict[str, np.ndarray] | None = None
    count = 0

    def take(k: int) -> np.ndarray:
        nonlocal pos
        if pos + k > len(tokens):
            raise ReadError(f"{path}: file ends inside an array")
        chunk = tokens[pos : pos + k]
        try:
            values = np.array(chunk, dtype=float)
        except ValueError:  # e.g. LIGGGHTS' "-nan"
            values = np.array([_float_or_nan(t) for t in chunk], dtype=float)
        pos += k
        return values

    while pos < len(tokens):
        word = tokens[pos].upper()
        if word == "DATASET":
            out.dataset = tokens[pos + 1]
            pos += 2
        elif word == "POINTS":
            n = int(tokens[pos + 1])
            pos += 3
            out.points = take(3 * n).reshape(n, 3)
        elif word in ("DIMENSIONS", "ORIGIN", "SPACING", "ASPECT_RATIO"):
            pos += 4
        elif word in ("X_COORDINATES", "Y_COORDINATES", "Z_COORDINATES"):
            n = int(tokens[pos + 1])
            pos += 3
            out.grid[word.lower()] = take(n).reshape(n, 1)
        elif word in _CELL_SECTIONS:
            a, b = int(tokens[pos + 1]), int(tokens[pos + 2]) if word != "CELL_TYPES" else 0
            pos += 3 if word != "CELL_TYPES" else 2
            if word == "CELL_TYPES":
                pos += a
            elif pos < len(tokens) and tokens[pos].upper() == "OFFSETS":
                # VTK 5: OFFSETS <type> a values, CONNECTIVITY <type> b values
                pos += 2 + a
                if pos < len(tokens) and tokens[pos].upper() == "CONNECTIVITY":
                    pos += 2 + b
            else:
                pos += b
        elif word in ("POINT_DATA", "CELL_DATA"):
            count = int(tokens[pos + 1])
            current = out.point_data if word == "POINT_DATA" else out.cell_data
            pos += 2
        elif word == "FIELD":
            narrays = int(tokens[pos + 2])
            pos += 3
            for _ in range(narrays):
                name, ncomp, ntuples = tokens[pos], int(tokens[pos + 1]), int(tokens[pos + 2])
                pos += 4
                values = take(ncomp * ntuples).reshape(ntuples, ncomp)
                if current is not None:
                    current[name] = values
                if pos < len(tokens) and tokens[pos].upper() == "METADATA":
                    pos = _skip_metadata(tokens, pos)
        elif word == "SCALARS":
            name = tokens[pos + 1]
            pos += 3
            ncomp = 1
            if pos < len(tokens) and tokens[pos].isdigit():
                ncomp = int(tokens[pos])
                pos += 1
            if pos < len(tokens) and tokens[pos].upper() == "LOOKUP_TABLE":
                pos += 2
            values = take(ncomp * count).reshape(count, ncomp)
            if current is not None:
                current[name] = values
        elif word in ("VECTORS", "NORMALS"):
            name = tokens[pos + 1]
            pos += 3
            values = take(3 * count).reshape(count, 3)
            if current is not None:
                current[name] = values
        elif word == "LOOKUP_TABLE":
            n = int(tokens[pos + 2])
            pos += 3 + 4 * n
        elif word == "METADATA":
            pos = _skip_metadata(tokens, pos)
        else:
            raise ReadError(f"{path}: unexpected '{tokens[pos]}' in legacy VTK")
    return out


def _skip_metadata(tokens: list[str], pos: int) -> int:
    # METADATA blocks end at the next section keyword; they carry no values we compare
    pos += 1
    keywords = {"POINT_DATA", "CELL_DATA", "FIELD", "SCALARS", "VECTORS", "NORMALS", *_CELL_SECTIONS}
    while pos < len(tokens) and tokens[pos].upper() not in keywords:
        if (
            re.match(r"^[A-Za-z_][\w\[\]]*$", tokens[pos])
            and pos + 3 < len(tokens)
            and tokens[pos + 1].isdigit()
            and tokens[pos + 2].isdigit()
        ):
            break  # next array of a FIELD
        pos += 1
    return pos


# ---------------------------------------------------------------------------------------------
# thermo output in logs


@dataclass
class ThermoBlock:
    columns: list[str]
    rows: np.ndarray  # (nrows, ncolumns); column 0 is Step
    line: int  # 1-based line of the header


def read_thermo(path: Path) -> list[ThermoBlock]:
    """Thermo blocks of a LIGGGHTS log: from a ``Step ...`` header up to ``Loop time of``."""
    blocks: list[ThermoBlock] = []
    lines = Path(path).read_text(encoding="utf-8", errors="replace").splitlines()
    i = 0
    while i < len(lines):
        words = lines[i].split()
        if words and words[0] == "Step":
            header, start = words, i + 1
            rows = []
            j = start
            while j < len(lines) and not lines[j].lstrip().startswith("Loop time of"):
                parts = lines[j].split()
                if parts and parts[0] == "Step":
                    break  # a new block without a Loop line: the run died
                if len(parts) == len(header):
                    try:
                        rows.append([float(p) for p in parts])
                    except ValueError:
                        pass  # a WARNING or other text inside the block
                j += 1
            blocks.append(ThermoBlock(header, np.array(rows, dtype=float).reshape(-1, len(header)), i + 1))
            i = j
            continue
        i += 1
    return blocks


# ---------------------------------------------------------------------------------------------
# numeric tables


@dataclass
class Table:
    """Rows of a numeric text file, keyed by timestep (first column) or by line."""

    columns: list[str]  # names of the value columns
    keys: list  # one per row: a step (int), (step, row) for vector ave/time, or a line number
    values: list[list[float]]  # one list per row (numbers only)
    texts: list[tuple[str, ...]]  # the non-numeric words of each row, compared as text
    key_name: str = "step"


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def read_table(path: Path) -> Table:
    """``fix ave/time`` files (scalar and vector mode), ``print ... file`` and ``fix print`` output."""
    headers: list[str] = []
    data_lines: list[tuple[int, list[str]]] = []
    for lineno, raw in enumerate(Path(path).read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        if raw.lstrip().startswith("#"):
            headers.append(raw.lstrip()[1:].strip())
            continue
        words = raw.split()
        if words:
            data_lines.append((lineno, words))
    # fix ave/time in vector mode: "step nrows" lines, each followed by nrows "row v1 v2 ..." lines
    if any("Number-of-rows" in h for h in headers):
        return _read_vector_ave_time(path, headers, data_lines)
    numeric = all(all(_is_number(w) for w in words) for _, words in data_lines)
    widths = {len(words) for _, words in data_lines}
    if data_lines and numeric and len(widths) == 1:
        ncol = widths.pop()
        first = [float(words[0]) for _, words in data_lines]
        names = headers[-1].split() if headers else []
        if ncol >= 2 and all(v == int(v) for v in first) and len(set(first)) == len(first):
            value_names = names[1:] if len(names) == ncol else [f"col{k}" for k in range(2, ncol + 1)]
            return Table(
                columns=value_names,
                keys=[int(v) for v in first],
                values=[[float(w) for w in words[1:]] for _, words in data_lines],
                texts=[() for _ in data_lines],
                key_name="step",
            )
        value_names = names if len(names) == ncol else [f"col{k}" for k in range(1, ncol + 1)]
        return Table(
            columns=value_names,
            keys=[lineno for lineno, _ in data_lines],
            values=[[float(w) for w in words] for _, words in data_lines],
            texts=[() for _ in data_lines],
            key_name="line",
        )
    # free text: numbers compared by their position among the numbers of the line
    width = max((sum(_is_number(w) for w in words) for _, words in data_lines), default=0)
    return Table(
        columns=[f"number{k}" for k in range(1, width + 1)],
        keys=[lineno for lineno, _ in data_lines],
        values=[[float(w) for w in words if _is_number(w)] for _, words in data_lines],
        texts=[tuple(w for w in words if not _is_number(w)) for _, words in data_lines],
        key_name="line",
    )


def _read_vector_ave_time(path, headers, data_lines) -> Table:
    names = headers[-1].split() if headers else []
    value_names = names[1:] if names and names[0] == "Row" else None
    keys, values = [], []
    i = 0
    while i < len(data_lines):
        _, words = data_lines[i]
        try:
            step, nrows = int(float(words[0])), int(float(words[1]))
        except (IndexError, ValueError):
            raise ReadError(f"{path}: line {data_lines[i][0]}: expected 'TimeStep Number-of-rows'") from None
        for r in range(nrows):
            if i + 1 + r >= len(data_lines):
                raise ReadError(f"{path}: block at step {step} is truncated")
            row = data_lines[i + 1 + r][1]
            keys.append((step, int(float(row[0]))))
            values.append([_float_or_nan(w) for w in row[1:]])
        i += 1 + nrows
    width = max((len(v) for v in values), default=0)
    if value_names is None or len(value_names) != width:
        value_names = [f"col{k}" for k in range(2, width + 2)]
    return Table(value_names, keys, values, [() for _ in keys], "step")
