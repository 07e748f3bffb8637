"""Bad data files are refused like LIGGGHTS refuses them, and where LIGGGHTS runs on with NaN
(a NaN radius, density or velocity) or with what sscanf made of a count, pyliggghts refuses too.

Each data.* file in tests/data/bad_files is the collision example's data file with one fault;
each *.stl a two-triangle plane with one fault, read by in.mesh (one sphere above the plane)."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EXAMPLES

BAD = Path(__file__).parent / "data" / "bad_files"

# fault -> (pyliggghts' message, whether LIGGGHTS stops with the same message: "same", a prefix
# of ours: "prefix", or runs on / says something unrelated: None)
CASES = {
    "nan_x": ("Did not assign all atoms correctly: 1 atoms with a non-finite coordinate", "prefix"),
    "inf_z": ("Did not assign all atoms correctly: 1 atoms with a non-finite coordinate", "prefix"),
    "outside": ("Did not assign all atoms correctly: 1 atoms outside the fixed boundaries of the box", "prefix"),
    "inverted_box": ("Box bounds are invalid", "same"),
    "nan_box": ("Invalid header line in data file: -0.05 nan ylo yhi", None),
    "nan_count": ("Invalid header line in data file: nan atoms", None),
    "float_count": ("Invalid header line in data file: 4.5 atoms", None),
    "more_atoms": ("Incorrect atom format in data file", "same"),
    "fewer_atoms": ("Unknown identifier in data file: 4 1 0.01 2500 0.00525 0.02 0.000125", "same"),
    "truncated": ("Unexpected end of data file", "same"),
    "truncated_velocities": ("Unexpected end of data file", "same"),
    "binary": ("Incorrect atom format in data file", "same"),
    "nan_id": ("Invalid atom ID in Atoms section of data file", "same"),
    "nan_type": ("Invalid atom type in Atoms section of data file", "same"),
    "nan_radius": ("Invalid radius in Atoms section of data file", None),
    "nan_density": ("Invalid density in Atoms section of data file", None),
    "nan_velocity": ("Non-finite velocity in Velocities section of data file (atom 2)", None),
}


def deck(tmp_path, fault):
    text = (EXAMPLES / "collision" / "in.collision").read_text()
    text = text.replace("read_data\tdata.collision", "read_data\tbad.data").replace("run\t\t3000", "run\t\t10")
    assert "bad.data" in text and "run\t\t10" in text
    (tmp_path / "in.bad").write_text(text)
    shutil.copy(BAD / f"data.{fault}", tmp_path / "bad.data")
    (tmp_path / "post").mkdir()
    return text.splitlines().index("read_data\tbad.data") + 1


def test_every_fault_file_has_a_case():
    assert sorted(p.name[5:] for p in BAD.glob("data.*") if p.name != "data.one_sphere") == sorted(CASES)
    assert sorted(p.stem for p in BAD.glob("*.stl")) == sorted(MESHES)


@pytest.mark.parametrize("fault", sorted(CASES))
def test_refused(tmp_path, fault):
    line = deck(tmp_path, fault)
    run = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.bad", "-log", "none"], cwd=tmp_path,
                         capture_output=True, text=True, errors="replace", timeout=900)
    assert run.returncode == 1 and "Traceback" not in run.stderr, run.stderr
    assert run.stderr.splitlines()[-1] == f"ERROR: {CASES[fault][0]} (in.bad:{line})"


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("fault", sorted(f for f, (_, how) in CASES.items() if how))
def test_liggghts_says_the_same(tmp_path, fault):
    deck(tmp_path, fault)
    cmd = ["liggghts", "-in", "in.bad", "-log", "none", "-echo", "none"]
    if shutil.which("stdbuf"):
        cmd = ["stdbuf", "-o0", "-e0", *cmd]
    run = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    errors = [x for x in (run.stdout + run.stderr).splitlines() if x.startswith("ERROR")]
    theirs = errors[0].split(": ", 1)[1].rsplit(" (", 1)[0]
    ours, how = CASES[fault]
    assert ours == theirs if how == "same" else ours.startswith(theirs + ": ")


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("fault", ["nan_radius", "nan_density", "nan_velocity"])
def test_liggghts_runs_on_with_nan(tmp_path, fault):
    """Where pyliggghts is stricter than LIGGGHTS: LIGGGHTS runs these to the end."""
    deck(tmp_path, fault)
    run = subprocess.run(["liggghts", "-in", "in.bad", "-log", "none", "-echo", "none"], cwd=tmp_path,
                         capture_output=True, text=True, errors="replace", timeout=120)
    assert run.returncode == 0 and "Loop time of" in run.stdout


# mesh fault -> (pyliggghts' message or None for a clean run, LIGGGHTS' as in CASES)
LOST = "Please use 'boundary m m m' or scale/translate/rotate the mesh or change its dynamics"
MESHES = {
    "stl_nan": ("Mesh (id plane): 1 mesh elements have been lost / left the domain: element 2 has a vertex "
                "that is not a finite number", "prefix"),
    "stl_inf": ("Mesh (id plane): 1 mesh elements have been lost / left the domain: element 2 has a vertex "
                "that is not a finite number", "prefix"),
    "stl_outside": (f"Mesh (id plane): All 2 mesh elements have been lost / left the domain. {LOST}", "lost"),
    "stl_partly_outside": (f"Mesh (id plane): 1 mesh elements have been lost / left the domain. {LOST}", "lost"),
    # LIGGGHTS runs with the flat triangle, reads what it can of a truncated file, and fails on a
    # binary file whose header starts with 'solid' (it takes it for an ASCII one)
    "stl_degenerate": ("Mesh (id plane): 1 degenerate mesh elements (zero area), the first is element 2", None),
    "stl_truncated": ("Cannot read STL file mesh.stl: could not convert string to float: 'vertex'", None),
    # meshio reads the facets of a file whose facet lacks its 'outer loop' line, the vertices right
    "stl_missing_line": (None, None),
    "stl_binary_solid": (None, None),
    "stl_binary_plain": (None, None),
}


def mesh_deck(tmp_path, fault):
    shutil.copy(BAD / "in.mesh", tmp_path / "in.mesh")
    shutil.copy(BAD / "data.one_sphere", tmp_path / "data.one_sphere")
    shutil.copy(BAD / f"{fault}.stl", tmp_path / "mesh.stl")
    return (BAD / "in.mesh").read_text().splitlines().index("fix\t\tplane all mesh/surface file mesh.stl type 1") + 1


@pytest.mark.parametrize("fault", sorted(MESHES))
def test_mesh_refused(tmp_path, fault):
    line = mesh_deck(tmp_path, fault)
    run = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.mesh", "-log", "none"], cwd=tmp_path,
                         capture_output=True, text=True, errors="replace", timeout=900)
    assert "Traceback" not in run.stderr and "Warning" not in run.stderr, run.stderr
    message = MESHES[fault][0]
    if message is None:
        assert run.returncode == 0 and "Loop time of" in run.stdout, run.stderr
        assert "containing 2 triangle(s)" in run.stdout
    else:
        assert run.returncode == 1
        last = run.stderr.splitlines()[-1]
        assert last == f"ERROR: {message} (in.mesh:{line})"


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("fault", sorted(f for f, (_, how) in MESHES.items() if how))
def test_liggghts_says_the_same_of_the_mesh(tmp_path, fault):
    mesh_deck(tmp_path, fault)
    cmd = ["liggghts", "-in", "in.mesh", "-log", "none", "-echo", "none"]
    if shutil.which("stdbuf"):
        cmd = ["stdbuf", "-o0", "-e0", *cmd]
    run = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    errors = [x for x in (run.stdout + run.stderr).splitlines() if x.startswith("ERROR")]
    theirs = errors[0].split(": ", 1)[1].strip()  # LIGGGHTS' message goes on over several lines
    ours, how = MESHES[fault]
    if how == "prefix":
        assert ours.startswith(theirs.rstrip(".") + ": ")
    else:
        assert ours.startswith(theirs + " ")
