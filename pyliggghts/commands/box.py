"""Commands that define the simulation domain: units, atom_style, boundary, region, create_box…"""

import numpy as np

from ..deck import numbers
from ..engine.domain import set_initial_box
from ..registry import command, unknown_style_message

UNITS_DT = {"lj": 0.005, "real": 1.0, "metal": 0.001, "si": 1.0e-8, "cgs": 1.0e-8, "electron": 0.001,
            "micro": 2.0}
UNITS_SKIN = {"lj": 0.3, "real": 2.0, "metal": 2.0, "si": 0.001, "cgs": 0.1, "electron": 2.0, "micro": 0.1}


@command("units")
def units(ctx, cmd):
    sim = ctx.sim
    if len(cmd.args) != 1:
        raise cmd.error("Illegal units command")
    if sim.box is not None:
        raise cmd.error("Units command after simulation box is defined")
    if cmd.args[0] not in UNITS_DT:
        raise cmd.error("Illegal units command")
    if cmd.args[0] not in ("si", "cgs", "lj"):
        raise cmd.error(f"units {cmd.args[0]} is not supported by pyliggghts (use si, cgs or lj)")
    sim.units = cmd.args[0]
    sim.dt = UNITS_DT[sim.units]


@command("atom_style")
def atom_style(ctx, cmd):
    sim = ctx.sim
    if not cmd.args:
        raise cmd.error("Illegal atom_style command")
    if sim.box is not None:
        raise cmd.error("Atom_style command after simulation box is defined")
    name = cmd.args[0]
    if name not in ("sphere", "granular"):
        raise cmd.error(unknown_style_message("atom", name))
    sim.atom_style = name


@command("atom_modify")
def atom_modify(ctx, cmd):
    w = cmd.args
    i = 0
    while i < len(w):
        if w[i] == "map" and i + 1 < len(w) and w[i + 1] in ("array", "hash"):
            i += 2
        elif w[i] == "sort" and i + 2 < len(w):
            i += 3
        elif w[i] == "first" and i + 1 < len(w):
            i += 2
        else:
            raise cmd.error("Illegal atom_modify command")
    # map, sort and first arrange memory; pyliggghts keeps atoms in their input order
    ctx.warning(f"atom_modify {' '.join(w)} has no effect in pyliggghts (atoms keep their input order)")


@command("boundary")
def boundary(ctx, cmd):
    sim = ctx.sim
    if sim.box is not None:
        raise cmd.error("Boundary command after simulation box is defined")
    if len(cmd.args) != 3:
        raise cmd.error("Illegal boundary command")
    flags = []
    for word in cmd.args:
        # Domain::set_boundary reads the first letter for the lower side and the second (or the
        # first again) for the upper one; further letters are not read
        lo_side, hi_side = word[0], word[1] if len(word) > 1 else word[0]
        if lo_side not in "pfsm" or hi_side not in "pfsm":
            raise cmd.error("Illegal boundary command")
        if (lo_side == "p") != (hi_side == "p"):
            raise cmd.error("Both sides of boundary must be periodic")
        if lo_side == "p":
            raise cmd.error("Periodic boundaries (p) are not supported by pyliggghts yet")
        # s and m sides follow the atoms (engine/domain.py); atoms are lost only through f sides
        flags.append(lo_side + hi_side if lo_side != hi_side else lo_side)
    sim.boundary = tuple(flags)


@command("newton")
def newton(ctx, cmd):
    if not cmd.args or cmd.args[0] not in ("on", "off") or len(cmd.args) > 2:
        raise cmd.error("Illegal newton command")
    # one process and a half neighbour list: every pair force is applied to both atoms either way
    ctx.sim.newton = cmd.args[0] == "on"


@command("soft_particles")
def soft_particles(ctx, cmd):
    if len(cmd.args) != 1 or cmd.args[0] not in ("yes", "no"):
        raise cmd.error("soft_particles expects 'yes' or 'no'")
    ctx.sim.soft_particles = cmd.args[0] == "yes"


@command("hard_particles")
def hard_particles(ctx, cmd):
    if len(cmd.args) != 1 or cmd.args[0] not in ("yes", "no"):
        raise cmd.error("hard_particles expects 'yes' or 'no'")
    ctx.sim.hard_particles = cmd.args[0] == "yes"


@command("communicate")
def communicate(ctx, cmd):
    if not cmd.args or cmd.args[0] not in ("single", "multi"):
        raise cmd.error("Illegal communicate command")
    ctx.warning("communicate has no effect in pyliggghts (one process, no ghost atoms)")


@command("comm_modify")
def comm_modify(ctx, cmd):
    if not cmd.args:
        raise cmd.error("Illegal comm_modify command")
    ctx.warning("comm_modify has no effect in pyliggghts (one process, no ghost atoms)")


@command("processors")
def processors(ctx, cmd):
    if len(cmd.args) < 3:
        raise cmd.error("Illegal processors command")
    ctx.warning("processors has no effect in pyliggghts (one process)")


@command("region")
def region(ctx, cmd):
    w = cmd.args
    if len(w) < 2:
        raise cmd.error("Illegal region command")
    rid, kind = w[0], w[1]
    if kind != "block":
        raise cmd.error(unknown_style_message("region", kind))
    if len(w) < 8:
        raise cmd.error("Illegal region command")
    vals = []
    for word in w[2:8]:
        vals.append(numbers.numeric(word))
    rest = w[8:]
    i = 0
    while i < len(rest):
        if rest[i] == "units" and i + 1 < len(rest) and rest[i + 1] in ("box", "lattice"):
            if rest[i + 1] == "lattice":
                raise cmd.error("Region units lattice is not supported by pyliggghts (use units box)")
            i += 2
        elif rest[i] == "side" and i + 1 < len(rest) and rest[i + 1] in ("in", "out"):
            i += 2
        else:
            raise cmd.error("Illegal region command")
    ctx.sim.regions[rid] = np.array(vals).reshape(3, 2)


@command("create_box")
def create_box(ctx, cmd):
    sim = ctx.sim
    if len(cmd.args) < 2:
        raise cmd.error("Illegal create_box command")
    if sim.box is not None:
        raise cmd.error("Cannot create_box after simulation box is defined")
    ntypes = numbers.inumeric(cmd.args[0])
    if ntypes <= 0:
        raise cmd.error("Illegal create_box command")
    reg = sim.regions.get(cmd.args[1])
    if reg is None:
        raise cmd.error("Create_box region ID does not exist")
    sim.ntypes = ntypes
    sim.box = (reg[:, 0].copy(), reg[:, 1].copy())
    ctx.message(f"Created orthogonal box = ({reg[0, 0]:g} {reg[1, 0]:g} {reg[2, 0]:g}) to "
                f"({reg[0, 1]:g} {reg[1, 1]:g} {reg[2, 1]:g})")
    set_initial_box(sim)  # printed before, as LIGGGHTS prints it
