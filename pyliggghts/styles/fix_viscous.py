"""fix viscous: a drag force -gamma v on every atom of the group, gamma per atom type
(``fix ID group viscous gamma [scale type ratio ...]``)."""

import numpy as np

from ..deck.signature import Arg, Float, Int, Keyword, Messages, Signature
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


ILLEGAL = "Illegal fix viscous command"
SIGNATURE = Signature("fix viscous", messages=Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL),
                      args=(Arg("gamma", Float(), doc="the drag per velocity"),),
                      keywords=(Keyword("scale", (Int(), Float()), repeat="list", meta=("type", "ratio"),
                                        doc="gamma of that atom type times ratio"),))


@style("fix", "viscous")
class FixViscous(Fix):
    compiled_kernel = staticmethod(viscous_post_force)

    signature = SIGNATURE

    def style_error(self, text):
        return self.cmd.error(text)

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        gamma_one = self.params.gamma
        self.gamma = np.full(sim.ntypes + 1, gamma_one)
        for itype, scale in self.params.scale:
            if itype <= 0 or itype > sim.ntypes:
                raise cmd.error(ILLEGAL)
            self.gamma[itype] = gamma_one * scale

    def compiled_part(self, plan):
        return plan.add_atom_kernel(POST_FORCE, self.compiled_kernel, (self.groupbit,), self.gamma)

    def setup(self):
        self.post_force()

    def post_force(self):
        run_atom_kernel(self.compiled_kernel, self.sim.atoms, self.sim.dt, (self.groupbit,), self.gamma)
