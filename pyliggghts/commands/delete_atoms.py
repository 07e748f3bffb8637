"""The delete_atoms command (LIGGGHTS' delete_atoms.cpp): ``group``, ``region``, ``overlap`` and
``porosity``, with ``compress`` (new ids 1..N) and ``mol``.

LIGGGHTS takes an atom out by copying the last atom into its slot, so the atoms after a deletion
are in another order than before, and ``compress yes`` numbers them in that order: pyliggghts
moves them the same way, so that the ids, a dump's order and the next ``delete_atoms overlap``
(which walks the atoms in that order) are LIGGGHTS'.
"""

import numpy as np

from ..deck import numbers
from ..deck.random_mars import RanMars
from ..deck.signature import ID, Arg, Choice, GroupID, Keyword, Messages, Signature, Variants, Word
from ..registry import command

ILLEGAL = "Illegal delete_atoms command"
_MESSAGES = Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL)
_YES_NO = Choice("yes", "no", message=ILLEGAL)
_OPTIONS = (Keyword("compress", _YES_NO, default="yes", doc="number the atoms left 1..N"),
            Keyword("mol", _YES_NO, default="no", doc="no molecules in a granular atom style"))


def _form(style, *args):
    return Signature("delete_atoms", args=(Arg("style", Choice(style)),) + args, keywords=_OPTIONS,
                     messages=_MESSAGES)


DELETE_ATOMS = Variants("delete_atoms", at=0, least=1, missing=ILLEGAL, unknown=ILLEGAL, table={
    "group": _form("group", Arg("group-ID", GroupID(), attr="group")),
    "region": _form("region", Arg("region-ID", ID(), attr="region")),
    "overlap": _form("overlap", Arg("cutoff", Word()), Arg("group1-ID", GroupID(), attr="group1"),
                     Arg("group2-ID", GroupID(), attr="group2")),
    "porosity": _form("porosity", Arg("region-ID", ID(), attr="region"), Arg("fraction", Word()),
                      Arg("seed", Word())),
})


def _before(ctx, cmd):
    if ctx.sim.box is None:
        raise cmd.error("Delete_atoms command before simulation box is defined")
    if not cmd.args:
        raise cmd.error(ILLEGAL)


def liggghts_order_after_delete(dlist):
    """The slots' new contents after LIGGGHTS' deletion loop: scanning up, each deleted slot takes
    the last atom (checked again if that one is deleted too).  The kept atoms below the new count
    stay; the holes there, from the bottom up, take the kept atoms above it from the top down."""
    n_keep = int(np.count_nonzero(~dlist))
    order = np.arange(n_keep)
    holes = np.flatnonzero(dlist[:n_keep])
    fillers = np.flatnonzero(~dlist[n_keep:])[::-1] + n_keep
    order[holes] = fillers
    return order


def _region(sim, cmd, name):
    region = sim.regions.get(name)
    if region is None or not hasattr(region, "match"):
        raise cmd.error("Could not find delete_atoms region ID")
    return region


def _overlap(ctx, cmd, params):
    sim = ctx.sim
    cut = numbers.numeric(params.cutoff)
    if params.group1 not in sim.groups or params.group2 not in sim.groups:
        raise cmd.error("Could not find delete_atoms group ID")
    ctx.write("System init for delete_atoms ...\n", log=False)
    if sim.pair is None:
        raise cmd.error("Delete_atoms requires a pair style be defined")
    a = sim.atoms
    from .box import UNITS_SKIN

    # a granular pair style's neighbour cutoff: the largest contact distance and the skin
    skin = sim.neighbor_skin if sim.neighbor_skin is not None else UNITS_SKIN[sim.units]
    if a.n and cut > 2.0 * float(a.radius.max()) * sim.contact_distance_factor + skin:
        raise cmd.error("Delete_atoms cutoff > neighbor cutoff")
    in1 = (a.mask & sim.groups[params.group1]) != 0
    in2 = (a.mask & sim.groups[params.group2]) != 0
    # LIGGGHTS walks the atoms in order: one of group 1 goes when a neighbour of group 2 has not
    # gone (yet).  A neighbour after it has not been walked: such an atom goes whatever comes
    # before, and only the atoms whose neighbours of group 2 all come before it wait their turn
    i_of, j_of = close_pairs(a.x, cut)
    pair = in1[i_of] & in2[j_of]
    i_of, j_of = i_of[pair], j_of[pair]
    dlist = np.zeros(a.n, dtype=bool)
    dlist[i_of[j_of > i_of]] = True
    lower = ~dlist[i_of]
    i_of, j_of = i_of[lower], j_of[lower]
    starts = np.searchsorted(i_of, np.arange(a.n + 1))
    for i in np.unique(i_of):
        if not dlist[j_of[starts[i]:starts[i + 1]]].all():
            dlist[i] = True
    return dlist


def close_pairs(x, cut):
    """Every ordered pair (i, j), i != j, closer than ``cut``, sorted by i: the atoms binned in
    cells of the cutoff's size, each cell's atoms against those of the 27 cells around it."""
    n = len(x)
    if n == 0 or cut <= 0.0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    cell = np.floor((x - x.min(axis=0)) / cut).astype(np.int64)
    dims = cell.max(axis=0) + 3  # a margin so that the cells around stay apart
    key = ((cell[:, 0] + 1) * dims[1] + cell[:, 1] + 1) * dims[2] + cell[:, 2] + 1
    order = np.argsort(key, kind="stable")
    sorted_keys = key[order]
    ncells = int(dims.prod())
    dense = ncells <= 8 * n + 4096  # a table of every cell's first atom, when it is not too large
    if dense:
        first_of = np.searchsorted(sorted_keys, np.arange(ncells + 1))
    found_i, found_j = [], []
    for ox in (-1, 0, 1):
        for oy in (-1, 0, 1):
            for oz in (-1, 0, 1):
                other = key + (ox * dims[1] + oy) * dims[2] + oz
                if dense:
                    lo, hi = first_of[other], first_of[other + 1]
                else:
                    lo = np.searchsorted(sorted_keys, other, side="left")
                    hi = np.searchsorted(sorted_keys, other, side="right")
                counts = hi - lo
                i = np.repeat(np.arange(n), counts)
                first = np.repeat(lo - np.cumsum(counts) + counts, counts)
                j = order[first + np.arange(len(i))]
                d = x[i] - x[j]
                close = ((d * d).sum(axis=1) < cut * cut) & (i != j)
                found_i.append(i[close])
                found_j.append(j[close])
    i, j = np.concatenate(found_i), np.concatenate(found_j)
    by_i = np.argsort(i, kind="stable")
    return i[by_i], j[by_i]


@command("delete_atoms", DELETE_ATOMS, before=_before)
def delete_atoms(ctx, cmd, params):
    sim = ctx.sim
    a = sim.atoms
    before = a.n
    style = params.variant
    if style == "group":
        if params.group not in sim.groups:
            raise cmd.error("Could not find delete_atoms group ID")
        dlist = (a.mask & sim.groups[params.group]) != 0
    elif style == "region":
        dlist = np.asarray(_region(sim, cmd, params.region).match(a.x), dtype=bool)
    elif style == "overlap":
        dlist = _overlap(ctx, cmd, params)
    else:
        region = _region(sim, cmd, params.region)
        fraction = numbers.numeric(params.fraction)
        random = RanMars(numbers.atoi(params.seed))
        inside = np.asarray(region.match(a.x), dtype=bool)
        draws = np.array([random.uniform() for _ in range(int(np.count_nonzero(inside)))])
        dlist = np.zeros(a.n, dtype=bool)
        dlist[inside] = draws <= fraction  # one draw per atom in the region, in the atoms' order
    if params.mol == "yes" and style == "region" and dlist.any():
        raise cmd.error("delete_atoms mol yes needs molecule IDs, which a granular atom style has not")
    order = liggghts_order_after_delete(dlist)
    keep = ~dlist
    holders = [fix for fix in sim.fixes if getattr(fix, "atoms_removed", None) is not None]
    for fix in holders:  # the styles that keep per-atom rows drop the deleted atoms' rows
        fix.atoms_removed(keep)
    a.remove(keep)
    # then LIGGGHTS' slots: the order its later commands (overlap, compress, a dump) walk.  A
    # style's per-atom rows follow removals only: with such a style the atoms keep their order,
    # and only their new ids are LIGGGHTS'
    rank = np.cumsum(keep) - 1
    slots = rank[order]
    if holders:
        if params.compress == "yes":
            a.tag[slots] = np.arange(1, a.n + 1)
    else:
        for name in list(a._data):
            a._data[name][:a.n] = a._data[name][slots]
        a._refresh_views()
        if params.compress == "yes":
            a.tag[:] = np.arange(1, a.n + 1)
    sim.natoms_original = a.n
    ctx.message(f"Deleted {before - a.n} atoms, new total = {a.n}")
