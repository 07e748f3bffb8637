"""Write the benchmark scenes: a deck and its data (read_data file, STL) per scene, with fixed seeds.

    python benchmarks/make_scenes.py [--out DIR] [scene ...]

Scenes (benchmarks/scenes/<name>/):

* ``box_<N>``: N spheres on a loose cubic lattice with a small random jitter and radii drawn in a
  narrow range, falling onto a floor inside four side walls (five primitive walls, open top); Hertz
  with tangential history, gravity, 2000 steps, thermo every 100 steps, no dumps.
* ``mesh_box``: the same kind of spheres inside a closed box given as an ascii STL whose six faces
  are each cut into a grid of triangles (3072 triangles), settling under gravity for 2000 steps.

* ``startup``: the hydrogel_default tutorial deck (data and piston mesh copied from
  examples/hydrogel) cut after its dumps are defined and two steps are run: the whole run is the
  time an engine takes before its first steps, with every style of that deck set up.

The hydrogel scenes are the tutorial decks in examples/hydrogel, run as they are; they need nothing
written here.  The run counts of the box decks are index variables (``-var nsteps 20`` shortens them).
"""

from __future__ import annotations

import argparse
import math
import re
import shutil
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SCENES = HERE / "scenes"
HYDROGEL = HERE.parent / "examples" / "hydrogel"

# Spheres: radius 1.8-2.2 mm, density 2500 kg/m^3.  Material like the hydrogel deck but stiffer.
R_MEAN = 0.002
R_SPREAD = 0.1  # radii uniform in R_MEAN * (1 +- R_SPREAD)
DENSITY = 2500.0
SPACING = 2.4 * R_MEAN  # lattice pitch: 0.4 mm gap at the largest radius, so no overlap at start
JITTER = 0.05 * R_MEAN  # each coordinate moves by up to +-0.1 mm
# The Rayleigh time of the smallest sphere is 2.3e-4 s; dt is 17 % of it (LIGGGHTS'
# fix check/timestep/gran warns above 20 %).
DT = 4e-5
STEPS = 2000
THERMO = 100
SKIN = 0.001
BOX_SIZES = (1000, 10000, 100000)
MESH_BOX_N = 3000
MESH_BOX_GRID = 16  # 16 x 16 squares per face, two triangles each: 6 * 512 = 3072 triangles

MATERIAL = """\
fix         m1 all property/global youngsModulus peratomtype 5e6
fix         m2 all property/global poissonsRatio peratomtype 0.45
fix         m3 all property/global coefficientRestitution peratomtypepair 1 0.9
fix         m4 all property/global coefficientFriction peratomtypepair 1 0.5
"""

HEAD = """\
atom_style  sphere
atom_modify map array
boundary    f f f
newton      off
communicate single vel yes
units       si

read_data   {data}

neighbor    {skin} bin
neigh_modify delay 0

{material}
pair_style  gran model hertz tangential history
pair_coeff  * *

timestep    {dt}
fix         gravi all gravity 9.81 vector 0.0 0.0 -1.0
"""

TAIL = """\
fix         integr all nve/sphere

thermo_style custom step atoms ke
thermo      {thermo}

# the first and the last step, for the side-by-side check of the final state
variable    nsteps index {steps}
dump        final all custom ${{nsteps}} post/final.dump id type radius x y z vx vy vz

run         ${{nsteps}}
"""


def lattice_spheres(n: int, nx: int, ny: int, z0: float, seed: int):
    """n spheres filling an nx x ny lattice layer by layer from z0 up: (x, diameter)."""
    rng = np.random.default_rng(seed)
    nz = math.ceil(n / (nx * ny))
    k = np.arange(n)
    ix, iy, iz = k % nx, (k // nx) % ny, k // (nx * ny)
    assert iz.max() < nz
    x = np.column_stack([(ix + 0.5) * SPACING, (iy + 0.5) * SPACING, z0 + iz * SPACING])
    x += rng.uniform(-JITTER, JITTER, size=x.shape)
    diameter = 2.0 * R_MEAN * rng.uniform(1.0 - R_SPREAD, 1.0 + R_SPREAD, size=n)
    return x, diameter, nz


def write_data(path: Path, x: np.ndarray, diameter: np.ndarray, lo, hi, title: str) -> None:
    lines = [f"LIGGGHTS data file: {title}", "", f"{len(x)} atoms", "", "1 atom types", ""]
    for d, name in enumerate("xyz"):
        lines.append(f"{lo[d]:.6f} {hi[d]:.6f} {name}lo {name}hi")
    lines += ["", "Atoms", ""]
    for i in range(len(x)):
        lines.append(f"{i + 1} 1 {diameter[i]:.9g} {DENSITY:g} {x[i, 0]:.9g} {x[i, 1]:.9g} {x[i, 2]:.9g}")
    path.write_text("\n".join(lines) + "\n")


def box_side(n: int) -> int:
    return math.ceil(round(n ** (1.0 / 3.0), 9))


def make_box(n: int, out: Path) -> Path:
    """box_<n>: five primitive walls (floor and four sides), open top."""
    nx = ny = box_side(n)
    z0 = R_MEAN * (1.0 + R_SPREAD) + 0.5e-3  # lowest layer just above the floor
    x, diameter, nz = lattice_spheres(n, nx, ny, z0, seed=n)
    lx, ly = nx * SPACING, ny * SPACING
    top = z0 + nz * SPACING
    d = out / f"box_{n}"
    d.mkdir(parents=True, exist_ok=True)
    margin = 2.0 * R_MEAN
    write_data(d / "data.box", x, diameter, (-margin, -margin, -margin), (lx + margin, ly + margin, top + margin),
               f"box of {n} spheres, seed {n}")
    deck = f"# box_{n}: {n} spheres settling in a box of five primitive walls (open top)\n\n"
    deck += HEAD.format(data="data.box", skin=SKIN, material=MATERIAL, dt=DT)
    deck += f"""
fix         floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix         left  all wall/gran model hertz tangential history primitive type 1 xplane 0.0
fix         right all wall/gran model hertz tangential history primitive type 1 xplane {lx:.9g}
fix         front all wall/gran model hertz tangential history primitive type 1 yplane 0.0
fix         back  all wall/gran model hertz tangential history primitive type 1 yplane {ly:.9g}

"""
    deck += TAIL.format(thermo=THERMO, steps=STEPS)
    (d / "in.box").write_text(deck)
    return d


def box_stl(size, grid: int) -> str:
    """A closed box [0, size]^3 as ascii STL, each face a grid x grid array of squares cut in two."""
    lines = ["solid box"]
    u = np.linspace(0.0, 1.0, grid + 1)
    for axis in range(3):
        a, b = [k for k in range(3) if k != axis]
        for side in (0.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = -1.0 if side == 0.0 else 1.0
            for i in range(grid):
                for j in range(grid):
                    corners = []
                    for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
                        p = np.zeros(3)
                        p[axis] = side * size[axis]
                        p[a] = u[i + du] * size[a]
                        p[b] = u[j + dv] * size[b]
                        corners.append(p)
                    for tri in ((0, 1, 2), (0, 2, 3)):
                        lines.append(f"  facet normal {normal[0]:g} {normal[1]:g} {normal[2]:g}")
                        lines.append("    outer loop")
                        for t in tri:
                            p = corners[t]
                            lines.append(f"      vertex {p[0]:.9g} {p[1]:.9g} {p[2]:.9g}")
                        lines.append("    endloop")
                        lines.append("  endfacet")
    lines.append("endsolid box")
    return "\n".join(lines) + "\n"


def make_mesh_box(out: Path, n: int = MESH_BOX_N, grid: int = MESH_BOX_GRID) -> Path:
    """mesh_box: spheres settling in a closed STL box (the only walls)."""
    nx = ny = math.ceil(math.sqrt(n / 14.0))  # about 14 layers of nx * ny spheres
    z0 = R_MEAN * (1.0 + R_SPREAD) + 0.5e-3
    x, diameter, nz = lattice_spheres(n, nx, ny, z0, seed=7)
    size = (nx * SPACING, ny * SPACING, z0 + nz * SPACING + R_MEAN)
    d = out / "mesh_box"
    d.mkdir(parents=True, exist_ok=True)
    (d / "box.stl").write_text(box_stl(size, grid))
    margin = 2.0 * R_MEAN
    write_data(d / "data.mesh_box", x, diameter, (-margin,) * 3, tuple(s + margin for s in size),
               f"{n} spheres in a closed mesh box, seed 7")
    deck = f"# mesh_box: {n} spheres settling in a closed STL box of {12 * grid * grid} triangles\n\n"
    deck += HEAD.format(data="data.mesh_box", skin=SKIN, material=MATERIAL, dt=DT)
    deck += """
fix         box all mesh/surface file box.stl type 1
fix         walls all wall/gran model hertz tangential history mesh n_meshes 1 meshes box

"""
    deck += TAIL.format(thermo=THERMO, steps=STEPS)
    (d / "in.mesh_box").write_text(deck)
    return d


def make_startup(out: Path) -> Path:
    """startup: hydrogel_default up to its second run, which is cut to end at step 2."""
    d = out / "startup"
    (d / "post").mkdir(parents=True, exist_ok=True)
    for sub in ("data", "meshes"):
        shutil.copytree(HYDROGEL / sub, d / sub, dirs_exist_ok=True)
    deck = (HYDROGEL / "in.hydrogel_default").read_text()
    head, sep, _ = deck.partition("run             ${ts_move} upto")
    assert sep, "the hydrogel deck changed: its second run is not where make_scenes expects it"
    text = "# startup: examples/hydrogel/in.hydrogel_default, stopped after step 2\n" + head + "run 2 upto\n"
    (d / "in.startup").write_text(re.sub(r"\n{3,}", "\n\n", text))
    return d


def make(name: str, out: Path = SCENES) -> Path:
    if name == "startup":
        return make_startup(out)
    if name.startswith("box_"):
        return make_box(int(name[4:]), out)
    if name == "mesh_box":
        return make_mesh_box(out)
    raise SystemExit(f"make_scenes: unknown scene {name!r}")


ALL = [f"box_{n}" for n in BOX_SIZES] + ["mesh_box", "startup"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenes", nargs="*", help=f"default: {' '.join(ALL)}")
    ap.add_argument("--out", type=Path, default=SCENES)
    args = ap.parse_args(argv)
    for name in args.scenes or ALL:
        print(make(name, args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
