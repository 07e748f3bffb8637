"""LIGGGHTS' Timer: where a run's loop time goes (the Pair/Neigh/Comm/Outpt lines of its summary).

LIGGGHTS stamps the clock between the stages of verlet.cpp.  Pair is the pair style's force
computation (multicontact's pre_force, walls and the other fixes are Other, as there); Neigh is
pre_neighbor and the list build; Comm, on one process, is the exchange that drops atoms outside
the box; Outpt is writing thermo lines and dumps.  The compiled step accumulates its pair time in
``compiled`` (read with the C library's clock from inside the kernels), the Python side the rest.
"""

import time

import numpy as np

from ..numba_support import monotonic_clock

PAIR = 0  # slot of ``Timer.compiled``: seconds in the pair style's forces inside compiled steps

monotonic_seconds = monotonic_clock()


class Timer:
    def __init__(self):
        self.seconds = {"pair": 0.0, "neigh": 0.0, "comm": 0.0, "output": 0.0}
        self.compiled = np.zeros(PAIR + 1)

    def reset(self):
        for key in self.seconds:
            self.seconds[key] = 0.0
        self.compiled[:] = 0.0

    def timed(self, part, func, *args):
        """``func(*args)``, its wall time added to ``part``."""
        t0 = time.perf_counter()
        try:
            return func(*args)
        finally:
            self.seconds[part] += time.perf_counter() - t0

    def timings(self):
        parts = dict(self.seconds)
        parts["pair"] += float(self.compiled[PAIR])
        return parts
