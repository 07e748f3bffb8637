"""fix insert/stream: a stream of particles through a planar face (fix_insert_stream.cpp).

    fix ID group insert/stream seed N [fix insert keywords ...] insertion_face MESH_ID
        (extrude_length L | insert_every N [duration N]) [parallel yes|no] [ntry_mc N]

The insertion face is a planar fix mesh/surface.  Its normal, turned towards the insertion
velocity, and the velocity's part along it (``v_normal``) set the stream: every ``insert_every``
steps (``extrude_length / (dt |v_normal|)`` when the length is given) the fix places its particles
in the volume swept by the face in that time, the face extruded by ``extrude_length`` against the
normal.  Each placed particle travels at ``v_normal`` on a straight line, without forces, until it
reaches the face (engine/release.py); there it takes the insertion velocity (``vel``) and the
angular velocity (``omega``) and moves freely.

Random numbers, as LIGGGHTS draws them on one process, at each insertion:

1. the fix's generator: the number to insert (``ninsert_per`` plus a uniform number, truncated);
2. where the box can change (a shrink-wrapped boundary) and at the first insertion, LIGGGHTS
   estimates the share of the extruded volume inside the (sub)domain from ``ntry_mc`` points: each
   a point of the face (the mesh's generator: engine/insertion_face.py) pushed back by the fix's
   next uniform number times ``extrude_length``;
3. the distribution's generator: the particles' templates (fix particledistribution/discrete);
4. for each try of each particle: a point of the face (the mesh's generator), pushed back by
   ``u * extrude_length + r`` (the fix's generator; without the overlap check
   ``u * (extrude_length - 2 r) + r``), kept when it lies in the domain farther than r from its
   sides and overlaps no atom near the extrusion and no particle placed before it;
5. the fix's generator: the release velocity of each particle placed, with ``vel uniform`` or
   ``vel gaussian``.
"""

import math

import numpy as np

from ..deck.signature import ID, Choice, Keyword, Messages
from ..engine.insertion_face import SMALL_DMBRDR, InsertionFace, count_inside
from ..engine.random_park import RanPark
from ..engine.release import RELEASE_WIDTH, TINY, release_end_of_step
from ..registry import style
from .fix_insert_base import Atof, Atoi, FixInsert, insert_signature


class DurationTime(Atof):
    """``duration_time``: a time, read as the number of whole steps in it."""


OWN_KEYWORDS = (
    Keyword("insertion_face", ID(), doc="the fix mesh/surface whose (planar) mesh the particles stream through"),
    Keyword("extrude_length", Atof(ge=0.0, message="invalid extrude_length"), default=0.0,
            doc="depth of the volume behind the face the particles are placed in (sets insert_every)"),
    Keyword("duration", Atoi(ge=1, message="'duration' can not be < 1"), default=0,
            doc="steps of travel the extrusion holds (with insert_every; default: insert_every)"),
    Keyword("duration_time", DurationTime(), doc="the same as a time"),
    Keyword("parallel", Choice("yes", "no", message="expecting 'yes' or 'no' for 'parallel'"), default="no",
            doc="place the particles only in the part of the extrusion in this process's sub-domain"),
    Keyword("ntry_mc", Atoi(ge=1000, message="ntry_mc must be > 1000"), default=100000,
            doc="points of the Monte Carlo estimate of the extrusion's share in the domain"),
)
OWN_REFUSED = ("save_template",)

SIGNATURE = insert_signature("insert/stream", OWN_KEYWORDS, OWN_REFUSED,
                             Messages(missing="not enough arguments", unknown="unknown keyword or wrong keyword order"))


def _mag(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@style("fix", "insert/stream")
class FixInsertStream(FixInsert):
    """fix insert/stream: particles streaming in through a planar face at a rate."""

    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        p = self.params
        self.face_fix = None
        if p.insertion_face is not None:
            fix = sim.find_fix(p.insertion_face)
            if fix is None:
                raise self.fix_error("Could not find fix mesh/surface id you provided")
            if not fix.style_name.startswith("mesh"):
                raise self.fix_error("The fix belonging to the id you provided is not of type mesh")
            self.face_fix = fix
        self.extrude_length = p.extrude_length
        self.duration = p.duration
        for key, value in p.sequence:
            if key == "duration":
                self.duration = value
            elif key == "duration_time":
                self.duration = int(value / sim.dt)
                if self.duration < 1:
                    raise self.fix_error("'duration' can not be < 1")
        self.parallel = p.parallel == "yes"
        self.ntry_mc = p.ntry_mc
        self.face = None
        self.normalvec = None
        self.v_normal = None
        self.p_ref = None
        self.extrude_length_min = 0.0
        self.extrude_length_max = 0.0
        self.ins_fraction = 0.0
        self.do_ins_fraction_calc = True
        # one row of release data per atom (engine/release.py), zero for atoms not inserted here
        self.release_rows = np.zeros((sim.atoms.n, RELEASE_WIDTH))

    # ---- the run -----------------------------------------------------------------------------------
    def init(self):
        super().init()
        if self.face_fix is None:
            raise self.fix_error("must define an insertion face")
        mesh = self.face_fix.mesh
        if mesh.moving or mesh.turning:
            raise self.fix_error("cannot translate, rotate, scale mesh which is used for particle insertion")

    def calc_insertion_properties(self):
        if self.face_fix is None:
            raise self.fix_error("must define an insertion face")
        face = InsertionFace(self.face_fix.mesh, RanPark)
        self.face = face
        if not face.is_planar():
            raise self.fix_error("command requires a planar face for insertion")
        if self.all_in_flag:
            # LIGGGHTS needs a fix mesh/surface/planar for all_in, which pyliggghts does not have
            raise self.fix_error("using all_in yes requires you to use a fix mesh/surface/planar")
        v_insert = [float(c) for c in self.v_insert]
        normal = list(face.normal(0))
        if _dot(v_insert, normal) < 0:
            normal = [c * -1.0 for c in normal]
        dot = _dot(v_insert, normal)
        v_normal = [c * dot for c in normal]
        self.normalvec = normal
        self.v_normal = v_normal
        if _mag(v_normal) < 1.0e-3:
            raise self.fix_error("insertion velocity projected on face normal is < 1e-3")
        self.p_ref = list(face.node(0, 0))
        if _mag(v_insert) < 1e-5:
            raise self.fix_error("insertion velocity too low")
        if self.insert_every == -1 and self.extrude_length == 0.0:
            raise self.fix_error("must define either 'insert_every' or 'extrude_length'")
        if self.insert_every > -1 and self.extrude_length > 0.0:
            raise self.fix_error("must not provide both 'insert_every' and 'extrude_length'")
        if self.extrude_length > 0.0 and self.duration > 0:
            raise self.fix_error("must not provide both 'extrude_length' and 'duration'")
        dt = self.sim.dt
        vn = _mag(v_normal)
        if self.insert_every == -1:
            if self.extrude_length < 3.0 * self.max_r_bound() and (self.all_in_flag or self.check_ol_flag):
                raise self.fix_error("'extrude_length' is too small")
            # LIGGGHTS adds TINY against round-off
            self.insert_every = int((self.extrude_length + TINY) / (dt * vn))
            if self.insert_every == 0:
                raise self.fix_error("insertion velocity too high or extrude_length too low")
        else:
            if self.insert_every < 1:
                raise self.fix_error("'insert_every' must be > 0")
            if self.duration == 0:
                self.duration = self.insert_every
            elif self.duration > self.insert_every:
                raise self.fix_error("'duration' > 'insert_every' not allowed")
            self.extrude_length = float(self.duration) * dt * vn
            if self.extrude_length < 2.0 * self.max_r_bound():
                raise self.fix_error("'insert_every' or 'vel' is too small, or (bounding) radius of inserted "
                                     "particles too large")
        mass_expect = self.fix_distribution.massexpect
        if self.ninsert == 0 and self.ninsert_exists:
            if self.massinsert / mass_expect > 2.0e9:
                raise self.fix_error("you are attempting to insert more than 2e9 particles. Reduce the mass to be "
                                     "inserted or increase the particle diameter")
            if self.massinsert > 0.0:
                self.ninsert = int((self.massinsert + TINY) / mass_expect)
            else:
                raise self.fix_error("must define either 'nparticles' or 'mass'")
        if self.nflowrate == 0.0:
            if self.massflowrate == 0.0:
                raise self.fix_error("must define either 'massrate' or 'particlerate'")
            self.nflowrate = self.massflowrate / mass_expect
        else:
            self.massflowrate = self.nflowrate * mass_expect
        self.ninsert_per = self.nflowrate * (float(self.insert_every) * dt)
        if self.ninsert_exists:
            self.massinsert = float(self.ninsert) * mass_expect
        # the bounding box of the extruded face
        extrude_vec = [c * -self.extrude_length for c in normal]
        lo = [float(c) for c in face.lo]
        hi = [float(c) for c in face.hi]
        t1 = [lo[d] + extrude_vec[d] for d in range(3)]
        t2 = [hi[d] + extrude_vec[d] for d in range(3)]
        self.ins_vol_xmin = [min(lo[d], t1[d]) for d in range(3)]
        self.ins_vol_xmax = [max(hi[d], t2[d]) for d in range(3)]
        self.extrude_length_min = 0.0
        self.extrude_length_max = self.extrude_length

    def compiled_part(self, plan):
        return plan.set_release(self)

    def release_part(self):
        """The compiled loop's release bundle: this fix's group bit and the atoms' rows."""
        n = self.sim.atoms.n
        self._fit_rows(n)
        return (np.int64(self.groupbit), self.release_rows)

    def end_of_step(self):
        sim = self.sim
        a = sim.atoms
        self._fit_rows(a.n)
        release_end_of_step(sim.ntimestep, sim.dt, a.x, a.v, a.omega, a.f, a.torque, a.mask, np.int64(self.groupbit),
                            self.release_rows)

    # ---- the release rows follow the atoms -----------------------------------------------------------
    def _fit_rows(self, n):
        rows = self.release_rows
        if rows.shape[0] < n:
            self.release_rows = np.concatenate([rows, np.zeros((n - rows.shape[0], RELEASE_WIDTH))])
        elif rows.shape[0] > n:
            self.release_rows = np.ascontiguousarray(rows[:n])

    def atoms_added(self, n_before):
        self._fit_rows(self.sim.atoms.n)

    def atoms_removed(self, keep):
        rows = self.release_rows
        m = min(rows.shape[0], len(keep))
        self.release_rows = np.ascontiguousarray(rows[:m][keep[:m]])
        self._fit_rows(self.sim.atoms.n)

    # ---- LIGGGHTS' FixInsert virtuals ----------------------------------------------------------------
    def pre_insert(self):
        if not self._in_domain(self.ins_vol_xmin) or not self._in_domain(self.ins_vol_xmax):
            self.sim.warning("Fix insert/stream: Extruded insertion face extends outside domain, may not insert "
                             "all particles correctly")
        return True

    def _in_domain(self, p):
        """Domain::is_in_domain: inside the box, its sides included."""
        lo, hi = self.sim.box
        return all(lo[d] <= p[d] <= hi[d] for d in range(3))

    def _in_subdomain(self, p):
        """Domain::is_in_subdomain of the one process: the box, with LIGGGHTS' margin on each side."""
        lo, hi = self.sim.box
        for d in range(3):
            if not (p[d] >= lo[d] - SMALL_DMBRDR and p[d] < hi[d] + SMALL_DMBRDR):
                return False
        return True

    def insertion_fraction(self):
        if getattr(self.sim, "box_change", False) or self.do_ins_fraction_calc:
            self.calc_ins_fraction()
        return self.ins_fraction

    def calc_ins_fraction(self):
        """FixInsertStream::calc_ins_fraction: the share of ``ntry_mc`` points of the extrusion that
        lie in the (sub)domain; with ``parallel``, the depths of the extrusion the domain holds."""
        self.do_ins_fraction_calc = False
        normal, length = self.normalvec, self.extrude_length
        lo, hi = self.sim.box
        inside = count_inside(self.face, self.random, self.ntry_mc, normal, length, lo, hi)
        self.ins_fraction = float(inside) / float(self.ntry_mc)
        if self.parallel:
            self.extrude_length_min = length
            self.extrude_length_max = 0.0
            lo, hi = self.sim.box
            for ix in range(2):
                for iy in range(2):
                    for iz in range(2):
                        corner = ((lo[0] if ix == 0 else hi[0]) - self.p_ref[0],
                                  (lo[1] if iy == 0 else hi[1]) - self.p_ref[1],
                                  (lo[2] if iz == 0 else hi[2]) - self.p_ref[2])
                        dot = -_dot(corner, normal)
                        if 0.0 < dot < length:
                            self.extrude_length_max = max(self.extrude_length_max, dot)
                            self.extrude_length_min = min(self.extrude_length_min, dot)
                        elif dot < 0.0:
                            self.extrude_length_min = 0.0
                        elif dot >= length:
                            self.extrude_length_max = length
            if self.extrude_length_min == length:
                self.extrude_length_min = 0.0
            if self.extrude_length_max == 0.0:
                self.extrude_length_max = length
        if self.ins_fraction < 0.9 or self.ins_fraction > 1.1:
            raise self.fix_error("insertion volume could not be distributed properly in parallel. Bad decomposition "
                                 "or insertion face extrusion is too small or outside domain")

    def is_nearby(self, x, radius):
        """FixInsertStream::is_nearby and the bounding box of load_xnear (getBoundingBox): the atoms
        in the extrusion (or less than 3 maxrad behind it, or maxrad in front of the face) whose
        projection on the face's plane lies on the face."""
        n = x.shape[0]
        out = np.zeros(n, dtype=np.bool_)
        if n == 0:
            return out
        normal, p_ref, maxrad = self.normalvec, self.p_ref, self.maxrad
        lo, hi = self._near_box()
        if lo is None:
            return out
        for i in range(n):
            p = (float(x[i, 0]), float(x[i, 1]), float(x[i, 2]))
            if not all(lo[d] <= p[d] <= hi[d] for d in range(3)):
                continue
            rel = (p[0] - p_ref[0], p[1] - p_ref[1], p[2] - p_ref[2])
            dist_normal = _dot(rel, normal)
            if dist_normal > maxrad:
                continue
            if dist_normal < -(self.extrude_length + 3.0 * maxrad):
                continue
            projected = [p[d] + normal[d] * dist_normal for d in range(3)]
            out[i] = self.face.is_on_surface(projected)
        return out

    def _near_box(self):
        """FixInsertStream::getBoundingBox, as RegionNeighborList takes it (None: an empty box)."""
        face, normal = self.face, self.normalvec
        cut = 3.0 * self.maxrad
        delta = -(self.extrude_length + 2.0 * cut)
        lo = [float(c) for c in face.lo]
        hi = [float(c) for c in face.hi]
        for d in range(3):
            lo[d], hi[d] = min(lo[d], lo[d] + delta * normal[d]), max(hi[d], hi[d] + delta * normal[d])
        blo, bhi = self.sim.box
        for d in range(3):
            lo[d] = max(lo[d], float(blo[d]))
            hi[d] = min(hi[d], float(bhi[d]))
        extend = 3.0 * self.maxrad + 2.0 * self.fix_distribution.max_r_bound()
        lo = [c - extend for c in lo]
        hi = [c + extend for c in hi]
        if any(hi[d] - lo[d] <= 0.0 for d in range(3)):
            return None, None
        return lo, hi

    def generate_random(self, rad):
        """A try: a point of the face, pushed back into the extrusion (FixInsertStream::generate_random)."""
        pos = self.face.random_point()
        u = self.random.uniform()
        if self.check_ol_flag:
            r = -1.0 * (u * self.extrude_length_max + rad + self.extrude_length_min)
        else:
            r = -1.0 * (u * (self.extrude_length_max - 2.0 * rad) + rad + self.extrude_length_min)
        normal = self.normalvec
        return [pos[d] + normal[d] * r for d in range(3)]

    def x_v_omega(self, ninsert_this):
        ninserted = nspheres = 0
        mass = 0.0
        omega = [0.0, 0.0, 0.0]
        ntry = 0
        maxtry = ninsert_this * self.maxattempt
        v_normal = self.v_normal
        if not self.check_ol_flag:
            for _ in range(ninsert_this):
                pti = self.pti_list[ninserted]
                rad = pti.r_bound
                while True:
                    pos = self.generate_random(rad)
                    ntry += 1
                    if not (ntry < maxtry and not self._in_subdomain(pos)):
                        break
                if ntry < maxtry:
                    nspheres += pti.set_x_v_omega(pos, v_normal, omega)
                    mass += pti.mass
                    ninserted += 1
            return ninserted, nspheres, mass
        while ntry < maxtry and ninserted < ninsert_this:
            pti = self.pti_list[ninserted]
            rad = pti.r_bound
            nins = 0
            while nins == 0 and ntry < maxtry:
                while True:
                    pos = self.generate_random(rad)
                    ntry += 1
                    if not (ntry < maxtry and (not self._in_subdomain(pos)
                                               or self.dist_subbox_borders(pos) < rad)):
                        break
                if ntry < maxtry:
                    nins = pti.check_near_set_x_v_omega(pos, v_normal, omega, self.near)
            if nins > 0:
                nspheres += nins
                mass += pti.mass
                ninserted += 1
        return ninserted, nspheres, mass

    def finalize_insertion(self, nspheres):
        """Each new atom's release row: where it starts, the step it was inserted and the step it
        reaches the face, the velocity it travels with and the velocities it takes there."""
        sim = self.sim
        a = sim.atoms
        self._fit_rows(a.n)
        step = sim.ntimestep
        dt = sim.dt
        normal, p_ref, v_normal = self.normalvec, self.p_ref, self.v_normal
        vn = _mag(v_normal)
        rows = self.release_rows
        for i in range(a.n - nspheres, a.n):
            x = (float(a.x[i, 0]), float(a.x[i, 1]), float(a.x[i, 2]))
            rel = (p_ref[0] - x[0], p_ref[1] - x[1], p_ref[2] - x[2])
            dist_normal = _dot(rel, normal)
            n_steps = int((dist_normal + TINY) / (vn * dt))
            rows[i, 0:3] = x
            rows[i, 3] = float(step)
            rows[i, 4] = float(step + n_steps)
            rows[i, 5:8] = v_normal
            v = [float(c) for c in self.v_insert]
            self.generate_random_velocity(v)
            rows[i, 8:11] = v
            rows[i, 11:14] = self.omega_insert
