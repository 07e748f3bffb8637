"""dump custom against the files LIGGGHTS 3.8 wrote for tests/data/output/in.output and in.edge."""

import gzip

import numpy as np
import pytest
from output_support import EDGE, OUT, command, dump_modify, exact_sim, make_dump, new_sim, reversed_atoms

from pyliggghts.errors import DeckError

D1 = "id type x y z vx vy vz fx fy fz omegax omegay omegaz radius mass diameter ix iy iz".split()


@pytest.mark.parametrize("step", [50, 100, 200, 300])
def test_default_layout_matches_liggghts_byte_for_byte(tmp_path, step):
    sim = exact_sim(step)
    d = make_dump(sim, "d1", "all", "custom", 50, tmp_path / "dump*.liggghts", *D1)
    d.write()
    d.close()
    assert (tmp_path / f"dump{step}.liggghts").read_bytes() == (OUT / f"dump{step}.liggghts").read_bytes()


def test_single_file_sorted_by_id_appends_snapshots(tmp_path):
    sim = exact_sim(100)
    d = make_dump(sim, "d2", "all", "custom", 100, tmp_path / "single.txt", "id", "type", "x", "y", "z", "vx")
    dump_modify(d, "sort", "id")
    d.init()
    for step in (100, 200, 300):
        sim.atoms = reversed_atoms(exact_sim(step))  # only the sort can restore the id order
        sim.ntimestep = step
        d.write()
    d.close()
    assert (tmp_path / "single.txt").read_bytes() == (OUT / "single.txt").read_bytes()


def test_format_line_pad_and_first(tmp_path):
    d = None
    for step in (100, 200, 300):
        sim = exact_sim(step)
        d = make_dump(sim, "d3", "all", "custom", 100, tmp_path / "fmt*.txt", "id", "x", "y", "z")
        dump_modify(d, "format", "%d %.4f %.4f %.4f", "pad", 6, "first", "yes")
        d.write()
        name = f"fmt{step:06d}.txt"
        assert (tmp_path / name).read_bytes() == (OUT / name).read_bytes()
    assert d.first is True and d.every == 100 and d.padflag == 6


def test_label_element_and_descending_sort(tmp_path):
    sim = exact_sim(100)
    d = make_dump(sim, "d4", "all", "custom", 100, tmp_path / "label.txt", "id", "element", "type", "x")
    dump_modify(d, "label", "SNAP", "element", "Fe", "Cu", "sort", -1)
    for step in (100, 200, 300):
        sim.atoms = exact_sim(step).atoms
        sim.ntimestep = step
        d.write()
    d.close()
    assert (tmp_path / "label.txt").read_bytes() == (OUT / "label.txt").read_bytes()


def test_empty_group_and_periodic_bounds(tmp_path):
    sim = new_sim(boundary=("f", "f", "p"))
    sim.add_group("none")
    sim.atoms.add(tag=[1, 2], type=[1, 2], x=[[0.03, 0.03, 0.006], [0.07, 0.03, 0.0052]],
                  radius=[0.005, 0.005], rmass=[1.0, 1.0], mask=[1, 1])
    d = make_dump(sim, "e4", "none", "custom", 10, tmp_path / "emptytxt.txt", "id", "type", "x")
    for step in (0, 10, 20, 30, 40):
        sim.ntimestep = step
        d.write()
    d.close()
    assert (tmp_path / "emptytxt.txt").read_bytes() == (EDGE / "emptytxt.txt").read_bytes()


def test_binary_layout_matches_liggghts(tmp_path):
    sim = new_sim(boundary=("f", "f", "p"))
    sim.atoms.add(tag=[1, 2], type=[1, 2], x=[[0.03, 0.03, 0.006], [0.07, 0.03, 0.0052]],
                  v=[[0.1, -0.2, -0.5]] * 2, radius=[0.005] * 2, rmass=[1.0] * 2, mask=[1, 1])
    d = make_dump(sim, "e7", "all", "custom", 10, tmp_path / "atoms*.bin", "id", "type", "x", "vx")
    d.write()
    assert (tmp_path / "atoms0.bin").read_bytes() == (EDGE / "atoms0.bin").read_bytes()


def test_every_and_first_are_exposed_for_the_schedule():
    sim = exact_sim(50)
    d = make_dump(sim, "e6", "all", "custom", 20, "unused.txt", "id")
    assert (d.every, d.first, d.every_variable) == (20, False, None)
    dump_modify(d, "every", 5, "first", "yes")
    assert (d.every, d.first) == (5, True)
    dump_modify(d, "every", "v_period")
    assert (d.every, d.every_variable) == (0, "period")


def test_format_extensions_and_reset(tmp_path):
    sim = exact_sim(50)
    d = make_dump(sim, "x", "all", "custom", 50, tmp_path / "x.txt", "id", "x", "vx")
    dump_modify(d, "format", "float", "%.3e")
    dump_modify(d, "format", 1, "%5d")
    d.write()
    first = (tmp_path / "x.txt").read_text().split("\n")[9]
    assert first == "    1 3.005e-02 1.000e-01 "
    dump_modify(d, "format", "none")
    d.write()
    last = (tmp_path / "x.txt").read_text().split("\n")[-5]
    assert last == "1 0.03005 0.1 "


def test_star_percent_binary_and_gzip_names(tmp_path):
    sim = exact_sim(50)
    sim.ntimestep = 7
    d = make_dump(sim, "p", "all", "custom", 1, tmp_path / "sub" / "a%.*.txt", "id")
    d.write()
    assert (tmp_path / "sub" / "a0.7.txt").exists()
    g = make_dump(sim, "g", "all", "custom", 1, tmp_path / "b.txt.gz", "id", "x")
    g.write()
    g.close()
    text = gzip.decompress((tmp_path / "b.txt.gz").read_bytes()).decode()
    assert text.startswith("ITEM: TIMESTEP\n7\n") and text.endswith("4 0.05005 \n")
    b = make_dump(sim, "b", "all", "custom", 1, tmp_path / "c.bin", "id", "x")
    b.write()
    b.close()
    raw = (tmp_path / "c.bin").read_bytes()
    step, natoms = np.frombuffer(raw[:16], dtype=np.int64)
    assert (step, natoms) == (7, 4)
    values = np.frombuffer(raw[-64:], dtype=np.float64).reshape(4, 2)
    assert values[:, 0].tolist() == [1, 2, 3, 4]
    np.testing.assert_array_equal(values[:, 1], sim.atoms.x[:, 0])


def test_threshold_and_group_selection(tmp_path):
    sim = exact_sim(50)
    sim.atoms.mask[:] = 1
    bit = sim.add_group("low")
    sim.atoms.mask[sim.atoms.x[:, 2] < 0.03] |= bit
    d = make_dump(sim, "t", "low", "custom", 1, tmp_path / "t.txt", "id")
    dump_modify(d, "thresh", "type", "==", 1)
    d.write()
    d.close()
    ids = [int(w) for w in (tmp_path / "t.txt").read_text().split("\n")[9:-1]]
    assert ids == [1, 2]


@pytest.mark.parametrize(("args", "message"), [
    (("d", "all", "custom", "10"), "Illegal dump command"),
    (("d", "nogroup", "custom", "10", "f.txt", "id"), "Could not find dump group ID"),
    (("d", "all", "custom", "0", "f.txt", "id"), "Invalid dump frequency"),
    (("d", "all", "custom", "1x", "f.txt", "id"), "Expected integer parameter in input script or data file"),
    (("d", "all", "custom", "10", "f.txt"), "No dump custom arguments specified"),
    (("d", "all", "custom", "10", "f.txt", "id", "bogus"), "Invalid attribute in dump custom command"),
    (("d", "all", "custom", "10", "f.txt", "q"), "Dumping an atom property that isn't allocated"),
    (("d", "all", "custom", "10", "f.txt", "c_nope"), "Could not find dump custom compute ID"),
])
def test_dump_errors_use_liggghts_wording(tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    sim = exact_sim(50)
    with pytest.raises(DeckError) as err:
        make_dump(sim, *args)
    assert err.value.message == message


def test_dump_modify_errors(tmp_path):
    sim = exact_sim(50)
    d = make_dump(sim, "d", "all", "custom", 10, tmp_path / "f.txt", "id", "x")
    for words, message in [
        (("bogus",), "Illegal dump_modify command"),
        (("first", "maybe"), "Illegal dump_modify command"),
        (("every", "0"), "Illegal dump_modify command"),
        (("fileper", "2"), "Cannot use dump_modify fileper without % in dump file name"),
        (("region", "nowhere"), "Dump_modify region ID does not exist"),
        (("element", "Fe"), "Dump modify element names do not match atom types"),
        (("thresh", "x", "=<", "1"), "Invalid dump_modify threshhold operator"),
        (("sort", "0"), "Illegal dump_modify command"),
    ]:
        with pytest.raises(DeckError) as err:
            d.modify(command("dump_modify", "d", *words), list(words))
        assert err.value.message == message, words
    dump_modify(d, "format", "%d")
    with pytest.raises(DeckError, match="Dump_modify format string is too short"):
        d.write()
    make_dump(sim, "other", "all", "custom", 10, tmp_path / "g.txt", "id")
    with pytest.raises(DeckError, match="Reuse of dump ID"):
        make_dump(sim, "d", "all", "custom", 10, tmp_path / "h.txt", "id")


def test_scaled_and_unwrapped_coordinates(tmp_path):
    sim = exact_sim(50)
    sim.atoms.image[0] = [1, -2, 0]
    d = make_dump(sim, "u", "all", "custom", 1, tmp_path / "u.txt", "xs", "xu", "yu", "xsu", "ysu")
    dump_modify(d, "format", "%.17g %.17g %.17g %.17g %.17g")
    d.write()
    d.close()
    xs, xu, yu, xsu, ysu = (float(w) for w in (tmp_path / "u.txt").read_text().split("\n")[9].split())
    x, y = sim.atoms.x[0, 0], sim.atoms.x[0, 1]
    assert xs == (x + 0.01) * (1.0 / 0.12)
    assert xu == x + 0.12 and yu == y - 2 * 0.12
    assert xsu == (xs + 513) - 512
    assert ysu == ((y + 0.01) * (1.0 / 0.12) + 510) - 512
