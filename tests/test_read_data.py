"""read_data: the Atoms and Velocities sections of a LIGGGHTS data file (atom_style sphere)."""

import io
import math
import os

import numpy as np
import pytest

from pyliggghts.deck.interpreter import Interpreter
from pyliggghts.errors import DeckError

HEADER = """LIGGGHTS data file written by hand

3 atoms
2 atom types

0 1 xlo xhi
0 2 ylo yhi
0 3 zlo zhi
"""

# comments, blank lines inside the section, image flags; ids out of order
ATOMS = """
Atoms # sphere

7 2 0.2 1000 0.5 0.5 0.5 0 0 0
# a comment line

3 1 0.1 2500 0.25 1.25 2.25 1 -1 2   # trailing comment
5 1 0.3 2000 0.1 0.2 0.3 0 0 0
"""

VELOCITIES = """
Velocities

5 0.1 0.2 0.3 1 2 3
7 -1 -2 -3 4 5 6
3 0.0 0.0 1e-3 0 0 -1.5
"""

DECK = "atom_style sphere\nunits si\nread_data data.test\n"


def read(tmp_path, data):
    (tmp_path / "data.test").write_text(data)
    (tmp_path / "in.test").write_text(DECK)
    interp = Interpreter(screen=io.StringIO(), log=None)
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        interp.run_file("in.test")
    finally:
        os.chdir(cwd)
    return interp.sim.atoms


def error_of(tmp_path, data):
    with pytest.raises(DeckError) as info:
        read(tmp_path, data)
    return str(info.value)


def test_atoms_and_velocities_land_on_their_atoms(tmp_path):
    a = read(tmp_path, HEADER + ATOMS + VELOCITIES)
    assert a.n == 3
    assert a.tag[:3].tolist() == [7, 3, 5] and a.type[:3].tolist() == [2, 1, 1]
    assert a.radius[:3].tolist() == [0.1, 0.05, 0.15]
    assert a.x[1].tolist() == [0.25, 1.25, 2.25]
    assert a.image[:3].tolist() == [[0, 0, 0], [1, -1, 2], [0, 0, 0]]
    assert a.rmass[0] == pytest.approx(4.0 / 3.0 * math.pi * 0.1**3 * 1000)
    # velocities are matched by atom id, not by line
    assert a.v[:3].tolist() == [[-1, -2, -3], [0.0, 0.0, 1e-3], [0.1, 0.2, 0.3]]
    assert a.omega[:3].tolist() == [[4, 5, 6], [0, 0, -1.5], [1, 2, 3]]


def test_numbers_are_read_to_the_last_bit(tmp_path):
    text = ["1.0000000000000002", "0.1", "3.14159265358979311", "2.2250738585072014e-308", "1e-310"]
    rows = "".join(f"{k + 1} 1 1 2500 {v} {v} {v}\n" for k, v in enumerate(text))
    # (x from 0 to 4: every value inside the box, which is periodic and would map one outside in)
    header = HEADER.replace("3 atoms", f"{len(text)} atoms").replace("0 1 xlo xhi", "0 4 xlo xhi")
    a = read(tmp_path, header + "\nAtoms\n\n" + rows)
    assert a.x[: len(text), 0].tolist() == [float(v) for v in text]


@pytest.mark.parametrize("rows, message", [
    ("7 2 0.2 1000 0.5 0.5 0.5\n3 1 0.1 2500 0.25 1.25\n5 1 0.3 2000 0.1 0.2 0.3\n",
     "Incorrect atom format in data file"),
    ("7 2 0.2 1000 0.5 0.5 0.5 0\n3 1 0.1 2500 0.25 1.25 2 0\n5 1 0.3 2000 0.1 0.2 0.3 0\n",
     "Incorrect atom format in data file"),
    ("7 2 0.2 1000 0.5 0.5 0.5\n3 1 0.1 2500 0.25 1.25 x\n5 1 0.3 2000 0.1 0.2 0.3\n",
     "Incorrect atom format in data file"),
    ("7 2 0.2 1000 0.5 0.5 0.5\n3 1 0.1 2500 0.25 1.25 2\n", "Unexpected end of data file"),
    ("7 3 0.2 1000 0.5 0.5 0.5\n3 1 0.1 2500 0.25 1.25 2\n5 1 0.3 2000 0.1 0.2 0.3\n",
     "Invalid atom type in Atoms section of data file"),
    ("7 2 0.2 0 0.5 0.5 0.5\n3 1 0.1 2500 0.25 1.25 2\n5 1 0.3 2000 0.1 0.2 0.3\n",
     "Invalid density in Atoms section of data file"),
])
def test_bad_atoms_sections_are_errors(tmp_path, rows, message):
    assert message in error_of(tmp_path, HEADER + "\nAtoms\n\n" + rows)


@pytest.mark.parametrize("rows, message", [
    ("5 0 0 0 0 0 0\n7 0 0 0 0 0 0\n4 0 0 0 0 0 0\n", "Invalid atom ID in Velocities section of data file"),
    ("5 0 0 0 0 0 0\n7 0 0 0 0 0 0\n99 0 0 0 0 0 0\n", "Invalid atom ID in Velocities section of data file"),
    ("5 0 0 0 0 0 0\n7 0 0 0 0 0\n3 0 0 0 0 0 0\n", "Incorrect velocity format in data file"),
])
def test_bad_velocities_sections_are_errors(tmp_path, rows, message):
    assert message in error_of(tmp_path, HEADER + ATOMS + "\nVelocities\n\n" + rows)


def test_a_large_file_is_read_as_numbers(tmp_path):
    # 20 000 atoms: every column lands where it belongs
    n = 20000
    rng = np.random.default_rng(3)
    x = rng.random((n, 3))
    d = 0.01 + 0.001 * rng.random(n)
    rows = "".join(f"{k + 1} 1 {dk!r} 2500 {xk[0]!r} {xk[1]!r} {xk[2]!r}\n"
                   for k, (dk, xk) in enumerate(zip(d.tolist(), x.tolist(), strict=True)))
    header = HEADER.replace("3 atoms", f"{n} atoms").replace("2 atom types", "1 atom types")
    a = read(tmp_path, header + "\nAtoms\n\n" + rows)
    assert np.array_equal(a.x[:n], x) and np.array_equal(a.radius[:n], 0.5 * d)
    assert np.array_equal(a.tag[:n], np.arange(1, n + 1))
