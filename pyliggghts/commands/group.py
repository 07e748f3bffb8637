"""The group command: named sets of atoms as bits of the per-atom mask."""

import numpy as np

from ..registry import command


def _ids(cmd, words, values):
    """Atoms whose ``values`` (types or ids) are listed, as numbers or LIGGGHTS ranges a:b."""
    sel = np.zeros(values.shape[0], dtype=bool)
    for word in words:
        try:
            if ":" in word:
                lo, hi = (int(p) for p in word.split(":")[:2])
                sel |= (values >= lo) & (values <= hi)
            else:
                sel |= values == int(word)
        except ValueError:
            raise cmd.error("Illegal group command") from None
    return sel


@command("group")
def group(ctx, cmd):
    sim = ctx.sim
    w = cmd.args
    if len(w) < 2:
        raise cmd.error("Illegal group command")
    name, style = w[0], w[1]
    if style == "delete":
        if name == "all":
            raise cmd.error("Cannot delete group all")
        if name not in sim.groups:
            raise cmd.error("Could not find group delete group ID")
        bit = sim.groups.pop(name)
        sim.atoms.mask[:] &= ~bit
        return
    a = sim.atoms
    if style == "type":
        sel = _ids(cmd, w[2:], a.type)
    elif style == "id":
        sel = _ids(cmd, w[2:], a.tag)
    elif style == "region":
        if len(w) != 3 or w[2] not in sim.regions:
            raise cmd.error("Group region ID does not exist")
        reg = sim.regions[w[2]]
        sel = np.all((a.x >= reg[:, 0]) & (a.x <= reg[:, 1]), axis=1)
    elif style in ("union", "intersect", "subtract"):
        bits = []
        for other in w[2:]:
            if other not in sim.groups:
                raise cmd.error("Group ID does not exist")
            bits.append(sim.groups[other])
        if not bits:
            raise cmd.error("Illegal group command")
        masks = [(a.mask & b) != 0 for b in bits]
        if style == "union":
            sel = np.logical_or.reduce(masks)
        elif style == "intersect":
            sel = np.logical_and.reduce(masks)
        else:
            sel = masks[0] & ~np.logical_or.reduce(masks[1:]) if len(masks) > 1 else masks[0]
    elif style == "empty":
        sel = np.zeros(a.n, dtype=bool)
    else:
        raise cmd.error("Illegal group command")
    bit = sim.add_group(name)
    a.mask[sel] |= bit
    ctx.message(f"{int(np.count_nonzero((a.mask & bit) != 0))} atoms in group {name}")
