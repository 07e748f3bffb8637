"""The contact-model words shared by ``pair_style gran`` and ``fix wall/gran``, read through the
table of sub-models (``table.py``) in LIGGGHTS' order:

    [model M] [tangential T] [cohesion C] [rolling_friction R] [surface S]

then, after the style's own keywords (``fix wall/gran``: ``primitive …``, ``mesh …``), the
settings of the sub-models chosen, ``keyword on|off`` in any order (``limitForce on``).

A word the table has is accepted; a LIGGGHTS 3.8 sub-model that pyliggghts lacks
(``cohesion sjkr``) is refused as one (``pyliggghts/data/liggghts_names.txt``); any other word
gets LIGGGHTS' own message.
"""

import difflib

import numpy as np

from ...registry import liggghts_names
from .entry import KEYWORD, SLOTS
from .table import BY_SLOT, DEFAULT, N_FLAGS, SETTING_FLAG, SETTINGS, SLOT_FLAG, entry, setting_owners

INVALID = "Invalid model specified (check for typos and enable at least one model)"
ON_OFF = ("on", "off")


class GranularModel:
    """The sub-model of each slot (table entries) and the values of their settings."""

    def __init__(self, normal="hertz", tangential="history", surface="default", cohesion="off", rolling="off",
                 settings=None):
        names = {"normal": normal, "tangential": tangential, "cohesion": cohesion, "rolling": rolling,
                 "surface": surface}
        self.entries = {slot: BY_SLOT[slot][names[slot]] for slot in SLOTS}
        self.settings = self.default_settings()
        self.settings.update(settings or {})

    def default_settings(self):
        return {s.name: s.default for slot in SLOTS for s in self.entries[slot].settings}

    normal = property(lambda self: self.entries["normal"].name)
    tangential = property(lambda self: self.entries["tangential"].name)
    cohesion = property(lambda self: self.entries["cohesion"].name)
    rolling = property(lambda self: self.entries["rolling"].name)
    surface = property(lambda self: self.entries["surface"].name)

    @property
    def history_values(self):
        """Per-contact history values the sub-models keep besides the surface model's record
        (the tangential spring's shearx, sheary, shearz)."""
        return sum(self.entries[slot].history for slot in SLOTS if slot != "surface")

    def flags(self):
        """The int64 array the kernels read: each slot's code, then the settings they act on."""
        out = np.zeros(N_FLAGS, dtype=np.int64)
        for slot in SLOTS:
            out[SLOT_FLAG[slot]] = self.entries[slot].code
        for name, setting in SETTINGS.items():
            out[SETTING_FLAG[name]] = int(self.settings.get(name, setting.default))
        return out

    def describe(self):
        return f"model {self.normal} tangential {self.tangential} surface {self.surface}"


def _unknown(keyword, name, slot):
    near = difflib.get_close_matches(name, sorted(BY_SLOT[slot]) + sorted(liggghts_names(keyword)), n=1,
                                     cutoff=0.6)
    text = f"{INVALID}: {keyword} {name}"
    return text + (f" (did you mean {near[0]}?)" if near else "")


def parse_models(words, start, error):
    """Read the sub-model words from ``words[start]``; return (GranularModel, next index).

    ``error(text)`` makes the style's DeckError.  Stops at the first word that is not the next
    slot keyword, so that the style goes on with its own keywords and the settings.
    """
    i = start
    named = {}
    for slot in SLOTS:
        if i + 1 < len(words) and words[i] == KEYWORD[slot]:
            named[slot] = words[i + 1]
            i += 2
    if not named:
        raise error(INVALID)
    if i < len(words) and words[i] in KEYWORD.values():
        raise error(wrong_order(words[i]))  # where LIGGGHTS' settings parser meets it
    names = {slot: named.get(slot, DEFAULT[slot]) for slot in SLOTS}
    for slot in SLOTS:
        name, keyword = names[slot], KEYWORD[slot]
        if entry(slot, name) is None and name not in liggghts_names(keyword):
            raise error(_unknown(keyword, name, slot))
    for slot in SLOTS:
        name, keyword = names[slot], KEYWORD[slot]
        if entry(slot, name) is None:
            implicit = "" if slot in named else f" (no '{keyword}' keyword)"
            raise error(f"{keyword} {name}{implicit} is a LIGGGHTS contact sub-model that pyliggghts does not "
                        f"support yet")
    return GranularModel(**names), i


def wrong_order(key):
    """LIGGGHTS' message for a word that is no setting of the sub-models chosen, and why."""
    text = f"Unknown argument or wrong keyword order: '{key}'"
    others = [e.caller for e in setting_owners(key)]
    if others:
        text += f" ({key} is a setting of {', '.join(others)})"
    elif key in KEYWORD.values():
        text += f" (LIGGGHTS reads {', '.join(KEYWORD[s] for s in SLOTS)} in this order, before the settings)"
    return text


def parse_settings(words, start, model, error):
    """Read ``keyword on|off`` pairs from ``words[start]`` to the end into ``model.settings``:
    the settings of the sub-models chosen, with LIGGGHTS' messages."""
    owners = {}
    for slot in SLOTS:
        e = model.entries[slot]
        for s in e.settings:
            owners.setdefault(s.name, []).append((e, s))
    i = start
    while i < len(words):
        key = words[i]
        if key not in owners:
            raise error(wrong_order(key))
        value = words[i + 1] if i + 1 < len(words) else ""
        if value not in ON_OFF:
            raise error(f"while parsing '{key}' argument: unknown option or wrong keyword order: '{value}'")
        on = value == "on"
        for e, s in owners[key]:
            if not s.supported and on != s.default:
                raise error(f"{key} {value} ({e.caller}) is a LIGGGHTS setting that pyliggghts does not support yet")
        model.settings[key] = on
        i += 2
    return i
