"""Group functions of equal-style formulas: count(g), mass(g), xcm(g,dim), vcm(g,dim), fcm(g,dim),
bound(g,xmin…zmax), gyration(g), ke(g) — LIGGGHTS' group.cpp over the atoms of group g."""

import numpy as np

from ..errors import DeckError

DIMS = {"x": 0, "y": 1, "z": 2}
BOUNDS = {f"{c}{m}": (DIMS[c], m) for c in "xyz" for m in ("min", "max")}


def _mask(sim, group):
    bit = sim.groups.get(group)
    if bit is None:
        raise DeckError("Group ID in variable formula does not exist")
    return (sim.atoms.mask & bit) != 0


def _dim(word):
    if word not in DIMS:
        raise DeckError("Invalid group function in variable formula")
    return DIMS[word]


def evaluate(sim, name, args):
    if not args:
        raise DeckError("Invalid group function in variable formula")
    a = sim.atoms
    sel = _mask(sim, args[0])
    m = a.rmass[sel]
    if name == "count":
        return float(sel.sum())
    if name == "mass":
        return float(m.sum())
    if name in ("xcm", "vcm", "fcm") and len(args) == 2:
        d = _dim(args[1])
        if name == "fcm":
            return float(a.f[sel, d].sum())
        total = m.sum()
        if total == 0.0:
            return 0.0
        field = a.x if name == "xcm" else a.v
        return float((m * field[sel, d]).sum() / total)
    if name == "bound" and len(args) == 2:
        if args[1] not in BOUNDS:
            raise DeckError("Invalid group function in variable formula")
        d, which = BOUNDS[args[1]]
        if not sel.any():
            return 1.0e20 if which == "min" else -1.0e20
        return float(a.x[sel, d].min() if which == "min" else a.x[sel, d].max())
    if name == "gyration" and len(args) == 1:
        total = m.sum()
        if total == 0.0:
            return 0.0
        xcm = (m[:, None] * a.x[sel]).sum(axis=0) / total
        return float(np.sqrt((m * ((a.x[sel] - xcm) ** 2).sum(axis=1)).sum() / total))
    if name == "ke" and len(args) == 1:
        return float(0.5 * (m * (a.v[sel] ** 2).sum(axis=1)).sum())
    raise DeckError(f"Group function {name}() is not supported by pyliggghts")
