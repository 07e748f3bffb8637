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
def contact_law(flags, mat, itype, jtype):
    """The numbers one contact of types (itype, jtype) is resolved with: the model codes and the
    mixed material values, read once so that ``resolve_contact`` takes numbers only."""
    return (flags[NORMAL], flags[TANGENTIAL], flags[TANGENTIAL_DAMPING] != 0, flags[LIMIT_FORCE] != 0,
            flags[KT_TO_KN] != 0, mat[YEFF, itype, jtype], mat[GEFF, itype, jtype], mat[BETAEFF, itype, jtype],
            mat[FRICTION, itype, jtype], mat[REST_LOG, itype, jtype])


@njit(cache=True, inline="always")
def resolve_contact(law, char_vel, radi, radj, deltan, cr_deltan, r, rinv,
                    dx, dy, dz, vr1, vr2, vr3, wi1, wi2, wi3, wj1, wj2, wj3, meff,
                    s0, s1, s2, dt, update_history, is_wall):
    """Force on i and torques on i and j of one touching contact.

    ``law`` is ``contact_law(...)`` of the pair of types.  ``(dx, dy, dz)`` points from j (or the
    wall) to i, ``r`` is its length, ``deltan`` the overlap.  ``cr_deltan`` is the overlap the
    lever arms are taken from (for walls LIGGGHTS uses the overlap as the wall resolved it, before
    ``r`` was formed).  ``(s0, s1, s2)`` is the contact's shear history (zeros for a tangential
    model without one).  Returns (Fx, Fy, Fz, ti1, ti2, ti3, tj1, tj2, tj3, Fn, s0, s1, s2), the
    last three the history to keep.

    Only numbers go in and out: an array handed to an inlined function costs numba a reference
    count taken and dropped around every contact, and the call spills every register.
    """
    normal_model, tangential_model, damping, limit_force, kt_to_kn, yeff, geff, betaeff, xmu, rest_log = law
    enx = dx * rinv
    eny = dy * rinv
    enz = dz * rinv
    vn, vtr1, vtr2, vtr3, cri, crj = surface_default(
        radi, radj, cr_deltan, dx, dy, dz, enx, eny, enz, rinv, vr1, vr2, vr3,
        wi1, wi2, wi3, wj1, wj2, wj3, is_wall)

    reff = radi if is_wall else radi * radj / (radi + radj)
    if normal_model == 0:
        Fn, kt, gammat = hertz(yeff, geff, betaeff, reff, meff, deltan, vn, damping)
    else:
        Fn, kt, gammat = hooke(yeff, rest_log, char_vel, reff, meff, deltan, vn, damping, kt_to_kn)
    if limit_force and Fn < 0.0:
        Fn = 0.0

    if tangential_model == 0:
        Ft1, Ft2, Ft3, s0, s1, s2 = tangential_history(s0, s1, s2, vtr1, vtr2, vtr3, enx, eny, enz, kt, gammat,
                                                       xmu, Fn, dt, update_history)
    elif tangential_model == 1:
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
            -crj * tor1, -crj * tor2, -crj * tor3, Fn, s0, s1, s2)


@njit(cache=True, inline="always")
def load_shear(shear, m):
    """Row m of a shear history array (zeros when the tangential model keeps none)."""
    if shear.shape[1] < 3:
        return 0.0, 0.0, 0.0
    return shear[m, 0], shear[m, 1], shear[m, 2]


@njit(cache=True, inline="always")
def store_shear(shear, m, s0, s1, s2):
    if shear.shape[1] >= 3:
        shear[m, 0] = s0
        shear[m, 1] = s1
        shear[m, 2] = s2
