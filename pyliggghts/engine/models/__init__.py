"""Contact sub-models, one LIGGGHTS sub-model per module.

A granular contact is composed of one sub-model per slot, as in LIGGGHTS'
``pair_style gran model M tangential T cohesion C rolling_friction R surface S``:

* normal:      ``hertz`` (normal_hertz.py), ``hooke`` (normal_hooke.py)
* tangential:  ``history`` (tangential_history.py), ``no_history`` (tangential_no_history.py), ``off``
* cohesion:    ``off``
* rolling:     ``off``
* surface:     ``default`` (surface_default.py), ``multicontact`` (surface_multicontact.py: the
               corrected radius is applied before the contact is resolved; see engine/multicontact.py)

Each module declares its entry of the table (``ENTRY``, see entry.py) next to its kernel;
``table.py`` collects them, and the parser (granular_args.py), the material mixing
(engine/materials.py), the kernels' dispatch and the history sizes read the table.
``granular_model.py`` composes the kernels; the pair style and every wall style call that one
composition, so a formula is written once.  The slot choices are small integer codes that the
compiled kernels branch on, so one compilation serves every composition.
"""
