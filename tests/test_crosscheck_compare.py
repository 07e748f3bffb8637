"""crosscheck's readers and comparison on synthetic outputs with known differences."""

import json

import meshio
import numpy as np
import pytest

from pyliggghts.crosscheck.compare import Comparison, Tolerance, compare_outputs, compare_thermo
from pyliggghts.crosscheck.readers import read_dump, read_table, read_thermo, read_vtk, sniff
from pyliggghts.crosscheck.report import format_table, write_json, write_plot

COLUMNS = "id type x y z vx vy vz omegax omegay omegaz fx fy fz radius".split()


def atoms(n=4, step=0):
    """Reference atoms: rows of COLUMNS, distinct values per atom and step."""
    rows = []
    for i in range(1, n + 1):
        base = 0.001 * i + 1e-5 * step
        rows.append(
            [
                i,
                1,
                base,
                -base,
                0.5 * base,
                0.1 * i,
                0.2,
                -0.3,
                0.0,
                1.5 * i,
                0.0,
                1e-3 * i,
                0.0,
                -2e-3,
                0.005,
            ]
        )
    return rows


def write_dump(path, frames, columns=COLUMNS):
    """frames: list of (step, rows); LIGGGHTS' layout, 15 significant digits."""
    out = []
    for step, rows in frames:
        out += [
            "ITEM: TIMESTEP",
            str(step),
            "ITEM: NUMBER OF ATOMS",
            str(len(rows)),
            "ITEM: BOX BOUNDS ff ff ff",
            "-0.05 0.05",
            "-0.05 0.05",
            "-0.05 0.05",
            "ITEM: ATOMS " + " ".join(columns) + " ",
        ]
        for r in rows:
            out.append(" ".join(f"{v:d}" if j < 2 else f"{v:.15g}" for j, v in enumerate(r)) + " ")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(out) + "\n")
    return path


def two_sides(tmp_path, name, ref_frames, test_frames, writer=write_dump):
    ref = writer(tmp_path / "ref" / name, ref_frames)
    test = writer(tmp_path / "test" / name, test_frames)
    return {name: ref}, {name: test}


def series(cmp, quantity, file=None):
    found = [s for (f, q), s in cmp.series.items() if q == quantity and (file is None or f == file)]
    assert len(found) == 1, (quantity, list(cmp.series))
    return found[0]


# ------------------------------------------------------------------------------------------ dumps


def test_read_dump_layout(tmp_path):
    p = write_dump(tmp_path / "d.txt", [(0, atoms()), (100, atoms(step=100))])
    frames = read_dump(p)
    assert [f.step for f in frames] == [0, 100]
    assert frames[1].columns == COLUMNS
    assert frames[1].data.shape == (4, len(COLUMNS))
    assert frames[0].box.tolist() == [-0.05, 0.05] * 3
    assert sniff(p) == "dump"


def test_identical_dumps_in_other_atom_order_pass(tmp_path):
    frames = [(s, atoms(step=s)) for s in (0, 100, 200)]
    shuffled = [(s, list(reversed(rows))) for s, rows in frames]
    ref, test = two_sides(tmp_path, "post/d.txt", frames, shuffled)
    cmp = compare_outputs(ref, test)
    assert cmp.passed, format_table(cmp)
    assert series(cmp, "x").max_abs == 0.0
    assert series(cmp, "x").steps == [0, 100, 200]
    assert {"x", "v", "omega", "f", "radius", "type", "box"} <= {q for _, q in cmp.series}
    # vector columns are not also compared one by one
    assert not {"y", "vx", "omegaz", "fz"} & {q for _, q in cmp.series}


def test_known_position_difference_is_reported_as_vector_norm(tmp_path):
    frames = [(s, atoms(step=s)) for s in (0, 100, 200)]
    changed = [(s, [r[:] for r in rows]) for s, rows in frames]
    # atom 3 at step 200: displaced by (3e-4, 4e-4, 0): |dx| = 5e-4
    row = changed[2][1][2]
    row[2] += 3e-4
    row[3] += 4e-4
    ref, test = two_sides(tmp_path, "d.txt", frames, changed)
    cmp = compare_outputs(ref, test, Tolerance(rtol=1e-6, atol=1e-12))
    assert not cmp.passed
    x = series(cmp, "x")
    assert x.max_abs == pytest.approx(5e-4, rel=1e-9)
    assert x.worst_step == 200
    assert x.per_step("max_abs")[:2] == [0.0, 0.0]
    # RMS over 4 atoms: one atom off by 5e-4
    assert x.per_step("rms")[2] == pytest.approx(5e-4 / 2, rel=1e-9)
    ref_norm = np.linalg.norm(np.array(frames[2][1][2][2:5]))
    assert x.max_rel == pytest.approx(5e-4 / ref_norm, rel=1e-9)
    assert series(cmp, "v").passed and series(cmp, "v").max_abs == 0.0
    assert [s.quantity for s in cmp.failing] == ["x"]


def test_tolerance_rule_is_atol_plus_rtol_times_reference(tmp_path):
    frames = [(0, atoms())]
    changed = [(0, [r[:] for r in atoms()])]
    changed[0][1][0][14] *= 1 + 5e-7  # radius off by 5e-7 relative
    ref, test = two_sides(tmp_path, "d.txt", frames, changed)
    assert compare_outputs(ref, test, Tolerance(rtol=1e-6, atol=0)).passed
    cmp = compare_outputs(ref, test, Tolerance(rtol=1e-7, atol=0))
    assert not cmp.passed and [s.quantity for s in cmp.failing] == ["radius"]
    # an absolute tolerance above the difference lets it pass again
    assert compare_outputs(ref, test, Tolerance(rtol=0, atol=1e-8)).passed


def test_missing_atoms_are_reported_and_fail(tmp_path):
    frames = [(0, atoms()), (100, atoms(step=100))]
    fewer = [(0, atoms()), (100, [r for r in atoms(step=100) if r[0] != 2])]
    ref, test = two_sides(tmp_path, "d.txt", frames, fewer)
    cmp = compare_outputs(ref, test, labels=("liggghts", "pyliggghts"))
    assert not cmp.passed
    issues = [i for i in cmp.issues if i.kind == "missing-atoms"]
    assert len(issues) == 1 and issues[0].fatal
    assert "pyliggghts did not" in issues[0].message and "ids 2" in issues[0].message
    assert "step 100" in issues[0].message
    # the atoms both have are still compared, and agree
    assert series(cmp, "x").passed
    # missing atoms fail even with --allow-missing
    assert not compare_outputs(ref, test, allow_missing=True).passed


def test_timesteps_on_one_side_only_are_reported(tmp_path):
    frames = [(s, atoms(step=s)) for s in (0, 100, 200)]
    shorter = frames[:2]
    ref, test = two_sides(tmp_path, "d.txt", frames, shorter)
    cmp = compare_outputs(ref, test)
    issues = [i for i in cmp.issues if i.kind == "one-sided-steps"]
    assert len(issues) == 1 and "only liggghts wrote: 200" in issues[0].message
    assert not cmp.passed
    assert series(cmp, "x").steps == [0, 100]
    relaxed = compare_outputs(ref, test, allow_missing=True)
    assert relaxed.passed and any(i.kind == "one-sided-steps" and not i.fatal for i in relaxed.issues)


def test_files_only_one_engine_wrote(tmp_path):
    a = write_dump(tmp_path / "ref/a.txt", [(0, atoms())])
    b = write_dump(tmp_path / "test/a.txt", [(0, atoms())])
    extra = write_dump(tmp_path / "ref/extra.txt", [(0, atoms())])
    cmp = compare_outputs({"a.txt": a, "extra.txt": extra}, {"a.txt": b})
    assert not cmp.passed
    assert any(i.kind == "one-sided-file" and "extra.txt" in i.message for i in cmp.issues)
    assert compare_outputs({"a.txt": a, "extra.txt": extra}, {"a.txt": b}, ignore=["extra*"]).passed


def test_per_step_dump_files_are_grouped(tmp_path):
    ref, test = {}, {}
    for s in (0, 100, 200):
        name = f"post/dump{s}.txt"
        ref[name] = write_dump(tmp_path / "ref" / name, [(s, atoms(step=s))])
        rows = atoms(step=s)
        if s == 100:
            rows[0][5] += 1e-3  # vx of atom 1
        test[name] = write_dump(tmp_path / "test" / name, [(s, rows)])
    cmp = compare_outputs(ref, test)
    v = series(cmp, "v")
    assert v.file == "post/dump*.txt"
    assert v.steps == [0, 100, 200] and v.worst_step == 100
    assert v.max_abs == pytest.approx(1e-3)


# ------------------------------------------------------------------------------------------ VTK

POLYDATA = """# vtk DataFile Version 5.1
Generated by LIGGGHTS
ASCII
DATASET POLYDATA
POINTS 3 float
0 0 0 1 0 0 0 1 0
VERTICES 4 3
OFFSETS vtktypeint64
0 1 2 3
CONNECTIVITY vtktypeint64
0 1 2
POINT_DATA 3
FIELD FieldData 3
id 1 3 int
1 2 3
v 3 3 double
0.1 0 0 0.2 0 0 0.3 0 0
radius 1 3 double
0.005 0.005 0.006
"""


def write_particles_vtk(path, ids, points, v, radius):
    path.parent.mkdir(parents=True, exist_ok=True)
    n = len(ids)
    mesh = meshio.Mesh(
        np.asarray(points, dtype=float),
        [("vertex", np.arange(n).reshape(n, 1))],
        point_data={
            "id": np.asarray(ids, dtype=float),
            "v": np.asarray(v, dtype=float),
            "radius": np.asarray(radius, dtype=float),
        },
    )
    meshio.write(str(path), mesh, file_format="vtk", binary=False)
    return path


def test_legacy_polydata_reader_matches_meshio_file(tmp_path):
    lig = tmp_path / "ref/post/p100.vtk"
    lig.parent.mkdir(parents=True)
    lig.write_text(POLYDATA)
    data = read_vtk(lig)
    assert data.points.shape == (3, 3)
    assert data.point_data["v"].shape == (3, 3)
    assert data.point_data["radius"][:, 0].tolist() == [0.005, 0.005, 0.006]
    # the same particles written by meshio (an unstructured grid), in another order
    order = [2, 0, 1]
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)[order]
    v = np.array([[0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]])[order]
    test = write_particles_vtk(
        tmp_path / "test/post/p100.vtk",
        np.array([1, 2, 3])[order],
        pts,
        v,
        np.array([0.005, 0.005, 0.006])[order],
    )
    cmp = compare_outputs({"post/p100.vtk": lig}, {"post/p100.vtk": test})
    assert cmp.passed, (format_table(cmp), cmp.issues)
    assert {"points", "v", "radius"} <= {q for _, q in cmp.series}


def test_vtk_difference_matched_by_id(tmp_path):
    ids = [1, 2, 3, 4]
    pts = np.arange(12, dtype=float).reshape(4, 3) * 1e-3
    v = np.ones((4, 3))
    r = np.full(4, 0.005)
    ref, test = {}, {}
    for s in (100, 200):
        name = f"post/part{s}.vtk"
        ref[name] = write_particles_vtk(tmp_path / "ref" / name, ids, pts, v, r)
        v2 = v.copy()
        if s == 200:
            v2[2] += [0.0, 3e-3, 4e-3]  # atom id 3: |dv| = 5e-3
        perm = [3, 1, 0, 2]
        test[name] = write_particles_vtk(
            tmp_path / "test" / name, np.array(ids)[perm], pts[perm], v2[perm], r[perm]
        )
    cmp = compare_outputs(ref, test)
    vs = series(cmp, "v")
    assert vs.file == "post/part*.vtk"
    assert vs.steps == [100, 200]
    assert vs.worst_step == 200 and vs.max_abs == pytest.approx(5e-3)
    assert series(cmp, "points").passed and series(cmp, "radius").passed
    assert [s.quantity for s in cmp.failing] == ["v"]


def test_vtk_missing_particle_is_reported(tmp_path):
    ref = write_particles_vtk(
        tmp_path / "ref/p.vtk", [1, 2, 3], np.zeros((3, 3)), np.zeros((3, 3)), np.ones(3)
    )
    test = write_particles_vtk(
        tmp_path / "test/p.vtk", [1, 3], np.zeros((2, 3)), np.zeros((2, 3)), np.ones(2)
    )
    cmp = compare_outputs({"p.vtk": ref}, {"p.vtk": test})
    assert not cmp.passed
    assert any(i.kind == "missing-atoms" and "2" in i.message for i in cmp.issues)


def test_mesh_vtk_cell_data(tmp_path):
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    cells = [("triangle", np.array([[0, 1, 2], [1, 3, 2]]))]

    def write(path, stress):
        path.parent.mkdir(parents=True, exist_ok=True)
        meshio.write(
            str(path),
            meshio.Mesh(pts, cells, cell_data={"stress": [np.asarray(stress, float)]}),
            file_format="vtk",
            binary=False,
        )
        return path

    ref = write(tmp_path / "ref/mesh.vtk", [[0, 0, 1.0], [0, 0, 2.0]])
    test = write(tmp_path / "test/mesh.vtk", [[0, 0, 1.0], [0, 0, 2.5]])
    cmp = compare_outputs({"mesh.vtk": ref}, {"mesh.vtk": test})
    stress = series(cmp, "stress")
    assert stress.max_abs == pytest.approx(0.5)
    assert stress.max_rel == pytest.approx(0.25)
    assert not stress.passed and series(cmp, "points").passed


# ------------------------------------------------------------------------------------------ tables

AVE_TIME = """# Time-averaged data for fix piston_force
# TimeStep f_piston_m[1] f_piston_m[2] f_piston_m[3]
100 -7.00163e-06 -1.44362e-06 0.00776359
200 -9.50485e-05 -1.77158e-05 0.00510232
300 -3.09665e-05 -5.77771e-06 0.00105004
"""


def test_ave_time_columns(tmp_path):
    ref = tmp_path / "ref/post/force.txt"
    test = tmp_path / "test/post/force.txt"
    ref.parent.mkdir(parents=True)
    test.parent.mkdir(parents=True)
    ref.write_text(AVE_TIME)
    test.write_text(AVE_TIME.replace("0.00510232", "0.00510242") + "400 0 0 0\n")
    table = read_table(ref)
    assert table.columns == ["f_piston_m[1]", "f_piston_m[2]", "f_piston_m[3]"]
    assert table.keys == [100, 200, 300]
    cmp = compare_outputs({"post/force.txt": ref}, {"post/force.txt": test})
    f3 = series(cmp, "f_piston_m[3]")
    assert f3.worst_step == 200 and f3.max_abs == pytest.approx(1e-7, rel=1e-6)
    assert not f3.passed and series(cmp, "f_piston_m[1]").passed
    assert any(i.kind == "one-sided-steps" and "400" in i.message for i in cmp.issues)


def test_ave_time_vector_mode(tmp_path):
    text = (
        "# Time-averaged data for fix ave\n# TimeStep Number-of-rows\n# Row c_a[1] c_a[2]\n"
        "100 2\n1 1.0 2.0\n2 3.0 4.0\n200 2\n1 1.5 2.5\n2 3.5 4.5\n"
    )
    ref = tmp_path / "ref.txt"
    test = tmp_path / "test.txt"
    ref.write_text(text)
    test.write_text(text.replace("3.5 4.5", "3.5 4.6"))
    table = read_table(ref)
    assert table.keys == [(100, 1), (100, 2), (200, 1), (200, 2)]
    assert table.columns == ["c_a[1]", "c_a[2]"]
    cmp = compare_outputs({"a.txt": ref}, {"a.txt": test})
    s = series(cmp, "c_a[2]")
    assert s.worst_step == 200 and s.max_abs == pytest.approx(0.1)
    assert series(cmp, "c_a[1]").passed


def test_print_file_numbers_and_words(tmp_path):
    ref = tmp_path / "ref.txt"
    test = tmp_path / "test.txt"
    ref.write_text("Velocity of piston: -0.1004215\nenergy 1.5 at 2\n")
    test.write_text("Velocity of piston: -0.1004215\nenergy 1.5 at 3\n")
    cmp = compare_outputs({"p.txt": ref}, {"p.txt": test})
    s = series(cmp, "number2")
    assert s.max_abs == 1.0 and s.key_name == "line" and s.worst_step == 2
    assert series(cmp, "number1").passed
    test.write_text("Velocity of rod: -0.1004215\nenergy 1.5 at 2\n")
    cmp = compare_outputs({"p.txt": ref}, {"p.txt": test})
    assert not cmp.passed and any(i.kind == "text" for i in cmp.issues)


# ------------------------------------------------------------------------------------------ logs

LOG = """LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)
Memory usage per processor = 7.71866 Mbytes
    Step    Atoms         KinEng
       0        2  0.00032724923
     100        2  0.00032724923
WARNING: something happened (../fix.cpp:1)
     200        2  0.00028861898
Loop time of 0.00160015 on 1 procs for 200 steps with 2 atoms, finish time Sun Dec 13 03:24:49 2026

Pair  time (%) = 0.000562399 (35.1466)
Setting up run ...
    Step    Atoms         KinEng            c_1
     200        2  0.00028861898              0
     300        2  0.00010986205            0.5
Loop time of 0.001 on 1 procs for 100 steps with 2 atoms
"""


def test_read_thermo_blocks(tmp_path):
    p = tmp_path / "log.liggghts"
    p.write_text(LOG)
    blocks = read_thermo(p)
    assert [b.columns for b in blocks] == [["Step", "Atoms", "KinEng"], ["Step", "Atoms", "KinEng", "c_1"]]
    assert blocks[0].rows[:, 0].tolist() == [0, 100, 200]  # the WARNING line is skipped
    assert blocks[1].rows[1].tolist() == [300, 2, 0.00010986205, 0.5]
    assert sniff(p) == "log"


def test_thermo_differences_by_step(tmp_path):
    ref = tmp_path / "log.liggghts"
    test = tmp_path / "log.pyliggghts"
    ref.write_text(LOG)
    test.write_text(
        LOG.replace("300        2  0.00010986205", "300        2  0.00010986305").replace(
            "     100        2  0.00032724923\n", ""
        )
    )
    cmp = compare_outputs({}, {}, ref_log=ref, test_log=test)
    ke = series(cmp, "KinEng")
    assert ke.file == "thermo"
    assert ke.worst_step == 300
    assert ke.max_abs == pytest.approx(1e-9, rel=1e-6)
    assert series(cmp, "c_1").passed and series(cmp, "Atoms").passed
    assert any(i.kind == "one-sided-steps" and "100" in i.message for i in cmp.issues)
    assert not cmp.passed


def test_missing_thermo_on_tested_side_fails(tmp_path):
    ref = tmp_path / "log.liggghts"
    test = tmp_path / "log.pyliggghts"
    ref.write_text(LOG)
    test.write_text("pyliggghts\n")
    cmp = Comparison(Tolerance())
    compare_thermo(cmp, ref, test, "thermo", ("liggghts", "pyliggghts"))
    assert not cmp.passed
    assert not compare_outputs({}, {}, ref_log=ref, test_log=test).passed


# ------------------------------------------------------------------------------------------ report


def test_report_files(tmp_path):
    frames = [(s, atoms(step=s)) for s in (0, 100)]
    changed = [(s, [r[:] for r in rows]) for s, rows in frames]
    changed[1][1][0][5] += 1e-4
    ref, test = two_sides(tmp_path, "d.txt", frames, changed)
    cmp = compare_outputs(ref, test)
    table = format_table(cmp)
    assert "quantity" in table and "worst step" in table
    line = next(ln for ln in table.splitlines() if ln.startswith("v "))
    assert "FAIL" in line and "100" in line and "0.0001" in line
    write_json(tmp_path / "c.json", cmp, {"reference": {}, "tested": {}})
    doc = json.loads((tmp_path / "c.json").read_text())
    assert doc["passed"] is False
    v = next(q for q in doc["quantities"] if q["quantity"] == "v")
    assert v["steps"] == [0, 100] and v["worst_step"] == 100 and not v["passed"]
    pytest.importorskip("matplotlib")
    assert write_plot(tmp_path / "c.png", cmp)
    assert (tmp_path / "c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


MESH_POLYDATA = """# vtk DataFile Version 5.1
Generated by LIGGGHTS
ASCII
DATASET POLYDATA
POINTS 6 float
0.17 0.17 0.167442 -0.01 -0.01 0.167442 -0.01 0.17 0.167442
0.17 0.17 0.167442 0.17 -0.01 0.167442 -0.01 -0.01 0.167442

POLYGONS 3 6
OFFSETS vtktypeint64
0 3 6
CONNECTIVITY vtktypeint64
0 1 2 3 4 5
CELL_DATA 2
FIELD FieldData 2
stress 3 2 double
0 0 0 -0.0043262839828 -0.00078963986097 0.14659189083
meshid 1 2 int
0 1
"""

BOUNDING_BOX = """# vtk DataFile Version 5.1
Generated by LIGGGHTS
ASCII
DATASET RECTILINEAR_GRID
DIMENSIONS 2 2 2
X_COORDINATES 2 double
-0.0101 0.1701
Y_COORDINATES 2 double
-0.0101 0.1701
Z_COORDINATES 2 double
-0.0101 0.4101
"""


def test_liggghts_mesh_vtk_and_bounding_box(tmp_path):
    ref = {}
    test = {}
    for name, text, changed in (
        ("post/mesh100.vtk", MESH_POLYDATA, MESH_POLYDATA.replace("-0.0043262839828", "-0.0043272839828")),
        ("post/box_100.vtk", BOUNDING_BOX, BOUNDING_BOX.replace("0.4101", "0.4102")),
    ):
        for side, content, where in (("ref", text, ref), ("test", changed, test)):
            p = tmp_path / side / name
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(content)
            where[name] = p
    mesh = read_vtk(ref["post/mesh100.vtk"])
    assert mesh.points.shape == (6, 3) and mesh.cell_data["stress"].shape == (2, 3)
    assert read_vtk(ref["post/box_100.vtk"]).grid["z_coordinates"][:, 0].tolist() == [-0.0101, 0.4101]
    cmp = compare_outputs(ref, test)
    assert series(cmp, "stress").max_abs == pytest.approx(1e-6, rel=1e-6)
    assert series(cmp, "z_coordinates").max_abs == pytest.approx(1e-4, rel=1e-6)
    assert series(cmp, "x_coordinates").passed and series(cmp, "meshid").passed
    assert {s.quantity for s in cmp.failing} == {"stress", "z_coordinates"}
