"""fix check/timestep/gran: is the time step small enough for these particles and velocities?

    fix ID group check/timestep/gran nevery fraction_r fraction_h [warn yes|no] [error yes|no] [vmax V]

Every ``nevery`` steps (at the end of the step) three ratios are estimated, as LIGGGHTS does:

* ``dt / t_Rayleigh``: ``t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766)``, ``G = Y / (2 (1 + nu))``,
  the smallest over the atoms of the group;
* ``dt / t_Hertz``: ``t_H = 2.87 (m^2 / (r/2 * Yeff^2 * v))^0.2``, a collision of each atom with a
  copy of itself (m its own mass, ``Yeff`` of its type with itself) at the largest relative velocity
  ``v = max(2 vmax, vmax + vmesh)``; ``vmax`` is the fastest atom of the group (or the ``vmax``
  keyword if larger), ``vmesh`` the fastest node of a moving mesh of the last mesh ``wall/gran``;
* ``v dt / skin``: how far two atoms can close in on each other in one step, against the skin.

A ratio above its limit (``fraction_r``, ``fraction_h``, 1 for the skin) prints LIGGGHTS' warning,
and so does ``v dt`` larger than the smallest radius; with ``error yes`` the run stops instead.
``f_ID[1..3]`` are the three ratios of the last check (0 before the first one).
"""

import math

import numpy as np

from ..deck.signature import Arg, Choice, Float, Int, Keyword, Messages, Plain, Signature, Variants
from ..errors import DeckError
from ..registry import style
from .base import Fix

ILLEGAL = Plain("Illegal fix check/timestep/gran command")
TOO_FEW = Plain("Illegal fix check/timestep/gran command, not enough arguments")
# LIGGGHTS 3.8 dies of a division by zero at the first step of nevery 0
LIMITS = (Arg("nevery", Int(gt=0, message=ILLEGAL), doc="steps between two checks"),
          Arg("fraction_r", Float(), doc="largest dt / t_Rayleigh before a warning"),
          Arg("fraction_h", Float(), doc="largest dt / t_Hertz before a warning"))
KEYWORDS = (
    Keyword("warn", Choice("yes", "no", message="expecting 'yes' or 'no' after '{keyword}'"), default="yes",
            doc="print LIGGGHTS' warning when a limit is passed"),
    Keyword("error", Choice("yes", "no", message="expecting 'yes' or 'no' after '{keyword}'"), default="no",
            doc="stop the run instead"),
    Keyword("vmax", Float(), default=0.0, doc="a velocity the estimate takes at least"),
)
# LIGGGHTS 3.8 loops forever on an unknown keyword; pyliggghts stops with its wording instead
MESSAGES = Messages(too_few=TOO_FEW, missing="not enough arguments for '{keyword}'")
SIGNATURE = Variants("fix check/timestep/gran", at=0, least=3, missing=TOO_FEW,
                     table={"check_every_time": Signature(
                         "fix check/timestep/gran",
                         args=(Arg("check_every_time", Choice("check_every_time")),) + LIMITS,
                         keywords=KEYWORDS, messages=MESSAGES)},
                     default=Signature("fix check/timestep/gran", args=LIMITS, keywords=KEYWORDS,
                                       messages=MESSAGES))

BIG = 1.0e20
NO_HERTZ = 1000000.0  # what LIGGGHTS reports when nothing moves
COMP_PREC = 1e-13  # LIGGGHTS' compDouble tolerance for "the velocity is zero"


@style("fix", "check/timestep/gran")
class FixCheckTimestepGran(Fix):
    size_vector = 3

    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        params = self.params
        self.nevery = params.nevery
        self.fraction_rayleigh_lim = params.fraction_r
        self.fraction_hertz_lim = params.fraction_h
        self.global_freq = self.nevery
        self.warnflag = params.warn == "yes"
        self.errorflag = params.error == "yes"
        self.vmax_user = params.vmax
        self.fraction_rayleigh = self.fraction_hertz = self.fraction_skin = 0.0
        self.rayleigh_time = self.hertz_time = BIG
        self.v_rel_max = 0.0
        self.r_min = BIG

    # ---- run -------------------------------------------------------------------------------------
    def init(self):
        sim = self.sim
        if sim.atom_style not in ("sphere", "granular"):
            raise DeckError("Fix check/timestep/gran can only be used together with atom style sphere")
        if sim.pair is None or getattr(sim.pair, "style_name", None) != "gran":
            raise DeckError("Fix check/timestep/gran can only be used together with: gran")
        self.wall = None
        for fix in sim.fixes_of_style("wall/gran"):
            if getattr(fix, "meshes", None):
                self.wall = fix  # LIGGGHTS looks at the last mesh wall only
        ymod = sim.property_global("youngsModulus")
        pois = sim.property_global("poissonsRatio")
        if ymod is None or pois is None:
            raise DeckError("Fix check/timestep/gran only works with a pair style that defines "
                            "youngsModulus and poissonsRatio")
        caller = self.style_name
        self.Y = ymod.per_type(sim.ntypes, caller)
        self.nu = pois.per_type(sim.ntypes, caller)
        y, nu = self.Y, self.nu
        with np.errstate(divide="ignore", invalid="ignore"):
            # the effective modulus of a type with itself, mixed as for a pair of types
            self.yeff_self = 1.0 / ((1.0 - nu * nu) / y + (1.0 - nu * nu) / y)

    def compiled_part(self, plan):
        # its estimate reads the atoms at the end of every nevery-th step, once: the compiled
        # loop stops after those steps and Python makes it there
        return plan.add_step_end_call(self, self.nevery)

    def end_of_step(self):
        sim = self.sim
        if sim.ntimestep % self.nevery:
            return
        self.estimate()
        dt = sim.dt
        skin = sim.neighbor_skin
        self.fraction_rayleigh = dt / self.rayleigh_time
        self.fraction_hertz = dt / self.hertz_time
        self.fraction_skin = self.v_rel_max * dt / skin if skin else math.inf
        if not (self.errorflag or self.warnflag):
            return
        messages = []
        if self.fraction_rayleigh > self.fraction_rayleigh_lim:
            messages.append(f"time-step is {self.fraction_rayleigh * 100.0:f} % of rayleigh time")
        if self.fraction_hertz > self.fraction_hertz_lim:
            messages.append(f"time-step is {self.fraction_hertz * 100.0:f} % of hertz time")
        if self.fraction_skin > 1:
            messages.append(
                "time step too large or skin too small - particles may relatively travel a distance of "
                f"{self.v_rel_max * dt:f} per time-step, but skin is {skin:f}")
        if self.v_rel_max * dt > self.r_min:
            messages.append("time step way too large - particles relativley move further than the minimum "
                            "radius in one step")
        for text in messages:
            if self.errorflag:
                raise DeckError(f"Fix {self.style_name} (id {self.id}): {text}")
            sim.warning(text)

    def estimate(self):
        """Rayleigh and Hertz times of the group now; the largest relative velocity."""
        a = self.sim.atoms
        sel = (a.mask & self.groupbit) != 0
        r = a.radius[sel]
        rho = a.density[sel]
        types = a.type[sel]
        if r.size:
            nu = self.nu[types]
            shear = self.Y[types] / (2.0 * (nu + 1.0))
            t_r = math.pi * r * np.sqrt(rho / shear) / (0.1631 * nu + 0.8766)
            self.rayleigh_time = float(t_r.min())
            self.r_min = float(r.min())
            v = a.v[sel]
            vmax_sqr = float(np.max(v[:, 0] * v[:, 0] + v[:, 1] * v[:, 1] + v[:, 2] * v[:, 2]))
        else:
            self.rayleigh_time = self.r_min = BIG
            vmax_sqr = 0.0
        vmax_sqr = max(vmax_sqr, self.vmax_user * self.vmax_user)
        vmesh_sqr = 0.0
        if self.wall is not None:
            for fix_mesh in self.wall.meshes:
                mesh = fix_mesh.mesh
                if mesh.moving and mesh.node_velocity.size:
                    vn = mesh.node_velocity
                    vmesh_sqr = max(vmesh_sqr, float(np.max(
                        vn[..., 0] * vn[..., 0] + vn[..., 1] * vn[..., 1] + vn[..., 2] * vn[..., 2])))
        vmax = math.sqrt(vmax_sqr)
        self.v_rel_max = max(2.0 * vmax, vmax + math.sqrt(vmesh_sqr))
        self.hertz_time = NO_HERTZ
        if r.size and not (-COMP_PREC < self.v_rel_max < COMP_PREC):
            meff = 4.0 * r * r * r * math.pi / 3.0 * rho
            reff = r / 2.0
            yeff = self.yeff_self[types]
            t_h = 2.87 * (meff * meff / (reff * yeff * yeff * self.v_rel_max)) ** 0.2
            self.hertz_time = min(NO_HERTZ, float(t_h.min()))

    def vector(self, i):
        if i == 1:
            return self.fraction_rayleigh
        if i == 2:
            return self.fraction_hertz
        if i == 3:
            return self.fraction_skin
        return 0.0
