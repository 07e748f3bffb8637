"""Write the input files of this example (they are committed; this script says how they were made).

    python make_scene.py

* data/layer.data: the stability scene (in.layer). 36 soft spheres, radii 9.7-10.3 mm drawn with a
  fixed seed, on a 6 x 6 square grid of pitch 22 mm, resting on the floor of a 132 mm square box:
  a single layer, so every sphere is squeezed between the floor and the piston and no two spheres
  touch at the start.
* data/start.data, data/packing.data: a small 3D random packing (in.compress, and the tests of
  fix multicontact/halfspace). 48 spheres, radii 9.5-10.5 mm, are dropped at random
  non-overlapping places of a 63 mm square column (start.data), settle under gravity without
  multicontact (in.settle) and their resting state is packing.data.
* meshes/piston_layer.stl, meshes/piston_packing.stl: the pistons, squares of two triangles at
  z = 0 that cover the boxes.

Material and density are the hydrogel tutorial's (Y = 23.3 kPa, 11.5 kg/m^3).
"""

import os
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
DENSITY = 11.5  # kg/m^3, as in the hydrogel tutorial

# the 3D packing
PACK_SIDE = 0.063  # box side (m)
PACK_ATOMS = 48
PACK_HEIGHT = 0.3  # height of the column the spheres start in (m)
PACK_GAP = 0.0005  # smallest gap between two spheres at the start (m)

# the single layer
LAYER_N = 6  # spheres per row
LAYER_PITCH = 0.022  # grid pitch (m); also the box side over LAYER_N
LAYER_SIDE = LAYER_N * LAYER_PITCH



def random_sites(radius, rng):
    """Random sequential addition: each centre is drawn until it overlaps no earlier sphere and
    no wall (a loose, irregular start that settles into a random packing)."""
    sites = []
    for r in radius:
        while True:
            p = np.array([rng.uniform(r, PACK_SIDE - r), rng.uniform(r, PACK_SIDE - r),
                          rng.uniform(r, PACK_HEIGHT - r)])
            if all(np.linalg.norm(p - q) >= r + s + PACK_GAP for q, s in zip(sites, radius, strict=False)):
                sites.append(p)
                break
    return np.array(sites)


def write_data(path, radius, pos, side, height, fmt=".6f"):
    rows = [f"{k + 1} 1 {2 * r:{fmt}} {DENSITY} {x:{fmt}} {y:{fmt}} {z:{fmt}}"
            for k, (r, (x, y, z)) in enumerate(zip(radius, pos, strict=True))]
    text = ["LIGGGHTS data file (examples/multicontact_stability/make_scene.py)", "",
            f" {len(rows)}  atoms", "", " 2  atom types", "",
            f" -0.001 {side + 0.001:.3f} xlo xhi", f" -0.001 {side + 0.001:.3f} ylo yhi",
            f" -0.001 {height:.3f} zlo zhi", "", "Atoms", "", *rows, ""]
    path.write_text("\n".join(text))


def write_piston(path, lo, hi):
    """A square [lo, hi]^2 at z = 0 of two triangles (LIGGGHTS wants their centres inside the box)."""
    facets = [((hi, hi, 0.0), (lo, lo, 0.0), (lo, hi, 0.0)), ((hi, hi, 0.0), (hi, lo, 0.0), (lo, lo, 0.0))]
    out = ["solid piston"]
    for tri in facets:
        out += ["  facet normal 0.0 0.0 -1.0", "    outer loop"]
        out += [f"      vertex {a:.4f} {b:.4f} {c:.4f}" for a, b, c in tri]
        out += ["    endloop", "  endfacet"]
    out.append("endsolid piston")
    path.write_text("\n".join(out) + "\n")


def layer(rng):
    radius = rng.uniform(0.0097, 0.0103, LAYER_N * LAYER_N)
    grid = (np.arange(LAYER_N) + 0.5) * LAYER_PITCH
    xx, yy = np.meshgrid(grid, grid)
    pos = np.column_stack([xx.ravel(), yy.ravel(), radius])  # each sphere just touches the floor
    return radius, pos


def settle():
    """Run in.settle (start.data falls under gravity and comes to rest) and return its end state."""
    from pyliggghts import run_deck

    cwd = os.getcwd()
    os.chdir(HERE)
    try:
        sim = run_deck("in.settle", screen=False, log="none").sim
    finally:
        os.chdir(cwd)
    a = sim.atoms
    order = np.argsort(a.tag[:a.n])
    return a.radius[:a.n][order], a.x[:a.n][order]


if __name__ == "__main__":
    (HERE / "data").mkdir(exist_ok=True)
    (HERE / "meshes").mkdir(exist_ok=True)
    write_piston(HERE / "meshes" / "piston_layer.stl", -0.001, 0.135)
    write_piston(HERE / "meshes" / "piston_packing.stl", -0.001, PACK_SIDE + 0.001)
    radius, pos = layer(np.random.default_rng(2015))
    write_data(HERE / "data" / "layer.data", radius, pos, LAYER_SIDE, 0.05, fmt=".17g")
    rng = np.random.default_rng(2015)
    radius = rng.uniform(0.0095, 0.0105, PACK_ATOMS)
    write_data(HERE / "data" / "start.data", radius, random_sites(radius, rng), PACK_SIDE, 0.31)
    radius, pos = settle()
    write_data(HERE / "data" / "packing.data", radius, pos, PACK_SIDE, 0.31, fmt=".17g")
    print(f"packing: {len(radius)} spheres, top at {np.max(pos[:, 2] + radius):.6f} m")
