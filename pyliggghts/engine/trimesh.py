"""Triangle mesh geometry and topology for mesh walls (LIGGGHTS' TriMesh / SurfaceMesh).

Per triangle: unit edge vectors ``edge_vec[t, k]`` from node k to node k+1, their lengths,
the unit surface normal, the bounding radius, the obtuse-angle node, and which edges and
corners take contacts.  An edge shared with a coplanar neighbour never takes a contact (the face
of one of the two does); an edge shared by two non-coplanar triangles takes contacts on one of
them only; a corner takes contacts on one triangle only, and none where two of its edges are
colinear.  That is what makes a sphere resting on the seam of a flat mesh feel one contact.
"""

import numpy as np
from numba import njit

from ..errors import DeckError

CURVATURE = 1.0 - 0.00001  # |n_a . n_b| above this: coplanar
PRECISION = 1e-8  # barycentric tolerance of a face contact, relative to the bounding diameter


def surface_properties(nodes):
    """Edge vectors and lengths, normals, bounding radius, obtuse-angle index, area."""
    edge = np.roll(nodes, -1, axis=1) - nodes
    edge_len = np.linalg.norm(edge, axis=2)
    edge_vec = edge / edge_len[:, :, None]
    normal = np.cross(edge_vec[:, 0], edge_vec[:, 1])
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    center = nodes.mean(axis=1)
    rbound = np.linalg.norm(nodes - center[:, None, :], axis=2).max(axis=1)
    # node k has an obtuse angle when its two edges point away from each other by more than 90°
    obtuse = -np.ones(len(nodes), dtype=np.int64)
    for k in range(3):
        dot = np.einsum("ij,ij->i", edge_vec[:, k], edge_vec[:, (k + 2) % 3])
        obtuse[dot > 0.0] = k
    area = 0.5 * np.linalg.norm(np.cross(edge[:, 0], -edge[:, 2]), axis=1)
    return edge_vec, edge_len, normal, rbound, obtuse, area


def face_only_edge_normals(edge_vec, normal, edge_active, corner_active):
    """Per triangle that takes face contacts only (no active edge or corner: the inside of a
    flat patch), the unit normals of its edges in its plane, pointing out; zero rows for every
    other triangle.  A sphere whose centre lies beyond one of those edges can touch such a
    triangle nowhere, which spares the mesh wall most resolutions on a subdivided flat face."""
    out = np.cross(edge_vec, normal[:, None, :])
    out[edge_active.any(axis=1) | corner_active.any(axis=1)] = 0.0
    return out


@njit(cache=True)
def turn_geometry(nodes, edge_vec, normal, face_out, face_only):
    """``surface_properties``' edge vectors and normals and ``face_only_edge_normals`` of nodes
    that turned, written into the arrays in place (the compiled step holds them)."""
    for t in range(nodes.shape[0]):
        for k in range(3):
            k1 = (k + 1) % 3
            ex = nodes[t, k1, 0] - nodes[t, k, 0]
            ey = nodes[t, k1, 1] - nodes[t, k, 1]
            ez = nodes[t, k1, 2] - nodes[t, k, 2]
            length = np.sqrt(ex * ex + ey * ey + ez * ez)
            edge_vec[t, k, 0] = ex / length
            edge_vec[t, k, 1] = ey / length
            edge_vec[t, k, 2] = ez / length
        ax, ay, az = edge_vec[t, 0, 0], edge_vec[t, 0, 1], edge_vec[t, 0, 2]
        bx, by, bz = edge_vec[t, 1, 0], edge_vec[t, 1, 1], edge_vec[t, 1, 2]
        nx = ay * bz - az * by
        ny = az * bx - ax * bz
        nz = ax * by - ay * bx
        nlen = np.sqrt(nx * nx + ny * ny + nz * nz)
        normal[t, 0] = nx / nlen
        normal[t, 1] = ny / nlen
        normal[t, 2] = nz / nlen
        for k in range(3):
            if face_only[t]:
                ex, ey, ez = edge_vec[t, k, 0], edge_vec[t, k, 1], edge_vec[t, k, 2]
                face_out[t, k, 0] = ey * normal[t, 2] - ez * normal[t, 1]
                face_out[t, k, 1] = ez * normal[t, 0] - ex * normal[t, 2]
                face_out[t, k, 2] = ex * normal[t, 1] - ey * normal[t, 0]
            else:
                face_out[t, k, 0] = 0.0
                face_out[t, k, 1] = 0.0
                face_out[t, k, 2] = 0.0


def _node_keys(nodes, tol):
    scale = max(float(np.abs(nodes).max()), 1.0)
    return np.round(nodes / (tol * scale)).astype(np.int64)


def topology(nodes, normal, edge_vec):
    """Edge and corner activity, and for each triangle the coplanar triangles it shares a node with.

    Returns (edge_active (ntri,3) bool, corner_active (ntri,3) bool, coplanar_ptr, coplanar_idx).
    Nodes are matched by position (to 1e-10 of the mesh's extent); where more than two triangles
    share an edge, the first two in file order decide it.
    """
    ntri = len(nodes)
    keys = _node_keys(nodes, 1e-10).reshape(-1, 3)
    node_id = np.unique(keys, axis=0, return_inverse=True)[1].reshape(ntri, 3).astype(np.int64)
    # corners k of triangle t as entries 3t+k; an edge k runs from corner k to corner k+1
    ends = np.stack([node_id, np.roll(node_id, -1, axis=1)], axis=2).reshape(-1, 2)
    lo, hi = ends.min(axis=1), ends.max(axis=1)
    entry = np.arange(3 * ntri)
    by_edge = np.lexsort((entry, hi, lo))
    by_node = np.argsort(node_id.ravel(), kind="stable")
    edge_active, corner_active, pairs = _activity_and_pairs(lo, hi, by_edge, node_id, by_node, edge_vec, normal)
    pairs = np.unique(pairs[:, 0] * ntri + pairs[:, 1])
    ptr = np.zeros(ntri + 1, dtype=np.int64)
    ptr[1:] = np.cumsum(np.bincount(pairs // ntri, minlength=ntri)) if ntri else 0
    return edge_active, corner_active, ptr, (pairs % max(ntri, 1)).astype(np.int64)


@njit(cache=True)
def _activity_and_pairs(lo, hi, by_edge, node_id, by_node, edge_vec, normal):
    """(edge activity, corner activity, coplanar pairs) in one kernel: one cache load at start-up
    instead of three."""
    edge_active = _edge_activity(lo, hi, by_edge, normal)
    corner_active = _corner_activity(node_id, by_node, edge_vec, edge_active)
    return edge_active, corner_active, _coplanar_pairs(node_id.ravel(), by_node, normal)


@njit(cache=True)
def _coplanar(normal, a, b):
    return abs(normal[a, 0] * normal[b, 0] + normal[a, 1] * normal[b, 1] + normal[a, 2] * normal[b, 2]) > CURVATURE


@njit(cache=True)
def _edge_activity(lo, hi, by_edge, normal):
    """An edge shared with a coplanar neighbour takes no contact on either; one shared by two
    non-coplanar triangles only on the later of them."""
    edge_active = np.ones((len(lo) // 3, 3), dtype=np.bool_)
    start = 0
    while start < len(by_edge):
        e = by_edge[start]
        end = start + 1
        while end < len(by_edge) and lo[by_edge[end]] == lo[e] and hi[by_edge[end]] == hi[e]:
            end += 1
        if end - start >= 2:
            f = by_edge[start + 1]
            a, ka, b, kb = e // 3, e % 3, f // 3, f % 3
            if _coplanar(normal, a, b):
                edge_active[a, ka] = False
                edge_active[b, kb] = False
            elif a < b:
                edge_active[a, ka] = False
                edge_active[b, kb] = True
            else:
                edge_active[b, kb] = False
                edge_active[a, ka] = True
        start = end
    return edge_active


@njit(cache=True)
def _corner_activity(node_id, by_node, edge_vec, edge_active):
    """A node takes corner contacts on the last triangle meeting there, unless two of its edges
    are colinear (the node lies inside a straight edge) or none of its edges is active."""
    ntri = node_id.shape[0]
    flat_id = node_id.ravel()
    corner_active = np.zeros((ntri, 3), dtype=np.bool_)
    start = 0
    while start < len(by_node):
        end = _node_group_end(flat_id, by_node, start)
        any_active = False
        colinear = False
        last = -1
        # the two edges at each member corner: outgoing k->k+1, incoming k-1->k reversed
        for i in range(2 * (end - start)):
            ei = by_node[start + i // 2]
            ti, ki = ei // 3, ei % 3
            last = max(last, ei)
            if i % 2 == 0:
                any_active |= edge_active[ti, ki] or edge_active[ti, (ki + 2) % 3]
            ki_edge = ki if i % 2 == 0 else (ki + 2) % 3
            ki_end = (ki + 1) % 3 if i % 2 == 0 else (ki + 2) % 3
            for j in range(i + 1, 2 * (end - start)):
                ej = by_node[start + j // 2]
                tj, kj = ej // 3, ej % 3
                kj_edge = kj if j % 2 == 0 else (kj + 2) % 3
                kj_end = (kj + 1) % 3 if j % 2 == 0 else (kj + 2) % 3
                dot = (edge_vec[ti, ki_edge, 0] * edge_vec[tj, kj_edge, 0]
                       + edge_vec[ti, ki_edge, 1] * edge_vec[tj, kj_edge, 1]
                       + edge_vec[ti, ki_edge, 2] * edge_vec[tj, kj_edge, 2])
                if abs(dot) > CURVATURE and node_id[ti, ki_end] != node_id[tj, kj_end]:
                    colinear = True
        if any_active and not colinear:
            corner_active[last // 3, last % 3] = True
        start = end
    return corner_active


@njit(cache=True)
def _node_group_end(flat_id, by_node, start):
    """End of the run of entries in ``by_node`` (sorted by node) that starts at ``start``."""
    end = start + 1
    while end < len(by_node) and flat_id[by_node[end]] == flat_id[by_node[start]]:
        end += 1
    return end


@njit(cache=True)
def _walk_coplanar(flat_id, by_node, normal, pairs):
    """Count the (a, b) of distinct coplanar triangles sharing a node, written into ``pairs``
    where it has rows."""
    count = 0
    start = 0
    while start < len(by_node):
        end = _node_group_end(flat_id, by_node, start)
        for i in range(start, end):
            a = by_node[i] // 3
            for j in range(start, end):
                b = by_node[j] // 3
                if a != b and _coplanar(normal, a, b):
                    if pairs.shape[0]:
                        pairs[count, 0] = a
                        pairs[count, 1] = b
                    count += 1
        start = end
    return count


@njit(cache=True)
def _coplanar_pairs(flat_id, by_node, normal):
    """(a, b) for every two distinct coplanar triangles that share a node (with repeats)."""
    pairs = np.empty((_walk_coplanar(flat_id, by_node, normal, np.empty((0, 2), dtype=np.int64)), 2),
                     dtype=np.int64)
    _walk_coplanar(flat_id, by_node, normal, pairs)
    return pairs


def check_elements(mesh_id, nodes):
    """Refuse elements no contact can be computed with, before any geometry is derived from them:
    a vertex that is not a finite number (LIGGGHTS finds no processor for such an element and
    reports it lost) and a triangle of zero area (LIGGGHTS divides by its edge lengths)."""
    finite = np.all(np.isfinite(nodes), axis=(1, 2))
    if not finite.all():
        raise DeckError(f"Mesh (id {mesh_id}): {int((~finite).sum())} mesh elements have been lost / left the "
                        f"domain: element {int(np.argmin(finite)) + 1} has a vertex that is not a finite number")
    doubled = np.linalg.norm(np.cross(nodes[:, 1] - nodes[:, 0], nodes[:, 2] - nodes[:, 0]), axis=1)
    size = np.max(np.linalg.norm(nodes - nodes[:, :1], axis=2), axis=1)
    flat = doubled <= 1e-12 * np.maximum(size, np.finfo(float).tiny) ** 2
    if flat.any():
        raise DeckError(f"Mesh (id {mesh_id}): {int(flat.sum())} degenerate mesh elements (zero area), "
                        f"the first is element {int(np.argmax(flat)) + 1}")


class TriMesh:
    """A surface mesh: ``nodes`` (ntri, 3, 3) and everything derived from them."""

    def __init__(self, mesh_id, nodes, contacts=True):
        """``contacts``: find which edges and corners can be touched (a kernel; a dry run, which
        resolves no contact, skips it)."""
        self.id = mesh_id
        self.nodes = np.ascontiguousarray(nodes, dtype=np.float64)
        check_elements(mesh_id, self.nodes)
        ntri = len(self.nodes)
        self.tri_id = np.arange(ntri, dtype=np.int64)
        self.node_velocity = np.zeros_like(self.nodes)
        self.f_tri = np.zeros((ntri, 3))
        self.f_total = np.zeros(3)
        self.torque_total = np.zeros(3)
        self.nodes_last_rebuild = self.nodes.copy()
        self.moving = False
        self.turning = False  # moved by more than translations (fix move/mesh rotate)
        self.edge_active = self.corner_active = None
        self.refresh()
        if not contacts:
            return
        (self.edge_active, self.corner_active,
         self.coplanar_ptr, self.coplanar_idx) = topology(self.nodes, self.normal, self.edge_vec)
        self.face_out = face_only_edge_normals(self.edge_vec, self.normal, self.edge_active, self.corner_active)
        self.face_only = ~(self.edge_active.any(axis=1) | self.corner_active.any(axis=1))

    @property
    def ntri(self):
        return len(self.nodes)

    def refresh(self):
        (self.edge_vec, self.edge_len, self.normal, self.rbound,
         self.obtuse, self.area) = surface_properties(self.nodes)
        if self.edge_active is not None:
            self.face_out = face_only_edge_normals(self.edge_vec, self.normal, self.edge_active,
                                                   self.corner_active)

    def turned(self):
        """After a rotation of the nodes: the directions again, in place (the lengths, bounding
        radii and angles are those of the same triangles)."""
        turn_geometry(self.nodes, self.edge_vec, self.normal, self.face_out, self.face_only)

    def translate(self, dx):
        """Rigid translation: edge vectors and normals do not change."""
        self.nodes += dx

    def moved_more_than(self, dist):
        d2 = np.sum((self.nodes - self.nodes_last_rebuild) ** 2, axis=2)
        return bool(np.any(d2 > dist * dist))
