"""Contact of spheres with analytic walls (fix wall/gran primitive): planes and cylinders."""

import math

import numpy as np
from numba import njit

from .models.granular_model import resolve_contact

PLANE, CYLINDER = 0, 1


@njit(cache=True)
def _on_axis(axis, value, a0, a1, a2):
    """The vector with ``value`` on ``axis`` and (a0, a1, a2) elsewhere (no allocation)."""
    if axis == 0:
        return value, a1, a2
    if axis == 1:
        return a0, value, a2
    return a0, a1, value


@njit(cache=True)
def resolve_primitive(kind, axis, param, x, i, r):
    """Signed gap (distance minus radius) and the vector from the atom centre to the wall."""
    if kind == PLANE:
        d = param[0] - x[i, axis]
        if x[i, axis] > param[0]:
            gap = x[i, axis] - param[0] - r
        else:
            gap = param[0] - x[i, axis] - r
        dx, dy, dz = _on_axis(axis, d, 0.0, 0.0, 0.0)
        return gap, dx, dy, dz
    # cylinder about `axis` with radius param[0] through (param[1], param[2])
    ay = (axis + 1) % 3
    az = (axis + 2) % 3
    dy = x[i, ay] - param[1]
    dz = x[i, az] - param[2]
    dist = math.sqrt(dy * dy + dz * dz)
    if dist == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if dist > param[0]:
        gap = dist - param[0] - r
        fact = (dist - param[0]) / dist
        cy, cz = -dy * fact, -dz * fact
    else:
        gap = param[0] - dist - r
        fact = (param[0] - dist) / dist
        cy, cz = dy * fact, dz * fact
    # components in (axis, axis+1, axis+2) order, rotated back to (x, y, z)
    comp = (0.0, cy, cz)
    return gap, comp[(3 - axis) % 3], comp[(4 - axis) % 3], comp[(5 - axis) % 3]


@njit(cache=True)
def wall_contact(flags, mat, char_vel, itype, wall_type, radi, overlap, dx, dy, dz,
                 vi, wi, vwall, mass, hist, row, dt, update_history):
    """One sphere-wall contact; (dx, dy, dz) points from the wall to the centre, ``overlap`` > 0.

    LIGGGHTS forms the centre distance as radius minus overlap and the model's overlap as radius
    minus that distance; the same arithmetic is kept here so that the results agree bit for bit.
    """
    r = radi - overlap
    rinv = 1.0 / r
    deltan = radi - r
    return resolve_contact(flags, mat, char_vel, itype, wall_type, radi, 0.0, deltan, overlap, r, rinv,
                           dx, dy, dz, vi[0] - vwall[0], vi[1] - vwall[1], vi[2] - vwall[2],
                           wi[0], wi[1], wi[2], 0.0, 0.0, 0.0, mass, hist, row, dt, update_history, True)


@njit(cache=True)
def wall_primitive_compute(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit,
                           f, torque, hist, flags, mat, char_vel, wall_type, dt, update_history,
                           radius_add, fn_out):
    """Forces of one primitive wall on every atom of the group; ``hist`` has a row per atom.

    ``radius_add[i]`` enlarges atom i for this wall (multicontact; empty when unused) and
    ``fn_out[i]`` receives the normal force (when it has rows).
    """
    use_add = radius_add.shape[0] > 0
    store_fn = fn_out.shape[0] > 0
    vwall = np.zeros(3)
    for i in range(x.shape[0]):
        if store_fn:
            fn_out[i] = 0.0
        if (mask[i] & groupbit) == 0:
            continue
        radi = radius[i]
        if use_add:
            radi += radius_add[i]
        gap, ddx, ddy, ddz = resolve_primitive(kind, axis, param, x, i, radi)
        if gap > 0.0:
            for d in range(hist.shape[1]):
                hist[i, d] = 0.0
            continue
        Fx, Fy, Fz, t1, t2, t3, _a, _b, _c, Fn = wall_contact(
            flags, mat, char_vel, atype[i], wall_type, radi, -gap, -ddx, -ddy, -ddz,
            v[i], omega[i], vwall, rmass[i], hist, i, dt, update_history)
        f[i, 0] += Fx
        f[i, 1] += Fy
        f[i, 2] += Fz
        torque[i, 0] += t1
        torque[i, 1] += t2
        torque[i, 2] += t3
        if store_fn:
            fn_out[i] = Fn
