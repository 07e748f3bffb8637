"""The extra stops the run monitor adds to the compiled loop (so that a signal is noticed within
a fraction of a second) do not change a single bit of the results."""

import filecmp

from test_fastloop import run_short_hydrogel

from pyliggghts.engine import run_monitor


def test_chunk_lengths_do_not_change_the_numbers(tmp_path, monkeypatch):
    # one run stops after every step, the other only where its outputs are due
    monkeypatch.setattr(run_monitor.RunMonitor, "pace", lambda self, nxt: lambda: min(nxt(), self.sim.ntimestep + 1))
    every_dir, every = run_short_hydrogel(tmp_path, monkeypatch, "every", python_loop=False, steps=600)
    monkeypatch.setattr(run_monitor.RunMonitor, "pace", lambda self, nxt: nxt)
    rare_dir, rare = run_short_hydrogel(tmp_path, monkeypatch, "rare", python_loop=False, steps=600)
    names = sorted(p.name for p in (every_dir / "post").iterdir())
    assert "piston_force_default.txt" in names
    for name in names:
        assert filecmp.cmp(every_dir / "post" / name, rare_dir / "post" / name, shallow=False), name
    for field in ("x", "v", "omega", "f", "torque"):
        assert (getattr(every.atoms, field) == getattr(rare.atoms, field)).all(), field


def test_chunks_grow_to_the_target_and_a_signal_stops_the_run(monkeypatch):
    class Sim:
        ntimestep = 0
        ctx = None

    sim = Sim()
    mon = run_monitor.RunMonitor(sim, 10**9)
    stop = mon.pace(lambda: 10**9)
    sizes = []
    for _ in range(12):
        target = stop()
        sizes.append(target - sim.ntimestep)
        sim.ntimestep = target
        assert not mon.after_chunk()
    assert sizes[0] == 1 and sizes[-1] > sizes[0]  # from one step up, as fast as the steps come
    monkeypatch.setattr(run_monitor.signal_handling, "_requested", 2)
    monkeypatch.setattr(run_monitor.signal_handling, "_reported", False)
    messages = []
    sim.message = messages.append
    assert mon.after_chunk() and mon.stopped
    assert messages == ["\nSIGINT/SIGTERM caught - quitting on first occasion."]
