"""chart's deck edits: the time step (with the physical time kept), the skin, variables, dumps."""

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyliggghts.chart.variation import ChartError, DeckEdit, Variation, parse_scale_steps, parse_vary
from pyliggghts.crosscheck.deckscan import apply_until

HYDROGEL_LIKE = """\
units si
neighbor	0.004 bin
variable dt equal 0.00001
timestep  ${dt}
variable ts_move   equal 30000
variable cvel      equal 0.03/(${ts_move}*${dt})
fix piston_force all ave/time 1 100 100 f_p[1] f_p[3] &
    file post/force.txt
thermo		1000
run		1
dump		dmp all custom/vtk 100 post/a*.vtk id x y z
dump_modify	dmp every 200
run             ${ts_move} upto
run             ${ts_move}
"""


def write(tmp_path, text, name="in.deck"):
    path = tmp_path / name
    path.write_text(text)
    return path


def lines_of(path):
    return path.read_text().split("\n")


def test_timestep_through_variable_needs_scaled_run_variable(tmp_path):
    deck = write(tmp_path, HYDROGEL_LIKE)
    edit = DeckEdit(parse_vary("timestep=1e-5,2e-5"), "2e-5")
    with pytest.raises(ChartError, match=r"runs 60000 steps .*instead of 30000.*--scale-steps var:NAME"):
        edit.apply(deck)


def test_timestep_through_variable_keeps_physical_time(tmp_path):
    deck = write(tmp_path, HYDROGEL_LIKE)
    before = lines_of(deck)
    edit = DeckEdit(parse_vary("timestep=1e-5,2e-5"), "2e-5", scale_vars=("ts_move",))
    note = edit.apply(deck)
    after = lines_of(deck)
    assert len(after) == len(before)  # line numbers kept
    assert edit.factor == 0.5 and edit.deck_dt == 1e-5 and edit.run_dt == 2e-5
    assert after[2] == "variable dt equal 2e-5"  # the variable, so cvel follows the new dt
    assert after[3] == "timestep  ${dt}"
    assert after[4] == "variable ts_move equal 15000"
    assert after[6].split()[4:7] == ["1", "50", "50"]  # same averaging window in time
    assert after[6].endswith("file post/force.txt") and after[7] == ""  # continuation joined
    assert after[8] == "thermo\t\t500"
    assert after[9] == "run\t\t1"  # at least one step
    assert after[10].split()[4] == "50" and after[11].split()[3] == "100"
    assert apply_until(deck, 10**9).final_step == 30000  # 60000 * 1e-5 s = 30000 * 2e-5 s
    assert "in.deck:3: 'variable dt equal 0.00001' -> 'variable dt equal 2e-5'" in note


def test_literal_timestep_and_until_factor(tmp_path):
    deck = write(tmp_path, "units si\ntimestep 1e-6\nthermo 100\nrun 3000\nrun 500 every 100 \"print hi\"\n")
    edit = DeckEdit(parse_vary("timestep=1e-6,1e-5"), "1e-5")
    assert edit.factor_of(deck) == pytest.approx(0.1)
    edit.apply(deck)
    assert lines_of(deck)[1:5] == ["timestep 1e-5", "thermo 10", "run 300", 'run 50 every 10 "print hi"']


def test_scale_steps_none_keeps_counts(tmp_path):
    deck = write(tmp_path, HYDROGEL_LIKE)
    edit = DeckEdit(parse_vary("timestep=1e-5,2e-5"), "2e-5", scale_steps=False)
    edit.apply(deck)
    text = deck.read_text()
    assert "variable dt equal 2e-5" in text and "variable ts_move   equal 30000" in text
    assert "thermo\t\t1000" in text and edit.factor_of(deck) == 1.0


@pytest.mark.parametrize("text, message", [
    ("units si\nrun 10\n", "has no timestep command"),
    ("timestep 1e-6\nrun 10\ntimestep 1e-5\nrun 10\n", "sets the timestep more than once"),
])
def test_timestep_refusals(tmp_path, text, message):
    deck = write(tmp_path, text)
    with pytest.raises(ChartError, match=message):
        DeckEdit(parse_vary("timestep=1e-6"), "1e-6").apply(deck)


def test_scale_var_must_exist(tmp_path):
    deck = write(tmp_path, "timestep 1e-6\nrun 10\n")
    with pytest.raises(ChartError, match="defines no variable nope"):
        DeckEdit(parse_vary("timestep=2e-6"), "2e-6", scale_vars=("nope",)).apply(deck)


def test_skin(tmp_path):
    deck = write(tmp_path, HYDROGEL_LIKE)
    DeckEdit(parse_vary("skin=0.002,0.004"), "0.002").apply(deck)
    assert lines_of(deck)[1] == "neighbor\t0.002 bin"
    with pytest.raises(ChartError, match="no neighbor command"):
        DeckEdit(parse_vary("skin=0.002"), "0.002").apply(write(tmp_path, "timestep 1e-6\n", "in.other"))


def test_var_index_goes_through_command_line_equal_is_rewritten(tmp_path):
    deck = write(tmp_path, "variable e index 0.9\nvariable f equal 0.5\nrun 1\n")
    assert DeckEdit(parse_vary("var:e=0.5,0.7"), "0.5").command_line_vars(deck) == [("e", "0.5")]
    assert DeckEdit(parse_vary("var:g=1,2"), "1").command_line_vars(deck) == [("g", "1")]
    edit = DeckEdit(parse_vary("var:f=0.1,0.2"), "0.2")
    assert edit.command_line_vars(deck) == []
    edit.apply(deck)
    assert lines_of(deck)[:2] == ["variable e index 0.9", "variable f equal 0.2"]


def test_no_dumps_and_check_timestep(tmp_path):
    deck = write(tmp_path, HYDROGEL_LIKE)
    edit = DeckEdit(parse_vary("timestep=1e-3"), "1e-3", scale_vars=("ts_move",), no_dumps=True,
                    check_timestep=1000)
    edit.apply(deck)
    text = deck.read_text()
    assert "# dropped by chart --no-dumps: dump dmp all custom/vtk 100" in text
    assert "# dropped by chart --no-dumps: dump_modify dmp every 200" in text
    lines = lines_of(deck)
    i = lines.index("fix chart_check all check/timestep/gran 10 0 0")
    assert lines[i + 1].startswith("run")


def test_parse_vary_and_scale_steps():
    assert parse_vary("timestep=1e-6, 2e-6") == Variation("timestep", "", ("1e-6", "2e-6"))
    assert parse_vary("dt=1e-6").kind == "timestep"
    assert parse_vary("var:e=0.5,0.9").reference_value() == "0.5"
    assert parse_vary("timestep=2e-6,1e-6").reference_value() == "1e-6"
    assert parse_vary("skin=0.001,0.004").reference_value() == "0.004"
    for bad in ("timestep", "timestep=", "timestep=a", "timestep=-1", "timestep=1,1", "gravity=1",
                "var:1x=2"):
        with pytest.raises(ChartError):
            parse_vary(bad)
    assert parse_scale_steps(["var:a,var:b"]) == (True, ("a", "b"))
    assert parse_scale_steps(["none"]) == (False, ())
    with pytest.raises(ChartError):
        parse_scale_steps(["none,var:a"])
    with pytest.raises(ChartError):
        parse_scale_steps(["run"])


@settings(max_examples=200, deadline=None)
@given(nevery=st.integers(1, 50), mult=st.integers(1, 40), data=st.data(),
       k=st.sampled_from([0.001, 0.01, 0.1, 0.2, 0.5, 0.3, 2.0, 3.0, 10.0]))
def test_ave_time_triple_stays_valid(nevery, mult, data, k):
    nfreq = nevery * mult
    nrepeat = data.draw(st.integers(1, mult))
    edit = DeckEdit(Variation("timestep", "", ("1",)), "1")
    edit.factor = k
    new = {}
    edit._scale_ave_time(["fix", "a", "all", "ave/time", str(nevery), str(nrepeat), str(nfreq)], new)
    e, r, f = int(new[4]), int(new[5]), int(new[6])
    # LIGGGHTS' conditions: Nfreq a multiple of Nevery, (Nrepeat-1)*Nevery < Nfreq
    assert e >= 1 and r >= 1 and f % e == 0 and (r - 1) * e < f
    assert abs(f - nfreq * k) <= max(e, 1)


def test_edit_is_callable_on_a_path(tmp_path):
    deck = write(tmp_path, "timestep 1e-6\nrun 10\n")
    assert "timestep 2e-6" in DeckEdit(parse_vary("timestep=2e-6"), "2e-6")(Path(deck))
