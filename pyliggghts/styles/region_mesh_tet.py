"""region mesh/tet: the inside of a tetrahedral mesh read from an ASCII VTK unstructured grid
(LIGGGHTS' region_mesh_tet.cpp and input_mesh_tet.cpp).

    region ID mesh/tet file F scale s move dx dy dz rotate ax ay az [units box] [side ...] ...

Each point of the file is moved, then scaled, then turned about x, y and z by the angles (in
degrees), as LIGGGHTS does; cells of other types than tetrahedra (VTK type 10) are left out with
LIGGGHTS' warning.  A point is inside when it lies strictly inside one of the tetrahedra (all four
signed volumes positive, computed as LIGGGHTS computes them, so a point on a face shared by two
tetrahedra is in neither, as there).  The test runs over the tetrahedra whose bounding boxes
meet the point's cell of a grid over the mesh, the largest first, until one holds it.  The
region's volume is the sum of the tetrahedra's.
"""

import math
import os

import numpy as np

from ..deck import numbers
from ..deck.signature import Arg, Choice, File, Messages, Signature, Word
from ..errors import DeckError
from ..registry import style
from .region_base import COMMON_KEYWORDS, HEAD_ARGS, ILLEGAL, Region

ILLEGAL_TET = "Illegal region mesh/tet command"
VTK_TETRA = 10
SMALL_DMBRDR = 1.0e-8  # LIGGGHTS' padding of a subdomain that touches the box's side


def _literal(word, message):
    return Choice(word, message=message)


def tet_volumes(v0, v1, v2, v3):
    """LIGGGHTS' signed volume of each tetrahedron (v0..v3: (n, 3) arrays), term by term."""
    a = v3 - v1
    b = v2 - v1
    c = v0 - v1
    cp0 = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    cp1 = -a[:, 0] * b[:, 2] + a[:, 2] * b[:, 0]
    cp2 = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return (cp0 * c[:, 0] + cp1 * c[:, 1] + cp2 * c[:, 2]) / 6.0


def _turn(points, angles_deg):
    """The rotation of input_mesh_tet.cpp, written out as there."""
    phix, phiy, phiz = (a * math.pi / 180.0 for a in angles_deg)
    cx, sx, cy, sy, cz, sz = (math.cos(phix), math.sin(phix), math.cos(phiy), math.sin(phiy),
                              math.cos(phiz), math.sin(phiz))
    x, y, z = points[:, 0], points[:, 1], points[:, 2]
    out = np.empty_like(points)
    out[:, 0] = x * cy * cz + y * (cz * sx * sy - cx * sz) + z * (cx * cz * sy + sx * sz)
    out[:, 1] = x * cy * sz + z * (-cz * sx + cx * sy * sz) + y * (cx * cz + sx * sy * sz)
    out[:, 2] = z * cx * cy + y * cy * sx - x * sy
    return out


def read_tet_mesh(path, cmd):
    """(points (n, 3), tetrahedra (m, 4) of point indices, notes): the ASCII VTK file's grid, with
    LIGGGHTS' checks of its sections; the notes are LIGGGHTS' lines about empty lines."""
    if len(path) < 5:
        raise cmd.error("Illegal command, file name too short for input of tet mesh")
    if not os.path.exists(path):
        raise cmd.error(f"Cannot open mesh file {path}")
    with open(path, encoding="utf-8", errors="replace") as fh:
        lines = fh.read().splitlines()
    # LIGGGHTS reads the lines as deck lines: a '#' starts a comment, and an empty line (the VTK
    # header's first line among them) gets its note
    words = [line.split("#", 1)[0].split() for line in lines]
    empty = sum(1 for w in words if not w)
    head = [w for w in words if w][1:4]  # LIGGGHTS' lines 2..4, after the title
    if len(head) < 1 or head[0][0] != "ASCII":
        raise cmd.error("Expecting ASCII VTK mesh file, cannot continue")
    if len(head) < 2 or head[1][:2] != ["DATASET", "UNSTRUCTURED_GRID"]:
        raise cmd.error("Expecting ASCII VTK unstructured grid mesh file, cannot continue")
    if len(head) < 3 or head[2][0] != "POINTS":
        raise cmd.error("Expecting 'POINTS' section in ASCII VTK mesh file, cannot continue")
    import meshio  # here: 0.1 s at start-up for the decks that read no mesh

    try:
        mesh = meshio.read(path, file_format="vtk")
    except Exception as err:  # meshio's own errors name what it could not read
        raise cmd.error(f"Cannot read mesh file {path}: {err}") from None
    points = np.asarray(mesh.points, dtype=np.float64).reshape(-1, 3)
    if not np.all(np.isfinite(points)):
        raise cmd.error(f"Mesh file {path} has a point with a non-finite coordinate")
    blocks = [np.asarray(b.data, dtype=np.int64) for b in mesh.cells if b.type == "tetra"]
    other = any(b.type != "tetra" for b in mesh.cells)
    tets = np.concatenate(blocks) if blocks else np.zeros((0, 4), dtype=np.int64)
    return points, tets, empty, other


class TetGrid:
    """Cells over the mesh's bounding box, each listing the tetrahedra whose bounding box meets it
    (compressed rows: ``start[c]:start[c+1]`` of ``tets``), the largest first: a point inside the
    mesh is mostly found in its cell's first tetrahedra.  The cells are a quarter of the usual size of a
    tetrahedron's box, so that a cell lists few more tetrahedra than those around its points."""

    MAX_CELLS_PER_DIM = 256
    CELL = 0.25  # a cell's size, in a typical tetrahedron's box

    def __init__(self, lo, hi, tlo, thi, volumes):
        extent = np.maximum(hi - lo, 1e-300)
        typical = np.maximum(np.median(thi - tlo, axis=0), extent / self.MAX_CELLS_PER_DIM)
        self.dims = np.clip(np.ceil(extent / (self.CELL * typical)), 1, self.MAX_CELLS_PER_DIM).astype(np.int64)
        self.lo, self.size = lo, extent / self.dims
        clo = self._cell(tlo)
        chi = self._cell(thi)
        span = chi - clo + 1
        counts = span.prod(axis=1)
        owner = np.repeat(np.arange(len(tlo)), counts)
        # the cells of each tetrahedron's box, walked by an offset within its span
        offset = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        sp = span[owner]
        ix = clo[owner, 0] + offset % sp[:, 0]
        iy = clo[owner, 1] + (offset // sp[:, 0]) % sp[:, 1]
        iz = clo[owner, 2] + offset // (sp[:, 0] * sp[:, 1])
        key = (iz * self.dims[1] + iy) * self.dims[0] + ix
        order = np.lexsort((-volumes[owner], key))
        self.tets = owner[order]
        self.start = np.searchsorted(key[order], np.arange(self.dims.prod() + 1))

    def _cell(self, x):
        c = np.floor((x - self.lo) / self.size).astype(np.int64)
        return np.clip(c, 0, self.dims - 1)

    def rows(self, x):
        """Each point's first candidate in ``tets`` and the number of candidates."""
        c = self._cell(x)
        key = (c[:, 2] * self.dims[1] + c[:, 1]) * self.dims[0] + c[:, 0]
        first = self.start[key]
        return first, self.start[key + 1] - first


def _mesh_tet_signature():
    words = (Arg("file", _literal("file", ILLEGAL_TET + ", expecting keyword 'scale'"), attr="file_word"),
             Arg("filename", File()),
             Arg("scale", _literal("scale", ILLEGAL_TET + ", expecting keyword 'scale'"), attr="scale_word"),
             Arg("s", Word(), attr="scale_factor", doc="read with atof"),
             Arg("move", _literal("move", ILLEGAL_TET + ", expecting keyword 'move'"), attr="move_word"),
             Arg("dx", Word()), Arg("dy", Word()), Arg("dz", Word()),
             Arg("rotate", _literal("rotate", ILLEGAL_TET + ", expecting keyword 'rotate'"), attr="rotate_word"),
             Arg("ax", Word(), doc="degrees about x"), Arg("ay", Word()), Arg("az", Word()))
    return Signature("region", args=HEAD_ARGS + words, keywords=COMMON_KEYWORDS,
                     messages=Messages(too_few=ILLEGAL_TET, missing=ILLEGAL, unknown=ILLEGAL))


@style("region", "mesh/tet")
class RegionMeshTet(Region):
    """region ID mesh/tet file F scale s move dx dy dz rotate ax ay az [keywords]"""

    args = _mesh_tet_signature().args[len(HEAD_ARGS):]

    def define(self, params, cmd):
        sim = self.sim
        if params.units == "lattice" and "units" in params.given:
            raise cmd.error("Lattice scaling not implemented for region mesh/tet, please use 'units box'")
        if sim.box is None:
            raise cmd.error("Cannot load mesh before simulation box is defined.")
        scale = numbers.atof(params.scale_factor)
        move = np.array([numbers.atof(w) for w in (params.dx, params.dy, params.dz)])
        angles = [numbers.atof(w) for w in (params.ax, params.ay, params.az)]
        points, tets, empty, other = read_tet_mesh(params.filename, cmd)
        for _ in range(empty):
            sim.message("Note: Skipping empty line in VTK mesh file")
        points = _turn((points + move) * scale, angles)
        lo, hi = (np.asarray(b, dtype=np.float64) for b in sim.box)
        if np.any((points < lo) | (points > hi)):
            raise cmd.error("VTK mesh file is incompatible with simulation box: One or more vertices outside "
                            "simulation box")
        if other:
            sim.warning("VTK file contains other types than tetrahedra - only tets are currently supported in "
                        "LIGGGHTS, other cells are discarded")
        if len(tets) == 0:
            raise cmd.error("VTK mesh file containing no tet cell - cannnot continue")
        if np.any((tets < 0) | (tets >= len(points))):
            raise cmd.error(f"Mesh file {params.filename} has a cell with a point index out of range")
        nodes = points[tets]  # (m, 4, 3)
        vol = tet_volumes(nodes[:, 0], nodes[:, 1], nodes[:, 2], nodes[:, 3])
        # a tetrahedron of negative orientation has its first and last node swapped
        flip = vol < 0.0
        nodes[flip, 0], nodes[flip, 3] = nodes[flip, 3].copy(), nodes[flip, 0].copy()
        vol = tet_volumes(nodes[:, 0], nodes[:, 1], nodes[:, 2], nodes[:, 3])
        if np.any(vol < 0.0):
            raise cmd.error("Fatal error: RegTetMesh::add_tet: vol < 0")
        self.nodes = nodes
        self.volumes = vol
        self.acc_volume = np.cumsum(vol)  # LIGGGHTS adds them up one after the other
        self.total_volume = float(self.acc_volume[-1])
        self.mesh_lo = nodes.reshape(-1, 3).min(axis=0)
        self.mesh_hi = nodes.reshape(-1, 3).max(axis=0)
        self.set_extent(self.mesh_lo, self.mesh_hi)
        self.grid = TetGrid(self.mesh_lo, self.mesh_hi, nodes.min(axis=1), nodes.max(axis=1), vol)

    # ---- inside ----------------------------------------------------------------------------------
    def inside(self, x, chunk=1 << 18):
        x = np.asarray(x, dtype=np.float64).reshape(-1, 3)
        out = np.zeros(len(x), dtype=bool)
        lo, hi = (np.asarray(b, dtype=np.float64) for b in self.sim.box)
        # LIGGGHTS' is_in_subdomain: the box, padded by 1e-8 on its sides (one process)
        ok = np.all((x >= lo - SMALL_DMBRDR) & (x < hi + SMALL_DMBRDR), axis=1)
        if self.bboxflag:
            ok &= np.all((x >= self.extent_lo) & (x <= self.extent_hi), axis=1)
        todo = np.flatnonzero(ok)
        for start in range(0, len(todo), chunk):
            part = todo[start:start + chunk]
            out[part] = self._inside_mesh(x[part])
        return out

    def _inside_mesh(self, x):
        """Round r tests each point still unresolved against its cell's r-th tetrahedron."""
        first, count = self.grid.rows(x)
        found = np.zeros(len(x), dtype=bool)
        todo = np.flatnonzero(count > 0)
        n = self.nodes
        r = 0
        while len(todo):
            tet = self.grid.tets[first[todo] + r]
            p = x[todo]
            n0, n1, n2, n3 = n[tet, 0], n[tet, 1], n[tet, 2], n[tet, 3]
            hit = tet_volumes(n0, n1, n2, p) > 0.0
            hit &= tet_volumes(n0, n1, p, n3) > 0.0
            hit &= tet_volumes(n0, p, n2, n3) > 0.0
            hit &= tet_volumes(p, n1, n2, n3) > 0.0
            found[todo[hit]] = True
            r += 1
            todo = todo[~hit & (count[todo] > r)]
        return found

    def surface_interior(self, p, cut):
        raise DeckError("This feature is not available for tet mesh regions")

    def surface_exterior(self, p, cut):
        raise DeckError("This feature is not available for tet mesh regions")

    # ---- random points and volume: from the tetrahedra, as LIGGGHTS draws them -------------------
    def _random_tet(self):
        """RegTetMesh::tet_rand_tri: a tetrahedron drawn by volume, LIGGGHTS' bisection of the
        running sums, step for step (its ends and its failures included)."""
        acc = self.acc_volume
        rd = self.total_volume * self.random.uniform()
        ntet = len(acc)
        i, imin, imax = ntet // 2, 0, ntet - 1
        for _ in range(10000):
            if rd < acc[i] and (i == 0 or rd > acc[i - 1]):
                return i
            if imax == imin:
                break
            if rd > acc[i]:
                imin = i
                i = (imax + imin) // 2
                if i == imin:
                    i += 1
            elif rd < acc[i - 1]:
                imax = i
                i = (imax + imin) // 2
                if i == imin:
                    i += 1
                if i == imax and i > 0:
                    i -= 1
            else:
                break
        raise DeckError("internal error")

    def _random_point_in(self, itet):
        """RegTetMesh::tet_randpos: three draws folded into barycentric coordinates."""
        u = self.random.uniform
        s, t, w = u(), u(), u()
        if s + t > 1.0:
            s, t = 1.0 - s, 1.0 - t
        if t + w > 1.0:
            tmp = w
            w = 1.0 - s - t
            t = 1.0 - tmp
        elif s + t + w > 1.0:
            tmp = w
            w = s + t + w - 1.0
            s = 1.0 - t - tmp
        bary = (1.0 - s - t - w, s, t, w)
        n = self.nodes[itet]
        pos = np.array([bary[0] * n[0, d] + bary[1] * n[1, d] + bary[2] * n[2, d] + bary[3] * n[3, d]
                        for d in range(3)])
        if pos[0] == 0.0 and pos[1] == 0.0 and pos[2] == 0.0:
            raise DeckError("illegal RegTetMesh::mesh_randpos")
        return pos

    def generate_random(self, sim, subdomain=True):
        """A point drawn uniformly in the mesh: a tetrahedron by volume, then a point in it (four
        draws a try); with ``subdomain``, again until it lies in this process' part of the box."""
        if not self.interior:
            raise DeckError("Impossible to generate random points on tet mesh region with side = out")
        lo, hi = (np.asarray(b, dtype=np.float64) for b in sim.box)
        for _ in range(10000):
            pos = self._random_point_in(self._random_tet())
            if not subdomain or np.all((pos >= lo - SMALL_DMBRDR) & (pos < hi + SMALL_DMBRDR)):
                return pos
        raise DeckError("internal error")

    def generate_random_shrinkby_cut(self, sim, cut, subdomain=True):
        raise DeckError("random points away from a region mesh/tet's surface (all_in) are not supported by "
                        "pyliggghts yet")

    def volume_mc(self, sim, n_test, cutflag, cut):
        """LIGGGHTS' volume of a tet mesh: the tetrahedra's sum (no Monte Carlo draw)."""
        if self.total_volume == 0.0:
            raise DeckError("mesh/tet region has zero volume, cannot continue")
        return self.total_volume, self.total_volume


RegionMeshTet.signature = _mesh_tet_signature()
