"""chart: reading the judged output, its error against a reference, and failure detection."""

import math

import numpy as np
import pytest

from pyliggghts.chart.failure import detect_failure
from pyliggghts.chart.quantity import Series, error_of, parse_quantity, read_quantity, thermo_rows
from pyliggghts.chart.variation import ChartError

AVE = """\
# Time-averaged data for fix piston_force
# TimeStep f_p[1] f_p[2] f_p[3]
0 0 0 0
100 1 2 3
200 2 4 6
"""

LOG = """\
LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)
    Step    Atoms         KinEng
       0        2          1e-3
     100        2          2e-3
Loop time of 0.1 on 1 procs for 100 steps with 2 atoms
    Step    Atoms         KinEng
     100        2          2e-3
WARNING: something
     200        2          3e-3
Loop time of 0.1 on 1 procs for 100 steps with 2 atoms
"""


def test_read_ave_time_by_name_and_number(tmp_path):
    path = tmp_path / "f.txt"
    path.write_text(AVE)
    by_name = read_quantity(parse_quantity("post/f.txt:f_p[3]"), {"post/f.txt": path}, None, 1e-5)
    by_number = read_quantity(parse_quantity("post/f.txt:4"), {"post/f.txt": path}, None, 1e-5)
    np.testing.assert_allclose(by_name.times, [0, 1e-3, 2e-3])
    np.testing.assert_array_equal(by_name.values, [0, 3, 6])
    np.testing.assert_array_equal(by_number.values, by_name.values)
    assert read_quantity(parse_quantity("post/g.txt:1"), {"post/f.txt": path}, None, 1.0) is None
    with pytest.raises(ChartError, match="no column 'f_q'"):
        read_quantity(parse_quantity("post/f.txt:f_q"), {"post/f.txt": path}, None, 1.0)
    with pytest.raises(ChartError, match="columns 1 to 4"):
        read_quantity(parse_quantity("post/f.txt:5"), {"post/f.txt": path}, None, 1.0)


def test_single_row_without_step_is_a_number(tmp_path):
    path = tmp_path / "e.txt"
    path.write_text("0.8999\n")
    s = read_quantity(parse_quantity("e.txt:1"), {"e.txt": path}, None, 1.0)
    assert s.scalar and s.values[0] == 0.8999


def test_thermo_blocks_joined(tmp_path):
    log = tmp_path / "log"
    log.write_text(LOG)
    cols, rows = thermo_rows(log)
    assert cols == ["Step", "Atoms", "KinEng"]
    assert rows[:, 0].tolist() == [0, 100, 200]  # the repeated step 100 once
    s = read_quantity(parse_quantity("thermo:KinEng"), {}, log, 2.0)
    assert s.times.tolist() == [0, 200, 400] and s.values.tolist() == [1e-3, 2e-3, 3e-3]
    assert thermo_rows(tmp_path / "missing")[1].shape == (0, 0)


def test_errors():
    t = np.linspace(0, 1, 11)
    ref = Series(t, np.sin(t))
    assert error_of(Series(t, np.sin(t)), ref) == (0.0, 1.0)
    err, cov = error_of(Series(t, np.sin(t) + 0.1), ref)
    assert err == pytest.approx(0.1) and cov == 1.0
    # a coarser run of a linear signal interpolates exactly
    line = Series(t, 3 * t)
    assert error_of(Series(t[::5], 3 * t[::5]), line)[0] == pytest.approx(0, abs=1e-15)
    # peak normalisation
    assert error_of(Series(t, 3 * t + 0.3), line, "peak")[0] == pytest.approx(0.1)
    # a run that stops half way covers half of the reference
    assert error_of(Series(t[:6], 3 * t[:6]), line)[1] == pytest.approx(0.5)
    # numbers
    assert error_of(Series(None, np.array([0.91])), Series(None, np.array([0.9])))[0] == pytest.approx(0.01)
    assert error_of(Series(None, np.array([0.91])), Series(None, np.array([0.9])), "peak")[0] == \
        pytest.approx(0.01 / 0.9)
    # JSON round trip keeps NaN
    s = Series(t[:2], np.array([1.0, math.nan]))
    back = Series.from_json(s.to_json())
    assert back.times.tolist() == t[:2].tolist() and math.isnan(back.values[1])


COLS = ["Step", "Atoms", "KinEng"]


def table(*rows):
    return np.array(rows, dtype=float)


def test_failure_nan_lost_runaway_first_wins():
    thermo = table([0, 10, 1.0], [100, 10, 2.0], [200, 9, 50.0], [300, 9, math.nan])
    f = detect_failure(0, False, [], COLS, thermo, [], ke_max_ref=2.0)
    assert (f.reason, f.step) == ("lost atoms", 200)
    f = detect_failure(0, False, [], COLS, thermo[[0, 1, 3]], [], ke_max_ref=2.0)
    assert (f.reason, f.step) == ("nan", 300)
    thermo = table([0, 10, 1.0], [100, 10, 25.0])
    assert detect_failure(0, False, [], COLS, thermo, [], ke_max_ref=2.0).reason == "runaway"
    assert detect_failure(0, False, [], COLS, thermo, [], ke_max_ref=2.0, ke_limit=20) is None
    assert detect_failure(0, False, [], COLS, thermo, [], ke_max_ref=None) is None


def test_failure_in_judged_series():
    thermo = table([0, 10, 1.0])
    f = detect_failure(0, False, [], COLS, thermo,
                       [("f", np.array([0.0, 10.0, 20.0]), np.array([1.0, np.inf, 2.0]))], None)
    assert (f.reason, f.step) == ("nan", 10)


def test_failure_of_the_engine():
    thermo = table([0, 514, 1.0], [1000, 514, 1.0])
    f = detect_failure(1, False, ["ERROR: Atom types must start from 1 for granular simulations (x.cpp:1)"],
                       COLS, thermo, [], None)
    assert (f.reason, f.step, f.after) == ("error", 1000, True)
    assert "Atom types" in f.message and f.short() == "error after step 1000"
    f = detect_failure(1, False, ["ERROR: Non-finite position of atom 3 at step 357 (the time step...)"],
                       COLS, thermo, [], None)
    assert (f.step, f.after) == (357, False)
    f = detect_failure(-9, True, [], COLS, thermo, [("f", np.array([0.0, 1500.0]), np.ones(2))], None, timeout=5)
    assert (f.reason, f.step) == ("timeout", 1500) and "5 s" in f.message
    # the sign of trouble comes first; the error is appended
    thermo = table([0, 514, 1.0], [300, 0, 1.0])
    f = detect_failure(1, False, ["ERROR: Lost atoms: original 514 current 0"], COLS, thermo, [], None)
    assert (f.reason, f.step) == ("lost atoms", 300) and "Lost atoms: original" in f.message
