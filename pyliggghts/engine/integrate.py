"""Velocity-Verlet integration of spheres (fix nve/sphere) and body forces (fix gravity).

Every atom is independent here, so large systems spread the atoms over the threads (the same
bits with any number of threads); below ``PARALLEL_MIN_ATOMS`` a thread start costs more than
the loop.
"""

from numba import njit, prange

INERTIA = 0.4  # moment of inertia of a solid sphere in units of m r^2
PARALLEL_MIN_ATOMS = 8192


@njit(cache=True, inline="always")
def _kick_v(i, v, f, rmass, dtf):
    dtfm = dtf / rmass[i]
    v[i, 0] += dtfm * f[i, 0]
    v[i, 1] += dtfm * f[i, 1]
    v[i, 2] += dtfm * f[i, 2]


@njit(cache=True, inline="always")
def _kick_omega(i, omega, torque, radius, rmass, dtfrotate):
    dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i])
    omega[i, 0] += dtirotate * torque[i, 0]
    omega[i, 1] += dtirotate * torque[i, 1]
    omega[i, 2] += dtirotate * torque[i, 2]


@njit(cache=True, inline="always")
def _initial_one(i, x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf, dtfrotate):
    if mask[i] & groupbit:
        _kick_v(i, v, f, rmass, dtf)
        x[i, 0] += dtv * v[i, 0]
        x[i, 1] += dtv * v[i, 1]
        x[i, 2] += dtv * v[i, 2]
        _kick_omega(i, omega, torque, radius, rmass, dtfrotate)


@njit(cache=True, inline="always")
def _final_one(i, v, omega, f, torque, radius, rmass, mask, groupbit, dtf, dtfrotate):
    if mask[i] & groupbit:
        _kick_v(i, v, f, rmass, dtf)
        _kick_omega(i, omega, torque, radius, rmass, dtfrotate)


@njit(cache=True, parallel=True)
def nve_sphere_initial(x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf):
    dtfrotate = dtf / INERTIA
    n = x.shape[0]
    if n >= PARALLEL_MIN_ATOMS:
        for i in prange(n):
            _initial_one(i, x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf, dtfrotate)
    else:
        for i in range(n):
            _initial_one(i, x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf, dtfrotate)


@njit(cache=True, parallel=True)
def nve_sphere_final(v, omega, f, torque, radius, rmass, mask, groupbit, dtf):
    dtfrotate = dtf / INERTIA
    n = v.shape[0]
    if n >= PARALLEL_MIN_ATOMS:
        for i in prange(n):
            _final_one(i, v, omega, f, torque, radius, rmass, mask, groupbit, dtf, dtfrotate)
    else:
        for i in range(n):
            _final_one(i, v, omega, f, torque, radius, rmass, mask, groupbit, dtf, dtfrotate)


@njit(cache=True, inline="always")
def _gravity_one(i, f, rmass, mask, groupbit, xacc, yacc, zacc):
    if mask[i] & groupbit:
        massone = rmass[i]
        f[i, 0] += massone * xacc
        f[i, 1] += massone * yacc
        f[i, 2] += massone * zacc


@njit(cache=True, parallel=True)
def add_gravity(f, rmass, mask, groupbit, xacc, yacc, zacc):
    n = f.shape[0]
    if n >= PARALLEL_MIN_ATOMS:
        for i in prange(n):
            _gravity_one(i, f, rmass, mask, groupbit, xacc, yacc, zacc)
    else:
        for i in range(n):
            _gravity_one(i, f, rmass, mask, groupbit, xacc, yacc, zacc)


@njit(cache=True, parallel=True)
def clear_forces(f, torque):
    n = f.shape[0]
    if n >= PARALLEL_MIN_ATOMS:
        for i in prange(n):
            for d in range(3):
                f[i, d] = 0.0
                torque[i, d] = 0.0
    else:
        f[:, :] = 0.0
        torque[:, :] = 0.0
