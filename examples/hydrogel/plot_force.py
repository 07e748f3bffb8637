"""The tutorial's force_comparison.plot redone with matplotlib: force on the piston against the
compression level, for the default and the multicontact deck, pyliggghts and LIGGGHTS together.

    python examples/hydrogel/plot_force.py [--ours DIR] [--liggghts DIR] [--out FILE]

--ours      folder with pyliggghts' piston_force_{default,multicontact}.txt
            (default: examples/hydrogel/results; after running both decks, examples/hydrogel/post)
--liggghts  folder with LIGGGHTS' files (default: tests/data/hydrogel)
--out       the PNG (default: docs/figures/hydrogel_force.png)
"""

import argparse
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def compression(step):
    """The tutorial's compression level in mm: 25 mm over the second compression (60k-90k steps)
    and back over the relaxation that follows (90k-120k)."""
    up = (step >= 60000) & (step <= 90000)
    down = step > 90000
    return np.where(up, (step - 60000) / 30000 * 25, np.where(down, (120000 - step) / 30000 * 25, np.nan))


def curves(path):
    data = np.loadtxt(path)
    step, fz = data[:, 0], data[:, 3]
    up = (step >= 60000) & (step <= 90000)
    down = step >= 90000
    return (compression(step[up]), fz[up]), (compression(step[down]), fz[down])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ours", type=Path, default=HERE / "results")
    ap.add_argument("--liggghts", type=Path, default=ROOT / "tests" / "data" / "hydrogel")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "figures" / "hydrogel_force.png")
    args = ap.parse_args(argv)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    colors = {"multicontact": "tab:red", "default": "tab:blue"}
    for deck in ("multicontact", "default"):
        for engine, folder, style in (("LIGGGHTS", args.liggghts, "-"), ("pyliggghts", args.ours, "--")):
            (cx, cf), (ex, ef) = curves(folder / f"piston_force_{deck}.txt")
            ax.plot(cx, cf, style, color=colors[deck], lw=2 if engine == "LIGGGHTS" else 1.5,
                    label=f"{deck}, {engine}, contraction")
            ax.plot(ex, ef, style, color=colors[deck], lw=1, alpha=0.55, label=f"{deck}, {engine}, expansion")
    ax.set_xlim(0, 25)
    ax.set_ylim(0, 16)
    ax.set_xlabel("compression level Δ [mm]")
    ax.set_ylabel("force F on the top plate [N]")
    ax.set_title("hydrogel tutorial: piston force, pyliggghts (dashed) and LIGGGHTS 3.8 (solid)")
    ax.legend(loc="upper left", fontsize=7)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
