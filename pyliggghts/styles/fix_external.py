"""fix external: forces from the program that drives the run through the Python interface
(fix_external.txt).

    fix ID group external pf/callback Ncall Napply
    fix ID group external pf/array Napply

``pf/callback`` calls the function set by ``LIGGGHTS.set_fix_external_callback`` every Ncall
steps as ``callback(caller, ntimestep, nlocal, tag, x, fexternal)``; ``fexternal`` is the fix's
own (nlocal, 3) array, which the callback fills.  Every Napply steps the fix adds that array to
the forces of its group's atoms; the values stay between calls, so with Ncall > Napply one
callback's forces are applied several times (LIGGGHTS' rule).  ``pf/array`` only adds the array,
which the driver sets between runs (``LIGGGHTS.fix_external_get_force``).  Both act at
post_force and at the run's setup, as LIGGGHTS' fix does.

The compiled time loop knows no such fix: a deck with one runs its steps from Python.
"""

import numpy as np

from ..registry import style
from .base import Fix


@style("fix", "external")
class FixExternal(Fix):
    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        w = self.args
        if not w:
            raise cmd.error("Illegal fix external command")
        self.mode = w[0]
        if self.mode == "pf/callback":
            if len(w) != 3:
                raise cmd.error("Illegal fix external command")
            self.ncall, self.napply = self.integer(w[1]), self.integer(w[2])
            if self.ncall <= 0 or self.napply <= 0:
                raise cmd.error("Illegal fix external command")
        elif self.mode == "pf/array":
            if len(w) != 2:
                raise cmd.error("Illegal fix external command")
            self.ncall, self.napply = 0, self.integer(w[1])
            if self.napply <= 0:
                raise cmd.error("Illegal fix external command")
        else:
            raise cmd.error("Illegal fix external command")
        self.callback = None  # (function, caller), set by the Python interface
        self.fexternal = np.zeros((sim.atoms.n, 3))

    def set_callback(self, function, caller=None):
        self.callback = (function, caller)

    def force_array(self):
        """The (nlocal, 3) forces this fix adds, sized to the atoms now present."""
        n = self.sim.atoms.n
        if self.fexternal.shape[0] != n:
            grown = np.zeros((n, 3))
            keep = min(n, self.fexternal.shape[0])
            grown[:keep] = self.fexternal[:keep]
            self.fexternal = grown
        return self.fexternal

    def init(self):
        if self.mode == "pf/callback" and self.callback is None:
            raise self.fix_error("callback function not set (LIGGGHTS.set_fix_external_callback)")

    def setup(self):
        self.post_force()

    def post_force(self):
        sim = self.sim
        step = sim.ntimestep
        fext = self.force_array()
        if self.mode == "pf/callback" and step % self.ncall == 0:
            function, caller = self.callback
            a = sim.atoms
            function(caller, step, a.n, a.tag, a.x, fext)
        if step % self.napply == 0:
            sel = sim.group_mask(self.groupbit)
            sim.atoms.f[sel] += fext[sel]

    def atoms_removed(self, keep):
        self.fexternal = self.fexternal[keep[: self.fexternal.shape[0]]]
