"""Velocity-Verlet integration of spheres (fix nve/sphere) and body forces (fix gravity).

Each atom is updated on its own, so with ``chunks`` > 1 the atoms are cut into that many
contiguous parts spread over the threads (``threads.atom_chunks``): the same bits either way.
"""

from numba import njit, prange

from .threads import chunk_bounds

INERTIA = 0.4  # moment of inertia of a solid sphere in units of m r^2


@njit(cache=True)
def _initial_rows(lo, hi, x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf):
    dtfrotate = dtf / INERTIA
    for i in range(lo, hi):
        if mask[i] & groupbit:
            dtfm = dtf / rmass[i]
            v[i, 0] += dtfm * f[i, 0]
            v[i, 1] += dtfm * f[i, 1]
            v[i, 2] += dtfm * f[i, 2]
            x[i, 0] += dtv * v[i, 0]
            x[i, 1] += dtv * v[i, 1]
            x[i, 2] += dtv * v[i, 2]
            dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i])
            omega[i, 0] += dtirotate * torque[i, 0]
            omega[i, 1] += dtirotate * torque[i, 1]
            omega[i, 2] += dtirotate * torque[i, 2]


@njit(cache=True, parallel=True)
def _initial_chunks(chunks, x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf):
    for c in prange(chunks):
        lo, hi = chunk_bounds(x.shape[0], chunks, c)
        _initial_rows(lo, hi, x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf)


@njit(cache=True)
def nve_sphere_initial(x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf, chunks=1):
    if chunks > 1:
        _initial_chunks(chunks, x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf)
    else:
        _initial_rows(0, x.shape[0], x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf)


@njit(cache=True)
def _final_rows(lo, hi, v, omega, f, torque, radius, rmass, mask, groupbit, dtf):
    dtfrotate = dtf / INERTIA
    for i in range(lo, hi):
        if mask[i] & groupbit:
            dtfm = dtf / rmass[i]
            v[i, 0] += dtfm * f[i, 0]
            v[i, 1] += dtfm * f[i, 1]
            v[i, 2] += dtfm * f[i, 2]
            dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i])
            omega[i, 0] += dtirotate * torque[i, 0]
            omega[i, 1] += dtirotate * torque[i, 1]
            omega[i, 2] += dtirotate * torque[i, 2]


@njit(cache=True, parallel=True)
def _final_chunks(chunks, v, omega, f, torque, radius, rmass, mask, groupbit, dtf):
    for c in prange(chunks):
        lo, hi = chunk_bounds(v.shape[0], chunks, c)
        _final_rows(lo, hi, v, omega, f, torque, radius, rmass, mask, groupbit, dtf)


@njit(cache=True)
def nve_sphere_final(v, omega, f, torque, radius, rmass, mask, groupbit, dtf, chunks=1):
    if chunks > 1:
        _final_chunks(chunks, v, omega, f, torque, radius, rmass, mask, groupbit, dtf)
    else:
        _final_rows(0, v.shape[0], v, omega, f, torque, radius, rmass, mask, groupbit, dtf)


@njit(cache=True)
def gravity_rows(lo, hi, f, rmass, mask, groupbit, xacc, yacc, zacc):
    """fix gravity's post_force on atoms lo..hi-1."""
    for i in range(lo, hi):
        if mask[i] & groupbit:
            massone = rmass[i]
            f[i, 0] += massone * xacc
            f[i, 1] += massone * yacc
            f[i, 2] += massone * zacc


@njit(cache=True, parallel=True)
def _clear_chunks(chunks, f, torque):
    for c in prange(chunks):
        lo, hi = chunk_bounds(f.shape[0], chunks, c)
        f[lo:hi, :] = 0.0
        torque[lo:hi, :] = 0.0


@njit(cache=True)
def clear_forces(f, torque, chunks=1):
    """The force and torque of every atom set to zero (LIGGGHTS' force_clear)."""
    if chunks > 1:
        _clear_chunks(chunks, f, torque)
    else:
        f[:, :] = 0.0
        torque[:, :] = 0.0
