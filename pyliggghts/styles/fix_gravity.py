"""fix gravity: a constant acceleration on every atom of the group."""

import math

from ..engine.integrate import gravity_rows
from ..engine.stage_kernels import POST_FORCE, atom_kernel, run_atom_kernel
from ..registry import style
from .base import Fix


@atom_kernel
def gravity_post_force(lo, hi, x, v, omega, f, torque, radius, rmass, atype, mask, dt, ip, fp):
    """ip: the group bit; fp: the acceleration."""
    gravity_rows(lo, hi, f, rmass, mask, ip[0], fp[0], fp[1], fp[2])


@style("fix", "gravity")
class FixGravity(Fix):
    compiled_kernel = staticmethod(gravity_post_force)
    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        w = self.args
        if len(w) < 2:
            raise cmd.error("Illegal fix gravity command")
        if w[0].startswith("v_") or any(a.startswith("v_") for a in w[2:]):
            raise cmd.error("Fix gravity with variables is not supported by pyliggghts")
        magnitude = self.number(w[0])
        style_name = w[1]
        if style_name == "vector":
            if len(w) != 5:
                raise cmd.error("Illegal fix gravity command")
            xdir, ydir, zdir = (self.number(s) for s in w[2:5])
            length = math.sqrt(xdir * xdir + ydir * ydir + zdir * zdir)
            if length == 0.0:
                raise cmd.error("Gravity direction vector = 0")
            g = (xdir / length, ydir / length, zdir / length)
        elif style_name == "chute":
            if len(w) != 3:
                raise cmd.error("Illegal fix gravity command")
            phi, theta = 0.0, 180.0 - self.number(w[2])
            g = self._spherical(phi, theta)
        elif style_name == "spherical":
            if len(w) != 4:
                raise cmd.error("Illegal fix gravity command")
            g = self._spherical(self.number(w[2]), self.number(w[3]))
        else:
            raise cmd.error("Illegal fix gravity command")
        self.acc = tuple(magnitude * c for c in g)

    @staticmethod
    def _spherical(phi, theta):
        d = math.pi / 180.0
        return (math.sin(d * theta) * math.cos(d * phi), math.sin(d * theta) * math.sin(d * phi),
                math.cos(d * theta))

    def setup(self):
        self.post_force()

    def compiled_part(self, plan):
        return plan.add_atom_kernel(POST_FORCE, self.compiled_kernel, (self.groupbit,), self.acc)

    def post_force(self):
        run_atom_kernel(self.compiled_kernel, self.sim.atoms, self.sim.dt, (self.groupbit,), self.acc)
