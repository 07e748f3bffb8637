"""Output commands: thermo, thermo_style, thermo_modify, dump, dump_modify, undump, compute,
uncompute, compute_modify (LIGGGHTS' output.cpp, modify.cpp and compute.cpp).

The thermo period lives on the Thermo object (``sim.thermo.every``) and survives a new
``thermo_style``, as LIGGGHTS' Output keeps it apart from the style.
"""

from ..deck import numbers
from ..deck.signature import ID, Arg, Choice, Int, Keyword, Messages, Signature, Value
from ..deck.values import var_name
from ..errors import DeckError
from ..io.thermo import THERMO_MODIFY, THERMO_STYLE, Thermo, get_thermo
from ..registry import command, lookup_style
from ..styles.base import COMPUTE_HEAD, Compute
from ..styles.dump_base import DUMP_HEAD, ILLEGAL_MODIFY, check_dump_args
from ..styles.dump_custom import DumpCustom
from ..styles.dump_custom_vtk import DumpCustomVTK
from ..styles.dump_mesh_vtk import DumpMeshVTK

# computes LIGGGHTS creates by itself (Output's constructor): compute_modify may name them
DEFAULT_COMPUTES = ("thermo_temp", "thermo_kin_eng")


class ThermoEvery(Value):
    """thermo's N: steps between two thermo lines (0: the first and last only), or ``v_name``,
    an equal-style variable that gives the next step."""

    meta = "N|v_name"

    def read(self, word):
        name = var_name(word)
        if name is not None:
            return name
        every = numbers.inumeric(word)
        if every < 0:
            raise DeckError(_ILLEGAL_THERMO)
        return every


_ILLEGAL_THERMO = "Illegal thermo command"
THERMO = Signature("thermo", most=1, messages=Messages.wrong_count(_ILLEGAL_THERMO),
                   args=(Arg("N", ThermoEvery()),))


def _thermo_made(ctx, cmd):
    get_thermo(ctx.sim, cmd)  # LIGGGHTS' default thermo exists before the word is read


@command("thermo", THERMO, counted=_thermo_made)
def thermo(ctx, cmd, params):
    th = get_thermo(ctx.sim, cmd)
    if isinstance(params.N, str):
        th.every_variable = params.N
        return
    th.every = params.N
    th.every_variable = None


@command("thermo_style", THERMO_STYLE, parses=False)
def thermo_style(ctx, cmd):
    sim = ctx.sim
    if not cmd.args:
        raise cmd.error("Illegal thermo_style command")
    if sim.box is None:
        raise cmd.error("Thermo_style command before simulation box is defined")
    old = sim.thermo
    if old is not None and old.modified:
        sim.warning("New thermo_style command, previous thermo_modify settings will be lost")
    sim.thermo = None  # as LIGGGHTS: no thermo while the new style is being built
    new = Thermo(sim, cmd.args, cmd)
    if old is not None:
        new.every, new.every_variable = old.every, old.every_variable
    sim.thermo = new


@command("thermo_modify", THERMO_MODIFY, parses=False)
def thermo_modify(ctx, cmd):
    th = get_thermo(ctx.sim, cmd)
    th.modify(cmd, cmd.args)


@command("dump", DUMP_HEAD, parses=False)
def dump(ctx, cmd):
    sim = ctx.sim
    check_dump_args(sim, cmd)
    cls = lookup_style("dump", cmd.args[2], cmd)
    sim.dumps.append(cls(sim, cmd))


def find_dump(sim, ident):
    for d in sim.dumps:
        if d.id == ident:
            return d
    return None


def _dump_modify_help():
    """What ``--help-style dump_modify`` shows: the keywords of every dump style (each dump reads
    the line through its own style's, ``Dump.modify_signature``)."""
    table = {}
    for cls in (DumpCustom, DumpCustomVTK, DumpMeshVTK):
        for k in cls.modify_keywords(None):
            table[k.name] = k  # a style's own form (custom's format) over the shared one
    return Signature("dump_modify", args=(Arg("dump-ID", ID(), attr="id"),), keywords=tuple(table.values()),
                     syntax="dump_modify dump-ID keyword values ... (label: custom, custom/vtk; binary, "
                            "compressor: the VTK styles; region, element, thresh: custom, custom/vtk)")


@command("dump_modify", _dump_modify_help(), parses=False)
def dump_modify(ctx, cmd):
    if not cmd.args:
        raise cmd.error(ILLEGAL_MODIFY)
    d = find_dump(ctx.sim, cmd.args[0])
    if d is None:
        raise cmd.error("Cound not find dump_modify ID")  # sic, LIGGGHTS' wording
    d.modify(cmd, cmd.args[1:])


def _one_id(name):
    text = f"Illegal {name} command"
    return Signature(name, most=1, messages=Messages.wrong_count(text), args=(Arg("ID", ID()),))


@command("undump", _one_id("undump"))
def undump(ctx, cmd, params):
    sim = ctx.sim
    d = find_dump(sim, params.ID)
    if d is None:
        raise cmd.error("Could not find undump ID")
    d.close()
    sim.dumps.remove(d)


@command("compute", COMPUTE_HEAD, parses=False)
def compute(ctx, cmd):
    sim = ctx.sim

    def reused():
        if cmd.args[0] in sim.computes:
            raise cmd.error("Reuse of compute ID")

    head = COMPUTE_HEAD.parse(cmd.args, cmd, cmd.error, counted=reused)
    cls = lookup_style("compute", head.style, cmd)
    if head.group not in sim.groups:
        raise cmd.error("Could not find compute group ID")
    sim.computes[head.id] = cls(sim, cmd)


@command("uncompute", _one_id("uncompute"))
def uncompute(ctx, cmd, params):
    sim = ctx.sim
    comp = sim.computes.pop(params.ID, None)
    if comp is None:
        raise cmd.error("Could not find compute ID to delete")
    close = getattr(comp, "close", None)
    if close is not None:
        close()


_ILLEGAL_MODIFY = "Illegal compute_modify command"
_MODIFY_YES_NO = Choice("yes", "no", message=_ILLEGAL_MODIFY)
# Compute::modify_params: the keywords every compute accepts
COMPUTE_MODIFY = Signature("compute_modify", messages=Messages(too_few=_ILLEGAL_MODIFY, missing=_ILLEGAL_MODIFY,
                                                               unknown=_ILLEGAL_MODIFY),
                           args=(Arg("compute-ID", ID(), attr="id"),), keywords=(
    Keyword("extra", Int(), attr="extra_dof", doc="degrees of freedom taken off"),
    Keyword("dynamic", _MODIFY_YES_NO, doc="the atom count is taken again at each evaluation"),
    Keyword("thermo", _MODIFY_YES_NO, attr="thermoflag", doc="the compute is thermo's"),
))


@command("compute_modify", COMPUTE_MODIFY, parses=False)
def compute_modify(ctx, cmd):
    sim = ctx.sim
    if len(cmd.args) < 2:
        raise cmd.error(_ILLEGAL_MODIFY)
    ident = cmd.args[0]
    comp = sim.computes.get(ident)
    if comp is None and ident not in DEFAULT_COMPUTES:
        raise cmd.error("Could not find compute_modify ID")
    if ident == "thermo_temp":
        sim.warning("Changing thermo_temp compute object. This object is deprecated and will be "
                    "removed in the future.")
    words = list(cmd.args[1:])
    if comp is not None and type(comp).modify is not Compute.modify:
        comp.modify(cmd, words)  # the style parses its own keywords (and LIGGGHTS' common ones)
        return
    params = COMPUTE_MODIFY.parse(cmd.args, cmd, cmd.error)
    for key, value in params.sequence:
        setting = value if key == "extra" else value == "yes"
        if comp is not None:
            setattr(comp, COMPUTE_MODIFY.keywords[COMPUTE_MODIFY.by_name[key]].key, setting)
