"""region cylinder: a right circular cylinder along x, y or z, closed by two planes."""

import math

import numpy as np

from ..deck.signature import Arg, Choice, Float
from ..registry import style
from .region_base import Bound, Region

_OTHERS = {"x": (1, 2), "y": (0, 2), "z": (0, 1)}


@style("region", "cylinder")
class RegionCylinder(Region):
    """region ID cylinder dim c1 c2 radius lo hi [keywords]"""

    args = (Arg("dim", Choice("x", "y", "z", message="Illegal region cylinder command")), Arg("c1", Float()),
            Arg("c2", Float()), Arg("radius", Float()), Arg("lo", Bound()), Arg("hi", Bound()))

    def define(self, params, cmd):
        axis = "xyz".index(params.dim)
        b1, b2 = _OTHERS[params.dim]
        self.axis, self.b1, self.b2 = axis, b1, b2
        self.c1 = self.scale[b1] * params.c1
        self.c2 = self.scale[b2] * params.c2
        # LIGGGHTS scales the radius by the x spacing whatever the axis
        self.radius = self.scale[0] * params.radius
        self.lo = self.bound(params.lo, axis, 0, cmd)
        self.hi = self.bound(params.hi, axis, 1, cmd)
        if self.radius <= 0.0:
            raise cmd.error("Illegal region cylinder command")
        lo, hi = np.zeros(3), np.zeros(3)
        lo[axis], hi[axis] = self.lo, self.hi
        lo[b1], hi[b1] = self.c1 - self.radius, self.c1 + self.radius
        lo[b2], hi[b2] = self.c2 - self.radius, self.c2 + self.radius
        self.set_extent(lo, hi)

    def inside(self, x):
        d1 = x[:, self.b1] - self.c1
        d2 = x[:, self.b2] - self.c2
        a = x[:, self.axis]
        return (np.sqrt(d1 * d1 + d2 * d2) <= self.radius) & (a >= self.lo) & (a <= self.hi)

    def inside_point(self, px, py, pz):
        p = (px, py, pz)
        d1 = p[self.b1] - self.c1
        d2 = p[self.b2] - self.c2
        a = p[self.axis]
        return math.sqrt(d1 * d1 + d2 * d2) <= self.radius and self.lo <= a <= self.hi

    def surface_interior(self, p, cut):
        d1 = p[self.b1] - self.c1
        d2 = p[self.b2] - self.c2
        r = math.sqrt(d1 * d1 + d2 * d2)
        a = p[self.axis]
        if r > self.radius or a < self.lo or a > self.hi:
            return False
        return (self.radius - r < cut and r > 0.0) or a - self.lo < cut or self.hi - a < cut

    def surface_exterior(self, p, cut):
        d1 = p[self.b1] - self.c1
        d2 = p[self.b2] - self.c2
        r = math.sqrt(d1 * d1 + d2 * d2)
        a = p[self.axis]
        if r >= self.radius + cut or a <= self.lo - cut or a >= self.hi + cut:
            return False
        if r < self.radius and self.lo < a < self.hi:
            return False
        # the nearest point of the cylinder: its mantle, an end plane or a rim
        if r > self.radius:
            q1, q2 = self.c1 + d1 * self.radius / r, self.c2 + d2 * self.radius / r
        else:
            q1, q2 = p[self.b1], p[self.b2]
        qa = min(max(a, self.lo), self.hi)
        dist = math.sqrt((p[self.b1] - q1) ** 2 + (p[self.b2] - q2) ** 2 + (a - qa) ** 2)
        return dist < cut

