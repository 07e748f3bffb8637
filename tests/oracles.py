"""Reference implementations that only the tests call: the multicontact sums written pair by
pair, as LIGGGHTS 3.8's loops run them, and LIGGGHTS' per-atom storage of primitive-wall
multicontact data.  The engine computes the same numbers its own way
(``pyliggghts.engine.multicontact.multicontact_delta_sparse``); the tests compare the two, and
these against LIGGGHTS."""

import math

import numpy as np
from numba import njit

from pyliggghts.engine.multicontact import (
    C3_EPS,
    DIVISOR_EPS,
    MIN_DISTANCE,
    NORMAL_FLOOR,
    _cutoff,
    force_epsilon,
    outward_normal,
)


@njit(cache=True)
def correction_active(overlap_ratio, mpr):
    """Whether the correction of a contact applies (``max_penetration_ratio``).

    mpr >= 1 is the standard model (always, exactly LIGGGHTS 3.8); mpr <= 0 is the base law
    (never); in between, while the contact's base overlap / r_i is below mpr (a partner that does
    not touch has a negative ratio, so it keeps its correction).
    """
    if mpr >= 1.0:
        return True
    if mpr <= 0.0:
        return False
    return overlap_ratio < mpr


@njit(cache=True, inline="always")
def _pair_terms(cpos, normal, p, q, c2, c3, keep_c3):
    """The displacement between contacts p < q of one particle, both ways: (ok, at p from a load
    at q, at q from a load at p, 1/distance); delta = c1 * load * term * (1/distance), in that
    order of operations (LIGGGHTS').
    ok is False for points too close to act on each other (coincident contacts)."""
    # w points from contact q to contact p
    wx = cpos[p, 0] - cpos[q, 0]
    wy = cpos[p, 1] - cpos[q, 1]
    wz = cpos[p, 2] - cpos[q, 2]
    d2 = wx * wx + wy * wy + wz * wz
    if d2 <= 0.0:
        return False, 0.0, 0.0, 0.0
    inv_d = 1.0 / math.sqrt(d2)
    if not inv_d < 1.0 / MIN_DISTANCE:
        return False, 0.0, 0.0, 0.0
    nn = normal[p, 0] * normal[q, 0] + normal[p, 1] * normal[q, 1] + normal[p, 2] * normal[q, 2]
    # a_x = u.(inward normal of x), u = w/|w| from q to p
    a_p = -(wx * normal[p, 0] + wy * normal[p, 1] + wz * normal[p, 2]) * inv_d
    a_q = -(wx * normal[q, 0] + wy * normal[q, 1] + wz * normal[q, 2]) * inv_d
    common = c2 * nn + a_q * a_p
    # the (1 - 2 nu) term, dropped where its divisor vanishes
    t3p = 0.0
    t3q = 0.0
    if keep_c3:
        if 1.0 + a_q > DIVISOR_EPS:
            t3p = -c3 * (nn + a_p) / (1.0 + a_q)
        if 1.0 - a_p > DIVISOR_EPS:
            t3q = -c3 * (nn - a_q) / (1.0 - a_p)
    return True, common + t3p, common + t3q, inv_d


@njit(cache=True)
def _particle_sums(start, end, row, cpos, normal, fn, radius_i, y, nu, gamma, out):
    """Add into out[start:end] the sums of one particle whose contact m reads data row row[m]."""
    c1 = -(1.0 + nu) / (2.0 * math.pi * y) * gamma
    c2 = 3.0 - 4.0 * nu
    c3 = 1.0 - 2.0 * nu
    keep_c3 = abs(c3) > C3_EPS
    f_eps = force_epsilon(y, radius_i)
    # every unordered pair once, both directions, as LIGGGHTS does: each receiver then sums its
    # sources in ascending list order
    for p in range(start, end - 1):
        rp = row[p]
        fp = fn[rp]
        for q in range(p + 1, end):
            rq = row[q]
            fq = fn[rq]
            if not (fp > f_eps or fq > f_eps):
                continue
            ok, to_p, to_q, inv_d = _pair_terms(cpos, normal, rp, rq, c2, c3, keep_c3)
            if not ok:
                continue
            if fq > f_eps:
                out[p] += c1 * fq * to_p * inv_d
            if fp > f_eps:
                out[q] += c1 * fp * to_q * inv_d


@njit(cache=True)
def multicontact_delta(offsets, cpos, normal, fn, radius, youngs, poisson, gamma, overlap_ratio, mpr):
    """Radius corrections ``delta[m]`` for every contact of a CSR contact list.

    offsets[n+1]        int64, contacts of particle i are m in offsets[i]:offsets[i+1]
    cpos[M,3]           contact point of contact m relative to the centre of its particle
    normal[M,3]         outward normal of contact m (see ``surface_normals``)
    fn[M]               |F.n| of contact m (previous force computation), >= 0
    radius[n], youngs[n], poisson[n]   r_i (base radius), Y_i and nu_i of particle i
    gamma               geometric_prefactor
    overlap_ratio[M]    base overlap of contact m divided by r_i (negative: gap); read only when
                        0 < mpr < 1, so it may be empty otherwise
    mpr                 max_penetration_ratio (1 when the keyword is absent)

    Returns delta[M] = H_m * sum over k != m of delta_{m<-k}.  Nothing is modified.
    """
    n = offsets.shape[0] - 1
    ncontact = cpos.shape[0]
    delta = np.zeros(ncontact)
    row = np.arange(ncontact)
    for i in range(n):
        start = offsets[i]
        end = offsets[i + 1]
        if end - start < 2:
            # a single contact has nothing to feel; none at all, nothing to do
            continue
        _particle_sums(start, end, row, cpos, normal, fn, radius[i], youngs[i], poisson[i], gamma, delta)
        _cutoff(start, end, overlap_ratio, mpr, delta)
    return delta


@njit(cache=True)
def multicontact_delta_rows(offsets, row, cpos, normal, fn, radius, youngs, poisson, gamma, overlap_ratio,
                            mpr):
    """The same sums where contact m reads its data from row ``row[m]`` of cpos/normal/fn, and rows
    may be shared between particles, as LIGGGHTS 3.8's per-atom wall storage shares them.

    Particles are processed in ascending order.  When particle i is done, the corrections of its
    contacts replace their rows' loads in place (``fn[row[m]] = delta[m]``, 0 for a lone contact),
    exactly as LIGGGHTS overwrites |F.n| with delta: a particle processed later that shares a row
    reads that value as its load.  After the call ``fn[r]`` holds what a force routine looking up
    row r reads as the correction.  Returns delta[M] per contact.
    """
    n = offsets.shape[0] - 1
    delta = np.zeros(row.shape[0])
    for i in range(n):
        start = offsets[i]
        end = offsets[i + 1]
        if end - start >= 2:
            _particle_sums(start, end, row, cpos, normal, fn, radius[i], youngs[i], poisson[i], gamma, delta)
            _cutoff(start, end, overlap_ratio, mpr, delta)
        for m in range(start, end):
            fn[row[m]] = delta[m]
    return delta


@njit(cache=True)
def surface_normals(offsets, cpos, radius):
    """The outward normals of a CSR contact list (floor 1e-6 r_i, ``outward_normal``)."""
    n = offsets.shape[0] - 1
    out = np.zeros_like(cpos)
    for i in range(n):
        floor = NORMAL_FLOOR * radius[i]
        for m in range(offsets[i], offsets[i + 1]):
            out[m, 0], out[m, 1], out[m, 2] = outward_normal(cpos[m, 0], cpos[m, 1], cpos[m, 2], floor)
    return out


def csr_from_owners(owner, n):
    """CSR layout of contacts given the particle that owns each one.

    Returns (offsets, order): the contacts of particle i are ``order[offsets[i]:offsets[i+1]]``,
    kept in their original relative order (stable), which is the order the sums run in.
    """
    owner = np.asarray(owner, dtype=np.int64)
    order = np.argsort(owner, kind="stable")
    counts = np.bincount(owner, minlength=n)
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    return offsets, order


def primitive_wall_rows(capacity):
    """Rows of LIGGGHTS 3.8's per-atom store of one primitive wall's multicontact data.

    ``capacity[i]`` (atom index order) says whether atom i was within r_i + skin/2 of the wall at
    the last neighbour rebuild: only those atoms get a row.  An atom without one writes into, and
    reads from, the row of the next atom (in index order) that has one, or the extra row at the end.
    Returns (row per atom, number of rows).
    """
    cap = np.asarray(capacity, dtype=bool)
    counted = np.cumsum(cap, dtype=np.int64)
    return counted - cap, int(counted[-1] if cap.size else 0) + 1


def last_writers(row, writes, nrow):
    """For each row, the highest atom index among the atoms that write it this step (-1: none).

    LIGGGHTS writes the rows in atom index order, so the last writer's record is what every atom
    sharing the row reads.
    """
    idx = np.flatnonzero(np.asarray(writes, dtype=bool))
    last = np.full(nrow, -1, dtype=np.int64)
    np.maximum.at(last, np.asarray(row)[idx], idx)
    return last
