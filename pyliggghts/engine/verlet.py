"""The run: LIGGGHTS' velocity-Verlet step (verlet.cpp) and output schedule (output.cpp).

Each step: initial_integrate → post_integrate → neighbour rebuild if needed (pre_neighbor) →
force clear → pre_force → pair force → post_force (fixes in deck order) → final_integrate →
end_of_step → output.  Every stage calls only the fixes that take part in it.
"""

import os
import time
from datetime import datetime

import numpy as np

from .. import signal_handling
from ..errors import DeckError, SimulationError
from ..numba_support import is_cached
from ..styles.base import HOOKS
from .domain import inside_box, lost_message, reset_box
from .fastloop import FastPlan, FastRunner
from .neighbor import check_bins, max_displacement_exceeds, outside_fixed_box
from .run_monitor import RunMonitor
from .stage_kernels import compile_registered
from .threads import set_run_threads
from .timer import Timer

# periodic dimensions are refused before a run (domain.check_boundaries): every side can lose atoms
_EVERY_DIMENSION = np.ones(3, dtype=np.bool_)


def lost_ignored_explicitly(sim):
    """``thermo_modify lost ignore`` given for the thermo style in effect (LIGGGHTS' default is
    ignore too, but then pyliggghts still says which atoms were lost)."""
    th = sim.thermo
    return th is not None and th.lostflag == "ignore" and th.lostflag_user


class Verlet:
    def __init__(self, sim):
        self.sim = sim
        self.hooks = {h: [f for f in sim.fixes if f.overrides(h)] for h in HOOKS}
        self.xhold = None
        self.ago = 0
        self.nbuilds = 0
        self.ndanger = 0
        self.timer = Timer()

    @property
    def timings(self):
        """The loop's seconds per part of LIGGGHTS' summary (pair, neigh, comm, output)."""
        return self.timer.timings()

    # ---- pieces of a step ------------------------------------------------------------------------
    def call(self, hook):
        for fix in self.hooks[hook]:
            getattr(fix, hook)()

    def force_clear(self):
        a = self.sim.atoms
        a.f[:] = 0.0
        a.torque[:] = 0.0

    def rebuild_neighbors(self):
        if not self.sim.setupflag:
            self.pre_exchange()  # LIGGGHTS counts it as Other time
        self.timer.timed("comm", self.drop_lost_atoms)
        self.timer.timed("neigh", self.build_lists)

    def pre_exchange(self):
        """LIGGGHTS' pre_exchange of a step that rebuilds (the set-up has none): a request for
        this step's rebuild is served now, and each fix that forces rebuilds (an insertion) asks
        again for its next one in its hook."""
        sim = self.sim
        if sim.next_reneighbor == sim.ntimestep:
            sim.next_reneighbor = -1
        self.call("pre_exchange")

    def build_lists(self):
        sim = self.sim
        self.call("pre_neighbor")
        if sim.pair is not None:
            sim.pair.rebuild()
        x = sim.atoms.x
        if self.xhold is None or self.xhold.shape != x.shape:
            self.xhold = x.copy()
        else:
            np.copyto(self.xhold, x)  # into the pages it already has
        self.ago = 0
        self.nbuilds += 1

    def decide(self):
        sim = self.sim
        if sim.ntimestep == sim.next_reneighbor:
            return True
        self.ago += 1
        if self.ago >= sim.neigh_delay and self.ago % sim.neigh_every == 0:
            if not sim.neigh_check:
                return True
            triggersq = 0.25 * sim.neighbor_skin * sim.neighbor_skin
            if max_displacement_exceeds(sim.atoms.x, self.xhold, sim.atoms.n, triggersq):
                self.count_dangerous()
                return True
        return False

    def check_bins(self):
        """The set-up's check of the neighbour bins against the box (LIGGGHTS' setup_bins)."""
        sim = self.sim
        a = sim.atoms
        if sim.neighbor_style != "bin" or sim.box is None or sim.pair is None or a.n == 0:
            return
        check_bins(sim.box[0], sim.box[1], 2.0 * float(a.radius[:a.n].max()) + sim.neighbor_skin)

    def count_dangerous(self):
        """A build that the displacement check asked for at the first step it could: an atom may
        have moved more than half the skin before it (LIGGGHTS' ``Dangerous builds``)."""
        sim = self.sim
        if self.ago == max(sim.neigh_every, sim.neigh_delay):
            self.ndanger += 1

    def drop_lost_atoms(self):
        """LIGGGHTS' order before a neighbour build: the shrink-wrapped sides follow the atoms
        (Domain::reset_box), then atoms outside the box are lost (Comm::exchange).  Each loss is
        reported at once with the step and the ids, unless the deck asked for ``thermo_modify lost
        ignore``; thermo's lost check (warn, error) acts at the next thermo line, as in LIGGGHTS."""
        sim = self.sim
        a = sim.atoms
        if a.n == 0 or sim.box is None:
            return
        reset_box(sim)
        lo, hi = (np.asarray(b, dtype=np.float64) for b in sim.box)
        if not outside_fixed_box(a.x, lo, hi, _EVERY_DIMENSION):
            return
        inside = inside_box(sim)
        if not inside.any():
            # nothing is left to simulate: LIGGGHTS stops here too (with a message about atom types)
            raise SimulationError(f"All atoms have left the simulation box by step {sim.ntimestep} "
                                  "(the time step is too large or the walls let them through)")
        if not lost_ignored_explicitly(sim):
            sim.warning(lost_message(sim.ntimestep, a.tag[~inside]))
        a.remove(inside)
        for fix in sim.fixes:
            hook = getattr(fix, "atoms_removed", None)
            if hook is not None:
                hook(inside)

    # ---- setup and loop ------------------------------------------------------------------------
    def setup(self, resume=None):
        """The run's set-up; ``resume`` (io/restart_state.Continuation): the first run after a
        read_restart that continues the file's step, whose lists and forces it puts back instead."""
        sim = self.sim
        sim.message(f"Setting up run at {datetime.now().strftime('%a %b %d %H:%M:%S %Y')}\n")
        sim.setupflag = True
        if resume is not None:
            resume.setup(self)
            sim.setupflag = False
            return
        self.check_bins()
        self.rebuild_neighbors()
        self.nbuilds = 0
        self.ndanger = 0
        self.force_clear()
        self.call("setup_pre_force")
        if sim.pair is not None:
            sim.pair.compute(False)
        for fix in sim.fixes:
            fix.setup()
        sim.setupflag = False
        self.timer.reset()  # LIGGGHTS times the loop, not its setup

    def step(self):
        sim = self.sim
        sim.ntimestep += 1
        self.call("initial_integrate")
        self.call("post_integrate")
        if self.decide():
            self.rebuild_neighbors()
        self.force_clear()
        self.call("pre_force")
        if sim.pair is not None:
            self.timer.timed("pair", sim.pair.compute, True)
        self.call("post_force")
        self.call("final_integrate")
        self.call("end_of_step")


def run(sim, nsteps, upto=False, pre=True, post=True, every=None, commands=(), ctx=None, chunk=None):
    """The ``run`` command: ``nsteps`` steps (or up to step ``nsteps`` with ``upto``).  ``chunk``:
    what runs each part of the steps (``run_chunk``; a dry run's only sets it up)."""
    chunk = run_chunk if chunk is None else chunk
    if sim.box is None:
        raise DeckError("Run command before simulation box is defined")
    if sim.dt is None:
        raise DeckError("Run command without a timestep (set units or timestep)")
    if upto:
        nsteps = nsteps - sim.ntimestep
        if nsteps < 0:
            raise DeckError("Invalid run command upto value")
    chunks = [nsteps] if not every else [every] * (nsteps // every) + ([nsteps % every] if nsteps % every else [])
    for part in chunks:
        chunk(sim, part)
        if signal_handling.requested() is not None:
            break  # no more chunks or commands after a SIGINT/SIGTERM
        if every and ctx is not None:
            for text in commands:
                ctx.one(text)
                if signal_handling.requested() is not None:
                    break


_compile_checked = False


def announce_compilation(sim):
    """Say once, before it happens, that this first run compiles the kernels (numba caches them
    beside the package, so later runs start at once)."""
    global _compile_checked
    if _compile_checked:
        return
    _compile_checked = True
    from . import fastloop

    if not is_cached(fastloop.__file__, "advance"):
        sim.message("pyliggghts: compiling the engine's kernels (first run after installing; cached afterwards)")


def run_chunk(sim, nsteps):
    from ..io import restart_state
    from ..io.schedule import OutputSchedule

    announce_compilation(sim)
    compile_registered()
    sim.init_run()
    set_run_threads(sim)
    integrator = Verlet(sim)
    sim.firststep = sim.ntimestep
    sim.laststep = sim.ntimestep + nsteps
    sim.run_start = time.perf_counter()
    pending = sim.restart_pending
    integrator.setup(pending.before_setup(sim, integrator) if pending is not None else None)
    out = OutputSchedule(sim, integrator)
    out.setup()
    plan = FastPlan(sim) if os.environ.get("PYLIGGGHTS_PYTHON_LOOP") != "1" else None
    runner = FastRunner(sim, integrator, plan) if plan is not None and plan.ok else None
    sim.compiled_runs.append(runner is not None)  # which step each run took
    if runner is not None:
        runner.load()  # set-up, as in LIGGGHTS: the loop time is the steps' own
    t0 = time.perf_counter()
    # between chunks: a SIGINT/SIGTERM ends the run after the current step; progress lines
    monitor = RunMonitor(sim, nsteps)

    def between_chunks():
        """The outputs due now; whether a signal stops the run here."""
        stop = monitor.after_chunk()
        integrator.timer.timed("output", out.maybe_write)
        return stop

    try:
        if runner is not None:
            # dumps are formatted on a second thread while the compiled loop runs on
            sim.start_writer()
            try:
                for _ in runner.run(nsteps, monitor.pace(out.next_output_step)):
                    if between_chunks():
                        break
            finally:
                sim.stop_writer()
        else:
            check = sim.stability_check
            for _ in range(nsteps):
                integrator.step()
                check(integrator)
                if between_chunks():
                    break
    finally:
        monitor.end()
    loop = time.perf_counter() - t0
    restart_state.mark_step_end(sim, integrator)
    if monitor.stopped:
        stopped_by_signal(sim, out)
    out.finish(loop, sim.ntimestep - sim.firststep, integrator)
    if monitor.stopped:
        sim.message(f"Run stopped by {signal_handling.name()} at the end of step {sim.ntimestep} "
                    f"(it was to run from step {sim.firststep} to {monitor.last})")


def stopped_by_signal(sim, out):
    """The run ends here, with the thermo line of this step (after LIGGGHTS' message, which
    ``RunMonitor.after_chunk`` printed before this step's outputs)."""
    sim.laststep = sim.ntimestep
    out.stop()
