"""Ghost images of the atoms near periodic sides (LIGGGHTS' Comm::borders on one process).

Along each periodic dimension, in the order x, y, z, every atom (the ghosts made along the
dimensions before included, which gives the edge and corner images) within the ghost cut-off of
a side gets an image one box length beyond the other side.  The ghosts live in the rows of the
atom arrays after the owned atoms (``AtomState``'s spare capacity), so that the neighbour list
and the pair style take them as any other atom: a pair (i, ghost of j) is a contact across the
seam, with the same (tag, tag) history key as the pair (i, j), so that a contact that moves
across a side stays the same contact.

Each step the ghosts take their owners' positions (plus their shift), velocities and spins
before the pair forces (``forward``, Comm::forward_comm), and the forces and torques the pair
style put on them go back to their owners after it (``reverse``, Comm::reverse_comm).  A deck
without a periodic dimension makes no ghost, and both are loops of no rows.
"""

import numpy as np
from numba import njit

from ..errors import DeckError

# the per-atom fields a ghost copies from its owner once, when it is made
_COPIED = ("v", "omega", "radius", "density", "rmass", "type", "tag", "mask", "image")


@njit(cache=True)
def _count_borders(x, n, lo, hi, periodic, cut):
    """How many ghosts ``_make_borders`` makes: a ghost made along one dimension has its owner's
    coordinates along the later ones, so each owned atom counts as many times as it has rows."""
    rows = np.ones(n, np.int64)
    for d in range(3):
        if not periodic[d]:
            continue
        for i in range(n):
            images = 1
            if x[i, d] < lo[d] + cut:
                images += 1
            if x[i, d] >= hi[d] - cut:
                images += 1
            rows[i] *= images
    return rows.sum() - n


@njit(cache=True)
def _make_borders(x, n, lo, hi, periodic, cut, owner, shift):
    """Ghost positions into x[n:], their owners (owned atom indices) and shifts (box lengths)."""
    total = n
    for d in range(3):
        if not periodic[d]:
            continue
        prd = hi[d] - lo[d]
        top = total
        for i in range(top):
            o = i if i < n else owner[i - n]
            for side in range(2):
                if side == 0 and not x[i, d] < lo[d] + cut:
                    continue
                if side == 1 and not x[i, d] >= hi[d] - cut:
                    continue
                g = total - n
                owner[g] = o
                for k in range(3):
                    shift[g, k] = 0.0 if i < n else shift[i - n, k]
                shift[g, d] += prd if side == 0 else -prd
                for k in range(3):
                    x[total, k] = x[o, k] + shift[g, k]
                total += 1
    return total - n


@njit(cache=True)
def forward(x, v, omega, f, torque, n, owner, shift):
    """Comm::forward_comm: each ghost at its owner's position plus its shift, with its owner's
    velocity and spin, and no force yet."""
    for g in range(owner.shape[0]):
        k = n + g
        o = owner[g]
        for d in range(3):
            x[k, d] = x[o, d] + shift[g, d]
            v[k, d] = v[o, d]
            omega[k, d] = omega[o, d]
            f[k, d] = 0.0
            torque[k, d] = 0.0


@njit(cache=True)
def reverse(f, torque, n, owner):
    """Comm::reverse_comm: the forces and torques on the ghosts added to their owners."""
    for g in range(owner.shape[0]):
        k = n + g
        o = owner[g]
        for d in range(3):
            f[o, d] += f[k, d]
            torque[o, d] += torque[k, d]


class Ghosts:
    """The ghosts of the last rebuild: ``owner[g]`` and ``shift[g]`` of ghost g (row n + g)."""

    def __init__(self):
        self.owner = np.zeros(0, np.int64)
        self.shift = np.zeros((0, 3))
        self.n = 0  # the owned atoms they were made for

    @property
    def count(self):
        return self.owner.shape[0]

    def borders(self, sim, periodic, cut, positions=None):
        """Comm::borders: the ghosts of the owned atoms within ``cut`` of a periodic side (of their
        ``positions``, when given, instead: those of the rebuild a restart file continues), at
        their owners' current positions."""
        a = sim.atoms
        n = a.n
        if not periodic.any() or n == 0:
            self.owner, self.shift, self.n = self.owner[:0], self.shift[:0], n
            return
        lo, hi = (np.asarray(b, dtype=np.float64) for b in sim.box)
        for d in np.flatnonzero(periodic):
            # a periodic length of less than two cut-offs would put two images of one atom, or
            # one of the atom itself, within reach of another: one ghost layer would miss them
            if hi[d] - lo[d] < 2.0 * cut:
                raise DeckError(f"Periodic box length in {'xyz'[d]} ({hi[d] - lo[d]:g}) is less than twice the "
                                f"neighbor cutoff ({cut:g}): pyliggghts does not support a periodic box that short "
                                "yet")
        at = a.x if positions is None else positions
        count = _count_borders(at, n, lo, hi, periodic, cut)
        a.grow(n + count)
        owner = np.empty(count, np.int64)
        shift = np.empty((count, 3))
        rows = np.empty((n + count, 3))
        rows[:n] = at
        made = _make_borders(rows, n, lo, hi, periodic, cut, owner, shift)
        full = a._data
        self.owner, self.shift, self.n = owner[:made], shift[:made], n
        for name in _COPIED:
            arr = full[name]
            arr[n:n + made] = arr[self.owner]
        self.forward_all(sim)

    def extended(self, sim, name):
        """The field ``name`` of the owned atoms and then the ghosts (a view)."""
        return sim.atoms._data[name][:self.n + self.count]

    def forward_all(self, sim):
        e = self.extended
        forward(e(sim, "x"), e(sim, "v"), e(sim, "omega"), e(sim, "f"), e(sim, "torque"), self.n, self.owner,
                self.shift)

    def reverse_all(self, sim):
        reverse(self.extended(sim, "f"), self.extended(sim, "torque"), self.n, self.owner)
