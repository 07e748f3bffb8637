"""fix gravity: a constant acceleration on every atom of the group."""

import math

from ..engine.integrate import add_gravity
from ..registry import style
from .base import Fix


@style("fix", "gravity")
class FixGravity(Fix):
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

    def post_force(self):
        a = self.sim.atoms
        add_gravity(a.f, a.rmass, a.mask, self.groupbit, *self.acc)
