"""The set command: per-atom values of the selected atoms, keyword after keyword (LIGGGHTS'
set.cpp), each followed by its ``N settings made for <keyword>`` line.

For a granular atom, ``diameter`` changes the mass with the atom's density (when it has one) and
``density`` changes it with the atom's radius (when it is not zero); ``mass`` sets the mass alone:
their order on the line acts.  ``type/fraction`` draws, for each atom, LIGGGHTS' Park-Miller
number seeded from the seed and the atom's position (RanPark::reset(seed, coord)).
"""

import math

import numpy as np

from ..deck import numbers
from ..deck.signature import Arg, Choice, Keyword, Messages, Signature, Word
from ..errors import DeckError
from ..registry import command

ILLEGAL = "Illegal set command"
CANNOT = "Cannot set this attribute for this atom style"

# keyword -> number of values; the ones a granular atom has not (LIGGGHTS' message for each)
VALUES = {
    "type": 1, "type/fraction": 3, "x": 1, "y": 1, "z": 1, "vx": 1, "vy": 1, "vz": 1,
    "omegax": 1, "omegay": 1, "omegaz": 1, "mass": 1, "diameter": 1, "density": 1, "image": 3,
}
NOT_GRANULAR = {
    "mol": (1, CANNOT), "charge": (1, CANNOT), "shape": (3, CANNOT), "blockiness": (2, CANNOT),
    "roundness": (2, CANNOT), "aspect_ratio": (2, CANNOT), "length": (1, CANNOT), "dipole": (3, CANNOT),
    "dipole/random": (2, CANNOT), "quat": (4, CANNOT), "quat_direct": (4, CANNOT), "quat/random": (1, CANNOT),
    "theta": (1, CANNOT), "angmom": (3, CANNOT), "volume": (1, CANNOT), "inertiax": (1, CANNOT),
    "inertiay": (1, CANNOT), "inertiaz": (1, CANNOT), "bond": (1, CANNOT), "angle": (1, CANNOT),
    "dihedral": (1, CANNOT), "improper": (1, CANNOT), "meso_e": (1, CANNOT), "meso_cv": (1, CANNOT),
    "meso_rho": (1, "Cannot set meso_rho for this atom style"),
    "smd/mass/density": (1, "Cannot set smd/mass/density for this atom style"),
    "smd/contact/radius": (1, "Cannot set smd/contact/radius for this atom style"),
}

_KEYWORDS = tuple(Keyword(name, (Word(),) * n, repeat="list", doc="a value or v_name")
                  for name, n in VALUES.items()) + (
    Keyword("property/atom", Word(), rest=True, repeat="list", meta=("name", "values..."),
            doc="the values of a fix property/atom"),
    Keyword("add", Choice("yes", "no", message="Illegal 'add' option called"), repeat="list",
            doc="property/atom only"),
    Keyword("until", Word(), repeat="list", doc="property/atom only"),
) + tuple(Keyword(name, (Word(),) * n, repeat="list", doc=message) for name, (n, message) in NOT_GRANULAR.items())

SET = Signature("set", messages=Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL),
                args=(Arg("style", Choice("atom", "mol", "type", "group", "region", message=ILLEGAL)),
                      Arg("ID", Word(), doc="ids or types n, n*, *n, m*n; a group or region ID")),
                keywords=_KEYWORDS, refused=("sphkernel",))

_MAXINT = 2**31 - 1
_PARK_IA, _PARK_IM = 16807, 2147483647


def bounds(word, nmax, nmin=1):
    """LIGGGHTS' Force::bounds: ``n``, ``*``, ``*n``, ``n*``, ``m*n`` (atoi on each part)."""
    if "*" not in word:
        lo = hi = numbers.atoi(word)
    elif word == "*":
        lo, hi = nmin, nmax
    elif word.startswith("*"):
        lo, hi = nmin, numbers.atoi(word[1:])
    elif word.endswith("*"):
        lo, hi = numbers.atoi(word), nmax
    else:
        star = word.index("*")
        lo, hi = numbers.atoi(word[:star]), numbers.atoi(word[star + 1:])
    if lo < nmin or hi > nmax:
        raise DeckError("Numeric index is out of bounds")
    return lo, hi


def _selection(sim, cmd, style, ident):
    a = sim.atoms
    if style == "atom":
        lo, hi = bounds(ident, _MAXINT)
        return (a.tag >= lo) & (a.tag <= hi)
    if style == "mol":
        raise cmd.error("Cannot use set mol with no molecule IDs defined")
    if style == "type":
        lo, hi = bounds(ident, sim.ntypes)
        return (a.type >= lo) & (a.type <= hi)
    if style == "group":
        if ident not in sim.groups:
            raise cmd.error("Could not find set group ID")
        return (a.mask & sim.groups[ident]) != 0
    region = sim.regions.get(ident)
    if region is None or not hasattr(region, "match"):
        raise cmd.error("Set region ID does not exist")
    return np.asarray(region.match(a.x), dtype=bool)


def _variable(ctx, cmd, word):
    """A ``v_name`` value: set takes atom-style variables only."""
    name = word[2:]
    if name not in ctx.variables:
        raise cmd.error("Variable name for set command does not exist")
    if ctx.variables[name].style != "atom":
        raise cmd.error("Variable for set command is invalid style")
    raise cmd.error("set with an atom-style variable is not supported by pyliggghts yet")


def _number(ctx, cmd, word, integer=False):
    if word.startswith("v_"):
        _variable(ctx, cmd, word)
    return numbers.inumeric(word) if integer else numbers.numeric(word)


def park_hash_seeds(seed, x):
    """RanPark::reset(seed, coord) for every row of ``x``: the Jenkins one-at-a-time hash of the
    seed's 4 bytes and the position's 24 (as C's signed chars), 27 bits kept, 0 made 1."""
    n = len(x)
    data = np.empty((n, 28), dtype=np.int8)
    data[:, :4] = np.frombuffer(np.int32(seed).tobytes(), dtype=np.int8)
    data[:, 4:] = np.ascontiguousarray(x, dtype="<f8").view(np.int8).reshape(n, 24)
    mask = np.uint64(0xFFFFFFFF)
    h = np.zeros(n, dtype=np.uint64)
    for k in range(28):
        h = (h + (data[:, k].astype(np.int64).astype(np.uint64) & mask)) & mask
        h = (h + (h << np.uint64(10))) & mask
        h ^= h >> np.uint64(6)
    h = (h + (h << np.uint64(3))) & mask
    h ^= h >> np.uint64(11)
    h = (h + (h << np.uint64(15))) & mask
    out = (h & np.uint64(0x7FFFFFF)).astype(np.int64)
    out[out == 0] = 1
    return out


def park_advance(states, steps):
    """The Park-Miller states ``steps`` draws on (16807^steps modulo 2^31 - 1)."""
    return (states * pow(_PARK_IA, steps, _PARK_IM)) % _PARK_IM


def _set_values(sim, sel, key, values, ctx, cmd):
    """Apply one keyword to the selected atoms; the number of settings made."""
    a = sim.atoms
    idx = np.flatnonzero(sel)
    if key == "type":
        value = _number(ctx, cmd, values[0], integer=True)
        if len(idx) and (value <= 0 or value > sim.ntypes):
            raise cmd.error("Invalid value in set command")
        a.type[idx] = value
    elif key in ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"):
        value = _number(ctx, cmd, values[0])
        field = a.x if key in ("x", "y", "z") else a.v if key[0] == "v" else a.omega
        field[idx, "xyz".index(key[-1])] = value
    elif key == "mass":
        value = _number(ctx, cmd, values[0])
        if len(idx) and value <= 0.0:
            raise cmd.error("Invalid mass in set command")
        a.rmass[idx] = value
    elif key == "diameter":
        value = _number(ctx, cmd, values[0])
        if value < 0.0:
            raise cmd.error("Invalid diameter in set command")
        a.radius[idx] = 0.5 * value
        dense = idx[a.density[idx] > 0.0]
        r = a.radius[dense]
        a.rmass[dense] = 4.0 * math.pi / 3.0 * r * r * r * a.density[dense]
    elif key == "density":
        value = _number(ctx, cmd, values[0])
        if value <= 0.0:
            raise cmd.error("Invalid density in set command")
        # an atom of zero radius keeps its mass: LIGGGHTS then sets the density alone
        a.density[idx] = value
        sized = idx[a.radius[idx] > 0.0]
        r = a.radius[sized]
        a.rmass[sized] = 4.0 * math.pi / 3.0 * r * r * r * a.density[sized]
    elif key == "image":
        for d, word in enumerate(values):
            if word == "NULL":
                continue
            image = numbers.inumeric(word)
            if image and sim.boundary[d][0] != "p":
                raise cmd.error("Cannot set non-zero image flag for non-periodic dimension")
            a.image[idx, d] = image
    elif key == "type/fraction":
        newtype = numbers.inumeric(values[0])
        fraction = numbers.numeric(values[1])
        seed = numbers.inumeric(values[2])
        if newtype <= 0 or newtype > sim.ntypes or fraction < 0.0 or fraction > 1.0:
            raise cmd.error("Invalid value in set command")
        if seed <= 0:
            raise cmd.error("Invalid random number seed in set command")
        # five draws warm the generator up; the sixth decides
        draw = (1.0 / _PARK_IM) * park_advance(park_hash_seeds(seed, a.x[idx]), 6).astype(np.float64)
        chosen = idx[draw <= fraction]
        a.type[chosen] = newtype
        return len(chosen)
    return len(idx)


@command("set", SET)
def set_command(ctx, cmd, params):
    sim = ctx.sim
    if sim.box is None:
        raise cmd.error("Set command before simulation box is defined")
    if sim.atoms.n == 0:
        raise cmd.error("Set command with no atoms existing")
    if len(cmd.args) < 3:
        raise cmd.error(ILLEGAL)
    try:
        sel = _selection(sim, cmd, params.style, params.ID)
    except DeckError as err:
        raise cmd.error(err.message) from None
    ctx.write("Setting atom values ...\n", log=False)  # LIGGGHTS prints it on the screen only
    for key, value in params.sequence:
        values = value if isinstance(value, tuple) else (value,)
        if key in NOT_GRANULAR:
            for word in values:
                if word.startswith("v_"):
                    _variable(ctx, cmd, word)
            raise cmd.error(NOT_GRANULAR[key][1])
        if key in ("add", "until"):
            if key == "until" and numbers.atof(values[0]) <= 0.0:
                raise cmd.error("Illegal 'until' option called. Please set keyword value >0")
            continue
        if key == "property/atom":
            # no style of pyliggghts defines per-atom properties yet
            raise cmd.error("Could not identify the per-atom property you want to set")
        count = _set_values(sim, sel, key, values, ctx, cmd)
        ctx.message(f"  {count} settings made for {key}")
