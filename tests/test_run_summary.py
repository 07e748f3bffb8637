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


TIME_LINE = re.compile(r"(Pair |Neigh|Comm |Outpt|Other) time \(%\) = (\S+) \((\S+)\)")


def time_breakdown(lines, first):
    """The five ``X time (%)`` lines after the ``Loop time`` line at ``first``: {part: (s, %)}."""
    loop = float(lines[first].split()[3])
    parts = {}
    for ln in lines[first + 1:first + 9]:
        m = TIME_LINE.fullmatch(ln)
        if m:
            parts[m.group(1).strip()] = (float(m.group(2)), float(m.group(3)))
    return loop, parts


def test_the_loop_time_is_broken_down_as_liggghts_does_on_both_steps(tmp_path, monkeypatch):
    """Pair/Neigh/Comm/Outpt/Other in LIGGGHTS' layout, measured: the parts add up to the loop
    time, the head-on collision's pair forces take time, and a deck whose list is rebuilt spends
    time in Neigh."""
    import io

    from pyliggghts import run_deck

    shutil.copy(DATA / "collision" / "data.headon", tmp_path)
    deck = (DATA / "collision" / "in.collision").read_text()
    (tmp_path / "in.deck").write_text(deck)
    monkeypatch.chdir(tmp_path)
    ref = (DATA / "collision" / "log_headon.txt").read_text().splitlines()
    kr = next(i for i, ln in enumerate(ref) if ln.startswith("Loop time"))
    for python_step in ("0", "1"):
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", python_step)
        screen = io.StringIO()
        run_deck("in.deck", screen=screen)
        ours = screen.getvalue().splitlines()
        k = next(i for i, ln in enumerate(ours) if ln.startswith("Loop time"))
        # the same lines as LIGGGHTS' up to the numbers
        assert [ln[:17] for ln in ours[k + 2:k + 8]] == [ln[:17] for ln in ref[kr + 2:kr + 8]]
        loop, parts = time_breakdown(ours, k)
        assert sorted(parts) == ["Comm", "Neigh", "Other", "Outpt", "Pair"]
        assert abs(sum(s for s, _ in parts.values()) - loop) <= 1e-5 * max(loop, 1e-3)
        assert abs(sum(p for _, p in parts.values()) - 100.0) < 0.01
        assert parts["Pair"][0] > 0.0 and parts["Outpt"][0] > 0.0
        assert all(s >= 0.0 for name, (s, _) in parts.items() if name != "Other")


def test_neighbour_builds_and_dangerous_builds_are_liggghts(tmp_path, monkeypatch):
    """Three runs of the check/timestep deck, the last with a time step so large that every
    build comes at the first step the displacement check may ask for one: LIGGGHTS counts those
    as dangerous (2 of 2 builds); the builds of every run, compiled and Python step alike."""
    import io

    from pyliggghts import run_deck

    for name in ("data.two_types", "plane.stl", "in.check_timestep"):
        shutil.copy(DATA / "check_timestep" / name, tmp_path)
    monkeypatch.chdir(tmp_path)
    ref = (DATA / "check_timestep" / "log.check_timestep.txt").read_text().splitlines()
    expected = [ln for ln in ref if ln.startswith(("Neighbor list builds", "Dangerous builds"))]
    assert expected[-1] == "Dangerous builds = 2"
    for python_step in ("0", "1"):
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", python_step)
        screen = io.StringIO()
        run_deck("in.check_timestep", screen=screen)
        ours = [ln for ln in screen.getvalue().splitlines()
                if ln.startswith(("Neighbor list builds", "Dangerous builds"))]
        assert ours == expected
