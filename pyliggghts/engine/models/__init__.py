"""Contact sub-models, one LIGGGHTS sub-model per module.

A granular contact is composed of one sub-model per slot, as in LIGGGHTS'
``pair_style gran model M tangential T surface S``:

* normal:      ``hertz`` (normal_hertz.py), ``hooke`` (normal_hooke.py)
* tangential:  ``history`` (tangential_history.py), ``no_history`` (tangential_no_history.py)
* surface:     ``default`` (surface_default.py), ``multicontact`` (the corrected radius is applied
               before the contact is resolved; see engine/multicontact.py)

``granular_model.py`` composes them; the pair style and every wall style call that one
composition, so a formula is written once.  The slot choices are small integer codes that the
compiled kernels branch on, so a Hertz-only deck runs no Hooke or multicontact code.
"""

NORMAL = {"hertz": 0, "hooke": 1}
TANGENTIAL = {"history": 0, "no_history": 1, "off": 2}
SURFACE = {"default": 0, "multicontact": 1}
