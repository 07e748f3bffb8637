"""The seam between two steps of the compiled loop as one pass over the atoms.

Between outputs, the end of step k (fix nve/sphere's final_integrate, the check for non-finite
numbers) and the start of step k+1 (initial_integrate, the neighbour list's displacement check,
the force clear) touch the same per-atom rows one after another.  A large system's rows do not
fit the cache (100 000 spheres: about 14 MB), so five passes read them from memory five times;
this pass reads them once.  Each atom goes through the same operations in the same order as in
the separate passes (which the Python step, the steps next to an output and decks with more than
one integrator still use): the same bits, which tests/test_fastloop.py holds it to.
"""

import numpy as np
from numba import njit, prange

from .integrate import INERTIA
from .threads import chunk_bounds


@njit(cache=True)
def _seam_rows(lo, hi, x, v, omega, f, torque, radius, rmass, mask, groupbit, dt, xhold, check):
    """Atoms lo..hi-1; returns (the first atom whose step k ended non-finite, or -1; the largest
    squared displacement since ``xhold``, inf without ``check``).  An atom found non-finite stops the pass there (a
    non-finite number stays one through the kicks, so the error still finds it; the atoms after it
    stay at the end of step k)."""
    dtf = 0.5 * dt
    dtfrotate = dtf / INERTIA
    far = 0.0 if check else np.inf
    for i in range(lo, hi):
        # inf * 0 and NaN * 0 are NaN, every finite number times 0 is 0: no overflow, no branch
        s = 0.0
        for d in range(3):
            s += x[i, d] * 0.0 + v[i, d] * 0.0 + f[i, d] * 0.0
        if mask[i] & groupbit:
            # the same half kicks as nve_sphere_final then nve_sphere_initial, in that order
            dtfm = dtf / rmass[i]
            dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i])
            for d in range(3):
                fd = f[i, d]
                vd = v[i, d] + dtfm * fd
                s += vd * 0.0  # the velocity at the end of step k
                vd = vd + dtfm * fd
                v[i, d] = vd
                x[i, d] = x[i, d] + dt * vd
                td = torque[i, d]
                omega[i, d] = (omega[i, d] + dtirotate * td) + dtirotate * td
        if s != s:
            return i, far
        if check:
            dx = x[i, 0] - xhold[i, 0]
            dy = x[i, 1] - xhold[i, 1]
            dz = x[i, 2] - xhold[i, 2]
            far = max(far, dx * dx + dy * dy + dz * dz)
        for d in range(3):
            f[i, d] = 0.0
            torque[i, d] = 0.0
    return -1, far


@njit(cache=True, parallel=True)
def _seam_chunks(x, v, omega, f, torque, radius, rmass, mask, groupbit, dt, xhold, check, chunks):
    bad = np.full(chunks, -1, np.int64)
    far = np.zeros(chunks)
    for c in prange(chunks):
        lo, hi = chunk_bounds(x.shape[0], chunks, c)
        bad[c], far[c] = _seam_rows(lo, hi, x, v, omega, f, torque, radius, rmass, mask, groupbit, dt,
                                      xhold, check)
    first = -1
    for c in range(chunks):
        if bad[c] >= 0:
            first = bad[c]
            break
    return first, far.max()


@njit(cache=True)
def final_then_initial(x, v, omega, f, torque, radius, rmass, mask, groupbit, dt, xhold, check, chunks):
    """final_integrate of the one fix nve/sphere (of group ``groupbit``), the non-finite check,
    its initial_integrate, the displacement check (with ``check``) and the force clear, atom by
    atom.  Returns (first non-finite atom or -1, the largest squared displacement since ``xhold``:
    inf without ``check``)."""
    if chunks > 1:
        return _seam_chunks(x, v, omega, f, torque, radius, rmass, mask, groupbit, dt, xhold, check, chunks)
    return _seam_rows(0, x.shape[0], x, v, omega, f, torque, radius, rmass, mask, groupbit, dt, xhold, check)
