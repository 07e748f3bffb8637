"""The simulation box and its boundaries, as LIGGGHTS' Domain handles them on one process.

Each side of the box is fixed (``f``), shrink-wrapped (``s``) or shrink-wrapped with a minimum
(``m``); ``boundary`` gives one or two letters per dimension (``f``, ``fs``, ``mf`` ...).

* When the box is created (``create_box``, ``read_data``) a shrink-wrapped side moves out by
  SMALL times the box length, and an ``m`` side remembers its bound as its minimum
  (Domain::set_initial_box).
* At the set-up of every run and at every neighbour rebuild, before atoms are exchanged, a
  shrink-wrapped side moves to the atoms' extent (their centres, and the nodes of every mesh) plus
  that same margin; an ``m`` side never moves inside its minimum (Domain::reset_box).
* Atoms outside the box after that are lost (Comm::exchange): only fixed sides can lose atoms.
* Periodic dimensions (``p``, also LIGGGHTS' default when a deck names no ``boundary``): at the
  set-up and at every neighbour rebuild, before the shrink-wrapped sides move, an atom outside
  the box along one of them comes back in by one box length and its image flag counts the
  crossing (Domain::pbc); ``read_data`` and ``create_atoms ... remap yes`` map positions into
  the box the same way (Domain::remap).  Contacts across the seam go through ghost images
  (engine/ghosts.py).
"""

import numpy as np
from numba import njit

from ..errors import DeckError

SMALL = 1.0e-4
MAX_IDS_SHOWN = 10


def sides(sim):
    """[(lo letter, hi letter)] per dimension of ``sim.boundary``."""
    out = []
    for spec in sim.boundary:
        spec = str(spec)
        out.append((spec[0], spec[1] if len(spec) > 1 else spec[0]))
    return out


def shrink_wrapped(sim):
    return any(letter in "sm" for pair in sides(sim) for letter in pair)


def set_initial_box(sim):
    """The box was just created from ``sim.box``: margins and minima of the shrink-wrapped sides."""
    lo, hi = (np.asarray(b, dtype=np.float64).copy() for b in sim.box)
    small = SMALL * (hi - lo)
    minimum = (lo.copy(), hi.copy())
    for d, (lo_side, hi_side) in enumerate(sides(sim)):
        if lo_side == "s":
            lo[d] -= small[d]
        if hi_side == "s":
            hi[d] += small[d]
    sim.box = (lo, hi)
    sim.box_small = small
    sim.box_minimum = minimum
    # LIGGGHTS' box_change: thermo styles one and multi add a Volume column
    sim.box_change = shrink_wrapped(sim)


def periodicity(sim):
    """Per dimension: whether it is periodic (``boundary p``; both sides are, or neither)."""
    return np.array([lo_side == "p" for lo_side, _ in sides(sim)], dtype=np.bool_)


@njit(cache=True)
def pbc(x, image, lo, hi, periodic):
    """Domain::pbc: an atom below a periodic dimension's lower side moves up by the box length
    (image flag one less), one at or above the upper side moves down (one more), kept at or
    above the lower side where rounding would leave it just below.  Returns whether any moved."""
    moved = False
    for i in range(x.shape[0]):
        for d in range(3):
            if not periodic[d]:
                continue
            prd = hi[d] - lo[d]
            if x[i, d] < lo[d]:
                x[i, d] += prd
                image[i, d] -= 1
                moved = True
            if x[i, d] >= hi[d]:
                x[i, d] -= prd
                x[i, d] = max(x[i, d], lo[d])
                image[i, d] += 1
                moved = True
    return moved


def remap(sim, x, image):
    """Domain::remap of positions ``x`` (rows) and their image flags, in place: along each
    periodic dimension as many box lengths as bring a position into [lo, hi)."""
    lo, hi = sim.box
    for d in np.flatnonzero(periodicity(sim)):
        prd = hi[d] - lo[d]
        for i in range(x.shape[0]):
            while x[i, d] < lo[d]:
                x[i, d] += prd
                image[i, d] -= 1
            while x[i, d] >= hi[d]:
                x[i, d] -= prd
                image[i, d] += 1
            x[i, d] = max(x[i, d], lo[d])


def reset_box(sim):
    """Domain::reset_box: move the shrink-wrapped sides to the atoms' (and meshes') extent."""
    if not shrink_wrapped(sim) or sim.box is None:
        return
    lo_ext = np.full(3, np.inf)
    hi_ext = np.full(3, -np.inf)
    a = sim.atoms
    if a.n:
        x = a.x[:a.n]
        lo_ext = np.minimum(lo_ext, x.min(axis=0))
        hi_ext = np.maximum(hi_ext, x.max(axis=0))
    for mesh in sim.meshes.values():  # FixMesh::box_extent: a mesh keeps its nodes inside the box
        nodes = np.asarray(mesh.nodes).reshape(-1, 3)
        if nodes.size:
            lo_ext = np.minimum(lo_ext, nodes.min(axis=0))
            hi_ext = np.maximum(hi_ext, nodes.max(axis=0))
    lo, hi = sim.box
    small = sim.box_small
    min_lo, min_hi = sim.box_minimum
    for d, (lo_side, hi_side) in enumerate(sides(sim)):
        if lo_side == "s":
            lo[d] = lo_ext[d] - small[d]
        elif lo_side == "m":
            lo[d] = min(lo_ext[d] - small[d], min_lo[d])
        if hi_side == "s":
            hi[d] = hi_ext[d] + small[d]
        elif hi_side == "m":
            hi[d] = max(hi_ext[d] + small[d], min_hi[d])
        if lo[d] > hi[d]:
            raise DeckError("Illegal simulation box")


def inside_box(sim):
    """Per atom: whether it lies in [lo, hi) in every non-periodic dimension (Comm::exchange
    keeps those; along a periodic one ``pbc`` has brought every atom in)."""
    a = sim.atoms
    lo, hi = sim.box
    x = a.x[:a.n]
    periodic = periodicity(sim)
    return np.all((x >= lo) & (x < hi) | periodic, axis=1)


def lost_message(step, tags):
    """The warning of one loss event: when, how many, which."""
    tags = sorted(int(t) for t in tags)
    n = len(tags)
    shown = " ".join(str(t) for t in tags[:MAX_IDS_SHOWN])
    more = f" and {n - MAX_IDS_SHOWN} more" if n > MAX_IDS_SHOWN else ""
    noun = "atom" if n == 1 else "atoms"
    ids = "id" if n == 1 else "ids"
    return f"Lost {n} {noun} at step {step} (outside a fixed boundary of the box): {ids} {shown}{more}"
