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
from functools import cache

import numpy as np

from ...deck.signature import Choice, Keyword, Messages, Signature, Word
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


class SubModelName(Word):
    """A sub-model's name: any word here, checked by ``model_from`` once every slot is read, with
    LIGGGHTS' message (or as a LIGGGHTS sub-model pyliggghts lacks)."""

    def __init__(self, slot):
        self.meta = "|".join(sorted(BY_SLOT[slot]))


class ModelWords(Signature):
    """The slot keywords: a slot keyword where they end (after a later slot's, or without its name)
    is LIGGGHTS' 'Unknown argument or wrong keyword order', met where its settings parser meets it,
    before the names are checked."""

    def _parse(self, words, error, counted=None, partial=False):
        out, used = super()._parse(words, error, counted, partial)
        if out.given and used < len(words) and words[used] in KEYWORD.values():
            raise error(_unknown_setting(words[used]))
        return out, used


# the slot keywords, in LIGGGHTS' order, each at most once; the first other word ends them
MODELS = ModelWords("contact model", order="fixed", stop_short=True, keywords=tuple(
    Keyword(KEYWORD[slot], SubModelName(slot), attr=slot, meta=(slot,), default=DEFAULT[slot]) for slot in SLOTS))


def model_from(params, error):
    """The GranularModel of the slot words ``MODELS`` read, with LIGGGHTS' messages: every slot's
    name checked first, then whether pyliggghts has each one."""
    named = {slot: getattr(params, slot) for slot in SLOTS if KEYWORD[slot] in params.given}
    if not named:
        raise error(INVALID)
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
    return GranularModel(**names)


def _unknown_setting(key):
    text = f"Unknown argument or wrong keyword order: '{key}'"
    others = [e.caller for e in setting_owners(key)]
    if others:
        text += f" ({key} is a setting of {', '.join(others)})"
    elif key in KEYWORD.values():
        text += f" (LIGGGHTS reads {', '.join(KEYWORD[s] for s in SLOTS)} in this order, before the settings)"
    return text


_WHILE = "while parsing '{keyword}' argument: unknown option or wrong keyword order: "


@cache
def settings_signature(names):
    """``keyword on|off`` in any order: the settings of the sub-models ``names`` (slot -> name),
    built once for each choice of sub-models."""
    keywords = {}
    for slot, name in names:
        for s in BY_SLOT[slot][name].settings:
            keywords.setdefault(s.name, Keyword(s.name, Choice(*ON_OFF, message=_WHILE + "'{word}'"),
                                                default="on" if s.default else "off"))
    chosen = " ".join(f"{KEYWORD[slot]} {name}" for slot, name in names if name not in ("off", "default"))
    return Signature(chosen,
                     keywords=tuple(keywords.values()),
                     messages=Messages(unknown=_unknown_setting, missing=_WHILE + "''"))


def settings_of(model):
    return settings_signature(tuple((slot, model.entries[slot].name) for slot in SLOTS))


def apply_settings(params, model, error):
    """The settings ``settings_of(model)`` read, into ``model.settings``; a LIGGGHTS setting
    that pyliggghts does not act on is accepted at its default only."""
    owners = {}
    for slot in SLOTS:
        e = model.entries[slot]
        for s in e.settings:
            owners.setdefault(s.name, []).append((e, s))
    for key, value in params.sequence:
        if key not in owners:
            continue
        on = value == "on"
        for e, s in owners[key]:
            if not s.supported and on != s.default:
                raise error(f"{key} {value} ({e.caller}) is a LIGGGHTS setting that pyliggghts does not support yet")
        model.settings[key] = on


def chosen_model(params, error):
    """For a Chain: the model of the slot words read so far (kept in ``params.model``)."""
    params.model = model_from(params, error)
    return params.model


SETTINGS_HELP = ("then, in any order, the settings of the sub-models chosen: keyword on|off "
                 "(docs/compatibility.md lists them with their defaults)",)
