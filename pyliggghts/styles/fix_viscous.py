"""fix viscous: a drag force -gamma v on every atom of the group, gamma per atom type
(``fix ID group viscous gamma [scale type ratio ...]``)."""

import numpy as np

from ..engine.stage_kernels import POST_FORCE, atom_kernel, run_atom_kernel
from ..registry import style
from .base import Fix


@atom_kernel
def viscous_post_force(lo, hi, x, v, omega, f, torque, radius, rmass, atype, mask, dt, ip, fp):
    """ip: the group bit; fp[t]: gamma of atom type t."""
    groupbit = ip[0]
    for i in range(lo, hi):
        if mask[i] & groupbit:
            drag = fp[atype[i]]
            f[i, 0] -= drag * v[i, 0]
            f[i, 1] -= drag * v[i, 1]
            f[i, 2] -= drag * v[i, 2]


@style("fix", "viscous")
class FixViscous(Fix):
    compiled_kernel = staticmethod(viscous_post_force)

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        w = self.args
        if not w:
            raise cmd.error("Illegal fix viscous command")
        gamma_one = self.number(w[0])
        self.gamma = np.full(sim.ntypes + 1, gamma_one)
        i = 1
        while i < len(w):
            if w[i] != "scale" or i + 3 > len(w):
                raise cmd.error("Illegal fix viscous command")
            itype = self.integer(w[i + 1])
            scale = self.number(w[i + 2])
            if itype <= 0 or itype > sim.ntypes:
                raise cmd.error("Illegal fix viscous command")
            self.gamma[itype] = gamma_one * scale
            i += 3

    def compiled_part(self, plan):
        return plan.add_atom_kernel(POST_FORCE, self.compiled_kernel, (self.groupbit,), self.gamma)

    def setup(self):
        self.post_force()

    def post_force(self):
        run_atom_kernel(self.compiled_kernel, self.sim.atoms, self.sim.dt, (self.groupbit,), self.gamma)
