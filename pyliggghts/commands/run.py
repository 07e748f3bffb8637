"""Commands that set up and drive the time integration: neighbor, neigh_modify, timestep, run,
reset_timestep, fix, unfix."""

import re

import numpy as np

from .. import compile_progress
from ..deck import numbers
from ..engine.domain import check_boundaries
from ..engine.verlet import run as verlet_run
from ..errors import DeckError
from ..registry import command, lookup_style


def _float(cmd, word):
    return numbers.numeric(word)


def _int(cmd, word):
    return numbers.inumeric(word)


def _steps(cmd, word):
    """A step count: LIGGGHTS reads it with ``atoll`` (``run 2000.5`` runs 2000 steps); a word that
    is no number at all is refused rather than read as 0."""
    if not re.fullmatch(r"[0-9eE.+\-]*\r?", word) or not re.match(r"\s*[+-]?\d", word):
        raise cmd.error(numbers.INT_MESSAGE)
    value = numbers.atoi(word)
    if abs(value) > numbers.BIGINT_MAX:
        raise cmd.error(f"Integer parameter {word} is out of range")
    return value


@command("neighbor")
def neighbor(ctx, cmd):
    if len(cmd.args) != 2:
        raise cmd.error("Illegal neighbor command")
    skin = _float(cmd, cmd.args[0])
    if skin < 0.0:
        raise cmd.error("Illegal neighbor command")
    if cmd.args[1] not in ("bin", "nsq", "multi"):
        raise cmd.error("Illegal neighbor command")
    # bin, nsq and multi build the same list; only the way of finding pairs differs (and bin's
    # check of the box against the cutoff, engine/neighbor.check_bins)
    ctx.sim.neighbor_skin = skin
    ctx.sim.neighbor_style = cmd.args[1]


@command("neigh_modify")
def neigh_modify(ctx, cmd):
    sim = ctx.sim
    w = cmd.args
    if not w:
        raise cmd.error("Illegal neigh_modify command")
    i = 0
    while i < len(w):
        key = w[i]
        if i + 1 >= len(w):
            raise cmd.error("Illegal neigh_modify command")
        val = w[i + 1]
        if key == "every":
            sim.neigh_every = _int(cmd, val)
            if sim.neigh_every <= 0:
                raise cmd.error("Illegal neigh_modify command")
        elif key == "delay":
            sim.neigh_delay = _int(cmd, val)
            if sim.neigh_delay < 0:
                raise cmd.error("Illegal neigh_modify command")
        elif key == "check":
            if val not in ("yes", "no"):
                raise cmd.error("Illegal neigh_modify command")
            sim.neigh_check = val == "yes"
        elif key in ("once", "cluster"):
            if val not in ("yes", "no"):
                raise cmd.error("Illegal neigh_modify command")
        elif key in ("page", "one", "binsize"):
            _float(cmd, val)
            ctx.warning(f"neigh_modify {key} has no effect in pyliggghts (lists grow as needed)")
        elif key == "contact_distance_factor":
            factor = _float(cmd, val)
            if factor < 1.0:
                raise cmd.error("Illegal neigh_modify command. Please set contact_distance_factor value >=1")
            sim.contact_distance_factor = factor
        elif key == "exclude":
            raise cmd.error("neigh_modify exclude is not supported by pyliggghts")
        else:
            raise cmd.error("Illegal neigh_modify command")
        i += 2


@command("timestep")
def timestep(ctx, cmd):
    if len(cmd.args) != 1:
        raise cmd.error("Illegal timestep command")
    dt = _float(cmd, cmd.args[0])
    if dt <= 0.0:
        raise cmd.error("Timestep must be > 0")
    ctx.sim.dt = dt


@command("reset_timestep")
def reset_timestep(ctx, cmd):
    if len(cmd.args) != 1:
        raise cmd.error("Illegal reset_timestep command")
    step = _steps(cmd, cmd.args[0])
    if step < 0:
        raise cmd.error("Timestep must be >= 0")
    ctx.sim.ntimestep = step


@command("run")
def run(ctx, cmd):
    w = cmd.args
    if not w:
        raise cmd.error("Illegal run command")
    nsteps = _steps(cmd, w[0])
    upto, pre, post, every, commands = False, True, True, None, ()
    start = stop = None
    i = 1
    while i < len(w):
        key = w[i]
        if key == "upto":
            upto = True
            i += 1
        elif key in ("start", "stop"):
            if i + 1 >= len(w):
                raise cmd.error("Illegal run command")
            value = _steps(cmd, w[i + 1])
            if key == "start":
                start = value
            else:
                stop = value
            i += 2
        elif key in ("pre", "post"):
            if i + 1 >= len(w) or w[i + 1] not in ("yes", "no"):
                raise cmd.error("Illegal run command")
            if key == "pre" and w[i + 1] == "no":
                # skipping the set-up keeps last step's forces, which can change the next steps
                raise cmd.error("run pre no is not supported by pyliggghts (every run is set up in full)")
            if key == "post" and w[i + 1] == "no":
                ctx.warning("run post no: pyliggghts prints its short run summary anyway")
            i += 2
        elif key == "every":
            if i + 1 >= len(w):
                raise cmd.error("Illegal run command")
            every = _int(cmd, w[i + 1])
            if every <= 0:
                raise cmd.error("Illegal run command")
            commands = tuple(w[i + 2:])
            if commands == ("NULL",):
                commands = ()
            break
        else:
            raise cmd.error("Illegal run command")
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
    if sim.box is not None:  # after the run command's own checks, which LIGGGHTS makes too
        check_boundaries(sim)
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


@command("fix")
def fix(ctx, cmd):
    if len(cmd.args) < 3:
        raise cmd.error("Illegal fix command")
    if cmd.args[1] not in ctx.sim.groups:  # before the style, as LIGGGHTS' Modify::add_fix
        raise cmd.error(f"Could not find fix group ID: {cmd.args[1]}")
    cls = lookup_style("fix", cmd.args[2], cmd)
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


@command("unfix")
def unfix(ctx, cmd):
    if len(cmd.args) != 1:
        raise cmd.error("Illegal unfix command")
    ctx.sim.remove_fix(cmd.args[0], cmd)
