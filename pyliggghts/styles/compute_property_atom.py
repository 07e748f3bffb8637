"""compute property/atom: per-atom values of the atoms themselves (compute_property_atom.cpp).

    compute ID group property/atom input1 input2 ...

One input gives a per-atom vector (``c_ID`` in an atom-style variable or a dump), several a
per-atom array (``c_ID[i]``, 1-based column).  Atoms outside the group get 0, as in LIGGGHTS.
The values are taken when they are asked for (``compute_peratom``), as vectorised numpy over the
atoms: LIGGGHTS packs them anew at each invocation too.
"""

import math

import numpy as np

from ..deck.signature import Arg, Messages, Signature, Word
from ..registry import style
from .base import Compute
from .dump_base import box_bounds


def _column(k, name):
    return lambda sim: getattr(sim.atoms, name)[:, k]


def _scaled(k):
    def get(sim):
        lo, hi = box_bounds(sim)
        return (sim.atoms.x[:, k] - lo[k]) * (1.0 / (hi[k] - lo[k]))
    return get


def _unwrapped(k):
    def get(sim):
        lo, hi = box_bounds(sim)
        # the image flags are stored already shifted by IMGMAX (dump_base's xu)
        return sim.atoms.x[:, k] + sim.atoms.image[:, k] * (hi[k] - lo[k])
    return get


def _volume(sim):
    r = sim.atoms.radius
    return 4.0 * math.pi * r * r * r / 3.0


# input -> function(sim) giving the value of every atom (before the group mask)
INPUTS = {
    "id": lambda sim: sim.atoms.tag,
    "type": lambda sim: sim.atoms.type,
    "mass": lambda sim: sim.atoms.rmass,
    "volume": _volume,
    "eqradius": lambda sim: sim.atoms.radius,
    "radius": lambda sim: sim.atoms.radius,
    "diameter": lambda sim: 2.0 * sim.atoms.radius,
}
for _k, _c in enumerate("xyz"):
    INPUTS[_c] = _column(_k, "x")
    INPUTS[_c + "s"] = _scaled(_k)
    INPUTS[_c + "u"] = _unwrapped(_k)
    INPUTS["i" + _c] = (lambda k: lambda sim: sim.atoms.image[:, k])(_k)
    INPUTS["v" + _c] = _column(_k, "v")
    INPUTS["f" + _c] = _column(_k, "f")
    INPUTS["omega" + _c] = _column(_k, "omega")
    INPUTS["tq" + _c] = _column(_k, "torque")

# LIGGGHTS' inputs of atom styles the granular ones are not: "atom property that isn't allocated"
NOT_ALLOCATED = (
    "mol", "q", "mux", "muy", "muz", "mu", "angmomx", "angmomy", "angmomz", "shapex", "shapey", "shapez",
    "quatw", "quati", "quatj", "quatk", "end1x", "end1y", "end1z", "end2x", "end2y", "end2z",
)

ILLEGAL = "Illegal compute property/atom command"


class Input(Word):
    """One per-atom property of LIGGGHTS' list."""

    meta = "input"

    def describe(self):
        return "one of " + " ".join(INPUTS)


@style("compute", "property/atom")
class ComputePropertyAtom(Compute):
    signature = Signature("compute property/atom", rest=Arg("input", Input(), attr="inputs", missing=ILLEGAL),
                          messages=Messages(too_few=ILLEGAL))
    peratom_flag = True

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        names = list(self.params.inputs)
        if not names:
            raise cmd.error(ILLEGAL)
        self.getters = []
        for name in names:
            if name in NOT_ALLOCATED:
                raise cmd.error("Compute property/atom for atom property that isn't allocated")
            get = INPUTS.get(name)
            if get is None:
                raise cmd.error("Invalid keyword in compute property/atom command")
            self.getters.append(get)
        self.inputs = names
        self.size_peratom_cols = 0 if len(names) == 1 else len(names)
        self.vector_atom = np.zeros(0)
        self.array_atom = np.zeros((0, len(names)))

    def compute_peratom(self):
        sim = self.sim
        inside = (sim.atoms.mask & self.groupbit) != 0
        columns = [np.where(inside, np.asarray(get(sim), dtype=np.float64), 0.0) for get in self.getters]
        if self.size_peratom_cols == 0:
            self.vector_atom = columns[0]
        else:
            self.array_atom = np.stack(columns, axis=1) if columns[0].size else np.zeros((0, len(columns)))
        return self.vector_atom if self.size_peratom_cols == 0 else self.array_atom

    def peratom(self, index=None):
        """The values of every atom: the vector (``index`` None) or column ``index`` (1-based)."""
        self.compute_peratom()
        if index is None:
            return self.vector_atom
        return self.array_atom[:, index - 1]
