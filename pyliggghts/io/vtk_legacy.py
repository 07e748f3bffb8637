"""Legacy VTK files (``# vtk DataFile Version 5.1``) laid out as VTK 9.1's writers lay them out.

Debian's LIGGGHTS 3.8 writes its ``.vtk`` dumps through VTK 9.1 (vtkPolyDataWriter,
vtkRectilinearGridWriter).  Those files are plain text with a fixed layout, reproduced here so that
pyliggghts' dumps match LIGGGHTS' byte for byte and keep opening in ParaView (and meshio):

* ASCII numbers: ``%d`` for int, ``%g`` for float (points are stored as float), ``%.11g`` for double,
  each followed by a space, a newline after every 9 values of an array and one more at its end;
* BINARY: the same lines with big-endian raw values in place of the text, each array followed
  by a newline;
* cells in the 5.1 layout: ``VERTICES|POLYGONS <noffsets> <nconn>`` then ``OFFSETS vtktypeint64``
  and ``CONNECTIVITY vtktypeint64`` arrays;
* attribute arrays as ``FIELD FieldData <n>`` with ``<name> <ncomp> <ntuples> <type>`` lines,
  cell data before point data; a section is left out when it has no tuples.

meshio writes the same format version but with another header, other number formatting and line
breaks, and as ``SCALARS``/``VECTORS`` attributes; it reads these files back, which the tests use.
"""

import numpy as np

from .cformat_compiled import wrapped_text

# VTK type name -> (ASCII value format, its %g precision, big-endian numpy dtype)
TYPES = {
    "int": ("%d ", 0, ">i4"),
    "float": ("%g ", 6, ">f4"),
    "double": ("%.11g ", 11, ">f8"),
    "vtktypeint64": ("%d ", 0, ">i8"),
}


class Array:
    """One named attribute array: ``values`` has ``ntuples * ncomp`` entries (any shape)."""

    __slots__ = ("name", "ncomp", "vtype", "values")

    def __init__(self, name, values, vtype="double", ncomp=None):
        values = np.asarray(values) if vtype != "string" else list(values)
        if ncomp is None:
            ncomp = 1 if vtype == "string" or values.ndim == 1 else values.shape[1]
        self.name = name
        self.ncomp = ncomp
        self.vtype = vtype
        self.values = values

    @property
    def ntuples(self):
        n = len(self.values) if self.vtype == "string" else self.values.size
        return n // self.ncomp


def _data(values, vtype, binary):
    """The bytes of one array's values (the line that names its type is written by the caller)."""
    if vtype == "string":
        if binary:
            raise ValueError("binary legacy VTK string arrays are not supported")
        return ("".join(f"{_encode(s)}\n" for s in values) + "\n").encode()
    fmt, prec, dtype = TYPES[vtype]
    arr = np.asarray(values).reshape(-1)
    if binary:
        return arr.astype(dtype).tobytes() + b"\n"
    if vtype == "float":
        flat = arr.astype(np.float32).astype(np.float64)  # printf promotes float to double
    elif vtype == "double":
        flat = arr.astype(np.float64)
    else:
        flat = arr.astype(np.int64)
    return wrapped_text(flat, fmt, prec)


def _encode(name):
    """VTK escapes characters that would break the whitespace-separated layout as %XX."""
    out = []
    for ch in name:
        if ch.isspace() or ch == "%" or not ch.isprintable() or ord(ch) > 126:
            out.append("".join(f"%{b:02X}" for b in ch.encode()))
        else:
            out.append(ch)
    return "".join(out)


def _header(title, binary, dataset):
    mode = "BINARY" if binary else "ASCII"
    return f"# vtk DataFile Version 5.1\n{title}\n{mode}\nDATASET {dataset}\n".encode()


def _field(arrays, binary):
    parts = [f"FIELD FieldData {len(arrays)}\n".encode()]
    for arr in arrays:
        parts.append(f"{_encode(arr.name)} {arr.ncomp} {arr.ntuples} {arr.vtype}\n".encode())
        parts.append(_data(arr.values, arr.vtype, binary))
    return parts


def polydata(title, points, cell_kind=None, offsets=None, connectivity=None, cell_arrays=(),
             point_arrays=(), binary=False):
    """A POLYDATA file as bytes.

    ``points`` (n,3) are written as float; ``cell_kind`` is ``VERTICES`` or ``POLYGONS`` with the
    5.1 ``offsets`` (ncells+1) and ``connectivity`` arrays; arrays are :class:`Array` objects.
    """
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    npts = len(points)
    parts = [_header(title, binary, "POLYDATA"), f"POINTS {npts} float\n".encode(),
             _data(points, "float", binary)]
    ncells = 0 if offsets is None else len(offsets) - 1
    if cell_kind is not None and ncells > 0:
        parts.append(f"{cell_kind} {len(offsets)} {len(connectivity)}\n".encode())
        parts.append(b"OFFSETS vtktypeint64\n")
        parts.append(_data(offsets, "vtktypeint64", binary))
        parts.append(b"CONNECTIVITY vtktypeint64\n")
        parts.append(_data(connectivity, "vtktypeint64", binary))
    if ncells > 0 and cell_arrays:
        parts.append(f"CELL_DATA {ncells}\n".encode())
        parts += _field(cell_arrays, binary)
    if npts > 0 and point_arrays:
        parts.append(f"POINT_DATA {npts}\n".encode())
        parts += _field(point_arrays, binary)
    return b"".join(parts)


def vertices(n):
    """5.1 offsets and connectivity of ``n`` one-point cells (one vertex per particle)."""
    return np.arange(n + 1, dtype=np.int64), np.arange(n, dtype=np.int64)


def triangles(ntri):
    """5.1 offsets and connectivity of ``ntri`` triangles with three points each, not shared."""
    return np.arange(0, 3 * ntri + 1, 3, dtype=np.int64), np.arange(3 * ntri, dtype=np.int64)


def rectilinear_box(title, lo, hi, binary=False):
    """The 2x2x2 RECTILINEAR_GRID LIGGGHTS writes for the simulation box (coordinates as double)."""
    parts = [_header(title, binary, "RECTILINEAR_GRID"), b"DIMENSIONS 2 2 2\n"]
    for axis, label in enumerate("XYZ"):
        parts.append(f"{label}_COORDINATES 2 double\n".encode())
        parts.append(_data([lo[axis], hi[axis]], "double", binary))
    return b"".join(parts)
