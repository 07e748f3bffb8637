"""Unit tests of the contact physics: each would catch a wrong formula on its own."""

import math

import numpy as np
import pytest

HEADER = """
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data data.spheres
neighbor 0.001 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype {Y} {Y}
fix m2 all property/global poissonsRatio peratomtype {nu} {nu}
fix m3 all property/global coefficientRestitution peratomtypepair 2 {e} {e} {e} {e}
fix m4 all property/global coefficientFriction peratomtypepair 2 {mu} {mu} {mu} {mu}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt}
fix integr all nve/sphere
thermo 100000
"""


def data_file(atoms, velocities=None, half=0.1):
    """atoms: (id, type, diameter, density, x, y, z); velocities: (id, vx, vy, vz, wx, wy, wz);
    the box spans -half..half in each direction."""
    bounds = [f"{-half} {half} {d}lo {d}hi" for d in "xyz"]
    lines = ["test data", "", f"{len(atoms)} atoms", "2 atom types", "", *bounds, "", "Atoms", ""]
    lines += [" ".join(str(v) for v in a) for a in atoms]
    if velocities:
        lines += ["", "Velocities", ""] + [" ".join(str(v) for v in r) for r in velocities]
    return "\n".join(lines) + "\n"


def deck(body, Y=5e6, nu=0.45, e=0.9, mu=0.5, dt=1e-6):
    return HEADER.format(Y=Y, nu=nu, e=e, mu=mu, dt=dt) + body


def yeff(Y, nu):
    return 1.0 / (2 * (1 - nu * nu) / Y)


def test_head_on_restitution_equals_the_decks(run_text):
    # two spheres approach at 1 m/s; Hertz damping is built to give back e of the approach speed
    files = {"data.spheres": data_file(
        [(1, 1, 0.01, 2500, -0.00525, 0, 0), (2, 1, 0.01, 2500, 0.00525, 0, 0)],
        [(1, 0.5, 0, 0, 0, 0, 0), (2, -0.5, 0, 0, 0, 0, 0)])}
    for e in (0.5, 0.9):
        sim = run_text(deck("run 3000\n", e=e), files).sim
        v = sim.atoms.v
        assert v[0, 0] < 0 < v[1, 0], "the spheres must have rebounded"
        assert (v[1, 0] - v[0, 0]) / 1.0 == pytest.approx(e, rel=2e-4)


def test_resting_sphere_has_the_static_hertz_overlap(run_text):
    r, rho, g, Y, nu = 0.005, 2500.0, 9.81, 5e6, 0.45
    files = {"data.spheres": data_file([(1, 1, 2 * r, rho, 0, 0, r)])}
    body = ("fix gravi all gravity 9.81 vector 0 0 -1\n"
            "fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0\n"
            "run 60000\n")
    sim = run_text(deck(body, e=0.3, dt=2e-6), files).sim
    m = 4.0 / 3.0 * math.pi * r ** 3 * rho
    # m g = 4/3 Y* sqrt(R) d^(3/2), with R the sphere's radius against a flat wall
    expected = (3.0 * m * g / (4.0 * yeff(Y, nu) * math.sqrt(r))) ** (2.0 / 3.0)
    overlap = r - sim.atoms.x[0, 2]
    assert abs(sim.atoms.v[0, 2]) < 1e-9
    assert overlap == pytest.approx(expected, rel=1e-6)


def test_sliding_contact_saturates_at_coulomb_limit(run_text):
    r, mu = 0.005, 0.3
    files = {"data.spheres": data_file([(1, 1, 2 * r, 2500, 0, 0, r - 2e-5)], [(1, 5.0, 0, 0, 0, 0, 0)])}
    body = ("fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0\n"
            "run 3\n")
    sim = run_text(deck(body, mu=mu), files).sim
    fx, fy, fz = sim.atoms.f[0]
    assert fz > 0.0 and fx < 0.0
    assert abs(fx) == pytest.approx(mu * fz, rel=1e-12)
    assert fy == 0.0


def test_sticking_contact_stays_below_coulomb_limit(run_text):
    r, mu = 0.005, 0.3
    files = {"data.spheres": data_file([(1, 1, 2 * r, 2500, 0, 0, r - 2e-5)], [(1, 1e-4, 0, 0, 0, 0, 0)])}
    body = "fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0\nrun 3\n"
    fx, _, fz = run_text(deck(body, mu=mu), files).sim.atoms.f[0]
    assert 0.0 < abs(fx) < 0.5 * mu * fz


PISTON = """solid BOX
  facet normal 0.0 0.0 -1.0
    outer loop
      vertex 0.17 0.17 0.0
      vertex -0.01 -0.01 0.0
      vertex -0.01 0.17 0.0
    endloop
  endfacet
  facet normal 0.0 0.0 -1.0
    outer loop
      vertex 0.17 0.17 0.0
      vertex 0.17 -0.01 0.0
      vertex -0.01 -0.01 0.0
    endloop
  endfacet
endsolid BOX
"""


@pytest.mark.parametrize("offset", [0.0, 1e-7, -1e-7, 1e-3])
def test_sphere_on_the_diagonal_seam_feels_one_contact(run_text, offset):
    # the piston is two coplanar triangles; on (or next to) their shared edge the sphere must feel
    # exactly what a single plane would exert
    r = 0.01
    x, y, z = 0.08 + offset, 0.08 - offset, r - 2e-4
    # a box that holds the piston (LIGGGHTS drops mesh elements outside the box)
    files = {"data.spheres": data_file([(1, 1, 2 * r, 1000, x, y, z)], [(1, 0, 0, -0.01, 0, 0, 0)], half=0.2),
             "piston.stl": PISTON}
    mesh = ("fix pm all mesh/surface/stress file piston.stl type 1\n"
            "fix piston all wall/gran model hertz tangential history mesh n_meshes 1 meshes pm\n"
            "run 20\n")
    plane = "fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0\nrun 20\n"
    a = run_text(deck(mesh), files)
    b = run_text(deck(plane), files)
    wall = a.sim.find_fix("piston")
    assert int(np.sum(wall.contacts[0].partner[0] >= 0)) == 1
    np.testing.assert_allclose(a.sim.atoms.f[0], b.sim.atoms.f[0], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(a.sim.atoms.x[0], b.sim.atoms.x[0], rtol=0, atol=1e-15)
    # the force on the mesh is the reaction of the force on the atom
    np.testing.assert_allclose(a.sim.find_fix("pm").vector(3), -a.sim.atoms.f[0, 2], rtol=1e-12)


def test_tangential_history_survives_neighbour_rebuilds(run_text):
    # two spheres pressed together and twisted against each other: a sticking contact whose
    # shear spring carries over every rebuild; rebuilding every step must change nothing
    files = {"data.spheres": data_file(
        [(1, 1, 0.01, 2500, 0, 0, 0), (2, 1, 0.01, 2500, 0.0099, 0, 0)],
        [(1, 0, 0.001, 0, 0, 0, 0.5), (2, 0, -0.001, 0, 0, 0, -0.5)])}
    rebuild_every_step = deck("neigh_modify delay 0 every 1 check no\nrun 400\n")
    never = deck("run 400\n")
    a = run_text(rebuild_every_step, files)
    hist = a.sim.pair.list.hist
    assert np.any(hist != 0.0)
    b = run_text(never, files)
    np.testing.assert_array_equal(a.sim.atoms.x, b.sim.atoms.x)
    np.testing.assert_array_equal(a.sim.atoms.omega, b.sim.atoms.omega)
    # and a rebuild that dropped the history would not go unnoticed
    assert np.max(np.abs(b.sim.atoms.omega)) > 0


def test_primitive_wall_near_list_keeps_atoms_within_reach_and_clears_the_rest():
    # a plane at z = 0, skin 0.1: atoms whose gap is below the skin are near; a far atom's stale
    # history row is cleared, as the force routine would clear it on its first step
    import numpy as np

    from pyliggghts.engine.wall_primitive import PLANE, near_atoms

    x = np.array([[0.0, 0.0, 0.05], [0.0, 0.0, 0.15], [0.0, 0.0, 1.0], [0.0, 0.0, -0.2]])
    radius = np.full(4, 0.1)
    hist = np.ones((4, 3))
    near = near_atoms(PLANE, 2, np.array([0.0]), x, radius, 4, np.array([0.0, 0.0]), 0.1, hist)
    assert near.tolist() == [0, 1]
    assert (hist[:2] == 1.0).all() and (hist[2:] == 0.0).all()
