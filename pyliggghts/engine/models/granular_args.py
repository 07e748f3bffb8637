"""The contact-model words shared by ``pair_style gran`` and ``fix wall/gran``:

    model M  tangential T  [cohesion off] [rolling_friction off]  [surface S]
    [tangential_damping on|off] [limitForce on|off] [ktToKnUser on|off]

parsed once here so the pair style and every wall style accept the same words.
"""

import numpy as np

from . import NORMAL, SURFACE, TANGENTIAL
from .granular_model import KT_TO_KN, LIMIT_FORCE, N_FLAGS, TANGENTIAL_DAMPING
from .granular_model import NORMAL as NORMAL_SLOT
from .granular_model import TANGENTIAL as TANGENTIAL_SLOT

SETTINGS = {"tangential_damping": True, "limitForce": False, "ktToKnUser": False}
UNSUPPORTED_OFF = ("cohesion", "rolling_friction")


class GranularModel:
    def __init__(self, normal="hertz", tangential="history", surface="default", settings=None):
        self.normal = normal
        self.tangential = tangential
        self.surface = surface
        self.settings = dict(SETTINGS if settings is None else settings)

    @property
    def history_values(self):
        """Per-contact history values the tangential model keeps (shearx, sheary, shearz)."""
        return 3 if self.tangential == "history" else 0

    def flags(self):
        out = np.zeros(N_FLAGS, dtype=np.int64)
        out[NORMAL_SLOT] = NORMAL[self.normal]
        out[TANGENTIAL_SLOT] = TANGENTIAL[self.tangential]
        out[TANGENTIAL_DAMPING] = int(self.settings["tangential_damping"])
        out[LIMIT_FORCE] = int(self.settings["limitForce"])
        out[KT_TO_KN] = int(self.settings["ktToKnUser"])
        return out

    def describe(self):
        return f"model {self.normal} tangential {self.tangential} surface {self.surface}"


def parse_model_words(words, start, cmd, owner):
    """Parse from ``words[start]`` (which must be 'model'); return (GranularModel, next index).

    Stops at the first word that is not a model keyword, so a wall style can go on with its own
    keywords (``primitive``, ``mesh``…).
    """
    i = start
    if i >= len(words) or words[i] != "model":
        raise cmd.error(f"{owner}: expecting keyword 'model'")
    if i + 1 >= len(words):
        raise cmd.error(f"{owner}: expecting a value after keyword 'model'")
    normal = words[i + 1]
    if normal not in NORMAL:
        raise cmd.error(f"{owner}: unknown normal model '{normal}' (known: {', '.join(NORMAL)})")
    i += 2
    model = GranularModel(normal=normal)
    model.tangential = "off"
    while i < len(words):
        key = words[i]
        if key in ("tangential", "surface", *UNSUPPORTED_OFF) or key in SETTINGS:
            if i + 1 >= len(words):
                raise cmd.error(f"{owner}: expecting a value after keyword '{key}'")
            val = words[i + 1]
        else:
            break
        if key == "tangential":
            if val not in TANGENTIAL:
                raise cmd.error(f"{owner}: unknown tangential model '{val}' (known: {', '.join(TANGENTIAL)})")
            model.tangential = val
        elif key == "surface":
            if val not in SURFACE:
                raise cmd.error(f"{owner}: unknown surface model '{val}' (known: {', '.join(SURFACE)})")
            model.surface = val
        elif key in UNSUPPORTED_OFF:
            if val != "off":
                raise cmd.error(f"{owner}: {key} model '{val}' is not supported by pyliggghts")
        else:
            if val not in ("on", "off", "yes", "no"):
                raise cmd.error(f"{owner}: expecting 'on' or 'off' after keyword '{key}'")
            model.settings[key] = val in ("on", "yes")
        i += 2
    return model, i
