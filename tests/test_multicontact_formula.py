"""The multicontact sums (fix multicontact/halfspace) against the manual's formula, by hand.

The hand computation below is plain numpy written from the manual's formula, with its own
convention: n = inward normal of a contact (the direction of the load on the particle), u = unit
vector from the loaded contact ik to the receiving contact ij:

    delta_{ij<-ik} = -gamma (1+nu) F_ik / (2 pi Y d) [ (n_ik.u)(n_ij.u) + (3-4nu) n_ik.n_ij
                                                       - (1-2nu) (n_ik+u).n_ij / (1 + n_ik.u) ]

The kernel takes outward normals (centre -> contact point), so the tests pass -n_inward to it.
"""

import math

import numpy as np
import oracles
import pytest

from pyliggghts.engine import multicontact as mc


def spec_delta(c, k, n_c, n_k, f_k, y, nu, gamma, third_term=True):
    """One term of the manual's sum: load f_k at point k displaces the surface at point c."""
    diff = np.asarray(c, float) - np.asarray(k, float)
    d = np.linalg.norm(diff)
    u = diff / d
    bracket = np.dot(n_k, u) * np.dot(n_c, u) + (3.0 - 4.0 * nu) * np.dot(n_k, n_c)
    if third_term:
        bracket -= (1.0 - 2.0 * nu) * np.dot(n_k + u, n_c) / (1.0 + np.dot(n_k, u))
    return -gamma * (1.0 + nu) * f_k / (2.0 * math.pi * y * d) * bracket


def spec_sums(points, n_in, forces, y, nu, gamma, third_term=True):
    out = np.zeros(len(points))
    for c in range(len(points)):
        for k in range(len(points)):
            if k != c:
                out[c] += spec_delta(points[c], points[k], n_in[c], n_in[k], forces[k], y, nu, gamma,
                                     third_term)
    return out


def kernel(points, n_in, forces, radius, y, nu, gamma=1.125, ratio=None, mpr=1.0):
    """One particle through the kernel (outward normals = -inward)."""
    points = np.asarray(points, float)
    m = len(points)
    offsets = np.array([0, m], dtype=np.int64)
    ratio = np.zeros(m) if ratio is None else np.asarray(ratio, float)
    return oracles.multicontact_delta(offsets, points, -np.asarray(n_in, float), np.asarray(forces, float),
                                 np.array([radius]), np.array([y]), np.array([nu]), gamma, ratio, mpr)


def on_sphere(radius, depth, polar_deg, azimuth_deg):
    """A contact point at the given angles, ``depth`` inside the sphere surface, and its inward normal."""
    t, p = math.radians(polar_deg), math.radians(azimuth_deg)
    e = np.array([math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)])
    return (radius - depth) * e, -e


R = 0.01
Y = 5.0e6
GAMMA = 1.125


def test_sphere_between_two_parallel_walls():
    nu = 0.3
    h = 1e-4
    top, n_top = on_sphere(R, h, 0.0, 0.0)
    bot, n_bot = on_sphere(R, h, 180.0, 0.0)
    f_top, f_bot = 2.0, 3.0
    got = kernel([top, bot], [n_top, n_bot], [f_top, f_bot], R, Y, nu)
    # closed form for antipodal contacts: u = -n_ij, n_ik = -n_ij; the bracket is -(3 - 2 nu)
    d = 2.0 * (R - h)
    expect_top = GAMMA * (1 + nu) * (3 - 2 * nu) * f_bot / (2 * math.pi * Y * d)
    expect_bot = GAMMA * (1 + nu) * (3 - 2 * nu) * f_top / (2 * math.pi * Y * d)
    assert got[0] == pytest.approx(expect_top, rel=1e-13)
    assert got[1] == pytest.approx(expect_bot, rel=1e-13)
    # a squeezed sphere grows towards each wall
    assert got[0] > 0 and got[1] > 0
    hand = spec_sums([top, bot], [n_top, n_bot], [f_top, f_bot], Y, nu, GAMMA)
    np.testing.assert_allclose(got, hand, rtol=1e-13)


def test_three_contacts_at_known_angles():
    nu = 0.3
    contacts = [on_sphere(R, 2e-5, 180.0, 0.0),    # bottom
                on_sphere(R, 5e-5, 60.0, 0.0),     # 60 deg from the top, in the xz plane
                on_sphere(R, 1e-5, 110.0, 135.0)]  # below the equator, off the plane
    pts = [c[0] for c in contacts]
    n_in = [c[1] for c in contacts]
    forces = [3.0, 1.0, 2.0]
    got = kernel(pts, n_in, forces, R, Y, nu)
    hand = spec_sums(pts, n_in, forces, Y, nu, GAMMA)
    np.testing.assert_allclose(got, hand, rtol=1e-12)
    # the (1 - 2 nu) term matters at nu = 0.3: leaving it out changes every value clearly
    without = spec_sums(pts, n_in, forces, Y, nu, GAMMA, third_term=False)
    assert np.all(np.abs(got - without) > 0.05 * np.abs(got))
    # gamma and Y scale the result exactly
    twice = kernel(pts, n_in, forces, R, 2 * Y, nu, gamma=2 * GAMMA)
    np.testing.assert_allclose(twice, got, rtol=1e-14)


def test_incompressible_material_drops_third_term():
    contacts = [on_sphere(R, 2e-5, 180.0, 0.0), on_sphere(R, 5e-5, 60.0, 0.0),
                on_sphere(R, 1e-5, 110.0, 135.0)]
    pts = [c[0] for c in contacts]
    n_in = [c[1] for c in contacts]
    forces = [3.0, 1.0, 2.0]
    for nu in (0.5, 0.5 - 1e-7):  # |1 - 2 nu| <= 1e-6: the term is switched off
        got = kernel(pts, n_in, forces, R, Y, nu)
        hand = spec_sums(pts, n_in, forces, Y, nu, GAMMA, third_term=False)
        np.testing.assert_allclose(got, hand, rtol=1e-13)


def test_random_particles_match_the_formula():
    rng = np.random.default_rng(7)
    counts = [0, 1, 2, 5, 3, 7]
    radius = rng.uniform(0.5e-2, 1.5e-2, len(counts))
    youngs = rng.uniform(1e4, 1e8, len(counts))
    poisson = rng.uniform(0.0, 0.49, len(counts))
    offsets = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    pts, n_in, forces, expect = [], [], [], []
    for i, cnt in enumerate(counts):
        mine = [on_sphere(radius[i], rng.uniform(0, 0.05) * radius[i],
                          math.degrees(math.acos(rng.uniform(-1, 1))), rng.uniform(0, 360))
                for _ in range(cnt)]
        f = rng.uniform(0.1, 10.0, cnt)
        p = [c[0] for c in mine]
        n = [c[1] for c in mine]
        expect.extend(spec_sums(p, n, f, youngs[i], poisson[i], GAMMA) if cnt else [])
        pts.extend(p)
        n_in.extend(n)
        forces.extend(f)
    got = oracles.multicontact_delta(offsets, np.array(pts), -np.array(n_in), np.array(forces), radius, youngs,
                                poisson, GAMMA, np.zeros(len(pts)), 1.0)
    np.testing.assert_allclose(got, expect, rtol=1e-10, atol=1e-18)
    # a particle with a single contact feels nothing
    assert got[offsets[1]] == 0.0


def test_coincident_contact_points_do_not_act_on_each_other():
    nu = 0.3
    a, n_a = on_sphere(R, 1e-5, 30.0, 0.0)
    b, n_b = on_sphere(R, 1e-5, 180.0, 0.0)
    pts = [a, a.copy(), b]
    n_in = [n_a, n_a, n_b]
    forces = [1.0, 2.0, 4.0]
    got = kernel(pts, n_in, forces, R, Y, nu)
    assert np.all(np.isfinite(got))
    assert got[0] == pytest.approx(spec_delta(a, b, n_a, n_b, 4.0, Y, nu, GAMMA), rel=1e-13)
    assert got[1] == pytest.approx(got[0], rel=1e-13)
    assert got[2] == pytest.approx(spec_delta(b, a, n_b, n_a, 3.0, Y, nu, GAMMA), rel=1e-13)
    # closer than 1e-10 also counts as coincident
    pts2 = [a, a + np.array([0.0, 5e-11, 0.0]), b]
    got2 = kernel(pts2, n_in, forces, R, Y, nu)
    assert np.all(np.isfinite(got2))
    assert got2[0] == pytest.approx(got[0], rel=1e-8)


def test_vanishing_divisor_drops_only_the_third_term():
    nu = 0.3
    # a loaded wall contact and an unloaded neighbour point straight outward of it: seen from the
    # neighbour, 1 + n_ik.u = 0
    q = np.array([0.0, 0.0, 0.9 * R])
    p = np.array([0.0, 0.0, R])
    n_in = np.array([0.0, 0.0, -1.0])
    got = kernel([p, q], [n_in, n_in], [0.0, 5.0], R, Y, nu)
    assert np.all(np.isfinite(got))
    assert got[0] == pytest.approx(spec_delta(p, q, n_in, n_in, 5.0, Y, nu, GAMMA, third_term=False),
                                   rel=1e-13)
    assert got[1] == 0.0  # the neighbour carries no load
    # the same geometry with the load on the other side: the divisor there is 2, nothing dropped
    got_rev = kernel([p, q], [n_in, n_in], [5.0, 0.0], R, Y, nu)
    assert got_rev[1] == pytest.approx(spec_delta(q, p, n_in, n_in, 5.0, Y, nu, GAMMA), rel=1e-13)


def test_unrecorded_partner_gets_nothing_and_changes_nothing():
    nu = 0.3
    contacts = [on_sphere(R, 2e-5, 180.0, 0.0), on_sphere(R, 5e-5, 60.0, 0.0)]
    pts = [c[0] for c in contacts]
    n_in = [c[1] for c in contacts]
    base = kernel(pts, n_in, [3.0, 1.0], R, Y, nu)
    # a neighbour whose record is still zero: point 0, normal 0, no load
    got = kernel(pts + [np.zeros(3)], n_in + [np.zeros(3)], [3.0, 1.0, 0.0], R, Y, nu)
    assert np.all(np.isfinite(got))
    assert got[2] == 0.0
    np.testing.assert_array_equal(got[:2], base)


def test_load_threshold():
    nu = 0.3
    contacts = [on_sphere(R, 2e-5, 180.0, 0.0), on_sphere(R, 5e-5, 60.0, 0.0)]
    pts = [c[0] for c in contacts]
    n_in = [c[1] for c in contacts]
    eps = Y * R * R * 1e-14
    assert mc.force_epsilon(Y, R) == eps
    got = kernel(pts, n_in, [eps, 0.0], R, Y, nu)
    np.testing.assert_array_equal(got, [0.0, 0.0])
    got = kernel(pts, n_in, [2 * eps, 0.0], R, Y, nu)
    assert got[0] == 0.0
    assert got[1] == pytest.approx(spec_delta(pts[1], pts[0], n_in[1], n_in[0], 2 * eps, Y, nu, GAMMA),
                                   rel=1e-12)


def test_max_penetration_ratio_cutoff():
    nu = 0.3
    contacts = [on_sphere(R, 2e-5, 180.0, 0.0), on_sphere(R, 5e-5, 60.0, 0.0),
                on_sphere(R, 1e-5, 110.0, 135.0)]
    pts = [c[0] for c in contacts]
    n_in = [c[1] for c in contacts]
    forces = [3.0, 1.0, 2.0]
    full = kernel(pts, n_in, forces, R, Y, nu)
    assert np.all(full != 0.0)
    ratio = [0.05, 0.2, -0.1]  # touching below, touching above, not touching
    got = kernel(pts, n_in, forces, R, Y, nu, ratio=ratio, mpr=0.1)
    # the contact past the limit falls back to the base law, but its load still acts on the others
    np.testing.assert_array_equal(got, [full[0], 0.0, full[2]])
    # at exactly the limit the correction is off (the ratio must be below mpr)
    got = kernel(pts, n_in, forces, R, Y, nu, ratio=[0.1, 0.0, 0.0], mpr=0.1)
    assert got[0] == 0.0 and got[1] == full[1]
    # mpr = 1: the standard model, whatever the ratio; the ratios are not even read
    got = kernel(pts, n_in, forces, R, Y, nu, ratio=[1.5, 2.0, 0.0], mpr=1.0)
    np.testing.assert_array_equal(got, full)
    offsets = np.array([0, 3], dtype=np.int64)
    no_ratio = oracles.multicontact_delta(offsets, np.array(pts), -np.array(n_in), np.array(forces),
                                     np.array([R]), np.array([Y]), np.array([nu]), GAMMA, np.zeros(0), 1.0)
    np.testing.assert_array_equal(no_ratio, full)
    # mpr = 0: the base law everywhere, non-touching partners included
    got = kernel(pts, n_in, forces, R, Y, nu, ratio=[-0.5, -0.1, -1.0], mpr=0.0)
    np.testing.assert_array_equal(got, [0.0, 0.0, 0.0])
    assert oracles.correction_active(0.05, 0.1) and not oracles.correction_active(0.1, 0.1)
    assert oracles.correction_active(5.0, 1.0) and not oracles.correction_active(-1.0, 0.0)


def test_each_particle_uses_its_own_material_and_contacts():
    contacts = [on_sphere(R, 2e-5, 180.0, 0.0), on_sphere(R, 5e-5, 60.0, 0.0)]
    pts = np.array([c[0] for c in contacts] * 2)
    n_out = -np.array([c[1] for c in contacts] * 2)
    forces = np.array([3.0, 1.0, 3.0, 1.0])
    offsets = np.array([0, 2, 4], dtype=np.int64)
    got = oracles.multicontact_delta(offsets, pts, n_out, forces, np.array([R, R]), np.array([Y, 4 * Y]),
                                np.array([0.3, 0.1]), GAMMA, np.zeros(4), 1.0)
    alone0 = kernel(pts[:2], -n_out[:2], forces[:2], R, Y, 0.3)
    alone1 = kernel(pts[2:], -n_out[2:], forces[2:], R, 4 * Y, 0.1)
    np.testing.assert_array_equal(got, np.concatenate([alone0, alone1]))


def test_surface_normals():
    offsets = np.array([0, 3], dtype=np.int64)
    cpos = np.array([[0.0, 0.0, 0.5 * R], [1e-9, 0.0, 0.0], [0.0, 0.0, 0.0]])
    n = oracles.surface_normals(offsets, cpos, np.array([R]))
    np.testing.assert_allclose(n[0], [0.0, 0.0, 1.0], rtol=1e-15)
    # below 1e-6 r_i the length is floored, so the normal is shorter than one
    np.testing.assert_allclose(n[1], [1e-9 / (1e-6 * R), 0.0, 0.0], rtol=1e-12)
    np.testing.assert_array_equal(n[2], [0.0, 0.0, 0.0])


def test_pair_surface_positions():
    ri, rj = 0.010, 0.008
    dx = np.array([[0.0, 0.0, 0.017], [0.03, 0.0, 0.0], [0.0, 0.0, 0.0]])
    rad_i = np.array([ri, ri, 0.0])
    rad_j = np.array([rj + 1e-4, rj, 0.0])
    fn = np.array([1.0, 0.0, 0.0])
    f_eps = np.full(3, mc.force_epsilon(Y, ri))
    s_ij, s_ji = mc.pair_surface_positions(dx, rad_i, rad_j, fn, f_eps)
    # loaded: the middle of the overlap of the two recorded spheres
    L = 0.017
    mid = (L + rad_i[0] - rad_j[0]) / 2.0
    np.testing.assert_allclose(s_ij[0], [0.0, 0.0, mid], rtol=1e-14)
    np.testing.assert_allclose(s_ji[0], [0.0, 0.0, mid - L], rtol=1e-14)
    # unloaded: each sphere's own point facing the other
    np.testing.assert_allclose(s_ij[1], [ri, 0.0, 0.0], rtol=1e-14)
    np.testing.assert_allclose(s_ji[1], [-rj, 0.0, 0.0], rtol=1e-14)
    # zero record, coincident centres: nothing, and no NaN
    np.testing.assert_array_equal(s_ij[2], 0.0)
    np.testing.assert_array_equal(s_ji[2], 0.0)


def test_csr_from_owners_is_stable():
    owner = np.array([2, 0, 2, 1, 0])
    offsets, order = oracles.csr_from_owners(owner, 4)
    np.testing.assert_array_equal(offsets, [0, 2, 3, 5, 5])
    np.testing.assert_array_equal(order, [1, 4, 3, 0, 2])


def test_shared_rows_kernel():
    contacts = [on_sphere(R, 2e-5, 180.0, 0.0), on_sphere(R, 5e-5, 60.0, 0.0),
                on_sphere(R, 1e-5, 110.0, 135.0)]
    pts = np.array([c[0] for c in contacts])
    n_out = -np.array([c[1] for c in contacts])
    forces = np.array([3.0, 1.0, 2.0])
    args = (np.array([R, R]), np.array([Y, Y]), np.array([0.3, 0.3]), GAMMA, np.zeros(0), 1.0)
    # particle 0 has all three contacts, particle 1 one of its own (row 3)
    offsets = np.array([0, 3, 4], dtype=np.int64)
    cpos = np.vstack([pts, pts[:1]])
    normal = np.vstack([n_out, n_out[:1]])
    fn = np.concatenate([forces, [5.0]])
    plain = oracles.multicontact_delta(offsets, cpos, normal, fn.copy(), *args)
    fn_rows = fn.copy()
    rows = oracles.multicontact_delta_rows(offsets, np.arange(4), cpos, normal, fn_rows, *args)
    np.testing.assert_array_equal(rows, plain)
    # the loads are replaced by the corrections, a lone contact's by 0
    np.testing.assert_array_equal(fn_rows, np.concatenate([plain[:3], [0.0]]))
    # now particle 1's contact shares row 0 (written by particle 0 before it): it reads particle
    # 0's correction as its load and leaves its own 0 there
    fn_rows = fn[:3].copy()
    got = oracles.multicontact_delta_rows(offsets, np.array([0, 1, 2, 0]), pts, n_out, fn_rows, *args)
    np.testing.assert_array_equal(got[:3], plain[:3])
    assert got[3] == 0.0 and fn_rows[0] == 0.0


def test_primitive_wall_rows_and_last_writers():
    capacity = np.array([False, True, False, False, True, False])
    row, nrow = oracles.primitive_wall_rows(capacity)
    # atoms without a row of their own use the next one's; the last ones the extra row
    np.testing.assert_array_equal(row, [0, 0, 1, 1, 1, 2])
    assert nrow == 3
    writes = np.array([True, True, True, False, False, True])
    np.testing.assert_array_equal(oracles.last_writers(row, writes, nrow), [1, 2, 5])
    row, nrow = oracles.primitive_wall_rows(np.zeros(0, dtype=bool))
    assert row.shape == (0,) and nrow == 1


@pytest.mark.parametrize("nu", [0.5, 0.3, 0.4999999])
@pytest.mark.parametrize("chunks", [1, 3])
def test_sparse_sums_equal_the_reference_loop(nu, chunks):
    # the compiled loop's sums (loaded sources only, one loop per receiver set, without the
    # (1 - 2 nu) term when it vanishes) give the reference double loop's numbers to the last bit
    rng = np.random.default_rng(7)
    counts = rng.integers(0, 12, size=9)
    offsets = np.concatenate(([0], np.cumsum(counts))).astype(np.int64)
    m = int(offsets[-1])
    cpos = rng.normal(size=(m, 3)) * 0.004
    cpos[3] = cpos[2]  # two coincident contact points act on nothing
    normal = cpos / np.linalg.norm(cpos, axis=1)[:, None]
    fn = np.where(rng.random(m) < 0.4, rng.random(m), 0.0)
    radius = np.full(len(counts), 0.005)
    youngs = np.full(len(counts), 5e6)
    poisson = np.full(len(counts), nu)
    ratio = rng.normal(size=m)
    want = oracles.multicontact_delta(offsets, cpos, normal, fn, radius, youngs, poisson, 1.125, ratio, 1.0)
    got = mc.multicontact_delta_sparse(offsets, cpos, normal, fn, radius, youngs, poisson, 1.125, ratio, 1.0, chunks)
    assert np.count_nonzero(want) > m // 2
    assert np.array_equal(got, want)
