"""Surface model ``multicontact``: each contact of a sphere is taken with the sphere's radius
enlarged by the correction ``fix multicontact/halfspace`` computed from its other contacts
(engine/multicontact.py).  The pair and wall kernels apply the corrected radius before the
contact is resolved, and each contact keeps a record of the step for the next step's sums: that
record comes first in the contact's history, before the tangential model's values.
"""

from .entry import SubModel

# the record of a pair contact: radius of i, corrected radius of j, |F.n|
PAIR_RAD_I, PAIR_RAD_J, PAIR_FN = 0, 1, 2
PAIR_RECORD = 3
# the record of a wall contact: the vector from the centre to the wall, |F.n|
WALL_S, WALL_FN = 0, 3
WALL_RECORD = 4

ENTRY = SubModel("surface", "multicontact", 1, history=PAIR_RECORD, wall_history=WALL_RECORD)
