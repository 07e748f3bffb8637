"""compute ke: translational kinetic energy of the group, 0.5 * mvv2e * sum m v^2 (compute_ke.cpp).

``halfstep`` evaluates the velocities half a step ahead, v + dt/(2m) f.  The sum runs over the
atoms in storage order, as LIGGGHTS' loop does (numpy's pairwise sum would round differently).
"""

import numpy as np

from ..deck.signature import Keyword, Messages, Signature
from ..registry import style
from .base import Compute

# force->mvv2e of the unit systems LIGGGHTS' granular models run in
MVV2E = {"si": 1.0, "cgs": 1.0, "lj": 1.0, "micro": 1.0, "nano": 1.0}


def ordered_sum(values):
    """Left-to-right sum (cumsum accumulates sequentially), like a C loop."""
    return float(np.cumsum(values)[-1]) if len(values) else 0.0


def kinetic_energy(sim, sel=slice(None), halfstep=False):
    """0.5 * mvv2e * sum m v.v over the atoms ``sel``, summed as LIGGGHTS does."""
    a = sim.atoms
    v = a.v[sel]
    m = a.rmass[sel]
    if halfstep:
        mult = (sim.dt or 0.0) * 0.5 / m
        v = v + mult[:, None] * a.f[sel]
    v2 = v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2]
    return 0.5 * MVV2E.get(sim.units, 1.0) * ordered_sum(m * v2)


def energy_signature(name):
    """compute ke's and compute erotate/sphere's: one optional word, ``halfstep``."""
    return Signature(f"compute {name}", keywords=(
        Keyword("halfstep", (), doc="the velocities half a step ahead, v + dt/(2m) f"),
    ), most=1, messages=Messages(unknown=f"Illegal compute {name} option", too_many=f"Illegal compute {name} command"))


class EnergyCompute(Compute):
    """Shared by compute ke and compute erotate/sphere: one optional keyword, ``halfstep``."""

    has_scalar = True
    extscalar = 1

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.halfstep = self.params.halfstep

    def selected(self):
        a = self.sim.atoms
        if self.group == "all":
            return slice(None)
        return (a.mask & self.groupbit) != 0


@style("compute", "ke")
class ComputeKE(EnergyCompute):
    signature = energy_signature("ke")

    def scalar(self):
        return kinetic_energy(self.sim, self.selected(), self.halfstep)
