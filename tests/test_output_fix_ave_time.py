"""fix ave/time against the files LIGGGHTS 3.8 wrote for tests/data/output/in.output.

tests/data/output/in.avetime is in.output printing, with 17 digits on every step, each value its
four ave/time fixes sample; replaying those values through the fix as the engine calls it (init
and setup at the start of each run, end_of_step after each step) must give LIGGGHTS' files.
"""

import numpy as np
import pytest
from output_support import AVETIME, Ctx, command, make_fix, new_sim, thermo_runs

from pyliggghts.errors import DeckError


class Sampled:
    """A compute or fix whose values are the current row of the log (``slot`` picks the column)."""

    def __init__(self, ident, row, slot=None, size_vector=0):
        self.id = ident
        self.row = row
        self.slot = slot
        self.has_scalar = slot is not None
        self.size_vector = size_vector
        self.global_freq = 1

    def scalar(self):
        return self.row[0][self.slot]

    def vector(self, i):
        return self.row[0][i - 1]

    def close(self):
        pass


FIXES = [
    ("fav", "all", "ave/time", 1, 10, 20, "f_plate[1]", "f_plate[2]", "f_plate[3]", "file", "force.txt"),
    ("fav2", "all", "ave/time", 5, 4, 40, "c_rke", "c_kec", "v_zz", "file", "run.txt", "ave", "running",
     "title1", "my title", "start", 100),
    ("fav3", "all", "ave/time", 10, 1, 10, "f_plate", "file", "vec.txt", "mode", "vector"),
    ("fav4", "all", "ave/time", 2, 3, 10, "c_kec", "f_plate[3]", "file", "window.txt", "ave", "window", 3,
     "off", 1),
]


def replay(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    row = [None]
    sim = new_sim(Ctx({"zz": lambda: row[0][11]}))
    sim.fixes.append(Sampled("plate", row, size_vector=9))  # f_plate[1..9] = columns 0..8
    sim.computes["rke"] = Sampled("rke", row, slot=9)
    sim.computes["kec"] = Sampled("kec", row, slot=10)
    fixes = [make_fix(sim, *args) for args in FIXES]
    for run in thermo_runs(AVETIME / "log.txt", 13):
        sim.ntimestep, row[0] = run[0]
        for fix in fixes:
            fix.init()
        for fix in fixes:
            fix.setup()
        for step, values in run[1:]:
            sim.ntimestep, row[0] = step, values
            for fix in fixes:
                fix.end_of_step()
    return sim, fixes


def test_output_files_match_liggghts_byte_for_byte(tmp_path, monkeypatch):
    sim, fixes = replay(tmp_path, monkeypatch)
    for fix in fixes:
        fix.close()
    for name in ("force.txt", "run.txt", "vec.txt", "window.txt"):
        assert (tmp_path / name).read_bytes() == (AVETIME / name).read_bytes(), name


def test_values_seen_by_thermo_and_variables(tmp_path, monkeypatch):
    sim, (fav, fav2, fav3, fav4) = replay(tmp_path, monkeypatch)
    last = (AVETIME / "force.txt").read_text().split("\n")[-2].split()
    assert last[0] == "300"
    assert [f"{fav.vector(i):g}" for i in (1, 2, 3)] == last[1:]
    assert fav.global_freq == 20 and fav.size_vector == 3 and not fav.has_scalar
    # mode vector, one value: f_fav3[i] is row i of the last sum, not divided by the block count
    assert fav3.size_vector == 9 and fav3.vector(3) == fav3.total[2, 0]
    assert fav4.size_vector == 2
    with pytest.raises(DeckError):
        fav.vector(4)


def test_nvalid_schedule():
    sim = new_sim()
    sim.fixes.append(Sampled("plate", [[0.0] * 9], size_vector=9))
    f = make_fix(sim, "a", "all", "ave/time", 5, 4, 40, "f_plate[1]")
    assert f.nvalid == 25  # 40 - (4-1)*5
    f1 = make_fix(sim, "b", "all", "ave/time", 10, 1, 10, "f_plate[1]")
    assert f1.nvalid == 0  # Nrepeat 1 on a multiple of Nfreq: this very step
    f2 = make_fix(sim, "c", "all", "ave/time", 5, 4, 40, "f_plate[1]", "start", 100)
    assert f2.nvalid == 105
    sim.ntimestep = 31
    f3 = make_fix(sim, "d", "all", "ave/time", 5, 4, 40, "f_plate[1]")
    assert f3.nvalid == 65


def test_header_is_written_when_the_fix_is_created(tmp_path):
    sim = new_sim()
    sim.fixes.append(Sampled("plate", [[0.0] * 9], size_vector=9))
    make_fix(sim, "h", "all", "ave/time", 1, 1, 1, "f_plate[1]", "f_plate[2]", "file", tmp_path / "h.txt",
             "title2", "# step fx fy")
    assert (tmp_path / "h.txt").read_text() == "# Time-averaged data for fix h\n# step fx fy\n"


def test_overwrite_keeps_only_the_last_block(tmp_path):
    sim = new_sim()
    row = [[1.0] * 9]
    sim.fixes.append(Sampled("plate", row, size_vector=9))
    f = make_fix(sim, "o", "all", "ave/time", 1, 1, 1, "f_plate[1]", "file", tmp_path / "o.txt",
                 "ave", "running", "overwrite")
    f.init()
    f.setup()  # step 0 is a sampling step: Nrepeat 1 on a multiple of Nfreq
    for step, value in ((1, 3.0), (2, 8.0)):
        sim.ntimestep, row[0] = step, [value] * 9
        f.end_of_step()
    f.close()
    assert (tmp_path / "o.txt").read_text().split("\n")[2:] == ["2 4", ""]
    assert np.isclose(f.scalar(), 4.0)


@pytest.mark.parametrize(("words", "message"), [
    ((1, 1, 1), "Illegal fix ave/time command"),
    ((0, 1, 1, "f_plate[1]"), "Illegal fix ave/time command"),
    ((2, 3, 5, "f_plate[1]"), "Illegal fix ave/time command"),
    ((2, 3, 4, "f_plate[1]"), "Illegal fix ave/time command"),
    ((1, 1, 1, "f_plate[1]", "ave", "window", 0), "Illegal fix ave/time command"),
    ((1, 1, 1, "f_plate[1]", "overwrite"), "Illegal fix ave/time command"),
    ((1, 1, 1, "f_plate[1]", "off", 2), "Invalid fix ave/time off column"),
    ((1, 1, 1, "f_nothing"), "Fix ID for fix ave/time does not exist"),
    ((1, 1, 1, "c_nothing"), "Compute ID for fix ave/time does not exist"),
    ((1, 1, 1, "f_plate"), "Fix ave/time fix does not calculate a scalar"),
    ((1, 1, 1, "f_plate[10]"), "Fix ave/time fix vector is accessed out-of-range"),
    ((1, 1, 1, "f_plate[1]", "mode", "vector"), "Fix ave/time fix does not calculate an array"),
    ((1, 1, 1, "v_nothing"), "Variable name for fix ave/time does not exist"),
    ((1, 1, 1, "v_zz", "mode", "vector"), "Fix ave/time cannot use variable with vector mode"),
    ((1, 1, 1, "f_plate[1]", "file", "/nonexistent/dir/x.txt"),
     "Cannot open fix ave/time file /nonexistent/dir/x.txt"),
    ((1, 1, 1, "f_plate[1]", "colour", "red"), "Illegal fix ave/time command"),
])
def test_errors_use_liggghts_wording(words, message):
    sim = new_sim(Ctx({"zz": 1.0}))
    sim.fixes.append(Sampled("plate", [[0.0] * 9], size_vector=9))
    with pytest.raises(DeckError) as err:
        make_fix(sim, "bad", "all", "ave/time", *words)
    assert err.value.message == message


def test_incompatible_fix_frequency():
    sim = new_sim()
    slow = Sampled("slow", [[0.0] * 9], size_vector=9)
    slow.global_freq = 4
    sim.fixes.append(slow)
    with pytest.raises(DeckError, match="Fix for fix ave/time not computed at compatible time"):
        make_fix(sim, "x", "all", "ave/time", 2, 1, 2, "f_slow[1]")
    make_fix(sim, "y", "all", "ave/time", 4, 1, 4, "f_slow[1]")
    assert command("fix").name == "fix"
