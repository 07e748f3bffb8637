"""Commands that define the simulation domain: units, atom_style, boundary, region, create_box…"""


from ..deck.signature import ID, Arg, Choice, Int, Keyword, Messages, Signature, StyleName, Value, Word
from ..engine.domain import set_initial_box
from ..errors import DeckError
from ..registry import command, lookup_style, unknown_style_message

UNITS_DT = {"lj": 0.005, "real": 1.0, "metal": 0.001, "si": 1.0e-8, "cgs": 1.0e-8, "electron": 0.001,
            "micro": 2.0}
UNITS_SKIN = {"lj": 0.3, "real": 2.0, "metal": 2.0, "si": 0.001, "cgs": 0.1, "electron": 2.0, "micro": 0.1}


ILLEGAL_UNITS = "Illegal units command"
UNITS = Signature("units", most=1, messages=Messages.wrong_count(ILLEGAL_UNITS),
                  args=(Arg("style", Choice(*UNITS_DT, message=ILLEGAL_UNITS), doc="si, cgs and lj run"),))


def units_before_box(ctx, cmd):
    if ctx.sim.box is not None:
        raise cmd.error("Units command after simulation box is defined")


@command("units", UNITS, counted=units_before_box)
def units(ctx, cmd, params):
    sim = ctx.sim
    if params.style not in ("si", "cgs", "lj"):
        raise cmd.error(f"units {params.style} is not supported by pyliggghts (use si, cgs or lj)")
    sim.units = params.style
    sim.dt = UNITS_DT[sim.units]


class AtomStyle(Value):
    """The atom styles pyliggghts runs: sphere and granular (the same per-atom data)."""

    meta = "sphere|granular"

    def read(self, word):
        if word not in ("sphere", "granular"):
            raise DeckError(unknown_style_message("atom", word))
        return word


ATOM_STYLE = Signature("atom_style", messages=Messages(too_few="Illegal atom_style command"),
                       args=(Arg("style", AtomStyle()),), rest=Arg("args", Word(), doc="not read"))


def atom_style_before_box(ctx, cmd):
    if ctx.sim.box is not None:
        raise cmd.error("Atom_style command after simulation box is defined")


@command("atom_style", ATOM_STYLE, counted=atom_style_before_box)
def atom_style(ctx, cmd, params):
    ctx.sim.atom_style = params.style


_ILLEGAL_MODIFY = "Illegal atom_modify command"
# map, sort and first arrange memory; pyliggghts keeps atoms in their input order
ATOM_MODIFY = Signature("atom_modify", messages=Messages(missing=_ILLEGAL_MODIFY, unknown=_ILLEGAL_MODIFY), keywords=(
    Keyword("map", Choice("array", "hash", message=_ILLEGAL_MODIFY), doc="no effect"),
    Keyword("sort", (Word(), Word()), meta=("Nfreq", "binsize"), doc="no effect"),
    Keyword("first", Word(), meta=("group-ID",), doc="no effect"),
))


@command("atom_modify", ATOM_MODIFY)
def atom_modify(ctx, cmd, params):
    ctx.warning(f"atom_modify {' '.join(cmd.args)} has no effect in pyliggghts (atoms keep their input order)")


class Sides(Value):
    """One dimension's boundary: ``p``, ``f``, ``s``, ``m`` or two of them (lower, upper side).
    Domain::set_boundary reads the first letter for the lower side and the second (or the first
    again) for the upper one; further letters are not read."""

    meta = "p|f|s|m|fs|..."

    def read(self, word):
        if not word:  # an empty quoted word
            raise DeckError("Illegal boundary command")
        lo_side, hi_side = word[0], word[1] if len(word) > 1 else word[0]
        if lo_side not in "pfsm" or hi_side not in "pfsm":
            raise DeckError("Illegal boundary command")
        if (lo_side == "p") != (hi_side == "p"):
            raise DeckError("Both sides of boundary must be periodic")
        if lo_side == "p":
            raise DeckError("Periodic boundaries (p) are not supported by pyliggghts yet")
        # s and m sides follow the atoms (engine/domain.py); atoms are lost only through f sides
        return lo_side + hi_side if lo_side != hi_side else lo_side


ILLEGAL_BOUNDARY = "Illegal boundary command"
BOUNDARY = Signature("boundary", most=3, messages=Messages.wrong_count(ILLEGAL_BOUNDARY),
                     args=tuple(Arg(d, Sides()) for d in ("x", "y", "z")))


def boundary_before_box(ctx, cmd):
    if ctx.sim.box is not None:
        raise cmd.error("Boundary command after simulation box is defined")


@command("boundary", BOUNDARY, before=boundary_before_box)
def boundary(ctx, cmd, params):
    ctx.sim.boundary = (params.x, params.y, params.z)


ILLEGAL_NEWTON = "Illegal newton command"
_ON_OFF_NEWTON = Choice("on", "off", message=ILLEGAL_NEWTON)
NEWTON = Signature("newton", most=2, messages=Messages.wrong_count(ILLEGAL_NEWTON),
                   args=(Arg("flag", _ON_OFF_NEWTON),), rest=Arg("bond_flag", Word(), doc="not read"))


@command("newton", NEWTON)
def newton(ctx, cmd, params):
    # one process and a half neighbour list: every pair force is applied to both atoms either way
    ctx.sim.newton = params.flag == "on"


def particles_signature(name):
    """soft_particles' and hard_particles': yes or no."""
    text = f"{name} expects 'yes' or 'no'"
    return Signature(name, most=1, messages=Messages.wrong_count(text),
                     args=(Arg("flag", Choice("yes", "no", message=text)),))


@command("soft_particles", particles_signature("soft_particles"))
def soft_particles(ctx, cmd, params):
    ctx.sim.soft_particles = params.flag == "yes"


@command("hard_particles", particles_signature("hard_particles"))
def hard_particles(ctx, cmd, params):
    ctx.sim.hard_particles = params.flag == "yes"


_IGNORED = Arg("keywords", Word(), doc="accepted, not read")
COMMUNICATE = Signature("communicate", messages=Messages(too_few="Illegal communicate command"), rest=_IGNORED,
                        args=(Arg("style", Choice("single", "multi", message="Illegal communicate command")),))


@command("communicate", COMMUNICATE)
def communicate(ctx, cmd, params):
    ctx.warning("communicate has no effect in pyliggghts (one process, no ghost atoms)")


@command("comm_modify", Signature("comm_modify", rest=Arg("keywords", Word(), missing="Illegal comm_modify command",
                                                           doc="accepted, not read")))
def comm_modify(ctx, cmd, params):
    ctx.warning("comm_modify has no effect in pyliggghts (one process, no ghost atoms)")


@command("processors", Signature("processors", messages=Messages(too_few="Illegal processors command"),
                                 args=(Arg("Px"), Arg("Py"), Arg("Pz")), rest=_IGNORED))
def processors(ctx, cmd, params):
    ctx.warning("processors has no effect in pyliggghts (one process)")


ILLEGAL_REGION = "Illegal region command"
# the words after the style's name are the style's own (pyliggghts/styles/region_*.py)
REGION = Signature("region", messages=Messages(too_few=ILLEGAL_REGION),
                   args=(Arg("ID", ID()), Arg("style", StyleName())), rest=Arg("args", Word()),
                   syntax="region ID style args ...")


@command("region", REGION)
def region(ctx, cmd, params):
    sim = ctx.sim
    if params.style == "delete":
        if params.ID not in sim.regions:
            raise cmd.error("Delete region ID does not exist")
        del sim.regions[params.ID]
        return
    if params.ID in sim.regions:
        raise cmd.error("Reuse of region ID")
    if params.style == "none":
        raise cmd.error("Invalid region style")
    sim.regions[params.ID] = lookup_style("region", params.style, cmd)(sim, cmd)


CREATE_BOX = Signature("create_box", messages=Messages(too_few="Illegal create_box command"),
                       args=(Arg("N", Int(gt=0, message="Illegal create_box command"), doc="the number of atom types"),
                             Arg("region-ID", ID(), attr="region")),
                       rest=Arg("keywords", Word(), doc="accepted, not read"))


def create_box_once(ctx, cmd):
    if ctx.sim.box is not None:
        raise cmd.error("Cannot create_box after simulation box is defined")


@command("create_box", CREATE_BOX, counted=create_box_once)
def create_box(ctx, cmd, params):
    sim = ctx.sim
    reg = sim.regions.get(params.region)
    if reg is None:
        raise cmd.error("Create_box region ID does not exist")
    if not reg.bboxflag:
        raise cmd.error("Create_box region does not support a bounding box")
    sim.ntypes = params.N
    lo, hi = reg.extent_lo.copy(), reg.extent_hi.copy()
    sim.box = (lo, hi)
    ctx.message(f"Created orthogonal box = ({lo[0]:g} {lo[1]:g} {lo[2]:g}) to ({hi[0]:g} {hi[1]:g} {hi[2]:g})")
    set_initial_box(sim)  # printed before, as LIGGGHTS prints it
