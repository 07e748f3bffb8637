"""The simulation: everything a deck builds up (atoms, box, styles, fixes, outputs).

This is the seam between the deck language and the engine.  Commands receive the running
Interpreter ``ctx`` and reach the simulation as ``ctx.sim``.  The expression evaluator asks the
simulation for values through three methods:

* ``thermo_keyword(name)``          -> float   (``step``, ``time``, ``dt``, ``atoms``, ``ke``, ``vol``, ``cpu`` …)
* ``reference(prefix, id, index)``  -> float   (``c_ID``, ``c_ID[2]``, ``f_ID[3]``; index is None or 1-based)
* ``group_function(name, args)``    -> float   (``count(all)``, ``xcm(all,z)``, ``bound(all,zmax)`` …)

Each raises ``DeckError`` with LIGGGHTS' wording when the name is unknown.

Outputs (thermo, dumps) are scheduled here; the styles only format and write.
"""

import time

import numpy as np

from ..errors import DeckError, SimulationError
from ..io.output_files import OutputFiles
from .state import AtomState

MAX_GROUPS = 32


def close_style(obj):
    """A fix's or dump's ``close`` method: called through its class, because a style may keep data
    under that name (wall/gran keeps its contact reach in ``self.close``)."""
    type(obj).close(obj)


class Simulation:
    def __init__(self, ctx=None):
        self.ctx = ctx  # the interpreter, for messages and variable evaluation
        # a dry run (deck/dry_run.py) builds every style but writes no file and computes no
        # contact: it swaps ``files`` for one that makes nothing
        self.dry_run = False
        self.files = OutputFiles()
        self.clear()

    def clear(self):
        """Back to the state before the first command (LIGGGHTS' ``clear``)."""
        for obj in getattr(self, "fixes", []) + getattr(self, "dumps", []):
            close_style(obj)
        self.atoms = AtomState()
        self.ntimestep = 0
        self.dt = None
        self.units = "lj"
        self.atom_style = None
        self.box = None  # (lo, hi) arrays once a box exists
        self.boundary = ("p", "p", "p")  # LIGGGHTS' default; a run refuses periodic boundaries
        self.box_change = False  # shrink-wrapped sides (engine/domain.py)
        self.newton = False
        self.soft_particles = False
        self.hard_particles = False
        self.contact_distance_factor = 1.0
        self.ntypes = 0
        self.next_reneighbor = -1
        self.natoms_original = 0
        self.groups = {"all": 1}
        self.fixes = []
        self.computes = {}
        self.dumps = []
        self.pair = None
        self.neighbor_skin = None
        self.neigh_every, self.neigh_delay, self.neigh_check = 1, 10, True
        self.thermo = None  # created lazily by the thermo commands
        self.meshes = {}  # mesh ID -> engine mesh (owned by fix mesh/surface)
        self.compiled_runs = []  # per run: whether it ran the compiled step
        self.regions = {}  # region ID -> Region (styles/region_base.py)
        self.first_run = True
        self.wall_start = time.perf_counter()
        self.run_start = None
        self.firststep = self.laststep = 0
        self.running = False  # LIGGGHTS' update->whichflag: a run (its every-commands included) is on
        self.run_start_step = self.run_stop_step = None  # the run command's start/stop keywords
        self.setupflag = False
        self.package_threads = None  # the threads ``package omp N`` asked for
        self.neighbor_style = "bin"
        self.restart_output = None  # the restart command's files (io/restart_state.RestartOutput)
        self.restart_pending = None  # what read_restart keeps for the styles and the first run
        self.restart_step_end = None  # (step, atoms' fingerprint, integrator) at the end of the last run

    # ---- messages ------------------------------------------------------------------------------
    def message(self, text):
        if self.ctx is not None:
            self.ctx.message(text)
        else:
            print(text)

    def warning(self, text):
        if self.ctx is not None:
            self.ctx.warning(text)
        else:
            print(f"WARNING: {text}")

    def request_reneighbor(self, step):
        """A fix asks for a neighbour list rebuild at ``step`` (a moving mesh)."""
        if self.next_reneighbor < self.ntimestep or step < self.next_reneighbor:
            self.next_reneighbor = step

    def run_bounds(self):
        """LIGGGHTS' update->beginstep/endstep, which ramp(), vdisplace() and the wiggles measure
        the step against: the run's start/stop keywords, else the first and last step of the run
        (of each part of a ``run N every M``); None between runs."""
        if not self.running:
            return None
        begin = self.firststep if self.run_start_step is None else self.run_start_step
        end = self.laststep if self.run_stop_step is None else self.run_stop_step
        return begin, end

    @property
    def beginstep(self):
        bounds = self.run_bounds()
        return 0 if bounds is None else bounds[0]

    # ---- groups --------------------------------------------------------------------------------
    def group_bit(self, name, cmd=None):
        try:
            return self.groups[name]
        except KeyError:
            err = DeckError("Could not find fix group ID" if cmd is None else f"Could not find group ID {name}")
            raise (cmd.error(err.message) if cmd is not None else err) from None

    def add_group(self, name):
        if name not in self.groups:
            if len(self.groups) >= MAX_GROUPS:
                raise DeckError("Too many groups")
            self.groups[name] = 1 << len(self.groups)
        return self.groups[name]

    def group_mask(self, bit):
        return (self.atoms.mask & bit) != 0

    # ---- fixes, computes ------------------------------------------------------------------------
    def find_fix(self, ident):
        for fix in self.fixes:
            if fix.id == ident:
                return fix
        return None

    def fixes_of_style(self, style_name):
        return [f for f in self.fixes if f.style_name == style_name]

    def add_fix(self, fix):
        old = self.find_fix(fix.id)
        if old is not None:
            # LIGGGHTS replaces a fix of the same ID in place, keeping its position
            idx = self.fixes.index(old)
            old.unfix()
            close_style(old)
            self.fixes[idx] = fix
        else:
            self.fixes.append(fix)
        if self.restart_pending is not None:
            self.restart_pending.offer(self, fix)  # a fix of a restart file's ID and style takes its state

    def remove_fix(self, ident, cmd):
        fix = self.find_fix(ident)
        if fix is None:
            raise cmd.error(f"Could not find fix ID {ident} to delete")
        fix.unfix()
        close_style(fix)
        self.fixes.remove(fix)

    def active_multicontact(self):
        """The fix multicontact/halfspace in effect, or None (absent, or max_penetration_ratio 0,
        which is the base contact law everywhere)."""
        for fix in self.fixes_of_style("multicontact/halfspace"):
            if fix.mpr > 0.0:
                return fix
        return None

    def contact_reach(self):
        """How far beyond touching a pair and a wall contact are tracked ("close" contacts):
        (pair factor, pair extra, wall factor, wall extra): a pair is close while its centre
        distance is below (ri+rj)*factor + extra, a wall while its gap is below r*factor + extra.

        LIGGGHTS' contact_distance_factor sets it; multicontact needs partners up to twice the
        contact distance, or up to its contact_property_cutOff.
        """
        cdf = self.contact_distance_factor
        mc = self.active_multicontact()
        if mc is not None:
            if mc.cutoff is not None:
                return 1.0, mc.cutoff, 0.0, mc.cutoff
            cdf = max(cdf, 2.0)
        return cdf, 0.0, cdf - 1.0, 0.0

    def property_global(self, name):
        """The ``fix property/global`` of that variable name, or None."""
        for fix in self.fixes:
            if getattr(fix, "variable_name", None) == name:
                return fix
        return None

    # ---- values for expressions and thermo -------------------------------------------------
    def thermo_keyword(self, name):
        a = self.atoms
        if name == "step":
            return float(self.ntimestep)
        if name == "atoms":
            return float(a.n)
        if name == "dt":
            return float(self.dt if self.dt is not None else 0.0)
        if name == "time":
            return float(self.ntimestep * (self.dt or 0.0))
        if name == "cpu":
            return 0.0 if self.run_start is None else time.perf_counter() - self.run_start
        if name == "ke":
            from ..styles.compute_ke import kinetic_energy

            return float(kinetic_energy(self))
        if name == "vol":
            if self.box is None:
                raise DeckError("Variable uses thermo keyword vol before simulation box is defined")
            lo, hi = self.box
            return float(np.prod(hi - lo))
        for axis, key in enumerate(("lx", "ly", "lz")):
            if name == key and self.box is not None:
                return float(self.box[1][axis] - self.box[0][axis])
        for axis, c in enumerate("xyz"):
            if self.box is not None and name == c + "lo":
                return float(self.box[0][axis])
            if self.box is not None and name == c + "hi":
                return float(self.box[1][axis])
        raise DeckError(f"Invalid thermo keyword in variable formula: {name}")

    def reference(self, prefix, ident, index):
        if prefix == "c":
            comp = self.computes.get(ident)
            if comp is None:
                raise DeckError(f"Invalid compute ID '{ident}' in variable formula")
            return float(comp.scalar() if index is None else comp.vector(index))
        fix = self.find_fix(ident)
        if fix is None:
            raise DeckError(f"Invalid fix ID '{ident}' in variable formula")
        return float(fix.scalar() if index is None else fix.vector(index))

    def group_function(self, name, args):
        from .group_functions import evaluate

        return evaluate(self, name, args)

    # ---- runs ----------------------------------------------------------------------------------
    def init_run(self):
        """Checks and per-run set-up of every style (LIGGGHTS' init())."""
        if self.pair is None and not any(f.style_name == "wall/gran" for f in self.fixes):
            self.warning("No pair style defined")
        if self.neighbor_skin is None:
            self.neighbor_skin = {"si": 0.001, "cgs": 0.1, "lj": 0.3}.get(self.units, 0.3)
        early = [f for f in self.fixes if getattr(f, "init_before_pair", False)]
        for fix in early:
            fix.init()
        if self.pair is not None:
            self.pair.init()
        for fix in self.fixes:
            if fix not in early:
                fix.init()
        for comp in self.computes.values():
            init = getattr(comp, "init", None)
            if init is not None:
                init()
        for dump in self.dumps:
            init = getattr(dump, "init", None)
            if init is not None:
                init()

    def stability_check(self, integrator):
        """Stop with a clear error, before anything is written, when the physics breaks down."""
        from .stability import first_non_finite

        a = self.atoms
        bad = first_non_finite(a.x, a.v, a.f)
        if bad >= 0:
            raise SimulationError(
                f"Non-finite position, velocity or force of atom {int(a.tag[bad])} at step {self.ntimestep} "
                "(the time step is too large or the contacts overlap too far)")

    # ---- output jobs -----------------------------------------------------------------------------
    def output_job(self, job):
        """Run a prepared dump job now, or on the background writer during a run."""
        writer = getattr(self, "writer", None)
        if writer is None:
            job()
        else:
            writer.submit(job)

    def start_writer(self):
        from ..io.writer import BackgroundWriter

        if getattr(self, "writer", None) is None:
            self.writer = BackgroundWriter()

    def stop_writer(self):
        writer = getattr(self, "writer", None)
        if writer is not None:
            self.writer = None
            writer.close()

    # ---- lifetime ------------------------------------------------------------------------------
    def close(self):
        """Flush every file a fix or dump writes (on normal exit and on error)."""
        try:
            self.stop_writer()
        except Exception:  # the error that brought us here is the one to report
            pass
        for obj in self.fixes + self.dumps:
            try:
                close_style(obj)
            except Exception:  # closing must never hide the error that brought us here
                pass
