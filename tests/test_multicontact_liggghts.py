"""The multicontact kernels reproduce LIGGGHTS 3.8's forces on small static scenes.

The scenes (tests/data/multicontact/in.*) have no relative motion, so every force is plain Hertz
with the multicontact radii; the tests drive the kernels with LIGGGHTS' data flow (the loads and
contact points recorded by one step's forces give the corrections used by the next step's) and
compare the resulting forces with LIGGGHTS' dumps.
"""

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import oracles
import pytest

DATA = Path(__file__).parent / "data" / "multicontact"
GAMMA = 1.125


def read_dump(path):
    """{timestep: {id: [values...]}} from a LIGGGHTS custom dump."""
    out, step, lines = {}, None, Path(path).read_text().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            out[step] = {}
            k += 2
        elif lines[k].startswith("ITEM: ATOMS"):
            k += 1
            while k < len(lines) and not lines[k].startswith("ITEM:"):
                words = lines[k].split()
                out[step][int(words[0])] = [float(w) for w in words[1:]]
                k += 1
        else:
            k += 1
    return out


def yeff(y1, nu1, y2, nu2):
    return 1.0 / ((1 - nu1 ** 2) / y1 + (1 - nu2 ** 2) / y2)


def hertz(y_eff, reff, overlap):
    return 4.0 / 3.0 * y_eff * math.sqrt(reff * overlap) * overlap if overlap > 0 else 0.0


def pair_points(length, rad_i, rad_j):
    """Contact points (relative to i and to j) of a loaded pair along +z, from the recorded radii."""
    mid = (length + rad_i - rad_j) / 2.0
    return np.array([0.0, 0.0, mid]), np.array([0.0, 0.0, mid - length])


def stack_forces(symmetric_reff=False):
    """in.stack through the kernel: forces on A, C, D (z) at steps 0..20."""
    # wall z=0; A (r 0.010, z 0.0099), C (r 0.012, z 0.0318), D (r 0.008, z 0.0517)
    ra, rc, rd = 0.010, 0.012, 0.008
    za, zc, zd = 0.0099, 0.0318, 0.0517
    l_ac, l_cd = zc - za, zd - zc
    y, nu = 5e6, 0.3
    y_pair, y_wall = yeff(y, nu, y, nu), yeff(y, nu, 7e6, 0.25)
    radius = np.array([ra, rc, rd])
    # LIGGGHTS' lists: A = [pair A-C, wall], C = [pair C-A, pair C-D], D = [pair D-C]
    offsets = np.array([0, 2, 4, 5], dtype=np.int64)
    delta = np.zeros(5)
    record = None
    out = []
    for step in range(21):
        # setup and step 1 run on empty records; from step 2 on, the previous step's records
        if step >= 2:
            (f_ac, r0_ac, r1_ac), (f_cd, r0_cd, r1_cd), f_w = record
            s_ac, s_ca = pair_points(l_ac, r0_ac, r1_ac)
            s_cd, s_dc = pair_points(l_cd, r0_cd, r1_cd)
            cpos = np.array([s_ac, [0.0, 0.0, -za], s_ca, s_cd, s_dc])
            normal = oracles.surface_normals(offsets, cpos, radius)
            fn = np.array([f_ac, f_w, f_ac, f_cd, f_cd])
            delta = oracles.multicontact_delta(offsets, cpos, normal, fn, radius, np.full(3, y), np.full(3, nu),
                                          GAMMA, np.zeros(0), 1.0)
        d_ac, d_aw, d_ca, d_cd, d_dc = delta
        # pair forces: both corrected radii in the overlap; in the effective radius the first
        # particle of the pair (the neighbour-list owner) keeps its radius as set
        own_ac = ra + d_ac if symmetric_reff else ra
        own_cd = rc + d_cd if symmetric_reff else rc
        f_ac = hertz(y_pair, own_ac * (rc + d_ca) / (own_ac + rc + d_ca), ra + d_ac + rc + d_ca - l_ac)
        f_cd = hertz(y_pair, own_cd * (rd + d_dc) / (own_cd + rd + d_dc), rc + d_cd + rd + d_dc - l_cd)
        # wall: the corrected radius everywhere
        f_w = hertz(y_wall, ra + d_aw, ra + d_aw - za)
        if step >= 1:
            # recorded: the owner's radius as set, the partner's corrected one, |F.n|
            record = ((f_ac, ra, rc + d_ca), (f_cd, rc, rd + d_dc), f_w)
        out.append([f_w - f_ac, f_ac - f_cd, f_cd])
    return np.array(out)


def test_stack_on_a_wall_step_by_step():
    ref = read_dump(DATA / "stack.dump")
    expect = np.array([[ref[step][i][0] for i in (1, 2, 3)] for step in range(21)])
    np.testing.assert_allclose(stack_forces(), expect, rtol=1e-12)
    # the corrections are far from negligible here
    assert expect[20, 2] / expect[0, 2] > 1.01
    # and the effective radius is LIGGGHTS' asymmetric one: the symmetric one is off by ~1e-4
    sym = stack_forces(symmetric_reff=True)
    assert np.max(np.abs(sym[2:] - expect[2:]) / np.abs(expect[2:])) > 1e-5


def wall_scene(name, order, moving_with_partner):
    """Emulate an in.alias run at step 6000 (after the last neighbour rebuild).

    order: atom index order of the roles 'A' (moved away from the wall; its wall record is left
    over from when it was close), 'B' (on the wall, loaded), 'P' (the partner on top of A or B).
    """
    y, nu, r = 5e6, 0.3, 0.01
    y_eff = yeff(y, nu, y, nu)
    z_b = 0.0099
    top_of = "A" if moving_with_partner else "B"
    length = 0.0199 if top_of == "A" else 0.0298 - z_b
    n = 3
    idx = {role: order.index(role) for role in "ABP"}
    # wall rows: only B was within r + skin/2 of the wall at the last rebuild
    capacity = np.zeros(n, dtype=bool)
    capacity[idx["B"]] = True
    wall_row, nrow = oracles.primitive_wall_rows(capacity)
    writes = np.zeros(n, dtype=bool)
    writes[idx["A"]] = writes[idx["B"]] = True  # A's left-over record is not empty
    f_pair, d_bw = 0.0, 0.0
    for _ in range(30):  # the scene is static: iterate LIGGGHTS' step to its fixed point
        f_wall_b = hertz(y_eff, r + d_bw, r + d_bw - z_b)
        records = {idx["B"]: (np.array([0.0, 0.0, -z_b]), f_wall_b),
                   idx["A"]: (np.array([0.0, 0.0, -r]), 0.0)}
        last = oracles.last_writers(wall_row, writes, nrow)
        # data rows: 0 = pair on the owner's side, 1 = pair on the partner's side, 2.. = wall rows
        # the lower sphere comes first in atom order in all four scenes, so it owns the pair
        owner, partner = idx[top_of], idx["P"]
        assert owner < partner
        s_owner, s_partner = pair_points(length, r, r)
        cpos = np.zeros((2 + nrow, 3))
        fn = np.zeros(2 + nrow)
        cpos[0], cpos[1] = s_owner, s_partner
        fn[0] = fn[1] = f_pair
        for w in range(nrow):
            if last[w] >= 0:
                cpos[2 + w], fn[2 + w] = records[last[w]]
        lists = {i: [] for i in range(n)}
        lists[owner].append(0)
        lists[partner].append(1)
        for i in range(n):
            if writes[i]:
                lists[i].append(2 + wall_row[i])
        offsets = np.zeros(n + 1, dtype=np.int64)
        offsets[1:] = np.cumsum([len(lists[i]) for i in range(n)])
        row = np.array([m for i in range(n) for m in lists[i]], dtype=np.int64)
        normal = oracles.surface_normals(np.array([0, 2 + nrow]), cpos, np.array([r]))
        delta = oracles.multicontact_delta_rows(offsets, row, cpos, normal, fn, np.full(n, r), np.full(n, y),
                                           np.full(n, nu), GAMMA, np.zeros(0), 1.0)
        d_top = delta[offsets[idx[top_of]]]  # the pair comes first in each list
        # B's wall correction is what its row holds after the sums
        d_bw = fn[2 + wall_row[idx["B"]]]
        f_pair = hertz(y_eff, r * r / (2 * r), 2 * r + d_top - length)
    return f_pair, hertz(y_eff, r + d_bw, r + d_bw - z_b)


@pytest.mark.parametrize("name, order, on_a, corrected", [
    # A (index 0) shares B's row: A picks up B's wall load, so C on A is corrected
    ("alias_ABC", "ABP", True, True),
    ("alias_BAC", "BAP", True, False),
    # A (index 0) shares B's row: B's wall load no longer acts on B's pair with E
    ("alias_ABE", "ABP", False, False),
    ("alias_BAE", "BAP", False, True),
])
def test_primitive_wall_rows_are_shared_like_liggghts(name, order, on_a, corrected):
    ref = read_dump(DATA / f"{name}.dump")
    ids = {role: order.index(role) + 1 for role in "ABP"}
    f_pair, f_wall_b = wall_scene(name, order, on_a)
    assert f_pair == pytest.approx(ref[6000][ids["P"]][1], rel=1e-12)
    b_expect = ref[6000][ids["B"]][1] + (0.0 if on_a else f_pair)
    assert f_wall_b == pytest.approx(b_expect, rel=1e-12)
    # against step 0 (no corrections yet): a few percent, or nothing at all
    change = ref[6000][ids["P"]][1] / ref[0][ids["P"]][1] - 1.0
    assert (change > 0.01) if corrected else (abs(change) < 1e-12)


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_reference_dumps_are_liggghts_outputs(tmp_path):
    for f in DATA.iterdir():
        shutil.copy(f, tmp_path / f.name)
    subprocess.run(["sh", str(tmp_path / "make_reference.sh")], check=True, capture_output=True, timeout=300)
    for name in ("stack", "alias_ABC", "alias_BAC", "alias_ABE", "alias_BAE"):
        assert read_dump(tmp_path / f"{name}.dump") == read_dump(DATA / f"{name}.dump"), name
