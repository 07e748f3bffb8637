"""What one contact sub-model declares about itself: its entry in the table (``table.py``).

Each sub-model module defines ``ENTRY = SubModel(...)`` next to its kernel.  The table collects
the entries; the parser, the material mixing, the kernels' dispatch and the history sizes read
them, so that a sub-model is described in one place.
"""

from dataclasses import dataclass

# the slots of a contact, in the order LIGGGHTS reads their keywords, and each slot's keyword
SLOTS = ("normal", "tangential", "cohesion", "rolling", "surface")
KEYWORD = {"normal": "model", "tangential": "tangential", "cohesion": "cohesion",
           "rolling": "rolling_friction", "surface": "surface"}
# how LIGGGHTS names a sub-model of each slot when it asks for a material property
CALLER = {"normal": "model", "tangential": "tangential_model", "cohesion": "cohesion_model",
          "rolling": "rolling_model", "surface": "surface_model"}


@dataclass(frozen=True)
class Setting:
    """An on/off keyword of a sub-model (LIGGGHTS' ``registerOnOff``).

    ``supported`` False: LIGGGHTS has it, pyliggghts does not act on it; the deck may give it
    its default value only."""

    name: str
    default: bool = False
    supported: bool = True


@dataclass(frozen=True)
class SubModel:
    """One sub-model of one slot.

    name        the deck word after the slot's keyword (``model hertz``: hertz)
    code        the integer the compiled kernels branch on (0, 1, … within the slot)
    properties  the ``fix property/global`` names it reads, in the order LIGGGHTS asks for them
    parameters  the mixed per-type-pair values it reads (rows of ``materials.MIXED``)
    scalars     the global values it reads (``materials.SCALARS``: characteristicVelocity → char_vel)
    settings    its on/off keywords
    history     values it keeps per pair contact (the tangential spring: 3)
    wall_history  values it keeps per wall contact (None: as ``history``)
    kernel      its compiled function, or None where its work is done elsewhere (``off``; the
                multicontact corrections come from fix multicontact/halfspace)
    """

    slot: str
    name: str
    code: int
    properties: tuple = ()
    parameters: tuple = ()
    scalars: tuple = ()
    settings: tuple = ()
    history: int = 0
    wall_history: int | None = None
    kernel: object = None

    @property
    def keyword(self):
        return KEYWORD[self.slot]

    @property
    def caller(self):
        """The name LIGGGHTS gives it in 'as requested by …' (``model hertz``, ``tangential_model history``)."""
        return f"{CALLER[self.slot]} {self.name}"

    def width(self, wall):
        return self.history if not wall or self.wall_history is None else self.wall_history


def unsupported(*names):
    """Settings LIGGGHTS' sub-model has and pyliggghts does not act on (off by default)."""
    return tuple(Setting(name, False, supported=False) for name in names)
