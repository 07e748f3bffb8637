"""Mixing of per-type material properties into per-type-pair contact parameters (LIGGGHTS'
property registry): effective Young's and shear moduli, damping from restitution, friction.

What is read and mixed follows the contact's sub-models (``models/table.py``): each entry names
the ``fix property/global`` values it needs (``properties``, loaded in its order and checked
here, with its name in the messages) and the mixed rows it reads (``parameters``, the rows of
``mat[row, itype, jtype]``, ``models.table.MIXED``).  A row no sub-model of the contact reads
stays zero.
"""

import math

import numpy as np

from ..errors import DeckError
from .models.entry import SLOTS
from .models.table import MIXED, N_MAT, ROW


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


def restitution(sim, ntypes, caller):
    e = require(sim, "coefficientRestitution", caller).per_type_pair(ntypes, caller)
    for i in range(1, ntypes + 1):
        for j in range(1, ntypes + 1):
            if e[i, j] <= 0.05 or e[i, j] > 1:
                raise DeckError("0.05 < coefficientRestitution <= 1 required")
    return e


def friction(sim, ntypes, caller):
    return require(sim, "coefficientFriction", caller).per_type_pair(ntypes, caller)


def characteristic_velocity(sim, ntypes, caller):
    v = require(sim, "characteristicVelocity", caller).scalar()
    if sim.units == "si" and v < 1e-2:
        raise DeckError("characteristicVelocity >= 1e-2 required for SI units")
    return v


# the fix property/global values a sub-model may name, and how each is read and checked
PROPERTIES = {
    "youngsModulus": youngs_modulus,
    "poissonsRatio": poissons_ratio,
    "coefficientRestitution": restitution,
    "coefficientFriction": friction,
    "characteristicVelocity": characteristic_velocity,
}


def _pairs(ntypes, value):
    out = np.zeros((ntypes + 1, ntypes + 1))
    for i in range(1, ntypes + 1):
        for j in range(1, ntypes + 1):
            out[i, j] = value(i, j)
    return out


def _yeff(p, n):
    Y, nu = p["youngsModulus"], p["poissonsRatio"]
    return _pairs(n, lambda i, j: 1.0 / ((1.0 - nu[i] ** 2) / Y[i] + (1.0 - nu[j] ** 2) / Y[j]))


def _geff(p, n):
    Y, nu = p["youngsModulus"], p["poissonsRatio"]
    return _pairs(n, lambda i, j: 1.0 / (2.0 * (2.0 - nu[i]) * (1.0 + nu[i]) / Y[i]
                                         + 2.0 * (2.0 - nu[j]) * (1.0 + nu[j]) / Y[j]))


def _betaeff(p, n):
    e = p["coefficientRestitution"]

    def beta(i, j):
        log_e = math.log(e[i, j])
        return log_e / math.sqrt(log_e ** 2 + math.pi ** 2)

    return _pairs(n, beta)


def _rest_log(p, n):
    e = p["coefficientRestitution"]
    return _pairs(n, lambda i, j: math.log(e[i, j]))


# how each mixed row of ``MIXED`` is made from the properties: (p: name -> values, ntypes) -> array
MIXING = {
    "Yeff": _yeff,
    "Geff": _geff,
    "betaeff": _betaeff,
    "coeffFrict": lambda p, n: p["coefficientFriction"],
    "coeffRestLog": _rest_log,
}
# the global values a sub-model may read (``SubModel.scalars``), from the properties
SCALARS = {"charVel": "characteristicVelocity"}

if set(MIXING) != set(MIXED):
    raise RuntimeError("materials.MIXING and models.table.MIXED name different rows")


def mix(sim, model):
    """The mixed table ``mat[row, itype, jtype]`` and the characteristic velocity (0 where no
    sub-model reads one) of the contact ``model`` (a ``GranularModel``)."""
    ntypes = sim.ntypes
    props = {}
    for slot in SLOTS:
        e = model.entries[slot]
        for name in e.properties:
            if name not in props:
                props[name] = PROPERTIES[name](sim, ntypes, e.caller)
    mat = np.zeros((N_MAT, ntypes + 1, ntypes + 1))
    scalars = {}
    for slot in SLOTS:
        e = model.entries[slot]
        for name in e.parameters:
            mat[ROW[name]] = MIXING[name](props, ntypes)
        for name in e.scalars:
            scalars[name] = props[SCALARS[name]]
    return mat, scalars.get("charVel", 0.0)
