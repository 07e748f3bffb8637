"""One granular contact, composed from the sub-models a deck names.

``resolve_contact`` is the single place where surface, normal and tangential models meet; the
pair style, primitive walls and mesh walls all call it.  Material tables are mixed per type pair
once per run (``materials.py``) and passed as ``mat[slot, itype, jtype]``.
"""

from numba import njit

from .normal_hertz import hertz
from .normal_hooke import hooke
from .surface_default import surface_default
from .tangential_history import tangential_history
from .tangential_no_history import tangential_no_history

# slots of the mixed material table
YEFF, GEFF, BETAEFF, FRICTION, REST_LOG = 0, 1, 2, 3, 4
N_MAT = 5

# model flags: an int64 array, so that one compiled kernel serves every composition
NORMAL, TANGENTIAL, TANGENTIAL_DAMPING, LIMIT_FORCE, KT_TO_KN = 0, 1, 2, 3, 4
N_FLAGS = 5


@njit(cache=True, inline="always")
def resolve_contact(flags, mat, char_vel, itype, jtype, radi, radj, deltan, cr_deltan, r, rinv,
                    dx, dy, dz, vr1, vr2, vr3, wi1, wi2, wi3, wj1, wj2, wj3, meff,
                    shear, m, dt, update_history, is_wall):
    """Force on i and torques on i and j of one touching contact.

    ``(dx, dy, dz)`` points from j (or the wall) to i, ``r`` is its length, ``deltan`` the
    overlap.  ``cr_deltan`` is the overlap the lever arms are taken from (for walls LIGGGHTS uses
    the overlap as the wall resolved it, before ``r`` was formed).  ``shear[m]`` is the contact's
    history row.  Returns (Fx, Fy, Fz, ti1, ti2, ti3, tj1, tj2, tj3, Fn).
    """
    enx = dx * rinv
    eny = dy * rinv
    enz = dz * rinv
    vn, vtr1, vtr2, vtr3, cri, crj = surface_default(
        radi, radj, cr_deltan, dx, dy, dz, enx, eny, enz, rinv, vr1, vr2, vr3,
        wi1, wi2, wi3, wj1, wj2, wj3, is_wall)

    reff = radi if is_wall else radi * radj / (radi + radj)
    damping = flags[TANGENTIAL_DAMPING] != 0
    if flags[NORMAL] == 0:
        Fn, kt, gammat = hertz(mat[YEFF, itype, jtype], mat[GEFF, itype, jtype],
                               mat[BETAEFF, itype, jtype], reff, meff, deltan, vn, damping)
    else:
        Fn, kt, gammat = hooke(mat[YEFF, itype, jtype], mat[REST_LOG, itype, jtype], char_vel,
                               reff, meff, deltan, vn, damping, flags[KT_TO_KN] != 0)
    if flags[LIMIT_FORCE] != 0 and Fn < 0.0:
        Fn = 0.0

    xmu = mat[FRICTION, itype, jtype]
    if flags[TANGENTIAL] == 0:
        Ft1, Ft2, Ft3 = tangential_history(shear, m, vtr1, vtr2, vtr3, enx, eny, enz, kt, gammat,
                                           xmu, Fn, dt, update_history)
    elif flags[TANGENTIAL] == 1:
        Ft1, Ft2, Ft3 = tangential_no_history(vtr1, vtr2, vtr3, gammat, xmu, Fn)
    else:
        Ft1 = Ft2 = Ft3 = 0.0

    tor1 = eny * Ft3 - enz * Ft2
    tor2 = enz * Ft1 - enx * Ft3
    tor3 = enx * Ft2 - eny * Ft1
    # LIGGGHTS adds the normal and the tangential force separately to the force sum
    Fx = Fn * enx + Ft1
    Fy = Fn * eny + Ft2
    Fz = Fn * enz + Ft3
    return (Fx, Fy, Fz, -cri * tor1, -cri * tor2, -cri * tor3,
            -crj * tor1, -crj * tor2, -crj * tor3, Fn)
