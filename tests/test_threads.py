"""One thread or two: the same output, bit for bit (the pair contacts, cut into one part per
thread, and the multicontact sums run on the threads, and for a large system the passes over the
atoms, among them the seam between two steps, and the neighbour list's scan)."""

import filecmp
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import copy_example

from pyliggghts.engine.threads import PARALLEL_ATOMS

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("deck", ["in.hydrogel_default", "in.hydrogel_multicontact"])
def test_one_and_two_threads_write_identical_files(tmp_path, deck):
    steps = 1500 if deck.endswith("default") else 300
    outs = []
    for threads in (1, 2):
        work = copy_example("hydrogel", tmp_path / f"t{threads}")
        text = (work / deck).read_text().replace("run             ${ts_move} upto", f"run {steps} upto\nquit")
        (work / "in.short").write_text(text)
        env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
        subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.short", "-log", "none", "-screen", "none"],
                       cwd=work, env=env, check=True)
        outs.append(work / "post")
    names = sorted(p.name for p in outs[0].iterdir())
    assert any(n.startswith("piston_force") for n in names)
    for name in names:
        assert filecmp.cmp(outs[0] / name, outs[1] / name, shallow=False), name


def test_a_large_box_on_one_and_two_threads_ends_in_the_same_state(tmp_path):
    # enough spheres for the passes over the atoms to be cut among the threads
    spec = importlib.util.spec_from_file_location("make_scenes", ROOT / "benchmarks" / "make_scenes.py")
    scenes = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(scenes)
    n = PARALLEL_ATOMS + 1000
    dumps = []
    for threads in (1, 2):
        work = scenes.make_box(n, tmp_path / f"t{threads}")
        (work / "post").mkdir()
        env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
        subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.box", "-var", "nsteps", "300", "-log", "none",
                        "-screen", "none"], cwd=work, env=env, check=True)
        dumps.append(work / "post" / "final.dump")
    assert filecmp.cmp(*dumps, shallow=False)
    assert len(dumps[0].read_text().splitlines()) == 2 * (n + 9)  # steps 0 and 300


@pytest.mark.parametrize("through_space", [False, True])
@pytest.mark.parametrize("chunks", [8, 12, 40])
def test_pair_forces_cut_into_parts_add_in_list_order(run_text, chunks, through_space):
    # spheres numbered at random: most pairs cross from one part into a later one, and with
    # three or ten parts a part receives crossing rows from several before it; numbered along z
    # (as a lattice or a sorted file numbers them) a pair spans few indices, and only the last
    # atoms of a part can have pairs crossing out of it
    from test_engine_contacts import data_file, deck

    from pyliggghts.engine.pair_contact import RECUT, pair_gran_compute, part_cuts
    from pyliggghts.engine.threads import threads_of

    rng = np.random.default_rng(11)
    n = 700
    pos = rng.random((n, 3)) * 0.018 - 0.009
    if through_space:
        pos = pos[np.argsort(pos[:, 2])]
    atoms = [(k + 1, 1 + k % 2, 0.003, 1000, *pos[k]) for k in range(n)]
    vel = [(k + 1, *rng.normal(0, 0.1, 3), *rng.normal(0, 5, 3)) for k in range(n)]
    interp = run_text(deck("run 0\n"), {"data.spheres": data_file(atoms, vel)})
    sim = interp.sim
    a, pair = sim.atoms, sim.pair
    lst = pair.list
    assert lst.span == (lst.pj - lst.pi).max()
    assert (lst.span < n // 3) == through_space
    assert threads_of(chunks) == chunks // 4
    assert np.count_nonzero(lst.pj >= lst.pi[len(lst.pi) // 2]) > (10 if through_space else len(lst.pi) // 4)
    results = []
    # the parts' cut is made at the first call and kept (the contacts change between calls); a
    # cut made for another thread count is made anew at each call
    cuts = [(np.zeros((2, threads_of(chunks) + 1), np.int64), np.full(1, -1, np.int64)),
            (np.zeros((2, 1), np.int64), np.full(1, -1, np.int64))]
    for c, (cut, cut_age) in [(1, cuts[0]), (chunks, cuts[0]), (chunks, cuts[1])]:
        f, torque, hist = np.zeros_like(a.f), np.zeros_like(a.torque), np.zeros_like(lst.hist)
        lst.touch[:] = 0
        for _ in range(3):  # the history the first call leaves is what the next reads
            pair_gran_compute(a.x, a.v, a.omega, a.radius, a.rmass, a.type, f, torque, lst.pi, lst.pj, hist,
                              pair.flags, pair.mat, pair.char_vel, 1e-5, True, pair.radius_add, pair.close,
                              lst.work, lst.cross, lst.touch, lst.span, cut, cut_age, lst.gap, np.inf, c)
        results.append((f, torque, hist))
    assert cuts[0][1][0] == 3 and cuts[1][1][0] == -1
    # made at the first call, before any pair had touched (every pair then costs the same)
    untouched = np.zeros_like(lst.touch)
    assert np.array_equal(cuts[0][0], part_cuts(lst.pi, untouched, n, threads_of(chunks)))
    assert np.count_nonzero(results[0][2]) > 100
    for serial, kept, fresh in zip(*results, strict=True):
        assert np.array_equal(serial, kept) and np.array_equal(serial, fresh)
    # and made again, from the pairs that touch, once it has served RECUT calls
    cut, cut_age = cuts[0]
    for _ in range(RECUT - 2):
        pair_gran_compute(a.x, a.v, a.omega, a.radius, a.rmass, a.type, f, torque, lst.pi, lst.pj, hist,
                          pair.flags, pair.mat, pair.char_vel, 1e-5, True, pair.radius_add, pair.close,
                          lst.work, lst.cross, lst.touch, lst.span, cut, cut_age, lst.gap, np.inf, chunks)
    assert cut_age[0] == 1 and lst.touch.any()
    assert np.array_equal(cut, part_cuts(lst.pi, lst.touch, n, threads_of(chunks)))


@pytest.mark.parametrize("chunks", [1, 8])
def test_the_seam_between_two_steps_equals_the_passes_it_joins(chunks):
    from pyliggghts.engine.integrate import nve_sphere_final, nve_sphere_initial
    from pyliggghts.engine.neighbor import max_displacement_exceeds
    from pyliggghts.engine.stability import first_non_finite
    from pyliggghts.engine.step_seam import final_then_initial

    rng = np.random.default_rng(4)
    n = 3000
    x, v, omega, f, torque = (rng.normal(size=(n, 3)) for _ in range(5))
    radius, rmass = rng.uniform(0.5, 1.5, n), rng.uniform(0.5, 1.5, n)
    mask = np.where(rng.random(n) < 0.8, 3, 1).astype(np.int64)  # a fifth not in group 2
    xhold = x + rng.normal(scale=1e-3, size=(n, 3))
    dt = 1e-3
    sep = [a.copy() for a in (x, v, omega, f, torque)]
    nve_sphere_final(sep[1], sep[2], sep[3], sep[4], radius, rmass, mask, 2, 0.5 * dt)
    assert first_non_finite(sep[0], sep[1], sep[3]) == -1
    nve_sphere_initial(*sep, radius, rmass, mask, 2, dt, 0.5 * dt)
    farthest = np.max(np.sum((sep[0] - xhold) ** 2, axis=1))
    for trigger, want in ((1e-6, True), (1.0, False)):
        assert max_displacement_exceeds(sep[0], xhold, n, trigger, 1) == want
        assert (farthest > trigger) == want
    for check, far in ((True, farthest), (False, np.inf)):
        one = [a.copy() for a in (x, v, omega, f, torque)]
        assert final_then_initial(*one, radius, rmass, mask, 2, dt, xhold, check, chunks) == (-1, far)
        for a, b in zip(sep[:3], one[:3], strict=True):
            assert np.array_equal(a, b)
        assert not one[3].any() and not one[4].any()
    for arr, atom in ((0, 2100), (1, 1700), (3, 2999)):  # position, velocity, force
        bad = [a.copy() for a in (x, v, omega, f, torque)]
        bad[arr][atom, 1] = np.nan
        bad[arr][atom + 1 if atom < n - 1 else 0, 2] = np.inf
        got, _ = final_then_initial(*bad, radius, rmass, mask, 2, dt, xhold, True, chunks)
        assert got == (0 if atom == n - 1 else atom)
        assert first_non_finite(bad[0], bad[1], bad[3]) == got


@pytest.mark.parametrize("chunks", [1, 8])
def test_gravity_and_primitive_walls_in_one_region_give_the_bits_of_their_own_passes(run_text, chunks):
    # post_force.post_force: a run of gravity and primitive walls, part of the atoms after part
    from test_engine_contacts import data_file, deck

    from pyliggghts.engine.post_force import OP_KERNEL, OP_PRIMITIVE, post_force
    from pyliggghts.engine.stage_kernels import kernel_table
    from pyliggghts.engine.wall_primitive import wall_primitive_compute

    rng = np.random.default_rng(5)
    n = 3000
    r = 0.0015
    # a floor and a side wall at x = 0, each within reach of a part of the spheres in every chunk
    pos = np.column_stack([rng.random(n) * 0.02, rng.random(n) * 0.04 - 0.02, rng.uniform(0.6 * r, 5 * r, n)])
    atoms = [(k + 1, 1, 2 * r, 1000, *pos[k]) for k in range(n)]
    vel = [(k + 1, *rng.normal(0, 0.1, 3), *rng.normal(0, 5, 3)) for k in range(n)]
    body = ("fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n"
            "fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0\n"
            "fix side all wall/gran model hertz tangential history primitive type 1 xplane 0.0\n"
            "run 0\n")
    sim = run_text(deck(body), {"data.spheres": data_file(atoms, vel)}).sim
    a = sim.atoms
    walls = sim.fixes_of_style("wall/gran")
    assert all(n // 10 < len(w.near) < n // 2 for w in walls)
    g = sim.fixes_of_style("gravity")[0]
    dt = 1e-5
    # gravity between the walls: each atom must get the three in the deck's order
    ops = np.array([(OP_PRIMITIVE, 0), (OP_KERNEL, 0), (OP_PRIMITIVE, 1)], np.int64)
    table, ids = kernel_table()
    kernel = type(g).compiled_kernel
    kernels = (table, np.array([ids[kernel]], np.int64), np.array([[g.groupbit]], np.int64), np.array([g.acc]))
    prim = [w.primitive for w in walls]
    near = np.concatenate([w.near for w in walls]).astype(np.int64)
    near_ptr = np.array([0, len(walls[0].near), len(near)], np.int64)
    pair_f = rng.normal(scale=1e-3, size=(n, 3))
    results = []
    for own_passes in (True, False):
        f, torque, hist = pair_f.copy(), np.zeros((n, 3)), np.stack([w.hist for w in walls])
        for _ in range(2):  # the second call reads the history of the first
            if own_passes:
                for kind, w in ops:
                    if kind == OP_KERNEL:
                        kernel(0, n, a.x, a.v, a.omega, f, torque, a.radius, a.rmass, a.type, a.mask, dt,
                               kernels[2][0], kernels[3][0])
                        continue
                    k, axis, param, _ = prim[w]
                    wall = walls[w]
                    wall_primitive_compute(k, axis, param, a.x, a.v, a.omega, a.radius, a.rmass, a.type, a.mask,
                                           wall.groupbit, f, torque, hist[w], wall.flags, wall.mat, wall.char_vel,
                                           wall.wall_type, dt, True, wall.radius_add, wall.close, wall.near, 1)
            else:
                walls_bundle = (np.array([p[0] for p in prim], np.int64), np.array([p[1] for p in prim], np.int64),
                                np.array([np.pad(p[2], (0, 3 - len(p[2]))) for p in prim]),
                                np.array([w.wall_type for w in walls], np.int64),
                                np.array([w.groupbit for w in walls], np.int64), np.stack([w.flags for w in walls]),
                                np.stack([w.mat for w in walls]), np.array([w.char_vel for w in walls]), hist,
                                near_ptr, near, np.zeros((2, 0)), walls[0].close)
                post_force(ops, kernels, walls_bundle, (a.x, a.v, a.omega, f, torque, a.radius, a.rmass, a.type,
                                                        a.mask), dt, chunks)
        results.append((f, torque, hist))
    assert np.count_nonzero(results[0][2]) > n // 10 and np.count_nonzero(results[0][1]) > n // 10
    for own, together in zip(*results, strict=True):
        assert np.array_equal(own, together)



@pytest.mark.parametrize("chunks", [2, 8, 13])
def test_a_primitive_walls_near_list_made_on_the_threads_is_the_one_loops(chunks):
    from pyliggghts.engine.wall_primitive import CYLINDER, PLANE, near_atoms

    rng = np.random.default_rng(chunks)
    n = 5000
    x = rng.random((n, 3))
    radius = rng.uniform(0.01, 0.02, n)
    close = np.array([1.0, 0.0])
    for kind, axis, param in ((PLANE, 2, np.array([0.1, 0.0, 0.0])), (CYLINDER, 0, np.array([0.4, 0.5, 0.5]))):
        hist = rng.normal(size=(n, 3))
        one, parts = hist.copy(), hist.copy()
        near = near_atoms(kind, axis, param, x, radius, n, close, 0.05, one, 1)
        assert 0 < len(near) < n // 2 and np.all(np.diff(near) > 0)
        assert np.array_equal(near_atoms(kind, axis, param, x, radius, n, close, 0.05, parts, chunks), near)
        assert np.array_equal(one, parts) and not one.any(axis=1).all()
        kept = np.zeros(n, bool)
        kept[near] = True
        assert np.array_equal(one[kept], hist[kept]) and not one[~kept].any()

@pytest.mark.parametrize("parts", [2, 3, 5])
def test_parts_of_the_pair_list_cost_about_the_same_and_cut_between_atoms(parts):
    from pyliggghts.engine.pair_contact import TOUCH_COST, part_cuts

    rng = np.random.default_rng(parts)
    n = 2000
    pi = np.sort(rng.integers(0, n, 20_000)).astype(np.int64)
    touch = (rng.random(pi.size) < np.where(pi < n // 4, 0.8, 0.02)).astype(np.uint8)  # a dense floor
    cut = part_cuts(pi, touch, n, parts)
    cost = 1 + TOUCH_COST * touch.astype(np.int64)
    per_atom = np.bincount(pi, weights=cost, minlength=n)
    for k in range(parts):
        lo, hi = cut[0, k], cut[0, k + 1]
        assert np.all((pi[lo:hi] >= cut[1, k]) & (pi[lo:hi] < cut[1, k + 1]))
        assert lo == 0 or pi[lo - 1] != pi[lo]
        # within one atom's pairs of an equal share
        assert abs(cost[lo:hi].sum() - cost.sum() / parts) <= 2 * per_atom.max()
    assert cut[0, 0] == 0 and cut[0, -1] == pi.size and cut[1, -1] == n


@pytest.mark.parametrize("parts", [2, 3, 5])
def test_crossing_slices_hold_every_pair_that_crosses_and_share_it_out(parts):
    from pyliggghts.engine.pair_contact import CROSSING_SLICES, crossing_slices, part_cuts

    rng = np.random.default_rng(parts + 20)
    n = 3000
    pi = np.sort(rng.integers(0, n - 40, 30_000)).astype(np.int64)
    pj = pi + rng.integers(1, 40, pi.shape[0])  # numbered through space: j - i below 40
    span = int((pj - pi).max())
    cut = part_cuts(pi, np.zeros(pi.shape[0], np.uint8), n, parts)
    slices = crossing_slices(pi, cut, span)
    per = parts * CROSSING_SLICES
    assert slices.shape == ((parts - 1) * per, 2)
    for k in range(parts - 1):
        mine = slices[k * per:(k + 1) * per]
        assert mine[-1, 1] == cut[0, k + 1] and (mine[1:, 0] == mine[:-1, 1]).all()
        sizes = mine[:, 1] - mine[:, 0]
        assert sizes.max() - sizes.min() <= 1
        assert 0 < sizes.sum() < (cut[0, k + 1] - cut[0, k]) // 4  # the part's last atoms only
        m = np.arange(cut[0, k], cut[0, k + 1])
        crossing = m[pj[m] >= cut[1, k + 1]]
        assert crossing.size and crossing.min() >= mine[0, 0]
        # the stretch starts at the first pair that could reach past the part's top atom
        start = mine[0, 0]
        assert pi[start] >= cut[1, k + 1] - span > pi[start - 1]


@pytest.mark.parametrize("chunks", [8, 12])
def test_a_primitive_wall_on_the_threads_gives_the_bits_of_one_loop(run_text, chunks):
    from test_engine_contacts import data_file, deck

    from pyliggghts.engine.wall_primitive import PARALLEL_WALL_ATOMS, wall_primitive_compute

    rng = np.random.default_rng(3)
    n = 900
    r = 0.0015
    pos = np.column_stack([rng.random((n, 2)) * 0.04 - 0.02, rng.uniform(0.6 * r, 1.3 * r, n)])
    atoms = [(k + 1, 1, 2 * r, 1000, *pos[k]) for k in range(n)]
    vel = [(k + 1, *rng.normal(0, 0.1, 3), *rng.normal(0, 5, 3)) for k in range(n)]
    body = "fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0\nrun 0\n"
    sim = run_text(deck(body), {"data.spheres": data_file(atoms, vel)}).sim
    a = sim.atoms
    wall = sim.fixes_of_style("wall/gran")[0]
    assert len(wall.near) >= PARALLEL_WALL_ATOMS
    kind, axis, params, _ = wall.primitive
    results = []
    for c in (1, chunks):
        f, torque, hist = np.zeros_like(a.f), np.zeros_like(a.torque), np.zeros_like(wall.hist)
        for _ in range(3):  # the history one call leaves is what the next reads
            wall_primitive_compute(kind, axis, params, a.x, a.v, a.omega, a.radius, a.rmass, a.type, a.mask,
                                   wall.groupbit, f, torque, hist, wall.flags, wall.mat, wall.char_vel,
                                   wall.wall_type, 1e-5, True, wall.radius_add, wall.close, wall.near, c)
        results.append((f, torque, hist))
    assert np.count_nonzero(results[0][0][:, 2]) > n // 4 and np.count_nonzero(results[0][2]) > n // 4
    for one, parts in zip(*results, strict=True):
        assert np.array_equal(one, parts)
