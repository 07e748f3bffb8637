"""Sphere-sphere contact forces over the half neighbour list (pair_style gran)."""

import math

from numba import njit, prange

from .models.granular_model import contact_law, load_shear, resolve_contact, store_shear
from .threads import chunk_bounds

# history columns of a pair with ``surface multicontact``: the surface model's record comes first
# (radius of i, corrected radius of j, |F.n|), then the tangential model's shear
MC_RAD_I, MC_RAD_J, MC_FN, MC_SHEAR = 0, 1, 2, 3


@njit(cache=True)
def pair_gran_compute(x, v, omega, radius, rmass, atype, f, torque, pi, pj, hist,
                      flags, mat, char_vel, dt, update_history, radius_add, close, work, chunks):
    """Add contact forces and torques of all touching pairs to ``f`` and ``torque``.

    With several ``chunks`` the contacts are resolved each into its row of ``work`` (npair x 10:
    force, torque on i, torque on j, touching), the chunks in parallel; the sums then run in list
    order on one thread, so every atom adds its contacts in the same order as a serial loop (and
    as LIGGGHTS): the same bits with any number of threads.  With one chunk each contact is added
    as it is resolved, in that same order, and no parallel region is entered: numba enters each by
    taking the interpreter lock for a moment, and a one-thread run would wait there at every step
    while the dump writer formats.

    ``close = (factor, extra)``: a pair whose centre distance is below ``radsum*factor + extra``
    but that does not touch is "close": its shear spring is released (LIGGGHTS' surfacesClose);
    with factor 1 and extra 0 no pair is close.

    ``radius_add[m]`` (i side, j side), when it has rows, switches on ``surface multicontact``:
    the overlap of pair m is taken with both radii enlarged, the contact law with i's own radius
    and j's enlarged one (as LIGGGHTS 3.8 does), and each step leaves its record in
    ``hist[m, 0:3]`` for the next step's multicontact sums.
    """
    if chunks > 1:
        _resolve_chunks(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                        update_history, radius_add, close, work, f, torque, chunks)
        _add_pair_forces(pi, pj, work, f, torque)
    else:
        _resolve_rows(0, pi.shape[0], x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel,
                      dt, update_history, radius_add, close, work, f, torque, True)


@njit(cache=True, parallel=True)
def _resolve_chunks(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                    update_history, radius_add, close, work, f, torque, chunks):
    for c in prange(chunks):
        lo, hi = chunk_bounds(pi.shape[0], chunks, c)
        _resolve_rows(lo, hi, x, v, omega, radius, rmass, atype, pi, pj, hist,
                      flags, mat, char_vel, dt, update_history, radius_add, close, work, f, torque, False)


# numpy's error model, as in the parallel loops: a division by zero gives inf (caught by the
# non-finite check with a deck-level message) instead of raising, and the loop runs faster
@njit(cache=True, error_model="numpy")
def _resolve_rows(lo, hi, x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                  update_history, radius_add, close, work, f, torque, direct):
    """Contacts lo..hi-1 of the list, each added to ``f`` and ``torque`` (``direct``) or written
    into its row of ``work`` (column 9: 1 where it touches)."""
    mc = radius_add.shape[0] > 0
    shear = hist[:, MC_SHEAR:] if mc else hist[:, 0:]
    for m in range(lo, hi):
        if not direct:
            work[m, 9] = 0.0
        i = pi[m]
        j = pj[m]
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
        if direct:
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


@njit(cache=True)
def _add_pair_forces(pi, pj, work, f, torque):
    for m in range(pi.shape[0]):
        if work[m, 9] == 0.0:
            continue
        i = pi[m]
        j = pj[m]
        f[i, 0] += work[m, 0]
        f[i, 1] += work[m, 1]
        f[i, 2] += work[m, 2]
        f[j, 0] -= work[m, 0]
        f[j, 1] -= work[m, 1]
        f[j, 2] -= work[m, 2]
        torque[i, 0] += work[m, 3]
        torque[i, 1] += work[m, 4]
        torque[i, 2] += work[m, 5]
        torque[j, 0] += work[m, 6]
        torque[j, 1] += work[m, 7]
        torque[j, 2] += work[m, 8]
