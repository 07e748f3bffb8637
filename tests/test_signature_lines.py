"""Commands and styles read through their signatures: each bad line keeps the message it had
when the words were read by hand (and LIGGGHTS' wording where LIGGGHTS has one)."""

import io

import pytest

from pyliggghts.deck.interpreter import Interpreter
from pyliggghts.errors import DeckError

HEAD = "atom_style sphere\nboundary f f f\nregion b block 0 1 0 1 0 1\ncreate_box 2 b\n"
PAIR = "pair_style gran model hertz tangential history\n"

# a line, and what reading it ends with; "!" starts the deck with that line, "P " after a pair style
CASES = [
    ('timestep', 'ERROR: Illegal timestep command (in.t:5)'),
    ('timestep 0', 'ERROR: Timestep must be > 0 (in.t:5)'),
    ('timestep -1', 'ERROR: Timestep must be > 0 (in.t:5)'),
    ('timestep nan', 'ERROR: Expected floating point parameter in input script or data file (in.t:5)'),
    ('timestep 1e-5 2', 'ERROR: Illegal timestep command (in.t:5)'),
    ('timestep 1_0', 'ERROR: Expected floating point parameter in input script or data file (in.t:5)'),
    ('timestep 1e-5', 'OK'),
    ('neighbor 0.1', 'ERROR: Illegal neighbor command (in.t:5)'),
    ('neighbor -0.1 bin', 'ERROR: Illegal neighbor command (in.t:5)'),
    ('neighbor 0.1 foo', 'ERROR: Illegal neighbor command (in.t:5)'),
    ('neighbor abc bin', 'ERROR: Expected floating point parameter in input script or data file (in.t:5)'),
    ('neighbor 0.1 bin extra', 'ERROR: Illegal neighbor command (in.t:5)'),
    ('neighbor 0.1 nsq', 'OK'),
    ('neigh_modify', 'ERROR: Illegal neigh_modify command (in.t:5)'),
    ('neigh_modify every 0', 'ERROR: Illegal neigh_modify command (in.t:5)'),
    ('neigh_modify every', 'ERROR: Illegal neigh_modify command (in.t:5)'),
    ('neigh_modify delay -1', 'ERROR: Illegal neigh_modify command (in.t:5)'),
    ('neigh_modify check maybe', 'ERROR: Illegal neigh_modify command (in.t:5)'),
    ('neigh_modify foo 1', 'ERROR: Illegal neigh_modify command (in.t:5)'),
    ('neigh_modify exclude type 1 2', 'ERROR: neigh_modify exclude is not supported by pyliggghts (in.t:5)'),
    ('neigh_modify contact_distance_factor 0.5',
     'ERROR: Illegal neigh_modify command. Please set contact_distance_factor value >=1 (in.t:5)'),
    ('neigh_modify every 1 delay 0 check yes', 'OK'),
    ('neigh_modify page 100000', 'OK'),
    ('reset_timestep', 'ERROR: Illegal reset_timestep command (in.t:5)'),
    ('reset_timestep -1', 'ERROR: Timestep must be >= 0 (in.t:5)'),
    ('reset_timestep 10.5', 'OK'),
    ('reset_timestep abc', 'ERROR: Expected integer parameter in input script or data file (in.t:5)'),
    ('reset_timestep 5 6', 'ERROR: Illegal reset_timestep command (in.t:5)'),
    ('!units foo', 'ERROR: Illegal units command (in.t:1)'),
    ('!units real', 'ERROR: units real is not supported by pyliggghts (use si, cgs or lj) (in.t:1)'),
    ('!units si si', 'ERROR: Illegal units command (in.t:1)'),
    ('units si', 'ERROR: Units command after simulation box is defined (in.t:5)'),
    ('!boundary f f', 'ERROR: Illegal boundary command (in.t:1)'),
    ('boundary f f f', 'ERROR: Boundary command after simulation box is defined (in.t:5)'),
    ('!boundary p f f', 'ERROR: Periodic boundaries (p) are not supported by pyliggghts yet (in.t:1)'),
    ('!boundary pf f f', 'ERROR: Both sides of boundary must be periodic (in.t:1)'),
    ('!boundary x f f', 'ERROR: Illegal boundary command (in.t:1)'),
    ('!boundary fm f f', 'OK'),
    ('!newton', 'ERROR: Illegal newton command (in.t:1)'),
    ('!newton yes', 'ERROR: Illegal newton command (in.t:1)'),
    ('!newton on off extra', 'ERROR: Illegal newton command (in.t:1)'),
    ('!newton off', 'OK'),
    ('!soft_particles maybe', "ERROR: soft_particles expects 'yes' or 'no' (in.t:1)"),
    ('!hard_particles yes', 'OK'),
    ('!communicate', 'ERROR: Illegal communicate command (in.t:1)'),
    ('!communicate foo', 'ERROR: Illegal communicate command (in.t:1)'),
    ('!communicate single vel yes', 'OK'),
    ('!comm_modify', 'ERROR: Illegal comm_modify command (in.t:1)'),
    ('!processors 1 1', 'ERROR: Illegal processors command (in.t:1)'),
    ('!processors 1 1 1', 'OK'),
    ('!region b', 'ERROR: Illegal region command (in.t:1)'),
    ('!region b sphere 0 0 0 1',
     'ERROR: region style sphere is a LIGGGHTS style that pyliggghts does not support yet (in.t:1)'),
    ('!region b blocks 0 1', 'ERROR: Invalid region style: blocks (did you mean block?) (in.t:1)'),
    ('!region b block 0 1 0 1 0', 'ERROR: Illegal region command (in.t:1)'),
    ('!region b block 0 1 0 1 0 x', 'ERROR: Expected floating point parameter in input script or data file (in.t:1)'),
    ('!region b block 0 1 0 1 0 1 units lattice',
     'ERROR: Region units lattice is not supported by pyliggghts (use units box) (in.t:1)'),
    ('!region b block 0 1 0 1 0 1 units', 'ERROR: Illegal region command (in.t:1)'),
    ('!region b block 0 1 0 1 0 1 side foo', 'ERROR: Illegal region command (in.t:1)'),
    ('!region b block 0 1 0 1 0 1 foo bar', 'ERROR: Illegal region command (in.t:1)'),
    ('!create_box 1 b', 'ERROR: Create_box region ID does not exist (in.t:1)'),
    ('!region b block 0 1 0 1 0 1\\ncreate_box 0 b',
     'ERROR: Expected floating point parameter in input script or data file (in.t:1)'),
    ('!region b block 0 1 0 1 0 1\\ncreate_box 1',
     'ERROR: Expected floating point parameter in input script or data file (in.t:1)'),
    ('!region b block 0 1 0 1 0 1\\ncreate_box 1 c',
     'ERROR: Expected floating point parameter in input script or data file (in.t:1)'),
    ('!region b block 0 1 0 1 0 1\\ncreate_box x b',
     'ERROR: Expected floating point parameter in input script or data file (in.t:1)'),
    ('create_box 1 b', 'ERROR: Cannot create_box after simulation box is defined (in.t:5)'),
    ('pair_coeff * *', 'ERROR: Pair_coeff command before pair_style is defined (in.t:5)'),
    ('P pair_coeff * *', 'OK'),
    ('P pair_coeff 1', 'ERROR: Incorrect args for pair coefficients (in.t:6)'),
    ('P pair_coeff 1 3', 'ERROR: Incorrect args for pair coefficients (in.t:6)'),
    ('P pair_coeff +1 *', 'OK'),
    ('P pair_coeff 1_0 *', 'ERROR: Incorrect args for pair coefficients (in.t:6)'),
    ('P pair_coeff x *', 'ERROR: Incorrect args for pair coefficients (in.t:6)'),
    ('P pair_coeff 1 2 3', 'ERROR: Incorrect args for pair coefficients (in.t:6)'),
    ('fix 1 all nve/sphere', 'OK'),
    ('fix 1 all nve/sphere update', 'ERROR: Illegal fix nve/sphere command (in.t:5)'),
    ('fix 1 all nve/sphere update dipole',
     'ERROR: Fix nve/sphere update dipole is not supported by pyliggghts (in.t:5)'),
    ('fix 1 all nve/sphere update foo', 'ERROR: Illegal fix nve/sphere command (in.t:5)'),
    ('fix 1 all nve/sphere foo', 'ERROR: Illegal fix nve/sphere command (in.t:5)'),
    ('compute 1 all ke', 'OK'),
    ('compute 1 all ke halfstep', 'OK'),
    ('compute 1 all ke foo', 'ERROR: Illegal compute ke option (in.t:5)'),
    ('compute 1 all ke halfstep halfstep', 'ERROR: Illegal compute ke command (in.t:5)'),
    ('compute 1 all erotate/sphere foo', 'ERROR: Illegal compute erotate/sphere option (in.t:5)'),
    ('fix p all property/global youngsModulus peratomtype',
     'ERROR: Illegal fix property/global command, not enough arguments (in.t:5)'),
    ('fix p all property/global youngsModulus foo 1',
     'ERROR: Fix property/global (id p): Unknown style. Valid styles are scalar, vector, atomtype/peratomtype, matrix, or atomtypepair/peratomtypepair (in.t:5)'),  # noqa: E501
    ('fix p all property/global youngsModulus peratomtype 5e6 abc',
     'ERROR: Expected floating point parameter in input script or data file (in.t:5)'),
    ('fix p all property/global youngsModulus peratomtype 5e6 5e6', 'OK'),
    ('fix p all property/global cof peratomtypepair 0 1',
     'ERROR: Fix property/global (id p): the number of columns must be a positive integer (in.t:5)'),
    ('fix p all property/global cof peratomtypepair 2.5 1',
     'ERROR: Expected integer parameter in input script or data file (in.t:5)'),
    ('fix p all property/global cof peratomtypepair 2',
     'ERROR: Fix property/global (id p): not enough arguments (in.t:5)'),
    ('fix p all property/global cof peratomtypepair 2 1 2 3',
     'ERROR: Fix property/global (id p): the number of default values must be a multiple of nCols. (in.t:5)'),
    ('fix p all property/global cof peratomtypepair 2 1 2 3 4',
     'ERROR: Fix property/global (id p): per-atomtype property matrix must be symmetric (in.t:5)'),
    ('fix p all property/global cof matrix 2 1 2 3 4', 'OK'),
    ('fix p all property/global cof scalar 2', 'OK'),
    ('fix c all check/timestep/gran 1 0.1',
     'ERROR: Illegal fix check/timestep/gran command, not enough arguments (in.t:5)'),
    ('fix c all check/timestep/gran 0 0.1 0.1', 'ERROR: Illegal fix check/timestep/gran command (in.t:5)'),
    ('fix c all check/timestep/gran 1 0.1 0.1 warn', "ERROR: Fix check/timestep/gran (id c): not enough arguments for 'warn' (in.t:5)"),  # noqa: E501
    ('fix c all check/timestep/gran 1 0.1 0.1 warn maybe', "ERROR: Fix check/timestep/gran (id c): expecting 'yes' or 'no' after 'warn' (in.t:5)"),  # noqa: E501
    ('fix c all check/timestep/gran 1 0.1 0.1 vmax x',
     'ERROR: Expected floating point parameter in input script or data file (in.t:5)'),
    ('fix c all check/timestep/gran 1 0.1 0.1 foo',
     'ERROR: Fix check/timestep/gran (id c): unknown keyword or wrong keyword order: foo (in.t:5)'),
    ('fix c all check/timestep/gran check_every_time 1 0.1',
     'ERROR: Illegal fix check/timestep/gran command, not enough arguments (in.t:5)'),
    ('fix c all check/timestep/gran check_every_time 1 0.1 0.1 error yes', 'OK'),
    ('fix e all external', 'ERROR: Illegal fix external command (in.t:5)'),
    ('fix e all external pf/callback 1', 'ERROR: Illegal fix external command (in.t:5)'),
    ('fix e all external pf/callback 1 0', 'ERROR: Illegal fix external command (in.t:5)'),
    ('fix e all external pf/callback 1 1 1', 'ERROR: Illegal fix external command (in.t:5)'),
    ('fix e all external pf/array 2', 'OK'),
    ('fix e all external pf/foo 2', 'ERROR: Illegal fix external command (in.t:5)'),
    ('fix m all mesh/surface', "ERROR: Fix mesh/surface (id m): expecting keyword 'file' or 'fix' (in.t:5)"),
    ('fix m all mesh/surface foo', "ERROR: Fix mesh/surface (id m): expecting keyword 'file' or 'fix' (in.t:5)"),
    ('fix m all mesh/surface file', 'ERROR: Fix mesh/surface (id m): not enough arguments (in.t:5)'),
    ('fix m all mesh/surface file nofile.stl', 'ERROR: Cannot open mesh file nofile.stl (in.t:5)'),
    ('fix m all mesh/surface file nofile.stl type 0', "ERROR: Fix mesh/surface (id m): 'type' > 0 required (in.t:5)"),
    ('fix m all mesh/surface file nofile.stl type', 'ERROR: Fix mesh/surface (id m): not enough arguments (in.t:5)'),
    ('fix m all mesh/surface file nofile.stl precision 0.1',
     'ERROR: Fix mesh/surface (id m): 0 < precision < 0.001 required (in.t:5)'),
    ('fix m all mesh/surface file nofile.stl rotate foo 0 0 1 angle 5', "ERROR: Fix mesh/surface (id m): expecting keyword 'axis' after keyword 'rotate' (in.t:5)"),  # noqa: E501
    ('fix m all mesh/surface file nofile.stl rotate axis 0 0 1 ang 5', "ERROR: Fix mesh/surface (id m): expecting keyword 'angle' after axis definition (in.t:5)"),  # noqa: E501
    ('fix m all mesh/surface file nofile.stl rotate axis 0 0 1',
     'ERROR: Fix mesh/surface (id m): not enough arguments (in.t:5)'),
    ('fix m all mesh/surface file nofile.stl foo 1', 'ERROR: Fix mesh/surface (id m): unknown keyword foo (in.t:5)'),
    ('fix m all mesh/surface file nofile.stl min_feature_length 1',
     'ERROR: Fix mesh/surface (id m): min_feature_length is a LIGGGHTS keyword of fix mesh/surface that pyliggghts does not support yet (in.t:5)'),  # noqa: E501
    ('fix m all mesh/surface/stress file nofile.stl stress maybe', "ERROR: Fix mesh/surface/stress (id m): expecting 'on' or 'off' after keyword 'stress' (in.t:5)"),  # noqa: E501
    ('fix m all mesh/surface file nofile.stl stress on',
     'ERROR: Fix mesh/surface (id m): unknown keyword stress (in.t:5)'),
    ('fix mc all multicontact/halfspace foo 1',
     'ERROR: Fix multicontact/halfspace (id mc): unknown keyword or wrong keyword order: foo (in.t:5)'),
    ('fix mc all multicontact/halfspace geometric_prefactor 0',
     'ERROR: Fix multicontact/halfspace (id mc): geometric_prefactor > 0 required (in.t:5)'),
]


def outcome(line):
    head = HEAD
    if line.startswith("!"):
        head, line = "", line[1:]
    elif line.startswith("P "):
        head, line = HEAD + PAIR, line[2:]
    interp = Interpreter(screen=io.StringIO(), log=None)
    try:
        interp.run_text(head + line + "\n", "in.t")
    except DeckError as err:
        return str(err)
    return "OK"


@pytest.mark.parametrize("line, expected", CASES)
def test_line(line, expected):
    assert outcome(line) == expected
