"""The group command: named sets of atoms as bits of the per-atom mask."""

import numpy as np

from ..deck import numbers
from ..deck.signature import ID, Arg, Choice, GroupID, Messages, Signature, Value, Variants, Word
from ..errors import DeckError
from ..registry import command

ILLEGAL = "Illegal group command"


class IdRange(Value):
    """An atom type or id, or a range ``lo:hi`` of them: LIGGGHTS reads each with ``atoi``; a
    word with other characters than digits and signs is refused rather than read as 0."""

    meta = "n|lo:hi"

    def read(self, word):
        values = [numbers.int_word(p) for p in word.split(":")[:2]]
        if None in values:
            raise DeckError(ILLEGAL)
        lo, hi = values if len(values) == 2 else values * 2
        return lo, hi


def _ids(values, ranges):
    sel = np.zeros(values.shape[0], dtype=bool)
    for lo, hi in ranges:
        sel |= (values >= lo) & (values <= hi)
    return sel


_NAME = Arg("ID", GroupID())
_MESSAGES = Messages(too_few=ILLEGAL, unknown=ILLEGAL, too_many=ILLEGAL)


def _listing(style, value, missing=None):
    return Signature("group", args=(_NAME, Arg("style", Choice(style))), messages=_MESSAGES,
                     rest=Arg("values", value, missing=missing))


_REGION = "Group region ID does not exist"
SIGNATURE = Variants("group", at=1, least=2, missing=ILLEGAL, unknown=ILLEGAL, table={
    # LIGGGHTS reads no word after delete
    **{style: Signature("group", args=(_NAME, Arg("style", Choice(style))), messages=_MESSAGES,
                        rest=Arg("ignored", Word(), doc="not read")) for style in ("delete", "empty")},
    "type": _listing("type", IdRange()),
    "id": _listing("id", IdRange()),
    "region": Signature("group", args=(_NAME, Arg("style", Choice("region")), Arg("region-ID", ID(), attr="region")),
                        most=3, messages=Messages.wrong_count(_REGION)),
    **{style: _listing(style, GroupID(), ILLEGAL) for style in ("union", "intersect", "subtract")},
})


@command("group", SIGNATURE)
def group(ctx, cmd, params):
    sim = ctx.sim
    name, style = params.ID, params.variant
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
        sel = _ids(a.type, params.values)
    elif style == "id":
        sel = _ids(a.tag, params.values)
    elif style == "region":
        if params.region not in sim.regions:
            raise cmd.error(_REGION)
        reg = sim.regions[params.region]
        sel = reg.match(a.x)
    elif style in ("union", "intersect", "subtract"):
        bits = []
        for other in params.values:
            if other not in sim.groups:
                raise cmd.error("Group ID does not exist")
            bits.append(sim.groups[other])
        masks = [(a.mask & b) != 0 for b in bits]
        if style == "union":
            sel = np.logical_or.reduce(masks)
        elif style == "intersect":
            sel = np.logical_and.reduce(masks)
        else:
            sel = masks[0] & ~np.logical_or.reduce(masks[1:]) if len(masks) > 1 else masks[0]
    else:  # empty
        sel = np.zeros(a.n, dtype=bool)
    bit = sim.add_group(name)
    a.mask[sel] |= bit
    ctx.message(f"{int(np.count_nonzero((a.mask & bit) != 0))} atoms in group {name}")
