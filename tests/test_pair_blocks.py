"""The pair contacts resolved a block at a time (listed, gathered into rows, resolved by one
vectorised loop, added in list order) add exactly what resolving one pair after the other adds:
forces, torques, shear history and the multicontact records, bit for bit, over several blocks."""

import math
import os

import numpy as np
import pytest
from numba import njit

from pyliggghts.engine.models.granular_model import (
    NORMAL,
    TANGENTIAL,
    contact_law,
    load_shear,
    resolve_contact,
    store_shear,
)
from pyliggghts.engine.pair_contact import BLOCK, MC_FN, MC_RAD_I, MC_RAD_J, MC_SHEAR, pair_gran_compute


@njit
def one_pair_after_the_other(x, v, omega, radius, rmass, atype, pi, pj, hist, flags, mat, char_vel, dt,
                             radius_add, close, f, torque):
    mc = radius_add.shape[0] > 0
    shear = hist[:, MC_SHEAR:] if mc else hist[:, 0:]
    for m in range(pi.shape[0]):
        i = pi[m]
        j = pj[m]
        delx = x[i, 0] - x[j, 0]
        dely = x[i, 1] - x[j, 1]
        delz = x[i, 2] - x[j, 2]
        rsq = delx * delx + dely * dely + delz * delz
        radi = radius[i]
        radj = radius[j]
        if mc:
            radsum = radi + radius_add[m, 0] + radj + radius_add[m, 1]
            radj = radj + radius_add[m, 1]
        else:
            radsum = radi + radj
        if rsq >= radsum * radsum or radsum <= 0.0:
            reach = radsum * close[0] + close[1]
            if rsq < reach * reach:
                for d in range(shear.shape[1]):
                    shear[m, d] = 0.0
                if mc:
                    hist[m, MC_RAD_I] = radi
                    hist[m, MC_RAD_J] = radj
                    hist[m, MC_FN] = 0.0
            continue
        r = math.sqrt(rsq)
        rinv = 1.0 / r
        meff = rmass[i] * rmass[j] / (rmass[i] + rmass[j])
        deltan = radsum - r
        s0, s1, s2 = load_shear(shear, m)
        Fx, Fy, Fz, ti1, ti2, ti3, tj1, tj2, tj3, Fn, s0, s1, s2 = resolve_contact(
            contact_law(flags, mat, atype[i], atype[j]), char_vel, radi, radj, deltan, deltan, r, rinv,
            delx, dely, delz, v[i, 0] - v[j, 0], v[i, 1] - v[j, 1], v[i, 2] - v[j, 2],
            omega[i, 0], omega[i, 1], omega[i, 2], omega[j, 0], omega[j, 1], omega[j, 2],
            meff, s0, s1, s2, dt, True, False)
        store_shear(shear, m, s0, s1, s2)
        f[i, 0] += Fx
        f[i, 1] += Fy
        f[i, 2] += Fz
        f[j, 0] -= Fx
        f[j, 1] -= Fy
        f[j, 2] -= Fz
        torque[i, 0] += ti1
        torque[i, 1] += ti2
        torque[i, 2] += ti3
        torque[j, 0] += tj1
        torque[j, 1] += tj2
        torque[j, 2] += tj3
        if mc:
            hist[m, MC_RAD_I] = radi
            hist[m, MC_RAD_J] = radj
            hist[m, MC_FN] = abs(Fx * (delx * rinv) + Fy * (dely * rinv) + Fz * (delz * rinv))


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    from test_engine_contacts import data_file, deck

    from pyliggghts import run_deck

    rng = np.random.default_rng(5)
    n = 900
    pos = rng.random((n, 3)) * 0.02 - 0.01
    atoms = [(k + 1, 1 + k % 2, rng.choice([0.003, 0.0035]), 1000, *pos[k]) for k in range(n)]
    vel = [(k + 1, *rng.normal(0, 0.1, 3), *rng.normal(0, 5, 3)) for k in range(n)]
    work = tmp_path_factory.mktemp("blocks")
    (work / "data.spheres").write_text(data_file(atoms, vel))
    (work / "in.deck").write_text(deck("run 0\n"))
    here = os.getcwd()
    os.chdir(work)
    try:
        return run_deck("in.deck", screen=False).sim
    finally:
        os.chdir(here)


@pytest.mark.parametrize("chunks", [1, 8])
@pytest.mark.parametrize("case", ["hertz history", "hooke no history", "multicontact, close pairs"])
def test_blocks_add_what_one_pair_after_the_other_adds(packing, case, chunks):
    a, pair = packing.atoms, packing.pair
    lst = pair.list
    flags, close, char_vel = pair.flags.copy(), np.array([1.0, 0.0]), pair.char_vel
    ncol = lst.hist.shape[1]
    radius_add = np.zeros((0, 2))
    rng = np.random.default_rng(2)
    if case == "hooke no history":
        flags[NORMAL], flags[TANGENTIAL] = 1, 1
        char_vel = 0.5  # hooke's stiffness is Hertz's at the overlap this speed would reach
    elif case.startswith("multicontact"):
        # corrections of either sign, some large enough to bring a gap into contact or to part a
        # touching pair; a reach of twice the radius sum makes many pairs close
        radius_add = rng.normal(0.0, 2e-4, (lst.pi.size, 2))
        close = np.array([2.0, 0.0])
        ncol = MC_SHEAR + 3
    npair = lst.pi.size
    touching = np.sum((a.x[lst.pi] - a.x[lst.pj]) ** 2, axis=1) < (a.radius[lst.pi] + a.radius[lst.pj]) ** 2
    assert npair > 4 * BLOCK and touching.sum() > 2 * BLOCK  # several blocks, each with contacts
    hist0 = rng.normal(0.0, 1e-6, (npair, ncol))
    got, want = [], []
    for out, call in ((got, "blocks"), (want, "one by one")):
        f, torque, hist = np.zeros_like(a.f), np.zeros_like(a.torque), hist0.copy()
        for _ in range(3):  # the history a call leaves is what the next one reads
            if call == "blocks":
                pair_gran_compute(a.x, a.v, a.omega, a.radius, a.rmass, a.type, f, torque, lst.pi, lst.pj, hist,
                                  flags, pair.mat, char_vel, 1e-5, True, radius_add, close, lst.work,
                                  lst.cross, lst.touch, lst.span, lst.cut, lst.cut_age, lst.gap, np.inf, chunks)
            else:
                one_pair_after_the_other(a.x, a.v, a.omega, a.radius, a.rmass, a.type, lst.pi, lst.pj, hist, flags,
                                         pair.mat, char_vel, 1e-5, radius_add, close, f, torque)
        out += [f, torque, hist]
    assert np.count_nonzero(want[0]) > 100
    assert np.array_equal(want[2], hist0) == (case == "hooke no history")  # only a history model writes
    for g, w in zip(got, want, strict=True):
        assert np.array_equal(g, w)


@pytest.mark.parametrize("chunks", [1, 8])
def test_pairs_left_out_by_their_gap_are_those_that_cannot_touch(packing, chunks):
    # the atoms moved by up to `moved` since the list was built: a pair whose gap at the build is
    # more than twice that is left out unseen, and the forces are those of looking at every pair
    from pyliggghts.engine.neighbor import pair_facts

    a, pair = packing.atoms, packing.pair
    lst = pair.list
    x0 = a.x.copy()
    _, _, gap, _, _ = pair_facts(a.tag, lst.pi, lst.pj, x0, a.radius, 1.0, 0.0)
    rng = np.random.default_rng(8)
    moved = 1e-4
    step = rng.normal(size=x0.shape)
    x = x0 + step * (moved * rng.random(len(x0)) / np.linalg.norm(step, axis=1))[:, None]
    touching = np.sum((x[lst.pi] - x[lst.pj]) ** 2, axis=1) < (a.radius[lst.pi] + a.radius[lst.pj]) ** 2
    touched = np.sum((x0[lst.pi] - x0[lst.pj]) ** 2, axis=1) < (a.radius[lst.pi] + a.radius[lst.pj]) ** 2
    assert (touching & ~touched).sum() > 10  # pairs the move brought into contact
    assert 0.3 < (gap > 2 * moved).mean() < 0.95
    out = {}
    for reach_moved in (np.inf, 2 * moved, 0.0):
        f, torque, hist = np.zeros_like(a.f), np.zeros_like(a.torque), np.zeros_like(lst.hist)
        pair_gran_compute(x, a.v, a.omega, a.radius, a.rmass, a.type, f, torque, lst.pi, lst.pj, hist,
                          pair.flags, pair.mat, pair.char_vel, 1e-5, True, np.zeros((0, 2)), np.array([1.0, 0.0]),
                          lst.work, lst.cross, lst.touch, lst.span, lst.cut, lst.cut_age, gap, reach_moved, chunks)
        out[reach_moved] = (f, torque, hist)
    for every, bounded in zip(out[np.inf], out[2 * moved], strict=True):
        assert np.array_equal(every, bounded)
    # a bound that ignores the move misses the contacts it made
    assert not np.array_equal(out[np.inf][0], out[0.0][0])
