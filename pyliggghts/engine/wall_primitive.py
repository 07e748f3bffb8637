"""Contact of spheres with analytic walls (fix wall/gran primitive): planes and cylinders."""

import math

import numpy as np
from numba import njit, prange

from .models.granular_model import check_law, contact_law, load_shear, resolve_contact, store_shear
from .models.surface_multicontact import WALL_FN, WALL_RECORD, WALL_S
from .threads import chunk_bounds

PLANE, CYLINDER = 0, 1


@njit(cache=True, inline="always")
def resolve_plane(axis, position, xi, r):
    """Gap and centre-to-wall vector of a plane ``x[axis] = position`` (xi is the atom's x[axis])."""
    d = position - xi
    gap = xi - position - r if xi > position else position - xi - r
    return gap, d if axis == 0 else 0.0, d if axis == 1 else 0.0, d if axis == 2 else 0.0


@njit(cache=True)
def resolve_cylinder(axis, param, x, i, r):
    """Cylinder about ``axis`` with radius param[0] through (param[1], param[2])."""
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
    # (axis, axis+1, axis+2) components back in (x, y, z) order
    if axis == 0:
        return gap, 0.0, cy, cz
    if axis == 1:
        return gap, cz, 0.0, cy
    return gap, cy, cz, 0.0


@njit(cache=True, inline="always")
def wall_contact(law, char_vel, radi, overlap, dx, dy, dz, v0, v1, v2, w0, w1, w2, mass, s0, s1, s2, dt,
                 update_history):
    """One sphere-wall contact; (dx, dy, dz) points from the wall to the centre, ``overlap`` > 0,
    (v0, v1, v2) the velocity relative to the wall, (w0, w1, w2) the angular velocity.

    LIGGGHTS forms the centre distance as radius minus overlap and the model's overlap as radius
    minus that distance; the same arithmetic is kept here so that the results agree bit for bit.
    """
    r = radi - overlap
    rinv = 1.0 / r
    deltan = radi - r
    return resolve_contact(law, char_vel, radi, 0.0, deltan, overlap, r, rinv, dx, dy, dz, v0, v1, v2,
                           w0, w1, w2, 0.0, 0.0, 0.0, mass, s0, s1, s2, dt, update_history, True)


# history columns of a wall contact with ``surface multicontact``: the vector from the centre to
# the wall and |F.n| of the last step, then the shear
MC_S, MC_FN, MC_SHEAR = WALL_S, WALL_FN, WALL_RECORD


@njit(cache=True, inline="always")
def record_wall_contact(hist, row, ddx, ddy, ddz, fn):
    hist[row, MC_S] = ddx
    hist[row, MC_S + 1] = ddy
    hist[row, MC_S + 2] = ddz
    hist[row, MC_FN] = fn


@njit(cache=True, inline="always")
def record_close_wall(hist, row, ddx, ddy, ddz, radi):
    """A wall within reach but not touching: the point of the (enlarged) sphere facing it."""
    dist = math.sqrt(ddx * ddx + ddy * ddy + ddz * ddz)
    scale = radi / dist if dist > 0.0 else 0.0
    record_wall_contact(hist, row, ddx * scale, ddy * scale, ddz * scale, 0.0)


@njit(cache=True)
def primitive_gap(kind, axis, param, x, i, r):
    """Gap of atom i (radius r) to a primitive wall: distance minus r."""
    if kind == PLANE:
        return resolve_plane(axis, param[0], x[i, axis], r)[0]
    return resolve_cylinder(axis, param, x, i, r)[0]


@njit(cache=True)
def _near_rows(kind, axis, param, x, radius, lo, hi, close, skin, hist, near, k):
    """Atoms lo..hi-1 within reach written to near[k:], the others' rows cleared; returns the
    index after the last one written."""
    for i in range(lo, hi):
        if primitive_gap(kind, axis, param, x, i, radius[i]) < radius[i] * close[0] + close[1] + skin:
            near[k] = i
            k += 1
        else:
            for d in range(hist.shape[1]):
                hist[i, d] = 0.0
    return k


@njit(cache=True, parallel=True)
def _near_chunks(kind, axis, param, x, radius, n, close, skin, hist, near, chunks):
    # each chunk lists its atoms from its own first atom on, so the chunks write apart
    count = np.zeros(chunks, np.int64)
    for c in prange(chunks):
        lo, hi = chunk_bounds(n, chunks, c)
        count[c] = _near_rows(kind, axis, param, x, radius, lo, hi, close, skin, hist, near, lo) - lo
    return count


@njit(cache=True)
def near_atoms(kind, axis, param, x, radius, n, close, skin, hist, chunks=1):
    """The atoms a static primitive wall can reach before the next neighbour rebuild: those whose
    gap now is below their close reach (r*factor + extra) plus the skin, ascending.  Until the
    next rebuild no atom moves more than half the skin, so every other atom stays beyond reach,
    where the wall keeps no history: their rows are cleared here, as the force routine would clear
    them.  With ``chunks`` > 1 the atoms are cut into parts on the threads (the same list).
    """
    near = np.empty(n, dtype=np.int64)
    if chunks <= 1:
        return near[:_near_rows(kind, axis, param, x, radius, 0, n, close, skin, hist, near, 0)].copy()
    count = _near_chunks(kind, axis, param, x, radius, n, close, skin, hist, near, chunks)
    out = np.empty(count.sum(), dtype=np.int64)
    k = 0
    for c in range(chunks):
        lo, _ = chunk_bounds(n, chunks, c)
        out[k:k + count[c]] = near[lo:lo + count[c]]
        k += count[c]
    return out


# a listed atom costs about 10 ns apart and up to ten times that in contact: from this many on
# the threads' share outweighs the few microseconds a parallel region takes to start and join
PARALLEL_WALL_ATOMS = 512


@njit(cache=True, error_model="numpy")  # the model of the parallel loop, which shares the body
def wall_primitive_compute(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit,
                           f, torque, hist, flags, mat, char_vel, wall_type, dt, update_history,
                           radius_add, close, near, chunks):
    """Forces of one primitive wall on the atoms ``near`` lists (in the group); ``hist`` has a
    row per atom.

    ``close = (factor, extra)``: an atom whose gap to the wall is below ``r*factor + extra`` is
    close (its shear is released but its record kept); farther atoms lose their history.
    ``radius_add[i]``, when it has rows, switches on ``surface multicontact``: atom i is enlarged
    by it for this wall, and the step's record goes into ``hist[i, 0:4]``.

    Each atom is listed once and touches only its own rows, so the list is cut into ``chunks``
    parts on the threads (from PARALLEL_WALL_ATOMS listed atoms on) with the same bits as one loop.
    """
    check_law(flags)
    parts = chunks if near.shape[0] >= PARALLEL_WALL_ATOMS else 1
    if parts > 1:
        _wall_parts(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit, f, torque, hist, flags,
                    mat, char_vel, wall_type, dt, update_history, radius_add, close, near, parts)
    else:
        _wall_atoms(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit, f, torque, hist, flags,
                    mat, char_vel, wall_type, dt, update_history, radius_add, close, near)


@njit(cache=True, parallel=True)
def _wall_parts(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit, f, torque, hist, flags, mat,
                char_vel, wall_type, dt, update_history, radius_add, close, near, parts):
    for c in prange(parts):
        lo, hi = chunk_bounds(near.shape[0], parts, c)
        _wall_atoms(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit, f, torque, hist, flags,
                    mat, char_vel, wall_type, dt, update_history, radius_add, close, near[lo:hi])


@njit(cache=True, error_model="numpy")
def wall_primitive_rows(lo, hi, kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit, f, torque,
                        hist, flags, mat, char_vel, wall_type, dt, update_history, radius_add, close, near):
    """The forces of ``wall_primitive_compute`` on the atoms of ``near`` (ascending, as
    ``near_atoms`` lists them) from lo to hi-1, on one thread."""
    a = np.searchsorted(near, lo)
    b = np.searchsorted(near, hi)
    _wall_atoms(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit, f, torque, hist, flags, mat,
                char_vel, wall_type, dt, update_history, radius_add, close, near[a:b])


# a call of its own per wall and part of the atoms (not inlined): the reference counts a call
# takes on its arrays cost less than numba's copying this loop, the contact law included, into
# every caller when it compiles them
@njit(cache=True, error_model="numpy")
def _wall_atoms(kind, axis, param, x, v, omega, radius, rmass, atype, mask, groupbit, f, torque, hist, flags, mat,
                char_vel, wall_type, dt, update_history, radius_add, close, near):
    mc = radius_add.shape[0] > 0
    shear = hist[:, MC_SHEAR:] if mc else hist[:, 0:]
    for i in near:
        if (mask[i] & groupbit) == 0:
            continue
        radi = radius[i] + radius_add[i] if mc else radius[i]
        if kind == PLANE:
            gap, ddx, ddy, ddz = resolve_plane(axis, param[0], x[i, axis], radi)
        else:
            gap, ddx, ddy, ddz = resolve_cylinder(axis, param, x, i, radi)
        if gap > 0.0:
            if gap < radius[i] * close[0] + close[1]:
                for d in range(shear.shape[1]):
                    shear[i, d] = 0.0
                if mc and update_history:
                    record_close_wall(hist, i, ddx, ddy, ddz, radi)
            else:
                for d in range(hist.shape[1]):
                    hist[i, d] = 0.0
            continue
        s0, s1, s2 = load_shear(shear, i)
        Fx, Fy, Fz, t1, t2, t3, _a, _b, _c, Fn, s0, s1, s2 = wall_contact(
            contact_law(flags, mat, atype[i], wall_type), char_vel, radi, -gap, -ddx, -ddy, -ddz,
            v[i, 0], v[i, 1], v[i, 2], omega[i, 0], omega[i, 1], omega[i, 2], rmass[i], s0, s1, s2, dt,
            update_history)
        if update_history:
            store_shear(shear, i, s0, s1, s2)
        f[i, 0] += Fx
        f[i, 1] += Fy
        f[i, 2] += Fz
        torque[i, 0] += t1
        torque[i, 1] += t2
        torque[i, 2] += t3
        if mc and update_history:
            rinv = 1.0 / (radi + gap)
            record_wall_contact(hist, i, ddx, ddy, ddz,
                                abs(Fx * (-ddx * rinv) + Fy * (-ddy * rinv) + Fz * (-ddz * rinv)))
