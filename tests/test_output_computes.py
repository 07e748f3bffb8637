"""compute ke and compute erotate/sphere against the values LIGGGHTS 3.8 printed (17 digits) for
the states of tests/data/output/in.output that its 'exact' dumps hold."""

import numpy as np
import pytest
from output_support import AVETIME, exact_sim, make_compute, new_sim, thermo_runs

from pyliggghts.errors import DeckError


def printed(step):
    """(c_rke, c_kec) printed by LIGGGHTS at ``step`` of the second run."""
    run = dict(thermo_runs(AVETIME / "log.txt", 13)[1])
    return run[step][9], run[step][10]


@pytest.mark.parametrize("step", [50, 100, 200, 300])
def test_ke_and_erotate_sphere_equal_liggghts_to_the_last_digit(step):
    sim = exact_sim(step)
    rke = make_compute(sim, "rke", "all", "erotate/sphere")
    kec = make_compute(sim, "kec", "all", "ke")
    assert (rke.scalar(), kec.scalar()) == printed(step)
    assert rke.has_scalar and kec.extscalar == 1


def test_group_and_halfstep():
    sim = exact_sim(100)
    bit = sim.add_group("two")
    sim.atoms.mask[sim.atoms.tag == 2] |= bit
    a = sim.atoms
    i = int(np.flatnonzero(a.tag == 2)[0])
    ke = make_compute(sim, "k2", "two", "ke")
    # (v.v term by term, as LIGGGHTS sums it: np.dot may fuse a multiply into an add on CPUs with
    # FMA and round once less)
    vx, vy, vz = a.v[i]
    assert ke.scalar() == 0.5 * (a.rmass[i] * (vx * vx + vy * vy + vz * vz))
    rot = make_compute(sim, "r2", "two", "erotate/sphere")
    inertia = 0.4 * a.rmass[i] * a.radius[i] ** 2
    assert np.isclose(rot.scalar(), 0.5 * inertia * np.dot(a.omega[i], a.omega[i]), rtol=1e-15)
    half = make_compute(sim, "kh", "two", "ke", "halfstep")
    v = a.v[i] + 0.5 * sim.dt / a.rmass[i] * a.f[i]
    assert np.isclose(half.scalar(), 0.5 * a.rmass[i] * np.dot(v, v), rtol=1e-15)
    rhalf = make_compute(sim, "rh", "two", "erotate/sphere", "halfstep")
    w = a.omega[i] + 0.5 * sim.dt / inertia * a.torque[i]
    assert np.isclose(rhalf.scalar(), 0.5 * inertia * np.dot(w, w), rtol=1e-15)


def test_empty_group_is_zero():
    sim = new_sim()
    assert make_compute(sim, "k", "all", "ke").scalar() == 0.0
    assert make_compute(sim, "r", "all", "erotate/sphere").scalar() == 0.0


def test_errors():
    sim = new_sim()
    with pytest.raises(DeckError, match="Illegal compute ke option"):
        make_compute(sim, "k", "all", "ke", "fullstep")
    with pytest.raises(DeckError, match="Illegal compute erotate/sphere command"):
        make_compute(sim, "r", "all", "erotate/sphere", "halfstep", "extra")
    sim.atom_style = "atomic"
    with pytest.raises(DeckError, match="Compute erotate/sphere requires atom style sphere"):
        make_compute(sim, "r", "all", "erotate/sphere")
