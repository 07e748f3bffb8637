"""The run summary's neighbour lines and the set-up's memory line, in LIGGGHTS' layout, against the
log Debian's LIGGGHTS wrote for the same deck."""

import re
import shutil

from conftest import DATA


def block(lines, first, last):
    start = next(i for i, ln in enumerate(lines) if ln.startswith(first))
    end = next(i for i in range(start, len(lines)) if lines[i].startswith(last))
    return lines[start:end + 1]


def test_neighbour_statistics_are_liggghts(run_text, tmp_path):
    for name in ("data.headon",):
        shutil.copy(DATA / "collision" / name, tmp_path)
    deck = (DATA / "collision" / "in.collision").read_text()
    interp = run_text(deck)
    ours = interp.screen_text.splitlines()
    ref = (DATA / "collision" / "log_headon.txt").read_text().splitlines()
    # Nlocal/Nghost/Neighs with their histograms, the totals, the builds: line for line
    assert block(ours, "Nlocal:", "Dangerous builds") == block(ref, "Nlocal:", "Dangerous builds")
    assert "Total # of neighbors = 1" in ours and "Ave neighs/atom = 0.5" in ours
    # the memory line comes where LIGGGHTS prints it, right before the thermo header
    k = next(i for i, ln in enumerate(ours) if ln.startswith("Memory usage per processor = "))
    assert re.fullmatch(r"Memory usage per processor = [0-9.e+-]+ Mbytes", ours[k])
    assert ours[k + 1] == "    Step    Atoms         KinEng "
    kr = next(i for i, ln in enumerate(ref) if ln.startswith("Memory usage per processor = "))
    assert ref[kr + 1] == ours[k + 1]


def test_memory_counts_the_arrays_of_the_simulation(run_text, tmp_path):
    from pyliggghts.io.schedule import memory_bytes

    shutil.copy(DATA / "collision" / "data.headon", tmp_path)
    interp = run_text((DATA / "collision" / "in.collision").read_text())
    sim = interp.sim
    atoms = sum(a.nbytes for a in sim.atoms._data.values())
    total = memory_bytes(sim)
    assert total >= atoms + sim.pair.list.pi.nbytes
    # a million more atoms' worth of positions is counted once, in full
    sim.atoms.grow(1 << 20)
    grown = memory_bytes(sim)
    assert grown - total >= (1 << 20) * 3 * 8


def test_the_hydrogel_decks_first_run_has_liggghts_neighbour_lines(tmp_path, monkeypatch):
    """514 spheres from read_data: the pair list holds the 2163 pairs LIGGGHTS counts."""
    import io

    from conftest import copy_example

    from pyliggghts import run_deck

    work = copy_example("hydrogel", tmp_path / "hydrogel")
    text = (work / "in.hydrogel_default").read_text().replace("run\t\t1\n", "run\t\t1\nquit\n", 1)
    (work / "in.first").write_text(text)
    monkeypatch.chdir(work)
    screen = io.StringIO()
    run_deck("in.first", screen=screen)
    ours = screen.getvalue().splitlines()
    ref = (DATA / "hydrogel" / "log_default.txt").read_text().splitlines()
    assert block(ours, "Nlocal:", "Dangerous builds") == block(ref, "Nlocal:", "Dangerous builds")
    assert "Total # of neighbors = 2163" in ours
