"""Sphere-sphere contact forces over the half neighbour list (pair_style gran)."""

import math

import numpy as np
from numba import njit, prange

from .models.granular_model import contact_law, load_shear, resolve_contact, store_shear
from .threads import threads_of

# history columns of a pair with ``surface multicontact``: the surface model's record comes first
# (radius of i, corrected radius of j, |F.n|), then the tangential model's shear
MC_RAD_I, MC_RAD_J, MC_FN, MC_SHEAR = 0, 1, 2, 3


@njit(cache=True)
def pair_gran_compute(x, v, omega, radius, rmass, atype, f, torque, pi, pj, hist,
                      flags, mat, char_vel, dt, update_history, radius_add, close, work, cross, touch, span,
                      chunks):
    """Add contact forces and torques of all touching pairs to ``f`` and ``torque``.

    Every atom adds its contacts in list order, as a serial loop (and LIGGGHTS) does: the same
    bits with any number of threads.  On several threads the list (sorted by i, with i < j) is cut
    at i boundaries into one part per thread, balanced by their cost (a pair that touched at the
    last call, ``touch``, costs about TOUCH_COST untouching ones); a part owns the atoms from its
    first i to the next part's first.  A pair that crosses into a later part (j beyond the
    part's atoms) is resolved first, into its row of ``work`` (force, torque on i, torque on j,
    touching), and its index kept in ``cross``; then each part adds the crossing rows of the parts
    before it to its own atoms (they come first in list order) and resolves and adds its own pairs
    as they come.  ``span`` is the list's largest j - i: a pair can cross only from the last
    ``span`` atoms of a part, and that stretch of each part is shared among all the threads
    (``crossing_slices``), so that no thread waits while another resolves the crossing pairs.
    On one thread (``chunks`` 1) no parallel region is entered: numba enters each by taking the
    interpreter lock for a moment, and a one-thread run would wait there at every step while the
    dump writer formats.

    ``close = (factor, extra)``: a pair whose centre distance is below ``radsum*factor + extra``
    but that does not touch is "close": its shear spring is released (LIGGGHTS' surfacesClose);
    with factor 1 and extra 0 no pair is close.

    ``radius_add[m]`` (i side, j side), when it has rows, switches on ``surface multicontact``:
    the overlap of pair m is taken with both radii enlarged, the contact law with i's own radius
    and j's enlarged one (as LIGGGHTS 3.8 does), and each step leaves its record in
    ``hist[m, 0:3]`` for the next step's multicontact sums.
    """
    npair = pi.shape[0]
    parts = threads_of(chunks)
    if parts > 1 and npair > parts:
        cut = part_cuts(pi, touch, x.shape[0], parts)
        slices = crossing_slices(pi, cut, span)
        ncross = np.zeros(slices.shape[0], np.int64)
        _resolve_crossing(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                          update_history, radius_add, close, work, cross, touch, cut, slices, ncross)
        _add_parts(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                   update_history, radius_add, close, work, cross, touch, cut, slices, ncross, f, torque)
    else:
        _resolve_rows(0, npair, x.shape[0], OWN, 0, x, v, omega, radius, rmass, atype, pi, pj, hist, flags,
                      mat, char_vel, dt, update_history, radius_add, close, work, cross, touch[:0], f, torque)


# a touching pair's contact law costs about this many distance checks of pairs that do not touch
# (box_100000 late in its run, one thread: 77 against 10 ns)
TOUCH_COST = 8


@njit(cache=True)
def part_cuts(pi, touch, n, parts):
    """Bounds of ``parts`` parts of the list of about equal cost: part k holds pairs
    cut[0, k]..cut[0, k+1]-1, whose i all lie in its atoms cut[1, k]..cut[1, k+1]-1."""
    npair = pi.shape[0]
    total = npair
    for m in range(npair):
        total += TOUCH_COST * touch[m]
    cut = np.empty((2, parts + 1), np.int64)
    cut[0, 0] = 0
    cut[1, 0] = 0
    cut[0, parts] = npair
    cut[1, parts] = n
    scanned = 0  # pairs counted into ``cost`` so far (a cut may fall back behind them)
    cost = 0
    for k in range(1, parts):
        while scanned < npair and cost < k * total // parts:
            cost += 1 + TOUCH_COST * touch[scanned]
            scanned += 1
        # back to the first pair of that i, not before the last cut
        m = scanned
        while m > cut[0, k - 1] and m < npair and pi[m - 1] == pi[m]:
            m -= 1
        cut[0, k] = m
        cut[1, k] = pi[m] if m < npair else n
    return cut


# slices of a part's crossing stretch per thread: where the crossing pairs crowd into one end of
# the stretch, dealing the slices out in turn still gives each thread its share
CROSSING_SLICES = 4


@njit(cache=True)
def crossing_slices(pi, cut, span):
    """Where the pairs crossing out of each part (but the last) can lie, in slices in list order:
    slice s of part s // (parts * CROSSING_SLICES) holds pairs slices[s, 0]..slices[s, 1]-1.
    Only a pair whose i is within ``span`` of the part's top atom can reach past it."""
    parts = cut.shape[1] - 1
    per = parts * CROSSING_SLICES
    slices = np.empty(((parts - 1) * per, 2), np.int64)
    for k in range(parts - 1):
        lo = cut[0, k]
        hi = cut[0, k + 1]
        lo += np.searchsorted(pi[lo:hi], cut[1, k + 1] - span)
        for t in range(per):
            slices[k * per + t, 0] = lo + (hi - lo) * t // per
            slices[k * per + t, 1] = lo + (hi - lo) * (t + 1) // per
    return slices


@njit(cache=True, parallel=True)
def _resolve_crossing(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                      update_history, radius_add, close, work, cross, touch, cut, slices, ncross):
    # (the crossing rows go to ``work`` only: it stands in for the forces, which they do not touch)
    parts = cut.shape[1] - 1
    nslice = slices.shape[0]
    block = nslice // parts  # the iterations numba gives each thread, one block after the other
    for t in prange(nslice):
        s = (t % block) * parts + t // block  # thread p takes slices p, p + parts, p + 2 parts, ...
        lo = slices[s, 0]
        ncross[s] = _resolve_rows(lo, slices[s, 1], cut[1, s // (parts * CROSSING_SLICES) + 1], CROSSING, lo,
                                  x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                                  update_history, radius_add, close, work, cross, touch, work, work)


@njit(cache=True, parallel=True)
def _add_parts(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
               update_history, radius_add, close, work, cross, touch, cut, slices, ncross, f, torque):
    parts = cut.shape[1] - 1
    for k in prange(parts):
        lo = cut[1, k]
        top = cut[1, k + 1]
        # the slices of the parts before this one, in list order
        for s in range(k * parts * CROSSING_SLICES):
            for c in range(slices[s, 0], slices[s, 0] + ncross[s]):
                m = cross[c]
                j = pj[m]
                if work[m, 9] != 0.0 and lo <= j < top:
                    f[j, 0] -= work[m, 0]
                    f[j, 1] -= work[m, 1]
                    f[j, 2] -= work[m, 2]
                    torque[j, 0] += work[m, 6]
                    torque[j, 1] += work[m, 7]
                    torque[j, 2] += work[m, 8]
        _resolve_rows(cut[0, k], cut[0, k + 1], top, OWN, 0, x, v, omega, radius, rmass, atype, pi, pj, hist,
                      flags, mat, char_vel, dt, update_history, radius_add, close, work, cross, touch, f, torque)


# what _resolve_rows does with the pairs lo..hi-1: CROSSING resolves only those whose j is at or
# beyond ``top`` into their rows of ``work``; OWN resolves and adds the others and adds the i side
# of the crossing ones' rows (with ``top`` = the atom count it is the plain serial loop)
CROSSING, OWN = 0, 1


# numpy's error model, as in the parallel loops: a division by zero gives inf (caught by the
# non-finite check with a deck-level message) instead of raising, and the loop runs faster
@njit(cache=True, error_model="numpy")
def _resolve_rows(lo, hi, top, mode, c, x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel,
                  dt, update_history, radius_add, close, work, cross, touch, f, torque):
    """Pairs lo..hi-1 as ``mode`` says; CROSSING lists its pairs in ``cross`` from index c on and
    returns how many it listed.  ``touch`` (when it has rows) keeps which pairs touched."""
    mc = radius_add.shape[0] > 0
    weigh = touch.shape[0] > 0
    shear = hist[:, MC_SHEAR:] if mc else hist[:, 0:]
    c0 = c
    for m in range(lo, hi):
        i = pi[m]
        j = pj[m]
        crossing = j >= top
        if mode == OWN and crossing:
            if work[m, 9] != 0.0:
                f[i, 0] += work[m, 0]
                f[i, 1] += work[m, 1]
                f[i, 2] += work[m, 2]
                torque[i, 0] += work[m, 3]
                torque[i, 1] += work[m, 4]
                torque[i, 2] += work[m, 5]
            continue
        if mode == CROSSING:
            if not crossing:
                continue
            cross[c] = m
            c += 1
            work[m, 9] = 0.0
        if weigh:
            touch[m] = 0
        delx = x[i, 0] - x[j, 0]
        dely = x[i, 1] - x[j, 1]
        delz = x[i, 2] - x[j, 2]
        rsq = delx * delx + dely * dely + delz * delz
        radi = radius[i]
        radj = radius[j]
        if mc:
            radsum = radi + radius_add[m, 0] + radj + radius_add[m, 1]
            radj = radj + radius_add[m, 1]
        else:
            radsum = radi + radj
        if rsq >= radsum * radsum or radsum <= 0.0:
            # (a correction can make a far partner's radius sum negative: that pair does not touch)
            reach = radsum * close[0] + close[1]
            if rsq < reach * reach:
                for d in range(shear.shape[1]):
                    shear[m, d] = 0.0
                if mc and update_history:
                    hist[m, MC_RAD_I] = radi
                    hist[m, MC_RAD_J] = radj
                    hist[m, MC_FN] = 0.0
            continue
        if weigh:
            touch[m] = 1
        r = math.sqrt(rsq)
        rinv = 1.0 / r
        mi = rmass[i]
        mj = rmass[j]
        meff = mi * mj / (mi + mj)
        deltan = radsum - r
        s0, s1, s2 = load_shear(shear, m)
        Fx, Fy, Fz, ti1, ti2, ti3, tj1, tj2, tj3, Fn, s0, s1, s2 = resolve_contact(
            contact_law(flags, mat, atype[i], atype[j]), char_vel, radi, radj, deltan, deltan, r, rinv,
            delx, dely, delz, v[i, 0] - v[j, 0], v[i, 1] - v[j, 1], v[i, 2] - v[j, 2],
            omega[i, 0], omega[i, 1], omega[i, 2], omega[j, 0], omega[j, 1], omega[j, 2],
            meff, s0, s1, s2, dt, update_history, False)
        if update_history:
            store_shear(shear, m, s0, s1, s2)
        if mode == OWN:
            f[i, 0] += Fx
            f[i, 1] += Fy
            f[i, 2] += Fz
            f[j, 0] -= Fx
            f[j, 1] -= Fy
            f[j, 2] -= Fz
            torque[i, 0] += ti1
            torque[i, 1] += ti2
            torque[i, 2] += ti3
            torque[j, 0] += tj1
            torque[j, 1] += tj2
            torque[j, 2] += tj3
        else:
            work[m, 0] = Fx
            work[m, 1] = Fy
            work[m, 2] = Fz
            work[m, 3] = ti1
            work[m, 4] = ti2
            work[m, 5] = ti3
            work[m, 6] = tj1
            work[m, 7] = tj2
            work[m, 8] = tj3
            work[m, 9] = 1.0
        if mc and update_history:
            hist[m, MC_RAD_I] = radi
            hist[m, MC_RAD_J] = radj
            hist[m, MC_FN] = abs(Fx * (delx * rinv) + Fy * (dely * rinv) + Fz * (delz * rinv))
    return c - c0
