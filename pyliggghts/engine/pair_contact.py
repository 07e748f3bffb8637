"""Sphere-sphere contact forces over the half neighbour list (pair_style gran)."""

import math

from numba import njit

from .models.granular_model import resolve_contact


@njit(cache=True)
def pair_gran_compute(x, v, omega, radius, rmass, atype, f, torque, pi, pj, hist,
                      flags, mat, char_vel, dt, update_history, radius_add, fn_out):
    """Add contact forces and torques of all touching pairs to ``f`` and ``torque``.

    ``radius_add[m]`` (two columns, i side and j side) enlarges the radii of pair m for this
    contact only (the multicontact corrected radius); pass a (0, 2) array when unused.
    ``fn_out[m]`` receives the normal force of pair m (0 when not touching) when it has rows.
    """
    use_add = radius_add.shape[0] > 0
    store_fn = fn_out.shape[0] > 0
    for m in range(pi.shape[0]):
        i = pi[m]
        j = pj[m]
        delx = x[i, 0] - x[j, 0]
        dely = x[i, 1] - x[j, 1]
        delz = x[i, 2] - x[j, 2]
        rsq = delx * delx + dely * dely + delz * delz
        radi = radius[i]
        radj = radius[j]
        if use_add:
            radi += radius_add[m, 0]
            radj += radius_add[m, 1]
        radsum = radi + radj
        if store_fn:
            fn_out[m] = 0.0
        if rsq >= radsum * radsum:
            continue
        r = math.sqrt(rsq)
        rinv = 1.0 / r
        mi = rmass[i]
        mj = rmass[j]
        meff = mi * mj / (mi + mj)
        deltan = radsum - r
        Fx, Fy, Fz, ti1, ti2, ti3, tj1, tj2, tj3, Fn = resolve_contact(
            flags, mat, char_vel, atype[i], atype[j], radi, radj, deltan, deltan, r, rinv,
            delx, dely, delz, v[i, 0] - v[j, 0], v[i, 1] - v[j, 1], v[i, 2] - v[j, 2],
            omega[i, 0], omega[i, 1], omega[i, 2], omega[j, 0], omega[j, 1], omega[j, 2],
            meff, hist, m, dt, update_history, False)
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
        if store_fn:
            fn_out[m] = Fn
