"""The table of contact sub-models: one entry per sub-model and slot (``entry.SubModel``).

The entries are declared by the sub-models' own modules, next to their kernels, and collected
here, with the ``off`` choices of the slots that have one.  Everything else reads this table:

* the parser (``granular_args.py``): the words ``pair_style gran`` and ``fix wall/gran`` accept
  after ``model``, ``tangential``, ``cohesion``, ``rolling_friction`` and ``surface``, and the
  settings each choice brings;
* the material mixing (``engine/materials.py``): the ``fix property/global`` values a choice asks
  for, in LIGGGHTS' order and with its caller's name, and the mixed rows it reads;
* the kernels (``granular_model.py``): the layout of the int64 ``flags`` array (one code per
  slot, then one value per setting pyliggghts acts on), which codes exist (``check_law``: an
  unknown code is an error), and the codes the dispatch branches on;
* the sizes: the history values per contact, the number of flags.

Adding a sub-model: write its module (kernel and ``ENTRY``), list it in ``MODULES``, and add its
branch to the dispatch in ``granular_model.resolve_contact`` (``tests/test_contact_table.py``
checks that every entry is dispatched to its own kernel).
"""

from . import (
    normal_hertz,
    normal_hooke,
    surface_default,
    surface_multicontact,
    tangential_history,
    tangential_no_history,
)
from .entry import KEYWORD, SLOTS, SubModel

MODULES = (normal_hertz, normal_hooke, tangential_history, tangential_no_history, surface_default,
           surface_multicontact)

# the choices that switch a slot off (no kernel, nothing to read)
OFF = (SubModel("tangential", "off", 2), SubModel("cohesion", "off", 0), SubModel("rolling", "off", 0))

ENTRIES = tuple(m.ENTRY for m in MODULES) + OFF

# slot -> {name: entry}
BY_SLOT = {slot: {e.name: e for e in ENTRIES if e.slot == slot} for slot in SLOTS}
# what a slot is when the deck does not name it (LIGGGHTS' defaults: everything off, surface default)
DEFAULT = {"normal": "off", "tangential": "off", "cohesion": "off", "rolling": "off", "surface": "default"}

# the mixed per-type-pair values the kernels read: rows of ``mat[row, itype, jtype]``
# (LIGGGHTS' property registry names; engine/materials.py mixes them)
MIXED = ("Yeff", "Geff", "betaeff", "coeffFrict", "coeffRestLog")
ROW = {name: k for k, name in enumerate(MIXED)}
N_MAT = len(MIXED)

# the flags array: the code of each slot, then the settings the kernels act on
SLOT_FLAG = {slot: k for k, slot in enumerate(SLOTS)}
SETTINGS = {}  # name -> Setting (the first entry's), for the settings pyliggghts acts on
for _e in ENTRIES:
    for _s in _e.settings:
        if _s.supported:
            SETTINGS.setdefault(_s.name, _s)
SETTING_FLAG = {name: len(SLOTS) + k for k, name in enumerate(SETTINGS)}
N_FLAGS = len(SLOTS) + len(SETTINGS)
# how many codes each slot has (codes run 0, 1, … within a slot)
N_CODES = tuple(len(BY_SLOT[slot]) for slot in SLOTS)


def _check():
    for slot in SLOTS:
        codes = sorted(e.code for e in BY_SLOT[slot].values())
        if codes != list(range(len(codes))):
            raise RuntimeError(f"contact sub-models of slot {slot}: codes {codes} are not 0..{len(codes) - 1}")
    names = [(e.slot, e.name) for e in ENTRIES]
    if len(set(names)) != len(names):
        raise RuntimeError("a contact sub-model is in the table twice")
    for e in ENTRIES:
        if not set(e.parameters) <= set(MIXED):
            raise RuntimeError(f"{e.caller} reads rows {e.parameters} that are not all in MIXED")
    for slot, name in DEFAULT.items():
        if slot != "normal" and name not in BY_SLOT[slot]:
            raise RuntimeError(f"the default {KEYWORD[slot]} {name} is not in the table")


_check()


def entry(slot, name):
    """The entry of sub-model ``name`` of ``slot``, or None."""
    return BY_SLOT[slot].get(name)


def setting_owners(name):
    """The entries that have setting ``name``."""
    return [e for e in ENTRIES if any(s.name == name for s in e.settings)]
