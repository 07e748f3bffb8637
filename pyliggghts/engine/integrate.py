"""Velocity-Verlet integration of spheres (fix nve/sphere) and body forces (fix gravity)."""

from numba import njit

INERTIA = 0.4  # moment of inertia of a solid sphere in units of m r^2


@njit(cache=True)
def nve_sphere_initial(x, v, omega, f, torque, radius, rmass, mask, groupbit, dtv, dtf):
    dtfrotate = dtf / INERTIA
    for i in range(x.shape[0]):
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


@njit(cache=True)
def nve_sphere_final(v, omega, f, torque, radius, rmass, mask, groupbit, dtf):
    dtfrotate = dtf / INERTIA
    for i in range(v.shape[0]):
        if mask[i] & groupbit:
            dtfm = dtf / rmass[i]
            v[i, 0] += dtfm * f[i, 0]
            v[i, 1] += dtfm * f[i, 1]
            v[i, 2] += dtfm * f[i, 2]
            dtirotate = dtfrotate / (radius[i] * radius[i] * rmass[i])
            omega[i, 0] += dtirotate * torque[i, 0]
            omega[i, 1] += dtirotate * torque[i, 1]
            omega[i, 2] += dtirotate * torque[i, 2]


@njit(cache=True)
def add_gravity(f, rmass, mask, groupbit, xacc, yacc, zacc):
    for i in range(f.shape[0]):
        if mask[i] & groupbit:
            massone = rmass[i]
            f[i, 0] += massone * xacc
            f[i, 1] += massone * yacc
            f[i, 2] += massone * zacc
