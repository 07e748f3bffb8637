"""What `pyliggghts chart` judges on examples/collision: the coefficient of restitution of the
head-on impact and the rebound angle of the oblique one, from the first and last snapshot of
post/collision.txt.

- restitution = -(normal relative velocity after) / (normal relative velocity before), atoms 1, 2;
- rebound_angle_deg = the angle, in degrees, between the contact normal (x) and the relative velocity
  of the centres of atoms 3 and 4 after the impact (26.57 degrees before it).
"""

import math

from pyliggghts.crosscheck.readers import read_dump


def _velocities(frame):
    cols = frame.columns
    ids = frame.data[:, cols.index("id")].astype(int)
    v = frame.data[:, [cols.index("vx"), cols.index("vy"), cols.index("vz")]]
    return {int(i): v[k] for k, i in enumerate(ids)}


def measure(outputs, dt):
    frames = read_dump(outputs["post/collision.txt"])
    first, last = _velocities(frames[0]), _velocities(frames[-1])
    before = first[2][0] - first[1][0]
    after = last[2][0] - last[1][0]
    rel = last[3] - last[4]
    return {
        "restitution": -after / before,
        "rebound_angle_deg": math.degrees(math.atan2(rel[2], -rel[0])),
    }
