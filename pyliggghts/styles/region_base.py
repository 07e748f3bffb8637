"""What every region style shares (LIGGGHTS' Region): its keywords, ``match`` with ``side``,
the bounding box, and the random points and volume estimates that insertion draws from it.

A style is a subclass in its own module, registered with ``@style("region", "name")``; it gives
``args`` (the words after ``region ID style``, before the keywords), ``define(params, cmd)``
(its geometry, and the bounding box when ``side in``), ``inside(x)`` for an (n, 3) array,
``inside_point(x, y, z)``, and ``surface_interior(p, cut)`` / ``surface_exterior(p, cut)``
(whether the surface lies within ``cut`` of the point ``p`` from inside / outside).

Each region owns a generator (``seed``, default 3012211, as LIGGGHTS): its random points and
its Monte Carlo volume draw from it in LIGGGHTS' order, x then y then z per try, so that an
insertion into it repeats LIGGGHTS' points.  One process: the subdomain is the whole box.
"""

import numpy as np

from ..deck import numbers
from ..deck.signature import ID, Arg, Choice, Float, Keyword, Messages, Signature, StyleName, Value, Word
from ..engine.random_park import RanPark, check_seed

ILLEGAL = "Illegal region command"
BIG = 1.0e20  # LIGGGHTS' INF bound
DEFAULT_SEED = 3012211

HEAD_ARGS = (Arg("ID", ID(), attr="id"), Arg("style", StyleName()))


class Bound(Value):
    """A bound that may be ``INF`` (±1e20) or ``EDGE`` (the box's side), else a float."""

    meta = "float|INF|EDGE"

    def read(self, word):
        return word if word in ("INF", "EDGE") else numbers.numeric(word)


def _refused_dynamic(params, tail):
    return "Region move and rotate are not supported by pyliggghts yet (a dynamic region)"


COMMON_KEYWORDS = (
    Keyword("units", Choice("box", "lattice", message=ILLEGAL), default="lattice",
            doc="lattice: the lengths are in lattice spacings (LIGGGHTS' default)"),
    Keyword("side", Choice("in", "out", message=ILLEGAL), default="in"),
    Keyword("move", _refused_dynamic, meta=("v_x", "v_y", "v_z"), doc="refused: dynamic regions"),
    Keyword("rotate", _refused_dynamic, meta=("v_theta", "Px", "Py", "Pz", "Rx", "Ry", "Rz"),
            doc="refused: dynamic regions"),
    Keyword("seed", Word(), default=str(DEFAULT_SEED), doc="the seed of the region's random points, a prime > 10000"),
    Keyword("volume_limit", Float(), default=1.0e-10),
)


def region_signature(args):
    return Signature("region", args=HEAD_ARGS + tuple(args), keywords=COMMON_KEYWORDS,
                     messages=Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL))


class Region:
    style_name = None
    args = ()
    signature = None

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        if cls.args:
            cls.signature = region_signature(cls.args)

    def __init__(self, sim, cmd):
        params = self.signature.parse(cmd.args, cmd, cmd.error)
        self.sim = sim
        self.id = params.id
        self.style = params.style
        self.interior = params.side == "in"
        self.random = RanPark(check_seed(numbers.atoi(params.seed), cmd))
        self.volume_limit = params.volume_limit
        self.scale = self._scale(sim, params.units)
        self.bboxflag = False
        self.extent_lo = np.full(3, -BIG)
        self.extent_hi = np.full(3, BIG)
        self.define(params, cmd)

    @staticmethod
    def _scale(sim, units):
        """Lattice spacings for ``units lattice``; LIGGGHTS' default lattice (``none 1``) has 1."""
        if units == "box":
            return np.ones(3)
        lattice = getattr(sim, "lattice", None)
        if lattice is None:
            return np.ones(3)
        return np.array([lattice.xlattice, lattice.ylattice, lattice.zlattice], dtype=np.float64)

    def bound(self, word, dim, side, cmd):
        """A bound of dimension ``dim`` (``side`` 0 low, 1 high), INF and EDGE resolved."""
        if isinstance(word, str):
            if self.sim.box is None:
                raise cmd.error("Cannot use region INF or EDGE when box does not exist")
            if word == "INF":
                return BIG if side else -BIG
            return float(self.sim.box[side][dim])
        return self.scale[dim] * word

    def set_extent(self, lo, hi):
        """The bounding box, which LIGGGHTS gives a region only when it is ``side in``."""
        if self.interior:
            self.bboxflag = True
            self.extent_lo = np.asarray(lo, dtype=np.float64)
            self.extent_hi = np.asarray(hi, dtype=np.float64)

    # ---- what a style defines ----------------------------------------------------------------
    def define(self, params, cmd):
        raise NotImplementedError

    def inside(self, x):
        raise NotImplementedError

    def inside_point(self, px, py, pz):
        return bool(self.inside(np.array([[px, py, pz]]))[0])

    def surface_interior(self, p, cut):
        raise NotImplementedError

    def surface_exterior(self, p, cut):
        raise NotImplementedError

    # ---- LIGGGHTS' Region::match and its variants --------------------------------------------
    def match(self, x):
        """Every point of the (n, 3) array ``x`` that the region holds, ``side`` applied (a point
        on the surface belongs to the inside, so not to a ``side out`` region)."""
        return self.inside(np.asarray(x, dtype=np.float64).reshape(-1, 3)) == self.interior

    def match_point(self, p):
        return self.inside_point(p[0], p[1], p[2]) == self.interior

    def match_cut(self, p, cut):
        return self.surface_interior(p, cut) if self.interior else self.surface_exterior(p, cut)

    def match_shrinkby_cut(self, p, cut):
        return self.match_point(p) and not self.match_cut(p, cut)

    def match_expandby_cut(self, p, cut):
        near = self.surface_exterior(p, cut) if self.interior else self.surface_interior(p, cut)
        return self.match_point(p) or near

    # ---- random points and volume --------------------------------------------------------------
    def _random_bounds(self, sim, subdomain):
        if not self.bboxflag:
            raise self._error("Impossible to generate random points on region with incomputable bounding box")
        lo, hi = self.extent_lo.copy(), self.extent_hi.copy()
        if subdomain and sim.box is not None:
            lo = np.maximum(lo, np.asarray(sim.box[0], dtype=np.float64))
            hi = np.minimum(hi, np.asarray(sim.box[1], dtype=np.float64))
            if np.any(lo >= hi):
                raise self._error("Impossible to generate random points on wrong sub-domain")
        return [float(v) for v in lo], [float(v) for v in hi - lo]

    def _draw(self, lo, diff):
        u = self.random.uniform
        return np.array([lo[0] + u() * diff[0], lo[1] + u() * diff[1], lo[2] + u() * diff[2]])

    def generate_random(self, sim, subdomain=True):
        lo, diff = self._random_bounds(sim, subdomain)
        while True:
            p = self._draw(lo, diff)
            if self.match_point(p):
                return p

    def generate_random_shrinkby_cut(self, sim, cut, subdomain=True):
        """A point inside the region no nearer to its surface than ``cut`` (all_in insertion)."""
        lo, diff = self._random_bounds(sim, subdomain)
        if np.any(self.extent_hi - self.extent_lo < 2.0 * cut):
            raise self._error("Impossible to generate random points within region - region too small "
                              "(smaller than twice the particle cutoff)")
        while True:
            p = self._draw(lo, diff)
            if self.match_point(p) and not self.match_cut(p, cut):
                return p

    def generate_random_expandby_cut(self, sim, cut, subdomain=True):
        lo, diff = self._random_bounds(sim, subdomain)
        while True:
            p = self._draw(lo, diff)
            if self.match_expandby_cut(p, cut):
                return p

    def volume_mc(self, sim, n_test, cutflag, cut):
        """LIGGGHTS' Monte Carlo volume: ``n_test`` points of the bounding box that lie in the
        box, counted when the region holds them (and, with ``cutflag``, when no surface is
        within ``cut``: the volume a particle's centre can take).  Returns (global, local)."""
        if not self.bboxflag:
            raise self._error("Unable to calculate region volume. Region needs to have existing bounding box")
        lo = [float(v) for v in self.extent_lo]
        diff = [float(v) for v in self.extent_hi - self.extent_lo]
        blo = [float(v) for v in sim.box[0]]
        bhi = [float(v) for v in sim.box[1]]
        n_in_global = n_in_local = 0
        u = self.random.uniform
        for _ in range(n_test):
            p = (lo[0] + u() * diff[0], lo[1] + u() * diff[1], lo[2] + u() * diff[2])
            if not (blo[0] <= p[0] <= bhi[0] and blo[1] <= p[1] <= bhi[1] and blo[2] <= p[2] <= bhi[2]):
                continue
            if self.match_point(p):
                n_in_global += 1
                if not cutflag or not self.match_cut(p, cut):
                    n_in_local += 1
        if n_in_global == 0:
            raise self._error(
                "Unable to calculate region volume. Possible sources of error: \n"
                "   (a) region volume is too small or out of domain (you may want to increase the 'volume_limit' "
                "in the input script)\n   (b) particles for insertion are too large when using all_in yes\n"
                "   (c) region is 2d, but should be 3d")
        vol_bbox = diff[0] * diff[1] * diff[2]
        vol_global = n_in_global / n_test * vol_bbox
        vol_local = n_in_local / n_test * vol_bbox
        if vol_local < self.volume_limit:
            raise self._error(
                "Unable to calculate region volume. Possible sources of error: \n"
                "   (a) region volume is too small or out of domain (you may want to decrease the 'volume_limit' "
                "in the input script)\n   (b) particles for insertion are too large when using all_in yes\n"
                "   (c) region is 2d, but should be 3d\n")
        return vol_global, vol_local * (vol_global / vol_local)

    def _error(self, text):
        from ..errors import DeckError

        return DeckError(text)


__all__ = ["BIG", "Bound", "COMMON_KEYWORDS", "ILLEGAL", "Region", "region_signature"]
