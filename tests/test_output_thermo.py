"""Thermo output against the logs LIGGGHTS 3.8 wrote for tests/data/output/in.output and in.edge.

Stand-in values are read back from those logs: printing a value read from an 8-digit (or
12-digit) column with the same format gives the same characters, so the comparison is exact.
"""

import re
from pathlib import Path

import pytest
from output_support import AVETIME, EDGE, OUT, Ctx, command, exact_sim, new_sim, thermo_runs

from pyliggghts.errors import DeckError, SimulationError
from pyliggghts.io import thermo as thermo_module
from pyliggghts.io.thermo import Thermo, get_thermo
from pyliggghts.styles.base import Compute, Fix


class Value:
    """A compute or fix whose scalar/vector is whatever the test puts in ``current``."""

    def __init__(self, ident, size_vector=0, has_scalar=True):
        self.id = ident
        self.size_vector = size_vector
        self.has_scalar = has_scalar
        self.global_freq = 1
        self.current = 0.0

    def scalar(self):
        return self.current

    def vector(self, i):
        return self.current

    def close(self):
        pass


def log_block(path, header_start):
    """(header line, [value lines]) of the first thermo block whose header starts so."""
    lines = Path(path).read_text().split("\n")
    k = next(i for i, line in enumerate(lines) if line.startswith(header_start))
    values = []
    for line in lines[k + 1:]:
        if not re.match(r"^\s+\d+ ", line):
            break
        values.append(line)
    return lines[k], values


def patch_keywords(sim, table):
    original = sim.thermo_keyword

    def keyword(name):
        return table[name]() if name in table else original(name)

    sim.thermo_keyword = keyword


def patch_ke(monkeypatch, value):
    monkeypatch.setattr(thermo_module, "kinetic_energy", lambda sim: value())


def test_custom_style_matches_liggghts_log(monkeypatch):
    header, lines = log_block(OUT / "log.txt", "    Step    Atoms         KinEng            rke")
    ctx = Ctx({"zz": lambda: row[6]})
    sim = new_sim(ctx)
    sim.atoms.add(tag=[1, 2, 3, 4], type=[1, 1, 2, 1], radius=[0.005] * 4, rmass=[1.0] * 4, mask=[1] * 4)
    rke, kec = Value("rke"), Value("kec")
    sim.computes.update(rke=rke, kec=kec)
    fav = Value("fav", size_vector=3, has_scalar=False)
    sim.fixes.append(fav)
    patch_ke(monkeypatch, lambda: row[2])
    words = "custom step atoms ke c_rke c_kec f_fav[3] v_zz vol time dt".split()
    th = Thermo(sim, words, command("thermo_style", *words))
    th.every = 40
    assert th.header() == header
    for line in lines:
        row = [float(w) for w in line.split()]
        sim.ntimestep = int(row[0])
        rke.current, kec.current, fav.current = row[3], row[4], row[5]
        assert th.line() == line


def test_style_one_norm_and_formats_match_liggghts_log(monkeypatch):
    lines = Path(EDGE / "log.txt").read_text().split("\n")
    heads = [i for i, line in enumerate(lines) if line.startswith("    Step    Atoms")]
    sim = new_sim()
    sim.atoms.add(tag=[1, 2], type=[1, 2], radius=[0.005] * 2, rmass=[1.0] * 2, mask=[1] * 2)
    state = {}
    patch_ke(monkeypatch, lambda: state["ke"])
    patch_keywords(sim, {"cpu": lambda: state["cpu"]})

    def check(th, k, ke_scale=1.0):
        assert th.header() == lines[k]
        j = k + 1
        while re.match(r"^\s+\d+ ", lines[j]):
            words = lines[j].split()
            sim.ntimestep = int(words[0])
            state["ke"] = float(words[2]) * ke_scale
            state["cpu"] = float(words[-1])
            assert th.line() == lines[j]
            j += 1
        return j - k - 1

    th = get_thermo(sim)  # the default style: one
    assert check(th, heads[0]) == 2
    th.modify(command("thermo_modify"), ["norm", "yes", "format", "float", "%20.12g"])
    assert check(th, heads[1], ke_scale=2.0) == 2  # KinEng per atom
    new = Thermo(sim, "custom step atoms ke vol cpu".split())
    new.modify(command("thermo_modify"), ["format", "3", "%10.4f", "lost", "warn", "flush", "yes"])
    assert check(new, heads[2]) == 3


def test_ke_and_erotate_keywords_equal_liggghts_to_the_last_digit():
    run = dict(thermo_runs(AVETIME / "log.txt", 13)[1])
    for step in (50, 100, 200, 300):
        sim = exact_sim(step)
        th = Thermo(sim, ["custom", "ke", "erotate"])
        th.modify(command("thermo_modify"), ["format", "float", "%.17g"])
        th.header()
        assert th.line() == f"{run[step][10]:.17g} {run[step][9]:.17g} "


def test_multi_line_layout():
    sim = new_sim()
    sim.atoms.add(tag=[1], type=[1], radius=[0.005], rmass=[2.0], v=[[1.0, 0.0, 0.0]], mask=[1])
    sim.ntimestep = 12
    th = Thermo(sim, ["multi"])
    assert th.header() is None
    assert th.line().split("\n") == [
        "---------------- Step       12 ----- CPU =      0.0000 (sec) ----------------",
        "Step     =             12 Atoms    =              1 KinEng   =         1.0000 ",
        "CPU      =         0.0000 ",
    ]


def test_cpu_is_zero_on_the_setup_line_only():
    sim = new_sim()
    patch_keywords(sim, {"cpu": lambda: 1.5})
    th = Thermo(sim, ["custom", "step", "cpu"])
    th.header()
    assert th.line() == "       0              0 "
    assert th.line() == "       0            1.5 "


def test_column_names_keep_eight_characters_of_the_id():
    sim = new_sim(Ctx({"a_long_variable_name": 1.0}))
    sim.fixes.append(Value("piston_m", size_vector=3, has_scalar=False))
    th = Thermo(sim, "custom step f_piston_m[1] v_a_long_variable_name".split())
    assert th.header() == "    Step       piston_m       a_long_v "


def test_summary_lines():
    sim = new_sim()
    sim.atoms.add(tag=[1, 2, 3, 4], type=[1] * 4, radius=[0.005] * 4, rmass=[1.0] * 4, mask=[1] * 4)
    th = get_thermo(sim)
    lines = th.summary(1.5429e-05, 1)
    assert re.fullmatch(r"Loop time of 1\.5429e-05 on 1 procs for 1 steps with 4 atoms, finish time "
                        r"\w{3} \w{3} [ \d]\d \d\d:\d\d:\d\d \d{4}", lines[0])
    assert lines[1:] == [""]
    ref = Path(OUT / "log.txt").read_text().split("\n")
    start = next(i for i, line in enumerate(ref) if line.startswith("Loop time"))
    loop = float(ref[start].split()[3])
    seconds = [float(ref[start + k].split()[4]) for k in range(3, 7)]
    timings = dict(zip(("pair", "neigh", "comm", "output"), seconds, strict=True))
    full = th.summary(loop, 1, timings=timings, neighbors=0, neighbor_builds=0, dangerous_builds=0)
    expected = ref[start:start + len(full)]
    # the printed times have 6 digits, so "Other" (the rest of the loop time) may differ in the last
    assert [line for k, line in enumerate(full) if k not in (0, 7)] == \
        [line for k, line in enumerate(expected) if k not in (0, 7)]
    assert re.fullmatch(r"Other time \(%\) = \S+ \(\S+\)", full[7]) and expected[7].startswith("Other time")


def test_thermo_errors_use_liggghts_wording():
    sim = new_sim(Ctx({}))
    sim.computes["kec"] = Value("kec")
    sim.fixes.append(Value("fav", size_vector=3, has_scalar=False))
    for words, message in [
        (["bogus"], "Illegal thermo style command"),
        (["custom"], "Illegal thermo style custom command"),
        (["custom", "temp"], "Invalid keyword in thermo_style custom command"),
        (["custom", "c_nope"], "Could not find thermo custom compute ID"),
        (["custom", "c_kec[1]"], "Thermo compute does not compute vector"),
        (["custom", "f_fav"], "Thermo fix does not compute scalar"),
        (["custom", "f_fav[4]"], "Thermo fix vector is accessed out-of-range"),
        (["custom", "f_fav[0]"], "Index between variable brackets must be positive"),
        (["custom", "v_none"], "Could not find thermo custom variable name"),
    ]:
        with pytest.raises(DeckError) as err:
            Thermo(sim, words, command("thermo_style", *words))
        assert err.value.message == message, words
    th = Thermo(sim, ["one"])
    for words in (["lost"], ["norm", "maybe"], ["format", "9", "%g"], ["colour", "red"]):
        with pytest.raises(DeckError, match="Illegal thermo_modify command"):
            th.modify(command("thermo_modify", *words), words)
    with pytest.raises(DeckError, match="Thermo_modify int format does not contain d character"):
        th.modify(command("thermo_modify"), ["format", "int", "%g"])


def test_fix_frequency_must_divide_thermo_every():
    sim = new_sim()
    fav = Value("fav", size_vector=3, has_scalar=False)
    fav.global_freq = 20
    sim.fixes.append(fav)
    th = Thermo(sim, "custom step f_fav[3]".split())
    th.every = 50
    with pytest.raises(DeckError, match="Thermo and fix not computed at compatible times"):
        th.header()
    th.every = 40
    th.header()


def test_lost_atoms():
    sim = new_sim()
    sim.atoms.add(tag=[1, 2], type=[1, 1], radius=[0.005] * 2, rmass=[1.0] * 2, mask=[1] * 2)
    th = Thermo(sim, ["custom", "step", "atoms"])
    th.modify(command("thermo_modify"), ["lost", "warn"])
    th.header()
    th.line()
    sim.atoms.remove([True, False])
    assert th.line() == "       0        1 "
    # LIGGGHTS 3.8's words: it has recounted its atoms before the check (tests/test_lost_atoms.py)
    assert "WARNING: Lost atoms: original 1 current 1" in sim.ctx.out.getvalue()
    th.modify(command("thermo_modify"), ["lost", "error"])
    th.header()
    th.line()
    sim.atoms.remove([False])
    with pytest.raises(SimulationError, match="Lost atoms: original 0 current 0"):
        th.line()


def test_base_classes_are_what_the_thermo_reads():
    # the stand-ins above mirror the engine's base classes: scalar()/vector(i), has_scalar, size_vector
    assert hasattr(Compute, "has_scalar") and hasattr(Fix, "size_vector")
