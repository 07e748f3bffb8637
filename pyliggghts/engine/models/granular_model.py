"""One granular contact, composed from the sub-models a deck names.

``resolve_contact`` is the single place where surface, normal and tangential models meet; the
pair style, primitive walls and mesh walls all call it.  Material tables are mixed per type pair
once per run (``materials.py``) and passed as ``mat[row, itype, jtype]``.  The layout of the
``flags`` array, the rows of ``mat`` and the codes branched on here all come from the table of
sub-models (``table.py``); ``check_law`` refuses a code the table does not have.
"""

import math

from numba import njit

from .normal_hertz import ENTRY as HERTZ_ENTRY
from .normal_hertz import hertz
from .normal_hooke import ENTRY as HOOKE_ENTRY
from .normal_hooke import hooke
from .surface_default import surface_default
from .table import N_CODES, N_FLAGS, OFF, ROW, SETTING_FLAG, SLOT_FLAG
from .table import N_MAT as N_MAT  # (the kernels' bundles are sized by it)
from .tangential_history import ENTRY as HISTORY_ENTRY
from .tangential_history import SHEAR_VALUES, tangential_history
from .tangential_no_history import ENTRY as NO_HISTORY_ENTRY
from .tangential_no_history import tangential_no_history

# rows of the mixed material table
YEFF, GEFF, BETAEFF, FRICTION, REST_LOG = (ROW[k] for k in ("Yeff", "Geff", "betaeff", "coeffFrict", "coeffRestLog"))

# model flags: an int64 array, so that one compiled kernel serves every composition
NORMAL, TANGENTIAL = SLOT_FLAG["normal"], SLOT_FLAG["tangential"]
TANGENTIAL_DAMPING, LIMIT_FORCE, KT_TO_KN = (SETTING_FLAG[k] for k in ("tangential_damping", "limitForce",
                                                                        "ktToKnUser"))
N_SLOTS = len(SLOT_FLAG)

# the codes the dispatch below branches on
HERTZ = HERTZ_ENTRY.code
HOOKE = HOOKE_ENTRY.code
HISTORY = HISTORY_ENTRY.code
NO_HISTORY = NO_HISTORY_ENTRY.code
TANGENTIAL_OFF = next(e.code for e in OFF if e.slot == "tangential")


@njit(cache=True)
def check_law(flags):
    """Raise unless every slot's code in ``flags`` is one of the table's.  Every kernel that
    resolves contacts calls it once before its loops (a raise inside a parallel loop would make
    numba run it serially), so that a code without a sub-model never gets a force."""
    if flags.shape[0] != N_FLAGS:
        raise ValueError("contact model flags of the wrong length")
    for s in range(N_SLOTS):
        if flags[s] < 0 or flags[s] >= N_CODES[s]:
            raise ValueError("unknown contact sub-model code (see engine/models/table.py)")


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
    if normal_model == HERTZ:
        Fn, kt, gammat = hertz(yeff, geff, betaeff, reff, meff, deltan, vn, damping)
    elif normal_model == HOOKE:
        Fn, kt, gammat = hooke(yeff, rest_log, char_vel, reff, meff, deltan, vn, damping, kt_to_kn)
    else:
        # not reached: check_law refused the code before the loop (a NaN force, should it be)
        Fn = kt = gammat = math.nan
    if limit_force and Fn < 0.0:
        Fn = 0.0

    if tangential_model == HISTORY:
        Ft1, Ft2, Ft3, s0, s1, s2 = tangential_history(s0, s1, s2, vtr1, vtr2, vtr3, enx, eny, enz, kt, gammat,
                                                       xmu, Fn, dt, update_history)
    elif tangential_model == NO_HISTORY:
        Ft1, Ft2, Ft3 = tangential_no_history(vtr1, vtr2, vtr3, gammat, xmu, Fn)
    elif tangential_model == TANGENTIAL_OFF:
        Ft1 = Ft2 = Ft3 = 0.0
    else:
        Ft1 = Ft2 = Ft3 = math.nan  # not reached (check_law)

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
    if shear.shape[1] < SHEAR_VALUES:
        return 0.0, 0.0, 0.0
    return shear[m, 0], shear[m, 1], shear[m, 2]


@njit(cache=True, inline="always")
def store_shear(shear, m, s0, s1, s2):
    if shear.shape[1] >= SHEAR_VALUES:
        shear[m, 0] = s0
        shear[m, 1] = s1
        shear[m, 2] = s2
