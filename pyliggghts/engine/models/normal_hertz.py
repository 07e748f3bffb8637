"""Normal model ``hertz``: Hertz-Mindlin stiffness with damping from the coefficient of restitution."""

import math

from numba import njit

from .entry import Setting, SubModel, unsupported

SQRT_FIVE_OVER_SIX = 0.91287092917527685576161630466800355658790782499663875


@njit(cache=True, inline="always")
def hertz(Yeff, Geff, betaeff, reff, meff, deltan, vn, tangential_damping):
    """Return (Fn, kt, gammat) for one contact.

    Sn and St are the normal and tangential contact stiffnesses of Mindlin's solution; the
    damping coefficients make a binary collision rebound with the deck's restitution.
    """
    sqrtval = math.sqrt(reff * deltan)
    Sn = 2.0 * Yeff * sqrtval
    St = 8.0 * Geff * sqrtval
    kn = 4.0 / 3.0 * Yeff * sqrtval
    kt = St
    gamman = -2.0 * SQRT_FIVE_OVER_SIX * betaeff * math.sqrt(Sn * meff)
    gammat = -2.0 * SQRT_FIVE_OVER_SIX * betaeff * math.sqrt(St * meff) if tangential_damping else 0.0
    Fn = -gamman * vn + kn * deltan
    return Fn, kt, gammat


ENTRY = SubModel(
    "normal", "hertz", 0,
    properties=("youngsModulus", "poissonsRatio", "coefficientRestitution"),
    parameters=("Yeff", "Geff", "betaeff"),
    settings=(Setting("tangential_damping", True), Setting("limitForce"),
              *unsupported("heating_normal_hertz", "heating_tracking", "computeElasticPotential",
                           "computeDissipatedEnergy", "disableNormalWhenBonded")),
    kernel=hertz,
)
