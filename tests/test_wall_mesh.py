"""The sphere-triangle resolution of fix wall/gran mesh against an independent closest-point
construction, and the candidate lists against a scan of every atom and triangle."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck
from pyliggghts.engine import trimesh
from pyliggghts.engine.trimesh import surface_properties
from pyliggghts.engine.wall_mesh import LARGE, mesh_candidates, resolve_tri_sphere, triangle

ROOT = Path(__file__).resolve().parents[1]


def closest_point_on_triangle(p, a, b, c):
    """Closest point of triangle abc to p: the nearest of the face projection (when it falls
    inside) and the nearest points of the three edge segments."""
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n)
    q = p - np.dot(p - a, n) * n
    best = []
    # inside test with the signs of the sub-triangle normals
    inside = all(np.dot(np.cross(v1 - v0, q - v0), n) >= 0.0 for v0, v1 in ((a, b), (b, c), (c, a)))
    if inside:
        best.append(q)
    for v0, v1 in ((a, b), (b, c), (c, a)):
        e = v1 - v0
        s = np.clip(np.dot(p - v0, e) / np.dot(e, e), 0.0, 1.0)
        best.append(v0 + s * e)
    return min(best, key=lambda y: np.linalg.norm(p - y))


@pytest.fixture(scope="module")
def triangles():
    rng = np.random.default_rng(7)
    nodes = rng.normal(size=(60, 3, 3))
    return nodes, surface_properties(nodes)


def test_resolution_finds_the_closest_point_of_every_triangle(triangles):
    nodes, (ev, el, normal, rbound, obtuse, _area) = triangles
    assert (obtuse >= 0).sum() > 10  # obtuse corners take their own branch
    active = np.ones((len(nodes), 3), dtype=np.bool_)
    rng = np.random.default_rng(8)
    r = 0.05
    for t in range(len(nodes)):
        for p in rng.normal(size=(40, 3)) * 1.5:
            gap, dx, dy, dz, b0, b1, b2, face = resolve_tri_sphere(
                triangle(nodes, ev, el, normal, rbound, obtuse, active, active, t), p[0], p[1], p[2], r)
            y = closest_point_on_triangle(p, *nodes[t])
            assert gap == pytest.approx(np.linalg.norm(p - y) - r, abs=1e-9)
            assert np.allclose(p + [dx, dy, dz], y, atol=1e-9)
            assert np.allclose(b0 * nodes[t, 0] + b1 * nodes[t, 1] + b2 * nodes[t, 2], y, atol=1e-9)


def test_inactive_edges_and_corners_take_no_contact(triangles):
    nodes, (ev, el, normal, rbound, obtuse, _area) = triangles
    inactive = np.zeros((len(nodes), 3), dtype=np.bool_)
    rng = np.random.default_rng(9)
    for t in range(len(nodes)):
        for p in rng.normal(size=(40, 3)) * 1.5:
            gap, *_rest, face = resolve_tri_sphere(
                triangle(nodes, ev, el, normal, rbound, obtuse, inactive, inactive, t), p[0], p[1], p[2], 0.0)
            assert face or gap >= LARGE / 2


def test_candidates_are_every_atom_within_the_skin_of_a_triangle(triangles):
    nodes, (ev, el, normal, rbound, obtuse, _area) = triangles
    rng = np.random.default_rng(10)
    n = 400
    x = rng.normal(size=(n, 3)) * 1.2
    radius = rng.uniform(0.02, 0.08, n)
    skin = 0.05
    close = np.array([0.0, 0.0])
    no_face_only = np.zeros((len(nodes), 3, 3))
    ptr, idx = mesh_candidates(nodes, ev, el, normal, rbound, obtuse, no_face_only, x, radius, n, skin, close)
    active = np.ones((len(nodes), 3), dtype=np.bool_)
    for t in range(len(nodes)):
        want = [i for i in range(n)
                if resolve_tri_sphere(triangle(nodes, ev, el, normal, rbound, obtuse, active, active, t),
                                      x[i, 0], x[i, 1], x[i, 2], radius[i])[0] <= skin]
        assert list(idx[ptr[t]:ptr[t + 1]]) == want
    assert len(idx) > 50


def test_triangles_beyond_the_atoms_have_no_candidates(triangles):
    nodes, (ev, el, normal, rbound, obtuse, _area) = triangles
    x = np.array([[0.0, 0.0, 0.0], [0.1, 0.0, 0.0]])
    radius = np.array([0.01, 0.01])
    for shift in ([50.0, 0, 0], [-50.0, 0, 0], [0, 50.0, 0], [0, 0, -50.0]):
        far = nodes + np.array(shift)
        ptr, idx = mesh_candidates(far, ev, el, normal, rbound, obtuse, np.zeros((len(far), 3, 3)), x, radius, 2,
                                   0.05, np.zeros(2))
        assert len(idx) == 0 and ptr[-1] == 0


def _make_scenes():
    spec = importlib.util.spec_from_file_location("make_scenes", ROOT / "benchmarks" / "make_scenes.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_face_only_triangles_skip_no_contact(tmp_path, monkeypatch):
    # spheres settling in a closed box whose faces are grids of coplanar triangles: most of its
    # triangles take face contacts only, and the wall skips the resolution of a sphere beyond one
    # of their edges; without that shortcut (all edge normals zero) every bit must be the same
    scene = _make_scenes().make_mesh_box(tmp_path / "scenes", n=400, grid=6)
    deck = scene / "in.mesh_box"
    deck.write_text(deck.read_text().replace("nsteps index 2000", "nsteps index 1200"))
    monkeypatch.chdir(scene)
    (scene / "post").mkdir()

    def run():
        interp = run_deck(str(deck), screen=False)
        wall = interp.sim.find_fix("walls").contacts[0]
        a = interp.sim.atoms
        return wall, a.x.copy(), a.v.copy(), a.omega.copy()

    wall, *with_shortcut = run()
    face_only = np.any(wall.mesh.face_out != 0.0, axis=(1, 2))
    assert face_only.sum() > 0.8 * len(face_only)
    touching = np.unique(wall.partner[wall.partner >= 0])
    assert np.sum(face_only[touching]) > 20  # the floor's inner triangles carry the pile
    monkeypatch.setattr(trimesh, "face_only_edge_normals", lambda ev, *_args: np.zeros_like(ev))
    wall, *without = run()
    assert not np.any(wall.mesh.face_out)
    for a, b in zip(with_shortcut, without, strict=True):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("motion, turning", [("linear 0.0 0.0 0.01", False),
                                             ("rotate origin 0.02 0.02 0.0 axis 0 0 1 period 5.0", True)])
def test_only_a_translating_mesh_lists_candidates_with_the_face_only_shortcut(tmp_path, monkeypatch, motion,
                                                                              turning):
    # the shortcut's bound holds for translations (an edge moves as far as its nodes); a turning
    # mesh lists every atom within the skin of each triangle, edges and corners counted
    scene = _make_scenes().make_mesh_box(tmp_path / "scenes", n=200, grid=4)
    deck = scene / "in.mesh_box"
    text = deck.read_text().replace("nsteps index 2000", "nsteps index 50")
    text = text.replace("fix         walls", f"fix         spin all move/mesh mesh box {motion}\nfix         walls")
    deck.write_text(text)
    monkeypatch.chdir(scene)
    (scene / "post").mkdir()
    sim = run_deck(str(deck), screen=False).sim
    fix = sim.find_fix("walls")
    wall = fix.contacts[0]
    m, a = wall.mesh, sim.atoms
    assert m.turning is turning
    full = mesh_candidates(m.nodes, m.edge_vec, m.edge_len, m.normal, m.rbound, m.obtuse, np.zeros_like(m.face_out),
                           a.x, a.radius, a.n, sim.neighbor_skin, fix.close)
    listed = mesh_candidates(m.nodes, m.edge_vec, m.edge_len, m.normal, m.rbound, m.obtuse, m.face_out,
                             a.x, a.radius, a.n, sim.neighbor_skin, fix.close)
    assert len(listed[1]) < len(full[1])  # the shortcut has atoms to leave out here
    fix.pre_neighbor()
    got = (wall.cand_ptr, wall.cand_idx)
    want = full if turning else listed
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)
    sim.find_fix("spin").unfix()
    assert not m.turning
