"""Compile every kernel of the engine and of every registered style once, for all decks.

numba compiles a kernel at its first call and caches it; a run that meets a kernel its cache lacks
compiles afresh every kernel it uses (engine/kernel_cache.py's guard).  Left to itself, each new
mix of styles a user tries would pay a compilation.  So the first run after installing (or
``pyliggghts compile``) first runs the small decks below, in a scratch folder and in silence, each
through the compiled step and through the Python step: together they call every kernel the styles
have, and every later deck, whatever its styles, starts from the cache.
"""

import os
import tempfile
from pathlib import Path

_MATERIALS = """
fix m1 all property/global youngsModulus peratomtype {Y} {Y}
fix m2 all property/global poissonsRatio peratomtype 0.45 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.9 0.8 0.8 0.7
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.4 0.4 0.3
fix m5 all property/global characteristicVelocity scalar 2.0
"""

_HEADER = """
atom_style granular
atom_modify map array
boundary {boundary}
newton off
{soft}
communicate single vel yes
units si
read_data data.spheres
neighbor 0.002 bin
neigh_modify delay 0
""" + _MATERIALS

# every style with a compiled part or a kernel of its own, in a few decks
DECKS = {
    "walls": """
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hooke tangential history primitive type 1 zplane 0.0
fix side all wall/gran model hertz tangential no_history primitive type 1 zcylinder 0.04 0.0 0.0
group two type 2
fix drag two viscous 0.002 scale 2 1.5
fix integr all nve/sphere
compute rke all erotate/sphere
thermo_style custom step atoms ke c_rke
thermo 50
dump d all custom 50 post/dump.txt id type x y z vx vy vz fx fy fz omegax omegay omegaz radius
dump_modify d format "%d %d %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g" sort id
dump plain all custom 50 post/plain.txt id type radius x y z vx vy vz
run 200
""",
    "meshes": """
pair_style gran model hooke tangential history
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all mesh/surface/stress file floor.stl type 1
fix paddle all mesh/surface file paddle.stl type 2
fix walls all wall/gran model hertz tangential history mesh n_meshes 2 meshes floor paddle
fix lift all move/mesh mesh floor linear 0.0 0.0 0.01
fix spin all move/mesh mesh paddle rotate origin 0.0 0.0 0.0 axis 0.0 0.0 1.0 period 0.5
fix force all ave/time 1 10 10 f_floor[1] f_floor[2] f_floor[3] file post/force.txt
fix integr all nve/sphere
thermo 50
dump dv all custom/vtk 100 post/atoms*.vtk id type x y z vx vy vz fx fy fz omegax omegay omegaz radius
dump dm all mesh/vtk 100 post/mesh*.vtk id stress stresscomponents vel
run 200
""",
    "multicontact": """
pair_style gran model hertz tangential history surface multicontact
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix bottom all wall/gran model hertz tangential history surface multicontact primitive type 1 zplane 0.0
fix floor all mesh/surface/stress file floor.stl type 1 move 0.0 0.0 0.03
fix lid all wall/gran model hertz tangential history surface multicontact mesh n_meshes 1 meshes floor
fix press all move/mesh mesh floor linear 0.0 0.0 -0.05
fix mc all multicontact/halfspace geometric_prefactor 1.125
fix force all ave/time 1 10 10 f_floor[1] f_floor[2] f_floor[3] file post/force.txt
fix integr all nve/sphere
thermo 50
run 200
""",
    "checks": """
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix integr all nve/sphere
fix dtcheck all check/timestep/gran 50 0.1 0.1
thermo 50
run 100
""",
    # periodic sides (ghosts), insertion (the stream's face and release), growing radii
    "insertion": """
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix face all mesh/surface file face.stl type 1
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.002
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
region top block -0.02 0.02 -0.02 0.02 0.03 0.05 units box
fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every 100 overlapcheck yes &
    all_in yes vel constant 0.0 0.0 -0.5 region top particles_in_region 10
fix stream all insert/stream seed 32452867 distributiontemplate pdd1 nparticles 20 particlerate 4000 &
    overlapcheck yes vel constant 0.0 0.0 -1.0 insertion_face face extrude_length 0.02
compute rad all property/atom radius
variable dgrown atom 1.0002*2.0*c_rad
fix grow all adapt 50 atom diameter v_dgrown
fix integr all nve/sphere
thermo 50
dump stl all mesh/stl 100 post/mesh*.stl
run 200
""",
}

# the boundary of each deck (the others' is f f f)
BOUNDARY = {"insertion": "p p f"}


def _spheres():
    """Twelve spheres in a small heap over the origin, some touching, two types."""
    rows = []
    for k in range(12):
        layer, place = divmod(k, 4)
        x = (place % 2) * 0.0041 - 0.002 + 0.0003 * layer
        y = (place // 2) * 0.0041 - 0.002
        z = 0.0021 + 0.0040 * layer
        rows.append(f"{k + 1} {1 + k % 2} 0.004 2500 {x:.6f} {y:.6f} {z:.6f}")
    return ("compile-all spheres\n\n12 atoms\n2 atom types\n\n-0.1 0.1 xlo xhi\n-0.1 0.1 ylo yhi\n"
            "-0.01 0.1 zlo zhi\n\nAtoms\n\n" + "\n".join(rows) + "\n")


def _stl(name, triangles):
    lines = [f"solid {name}"]
    for tri in triangles:
        lines += ["facet normal 0 0 0", "outer loop", *(f"vertex {x} {y} {z}" for x, y, z in tri), "endloop",
                  "endfacet"]
    return "\n".join([*lines, f"endsolid {name}"]) + "\n"


def _write_inputs(folder):
    a = 0.03
    (folder / "data.spheres").write_text(_spheres())
    (folder / "floor.stl").write_text(_stl("floor", [((-a, -a, 0), (a, -a, 0), (a, a, 0)),
                                                      ((-a, -a, 0), (a, a, 0), (-a, a, 0))]))
    (folder / "paddle.stl").write_text(_stl("paddle", [((0.002, 0, 0.0005), (0.025, 0, 0.0005), (0.025, 0, 0.012)),
                                                        ((0.002, 0, 0.0005), (0.025, 0, 0.012), (0.002, 0, 0.012))]))
    b = 0.02
    (folder / "face.stl").write_text(_stl("face", [((-b, -b, 0.07), (b, -b, 0.07), (b, b, 0.07)),
                                                    ((-b, -b, 0.07), (b, b, 0.07), (-b, b, 0.07))]))
    (folder / "post").mkdir(exist_ok=True)


running = False  # while compile_all runs its decks (their first run must not start it again)


def compile_all():
    """Run every deck of ``DECKS`` through both steps, silently, in a scratch folder."""
    global running
    from . import run_deck

    running = True
    saved = os.environ.get("PYLIGGGHTS_PYTHON_LOOP")
    here = os.getcwd()
    try:
        with tempfile.TemporaryDirectory(prefix="pyliggghts-compile-") as tmp:
            folder = Path(tmp)
            _write_inputs(folder)
            os.chdir(folder)
            for name, body in DECKS.items():
                soft = "soft_particles yes" if name == "multicontact" else ""
                text = _HEADER.format(soft=soft, Y="5e4" if soft else "5e6",
                                      boundary=BOUNDARY.get(name, "f f f")) + body
                (folder / f"in.{name}").write_text(text)
                for python_step in ("0", "1"):
                    os.environ["PYLIGGGHTS_PYTHON_LOOP"] = python_step
                    run_deck(str(folder / f"in.{name}"), screen=False, log="none")
    finally:
        running = False
        os.chdir(here)
        if saved is None:
            os.environ.pop("PYLIGGGHTS_PYTHON_LOOP", None)
        else:
            os.environ["PYLIGGGHTS_PYTHON_LOOP"] = saved


def main(argv):
    """``pyliggghts compile``: fill numba's cache with every kernel (what a first run does)."""
    import sys
    import time

    if argv:
        sys.stderr.write("usage: pyliggghts compile\n")
        return 2 if argv[0] not in ("-h", "--help") else 0
    t0 = time.perf_counter()
    cpu0 = time.process_time()
    compile_all()
    print(f"pyliggghts: every kernel compiled or loaded from the cache in {time.perf_counter() - t0:.1f} s "
          f"({time.process_time() - cpu0:.1f} s of CPU)")
    return 0
