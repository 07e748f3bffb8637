"""Multicontact model of Brodu et al. (Phys. Rev. E 91, 032201, 2015): ``fix multicontact/halfspace``.

Each contact c of a particle i feels the elastic half-space displacement caused by the loads at the
other contacts k of the same particle.  The displacement ``delta[c]`` enlarges the radius of i for
contact c only (``r_i + delta[c]``) when the pair and wall forces of the next force computation are
evaluated.  The kernels here compute those sums over a generic per-particle contact list in CSR
form; building the list (pair neighbours and wall elements) and applying the corrected radii belong
to the pair and wall routines.  docs/multicontact.md states the definitions.

Conventions, those of LIGGGHTS 3.8:

* ``cpos[m]`` is the contact (surface) point of contact m relative to the centre of its particle.
* ``normal[m]`` is the *outward* normal: from the centre of i towards the contact point, i.e.
  ``cpos[m] / max(|cpos[m]|, 1e-6 r_i)`` (``outward_normal``).  The formula of the manual is
  written with the inward normal (the direction of the load on i), which is ``-normal[m]``.
* ``fn[m]`` is |F.n| of contact m from the previous force computation (0 for partners that are
  close but not touching).
* The (1 - 2 nu) term is dropped when |1 - 2 nu| <= 1e-6 or when its divisor 1 - u.n_k is <= 1e-6
  (the divisor vanishes when the receiving point lies straight outward of the loaded one).
* Two contact points closer than 1e-10 (length units) do not act on each other; a load at or below
  1e-14 Y_i r_i^2 acts on nothing.

Float64 throughout and no fastmath, so the sums follow the order of LIGGGHTS' loops.
"""

import math

import numpy as np
from numba import njit, prange

from .threads import chunk_bounds

# thresholds of LIGGGHTS 3.8's fix multicontact/halfspace
FORCE_EPS_FACTOR = 1e-14  # loads below Y_i r_i^2 times this are "no load"
NORMAL_FLOOR = 1e-6  # |cpos| floor, relative to r_i, when normalising
MIN_DISTANCE = 1e-10  # contact points closer than this do not interact (absolute length)
C3_EPS = 1e-6  # |1 - 2 nu| at or below this: incompressible, the third term vanishes
DIVISOR_EPS = 1e-6  # the third term is dropped when its divisor is at or below this


@njit(cache=True)
def force_epsilon(youngs_i, radius_i):
    """The load below which a contact of particle i counts as unloaded."""
    return youngs_i * radius_i * radius_i * FORCE_EPS_FACTOR


@njit(cache=True)
def _receiver_terms(wx, wy, wz, rnx, rny, rnz, snx, sny, snz):
    """For w from a source to a receiver: |w|^2, 1/|w|, n_receiver.n_source, A and B (see below)."""
    d2 = wx * wx + wy * wy + wz * wz
    inv_d = 1.0 / math.sqrt(d2)
    nn = rnx * snx + rny * sny + rnz * snz
    a = -(wx * rnx + wy * rny + wz * rnz) * inv_d
    b = -(wx * snx + wy * sny + wz * snz) * inv_d
    return d2, inv_d, nn, a, b


@njit(cache=True, error_model="numpy")
def _particle_sums_sources(start, end, cpos, normal, fn, radius_i, y, nu, gamma, out, scratch):
    """The sums of LIGGGHTS' pair-by-pair loop (same terms, same order per receiver), visiting only
    pairs that hold a load: the loaded contacts in ascending list order, each acting on every
    receiver.  With a few touching contacts among many listed partners this is several times
    less work.

    The pair term (``_pair_terms`` of tests/oracles.py) written from the receiver's side: with w
    from the source to the receiver, A = -(w.n_receiver)/d and B = -(w.n_source)/d, the term is c2
    nn + B A - c3 (nn + A)/(1 + B) whichever of the two comes first in the list (the other order
    only negates w, exactly), so one branch-free loop over the receivers serves both, and the
    compiler vectorises it. Each receiver still adds its sources in ascending order (a skipped term
    adds +0, which changes nothing). ``scratch[:, start:end]`` is working space.
    """
    c1 = -(1.0 + nu) / (2.0 * math.pi * y) * gamma
    c2 = 3.0 - 4.0 * nu
    c3 = 1.0 - 2.0 * nu
    keep_c3 = abs(c3) > C3_EPS
    f_eps = force_epsilon(y, radius_i)
    cnt = end - start
    rx = scratch[0, start:end]
    ry = scratch[1, start:end]
    rz = scratch[2, start:end]
    rnx = scratch[3, start:end]
    rny = scratch[4, start:end]
    rnz = scratch[5, start:end]
    acc = scratch[6, start:end]
    loaded = False
    for r in range(cnt):
        m = start + r
        rx[r] = cpos[m, 0]
        ry[r] = cpos[m, 1]
        rz[r] = cpos[m, 2]
        rnx[r] = normal[m, 0]
        rny[r] = normal[m, 1]
        rnz[r] = normal[m, 2]
        acc[r] = out[m]
        loaded |= fn[m] > f_eps
    if not loaded:
        return
    floor = 1.0 / MIN_DISTANCE
    for m in range(start, end):
        if not fn[m] > f_eps:
            continue
        load = c1 * fn[m]
        sx = cpos[m, 0]
        sy = cpos[m, 1]
        sz = cpos[m, 2]
        snx = normal[m, 0]
        sny = normal[m, 1]
        snz = normal[m, 2]
        # the (1 - 2 nu) term in its own loop: without it (nu = 0.5) no division is left to it
        if keep_c3:
            for r in range(cnt):
                d2, inv_d, nn, a, b = _receiver_terms(rx[r] - sx, ry[r] - sy, rz[r] - sz, rnx[r], rny[r], rnz[r],
                                                      snx, sny, snz)
                term = c2 * nn + b * a
                t3 = -c3 * (nn + a) / (1.0 + b)
                if 1.0 + b > DIVISOR_EPS:
                    term = term + t3
                # coincident points (the source itself among the receivers) do not act
                acc[r] += load * term * inv_d if d2 > 0.0 and inv_d < floor else 0.0
        else:
            for r in range(cnt):
                d2, inv_d, nn, a, b = _receiver_terms(rx[r] - sx, ry[r] - sy, rz[r] - sz, rnx[r], rny[r], rnz[r],
                                                      snx, sny, snz)
                term = c2 * nn + b * a
                acc[r] += load * term * inv_d if d2 > 0.0 and inv_d < floor else 0.0
    for r in range(cnt):
        out[start + r] = acc[r]


@njit(cache=True)
def multicontact_delta_sparse(offsets, cpos, normal, fn, radius, youngs, poisson, gamma, overlap_ratio, mpr,
                              chunks):
    """Radius corrections ``delta[m]`` for every contact of a CSR contact list.

    offsets[n+1]        int64, contacts of particle i are m in offsets[i]:offsets[i+1]
    cpos[M,3]           contact point of contact m relative to the centre of its particle
    normal[M,3]         outward normal of contact m (``outward_normal`` of cpos)
    fn[M]               |F.n| of contact m (previous force computation), >= 0
    radius[n], youngs[n], poisson[n]   r_i (base radius), Y_i and nu_i of particle i
    gamma               geometric_prefactor
    overlap_ratio[M]    base overlap of contact m divided by r_i (negative: gap); read only when
                        0 < mpr < 1, so it may be empty otherwise
    mpr                 max_penetration_ratio (1 when the keyword is absent)

    Returns delta[M] = H_m * sum over k != m of delta_{m<-k}.  Nothing is modified.  The tests
    hold the same sums written pair by pair, as LIGGGHTS' loops run (tests/oracles.py), and check
    that both give the same numbers.

    Particles are independent (each writes only its own contacts), so they are cut into
    ``chunks`` parts spread over the threads without changing a bit of the result (one chunk:
    a plain loop, see ``pair_contact.pair_gran_compute``).
    """
    n = offsets.shape[0] - 1
    delta = np.zeros(cpos.shape[0])
    scratch = np.empty((7, cpos.shape[0]))
    if chunks > 1:
        _particle_chunks(offsets, cpos, normal, fn, radius, youngs, poisson, gamma, overlap_ratio, mpr,
                         delta, scratch, chunks)
    else:
        _particle_range(0, n, offsets, cpos, normal, fn, radius, youngs, poisson, gamma, overlap_ratio, mpr,
                        delta, scratch)
    return delta


@njit(cache=True, parallel=True)
def _particle_chunks(offsets, cpos, normal, fn, radius, youngs, poisson, gamma, overlap_ratio, mpr,
                     delta, scratch, chunks):
    for c in prange(chunks):
        lo, hi = chunk_bounds(offsets.shape[0] - 1, chunks, c)
        _particle_range(lo, hi, offsets, cpos, normal, fn, radius, youngs, poisson,
                        gamma, overlap_ratio, mpr, delta, scratch)


@njit(cache=True, error_model="numpy")  # as in the parallel loop (see pair_contact._resolve_rows)
def _particle_range(lo, hi, offsets, cpos, normal, fn, radius, youngs, poisson, gamma, overlap_ratio, mpr,
                    delta, scratch):
    for i in range(lo, hi):
        start = offsets[i]
        end = offsets[i + 1]
        if end - start < 2:
            continue
        _particle_sums_sources(start, end, cpos, normal, fn, radius[i], youngs[i], poisson[i], gamma, delta,
                               scratch)
        _cutoff(start, end, overlap_ratio, mpr, delta)


@njit(cache=True)
def _cutoff(start, end, overlap_ratio, mpr, out):
    if 0.0 < mpr < 1.0:
        for m in range(start, end):
            if not overlap_ratio[m] < mpr:
                out[m] = 0.0
    elif mpr <= 0.0:
        for m in range(start, end):
            out[m] = 0.0


@njit(cache=True)
def outward_normal(s0, s1, s2, floor):
    """LIGGGHTS' contact normal of a point s: s / max(|s|, floor), zero for a zero s."""
    mag = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    den = max(mag, floor)
    if den <= 0.0:
        return 0.0, 0.0, 0.0
    inv = 1.0 / den
    return s0 * inv, s1 * inv, s2 * inv


@njit(cache=True)
def pair_surface_positions(dx, rad_i, rad_j, fn, f_eps):
    """Contact points of sphere pairs from the previous step's per-contact data (LIGGGHTS 3.8).

    dx[P,3]   x_j - x_i at the positions of the current step
    rad_i[P]  radius recorded for the i side of the pair by the last force computation
    rad_j[P]  radius recorded for the j side
    fn[P]     |F.n| recorded by the last force computation
    f_eps[P]  force_epsilon of particle i

    A loaded pair meets in the middle of the overlap of the two recorded spheres; an unloaded one
    (close, not touching) gets the point of each sphere facing the other.  Returns (s_ij, s_ji),
    the points relative to x_i and x_j.  A zero record (never in range) gives zero vectors.
    """
    npair = dx.shape[0]
    s_ij = np.zeros((npair, 3))
    s_ji = np.zeros((npair, 3))
    for m in range(npair):
        length = math.sqrt(dx[m, 0] * dx[m, 0] + dx[m, 1] * dx[m, 1] + dx[m, 2] * dx[m, 2])
        if length <= 0.0:
            continue
        if fn[m] > f_eps[m]:
            shift = (rad_i[m] - rad_j[m]) * 0.5 / length
            for c in range(3):
                t = dx[m, c] * shift
                s_ij[m, c] = t + 0.5 * dx[m, c]
                s_ji[m, c] = t - 0.5 * dx[m, c]
        else:
            a = rad_i[m] / length
            b = -rad_j[m] / length
            for c in range(3):
                s_ij[m, c] = dx[m, c] * a
                s_ji[m, c] = dx[m, c] * b
    return s_ij, s_ji
