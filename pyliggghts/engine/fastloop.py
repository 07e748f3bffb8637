"""The time loop in compiled code, between outputs.

A deck whose styles all bring a compiled part runs its steps inside one compiled function instead
of one Python call per fix per step (at 514 spheres a Python step costs as much as its physics).
Each style hands ``FastPlan`` its part (``compiled_part``): an integrator's group, an atom kernel
at a stage (stage_kernels.py: fix gravity, fix viscous, …), a primitive or mesh wall, a mesh
motion, a stress mesh, a mesh-force average, the multicontact corrections; a style with none says
why, and the deck takes the Python step (``Verlet.step``).  Both call the same kernels in the same
order, so they give the same numbers to the last bit (tests/test_fastloop.py).  What the compiled
step cannot take yet: a mesh in two mesh walls, atom kernels at stages other than post_force.

The compiled ``advance`` returns early when a step needs a neighbour rebuild (which reallocates
the list) or an atom went non-finite; Python rebuilds and calls ``advance`` again, which completes
that step from its forces (``resume``).  Each step records the mesh's total force and torque, so that
``fix ave/time`` can sample them afterwards as if it had run at every step.  Inside a call, the end
of one step and the start of the next are one pass over the atoms (``step_seam``).

Its arguments are bundles (tuples of arrays) of one kind each, unpacked in the kernels: the atoms,
the pair style, the atom kernels, the primitive walls, the mesh walls (a typed list of one bundle
per mesh wall, any number of them), the multicontact settings.  Their types do not depend on the
deck, so one compilation serves every deck.
"""

import math

import numpy as np
from numba import njit
from numba.typed import List

from .ghosts import forward, reverse
from .integrate import clear_forces, nve_sphere_final, nve_sphere_initial
from .models.granular_model import N_FLAGS, N_MAT
from .multicontact_lists import TO_MESH, TO_PRIMITIVE, multicontact_update, runaway_error
from .neighbor import max_displacement_exceeds, moved_or_grown
from .pair_contact import WORK_WIDTH, pair_gran_compute
from .post_force import OP_KERNEL, OP_MESH, OP_PRIMITIVE, by_atoms_until, post_force
from .release import no_release, release_end_of_step
from .stability import first_non_finite
from .stage_kernels import MESH_MOTION, POST_FORCE, kernel_table, settings_rows
from .step_seam import final_then_initial
from .threads import atom_chunks, thread_chunks
from .timer import PAIR, monotonic_seconds
from .trimesh import turn_geometry
from .wall_mesh import wall_mesh_compute

DONE, NEED_REBUILD, NON_FINITE, RUNAWAY, PRE_FORCE = 0, 1, 2, 3, 4
# how a call of ``advance`` starts: a new step, or the step the last call stopped in, after Python
# rebuilt the lists, or after Python ran that step's pre_force fixes (fix adapt)
FRESH, AFTER_REBUILD, AFTER_PRE_FORCE = 0, 1, 2



# the mesh bundle of one mesh wall (``FastRunner._mesh_slot``), by position
(M_ON, M_TURNING, M_MOVING, M_NODES, M_LAST, M_NODE_VEL, M_EV, M_EL, M_NORMAL, M_RBOUND, M_OBTUSE, M_EA, M_CA,
 M_FACE_OUT, M_FACE_ONLY, M_CP_PTR, M_CP_IDX, M_CAND_PTR, M_CAND_IDX, M_SWEEP, M_BIT, M_TYPE, M_FLAGS, M_MAT,
 M_CHAR_VEL, M_PARTNER, M_KEEP, M_USED, M_HIST, M_F_TRI, M_F_TOTAL, M_TORQUE_TOTAL, M_P_REF, M_STRESS,
 M_ADD) = range(35)


@njit(cache=True)
def _first_motion_of(slots, r):
    for q in range(r):
        if slots[q] == slots[r]:
            return False
    return True


# The mesh walls go to the loop as a typed list of their bundles, one type for any number of
# them, followed by one unused bundle: the slot that multicontact and the mesh-force record read
# when the deck has no mesh wall.  A tuple of bundles would make the count part of the loop's
# type (a compilation per count), and a tuple of a fixed number of slots cost every step for each
# slot, used or not, and numba's typing of the loop several seconds for each.
@njit(cache=True)
def mesh_list(first):
    """A typed list of mesh bundles that holds ``first``."""
    meshes = List()
    meshes.append(first)
    return meshes


@njit(cache=True)
def add_mesh(meshes, bundle):
    meshes.append(bundle)


@njit(cache=True)
def move_meshes(meshes, nslots, motions, dt):
    """initial_integrate of the mesh motions, in deck order: the first motion of a mesh zeroes its
    node velocities, and a mesh that turned gets its directions again after its last motion."""
    held, slots, kid, fp = motions
    table = held.table
    for r in range(slots.shape[0]):
        m = meshes[slots[r]]
        if _first_motion_of(slots, r):
            m[M_NODE_VEL][:, :, :] = 0.0
        table[kid[r]](m[M_NODES], m[M_NODE_VEL], m[M_P_REF], dt, fp[r])
    for s in range(nslots):
        m = meshes[s]
        if m[M_TURNING]:
            turn_geometry(m[M_NODES], m[M_EV], m[M_NORMAL], m[M_FACE_OUT], m[M_FACE_ONLY])


@njit(cache=True)
def first_half(atoms, nve_bits, dt, meshes, nslots, motions, chunks, integrate):
    """initial_integrate of the mesh motions and (with ``integrate``) of every integrator."""
    x, v, omega, f, torque, radius, rmass, atype, mask = atoms
    if integrate:
        for b in nve_bits:
            nve_sphere_initial(x, v, omega, f, torque, radius, rmass, mask, b, dt, 0.5 * dt, chunks)
    if motions[1].shape[0] > 0:
        move_meshes(meshes, nslots, motions, dt)


@njit(cache=True)
def mesh_wall(m, atoms, dt, close):
    """One mesh wall's forces (slot bundle ``m``); returns the atom whose slots overflowed, or -1."""
    x, v, omega, f, torque, radius, rmass, atype, mask = atoms
    return wall_mesh_compute(m[M_NODES], m[M_NODE_VEL], m[M_EV], m[M_EL], m[M_NORMAL], m[M_RBOUND], m[M_OBTUSE],
                             m[M_EA], m[M_CA], m[M_FACE_OUT], m[M_CP_PTR], m[M_CP_IDX], m[M_CAND_PTR],
                             m[M_CAND_IDX], m[M_SWEEP], x, v, omega, radius, rmass, atype, mask, m[M_BIT], f, torque,
                             m[M_PARTNER], m[M_KEEP], m[M_USED], m[M_HIST], m[M_FLAGS], m[M_MAT], m[M_CHAR_VEL],
                             m[M_TYPE], dt, True, m[M_F_TRI], m[M_F_TOTAL], m[M_TORQUE_TOTAL], m[M_P_REF], m[M_ADD],
                             close)


@njit(cache=True)
def mesh_contacts(meshes, nslots, n):
    """The mesh walls' contacts as multicontact_update reads them, a block per wall (slot order):
    one wall (or none) hands over its own arrays, several are copied into blocks padded to the
    widest wall, as the Python step stacks them; their corrections then go back by
    ``spread_corrections``."""
    if nslots <= 1:
        m = meshes[0]
        partner, hist, add = m[M_PARTNER], m[M_HIST], m[M_ADD]
        return (partner.reshape((1, partner.shape[0], partner.shape[1])),
                hist.reshape((1, hist.shape[0], hist.shape[1], hist.shape[2])),
                add.reshape((1, add.shape[0], add.shape[1])))
    ns = 1
    width = 1
    for s in range(nslots):
        ns = max(ns, meshes[s][M_PARTNER].shape[1])
        width = max(width, meshes[s][M_HIST].shape[2])
    partner = np.full((nslots, n, ns), -1, dtype=np.int64)
    hist = np.zeros((nslots, n, ns, width))
    for s in range(nslots):
        m = meshes[s]
        p, h = m[M_PARTNER], m[M_HIST]
        partner[s, :, : p.shape[1]] = p[:n]
        hist[s, :, : h.shape[1], : h.shape[2]] = h[:n]
    return partner, hist, np.zeros((nslots, n, ns))


@njit(cache=True)
def spread_corrections(meshes, nslots, m_add):
    """Each mesh wall's block of ``m_add`` back to the wall's own corrections."""
    for s in range(nslots):
        add = meshes[s][M_ADD]
        n = min(add.shape[0], m_add.shape[1])
        add[:n, :] = m_add[s, :n, : add.shape[1]]


@njit(cache=True, nogil=True)
def second_half(atoms, nve_bits, dt, chunks, pair, ops, kernels, walls, meshes, nslots, mc, reach_moved, clear,
                final, clock, ghosts):
    """pre_force (multicontact), force clear (with ``clear``), forces, post_force fixes in deck
    order, final_integrate (with ``final``).

    ``ghosts`` is (owned atoms, ghost owners, ghost shifts, then x, v, omega, radius, rmass, type,
    f and torque of the owned atoms and the ghosts: engine/ghosts.py), the atoms the pair style
    sees; without ghosts the atoms' own arrays.

    Returns (worst, owner) of the multicontact runaway check (-1: no correction computed).
    ``clock[PAIR]`` gets the seconds of the pair style's forces (LIGGGHTS' Pair time).
    With multicontact off the correction arrays have no rows and the kernels use the base law.
    """
    x, v, omega, f, torque, radius, rmass, atype, mask = atoms
    (has_pair, pi, pj, hist, pair_work, pair_cross, pair_touch, pair_span, pair_cut, pair_cut_age, pair_gap,
     pair_flags, pair_mat, char_vel, pair_close, pair_add) = pair
    mc_on, mc_walls, youngs_t, poisson_t, gamma, mpr = mc
    pw_kind, pw_axis, pw_param = walls[0], walls[1], walls[2]
    pw_hist, pw_add, wall_close = walls[8], walls[11], walls[12]
    worst = 0.0
    owner = -1
    nown, g_owner, g_shift, xe, ve, omegae, radiuse, rmasse, atypee, fe, torquee = ghosts
    if mc_on:
        # the ghosts at their owners' positions of this step, for the sums and then the forces
        forward(xe, ve, omegae, fe, torquee, nown, g_owner, g_shift)
        m_partner, m_hist, m_add = mesh_contacts(meshes, nslots, x.shape[0])
        worst, owner = multicontact_update(
            x, xe, g_owner, radius, atype, youngs_t, poisson_t, gamma, mpr, pair_close[0], pair_close[1], pi, pj, hist,
            pair_add, mc_walls, pw_kind, pw_axis, pw_param, pw_hist, pw_add, m_partner, m_hist, m_add, chunks)
        if nslots > 1:
            spread_corrections(meshes, nslots, m_add)
        if owner >= 0 and not worst < 1.0:
            return worst, owner
    ac = atom_chunks(chunks, x.shape[0])
    if clear:
        clear_forces(f, torque, ac)
    for s in range(nslots):
        m = meshes[s]
        if m[M_STRESS]:
            m[M_F_TRI][:, :] = 0.0
            m[M_F_TOTAL][:] = 0.0
            m[M_TORQUE_TOTAL][:] = 0.0
    if has_pair:
        # (np.bool_: a bare True would have numba compile the pair kernels once more, see pair_contact)
        started = monotonic_seconds()
        forward(xe, ve, omegae, fe, torquee, nown, g_owner, g_shift)
        pair_gran_compute(xe, ve, omegae, radiuse, rmasse, atypee, fe, torquee, pi, pj, hist,
                          pair_flags, pair_mat, char_vel, dt, np.bool_(True), pair_add, pair_close, pair_work,
                          pair_cross, pair_touch, pair_span, pair_cut, pair_cut_age, pair_gap, reach_moved, chunks)
        reverse(fe, torquee, nown, g_owner)
        clock[PAIR] += monotonic_seconds() - started
    k = 0
    while k < ops.shape[0]:
        if ops[k, 0] != OP_MESH:
            # atom kernels and primitive walls, as many as follow one another in the deck, in one region
            end = by_atoms_until(ops, k)
            post_force(ops[k:end], kernels, walls, atoms, dt, ac)
            k = end
            continue
        if mesh_wall(meshes[ops[k, 1]], atoms, dt, wall_close) >= 0:
            raise RuntimeError("mesh contact slots overflowed")
        k += 1
    if final:
        for b in nve_bits:
            nve_sphere_final(v, omega, f, torque, radius, rmass, mask, b, 0.5 * dt, ac)
    return worst, owner


@njit(cache=True)
def mesh_moved(nodes, last, dist):
    d2 = dist * dist
    for t in range(nodes.shape[0]):
        for k in range(3):
            dx = nodes[t, k, 0] - last[t, k, 0]
            dy = nodes[t, k, 1] - last[t, k, 1]
            dz = nodes[t, k, 2] - last[t, k, 2]
            if dx * dx + dy * dy + dz * dz > d2:
                return True
    return False


@njit(cache=True)
def any_mesh_moved(meshes, nslots, dist):
    for s in range(nslots):
        m = meshes[s]
        if m[M_MOVING] and mesh_moved(m[M_NODES], m[M_LAST], dist):
            return True
    return False


@njit(cache=True, nogil=True)
def advance(nsteps, resume, step, next_reneighbor, ago, neighbor, atoms, nve_bits, dt, chunks, pair, ops, kernels,
            walls, meshes, motions, mc, release, rec, rec_slot, rec0, runaway, clock, ghosts, pre_force_step):
    """Up to ``nsteps`` whole steps.  Returns (status, steps done, step, next_reneighbor, ago).

    ``neighbor`` is (xhold, rhold, skin, delay, every, check): ``rhold``, the radii at the build,
    has a row per atom only when radii change during the run (radvary), and the rebuild check then
    takes their change into account; ``motions`` the mesh motions (table of mesh
    motion kernels, slot, kernel id and settings per motion); the other bundles are those of
    ``second_half``.  ``rec`` gets the total force and torque of mesh slot ``rec_slot`` at every step.
    With NEED_REBUILD the last step stopped after its first half; Python rebuilds
    and calls again with ``resume`` AFTER_REBUILD, and the first step of that call starts at its forces.
    With PRE_FORCE step ``pre_force_step`` stopped before its pre_force stage (after a rebuild, if
    it needed one), where Python runs the fixes whose pre_force is Python's (fix adapt evaluates a
    variable); it calls again with AFTER_PRE_FORCE.
    With RUNAWAY the last step stopped in its pre_force; ``runaway`` holds (worst, owner).
    ``clock`` is the Timer's compiled part, ``ghosts`` the pair style's atoms (see ``second_half``).
    ``release`` (group bit, release rows) holds the atoms of a stream on their line until their
    release step, at the end of each step (release.py); it has no rows without a stream.
    """
    xhold, rhold, skin, delay, every, check = neighbor
    radvary = rhold.shape[0] > 0
    x, v, omega, f, torque, radius, rmass, atype, mask = atoms
    release_bit, release_rows = release
    # a stream's end of step comes between the integrators' two halves: no seam then
    holding = release_rows.shape[0] > 0
    recorded = meshes[rec_slot]
    nslots = len(meshes) - 1  # the mesh walls: all bundles but the unused last one
    triggersq = 0.25 * skin * skin
    ac = atom_chunks(chunks, x.shape[0])
    seam = False  # whether the last step's end already began this one (step_seam)
    moved = False
    # how far two atoms can have come closer since the list was built (pair_contact's skip of the
    # pairs that cannot touch): nothing yet on resuming after a rebuild, unknown otherwise (radii
    # that changed since the build are unknown too: the seam, which measures it, is off then)
    reach_moved = 0.0 if resume == AFTER_REBUILD else np.inf
    for k in range(nsteps):
        if k > 0 or resume == FRESH:
            step += 1
            first_half(atoms, nve_bits, dt, meshes, nslots, motions, ac, not seam)
            rebuild = False
            if step == next_reneighbor:
                rebuild = True
            else:
                ago += 1
                if ago >= delay and ago % every == 0:
                    if not check:
                        rebuild = True
                    elif seam:
                        rebuild = moved
                    elif radvary:
                        rebuild = moved_or_grown(x, xhold, radius, rhold, x.shape[0], triggersq)
                    else:
                        rebuild = max_displacement_exceeds(x, xhold, x.shape[0], triggersq, ac)
            if rebuild:
                return NEED_REBUILD, k, step, next_reneighbor, ago
            if not seam:
                reach_moved = np.inf
            # pre_force: a mesh that moved half the skin asks for a rebuild on the next step
            if nslots > 0 and any_mesh_moved(meshes, nslots, 0.5 * skin):
                if next_reneighbor < step or step + 1 < next_reneighbor:
                    next_reneighbor = step + 1
            python_pre_force = step == pre_force_step
        else:
            python_pre_force = resume == AFTER_REBUILD and step == pre_force_step
        if python_pre_force:
            return PRE_FORCE, k, step, next_reneighbor, ago
        # the step's end: its own passes before an output (or with several integrators, radii that
        # change, whose rebuild check is not the seam's, or a stream holding atoms), else one pass
        # with the next step's start
        own_end = k + 1 == nsteps or nve_bits.shape[0] != 1 or radvary or holding
        worst, owner = second_half(atoms, nve_bits, dt, chunks, pair, ops, kernels, walls, meshes, nslots, mc,
                                   reach_moved, not seam, own_end, clock, ghosts)
        if owner >= 0 and not worst < 1.0:
            runaway[0] = worst
            runaway[1] = owner
            return RUNAWAY, k, step, next_reneighbor, ago
        if holding:
            release_end_of_step(step, dt, x, v, omega, f, torque, mask, release_bit, release_rows)
        if rec.shape[1] > 0:
            for d in range(3):
                rec[rec0 + k, d] = recorded[M_F_TOTAL][d]
                rec[rec0 + k, 3 + d] = recorded[M_TORQUE_TOTAL][d]
        if own_end:
            if first_non_finite(x, v, f, ac) >= 0:
                return NON_FINITE, k + 1, step, next_reneighbor, ago
        else:
            bad, far = final_then_initial(x, v, omega, f, torque, radius, rmass, mask, nve_bits[0], dt, xhold, check,
                                          ac)
            if bad >= 0:
                return NON_FINITE, k + 1, step, next_reneighbor, ago
            moved = far > triggersq
            reach_moved = 2.0 * math.sqrt(far)
            seam = True
    return DONE, nsteps, step, next_reneighbor, ago


# ---- the Python side: which decks qualify, and the chunked run ------------------------------------

def _stack(arrays, shape_tail, dtype=np.float64):
    if not arrays:
        return np.zeros((0,) + shape_tail, dtype=dtype)
    return np.ascontiguousarray(np.stack(arrays)).astype(dtype, copy=False)


class FastPlan:
    """The deck's compiled step, gathered from the styles themselves: the pair style and every fix
    hand the plan their part (``compiled_part``), or say why they have none and the deck takes the
    Python step (``reason``).  The plan knows kinds of parts, never style names."""

    def __init__(self, sim):
        self.sim = sim
        self.reason = None
        self.nve_bits = []
        self.ops = []  # post_force rows (kind, index), in deck order
        self.kernel_rows = []  # (kernel, integer settings, float settings)
        self.walls = []  # primitive wall fixes, in op order
        self.mesh_walls = []  # (fix wall/gran, MeshContacts), one per slot
        self.motions = []  # (fix mesh/surface, mesh motion kernel, settings), in deck order
        self.stress_fixes = []
        self.ave_fixes = []
        self.python_pre_force = []  # fixes whose pre_force the loop hands back to Python for
        self.multicontact = None  # the fix whose corrections the loop computes
        self.stress = None  # the stress mesh fix ave/time averages
        self.release = None  # the fix whose atoms the loop holds on their line (release.py)
        self.step_end_calls = []  # (fix, every): end_of_step in Python after every every-th step
        for fix in sim.fixes:
            self.reason = fix.compiled_part(self)
            if self.reason is not None:
                return
        self.reason = self._check_meshes() or self._check_ave_time()

    # what the styles call --------------------------------------------------------------------------
    def add_integrator(self, groupbit):
        self.nve_bits.append(groupbit)

    def add_atom_kernel(self, stage, kernel, ip, fp):
        if stage != POST_FORCE:
            return f"an atom kernel at {stage}"
        self.ops.append((OP_KERNEL, len(self.kernel_rows)))
        self.kernel_rows.append((kernel, tuple(ip), tuple(fp)))
        return None

    def add_python_pre_force(self, fix):
        """A fix whose pre_force stage runs in Python, at the steps ``fix.next_pre_force(step)``
        names (the first such step from ``step`` on): the loop stops there, before the step's
        forces, and goes on after it."""
        if self.multicontact is not None:
            # the loop computes the corrections after Python's part, LIGGGHTS in deck order
            return "a fix with a Python pre_force after the multicontact fix"
        self.python_pre_force.append(fix)
        return None

    def add_primitive_wall(self, fix):
        self.ops.append((OP_PRIMITIVE, len(self.walls)))
        self.walls.append(fix)

    def add_mesh_walls(self, fix):
        for c in fix.contacts:
            if any(c.mesh is other.mesh for _, other in self.mesh_walls):
                return "a mesh in two mesh walls"
            self.ops.append((OP_MESH, len(self.mesh_walls)))
            self.mesh_walls.append((fix, c))
        return None

    def add_mesh_motion(self, fix_mesh, kernel, settings):
        self.motions.append((fix_mesh, kernel, settings))
        return None

    def add_stress_mesh(self, fix):
        self.stress_fixes.append(fix)

    def add_mesh_force_average(self, fix):
        self.ave_fixes.append(fix)

    def set_release(self, fix):
        """A stream's end of step, at the end of every step (the fix's ``release_part()``)."""
        if self.release is not None:
            return "more than one stream of atoms to release"
        if self.step_end_calls:
            return "a fix acting at the end of the step before a stream's release"
        self.release = fix
        return None

    def add_step_end_call(self, fix, every):
        """A fix whose end_of_step acts every ``every`` steps only and whose work needs no
        kernel: the loop stops after each such step and Python calls the fix's end_of_step."""
        self.step_end_calls.append((fix, every))
        return None

    def set_multicontact(self, fix):
        if self.multicontact is not None or self.sim.pair is None:
            return "more than one multicontact fix"
        self.multicontact = fix
        return None

    # the checks across parts -----------------------------------------------------------------------
    def slot_of(self, mesh):
        """The mesh-wall slot of a mesh, or None when no mesh wall has it."""
        return next((k for k, (_, c) in enumerate(self.mesh_walls) if c.mesh is mesh), None)

    def _check_meshes(self):
        if any(self.slot_of(fm.mesh) is None for fm, _, _ in self.motions):
            return "moving mesh without a wall"
        # a stress mesh no wall touches keeps zero force: nothing to compute for it
        self.stress_fixes = [sf for sf in self.stress_fixes if self.slot_of(sf.mesh) is not None]
        return None

    def _check_ave_time(self):
        stress = {sf.id: sf for sf in self.stress_fixes}
        for av in self.ave_fixes:
            for which, ident, index in zip(av.which, av.ids, av.argindex, strict=True):
                if (av.mode != "scalar" or which != "f" or ident not in stress or not 1 <= index <= 6
                        or (self.stress is not None and ident != self.stress.id)):
                    return "fix ave/time of values other than the force of one stress mesh"
                self.stress = stress[ident]
        return None

    @property
    def ok(self):
        return self.reason is None


class FastRunner:
    def __init__(self, sim, integrator, plan):
        self.sim = sim
        self.integ = integrator
        self.plan = plan
        self._hist_block = None
        p = plan
        self.nve_bits = np.array(p.nve_bits, dtype=np.int64)
        self.ops = np.array(p.ops, dtype=np.int64).reshape(-1, 2)
        table, ids = kernel_table()
        rows = p.kernel_rows
        self.kernels = (table, np.array([ids[k] for k, _, _ in rows], dtype=np.int64),
                        settings_rows([ip for _, ip, _ in rows], np.int64),
                        settings_rows([fp for _, _, fp in rows], np.float64))
        w = p.walls
        nt = sim.ntypes + 1
        self.wall_arrays = (
            np.array([f.primitive[0] for f in w], dtype=np.int64),
            np.array([f.primitive[1] for f in w], dtype=np.int64),
            np.array([np.pad(f.primitive[2], (0, 3 - len(f.primitive[2]))) for f in w]).reshape(-1, 3),
            np.array([f.wall_type for f in w], dtype=np.int64),
            np.array([f.groupbit for f in w], dtype=np.int64),
            _stack([f.flags for f in w], (N_FLAGS,), np.int64),
            _stack([f.mat for f in w], (N_MAT, nt, nt)),
            np.array([f.char_vel for f in w], dtype=np.float64),
        )
        pair = sim.pair
        self.has_pair = pair is not None
        self.pair_flags = pair.flags if pair is not None else np.zeros(N_FLAGS, np.int64)
        self.pair_mat = pair.mat if pair is not None else np.zeros((N_MAT, nt, nt))
        self.char_vel = pair.char_vel if pair is not None else 0.0
        self.rec_width = 6 if p.ave_fixes else 0
        reach = sim.contact_reach()
        self.pair_close = np.array(reach[:2])
        self.wall_close = np.array(reach[2:])
        mc = p.multicontact
        self.mc_on = mc is not None
        mc_walls = np.array([(TO_PRIMITIVE, w) if kind == OP_PRIMITIVE else (TO_MESH, w)
                             for kind, w in p.ops if kind != OP_KERNEL], dtype=np.int64).reshape(-1, 2)
        self.mc = (self.mc_on, mc_walls) + ((mc.youngs, mc.poisson, mc.gamma, mc.mpr) if mc is not None else
                                             (np.zeros(nt), np.zeros(nt), 0.0, 0.0))

        motion_table, motion_ids = kernel_table(MESH_MOTION)
        self.motions = (motion_table,
                        np.array([p.slot_of(fm.mesh) for fm, _, _ in p.motions], dtype=np.int64),
                        np.array([motion_ids[k] for _, k, _ in p.motions], dtype=np.int64),
                        settings_rows([st for _, _, st in p.motions], np.float64))
        self.rec_slot = p.slot_of(p.stress.mesh) if p.stress is not None else 0
        self._empty_slot = self._unused_slot(nt)

    @staticmethod
    def _unused_slot(nt):
        """The bundle of a slot no mesh wall takes: the types of a real one, no rows."""
        z3 = np.zeros((0, 3, 3))
        zb = np.zeros((0, 3), dtype=np.bool_)
        zi = np.zeros(0, np.int64)
        return (False, False, False, z3, z3, z3, z3, np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0), zi, zb, zb,
                z3, np.zeros(0, np.bool_), np.zeros(1, np.int64), zi, np.zeros(1, np.int64), zi, zi, 0, 1,
                np.zeros(N_FLAGS, np.int64), np.zeros((N_MAT, nt, nt)), 0.0, np.zeros((0, 1), np.int64),
                np.zeros((0, 1), np.bool_), zi, np.zeros((0, 1, 1)), np.zeros((0, 3)), np.zeros(3), np.zeros(3),
                np.zeros(3), False, np.zeros((0, 0)))

    def _mesh_slot(self, fix, c):
        """The bundle of one mesh wall's slot (positions M_* of fastloop)."""
        m = c.mesh
        stress = any(sf.mesh is m for sf in self.plan.stress_fixes)
        return (True, bool(m.turning), bool(m.moving), m.nodes, m.nodes_last_rebuild, m.node_velocity, m.edge_vec,
                m.edge_len, m.normal, m.rbound, m.obtuse, m.edge_active, m.corner_active, m.face_out, m.face_only,
                m.coplanar_ptr, m.coplanar_idx, c.cand_ptr, c.cand_idx, c.sweep, int(fix.groupbit),
                int(c.fix_mesh.atom_type_wall), fix.flags, fix.mat, float(fix.char_vel), c.partner, c.keep, c.used,
                c.hist, m.f_tri, m.f_total, m.torque_total, c.fix_mesh.reference_point, stress, c.radius_add)

    def _meshes(self):
        """The mesh bundles of ``advance``: every mesh wall's, then the unused one."""
        meshes = None
        for fix, c in self.plan.mesh_walls:
            bundle = self._mesh_slot(fix, c)
            if meshes is None:
                meshes = mesh_list(bundle)
            else:
                add_mesh(meshes, bundle)
        if meshes is None:
            return mesh_list(self._empty_slot)
        add_mesh(meshes, self._empty_slot)
        return meshes

    def _pair(self):
        """The pair bundle of ``second_half``: the pair style's current list and its law."""
        pair = self.sim.pair
        if pair is None:
            lst = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 1)), np.zeros((0, WORK_WIDTH)),
                   np.zeros(0, np.int64), np.zeros(0, np.uint8), 0, np.zeros((2, 1), np.int64),
                   np.zeros(1, np.int64), np.zeros(0))
            add = np.zeros((0, 2))
        else:
            s = pair.list
            lst = (s.pi, s.pj, s.hist, s.work, s.cross, s.touch, s.span, s.cut, s.cut_age, s.gap)
            add = pair.radius_add
        return (self.has_pair, *lst, self.pair_flags, self.pair_mat, self.char_vel, self.pair_close, add)

    def _walls(self, pw_hist, pw_add):
        """The primitive-wall bundle of ``post_force``."""
        return (*self.wall_arrays, pw_hist, *self._pw_near(), pw_add, self.wall_close)

    def _pw_add(self):
        n = self.sim.atoms.n
        return _stack([f.radius_add[:n] for f in self.plan.walls], (n if self.mc_on else 0,))

    def _pw_near(self):
        """Each primitive wall's near atoms (refreshed at rebuilds) as (offsets, indices)."""
        near = [f.near for f in self.plan.walls]
        ptr = np.zeros(len(near) + 1, dtype=np.int64)
        ptr[1:] = np.cumsum([len(a) for a in near])
        return ptr, (np.concatenate(near).astype(np.int64) if near else np.zeros(0, np.int64))

    def _pw_hist(self):
        """The primitive walls' history rows, one (n, width) block per wall, zero-padded.  A wall
        whose rows fit its block keeps them there (its ``hist`` becomes a view of it), so the
        block is made again only after a wall replaced its rows (atoms added or removed)."""
        w = self.plan.walls
        n = self.sim.atoms.n
        block = self._hist_block
        if block is not None and block.shape[1] == n and all(f.hist.base is block for f in w):
            return block
        width = max((f.hist.shape[1] for f in w), default=1)
        block = np.zeros((len(w), n, width))
        for k, f in enumerate(w):
            block[k, :, : f.hist.shape[1]] = f.hist[:n]
            if f.hist.shape == (n, width):
                f.hist = block[k]
        self._hist_block = block
        return block

    def _pre_force_step(self, resume):
        """The next step whose pre_force is Python's (-1: none): from the step the call starts
        with (the current one, when a rebuild stopped it before its pre_force)."""
        first = self.sim.ntimestep + (0 if resume == AFTER_REBUILD else 1)
        steps = [s for s in (f.next_pre_force(first) for f in self.plan.python_pre_force) if s >= 0]
        return min(steps) if steps else -1

    def _release(self):
        fix = self.plan.release
        return no_release() if fix is None else fix.release_part()

    def _advance(self, nsteps, resume, rec, k0, pw_hist, pw_add, runaway):
        sim, integ = self.sim, self.integ
        a = sim.atoms
        return advance(
            nsteps, resume, sim.ntimestep, sim.next_reneighbor, integ.ago,
            (integ.xhold, integ.rhold, sim.neighbor_skin, sim.neigh_delay, sim.neigh_every, sim.neigh_check),
            (a.x, a.v, a.omega, a.f, a.torque, a.radius, a.rmass, a.type, a.mask), self.nve_bits, sim.dt,
            thread_chunks(), self._pair(), self.ops, self.kernels, self._walls(pw_hist, pw_add),
            self._meshes(), self.motions, self.mc, self._release(), rec, self.rec_slot, k0, runaway,
            integ.timer.compiled, self._ghosts(), self._pre_force_step(resume))

    def _ghosts(self):
        """The ghost bundle of ``second_half``: the images of the last rebuild (engine/ghosts.py)."""
        sim = self.sim
        g = sim.ghosts
        names = ("x", "v", "omega", "radius", "rmass", "type", "f", "torque")
        if g.count:
            return (g.n, g.owner, g.shift, *(g.extended(sim, name) for name in names))
        a = sim.atoms
        return (a.n, g.owner[:0], g.shift[:0], *(getattr(a, name) for name in names))

    def load(self):
        """Call the compiled loop for no step, so that numba loads it from its cache (a few tenths
        of a second on the first run of a process) before the run's loop time starts."""
        self._advance(0, FRESH, np.zeros((0, self.rec_width)), 0, self._pw_hist(), self._pw_add(), np.zeros(2))

    def run(self, nsteps, next_output):
        """Run ``nsteps`` steps, returning to Python at each step ``next_output()`` names."""
        sim, integ = self.sim, self.integ
        writer = getattr(sim, "writer", None)
        done = 0
        while done < nsteps:
            target = min(nsteps - done, max(next_output() - sim.ntimestep, 1), self._next_call() - sim.ntimestep)
            rec = np.zeros((target, self.rec_width))
            pw_hist = self._pw_hist()
            pw_add = self._pw_add()
            runaway = np.zeros(2)
            k0 = 0
            step0 = sim.ntimestep
            resume = FRESH
            while k0 < target:
                if writer is not None:
                    writer.release()
                status, k, step, nre, ago = self._advance(target - k0, resume, rec, k0, pw_hist, pw_add, runaway)
                if writer is not None:
                    writer.hold()
                sim.ntimestep, sim.next_reneighbor, integ.ago = step, nre, ago
                k0 += k
                if status == RUNAWAY:
                    self._store_wall_hist(pw_hist, pw_add)
                    self._replay(rec[:k0], step0)
                    runaway_error(sim, runaway[0], int(runaway[1]))
                if status == NON_FINITE:
                    self._store_wall_hist(pw_hist, pw_add)
                    self._replay(rec[:k0], step0)
                    sim.stability_check(integ)
                if status == DONE:
                    break
                if status == PRE_FORCE:
                    # the step stopped before its pre_force stage: Python's part of it, in deck order
                    for fix in self.plan.python_pre_force:
                        fix.pre_force()
                    resume = AFTER_PRE_FORCE
                    continue
                # the step stopped before its forces: rebuild; the next call finishes it
                self._store_wall_hist(pw_hist, pw_add)
                if sim.neigh_check and step != nre:
                    integ.count_dangerous()  # the displacement check asked for it
                integ.rebuild_neighbors()
                pw_hist = self._pw_hist()
                pw_add = self._pw_add()
                resume = AFTER_REBUILD
            self._store_wall_hist(pw_hist, pw_add)
            self._replay(rec[:k0], step0)
            done += k0
            for sf in self.plan.stress_fixes:
                sf.updated = True
            for fix, every in self.plan.step_end_calls:
                if sim.ntimestep % every == 0:
                    fix.end_of_step()
            yield sim.ntimestep

    def _next_call(self):
        """The next step after which a fix's end_of_step runs in Python (``add_step_end_call``)."""
        step = self.sim.ntimestep
        return min(((step // every + 1) * every for _, every in self.plan.step_end_calls), default=step + (1 << 62))

    def _store_wall_hist(self, pw_hist, pw_add):
        for k, fix in enumerate(self.plan.walls):
            if fix.hist.base is not pw_hist:
                fix.hist[: pw_hist.shape[1]] = pw_hist[k][:, : fix.hist.shape[1]]
            if self.mc_on:
                fix.radius_add[: pw_add.shape[1]] = pw_add[k]

    def _replay(self, rec, step0):
        """fix ave/time samples the recorded mesh totals as if it had run at every step (its
        values are f_ of the stress mesh, 1-3 force and 4-6 torque: columns of ``rec``)."""
        if not self.plan.ave_fixes or rec.shape[0] == 0:
            return
        for av in self.plan.ave_fixes:
            av.end_of_steps(step0 + 1, rec[:, [index - 1 for index in av.argindex]])
