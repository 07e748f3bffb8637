"""Mixing of per-type material properties into per-type-pair contact parameters (LIGGGHTS'
property registry): effective Young's and shear moduli, damping from restitution, friction."""

import math

import numpy as np

from ..errors import DeckError
from .models.granular_model import BETAEFF, FRICTION, GEFF, N_MAT, REST_LOG, YEFF


def require(sim, name, caller):
    fix = sim.property_global(name)
    if fix is None:
        raise DeckError(f"Could not locate a fix/property storing value(s) for {name} as requested by {caller}.")
    return fix


def youngs_modulus(sim, ntypes, caller):
    Y = require(sim, "youngsModulus", caller).per_type(ntypes, caller)
    if np.any(Y[1:] <= 0.0):
        # LIGGGHTS lets 0 through with soft_particles and then divides by it
        raise DeckError("youngsModulus > 0 required")
    if sim.units == "si" and not sim.soft_particles and np.any(Y[1:] < 5e6):
        raise DeckError("youngsModulus >= 5e6 required for SI units (use command 'soft_particles yes' to override)")
    if sim.units == "si" and not sim.hard_particles and np.any(Y[1:] > 1e9):
        raise DeckError("youngsModulus <= 1e9 required for SI units (use command 'hard_particles yes' to override)")
    return Y


def poissons_ratio(sim, ntypes, caller):
    nu = require(sim, "poissonsRatio", caller).per_type(ntypes, caller)
    if np.any(nu[1:] < 0.0) or np.any(nu[1:] > 0.5):
        raise DeckError("0 <= poissonsRatio <= 0.5 required")
    return nu


def mix(sim, ntypes, normal, tangential, caller):
    """The table ``mat[slot, itype, jtype]`` for the sub-models in use."""
    mat = np.zeros((N_MAT, ntypes + 1, ntypes + 1))
    Y = youngs_modulus(sim, ntypes, caller)
    nu = poissons_ratio(sim, ntypes, caller)
    e = require(sim, "coefficientRestitution", caller).per_type_pair(ntypes, caller)
    for i in range(1, ntypes + 1):
        for j in range(1, ntypes + 1):
            cor = e[i, j]
            if cor <= 0.05 or cor > 1:
                raise DeckError("0.05 < coefficientRestitution <= 1 required")
            mat[YEFF, i, j] = 1.0 / ((1.0 - nu[i] ** 2) / Y[i] + (1.0 - nu[j] ** 2) / Y[j])
            mat[GEFF, i, j] = 1.0 / (2.0 * (2.0 - nu[i]) * (1.0 + nu[i]) / Y[i]
                                     + 2.0 * (2.0 - nu[j]) * (1.0 + nu[j]) / Y[j])
            log_e = math.log(cor)
            mat[REST_LOG, i, j] = log_e
            mat[BETAEFF, i, j] = log_e / math.sqrt(log_e ** 2 + math.pi ** 2)
    if tangential != "off":
        mat[FRICTION] = require(sim, "coefficientFriction", caller).per_type_pair(ntypes, caller)
    return mat


def characteristic_velocity(sim, caller):
    fix = require(sim, "characteristicVelocity", caller)
    v = fix.scalar()
    if sim.units == "si" and v < 1e-2:
        raise DeckError("characteristicVelocity >= 1e-2 required for SI units")
    return v
