"""The fixes whose forces the compiled loop adds after the pair forces (post_force), in deck order.

``ops`` lists them as rows (kind, index): fix gravity (row ``index`` of ``grav``: group bit and
acceleration), fix wall/gran primitive (wall ``index`` of the primitive-wall arrays) and the one
mesh wall.  Gravity and a primitive wall act on each atom alone, from that atom's own rows, so a
run of them in the deck is taken as one parallel region over the atoms (``post_force``): each
part of the atoms goes through the fixes one after the other, every atom gets their forces in deck
order, and the bits are those of one whole-array pass per fix.  A parallel region takes a few
microseconds to start and join; five walls and gravity entered six a step.
"""

import numpy as np
from numba import njit, prange

from .integrate import gravity_rows
from .threads import chunk_bounds
from .wall_primitive import wall_primitive_rows

OP_GRAVITY, OP_PRIMITIVE, OP_MESH = 0, 1, 2


@njit(cache=True)
def by_atoms_until(ops, k):
    """The end of the run of gravity and primitive-wall rows of ``ops`` that starts at row k."""
    while k < ops.shape[0] and ops[k, 0] != OP_MESH:
        k += 1
    return k


@njit(cache=True, error_model="numpy", inline="always")
def post_force_rows(lo, hi, ops, grav, kind, axis, param, wall_type, groupbit, flags, mat, hist, near_ptr, near,
                    radius_add, close, char_vel, x, v, omega, f, torque, radius, rmass, atype, mask, dt):
    """The forces of the fixes ``ops`` (gravity and primitive walls only) on atoms lo..hi-1, fix
    after fix; wall w's near atoms are near[near_ptr[w]:near_ptr[w + 1]], ascending."""
    for k in range(ops.shape[0]):
        w = ops[k, 1]
        if ops[k, 0] == OP_GRAVITY:
            gravity_rows(lo, hi, f, rmass, mask, np.int64(grav[w, 0]), grav[w, 1], grav[w, 2], grav[w, 3])
        elif ops[k, 0] == OP_PRIMITIVE:
            wall_primitive_rows(lo, hi, kind[w], axis[w], param[w], x, v, omega, radius, rmass, atype, mask,
                                groupbit[w], f, torque, hist[w], flags[w], mat[w], char_vel, wall_type[w], dt, True,
                                radius_add[w], close, near[near_ptr[w]:near_ptr[w + 1]])


@njit(cache=True, parallel=True, error_model="numpy")
def _post_force_chunks(ops, grav, kind, axis, param, wall_type, groupbit, flags, mat, hist, near_ptr, near,
                       radius_add, close, char_vel, x, v, omega, f, torque, radius, rmass, atype, mask, dt, chunks):
    for c in prange(chunks):
        lo, hi = chunk_bounds(x.shape[0], chunks, c)
        post_force_rows(lo, hi, ops, grav, kind, axis, param, wall_type, groupbit, flags, mat, hist, near_ptr, near,
                        radius_add, close, char_vel, x, v, omega, f, torque, radius, rmass, atype, mask, dt)


@njit(cache=True, error_model="numpy")
def post_force(ops, grav, kind, axis, param, wall_type, groupbit, flags, mat, hist, near_ptr, near, radius_add,
               close, char_vel, x, v, omega, f, torque, radius, rmass, atype, mask, dt, chunks):
    """The forces of the fixes ``ops`` (a run of gravity and primitive-wall rows) on all atoms, cut
    into ``chunks`` parts of the atoms on the threads (one loop per fix with ``chunks`` 1)."""
    if chunks > 1:
        _post_force_chunks(ops, grav, kind, axis, param, wall_type, groupbit, flags, mat, hist, near_ptr, near,
                           radius_add, close, char_vel, x, v, omega, f, torque, radius, rmass, atype, mask, dt, chunks)
    else:
        post_force_rows(0, x.shape[0], ops, grav, kind, axis, param, wall_type, groupbit, flags, mat, hist, near_ptr,
                        near, radius_add, close, char_vel, x, v, omega, f, torque, radius, rmass, atype, mask, dt)
