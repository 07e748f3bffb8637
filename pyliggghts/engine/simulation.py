"""The simulation: everything a deck builds up (atoms, box, styles, fixes, outputs).

This is the seam between the deck language and the engine.  Commands receive the running
Interpreter ``ctx`` and reach the simulation as ``ctx.sim``.  The expression evaluator asks the
simulation for values through three methods:

* ``thermo_keyword(name)``          -> float   (``step``, ``time``, ``dt``, ``atoms``, ``ke``, ``vol``, ``cpu`` …)
* ``reference(prefix, id, index)``  -> float   (``c_ID``, ``c_ID[2]``, ``f_ID[3]``; index is None or 1-based)
* ``group_function(name, args)``    -> float   (``count(all)``, ``xcm(all,z)``, ``bound(all,zmax)`` …)

Each raises ``DeckError`` with LIGGGHTS' wording when the name is unknown.
"""

import time

from ..errors import DeckError
from .state import AtomState


class Simulation:
    def __init__(self):
        self.clear()

    def clear(self):
        """Back to the state before the first command (LIGGGHTS' ``clear``)."""
        self.atoms = AtomState()
        self.ntimestep = 0
        self.dt = None  # set by units / timestep
        self.units = "lj"
        self.wall_start = time.perf_counter()
        self.run_start = None

    # ---- values for expressions and thermo -------------------------------------------------
    def thermo_keyword(self, name):
        if name == "step":
            return float(self.ntimestep)
        if name == "atoms":
            return float(self.atoms.n)
        if name == "dt":
            return float(self.dt if self.dt is not None else 0.0)
        if name == "time":
            return float(self.ntimestep * (self.dt or 0.0))
        if name == "cpu":
            return 0.0 if self.run_start is None else time.perf_counter() - self.run_start
        raise DeckError(f"Invalid thermo keyword in variable formula: {name}")

    def reference(self, prefix, ident, index):
        kind = "Compute" if prefix == "c" else "Fix"
        raise DeckError(f"Invalid {kind.lower()} ID '{ident}' in variable formula")

    def group_function(self, name, args):
        raise DeckError(f"Invalid group function '{name}' in variable formula")
