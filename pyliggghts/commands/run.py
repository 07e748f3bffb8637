"""Commands that set up and drive the time integration: neighbor, neigh_modify, timestep, run,
reset_timestep, fix, unfix."""

import numpy as np

from .. import compile_progress
from ..deck import numbers
from ..deck.signature import ID, Arg, Choice, Float, Int, Keyword, Messages, Signature, Steps, Word
from ..engine.verlet import run as verlet_run
from ..errors import DeckError
from ..registry import command, lookup_style
from ..styles.base import FIX_HEAD

ILLEGAL_NEIGHBOR = "Illegal neighbor command"
NEIGHBOR = Signature("neighbor", most=2, messages=Messages.wrong_count(ILLEGAL_NEIGHBOR), args=(
    Arg("skin", Float(ge=0.0, message=ILLEGAL_NEIGHBOR), doc="the skin added to the contact distance"),
    Arg("style", Choice("bin", "nsq", "multi", message=ILLEGAL_NEIGHBOR),
        doc="how pairs are found; all three build the same list"),
))


@command("neighbor", NEIGHBOR)
def neighbor(ctx, cmd, params):
    # bin, nsq and multi build the same list; only the way of finding pairs differs (and bin's
    # check of the box against the cutoff, engine/neighbor.check_bins)
    ctx.sim.neighbor_skin = params.skin
    ctx.sim.neighbor_style = params.style


ILLEGAL_MODIFY = "Illegal neigh_modify command"
_MODIFY_YES_NO = Choice("yes", "no", message=ILLEGAL_MODIFY)
NEIGH_MODIFY = Signature("neigh_modify", messages=Messages(missing=ILLEGAL_MODIFY, unknown=ILLEGAL_MODIFY), keywords=(
    Keyword("every", Int(gt=0, message=ILLEGAL_MODIFY), default=1, doc="steps between two checks for a rebuild"),
    Keyword("delay", Int(ge=0, message=ILLEGAL_MODIFY), default=0, doc="steps after a rebuild before the next"),
    Keyword("check", _MODIFY_YES_NO, default="yes", doc="rebuild only when an atom moved half the skin"),
    Keyword("once", _MODIFY_YES_NO, default="no", doc="accepted"),
    Keyword("cluster", _MODIFY_YES_NO, default="no", doc="accepted"),
    Keyword("page", Float(), doc="no effect: the lists grow as needed"),
    Keyword("one", Float(), doc="no effect: the lists grow as needed"),
    Keyword("binsize", Float(), doc="no effect: the lists grow as needed"),
    Keyword("contact_distance_factor", Float(ge=1.0, message=ILLEGAL_MODIFY + ". Please set contact_distance_factor "
                                                             "value >=1"), default=1.0,
            doc="the contact distance's factor for the neighbour lists"),
    Keyword("exclude", Word(), rest=True, doc="refused: pyliggghts excludes no pairs"),
))
_NEIGH_SETTING = {"every": "neigh_every", "delay": "neigh_delay", "contact_distance_factor": "contact_distance_factor"}


@command("neigh_modify", NEIGH_MODIFY)
def neigh_modify(ctx, cmd, params):
    sim = ctx.sim
    if not params.given:
        raise cmd.error(ILLEGAL_MODIFY)
    for key, value in params.sequence:
        if key in _NEIGH_SETTING:
            setattr(sim, _NEIGH_SETTING[key], value)
        elif key == "check":
            sim.neigh_check = value == "yes"
        elif key in ("page", "one", "binsize"):
            ctx.warning(f"neigh_modify {key} has no effect in pyliggghts (lists grow as needed)")
        elif key == "exclude":
            raise cmd.error("neigh_modify exclude is not supported by pyliggghts")


TIMESTEP = Signature("timestep", most=1, messages=Messages(too_few="Illegal timestep command",
                                                           too_many="Illegal timestep command"),
                     args=(Arg("dt", Float(gt=0.0, message="Timestep must be > 0"), doc="the time step"),))


@command("timestep", TIMESTEP)
def timestep(ctx, cmd, params):
    ctx.sim.dt = params.dt


RESET_TIMESTEP = Signature("reset_timestep", most=1, messages=Messages(too_few="Illegal reset_timestep command",
                                                                       too_many="Illegal reset_timestep command"),
                           args=(Arg("N", Steps(ge=0, message="Timestep must be >= 0"), doc="the new step"),))


@command("reset_timestep", RESET_TIMESTEP)
def reset_timestep(ctx, cmd, params):
    ctx.sim.ntimestep = params.N


ILLEGAL_RUN = "Illegal run command"
_RUN_YES_NO = Choice("yes", "no", message=ILLEGAL_RUN)
RUN = Signature("run", messages=Messages(too_few=ILLEGAL_RUN, missing=ILLEGAL_RUN, unknown=ILLEGAL_RUN),
                args=(Arg("N", Steps(), doc="steps to run (with upto: the step to run up to)"),), keywords=(
    Keyword("upto", (), doc="N is the last step, not a count"),
    Keyword("start", Steps(), doc="the first step of time-dependent formulas"),
    Keyword("stop", Steps(), doc="the last step of time-dependent formulas"),
    Keyword("pre", _RUN_YES_NO, default="yes", doc="no is refused: every run is set up in full"),
    Keyword("post", _RUN_YES_NO, default="yes", doc="no: the short summary is printed anyway"),
    Keyword("every", Int(gt=0, message=ILLEGAL_RUN), rest=True, meta=("M", "command ..."),
            doc="run M steps at a time, then the commands (NULL: none)"),
))


@command("run", RUN)
def run(ctx, cmd, params):
    nsteps, upto = params.N, params.upto
    start, stop, pre, post = params.start, params.stop, True, True
    if params.pre == "no":
        # skipping the set-up keeps last step's forces, which can change the next steps
        raise cmd.error("run pre no is not supported by pyliggghts (every run is set up in full)")
    if params.post == "no":
        ctx.warning("run post no: pyliggghts prints its short run summary anyway")
    every, commands = None, ()
    if params.every is not None:
        every, commands = params.every
        commands = () if commands == ("NULL",) else tuple(commands)
    sim = ctx.sim
    if not upto and not 0 <= nsteps <= numbers.INT_MAX:
        raise cmd.error("Invalid run command N value")
    if upto and not 0 <= nsteps - sim.ntimestep <= numbers.INT_MAX:
        raise cmd.error("Invalid run command upto value")
    end = nsteps if upto else sim.ntimestep + nsteps
    if start is not None:
        if start < 0:
            raise cmd.error("Invalid run command start/stop value")
        if start > sim.ntimestep:
            raise cmd.error("Run command start value is after start of run")
    if stop is not None:
        if stop < 0:
            raise cmd.error("Invalid run command start/stop value")
        if stop < end:
            raise cmd.error("Run command stop value is before end of run")
    # while the run lasts (its every-commands included), ramp() and the other time-dependent
    # formulas measure the step against start/stop, or against each part's own first/last step
    # a dry run (deck/dry_run.py) sets the run up and counts its steps; it compiles nothing
    steps = ctx.dry_steps if sim.dry_run else verlet_run
    if not sim.dry_run:
        compile_progress.before_run(ctx)
    sim.running, sim.run_start_step, sim.run_stop_step = True, start, stop
    try:
        steps(sim, nsteps, upto=upto, pre=pre, post=post, every=every, commands=commands, ctx=ctx)
    finally:
        sim.running, sim.run_start_step, sim.run_stop_step = False, None, None
        if not sim.dry_run:
            compile_progress.after_run(ctx)


@command("fix", FIX_HEAD, parses=False)
def fix(ctx, cmd):
    head = FIX_HEAD.parse(cmd.args, cmd, cmd.error)
    if head.group not in ctx.sim.groups:  # before the style, as LIGGGHTS' Modify::add_fix
        raise cmd.error(f"Could not find fix group ID: {head.group}")
    cls = lookup_style("fix", head.style, cmd)
    made = cls(ctx.sim, cmd)
    mesh_in_box(ctx.sim, getattr(made, "mesh", None))
    ctx.sim.add_fix(made)


def mesh_in_box(sim, mesh):
    """LIGGGHTS keeps the mesh elements whose centre lies in the box (in each fixed dimension)
    and stops when it had to drop some: a mesh outside the box is a deck error, not a wall that
    silently is not there."""
    if mesh is None or sim.box is None or not hasattr(mesh, "nodes"):
        return
    lo, hi = sim.box
    center = mesh.nodes.mean(axis=1)
    inside = np.ones(len(center), dtype=bool)
    for d in range(3):
        if sim.boundary[d] == "f":
            inside &= (center[:, d] >= lo[d]) & (center[:, d] < hi[d])
    lost = int((~inside).sum())
    if lost == len(center) and lost:
        raise DeckError(f"Mesh (id {mesh.id}): All {lost} mesh elements have been lost / left the domain. "
                        "Please use 'boundary m m m' or scale/translate/rotate the mesh or change its dynamics")
    if lost:
        raise DeckError(f"Mesh (id {mesh.id}): {lost} mesh elements have been lost / left the domain. "
                        "Please use 'boundary m m m' or scale/translate/rotate the mesh or change its dynamics")


UNFIX = Signature("unfix", most=1, messages=Messages.wrong_count("Illegal unfix command"),
                  args=(Arg("ID", ID()),))


@command("unfix", UNFIX)
def unfix(ctx, cmd, params):
    ctx.sim.remove_fix(params.ID, cmd)
