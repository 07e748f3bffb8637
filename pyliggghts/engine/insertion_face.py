"""A fix mesh/surface used as an insertion face (LIGGGHTS' TriMesh as an insertion mesh).

fix insert/stream picks its positions on the face as LIGGGHTS does: a triangle chosen with a
probability proportional to its area (a uniform number times the face's area, found in the
running sum of the areas by LIGGGHTS' bisection), then a point of that triangle from two uniform
numbers (u, v), drawn again while u + v > 1, as the barycentric weights (1 - u - v, v, u) of its
three nodes.  Those numbers come from the mesh's own generator (LIGGGHTS gives every mesh a Park-
Miller generator seeded 179424799), not from the fix's; the mesh keeps it for its whole life, so
that a second fix inserting on the same face goes on with the same sequence.

The areas, the first triangle's normal and the point-in-triangle test are computed with
LIGGGHTS' own operations (unit edge vectors times the reciprocal length, cross products in its
order), so that a point lands where LIGGGHTS puts it to the last bit.
"""

import math

import numpy as np
from numba import njit

# Domain::is_in_subdomain's margin where a side of the (sub)domain is a side of the box
SMALL_DMBRDR = 1.0e-8
# random_park's constants (engine/random_park.py), for the compiled sampling below
_IA, _IM, _IQ, _IR = 16807, 2147483647, 127773, 2836
_AM = 1.0 / _IM
# LIGGGHTS' seed of every mesh's generator (MultiNodeMesh: "big prime #")
MESH_SEED = 179424799
# TriMesh::isInElement's tolerance on the barycentric coordinates
SMALL_TRIMESH = 1.0e-10
# SurfaceMesh's default curvature: two neighbours are coplanar above this |cos| of their normals
CURVATURE = 1.0 - 0.00001


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _mag(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _unit(a, length):
    inv = 1.0 / length
    return (inv * a[0], inv * a[1], inv * a[2])


def edge_vectors(tri):
    """SurfaceMesh::calcEdgeVecLen: unit edge vectors from node k to node k+1, and lengths."""
    vecs, lens = [], []
    for k in range(3):
        e = _sub(tri[(k + 1) % 3], tri[k])
        length = _mag(e)
        vecs.append(_unit(e, length))
        lens.append(length)
    return vecs, lens


def surface_normal(tri):
    """SurfaceMesh::calcSurfaceNorm of a triangle that is not degenerate."""
    vecs, _ = edge_vectors(tri)
    n = _cross(vecs[0], vecs[1])
    if _mag(n) < 1e-15:
        n = _cross(vecs[1], vecs[2])
    return _unit(n, _mag(n))


def triangle_area(tri):
    """TriMesh::calcArea: half the cross product of the unit edge vectors times their lengths."""
    vecs, lens = edge_vectors(tri)
    return 0.5 * _mag(_cross(vecs[0], vecs[1])) * lens[0] * lens[1]


class InsertionFace:
    """The geometry of a mesh used for insertion, and LIGGGHTS' random points on it."""

    def __init__(self, mesh, random_park):
        self.mesh = mesh
        self.nodes = [tuple(tuple(float(c) for c in node) for node in tri) for tri in np.asarray(mesh.nodes)]
        acc = []
        total = 0.0
        for tri in self.nodes:
            area = triangle_area(tri)
            total = area if not acc else acc[-1] + area
            acc.append(total)
        self.area_acc = np.array(acc)
        # SurfaceMesh's areaMesh: the areas summed one by one (areaMeshOwned + areaMeshGhost)
        area_mesh = 0.0
        for tri in self.nodes:
            area_mesh += triangle_area(tri)
        self.area = area_mesh + 0.0
        self.random = insertion_random(mesh, random_park)
        nodes = np.asarray(mesh.nodes)
        self.lo = nodes.reshape(-1, 3).min(axis=0)
        self.hi = nodes.reshape(-1, 3).max(axis=0)

    @property
    def ntri(self):
        return len(self.nodes)

    def normal(self, t=0):
        return surface_normal(self.nodes[t])

    def node(self, t, k):
        return self.nodes[t][k]

    def is_planar(self):
        """SurfaceMesh::isPlanar: every two triangles that share an edge are coplanar."""
        normals = [surface_normal(tri) for tri in self.nodes]
        by_edge = {}
        for t, tri in enumerate(self.nodes):
            for k in range(3):
                key = tuple(sorted((tri[k], tri[(k + 1) % 3])))
                by_edge.setdefault(key, []).append(t)
        for shared in by_edge.values():
            for a in shared:
                for b in shared:
                    if a < b and not abs(_dot(normals[a], normals[b])) > CURVATURE:
                        return False
        return True

    def _search(self, area, lo, hi):
        """SurfaceMesh::searchElementByAreaAcc (LIGGGHTS' bisection, tests in its order)."""
        return int(_search(self.area_acc, area, lo, hi))

    def random_point(self):
        """TriMesh::generateRandomOwnedGhost: a point of the face, from the mesh's generator."""
        rnd = self.random
        chosen = self._search(rnd.uniform() * self.area, 0, self.ntri - 1)
        while True:
            u = rnd.uniform()
            v = rnd.uniform()
            if not u + v > 1:
                break
        b0 = 1.0 - u - v
        n0, n1, n2 = self.nodes[chosen]
        return [b0 * n0[d] + v * n1[d] + u * n2[d] for d in range(3)]

    def is_in_element(self, pos, t):
        """TriMesh::isInElement: barycentric test within LIGGGHTS' round-off."""
        n0, n1, n2 = self.nodes[t]
        v0 = _sub(n2, n0)
        v1 = _sub(n1, n0)
        v2 = _sub(pos, n0)
        dot00 = _dot(v0, v0)
        dot01 = _dot(v0, v1)
        dot02 = _dot(v0, v2)
        dot11 = _dot(v1, v1)
        dot12 = _dot(v1, v2)
        inv = 1.0 / (dot00 * dot11 - dot01 * dot01)
        u = (dot11 * dot02 - dot01 * dot12) * inv
        v = (dot00 * dot12 - dot01 * dot02) * inv
        return u > -SMALL_TRIMESH and v > -SMALL_TRIMESH and u + v < 1.0 + SMALL_TRIMESH

    def is_on_surface(self, pos):
        return any(self.is_in_element(pos, t) for t in range(self.ntri))


def insertion_random(mesh, random_park):
    """The mesh's own generator, made at its first use for insertion and kept with the mesh."""
    rnd = getattr(mesh, "insertion_random", None)
    if rnd is None:
        rnd = random_park(MESH_SEED)
        mesh.insertion_random = rnd
    return rnd


@njit(cache=True)
def _next_seed(seed):
    """One step of RanPark::uniform (Schrage's method: the exact 16807 seed mod 2^31 - 1)."""
    k = seed // _IQ
    seed = _IA * (seed - k * _IQ) - _IR * k
    if seed < 0:
        seed += _IM
    return seed


@njit(cache=True)
def _search(acc, area, lo, hi):
    while True:
        if (lo < 1 or area > acc[lo - 1]) and area <= acc[lo]:
            return lo
        if (hi < 1 or area > acc[hi - 1]) and area <= acc[hi]:
            return hi
        mid = (lo + hi) // 2
        if area > acc[mid]:
            lo = mid
        else:
            hi = mid


@njit(cache=True)
def _count_inside(ntry, mesh_seed, fix_seed, acc, area, nodes, normal, length, checklo, checkhi):
    inside = 0
    ntri = acc.shape[0]
    for _ in range(ntry):
        mesh_seed = _next_seed(mesh_seed)
        chosen = _search(acc, _AM * mesh_seed * area, 0, ntri - 1)
        while True:
            mesh_seed = _next_seed(mesh_seed)
            u = _AM * mesh_seed
            mesh_seed = _next_seed(mesh_seed)
            v = _AM * mesh_seed
            if not u + v > 1:
                break
        b0 = 1.0 - u - v
        fix_seed = _next_seed(fix_seed)
        r = -1.0 * (_AM * fix_seed * length)
        ok = True
        for d in range(3):
            p = b0 * nodes[chosen, 0, d] + v * nodes[chosen, 1, d] + u * nodes[chosen, 2, d]
            p = p + normal[d] * r
            if not (p >= checklo[d] and p < checkhi[d]):
                ok = False
        if ok:
            inside += 1
    return inside, mesh_seed, fix_seed


def count_inside(face, fix_random, ntry, normal, length, lo, hi):
    """FixInsertStream::calc_ins_fraction's ``ntry`` points: each a point of the face (the mesh's
    generator) pushed back by the fix's next uniform number times ``length`` against ``normal``;
    how many lie in the box ``lo``..``hi`` (Domain::is_in_subdomain of one process, with its
    margin).  Compiled, with the generators' own steps: both generators end where ``ntry`` calls
    of ``face.random_point`` and of ``fix_random.uniform`` leave them."""
    nodes = np.array(face.nodes, dtype=np.float64).reshape(-1, 3, 3)
    checklo = np.array([float(c) - SMALL_DMBRDR for c in lo])
    checkhi = np.array([float(c) + SMALL_DMBRDR for c in hi])
    inside, mesh_seed, fix_seed = _count_inside(
        int(ntry), int(face.random.seed), int(fix_random.seed), np.array(face.area_acc, dtype=np.float64),
        float(face.area), nodes, np.array(normal, dtype=np.float64), float(length), checklo, checkhi)
    face.random.seed = int(mesh_seed)
    fix_random.seed = int(fix_seed)
    return int(inside)
