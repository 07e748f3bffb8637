"""Drive the collision deck from Python: the same head-on impact at three coefficients of
restitution, in one pyliggghts instance.

Between the runs the script puts the spheres back through the position and velocity views, replaces
the restitution's fix property/global, and runs 3 ms in steps of 20 µs, reading the head-on pair's
gap from the views.  It prints the measured restitution of each run and plots the gap against time
(collision_drive.png):

    cd examples/collision && python drive.py
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pyliggghts import LIGGGHTS  # noqa: E402

with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
    deck = open("in.collision").read()
    lmp.commands_string(deck.replace("run\t\t3000", "run 0").replace("dump\t", "# dump\t")
                        .replace("dump_modify", "# dump_modify"))
    x, v = lmp.extract_atom("x"), lmp.extract_atom("v")
    tag = lmp.extract_atom("id")
    one, two = int(np.flatnonzero(tag == 1)[0]), int(np.flatnonzero(tag == 2)[0])
    x0, v0 = x.copy(), v.copy()
    dt = lmp.extract_global("dt")
    for e in (0.5, 0.7, 0.9):
        x[:], v[:] = x0, v0
        lmp.extract_atom("omega")[:] = 0.0
        lmp.command("reset_timestep 0")
        lmp.command(f"fix m3 all property/global coefficientRestitution peratomtypepair 1 {e}")
        before = v[two, 0] - v[one, 0]
        times, gaps = [], []
        for _ in range(150):
            lmp.command("run 20")
            times.append(lmp.extract_global("ntimestep") * dt)
            gaps.append(x[two, 0] - x[one, 0] - 0.01)  # centre distance less one diameter
        after = v[two, 0] - v[one, 0]
        print(f"restitution {e}: measured {-after / before:.6f}")
        plt.plot(np.array(times) * 1e3, np.array(gaps) * 1e3, label=f"e = {e}")
plt.xlabel("time (ms)")
plt.ylabel("gap of the head-on pair (mm)")
plt.legend()
plt.savefig("collision_drive.png", dpi=100)
