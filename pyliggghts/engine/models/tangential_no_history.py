"""Tangential model ``no_history``: viscous tangential damping capped by Coulomb friction."""

import math

from numba import njit

from .entry import SubModel, unsupported


@njit(cache=True, inline="always")
def tangential_no_history(vtr1, vtr2, vtr3, gammat, xmu, Fn):
    vrel = math.sqrt(vtr1 * vtr1 + vtr2 * vtr2 + vtr3 * vtr3)
    Ft_friction = xmu * abs(Fn)
    gamma = Ft_friction / vrel if Ft_friction < gammat * vrel else gammat
    return -gamma * vtr1, -gamma * vtr2, -gamma * vtr3


ENTRY = SubModel(
    "tangential", "no_history", 1,
    properties=("coefficientFriction",),
    parameters=("coeffFrict",),
    settings=unsupported("disableTangentialWhenBonded", "computeDissipatedEnergy"),
    kernel=tangential_no_history,
)
