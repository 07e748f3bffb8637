"""fix multicontact/halfspace at its limits, in whole runs.

Two scenes:

* the small 3D packing of examples/multicontact_stability (in.compress: 48 soft spheres pressed by
  a mesh piston inside five primitive walls, 2000 steps). The keywords that must change nothing
  are compared bit for bit: final positions and velocities, every dump, the piston force file
  and the piston's force at the last step;
* one sphere squeezed between the floor (a primitive plane) and a resting mesh piston, no
  gravity. Nothing moves, so the corrections settle on the fixed point of "load at one pole ->
  correction at the other -> Hertz load with the corrected radius", which the test computes from
  the formula of docs/multicontact.md; the Poisson term (1 - 2 nu) and geometric_prefactor are
  checked there.
"""

import math
import shutil

import numpy as np
import pytest
from conftest import EXAMPLES

from pyliggghts import run_deck

SCENE = EXAMPLES / "multicontact_stability"
DECK = (SCENE / "in.compress").read_text()
FIX_LINE = "include ${fixfile}"
assert FIX_LINE in DECK


class Run:
    def __init__(self, sim, work, tag):
        a = sim.atoms
        order = np.argsort(a.tag[:a.n])
        self.x = a.x[:a.n][order].copy()
        self.v = a.v[:a.n][order].copy()
        self.radius = a.radius[:a.n][order].copy()
        self.force_file = np.loadtxt(work / "post" / f"piston_force_{tag}.txt")
        piston = next(f for f in sim.fixes if f.id == "piston_m")
        self.piston_force = np.array([piston.vector(k) for k in (1, 2, 3)])
        self.dumps = {p.name.split(".")[1]: p.read_text() for p in (work / "post").glob(f"dump_{tag}.*.txt")}
        self.sim = sim


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    """packing(fix_line, surface=True) runs in.compress with that line in place of the fix
    (and without any ``surface`` keyword when surface is False); runs are cached."""
    cache = {}

    def run(fix_line, surface=True):
        key = (fix_line, surface)
        if key not in cache:
            work = tmp_path_factory.mktemp("packing")
            for sub in ("data", "meshes"):
                shutil.copytree(SCENE / sub, work / sub)
            (work / "post").mkdir()
            text = DECK if surface else DECK.replace(" surface ${surf}", "")
            (work / "in.deck").write_text(text.replace(FIX_LINE, fix_line))
            tag = f"r{len(cache)}"
            with pytest.MonkeyPatch.context() as mp:
                mp.chdir(work)
                sim = run_deck(str(work / "in.deck"), variables={"tag": tag}, screen=False, log="none").sim
            cache[key] = Run(sim, work, tag)
        return cache[key]

    return run


def assert_same_run(a, b):
    """Bit for bit; the messages give the relative size of any difference."""
    for name in ("x", "v", "piston_force", "force_file"):
        ours, theirs = getattr(a, name), getattr(b, name)
        assert ours.shape == theirs.shape, name
        rel = np.max(np.abs(ours - theirs)) / max(np.max(np.abs(theirs)), 1e-300)
        assert np.array_equal(ours, theirs), f"{name} differs, {rel:.3g} relative"
    assert a.dumps.keys() == b.dumps.keys()
    for step in a.dumps:
        assert a.dumps[step] == b.dumps[step], f"dump of step {step} differs"


def test_the_scene_is_compressed_and_the_correction_matters(packing):
    # guards the tests below against a vacuous scene: the piston carries load, and the standard
    # model gives another run than plain Hertz
    base = packing("", surface=False)
    standard = packing("fix mc all multicontact/halfspace")
    assert base.force_file[-1, 0] == 2000
    assert base.force_file[-1, 3] > 0.05
    rel = abs(standard.piston_force[2] - base.piston_force[2]) / abs(base.piston_force[2])
    assert rel > 0.05


def test_mpr_0_is_the_deck_without_multicontact(packing):
    # max_penetration_ratio 0 switches the correction off everywhere: the base contact law, i.e.
    # the deck with neither "surface multicontact" nor the fix (which even takes the other,
    # compiled, time loop); by design equal to the bit
    base = packing("", surface=False)
    off = packing("fix mc all multicontact/halfspace max_penetration_ratio 0")
    for name in ("x", "piston_force", "force_file"):
        ours, theirs = getattr(off, name), getattr(base, name)
        assert np.max(np.abs(ours - theirs)) <= 1e-12 * np.max(np.abs(theirs))
    assert_same_run(off, base)


def test_mpr_1_is_the_standard_model(packing):
    assert_same_run(packing("fix mc all multicontact/halfspace max_penetration_ratio 1"),
                    packing("fix mc all multicontact/halfspace"))


WALL_GAP = {  # gap of each atom (x, radius) to the five primitive walls of in.compress
    "wall_bottom": lambda x, r: x[:, 2] - r,
    "wall_left": lambda x, r: x[:, 0] - r,
    "wall_right": lambda x, r: 0.063 - x[:, 0] - r,
    "wall_front": lambda x, r: x[:, 1] - r,
    "wall_back": lambda x, r: 0.063 - x[:, 1] - r,
}


def test_cutoff_beyond_the_default_range_changes_nothing(packing):
    """contact_property_cutOff 0.025 m against the default range.

    The default range lists a sphere partner while its gap is below r_i + r_k (centres closer
    than 2 (r_i + r_k)) and a wall while its gap is below r_i; with radii of 9.5-10.5 mm,
    d = 25 mm > 2 r_max keeps every one of them.  What it adds are partners whose gap is at least
    r_i (walls) or r_i + r_k (spheres), i.e. at least 9.5 mm away.  No such partner touches, so
    none carries a load (only touching contacts are sources), and the correction it receives
    would have to reach its gap to bring it into contact.  In this scene no partner is that far
    in the sense that matters: the band is populated (checked below, so that the comparison is
    not vacuous), but every correction a band partner gets stays far below its gap, so no force
    can change and the run is the same to the bit.
    """
    standard = packing("fix mc all multicontact/halfspace")
    wide = packing("fix mc all multicontact/halfspace contact_property_cutOff 0.025")
    sim = wide.sim
    a = sim.atoms
    x, r = a.x[:a.n], a.radius[:a.n]
    assert 2 * r.max() < 0.025
    # sphere partners in the band [r_i + r_k, d), with the corrections of the last step
    pi, pj = sim.pair.list.pi, sim.pair.list.pj
    gap = np.linalg.norm(x[pi] - x[pj], axis=1) - r[pi] - r[pj]
    band = (gap >= r[pi] + r[pj]) & (gap < 0.025)
    assert np.count_nonzero(band) > 10
    growth = sim.pair.radius_add[band].sum(axis=1)
    assert np.max(growth / gap[band]) < 0.1
    # wall partners in the band [r_i, d)
    nband = 0
    for wall in sim.fixes_of_style("wall/gran"):
        if wall.id in WALL_GAP:
            wgap = WALL_GAP[wall.id](x, r)
            wband = (wgap >= r) & (wgap < 0.025)
            nband += np.count_nonzero(wband)
            assert np.max(wall.radius_add[:a.n][wband] / wgap[wband], initial=-1.0) < 0.1
    assert nband > 10
    assert_same_run(wide, standard)


def test_a_cutoff_below_the_default_range_is_used(packing):
    # the counter-check: a cut-off of 1 um drops the partners that are close but not touching
    # from the sums; corrections can no longer bring them into contact, so the run changes
    standard = packing("fix mc all multicontact/halfspace")
    narrow = packing("fix mc all multicontact/halfspace contact_property_cutOff 1e-6")
    assert not np.array_equal(narrow.x, standard.x)
    assert narrow.piston_force[2] != standard.piston_force[2]


# ---- one sphere between two plates: the fixed point of the corrections -----------------------------

R, H = 0.01, 0.018  # radius, distance between floor and piston: 1 mm base overlap at each pole
Y, Y_WALL, NU_WALL = 23.3e3, 5e7, 0.5

SPHERE_DATA = f"""LIGGGHTS data file

 1  atoms

 2  atom types

 -0.001 0.135 xlo xhi
 -0.001 0.135 ylo yhi
 -0.001 0.05 zlo zhi

Atoms

1 1 {2 * R!r} 11.5 0.03 0.09 {H / 2!r}
"""

SPHERE_DECK = """atom_style sphere
atom_modify map array
boundary f f f
newton off
soft_particles yes
communicate single vel yes
units si
read_data sphere.data
neighbor 0.002 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 23.3e3 5e7
fix m2 all property/global poissonsRatio peratomtype {nu} 0.5
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.5 0.5 0.5 0.5
fix m4 all property/global coefficientFriction peratomtypepair 2 0.1 0.1 0.1 0.1
pair_style gran model hertz tangential history{surface}
pair_coeff * *
timestep 0.00001
fix floor all wall/gran model hertz tangential history{surface} primitive type 2 zplane 0.0
fix piston_m all mesh/surface/stress file meshes/piston_layer.stl type 2 move 0. 0. {H!r}
fix piston all wall/gran model hertz tangential history{surface} mesh n_meshes 1 meshes piston_m
{fix}
fix integr all nve/sphere
run 100
"""


@pytest.fixture(scope="module")
def squeezed(tmp_path_factory):
    """squeezed(nu, gamma) -> |force on the piston| after 100 steps (gamma None: plain Hertz)."""
    work = tmp_path_factory.mktemp("sphere")
    shutil.copytree(SCENE / "meshes", work / "meshes")
    (work / "sphere.data").write_text(SPHERE_DATA)

    def run(nu, gamma=None):
        mc = gamma is not None
        (work / "in.deck").write_text(SPHERE_DECK.format(
            nu=nu, H=H, surface=" surface multicontact" if mc else "",
            fix=f"fix mc all multicontact/halfspace geometric_prefactor {gamma}" if mc else ""))
        with pytest.MonkeyPatch.context() as mp:
            mp.chdir(work)
            sim = run_deck(str(work / "in.deck"), screen=False, log="none").sim
        assert np.array_equal(sim.atoms.x[0], [0.03, 0.09, H / 2])  # balanced: nothing moved
        piston = next(f for f in sim.fixes if f.id == "piston_m")
        return piston.vector(3)

    return run


def correction(s_load, load, s_recv, nu, gamma, with_c3=True):
    """delta at contact point s_recv from the load at s_load, as docs/multicontact.md writes it."""
    n_k = s_load / np.linalg.norm(s_load)
    n_c = s_recv / np.linalg.norm(s_recv)
    w = s_recv - s_load
    d = np.linalg.norm(w)
    u = w / d
    c1 = -gamma * (1 + nu) / (2 * math.pi * Y)
    c2, c3 = 3 - 4 * nu, 1 - 2 * nu
    bracket = (u @ n_k) * (u @ n_c) + c2 * (n_k @ n_c)
    if with_c3 and abs(c3) > 1e-6 and 1 - u @ n_k > 1e-6:
        bracket -= c3 * (n_k @ n_c - u @ n_c) / (1 - u @ n_k)
    return c1 * load / d * bracket


def fixed_point_force(nu, gamma=None, with_c3=True):
    """The Hertz load at each pole once the corrections have settled (the same at both poles)."""
    y_eff = 1.0 / ((1 - nu ** 2) / Y + (1 - NU_WALL ** 2) / Y_WALL)
    base_overlap = R - H / 2
    bottom, top = np.array([0.0, 0.0, -H / 2]), np.array([0.0, 0.0, H / 2])  # the wall foot points
    delta = 0.0
    for _ in range(300):
        overlap = base_overlap + delta
        # a wall contact uses the corrected radius everywhere, also as the effective radius
        load = 4.0 / 3.0 * y_eff * math.sqrt((R + delta) * overlap) * overlap
        delta = 0.0 if gamma is None else correction(bottom, load, top, nu, gamma, with_c3)
    return load


@pytest.mark.parametrize("nu", [0.3, 0.5])
@pytest.mark.parametrize("gamma", [None, 1.125, 2.0])
def test_squeezed_sphere_settles_on_the_fixed_point(squeezed, nu, gamma):
    assert squeezed(nu, gamma) == pytest.approx(fixed_point_force(nu, gamma), rel=1e-12)


def test_poisson_term_changes_the_correction(squeezed):
    """nu = 0.3 against nu = 0.5, beyond the change of the base law.

    The base law (Hertz) changes with nu through the effective modulus; dividing by the Hertz
    force of the same nu takes that out.  Without the (1 - 2 nu) term the remaining gain of a
    pole loaded from the opposite pole would be (nearly) the same for both values of nu: the
    prefactor (1 + nu)(3 - 4 nu + 1) / (1 - nu^2) is 4 for every nu.  With it, (1 + nu)(3 - 2 nu)
    / (1 - nu^2) = 3.43 at nu = 0.3 against 4 at nu = 0.5.
    """
    gain = {nu: squeezed(nu, 1.125) / squeezed(nu) for nu in (0.3, 0.5)}
    assert gain[0.5] - gain[0.3] > 0.05  # 1.383 against 1.307
    without_c3 = fixed_point_force(0.3, 1.125, with_c3=False) / fixed_point_force(0.3)
    assert abs(without_c3 - gain[0.5]) < 1e-3  # what the gain would be without the term
    assert gain[0.3] == pytest.approx(fixed_point_force(0.3, 1.125) / fixed_point_force(0.3), rel=1e-12)


def test_geometric_prefactor_scales_the_correction(squeezed):
    hertz = squeezed(0.5)
    low, high = squeezed(0.5, 1.125), squeezed(0.5, 2.0)
    assert hertz < low < high
    assert (high - hertz) / (low - hertz) > 1.7  # more than linear in gamma: the loop feeds back
