"""Atoms held on a straight line until their release step (LIGGGHTS' fix insert/stream).

fix insert/stream creates its atoms behind the insertion face, inside the face's extrusion, and
lets them travel towards the face at the stream's normal velocity, untouched by forces, until the
step at which they reach it (the release step).  Each such atom has a row of release data (fix
property/atom ``release_fix_insert_stream`` in LIGGGHTS):

    0..2   the position at insertion          3  the insertion step    4  the release step
    5..7   the velocity it travels with        8..10  its velocity from the release on
    11..13 its angular velocity from the release on

A row whose insertion step is 0 belongs to an atom the stream did not insert (or a row of no atom).
At the end of every step (LIGGGHTS' end_of_step) the atom is put where that velocity has taken it
since the insertion, with no force, no torque and no spin; at its release step it gets its own
velocity and angular velocity, and from the next step on it moves freely.
"""

import numpy as np
from numba import njit

RELEASE_WIDTH = 14
# LIGGGHTS' FIX_INSERT_STREAM_TINY: added before a step number stored as a double is truncated
TINY = 1e-14


@njit(cache=True)
def release_end_of_step(step, dt, x, v, omega, f, torque, mask, groupbit, data):
    """end_of_step of the stream for every atom of group ``groupbit`` that has a row in ``data``."""
    n = min(x.shape[0], data.shape[0])
    for i in range(n):
        if not mask[i] & groupbit:
            continue
        if data[i, 3] == 0.0:
            continue
        i_step = int(data[i, 3] + TINY)
        r_step = int(data[i, 4] + TINY)
        if step > r_step:
            continue
        elapsed = (step - i_step) * dt
        for d in range(3):
            x[i, d] = data[i, d] + data[i, 5 + d] * elapsed
            f[i, d] = 0.0
            torque[i, d] = 0.0
        if step == r_step:
            for d in range(3):
                v[i, d] = data[i, 8 + d]
                omega[i, d] = data[i, 11 + d]
        else:
            for d in range(3):
                v[i, d] = data[i, 5 + d]
                omega[i, d] = 0.0


def no_release():
    """The release bundle of a deck without a stream: no rows."""
    return (np.int64(0), np.zeros((0, RELEASE_WIDTH)))
