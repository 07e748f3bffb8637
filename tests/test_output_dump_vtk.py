"""dump custom/vtk and dump mesh/vtk against the legacy VTK files LIGGGHTS 3.8 (through VTK 9.1)
wrote for tests/data/output/in.output, in.edge and in.mesh."""

import shutil
import subprocess
import sys

import numpy as np
import pytest
from output_support import (
    AVETIME,
    EDGE,
    MESH,
    OUT,
    command,
    dump_modify,
    exact_sim,
    make_dump,
    new_sim,
    read_binary_particles,
    read_vtk,
    stand_in_mesh,
    thermo_runs,
)

from pyliggghts.errors import DeckError

PART = "id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius".split()
ONE = "mass vx radius diameter tqx tqy tqz density id".split()


def same_bytes(path, reference):
    return path.read_bytes() == reference.read_bytes()


@pytest.mark.parametrize("step", [100, 200, 300])
def test_particles_and_box_match_liggghts_byte_for_byte(tmp_path, step):
    sim = exact_sim(step)
    make_dump(sim, "dvtk", "all", "custom/vtk", 100, tmp_path / "part*.vtk", *PART).write()
    assert same_bytes(tmp_path / f"part{step}.vtk", OUT / f"part{step}.vtk")
    assert same_bytes(tmp_path / f"partboundingBox_{step}.vtk", OUT / f"partboundingBox_{step}.vtk")


def test_array_order_vectors_label_and_single_file(tmp_path):
    sim = exact_sim(300)
    d = make_dump(sim, "dvtk2", "all", "custom/vtk", 100, tmp_path / "one.vtk", *ONE)
    dump_modify(d, "label", "OneFile")
    d.write()
    assert same_bytes(tmp_path / "one.vtk", OUT / "one.vtk")
    assert same_bytes(tmp_path / "one_boundingBox.vtk", OUT / "one_boundingBox.vtk")
    names = list(read_vtk(tmp_path / "one.vtk")["point"])
    assert names == ["id", "mass", "vx", "radius", "diameter", "tq", "density"]


def test_empty_group_writes_points_only(tmp_path):
    sim = new_sim(boundary=("f", "f", "p"))
    sim.add_group("none")
    sim.atoms.add(tag=[1], type=[1], x=[[0.03, 0.03, 0.006]], radius=[0.005], rmass=[1.0], mask=[1])
    for step in (0, 10):
        sim.ntimestep = step
        make_dump(sim, f"e{step}", "none", "custom/vtk", 10, tmp_path / "empty*.vtk", "id", "type",
                  "x", "y", "z", "vx").write()
        assert same_bytes(tmp_path / f"empty{step}.vtk", EDGE / f"empty{step}.vtk")
    assert same_bytes(tmp_path / "emptyboundingBox_0.vtk", EDGE / "emptyboundingBox_0.vtk")


def test_binary_legacy_layout(tmp_path):
    points, arrays = read_binary_particles(EDGE / "bin10.vtk")
    sim = new_sim(boundary=("f", "f", "p"))
    sim.ntimestep = 10
    n = len(points)
    sim.atoms.add(tag=arrays["id"][:, 0], type=arrays["type"][:, 0], x=points, v=arrays["v"],
                  radius=np.full(n, 0.005), rmass=np.ones(n), mask=np.ones(n, dtype=np.int64))
    d = make_dump(sim, "e3", "all", "custom/vtk", 10, tmp_path / "bin*.vtk", "id", "type", "vx", "vy", "vz")
    dump_modify(d, "binary", "yes")
    d.write()
    assert same_bytes(tmp_path / "bin10.vtk", EDGE / "bin10.vtk")
    assert same_bytes(tmp_path / "binboundingBox_10.vtk", EDGE / "binboundingBox_10.vtk")


def test_component_arrays_and_sort(tmp_path):
    sim = exact_sim(100)
    sim.atoms.image[:] = [[1, 0, -1]] * sim.atoms.n
    d = make_dump(sim, "s", "all", "custom/vtk", 1, tmp_path / "s.vtk", "vx", "vz", "id", "ix", "iy", "iz")
    dump_modify(d, "sort", -4)  # packed columns: x y z id ix iy iz vx vz -> descending by id
    d.write()
    data = read_vtk(tmp_path / "s.vtk")
    assert list(data["point"]) == ["id", "i", "vx", "vz"]
    assert data["point"]["id"].tolist() == [4, 3, 2, 1]
    assert data["types"][("point", "i")] == "int"
    np.testing.assert_allclose(data["points"], sim.atoms.x[::-1], rtol=1e-6)


@pytest.mark.parametrize(("args", "message"), [
    (("d", "all", "custom/vtk", 1, "p.vtp", "id"),
     "dump custom/vtk: pyliggghts writes legacy .vtk files only, not .vtp"),
    (("d", "all", "custom/vtk", 1, "p.xyz", "id"),
     "dump custom/vtk: Could not find allowed filetype for serial writing. "
     "Allowed file extensions for this dump style are: .vtk .vtu .pvtu .vtp .pvtp"),
    (("d", "all", "custom/vtk", 1, "p%.vtk", "id"),
     "dump custom/vtk: It is no longer allowed to enable parallel writing by setting the % character, "
     "please see the documentation for help. Allowed file extensions for this dump style are: "
     ".vtk .vtu .pvtu .vtp .pvtp"),
    (("d", "all", "custom/vtk", 1, "p.vtk", "bogus"),
     "Could not identify particle_property in dump/catalyst"),
    (("d", "all", "custom/vtk", 1, "p.vtk", "c_no"), "Could not find dump particle compute ID"),
    (("d", "all", "mesh/vtk", 1, "m.vtk", "plate"), "Dump mesh/vtk: No dump quantity selected"),
    (("d", "all", "mesh/vtk", 1, "m.vtk", "output", "edges", "id"),
     "Dump mesh/vtk: wrong argument for 'output'"),
])
def test_vtk_dump_errors(tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    sim = exact_sim(50)
    sim.meshes["plate"] = stand_in_mesh(np.zeros((1, 3, 3)) + np.eye(3))
    with pytest.raises(DeckError) as err:
        make_dump(sim, *args)
    assert err.value.message == message


# ---- mesh/vtk ------------------------------------------------------------------------------------
def plate_force(step):
    """f_plate[1..3] of in.output at ``step`` (17 digits): at steps 100, 200 and 300 one particle
    touches the first triangle only, so that is the force on that triangle."""
    (run,) = [r for r in thermo_runs(AVETIME / "log.txt", 13) if any(s == step for s, _ in r)]
    return dict(run)[step][0:3]


@pytest.mark.parametrize("step", [100, 200, 300])
def test_mesh_matches_liggghts_byte_for_byte(tmp_path, step):
    ref = read_vtk(OUT / f"mesh{step}.vtk")
    f = np.zeros((2, 3))
    f[0] = plate_force(step)
    assert np.allclose(ref["cell"]["stress"][0], f[0] / 0.005, rtol=1e-9)
    v = np.repeat(ref["cell"]["v"][:, None, :], 3, axis=1)  # translation: every vertex alike
    mesh = stand_in_mesh(ref["points"], f_tri=f, node_velocity=v, normal=[[0, 0, 1]] * 2, area=[0.005] * 2)
    sim = new_sim()
    sim.ntimestep = step
    sim.meshes["plate"] = mesh
    make_dump(sim, "dmesh", "all", "mesh/vtk", 100, tmp_path / "mesh*.vtk", "id", "stress",
              "stresscomponents", "vel").write()
    assert same_bytes(tmp_path / f"mesh{step}.vtk", OUT / f"mesh{step}.vtk")


def test_plain_mesh_has_no_stress_arrays(tmp_path):
    ref = read_vtk(EDGE / "m10.vtk")
    sim = new_sim()
    sim.ntimestep = 10
    sim.meshes["plate"] = stand_in_mesh(ref["points"], track_stress=False, moving=False)
    make_dump(sim, "e5", "all", "mesh/vtk", 10, tmp_path / "m*.vtk", "id", "area", "stress").write()
    assert same_bytes(tmp_path / "m10.vtk", EDGE / "m10.vtk")


def two_meshes():
    """The rotating stress plate and the fixed wall of in.mesh at step 20, from LIGGGHTS' files
    (stress and velocities printed with 11 digits, points as float)."""
    face = read_vtk(MESH / "face20.vtk")
    interp = read_vtk(MESH / "interp20.vtk")
    nodes = face["points"].reshape(-1, 3, 3)
    area = face["cell"]["area"]
    f = face["cell"]["stress"] * area[:, None]
    v = interp["point"]["v"].reshape(-1, 3, 3)
    plate = stand_in_mesh(nodes[:2], f_tri=f[:2], node_velocity=v[:2], area=area[:2])
    wall = stand_in_mesh(nodes[2:], area=area[2:], track_stress=False, moving=False)
    sim = new_sim()
    sim.ntimestep = 20
    sim.meshes["plate"] = plate
    sim.meshes["wall"] = wall
    return sim


MODES = {
    "face": "id stress stresscomponents vel area owner index",
    "interp": "output interpolate id stress vel",
    "orig": "output original stress vel id",
    "plateonly": "plate vel stress",
}


@pytest.mark.parametrize("name", sorted(MODES))
def test_mesh_modes_and_merged_meshes_have_liggghts_layout(tmp_path, name):
    """Every line equal except the normal and shear stress, which LIGGGHTS computed from its normal in
    double precision while the stand-in rebuilds the normal from the float points (1e-7 apart)."""
    sim = two_meshes()
    make_dump(sim, name, "all", "mesh/vtk", 10, tmp_path / f"{name}*.vtk", *MODES[name].split()).write()
    ours = (tmp_path / f"{name}20.vtk").read_text().split("\n")
    ref = (MESH / f"{name}20.vtk").read_text().split("\n")
    assert len(ours) == len(ref)
    array = None
    for a, b in zip(ours, ref, strict=True):
        words = b.split()
        if len(words) == 4 and words[3] in ("int", "float", "double"):
            array = words[0]
        if a != b:
            assert array in ("normal_stress_average", "shear_stress_average"), (a, b)
            np.testing.assert_allclose([float(w) for w in a.split()], [float(w) for w in words], rtol=1e-7)


def test_mesh_velocity_stays_once_moved(tmp_path):
    sim = two_meshes()
    d = make_dump(sim, "v", "all", "mesh/vtk", 1, tmp_path / "v*.vtk", "plate", "vel", "id")
    d.write()
    sim.meshes["plate"].moving = False  # the move/mesh fix was removed: LIGGGHTS keeps "v"
    sim.ntimestep = 21
    d.write()
    assert "v" in read_vtk(tmp_path / "v21.vtk")["cell"]


def test_mesh_unknown_property_and_missing_mesh(tmp_path):
    sim = two_meshes()
    d = make_dump(sim, "c", "all", "mesh/vtk", 1, tmp_path / "c.vtk", "id", "temperatureField")
    with pytest.raises(DeckError, match="Illegal dump mesh/vtk command, unknown keyword or mesh"):
        d.init()
    empty = new_sim()
    with pytest.raises(DeckError, match="No mesh was added to the dump"):
        make_dump(empty, "m", "all", "mesh/vtk", 1, tmp_path / "m.vtk", "id")
    assert "Dump mesh cannot find any fix of type 'mesh/surface' to dump" in empty.ctx.out.getvalue()


def test_dump_modify_binary_and_compressor(tmp_path):
    sim = two_meshes()
    d = make_dump(sim, "b", "all", "mesh/vtk", 1, tmp_path / "b.vtk", "id")
    d.modify(command("dump_modify", "b", "compressor", "zlib"), ["compressor", "zlib"])
    assert d.vtk_binary
    assert "Vtk dump will switch to binary writing as compressor is used" in sim.ctx.out.getvalue()
    with pytest.raises(DeckError, match=r"Illegal dump_modify command \[binary\]"):
        d.modify(command("dump_modify", "b", "binary", "maybe"), ["binary", "maybe"])


# ---- the files open in VTK itself (the reader ParaView uses) --------------------------------------
def vtk_python():
    """A Python interpreter that can import VTK (in-process, or Debian's python3-paraview), or None."""
    try:
        import vtkmodules.vtkIOLegacy  # noqa: F401

        return sys.executable
    except ImportError:
        pass
    for candidate in ("/usr/bin/python3", shutil.which("python3")):
        if candidate and subprocess.run([candidate, "-c", "import vtkmodules.vtkIOLegacy"],
                                        capture_output=True).returncode == 0:
            return candidate
    return None


READER = """
import sys
from vtkmodules.vtkIOLegacy import vtkPolyDataReader, vtkRectilinearGridReader
for path in sys.argv[1:]:
    reader = vtkRectilinearGridReader() if "boundingBox" in path else vtkPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    out = reader.GetOutput()
    names = []
    for data in (out.GetCellData(), out.GetPointData()):
        names += [data.GetArrayName(i) for i in range(data.GetNumberOfArrays())]
    print(path.rsplit("/", 1)[-1], reader.GetErrorCode(), out.GetNumberOfPoints(), out.GetNumberOfCells(),
          " ".join(names))
"""


def test_files_read_back_with_vtk(tmp_path):
    python = vtk_python()
    if python is None:
        pytest.skip("VTK's Python bindings are not installed (Debian: python3-paraview)")
    sim = exact_sim(100)
    make_dump(sim, "p", "all", "custom/vtk", 1, tmp_path / "p*.vtk", *PART).write()
    msim = two_meshes()
    make_dump(msim, "m", "all", "mesh/vtk", 1, tmp_path / "m.vtk", *MODES["face"].split()).write()
    files = [str(tmp_path / "p100.vtk"), str(tmp_path / "pboundingBox_100.vtk"), str(tmp_path / "m.vtk")]
    result = subprocess.run([python, "-c", READER, *files], capture_output=True, text=True, check=True)
    lines = result.stdout.strip().split("\n")
    assert lines[0] == "p100.vtk 0 4 4 id type i v f radius omega"
    assert lines[1] == "pboundingBox_100.vtk 0 8 1 "
    assert lines[2] == ("m.vtk 0 9 3 normal_stress_average shear_stress_average stress meshid owner area "
                        "index v")
