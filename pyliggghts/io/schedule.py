"""When thermo lines and dumps are written during a run (LIGGGHTS' Output class)."""


class OutputSchedule:
    def __init__(self, sim):
        self.sim = sim
        from .thermo import get_thermo

        self.thermo = get_thermo(sim)

    def _next_multiple(self, every):
        step = self.sim.ntimestep
        return (step // every) * every + every

    def setup(self):
        sim = self.sim
        step = sim.ntimestep
        for dump in sim.dumps:
            if not dump.every:
                from ..errors import DeckError

                raise DeckError(f"Dump {dump.id}: dump_modify every with a variable is not supported by pyliggghts")
            if self._due_at_setup(dump, step):
                self._write_dump(dump)
            dump.next_step = self._next_multiple(dump.every)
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
        return step % dump.every == 0 or (getattr(dump, "first", False) and not getattr(dump, "written", False))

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
                dump.next_step += dump.every
        if step == self.next_thermo:
            self.thermo.emit_line()
            self.last_thermo = step
            every = self.thermo.every
            self.next_thermo = min(step + every, sim.laststep) if every else sim.laststep
            if self.next_thermo == step:
                self.next_thermo = -1

    def stop(self):
        """The run stops early (a signal): the thermo line of this step, unless it is written."""
        if getattr(self, "last_thermo", None) != self.sim.ntimestep:
            self.thermo.emit_line()
            self.last_thermo = self.sim.ntimestep

    def next_output_step(self):
        """The next step at which a dump or a thermo line is due."""
        steps = [d.next_step for d in self.sim.dumps]
        if self.next_thermo > self.sim.ntimestep:
            steps.append(self.next_thermo)
        return min(steps) if steps else self.sim.laststep

    def finish(self, loop_seconds, nsteps, integrator):
        sim = self.sim
        for line in self.thermo.summary(loop_seconds, nsteps, integrator):
            sim.message(line)
        for dump in sim.dumps:
            flush = getattr(dump, "flush", None)
            if flush is not None:
                flush()
