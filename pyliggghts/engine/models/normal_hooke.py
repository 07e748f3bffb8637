"""Normal model ``hooke``: linear spring whose stiffness follows from a characteristic velocity."""

import math

from numba import njit

from .entry import Setting, SubModel, unsupported


@njit(cache=True, inline="always")
def hooke(Yeff, coeff_rest_log, char_vel, reff, meff, deltan, vn, tangential_damping, kt_to_kn):
    """Return (Fn, kt, gammat): the spring stiffness is the Hertz stiffness at the overlap that a
    collision at ``characteristicVelocity`` would reach, so both laws agree at that velocity."""
    sqrtval = math.sqrt(reff)
    kn = 16.0 / 15.0 * sqrtval * Yeff * (15.0 * meff * char_vel * char_vel / (16.0 * sqrtval * Yeff)) ** 0.2
    kt = kn * 0.285714286 if kt_to_kn else kn
    lsq = coeff_rest_log * coeff_rest_log
    gamman = math.sqrt(4.0 * meff * kn * lsq / (lsq + math.pi * math.pi))
    gammat = gamman if tangential_damping else 0.0
    Fn = -gamman * vn + kn * deltan
    return Fn, kt, gammat


ENTRY = SubModel(
    "normal", "hooke", 1,
    # (LIGGGHTS asks for the characteristic velocity before the restitution)
    properties=("youngsModulus", "poissonsRatio", "characteristicVelocity", "coefficientRestitution"),
    parameters=("Yeff", "coeffRestLog"),
    scalars=("charVel",),
    settings=(Setting("tangential_damping", True), Setting("limitForce"), Setting("ktToKnUser"),
              *unsupported("viscous", "heating_normal_hooke", "heating_tracking", "computeElasticPotential",
                           "computeDissipatedEnergy", "disableNormalWhenBonded")),
    kernel=hooke,
)
