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

from ..deck.signature import Arg, Choice, Int, Messages, Plain, Signature, Variants
from ..registry import style
from .base import Fix

ILLEGAL = Plain("Illegal fix external command")
_EVERY = Int(gt=0, message=ILLEGAL)
_MESSAGES = Messages.wrong_count(ILLEGAL)
SIGNATURE = Variants("fix external", at=0, missing=ILLEGAL, unknown=ILLEGAL, table={
    "pf/callback": Signature("fix external", most=3, messages=_MESSAGES, args=(
        Arg("mode", Choice("pf/callback")), Arg("Ncall", _EVERY, doc="steps between two calls of the callback"),
        Arg("Napply", _EVERY, doc="steps between two additions of the forces"))),
    "pf/array": Signature("fix external", most=2, messages=_MESSAGES, args=(
        Arg("mode", Choice("pf/array")), Arg("Napply", _EVERY, doc="steps between two additions of the forces"))),
})


@style("fix", "external")
class FixExternal(Fix):
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.mode = self.params.mode
        self.ncall = getattr(self.params, "Ncall", 0)
        self.napply = self.params.Napply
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
