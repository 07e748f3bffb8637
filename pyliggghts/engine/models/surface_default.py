"""Surface model ``default``: sphere kinematics at the contact (relative normal velocity, and the
tangential slip velocity including rotation about the contact point)."""

from numba import njit

from .entry import SubModel, unsupported


@njit(cache=True, inline="always")
def surface_default(radi, radj, deltan, dx, dy, dz, enx, eny, enz, rinv, vr1, vr2, vr3,
                    wi1, wi2, wi3, wj1, wj2, wj3, is_wall):
    """Return (vn, vtr1, vtr2, vtr3, cri, crj).

    ``cri``/``crj`` are the lever arms from each centre to the contact point, taken in the middle
    of the overlap; a wall has no rotation of its own.
    """
    vn = vr1 * enx + vr2 * eny + vr3 * enz
    vt1 = vr1 - vn * enx
    vt2 = vr2 - vn * eny
    vt3 = vr3 - vn * enz
    cri = radi - 0.5 * deltan
    if is_wall:
        crj = 0.0
        wr1 = cri * wi1 * rinv
        wr2 = cri * wi2 * rinv
        wr3 = cri * wi3 * rinv
    else:
        crj = radj - 0.5 * deltan
        wr1 = (cri * wi1 + crj * wj1) * rinv
        wr2 = (cri * wi2 + crj * wj2) * rinv
        wr3 = (cri * wi3 + crj * wj3) * rinv
    vtr1 = vt1 - (dz * wr2 - dy * wr3)
    vtr2 = vt2 - (dx * wr3 - dz * wr1)
    vtr3 = vt3 - (dy * wr1 - dx * wr2)
    return vn, vtr1, vtr2, vtr3, cri, crj


ENTRY = SubModel(
    "surface", "default", 0,
    settings=unsupported("computeElasticPotential", "computeDissipatedEnergy"),
    kernel=surface_default,
)
