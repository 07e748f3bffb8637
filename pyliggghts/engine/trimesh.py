"""Triangle mesh geometry and topology for mesh walls (LIGGGHTS' TriMesh / SurfaceMesh).

Per triangle: unit edge vectors ``edge_vec[t, k]`` from node k to node k+1, their lengths,
the unit surface normal, the bounding radius, the obtuse-angle node, and which edges and
corners take contacts.  An edge shared with a coplanar neighbour never takes a contact (the face
of one of the two does); an edge shared by two non-coplanar triangles takes contacts on one of
them only; a corner takes contacts on one triangle only, and none where two of its edges are
colinear.  That is what makes a sphere resting on the seam of a flat mesh feel one contact.
"""

import numpy as np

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


def _node_keys(nodes, tol):
    scale = max(float(np.abs(nodes).max()), 1.0)
    return np.round(nodes / (tol * scale)).astype(np.int64)


def topology(nodes, normal, edge_vec):
    """Edge and corner activity, and for each triangle the coplanar triangles it shares a node with.

    Returns (edge_active (ntri,3) bool, corner_active (ntri,3) bool, coplanar_ptr, coplanar_idx).
    """
    ntri = len(nodes)
    keys = _node_keys(nodes, 1e-10)
    node_of = {}
    node_id = np.empty((ntri, 3), dtype=np.int64)
    for t in range(ntri):
        for k in range(3):
            node_id[t, k] = node_of.setdefault(tuple(keys[t, k]), len(node_of))
    tris_at = [[] for _ in range(len(node_of))]
    for t in range(ntri):
        for k in range(3):
            tris_at[node_id[t, k]].append((t, k))

    def coplanar(a, b):
        return abs(float(normal[a] @ normal[b])) > CURVATURE

    edge_active = np.ones((ntri, 3), dtype=bool)
    edges = {}
    for t in range(ntri):
        for k in range(3):
            key = tuple(sorted((node_id[t, k], node_id[t, (k + 1) % 3])))
            edges.setdefault(key, []).append((t, k))
    for shared in edges.values():
        if len(shared) < 2:
            continue
        (a, ka), (b, kb) = shared[0], shared[1]
        if coplanar(a, b):
            edge_active[a, ka] = edge_active[b, kb] = False
        else:
            lo, hi = ((a, ka), (b, kb)) if a < b else ((b, kb), (a, ka))
            edge_active[lo] = False
            edge_active[hi] = True

    corner_active = np.zeros((ntri, 3), dtype=bool)
    for members in tris_at:
        vecs, ends = [], []
        any_active = False
        for t, k in members:
            # the two edges at node k: outgoing k->k+1 and incoming k-1->k (reversed)
            vecs += [edge_vec[t, k], -edge_vec[t, (k + 2) % 3]]
            ends += [node_id[t, (k + 1) % 3], node_id[t, (k + 2) % 3]]
            any_active |= bool(edge_active[t, k] or edge_active[t, (k + 2) % 3])
        colinear = False
        for i in range(len(vecs)):
            for j in range(i + 1, len(vecs)):
                if abs(float(vecs[i] @ vecs[j])) > CURVATURE and ends[i] != ends[j]:
                    colinear = True
        if colinear or not any_active:
            continue
        t_max, k_max = max(members)
        corner_active[t_max, k_max] = True

    neigh = [set() for _ in range(ntri)]
    for members in tris_at:
        for a, _ in members:
            for b, _ in members:
                if a != b and coplanar(a, b):
                    neigh[a].add(b)
    ptr = np.zeros(ntri + 1, dtype=np.int64)
    for t in range(ntri):
        ptr[t + 1] = ptr[t] + len(neigh[t])
    idx = np.array([b for t in range(ntri) for b in sorted(neigh[t])], dtype=np.int64)
    return edge_active, corner_active, ptr, idx


class TriMesh:
    """A surface mesh: ``nodes`` (ntri, 3, 3) and everything derived from them."""

    def __init__(self, mesh_id, nodes):
        self.id = mesh_id
        self.nodes = np.ascontiguousarray(nodes, dtype=np.float64)
        ntri = len(self.nodes)
        self.tri_id = np.arange(ntri, dtype=np.int64)
        self.node_velocity = np.zeros_like(self.nodes)
        self.f_tri = np.zeros((ntri, 3))
        self.f_total = np.zeros(3)
        self.torque_total = np.zeros(3)
        self.nodes_last_rebuild = self.nodes.copy()
        self.moving = False
        self.refresh()
        (self.edge_active, self.corner_active,
         self.coplanar_ptr, self.coplanar_idx) = topology(self.nodes, self.normal, self.edge_vec)

    @property
    def ntri(self):
        return len(self.nodes)

    def refresh(self):
        (self.edge_vec, self.edge_len, self.normal, self.rbound,
         self.obtuse, self.area) = surface_properties(self.nodes)

    def translate(self, dx):
        """Rigid translation: edge vectors and normals do not change."""
        self.nodes += dx

    def moved_more_than(self, dist):
        d2 = np.sum((self.nodes - self.nodes_last_rebuild) ** 2, axis=2)
        return bool(np.any(d2 > dist * dist))
