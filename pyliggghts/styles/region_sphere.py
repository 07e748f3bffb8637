"""region sphere: a ball around a centre."""

import math

import numpy as np

from ..deck.signature import Arg, Float
from ..registry import style
from .region_base import Region


@style("region", "sphere")
class RegionSphere(Region):
    """region ID sphere x y z radius [keywords]"""

    args = (Arg("x", Float()), Arg("y", Float()), Arg("z", Float()), Arg("radius", Float()))

    def define(self, params, cmd):
        self.centre = self.scale * np.array([params.x, params.y, params.z])
        self._c = [float(v) for v in self.centre]
        self.radius = self.scale[0] * params.radius
        if self.radius < 0.0:
            raise cmd.error("Illegal region sphere command")
        self.set_extent(self.centre - self.radius, self.centre + self.radius)

    def inside(self, x):
        d = x - self.centre
        return np.sqrt(np.einsum("ij,ij->i", d, d)) <= self.radius

    def _r(self, p):
        c = self._c
        return math.sqrt((p[0] - c[0]) ** 2 + (p[1] - c[1]) ** 2 + (p[2] - c[2]) ** 2)

    def inside_point(self, px, py, pz):
        return self._r((px, py, pz)) <= self.radius

    def surface_interior(self, p, cut):
        r = self._r(p)
        if r > self.radius or r == 0.0:
            return False
        return self.radius - r < cut

    def surface_exterior(self, p, cut):
        r = self._r(p)
        if r < self.radius:
            return False
        return r - self.radius < cut
