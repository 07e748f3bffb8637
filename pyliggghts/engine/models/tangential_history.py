"""Tangential model ``history``: an elastic spring on the accumulated tangential displacement
(the contact's ``shear`` history), capped by Coulomb friction, with viscous damping while sticking."""

import math

from numba import njit


@njit(cache=True, inline="always")
def tangential_history(shear, m, vtr1, vtr2, vtr3, enx, eny, enz, kt, gammat, xmu, Fn, dt, update_history):
    """Tangential force on i for history row ``shear[m]``; updates the row when ``update_history``.

    The displacement is rotated into the current tangent plane each step (the normal component is
    dropped), and rescaled to the Coulomb limit when sliding so that sticking resumes smoothly.
    """
    if update_history:
        shear[m, 0] += vtr1 * dt
        shear[m, 1] += vtr2 * dt
        shear[m, 2] += vtr3 * dt
        rsht = shear[m, 0] * enx + shear[m, 1] * eny + shear[m, 2] * enz
        shear[m, 0] -= rsht * enx
        shear[m, 1] -= rsht * eny
        shear[m, 2] -= rsht * enz
    shrmag = math.sqrt(shear[m, 0] * shear[m, 0] + shear[m, 1] * shear[m, 1] + shear[m, 2] * shear[m, 2])
    Ft1 = -(kt * shear[m, 0])
    Ft2 = -(kt * shear[m, 1])
    Ft3 = -(kt * shear[m, 2])
    Ft_shear = kt * shrmag
    Ft_friction = xmu * abs(Fn)
    if Ft_shear > Ft_friction:
        if shrmag != 0.0:
            ratio = Ft_friction / Ft_shear
            Ft1 *= ratio
            Ft2 *= ratio
            Ft3 *= ratio
            if update_history:
                shear[m, 0] = -Ft1 / kt
                shear[m, 1] = -Ft2 / kt
                shear[m, 2] = -Ft3 / kt
        else:
            Ft1 = 0.0
            Ft2 = 0.0
            Ft3 = 0.0
    else:
        Ft1 -= gammat * vtr1
        Ft2 -= gammat * vtr2
        Ft3 -= gammat * vtr3
    return Ft1, Ft2, Ft3
