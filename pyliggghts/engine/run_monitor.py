"""What a run does between its compiled chunks: notice a stop signal, show progress.

The compiled loop returns to Python only at the steps asked of it (outputs, rebuilds); a run with
rare output would then notice a SIGINT minutes late and show no progress.  ``pace`` adds a stop
every ``TARGET_SECONDS`` of wall time (the chunk length follows the measured steps per second),
so that a signal ends the run within a fraction of a second at the end of a whole step.  The
compiled steps are the same whatever the chunk lengths, so the numbers do not change.
"""

import time

from .. import signal_handling

TARGET_SECONDS = 0.2


class RunMonitor:
    def __init__(self, sim, nsteps):
        self.sim = sim
        self.first = sim.ntimestep
        self.last = sim.ntimestep + nsteps
        self.chunk = 1  # steps of the next compiled call, grown to TARGET_SECONDS of work
        self.t0 = self.t_mark = time.perf_counter()
        self.step_mark = self.first
        self.rate = 0.0
        ctx = getattr(sim, "ctx", None)
        self.progress = getattr(ctx, "progress", None)
        self.stopped = False

    def pace(self, next_output):
        """``next_output`` (a function giving the next output step), with the extra stops."""

        def next_stop():
            return min(next_output(), self.sim.ntimestep + self.chunk)

        return next_stop

    def after_chunk(self):
        """Called at the end of each chunk (or Python step), before its outputs: True when the run
        must stop here (LIGGGHTS' message is then printed, before this step's thermo line)."""
        step = self.sim.ntimestep
        now = time.perf_counter()
        steps, seconds = step - self.step_mark, now - self.t_mark
        if seconds > 0.05 and steps > 0:
            self.rate = steps / seconds
            self.chunk = max(1, min(int(self.rate * TARGET_SECONDS), 4 * self.chunk))
            self.step_mark, self.t_mark = step, now
        elif seconds <= 0.05:
            self.chunk = min(4 * self.chunk, 1 << 30)
        if self.progress is not None:
            self.progress.update(step, self.first, self.last, now - self.t0, self.rate)
        if signal_handling.requested() is not None and step < self.last:
            self.stopped = True
            signal_handling.announce(self.sim.message)
        return self.stopped

    def end(self):
        if self.progress is not None:
            self.progress.end_run()
