"""The velocity command as LIGGGHTS 3.8 has it (velocity.cpp): ``set``, ``ramp`` and ``zero``
of a group, with the keywords ``dist sum mom rot loop rigid units``.

LIGGGHTS 3.8 has no ``create`` style (its velocity command refuses it as an illegal one), and
its ``units`` default is ``box``, not LAMMPS' ``lattice``.  ``dist``, ``mom``, ``rot`` and
``loop`` are read and checked and act on nothing, as there: they belong to ``create``.  The
group sums run atom after atom, in the atoms' order, as LIGGGHTS' loops add (``np.cumsum``).
"""

import numpy as np

from ..deck import numbers
from ..deck.signature import Arg, Choice, GroupID, Keyword, Messages, Signature, Variants, Word
from ..registry import command

ILLEGAL = "Illegal velocity command"
_MESSAGES = Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL)


def _choice(*words):
    return Choice(*words, message=ILLEGAL)


_OPTIONS = (
    Keyword("dist", _choice("uniform", "gaussian"), default="uniform", doc="read; acts on nothing"),
    Keyword("sum", _choice("no", "yes"), default="no", doc="add to the velocities"),
    Keyword("mom", _choice("no", "yes"), default="yes", doc="read; acts on nothing"),
    Keyword("rot", _choice("no", "yes"), default="no", doc="read; acts on nothing"),
    Keyword("loop", _choice("all", "local", "geom"), default="all", doc="read; acts on nothing"),
    Keyword("rigid", Word(), meta=("fix-ID",), doc="zero: LIGGGHTS' rigid fixes; pyliggghts has none"),
    Keyword("units", _choice("box", "lattice"), default="box"),
)
_GROUP = Arg("group-ID", GroupID(), attr="group")


def _form(style, *args):
    return Signature("velocity", args=(_GROUP, Arg("style", Choice(style))) + args, keywords=_OPTIONS,
                     messages=_MESSAGES)


_VALUE = Word()
VELOCITY = Variants("velocity", at=1, least=2, missing=ILLEGAL, unknown=ILLEGAL, head=(_GROUP,), table={
    "set": _form("set", Arg("vx", _VALUE, doc="a number, NULL or v_name"), Arg("vy", _VALUE), Arg("vz", _VALUE)),
    "setAngular": _form("setAngular", Arg("wx", _VALUE), Arg("wy", _VALUE), Arg("wz", _VALUE)),
    "ramp": _form("ramp", Arg("vdim", _choice("vx", "vy", "vz")), Arg("vlo", _VALUE), Arg("vhi", _VALUE),
                  Arg("dim", _choice("x", "y", "z")), Arg("clo", _VALUE), Arg("chi", _VALUE)),
    "zero": _form("zero", Arg("what", Word(), doc="linear, angular or angularIndividual")),
})


def _before(ctx, cmd):
    sim = ctx.sim
    if len(cmd.args) < 2:
        raise cmd.error(ILLEGAL)
    if sim.box is None:
        raise cmd.error("Velocity command before simulation box is defined")
    if sim.atoms.n == 0:
        raise cmd.error("Velocity command with no atoms existing")
    if cmd.args[0] not in sim.groups:
        raise cmd.error("Could not find velocity group ID")


def _component(ctx, cmd, word):
    """A set value: None for NULL, a float, or an equal-style variable's value."""
    if word.startswith("v_"):
        name = word[2:]
        if name not in ctx.variables:
            raise cmd.error("Variable name for velocity set does not exist")
        style = ctx.variables[name].style
        if style == "atom":
            raise cmd.error("velocity set with an atom-style variable is not supported by pyliggghts yet")
        if style != "equal":
            raise cmd.error("Variable for velocity set is invalid style")
        return ("equal", name)
    if word == "NULL":
        return None
    return numbers.numeric(word)


def _sum(values):
    """Sum down the first axis one row after the other (LIGGGHTS' loop), not pairwise."""
    if len(values) == 0:
        return np.zeros(values.shape[1:])
    return np.cumsum(values, axis=0)[-1]


def _scales(sim, params):
    if params.units == "lattice":
        from .lattice import current_lattice

        return current_lattice(sim).spacings
    return np.ones(3)


def _set(ctx, cmd, params, sel):
    sim = ctx.sim
    words = (params.vx, params.vy, params.vz)
    parsed = [_component(ctx, cmd, w) for w in words]
    scale = _scales(sim, params)
    v = sim.atoms.v
    idx = np.flatnonzero(sel)
    for d, value in enumerate(parsed):
        if value is None:
            continue
        if isinstance(value, tuple):
            value = ctx.variables.compute_equal(value[1])
        else:
            value = value * scale[d]
        if params.sum == "yes":
            v[idx, d] += value
        else:
            v[idx, d] = value


def _ramp(ctx, cmd, params, sel):
    sim = ctx.sim
    scale = _scales(sim, params)
    vd, cd = "xyz".index(params.vdim[1]), "xyz".index(params.dim)
    v_lo, v_hi = (scale[vd] * numbers.numeric(w) for w in (params.vlo, params.vhi))
    c_lo, c_hi = (scale[cd] * numbers.numeric(w) for w in (params.clo, params.chi))
    a = sim.atoms
    idx = np.flatnonzero(sel)
    fraction = (a.x[idx, cd] - c_lo) / (c_hi - c_lo)
    fraction = np.minimum(np.maximum(fraction, 0.0), 1.0)
    vramp = v_lo + fraction * (v_hi - v_lo)
    if params.sum == "yes":
        a.v[idx, vd] += vramp
    else:
        a.v[idx, vd] = vramp


def _zero(ctx, cmd, params, sel):
    sim = ctx.sim
    a = sim.atoms
    what = params.what
    if what not in ("linear", "angular", "angularIndividual"):
        raise cmd.error(ILLEGAL)
    if params.rigid is not None:  # a fix of that ID exists (velocity checked it): none is rigid
        if what == "angularIndividual":
            raise cmd.error("angularIndividual not used correctly")
        raise cmd.error("Velocity rigid used with non-rigid fix-ID")
    idx = np.flatnonzero(sel)
    if what == "angularIndividual":
        a.omega[idx] = 0.0
        return
    if len(idx) == 0:
        raise cmd.error("Cannot zero momentum of no atoms")
    m = a.rmass[idx]
    masstotal = _sum(m)
    if what == "linear":
        vcm = _sum(a.v[idx] * m[:, None])
        if masstotal > 0.0:
            vcm = vcm / masstotal
        a.v[idx] -= vcm
        return
    x = a.x[idx]  # no periodic dimension: the unwrapped position is the position
    xcm = _sum(x * m[:, None])
    if masstotal > 0.0:
        xcm = xcm / masstotal
    dx, dy, dz = (x[:, d] - xcm[d] for d in range(3))
    vx, vy, vz = (a.v[idx, d] for d in range(3))
    angmom = _sum(np.stack([m * (dy * vz - dz * vy), m * (dz * vx - dx * vz), m * (dx * vy - dy * vx)], axis=1))
    ione = np.zeros((3, 3))
    sums = _sum(np.stack([m * (dy * dy + dz * dz), m * (dx * dx + dz * dz), m * (dx * dx + dy * dy),
                          m * dx * dy, m * dy * dz, m * dx * dz], axis=1))
    ione[0, 0], ione[1, 1], ione[2, 2] = sums[0], sums[1], sums[2]
    ione[0, 1] = ione[1, 0] = -sums[3]
    ione[1, 2] = ione[2, 1] = -sums[4]
    ione[0, 2] = ione[2, 0] = -sums[5]
    omega = _group_omega(angmom, ione)
    a.v[idx, 0] -= omega[1] * dz - omega[2] * dy
    a.v[idx, 1] -= omega[2] * dx - omega[0] * dz
    a.v[idx, 2] -= omega[0] * dy - omega[1] * dx


def _group_omega(angmom, i):
    """Group::omega: the inertia tensor's adjugate, divided by its determinant when that is positive,
    times the angular momentum."""
    inv = np.empty((3, 3))
    inv[0, 0] = i[1, 1] * i[2, 2] - i[1, 2] * i[2, 1]
    inv[0, 1] = -(i[0, 1] * i[2, 2] - i[0, 2] * i[2, 1])
    inv[0, 2] = i[0, 1] * i[1, 2] - i[0, 2] * i[1, 1]
    inv[1, 0] = -(i[1, 0] * i[2, 2] - i[1, 2] * i[2, 0])
    inv[1, 1] = i[0, 0] * i[2, 2] - i[0, 2] * i[2, 0]
    inv[1, 2] = -(i[0, 0] * i[1, 2] - i[0, 2] * i[1, 0])
    inv[2, 0] = i[1, 0] * i[2, 1] - i[1, 1] * i[2, 0]
    inv[2, 1] = -(i[0, 0] * i[2, 1] - i[0, 1] * i[2, 0])
    inv[2, 2] = i[0, 0] * i[1, 1] - i[0, 1] * i[1, 0]
    det = (i[0, 0] * i[1, 1] * i[2, 2] + i[0, 1] * i[1, 2] * i[2, 0] + i[0, 2] * i[1, 0] * i[2, 1]
           - i[0, 0] * i[1, 2] * i[2, 1] - i[0, 1] * i[1, 0] * i[2, 2] - i[2, 0] * i[1, 1] * i[0, 2])
    if det > 0.0:
        inv = inv / det
    return np.array([inv[r, 0] * angmom[0] + inv[r, 1] * angmom[1] + inv[r, 2] * angmom[2] for r in range(3)])


@command("velocity", VELOCITY, before=_before)
def velocity(ctx, cmd, params):
    sim = ctx.sim
    sel = (sim.atoms.mask & sim.groups[params.group]) != 0
    style = params.variant
    if params.rigid is not None and sim.find_fix(params.rigid) is None:
        raise cmd.error("Fix ID for velocity does not exist")
    if style == "set":
        _set(ctx, cmd, params, sel)
    elif style == "setAngular":
        for w in (params.wx, params.wy, params.wz):
            _component(ctx, cmd, w)
        raise cmd.error("setAngular requires the atom property 'angmom' as defined by atom_style ellipsoid.")
    elif style == "ramp":
        _ramp(ctx, cmd, params, sel)
    else:
        _zero(ctx, cmd, params, sel)
