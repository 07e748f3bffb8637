"""Atoms added during a run (an insertion fix's pre_exchange), and the styles that follow them.

LIGGGHTS' ParticleToInsert::insert and Atom::tag_extend: the new atoms are appended, in the order
they were placed, and take the tags after the largest one (with ``compress``, every atom is
numbered again from 1 first, in index order).  Each fix with per-atom state hears of it through
its ``atoms_added(n_before)`` hook (the new atoms are ``n_before..n-1``), as ``atoms_removed``
tells of lost atoms; the pair list keeps its history by tags and is rebuilt right after.
"""

import numpy as np


def insert_atoms(sim, fields, compress=False):
    """Append the atoms of ``fields`` (arrays of one length: x, v, omega, radius, density, rmass,
    type, mask); returns the index range of the new atoms."""
    a = sim.atoms
    count = len(fields["radius"])
    n_before = a.n
    if compress and a.n:
        a.tag[:] = np.arange(1, a.n + 1, dtype=np.int64)
    if count == 0:
        return n_before, n_before
    first = int(a.tag.max()) + 1 if a.n else 1
    rows = dict(fields)
    rows["tag"] = np.arange(first, first + count, dtype=np.int64)
    for name in ("f", "torque"):
        rows.setdefault(name, np.zeros((count, 3)))
    rows.setdefault("image", np.zeros((count, 3), dtype=np.int32))
    lo, hi = a.add(**rows)
    for fix in sim.fixes:
        hook = getattr(fix, "atoms_added", None)
        if hook is not None:
            hook(n_before)
    return lo, hi
