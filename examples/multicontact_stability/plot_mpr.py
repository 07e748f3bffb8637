"""Piston force against piston travel in in.layer for several max_penetration_ratio values.

    python examples/multicontact_stability/plot_mpr.py [--steps 2500] [--out docs/figures/multicontact_mpr.png]

Runs pyliggghts on in.layer (geometric_prefactor 2) for max_penetration_ratio 0, 0.05, 0.1, 0.2 and 1
and for the deck without multicontact, one process each (outputs in post/), marks where a run
stopped with an error, adds LIGGGHTS 3.8's curves from reference/ (reference/make_reference.sh)
and prints the numbers docs/multicontact_stability.md quotes.  Needs matplotlib.
"""

import argparse
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
DT, SPEED = 1e-5, 0.2  # time step (s) and piston speed (m/s) of in.layer
FIRST_TOUCH = 0.0211 - 0.020573516728882833  # piston start minus the largest diameter (m)
R_MAX = 0.020573516728882833 / 2
MPRS = ["0", "0.05", "0.1", "0.2", "1"]
RUNAWAY = re.compile(r"ERROR: Multicontact runaway at step (\d+): the corrected radius of atom (\d+)")


def travel_mm(step):
    return np.asarray(step) * DT * SPEED * 1e3


def run(tag, variables, steps):
    args = [sys.executable, "-m", "pyliggghts", "-in", "in.layer", "-log", "none", "-screen", "none",
            "-var", "tag", tag, "-var", "steps", str(steps)]
    for name, value in variables.items():
        args += ["-var", name, value]
    start = time.perf_counter()
    done = subprocess.run(args, cwd=HERE, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    errors = [line for line in done.stderr.splitlines() if line.startswith("ERROR")]
    if done.returncode not in (0, 1) or (done.returncode == 1 and not errors):
        raise RuntimeError(f"{tag}: pyliggghts failed\n{done.stderr}")
    force = np.loadtxt(HERE / "post" / f"piston_force_{tag}.txt")
    stop = None
    if errors:
        found = RUNAWAY.match(errors[0])
        stop = (int(found[1]), int(found[2])) if found else (int(force[-1, 0]), None)
    return dict(force=force, stop=stop, error=errors[0] if errors else None, seconds=seconds)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2500)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures" / "multicontact_mpr.png")
    opts = parser.parse_args()
    (HERE / "post").mkdir(exist_ok=True)

    runs = {"without multicontact": run("nomc", {"surf": "default"}, opts.steps)}
    for mpr in MPRS:
        runs[f"mpr {mpr}"] = run(f"mpr{mpr}", {"mpr": mpr}, opts.steps)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5))
    colours = {"without multicontact": "black", "mpr 0": "tab:gray", "mpr 0.05": "tab:blue",
               "mpr 0.1": "tab:green", "mpr 0.2": "tab:orange", "mpr 1": "tab:red"}
    styles = {"without multicontact": dict(lw=4, alpha=0.3), "mpr 0": dict(lw=1.2, ls=(0, (4, 3))),
              "mpr 0.2": dict(lw=1.4, ls=(0, (5, 2)), zorder=4), "mpr 1": dict(lw=3.2, alpha=0.55)}
    for label, res in runs.items():
        f = res["force"]
        name = label + (" (standard model)" if label == "mpr 1" else "")
        ax.plot(travel_mm(f[:, 0]), f[:, 3], color=colours[label], label=name, **styles.get(label, dict(lw=1.6)))
        if res["stop"]:
            ax.plot(travel_mm(f[-1, 0]), f[-1, 3], "x", color=colours[label], ms=11, mew=2.5)
    failed = [(label, res) for label, res in runs.items() if res["stop"]]
    if failed:
        step = failed[0][1]["stop"][0]
        names = " and ".join(label for label, _ in failed)
        f = failed[0][1]["force"]
        text = f"{names}:\nERROR, runaway\nat step {step}"
        ref = HERE / "reference" / "piston_force_liggghts_standard.txt"
        if ref.exists():
            last = int(np.loadtxt(ref)[-1, 0])
            text += f"\n(LIGGGHTS 3.8: 'sidata.deltan < 0!'\nafter step {last})"
        ax.annotate(text, xy=(travel_mm(f[-1, 0]), f[-1, 3]),
                    xytext=(travel_mm(f[-1, 0]) + 0.35, f[-1, 3] - 2.6), arrowprops=dict(arrowstyle="->"),
                    fontsize=9)
    for tag, label, style in (("standard", "LIGGGHTS 3.8, standard model", "k:"),
                              ("default", "LIGGGHTS 3.8, without multicontact", "k--")):
        path = HERE / "reference" / f"piston_force_liggghts_{tag}.txt"
        if path.exists():
            ref = np.loadtxt(path)
            ax.plot(travel_mm(ref[:, 0]), ref[:, 3], style, lw=0.9, label=label)
    ax.set_xlabel("piston travel [mm] (it touches the largest sphere at 0.53 mm)")
    ax.set_ylabel("force on the piston [N]")
    ax.set_xlim(0, travel_mm(opts.steps))
    ax.set_ylim(bottom=0)
    top = ax.secondary_xaxis("top", functions=(lambda t: (t * 1e-3 - FIRST_TOUCH) / (2 * R_MAX),
                                               lambda b: (b * 2 * R_MAX + FIRST_TOUCH) * 1e3))
    top.set_xlabel("base overlap / radius of the largest sphere, at each pole")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8, title="in.layer, geometric_prefactor 2", title_fontsize=8)
    fig.tight_layout()
    opts.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(opts.out, dpi=120)
    print(f"wrote {opts.out}")

    marks = [1.0, 2.0, 3.0, 4.0, 5.0]
    print("\n| run | end | " + " | ".join(f"F at {m:g} mm [N]" for m in marks) + " | wall time [s] |")
    print("|---|---|" + "---|" * len(marks) + "---|")
    for label, res in runs.items():
        f = res["force"]
        end = f"stops at step {res['stop'][0]} (atom {res['stop'][1]})" if res["stop"] else f"step {int(f[-1, 0])}"
        cells = []
        for m in marks:
            hit = f[np.isclose(travel_mm(f[:, 0]), m), 3]
            cells.append(f"{hit[0]:.4g}" if len(hit) else "-")
        print(f"| {label} | {end} | " + " | ".join(cells) + f" | {res['seconds']:.1f} |")
    for label, res in runs.items():
        if res["error"]:
            print(f"{label}: {res['error']}")


if __name__ == "__main__":
    main()
