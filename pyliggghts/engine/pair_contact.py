"""Sphere-sphere contact forces over the half neighbour list (pair_style gran)."""

import math

import numpy as np
from numba import njit, prange

from ..numba_support import literal_args
from .models.granular_model import (
    BETAEFF,
    FRICTION,
    GEFF,
    HERTZ,
    HISTORY,
    KT_TO_KN,
    LIMIT_FORCE,
    NORMAL,
    REST_LOG,
    TANGENTIAL,
    TANGENTIAL_DAMPING,
    YEFF,
    check_law,
    load_shear,
    resolve_contact,
    store_shear,
)
from .models.surface_multicontact import PAIR_FN, PAIR_RAD_I, PAIR_RAD_J, PAIR_RECORD
from .threads import dealt, threads_of

# history columns of a pair with ``surface multicontact``: the surface model's record comes first
# (radius of i, corrected radius of j, |F.n|), then the tangential model's shear
MC_RAD_I, MC_RAD_J, MC_FN, MC_SHEAR = PAIR_RAD_I, PAIR_RAD_J, PAIR_FN, PAIR_RECORD

# a row of ``work`` (a pair resolved ahead of the part that adds it): force on i, torque on i,
# torque on j, and whether it touched
W_TOUCHED = 9
WORK_WIDTH = W_TOUCHED + 1


@njit(cache=True)
def pair_gran_compute(x, v, omega, radius, rmass, atype, f, torque, pi, pj, hist,
                      flags, mat, char_vel, dt, update_history, radius_add, close, work, cross, touch, span,
                      cut, cut_age, gap, reach_moved, chunks):
    """Add contact forces and torques of all touching pairs to ``f`` and ``torque``.

    Every atom adds its contacts in list order, as a serial loop (and LIGGGHTS) does: the same
    bits with any number of threads.  On several threads the list (sorted by i, with i < j) is cut
    at i boundaries into one part per thread, balanced by their cost (a pair that touched at the
    last call, ``touch``, costs about TOUCH_COST untouching ones); a part owns the atoms from its
    first i to the next part's first.  The cut is kept in ``cut`` (made for the list, one column
    per part and one more) and made again every RECUT calls (``cut_age[0]`` counts them, -1 for a
    list not cut yet): any cut at i boundaries gives the same bits, and the contacts change
    little from one step to the next.  A pair that crosses into a later part (j beyond the
    part's atoms) is resolved first, into its row of ``work`` (force, torque on i, torque on j,
    touching), and its index kept in ``cross``; then each part adds the crossing rows of the parts
    before it to its own atoms (they come first in list order) and resolves and adds its own pairs
    as they come.  ``span`` is the list's largest j - i: a pair can cross only from the last
    ``span`` atoms of a part, and that stretch of each part is shared among all the threads
    (``crossing_slices``), so that no thread waits while another resolves the crossing pairs.
    On one thread (``chunks`` 1) no parallel region is entered: numba enters each by taking the
    interpreter lock for a moment, and a one-thread run would wait there at every step while the
    dump writer formats.

    ``gap[m]`` (from the rebuild, ``neighbor.pair_facts``) is how much closer pair m's atoms must come
    before it touches or is close; ``reach_moved`` bounds how much closer any two atoms have come
    since (twice the largest displacement; inf where it is not known).  A pair whose gap is larger
    is left out without looking at it: the same bits.  Not with ``surface multicontact``, whose
    corrections change the radii at every step.

    ``close = (factor, extra)``: a pair whose centre distance is below ``radsum*factor + extra``
    but that does not touch is "close": its shear spring is released (LIGGGHTS' surfacesClose);
    with factor 1 and extra 0 no pair is close.

    ``radius_add[m]`` (i side, j side), when it has rows, switches on ``surface multicontact``:
    the overlap of pair m is taken with both radii enlarged, the contact law with i's own radius
    and j's enlarged one (as LIGGGHTS 3.8 does), and each step leaves its record in
    ``hist[m, 0:3]`` for the next step's multicontact sums.
    """
    check_law(flags)
    npair = pi.shape[0]
    parts = threads_of(chunks)
    if parts > 1 and npair > parts:
        if cut.shape[1] != parts + 1:
            cut = part_cuts(pi, touch, x.shape[0], parts)  # a list cut for another thread count
        else:
            if cut_age[0] < 0 or cut_age[0] >= RECUT:
                cut[:, :] = part_cuts(pi, touch, x.shape[0], parts)
                cut_age[0] = 0
            cut_age[0] += 1
        slices = crossing_slices(pi, cut, span)
        ncross = np.zeros(slices.shape[0], np.int64)
        _resolve_crossing(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                          update_history, radius_add, close, work, cross, touch, gap, reach_moved, cut, slices, ncross)
        _add_parts(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                   update_history, radius_add, close, work, cross, touch, gap, reach_moved, cut, slices, ncross, f,
                   torque)
    else:
        _resolve_rows(np.int64(0), npair, x.shape[0], OWN, np.int64(0), x, v, omega, radius, rmass, atype,
                      pi, pj, hist, flags, mat, char_vel, dt, update_history, radius_add, close, work, cross,
                      touch[:0], gap, reach_moved, f, torque)


# calls between two cuts of the list into parts: the cut scans every pair's flag (box_100000,
# two threads: 0.13 ms of a 3.7 ms pair step)
RECUT = 10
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
                      update_history, radius_add, close, work, cross, touch, gap, reach_moved, cut, slices, ncross):
    # (the crossing rows go to ``work`` only: it stands in for the forces, which they do not touch)
    parts = cut.shape[1] - 1
    nslice = slices.shape[0]
    for t in prange(nslice):
        s = dealt(t, nslice, parts)
        lo = slices[s, 0]
        ncross[s] = _resolve_rows(lo, slices[s, 1], cut[1, s // (parts * CROSSING_SLICES) + 1], CROSSING, lo,
                                  x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                                  update_history, radius_add, close, work, cross, touch, gap, reach_moved, work, work)


@njit(cache=True, parallel=True)
def _add_parts(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
               update_history, radius_add, close, work, cross, touch, gap, reach_moved, cut, slices, ncross, f, torque):
    parts = cut.shape[1] - 1
    for k in prange(parts):
        lo = cut[1, k]
        top = cut[1, k + 1]
        # the slices of the parts before this one, in list order
        for s in range(k * parts * CROSSING_SLICES):
            for c in range(slices[s, 0], slices[s, 0] + ncross[s]):
                m = cross[c]
                j = pj[m]
                if work[m, W_TOUCHED] != 0.0 and lo <= j < top:
                    f[j, 0] -= work[m, 0]
                    f[j, 1] -= work[m, 1]
                    f[j, 2] -= work[m, 2]
                    torque[j, 0] += work[m, 6]
                    torque[j, 1] += work[m, 7]
                    torque[j, 2] += work[m, 8]
        _resolve_rows(cut[0, k], cut[0, k + 1], top, OWN, np.int64(0), x, v, omega, radius, rmass, atype, pi,
                      pj, hist, flags, mat, char_vel, dt, update_history, radius_add, close, work, cross, touch, gap,
                      reach_moved, f, torque)


# (numba compiles _resolve_rows once for each literal value handed to it: ``mode`` is one on
# purpose (``literal_args``), the branches of the other mode fold away; other constants go as
# np.int64, as _resolve_block's count, whose vectorised loops take long to compile)
# what _resolve_rows does with the pairs lo..hi-1: CROSSING resolves only those whose j is at or
# beyond ``top`` into their rows of ``work``; OWN resolves and adds the others and adds the i side
# of the crossing ones' rows (with ``top`` = the atom count it is the plain serial loop)
CROSSING, OWN = 0, 1


# Pairs are resolved a block at a time: the block's touching pairs are listed, their numbers
# gathered into the rows of one flat array, resolved by one loop over those rows that the compiler
# vectorises (it has no indexed loads and no branches left), and added to the forces in list
# order.  The same operations in the same order as one pair after the other: the same bits.  A
# loop that resolved each pair where it found it waited on the square roots and divisions of one
# contact at a time (box_100000 settled, one thread: 7.0 ms against 6.0 ms a step).
BLOCK = 500  # pairs per block; rows 4 KiB apart (a power of two) would alias in the load unit

# rows of the block array: what a contact is resolved from ...
(R_DX, R_DY, R_DZ, R_VX, R_VY, R_VZ, R_WI1, R_WI2, R_WI3, R_WJ1, R_WJ2, R_WJ3, R_RADI, R_RADJ, R_RADSUM,
 R_MI, R_MJ, R_YEFF, R_GEFF, R_BETAEFF, R_FRICTION, R_REST_LOG, R_S0, R_S1, R_S2) = range(25)
# ... and what it gives: force on i, torques on i and j, shear to keep, |F.n|
(R_FX, R_FY, R_FZ, R_TI1, R_TI2, R_TI3, R_TJ1, R_TJ2, R_TJ3, R_NS0, R_NS1, R_NS2, R_FN) = range(25, 38)
ROWS = 38
# a block is listed with a branch per pair while fewer than one pair in SPARSE touches
SPARSE = 10


# numpy's error model, as in the parallel loops: a division by zero gives inf (caught by the
# non-finite check with a deck-level message) instead of raising, and the loop runs faster
@literal_args
@njit(cache=True, error_model="numpy")
def _resolve_rows(lo, hi, top, mode, c, x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel,
                  dt, update_history, radius_add, close, work, cross, touch, gap, reach_moved, f, torque):
    """Pairs lo..hi-1 as ``mode`` says; CROSSING lists its pairs in ``cross`` from index c on and
    returns how many it listed.  ``touch`` (when it has rows) keeps which pairs touched."""
    listed = np.empty(BLOCK, np.int64)
    rows = np.empty(ROWS * BLOCK)
    c0 = c
    sparse = True
    for b0 in range(lo, hi, BLOCK):
        b1 = min(b0 + BLOCK, hi)
        count, c = _list_block(b0, b1, top, mode, c, sparse, x, radius, pi, pj, hist, radius_add, close, work,
                               cross, touch, gap, reach_moved, update_history, listed)
        # the list runs through space: the next block touches about as much as this one
        sparse = SPARSE * count < b1 - b0
        _gather_block(count, listed, x, v, omega, radius, rmass, atype, pi, pj, hist, mat, radius_add, rows)
        _resolve_block(np.int64(count), flags, char_vel, dt, np.bool_(update_history), rows)
        _apply_block(count, mode, listed, pi, pj, hist, radius, radius_add, work, update_history, rows, f,
                     torque)
    return c - c0


@njit(cache=True, error_model="numpy", inline="always")
def _list_block(b0, b1, top, mode, c, sparse, x, radius, pi, pj, hist, radius_add, close, work, cross, touch,
                gap, reach_moved, update_history, listed):
    """The pairs of b0..b1-1 to resolve, in list order, and (OWN) the crossing ones to add from
    ``work``, listed as ~m; a pair that does not touch but is close has its shear released here.
    ``sparse``: few pairs are expected to touch (then a branch on each is well predicted and
    cheaper than listing every pair).  Returns (how many, c)."""
    mc = radius_add.shape[0] > 0
    weigh = touch.shape[0] > 0
    # with factor 1 and extra 0 (no multicontact, so radius sums are positive) only a touching pair
    # would be within reach: no pair is close
    has_close = close[0] != 1.0 or close[1] != 0.0
    shear = hist[:, MC_SHEAR:] if mc else hist[:, 0:]
    bounded = not mc and gap.shape[0] == pi.shape[0] and reach_moved < np.inf
    count = 0
    for m in range(b0, b1):
        i = pi[m]
        j = pj[m]
        if j >= top:
            if mode == OWN:
                # a crossing pair was resolved into its row of ``work``; its i side is added here
                if work[m, W_TOUCHED] != 0.0:
                    listed[count] = ~m
                    count += 1
                continue
            cross[c] = m
            c += 1
            work[m, W_TOUCHED] = 0.0
        elif mode == CROSSING:
            continue
        if bounded and gap[m] > reach_moved:
            if weigh:
                touch[m] = 0
            continue
        delx = x[i, 0] - x[j, 0]
        dely = x[i, 1] - x[j, 1]
        delz = x[i, 2] - x[j, 2]
        rsq = delx * delx + dely * dely + delz * delz
        radsum = radius[i] + radius_add[m, 0] + radius[j] + radius_add[m, 1] if mc else radius[i] + radius[j]
        # (a correction can make a far partner's radius sum negative: that pair does not touch)
        touching = not (rsq >= radsum * radsum or radsum <= 0.0)
        if weigh:
            touch[m] = touching
        if sparse:
            if touching:
                listed[count] = m
                count += 1
        else:
            # listed without a branch, which would be mispredicted for about one pair in five
            listed[count] = m
            count += touching
        if has_close:
            reach = radsum * close[0] + close[1]
            if (rsq < reach * reach) & (not touching):
                for d in range(shear.shape[1]):
                    shear[m, d] = 0.0
                if mc and update_history:
                    hist[m, MC_RAD_I] = radius[i]
                    hist[m, MC_RAD_J] = radius[j] + radius_add[m, 1]
                    hist[m, MC_FN] = 0.0
    return count, c


@njit(cache=True, error_model="numpy", inline="always")
def _gather_block(count, listed, x, v, omega, radius, rmass, atype, pi, pj, hist, mat, radius_add, rows):
    """What each listed pair is resolved from, into the rows (a pair added from ``work`` too: the
    numbers resolved for it are not used)."""
    mc = radius_add.shape[0] > 0
    shear = hist[:, MC_SHEAR:] if mc else hist[:, 0:]
    for k in range(count):
        m = listed[k]
        m = m if m >= 0 else ~m
        i = pi[m]
        j = pj[m]
        rows[R_DX * BLOCK + k] = x[i, 0] - x[j, 0]
        rows[R_DY * BLOCK + k] = x[i, 1] - x[j, 1]
        rows[R_DZ * BLOCK + k] = x[i, 2] - x[j, 2]
        rows[R_VX * BLOCK + k] = v[i, 0] - v[j, 0]
        rows[R_VY * BLOCK + k] = v[i, 1] - v[j, 1]
        rows[R_VZ * BLOCK + k] = v[i, 2] - v[j, 2]
        rows[R_WI1 * BLOCK + k] = omega[i, 0]
        rows[R_WI2 * BLOCK + k] = omega[i, 1]
        rows[R_WI3 * BLOCK + k] = omega[i, 2]
        rows[R_WJ1 * BLOCK + k] = omega[j, 0]
        rows[R_WJ2 * BLOCK + k] = omega[j, 1]
        rows[R_WJ3 * BLOCK + k] = omega[j, 2]
        radi = radius[i]
        radj = radius[j]
        if mc:
            # the overlap with both radii enlarged, the contact law with j's enlarged one
            rows[R_RADSUM * BLOCK + k] = radi + radius_add[m, 0] + radj + radius_add[m, 1]
            radj = radj + radius_add[m, 1]
        else:
            rows[R_RADSUM * BLOCK + k] = radi + radj
        rows[R_RADI * BLOCK + k] = radi
        rows[R_RADJ * BLOCK + k] = radj
        rows[R_MI * BLOCK + k] = rmass[i]
        rows[R_MJ * BLOCK + k] = rmass[j]
        ti = atype[i]
        tj = atype[j]
        rows[R_YEFF * BLOCK + k] = mat[YEFF, ti, tj]
        rows[R_GEFF * BLOCK + k] = mat[GEFF, ti, tj]
        rows[R_BETAEFF * BLOCK + k] = mat[BETAEFF, ti, tj]
        rows[R_FRICTION * BLOCK + k] = mat[FRICTION, ti, tj]
        rows[R_REST_LOG * BLOCK + k] = mat[REST_LOG, ti, tj]
        s0, s1, s2 = load_shear(shear, m)
        rows[R_S0 * BLOCK + k] = s0
        rows[R_S1 * BLOCK + k] = s1
        rows[R_S2 * BLOCK + k] = s2


@njit(cache=True, error_model="numpy")
def _resolve_block(count, flags, char_vel, dt, update_history, rows):
    # Hertz with shear history (the decks' usual law) has a loop of its own, with no branch on the
    # models left in it; every other composition shares one (each loop takes long to compile)
    if flags[NORMAL] == HERTZ and flags[TANGENTIAL] == HISTORY:
        _resolve_contacts(count, HERTZ, HISTORY, flags, char_vel, dt, update_history, rows)
    else:
        _resolve_contacts(count, flags[NORMAL], flags[TANGENTIAL], flags, char_vel, dt, update_history, rows)


@njit(cache=True, error_model="numpy", inline="always")
def _resolve_contacts(count, normal, tangential, flags, char_vel, dt, update_history, rows):
    damping = flags[TANGENTIAL_DAMPING] != 0
    limit_force = flags[LIMIT_FORCE] != 0
    kt_to_kn = flags[KT_TO_KN] != 0
    for k in range(count):
        delx = rows[R_DX * BLOCK + k]
        dely = rows[R_DY * BLOCK + k]
        delz = rows[R_DZ * BLOCK + k]
        rsq = delx * delx + dely * dely + delz * delz
        r = math.sqrt(rsq)
        rinv = 1.0 / r
        mi = rows[R_MI * BLOCK + k]
        mj = rows[R_MJ * BLOCK + k]
        meff = mi * mj / (mi + mj)
        deltan = rows[R_RADSUM * BLOCK + k] - r
        law = (normal, tangential, damping, limit_force, kt_to_kn, rows[R_YEFF * BLOCK + k],
               rows[R_GEFF * BLOCK + k], rows[R_BETAEFF * BLOCK + k], rows[R_FRICTION * BLOCK + k],
               rows[R_REST_LOG * BLOCK + k])
        Fx, Fy, Fz, ti1, ti2, ti3, tj1, tj2, tj3, Fn, s0, s1, s2 = resolve_contact(
            law, char_vel, rows[R_RADI * BLOCK + k], rows[R_RADJ * BLOCK + k], deltan, deltan, r, rinv,
            delx, dely, delz, rows[R_VX * BLOCK + k], rows[R_VY * BLOCK + k], rows[R_VZ * BLOCK + k],
            rows[R_WI1 * BLOCK + k], rows[R_WI2 * BLOCK + k], rows[R_WI3 * BLOCK + k],
            rows[R_WJ1 * BLOCK + k], rows[R_WJ2 * BLOCK + k], rows[R_WJ3 * BLOCK + k],
            meff, rows[R_S0 * BLOCK + k], rows[R_S1 * BLOCK + k], rows[R_S2 * BLOCK + k], dt, update_history,
            False)
        rows[R_FX * BLOCK + k] = Fx
        rows[R_FY * BLOCK + k] = Fy
        rows[R_FZ * BLOCK + k] = Fz
        rows[R_TI1 * BLOCK + k] = ti1
        rows[R_TI2 * BLOCK + k] = ti2
        rows[R_TI3 * BLOCK + k] = ti3
        rows[R_TJ1 * BLOCK + k] = tj1
        rows[R_TJ2 * BLOCK + k] = tj2
        rows[R_TJ3 * BLOCK + k] = tj3
        rows[R_NS0 * BLOCK + k] = s0
        rows[R_NS1 * BLOCK + k] = s1
        rows[R_NS2 * BLOCK + k] = s2
        rows[R_FN * BLOCK + k] = abs(Fx * (delx * rinv) + Fy * (dely * rinv) + Fz * (delz * rinv))


@njit(cache=True, error_model="numpy", inline="always")
def _apply_block(count, mode, listed, pi, pj, hist, radius, radius_add, work, update_history, rows, f, torque):
    """The resolved contacts added in list order (OWN) or kept in their rows of ``work``
    (CROSSING), with the history they leave."""
    mc = radius_add.shape[0] > 0
    shear = hist[:, MC_SHEAR:] if mc else hist[:, 0:]
    for k in range(count):
        m = listed[k]
        if m < 0:
            m = ~m
            i = pi[m]
            f[i, 0] += work[m, 0]
            f[i, 1] += work[m, 1]
            f[i, 2] += work[m, 2]
            torque[i, 0] += work[m, 3]
            torque[i, 1] += work[m, 4]
            torque[i, 2] += work[m, 5]
            continue
        i = pi[m]
        j = pj[m]
        if update_history:
            store_shear(shear, m, rows[R_NS0 * BLOCK + k], rows[R_NS1 * BLOCK + k], rows[R_NS2 * BLOCK + k])
        if mode == OWN:
            f[i, 0] += rows[R_FX * BLOCK + k]
            f[i, 1] += rows[R_FY * BLOCK + k]
            f[i, 2] += rows[R_FZ * BLOCK + k]
            f[j, 0] -= rows[R_FX * BLOCK + k]
            f[j, 1] -= rows[R_FY * BLOCK + k]
            f[j, 2] -= rows[R_FZ * BLOCK + k]
            torque[i, 0] += rows[R_TI1 * BLOCK + k]
            torque[i, 1] += rows[R_TI2 * BLOCK + k]
            torque[i, 2] += rows[R_TI3 * BLOCK + k]
            torque[j, 0] += rows[R_TJ1 * BLOCK + k]
            torque[j, 1] += rows[R_TJ2 * BLOCK + k]
            torque[j, 2] += rows[R_TJ3 * BLOCK + k]
        else:
            for d in range(W_TOUCHED):
                work[m, d] = rows[(R_FX + d) * BLOCK + k]
            work[m, W_TOUCHED] = 1.0
        if mc and update_history:
            hist[m, MC_RAD_I] = radius[i]
            hist[m, MC_RAD_J] = radius[j] + radius_add[m, 1]
            hist[m, MC_FN] = rows[R_FN * BLOCK + k]
