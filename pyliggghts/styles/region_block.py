"""region block: an axis-aligned box, each bound a number, INF or EDGE (the box's side)."""

import numpy as np

from ..deck.signature import Arg
from ..registry import style
from .region_base import Bound, Region

_SIDES = ("xlo", "xhi", "ylo", "yhi", "zlo", "zhi")


@style("region", "block")
class RegionBlock(Region):
    """region ID block xlo xhi ylo yhi zlo zhi [keywords]"""

    args = tuple(Arg(name, Bound()) for name in _SIDES)

    def define(self, params, cmd):
        b = [self.bound(getattr(params, name), k // 2, k % 2, cmd) for k, name in enumerate(_SIDES)]
        self.lo = np.array(b[0::2])
        self.hi = np.array(b[1::2])
        if np.any(self.lo > self.hi):
            raise cmd.error("Illegal region block command")
        self._lo, self._hi = [float(v) for v in self.lo], [float(v) for v in self.hi]
        self.set_extent(self.lo, self.hi)

    def inside(self, x):
        return np.all((x >= self.lo) & (x <= self.hi), axis=1)

    def inside_point(self, px, py, pz):
        lo, hi = self._lo, self._hi
        return lo[0] <= px <= hi[0] and lo[1] <= py <= hi[1] and lo[2] <= pz <= hi[2]

    def surface_interior(self, p, cut):
        lo, hi = self._lo, self._hi
        if not self.inside_point(p[0], p[1], p[2]):
            return False
        return any(p[d] - lo[d] < cut or hi[d] - p[d] < cut for d in range(3))

    def surface_exterior(self, p, cut):
        lo, hi = self._lo, self._hi
        if any(p[d] <= lo[d] - cut or p[d] >= hi[d] + cut for d in range(3)):
            return False
        if all(lo[d] < p[d] < hi[d] for d in range(3)):
            return False
        # the nearest point of the block: a face, an edge or a corner
        d2 = 0.0
        for d in range(3):
            q = min(max(p[d], lo[d]), hi[d])
            d2 += (p[d] - q) ** 2
        return d2 ** 0.5 < cut
