"""Edge and corner activity of mesh walls: which triangle of a shared edge or node takes contacts."""

import numpy as np

from pyliggghts.engine.trimesh import surface_properties, topology

# the unit cube, two triangles per face, outward normals
_CUBE_FACES = [
    ((0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)),  # z = 0
    ((0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)),  # z = 1
    ((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)),  # y = 0
    ((0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)),  # y = 1
    ((0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)),  # x = 0
    ((1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)),  # x = 1
]


def cube():
    tris = []
    for a, b, c, d in _CUBE_FACES:
        tris += [(a, b, c), (a, c, d)]
    return np.array(tris, dtype=float)


def _run(nodes):
    ev, _el, normal, _rb, _ob, _area = surface_properties(nodes)
    return topology(nodes, normal, ev)


def _edges(nodes):
    """{sorted node pair: [(triangle, k), ...]} in file order."""
    out = {}
    for t in range(len(nodes)):
        for k in range(3):
            key = tuple(sorted((tuple(nodes[t, k]), tuple(nodes[t, (k + 1) % 3]))))
            out.setdefault(key, []).append((t, k))
    return out


def test_cube_edges_take_contacts_on_one_triangle_and_diagonals_on_none():
    nodes = cube()
    edge_active, _corner, _ptr, _idx = _run(nodes)
    for shared in _edges(nodes).values():
        assert len(shared) == 2
        (a, ka), (b, kb) = shared
        if a // 2 == b // 2:  # the diagonal of one face: coplanar
            assert not edge_active[a, ka] and not edge_active[b, kb]
        else:  # a cube edge: the later triangle takes it
            assert not edge_active[min(shared)] and edge_active[max(shared)]


def test_cube_corners_take_contacts_once_each_on_the_last_triangle():
    nodes = cube()
    _edge, corner_active, _ptr, _idx = _run(nodes)
    at = {}
    for t in range(len(nodes)):
        for k in range(3):
            at.setdefault(tuple(nodes[t, k]), []).append((t, k))
    assert len(at) == 8
    for members in at.values():
        assert [m for m in members if corner_active[m]] == [max(members)]


def test_coplanar_neighbours_are_the_triangles_of_the_same_face():
    nodes = cube()
    _edge, _corner, ptr, idx = _run(nodes)
    for t in range(len(nodes)):
        assert list(idx[ptr[t]:ptr[t + 1]]) == [t ^ 1]


def test_a_node_inside_a_straight_edge_takes_no_corner_contact():
    # a flat strip of four triangles whose middle nodes lie on its straight long edges
    p = np.array([(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0), (1, 1, 0), (2, 1, 0)], dtype=float)
    nodes = p[[(0, 1, 4), (0, 4, 3), (1, 2, 5), (1, 5, 4)]]
    edge_active, corner_active, _ptr, _idx = _run(nodes)
    for t in range(4):
        for k in range(3):
            if tuple(nodes[t, k]) in {(1.0, 0.0, 0.0), (1.0, 1.0, 0.0)}:
                assert not corner_active[t, k]
    # the shared inner edges are coplanar: no triangle takes them
    for shared in _edges(nodes).values():
        if len(shared) == 2:
            assert not any(edge_active[m] for m in shared)
