"""Tangential model ``history``: an elastic spring on the accumulated tangential displacement
(the contact's ``shear`` history), capped by Coulomb friction, with viscous damping while sticking."""

import math

from numba import njit

from .entry import SubModel, unsupported


@njit(cache=True, inline="always")
def tangential_history(s0, s1, s2, vtr1, vtr2, vtr3, enx, eny, enz, kt, gammat, xmu, Fn, dt, update_history):
    """Tangential force on i for the shear history (s0, s1, s2); returns (Ft1, Ft2, Ft3) and the
    history to keep (the same values unless ``update_history``).

    The displacement is rotated into the current tangent plane each step (the normal component is
    dropped), and rescaled to the Coulomb limit when sliding so that sticking resumes smoothly.
    Numbers in and out, no arrays: an array handed to an inlined function costs numba a reference
    count taken and dropped around each contact.
    """
    if update_history:
        s0 += vtr1 * dt
        s1 += vtr2 * dt
        s2 += vtr3 * dt
        rsht = s0 * enx + s1 * eny + s2 * enz
        s0 -= rsht * enx
        s1 -= rsht * eny
        s2 -= rsht * enz
    shrmag = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    Ft1 = -(kt * s0)
    Ft2 = -(kt * s1)
    Ft3 = -(kt * s2)
    Ft_shear = kt * shrmag
    Ft_friction = xmu * abs(Fn)
    if Ft_shear > Ft_friction:
        if shrmag != 0.0:
            ratio = Ft_friction / Ft_shear
            Ft1 *= ratio
            Ft2 *= ratio
            Ft3 *= ratio
            if update_history:
                s0 = -Ft1 / kt
                s1 = -Ft2 / kt
                s2 = -Ft3 / kt
        else:
            Ft1 = 0.0
            Ft2 = 0.0
            Ft3 = 0.0
    else:
        Ft1 -= gammat * vtr1
        Ft2 -= gammat * vtr2
        Ft3 -= gammat * vtr3
    return Ft1, Ft2, Ft3, s0, s1, s2


# the history it keeps per contact: the tangential displacement (shearx, sheary, shearz)
SHEAR_VALUES = 3

ENTRY = SubModel(
    "tangential", "history", 0,
    properties=("coefficientFriction",),
    parameters=("coeffFrict",),
    settings=unsupported("heating_tangential_history", "heating_tracking", "computeElasticPotential",
                         "computeDissipatedEnergy"),
    history=SHEAR_VALUES,
    kernel=tangential_history,
)
