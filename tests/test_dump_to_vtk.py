"""``pyliggghts vtk``: text dumps to legacy VTK files and a .vtk.series time index, read back with
VTK's own reader; the run's own custom/vtk and mesh/vtk series get the index too."""

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
from conftest import DATA, copy_example
from output_support import make_dump, read_liggghts_dump
from test_output_dump_vtk import MODES, two_meshes, vtk_python

from pyliggghts import LIGGGHTS

READER = """
import sys
from vtkmodules.vtkIOLegacy import vtkUnstructuredGridReader
for path in sys.argv[1:]:
    r = vtkUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    o = r.GetOutput()
    pts = o.GetPoints()
    print("FILE", r.GetErrorCode(), o.GetNumberOfPoints(), o.GetNumberOfCells())
    print("points", " ".join(repr(c) for i in range(o.GetNumberOfPoints()) for c in pts.GetPoint(i)))
    pd = o.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        print(pd.GetArrayName(i), a.GetNumberOfComponents(),
              " ".join(repr(c) for k in range(a.GetNumberOfTuples()) for c in a.GetTuple(k)))
"""


def read_with_vtk(paths):
    """[{'error', 'npoints', 'ncells', 'points', name: (ncomp, values)}] from VTK's legacy reader."""
    python = vtk_python()
    if python is None:
        pytest.skip("VTK's Python bindings are not installed (Debian: python3-paraview)")
    out = subprocess.run([python, "-c", READER, *map(str, paths)], capture_output=True, text=True, check=True)
    files = []
    for line in out.stdout.splitlines():
        words = line.split()
        if words[0] == "FILE":
            files.append({"error": int(words[1]), "npoints": int(words[2]), "ncells": int(words[3])})
        elif words[0] == "points":
            files[-1]["points"] = np.array([float(w) for w in words[1:]]).reshape(-1, 3)
        else:
            files[-1][words[0]] = (int(words[1]), np.array([float(w) for w in words[2:]]))
    return files


def pyliggghts(*args, cwd):
    return subprocess.run([sys.executable, "-m", "pyliggghts", *args], cwd=cwd, capture_output=True, text=True)


def series(path):
    """[(name, time)] of a .vtk.series index, times to 12 digits"""
    return [(f["name"], float(f"{f['time']:.12g}")) for f in json.loads(path.read_text())["files"]]


def test_liggghts_dump_with_many_snapshots(tmp_path):
    shutil.copy(DATA / "collision" / "dump_headon.txt", tmp_path)
    proc = pyliggghts("vtk", "dump_headon.txt", "--dt", "1e-6", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    snaps = read_liggghts_dump(tmp_path / "dump_headon.txt")
    index = series(tmp_path / "dump_headon.vtk.series")
    assert index == [(f"dump_headon_{step}.vtk", float(f"{step * 1e-6:.12g}")) for step, _ in snaps]
    assert len(index) == 31
    files = read_with_vtk([tmp_path / name for name, _ in index[::10]])
    for got, (_, cols) in zip(files, snaps[::10], strict=True):
        assert got["error"] == 0 and got["npoints"] == 2 and got["ncells"] == 2
        xyz = np.column_stack([np.array(cols[c], dtype=float) for c in "xyz"])
        np.testing.assert_array_equal(got["points"], xyz)
        vel = np.column_stack([np.array(cols[c], dtype=float) for c in ("vx", "vy", "vz")])
        assert got["v"][0] == 3
        np.testing.assert_array_equal(got["v"][1], vel.ravel())
        np.testing.assert_array_equal(got["id"][1], [1, 2])


def test_star_and_percent_patterns_of_our_own_run(tmp_path, monkeypatch):
    copy_example("collision", tmp_path)
    monkeypatch.chdir(tmp_path)
    with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
        deck = (tmp_path / "in.collision").read_text()
        lmp.commands_string(deck.replace("run\t\t3000", "dump s all custom 1000 post/s*.txt id type x y z vx vy vz"
                                         "\nrun 3000"))
        x_end = lmp.extract_atom("x").copy()
    proc = pyliggghts("vtk", "post/s*.txt", "--dt", "1e-6", "--ascii", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    index = series(tmp_path / "post" / "s.vtk.series")
    assert index == [("s0.vtk", 0.0), ("s1000.vtk", 0.001), ("s2000.vtk", 0.002), ("s3000.vtk", 0.003)]
    assert (tmp_path / "post" / "s0.vtk").read_text().splitlines()[2] == "ASCII"
    last = read_with_vtk([tmp_path / "post" / "s3000.vtk"])[0]
    assert last["npoints"] == 4 and last["type"][1].tolist() == [1, 1, 1, 1]
    np.testing.assert_allclose(last["points"], x_end, rtol=1e-5)  # the text dump's %g
    # two processors' pieces of one dump (LIGGGHTS' %): merged step by step
    lines = (tmp_path / "post" / "s3000.txt").read_text().splitlines()
    head, rows = lines[:9], lines[9:]
    for proc_id, part in enumerate((rows[:1], rows[1:])):
        piece = head[:3] + [str(len(part))] + head[4:] + part
        (tmp_path / "post" / f"p.{proc_id}.txt").write_text("\n".join(piece) + "\n")
    proc = pyliggghts("vtk", "post/p.%.txt", "--dt", "1e-6", "-o", "post/merged", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert series(tmp_path / "post" / "merged.vtk.series") == [("merged3000.vtk", 0.003)]
    merged = read_with_vtk([tmp_path / "post" / "merged3000.vtk"])[0]
    np.testing.assert_array_equal(merged["points"], last["points"])


def test_bad_input_is_an_error_line(tmp_path):
    (tmp_path / "not_a_dump.txt").write_text("hello\n")
    proc = pyliggghts("vtk", "not_a_dump.txt", "--dt", "1e-6", cwd=tmp_path)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert proc.stderr.strip() == ("ERROR: not_a_dump.txt: not a dump custom text file: expected "
                                   "'ITEM: TIMESTEP' at line 1")
    proc = pyliggghts("vtk", "none*.txt", "--dt", "1e-6", cwd=tmp_path)
    assert proc.returncode == 1 and proc.stderr.strip() == "ERROR: No dump file matches none*.txt"


def test_a_runs_custom_vtk_series_gets_its_times(tmp_path, monkeypatch):
    copy_example("collision", tmp_path)
    monkeypatch.chdir(tmp_path)
    with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
        deck = (tmp_path / "in.collision").read_text()
        lmp.commands_string(deck.replace("run\t\t3000", "dump v all custom/vtk 1500 post/part*.vtk id type vx vy vz"
                                         "\nrun 3000"))
        index = series(tmp_path / "post" / "part.vtk.series")  # written at the end of the run
        assert index == [("part0.vtk", 0.0), ("part1500.vtk", 0.0015), ("part3000.vtk", 0.003)]
        lmp.command("run 1500")
    assert series(tmp_path / "post" / "part.vtk.series")[-1] == ("part4500.vtk", 0.0045)


def test_a_mesh_vtk_series_gets_its_times(tmp_path):
    sim = two_meshes()
    sim.dt = 1e-5
    d = make_dump(sim, "m", "all", "mesh/vtk", 1, tmp_path / "m*.vtk", *MODES["face"].split())
    for step in (10, 20):
        sim.ntimestep = step
        d.write()
    d.flush()
    assert series(tmp_path / "m.vtk.series") == [("m10.vtk", 1e-4), ("m20.vtk", 2e-4)]


PARAVIEW = """
import sys
from paraview.simple import OpenDataFile, servermanager
reader = OpenDataFile(sys.argv[1])
times = list(reader.TimestepValues)
reader.UpdatePipeline(times[-1])
points = servermanager.Fetch(reader).GetNumberOfPoints()
print(type(reader).__name__, len(times), repr(times[1]), repr(times[-1]), points)
"""


def test_paraview_reads_the_index_as_its_time_axis(tmp_path):
    """Debian's ParaView (python3-paraview) opens the .vtk.series with the snapshots' times."""
    python = "/usr/bin/python3"
    if not shutil.which(python) or subprocess.run([python, "-c", "import paraview.simple"],
                                                  capture_output=True).returncode != 0:
        pytest.skip("ParaView's Python modules are not installed (Debian: python3-paraview)")
    shutil.copy(DATA / "collision" / "dump_headon.txt", tmp_path)
    assert pyliggghts("vtk", "dump_headon.txt", "--dt", "1e-6", cwd=tmp_path).returncode == 0
    out = subprocess.run([python, "-c", PARAVIEW, "dump_headon.vtk.series"], cwd=tmp_path, capture_output=True,
                         text=True, check=True).stdout.split()
    assert out == ["LegacyVTKReader", "31", "0.0001", "0.003", "2"]
