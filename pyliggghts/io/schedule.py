"""When thermo lines and dumps are written during a run (LIGGGHTS' Output class), and the numbers
of the screen's set-up and summary that the engine's state holds (memory, neighbour list)."""

import numpy as np


def _owner(array):
    while isinstance(array.base, np.ndarray):
        array = array.base
    return array


def memory_bytes(sim):
    """The bytes of the numpy arrays the simulation holds: the atoms' fields (at their capacity),
    the pair list with its history and buffers, and every array a fix, compute, dump or mesh
    keeps as an attribute (each buffer counted once, views by their owner).  Measured from the
    arrays themselves; the interpreter and numba's code are not in it, nor are LIGGGHTS' own
    page sizes, so it is not LIGGGHTS' figure for the same deck."""
    owners = {}

    def add(value, depth=0):
        if isinstance(value, np.ndarray):
            owner = _owner(value)
            owners[id(owner)] = owner.nbytes
        elif isinstance(value, (list, tuple)) and depth < 2:
            for item in value:
                add(item, depth + 1)
        elif isinstance(value, dict) and depth < 2:
            for item in value.values():
                add(item, depth + 1)

    objects = [sim.atoms, sim.pair, *sim.fixes, *sim.computes.values(), *sim.dumps, *sim.meshes.values()]
    pair_list = getattr(sim.pair, "list", None)
    objects += [pair_list, getattr(pair_list, "_bufs", None)]
    for fix in sim.fixes:
        objects += list(getattr(fix, "contacts", None) or [])  # a mesh wall's contact lists
    for obj in objects:
        if obj is not None and hasattr(obj, "__dict__"):
            for value in vars(obj).values():
                add(value)
    add(sim.atoms._data)
    return sum(owners.values())


def neighbor_count(sim):
    """Pairs in the pair style's half list now (LIGGGHTS' ``Total # of neighbors``); 0 without one."""
    pair_list = getattr(sim.pair, "list", None)
    return 0 if pair_list is None else int(len(pair_list.pi))


class OutputSchedule:
    def __init__(self, sim, integrator=None):
        self.sim = sim
        self.integrator = integrator  # the run's (restart files hold its neighbour list state)
        restart = getattr(sim, "restart_output", None)
        self.restart = restart if restart is not None and restart.on else None
        self.next_restart = None
        from .thermo import get_thermo

        self.thermo = get_thermo(sim)

    def _next_multiple(self, every):
        step = self.sim.ntimestep
        return (step // every) * every + every

    def check(self):
        """What the set-up refuses before it writes anything (the dry run asks it too): a dump
        whose ``dump_modify every v_name`` names no equal-style variable (LIGGGHTS' Output::init)."""
        from ..errors import DeckError

        variables = getattr(self.sim.ctx, "variables", None)
        for dump in self.sim.dumps:
            if not dump.every:
                var = variables.table.get(dump.every_variable) if variables is not None else None
                if var is None:
                    raise DeckError("Variable name for dump every does not exist")
                if var.style != "equal":
                    raise DeckError("Variable for dump every is invalid style")

    def _next_by_variable(self, dump):
        """The next step of a dump whose variable gives it; it must lie after this step."""
        from ..errors import DeckError

        step = int(self.sim.ctx.variables.compute_equal(dump.every_variable))
        if step <= self.sim.ntimestep:
            raise DeckError("Dump every variable returned a bad timestep")
        return step

    def setup(self):
        sim = self.sim
        step = sim.ntimestep
        self.check()
        for dump in sim.dumps:
            if self._due_at_setup(dump, step):
                self._write_dump(dump)
            dump.next_step = self._next_multiple(dump.every) if dump.every else self._next_by_variable(dump)
        # restart files: on multiples of N, never at the first step of a run (LIGGGHTS' Output)
        self.next_restart = self.restart.next_step(step) if self.restart is not None else None
        sim.message(f"Memory usage per processor = {memory_bytes(sim) / 1048576.0:g} Mbytes")
        self.thermo.emit_header()
        self.thermo.emit_line()
        self.last_thermo = step
        every = self.thermo.every
        self.next_thermo = self._next_multiple(every) if every else sim.laststep
        self.next_thermo = min(self.next_thermo, sim.laststep)

    @staticmethod
    def _due_at_setup(dump, step):
        if getattr(dump, "last_step", None) == step:
            return False
        return ((dump.every and step % dump.every == 0)
                or (getattr(dump, "first", False) and not getattr(dump, "written", False)))

    def _write_dump(self, dump):
        dump.write()
        dump.last_step = self.sim.ntimestep
        dump.written = True

    def maybe_write(self):
        sim = self.sim
        step = sim.ntimestep
        for dump in sim.dumps:
            if step == dump.next_step:
                self._write_dump(dump)
                dump.next_step = dump.next_step + dump.every if dump.every else self._next_by_variable(dump)
        if step == self.next_restart:
            self.restart.write_due(sim, self.integrator)
            self.next_restart = self.restart.next_step(step)
        if step == self.next_thermo:
            self.thermo.emit_line()
            self.last_thermo = step
            every = self.thermo.every
            self.next_thermo = min(step + every, sim.laststep) if every else sim.laststep
            if self.next_thermo == step:
                self.next_thermo = -1

    def stop(self):
        """The run stops early (a signal): the thermo line of this step, unless it is written."""
        sim = self.sim
        if self.restart is not None:
            name = self.restart.write_at_stop(sim, self.integrator)
            if name is not None:
                sim.warning(f"Forced restart written: {name}")
        if getattr(self, "last_thermo", None) != sim.ntimestep:
            self.thermo.emit_line()
            self.last_thermo = sim.ntimestep

    def next_output_step(self):
        """The next step at which a dump or a thermo line is due."""
        steps = [d.next_step for d in self.sim.dumps]
        if self.next_restart is not None:
            steps.append(self.next_restart)
        if self.next_thermo > self.sim.ntimestep:
            steps.append(self.next_thermo)
        return min(steps) if steps else self.sim.laststep

    def finish(self, loop_seconds, nsteps, integrator):
        sim = self.sim
        # the neighbour statistics of one process: no ghosts, every value in the histogram's first bin
        for line in self.thermo.summary(loop_seconds, nsteps, integrator, neighbors=neighbor_count(sim)):
            sim.message(line)
        for dump in sim.dumps:
            flush = getattr(dump, "flush", None)
            if flush is not None:
                flush()
