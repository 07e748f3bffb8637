"""Draw a tutorial's run by both engines: atoms and kinetic energy against the step, and the last
snapshot of each seen from the side.

    python examples/tutorials/plot_tutorial.py NAME

reads ``examples/tutorials/NAME/liggghts/`` and ``examples/tutorials/NAME/pyliggghts/`` (each
``log.txt`` and the deck's ``post/*.vtk`` dumps; ``run_both.sh`` makes them) and the picture
goes to ``examples/tutorials/NAME/NAME.png``.
"""

import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from pyliggghts.crosscheck.readers import read_thermo, read_vtk  # noqa: E402

HERE = Path(__file__).resolve().parent
ENGINES = (("liggghts", "Debian LIGGGHTS 3.8", "tab:blue"), ("pyliggghts", "pyliggghts", "tab:orange"))
SPREAD = ("liggghts_skin", "LIGGGHTS, skin × 1.5", "0.6")


def thermo(path):
    rows = {}
    for block in read_thermo(path):
        cols = list(block.columns)
        for r in np.asarray(block.rows):
            rows[r[0]] = (r[cols.index("Atoms")], r[cols.index("KinEng")])
    steps = np.array(sorted(rows))
    return steps, np.array([rows[s][0] for s in steps]), np.array([rows[s][1] for s in steps])


def last_frame(folder):
    def step(p):
        m = re.search(r"(\d+)\.vtk$", p.name)
        return int(m.group(1)) if m else -1

    frames = sorted((p for p in (folder / "post").glob("*.vtk") if "boundingBox" not in p.name), key=step)
    if not frames:
        return None, None
    data = read_vtk(frames[-1])
    return step(frames[-1]), data


def main(name):
    root = HERE / name
    fig = plt.figure(figsize=(12, 7.5))
    ax_n = fig.add_subplot(2, 2, 1)
    ax_k = fig.add_subplot(2, 2, 2)
    for k, (key, label, colour) in enumerate(ENGINES):
        steps, atoms, ke = thermo(root / key / "log.txt")
        ax_n.plot(steps, atoms, color=colour, label=label, lw=2 if k == 0 else 1, ls="-" if k == 0 else "--")
        ax_k.semilogy(steps[ke > 0], ke[ke > 0], color=colour, label=label, lw=2 if k == 0 else 1,
                      ls="-" if k == 0 else "--")
        step, data = last_frame(root / key)
        ax = fig.add_subplot(2, 2, 3 + k)
        if data is not None:
            x = data.points
            r = data.point_data["radius"][:, 0]
            # circles of the spheres' own radii, in the axes' units, drawn back to front along y
            order = np.argsort(-x[:, 1])
            circles = EllipseCollection(2 * r[order], 2 * r[order], np.zeros(len(r)), units="xy",
                                        offsets=x[order][:, [0, 2]], offset_transform=ax.transData,
                                        cmap="viridis", linewidths=0.2, edgecolors="k")
            circles.set_array(x[order, 1])
            ax.add_collection(circles)
            pad = float(r.max())
            ax.set_xlim(x[:, 0].min() - pad, x[:, 0].max() + pad)
            ax.set_ylim(x[:, 2].min() - pad, x[:, 2].max() + pad)
            ax.set_aspect("equal")
            ax.set_title(f"{label}, step {step}: {len(x)} particles (x–z, colour: y)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)")
    if (root / SPREAD[0] / "log.txt").exists():
        steps, atoms, ke = thermo(root / SPREAD[0] / "log.txt")
        ax_n.plot(steps, atoms, color=SPREAD[2], label=SPREAD[1], lw=1, ls=":")
        ax_k.semilogy(steps[ke > 0], ke[ke > 0], color=SPREAD[2], label=SPREAD[1], lw=1, ls=":")
    ax_n.set_xlabel("step")
    ax_n.set_ylabel("atoms")
    ax_n.legend()
    ax_k.set_xlabel("step")
    ax_k.set_ylabel("kinetic energy (J)")
    ax_k.legend()
    fig.suptitle(f"Tutorial {name}: the same deck through both engines")
    fig.tight_layout()
    out = root / f"{name}.png"
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1])
