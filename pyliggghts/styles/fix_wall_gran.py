"""fix wall/gran: granular walls, either analytic (``primitive``) or triangle meshes (``mesh``),
with the same contact models as ``pair_style gran``."""

import numpy as np

from ..deck.signature import ID, Chain, Choice, Float, Int, Keyword, Messages, Signature
from ..engine import materials
from ..engine.models.granular_args import MODELS, SETTINGS_HELP, apply_settings, chosen_model, settings_of
from ..engine.threads import chunks_for_atoms, thread_chunks
from ..engine.wall_mesh import mesh_candidates, sweep_atoms, wall_mesh_compute
from ..engine.wall_primitive import CYLINDER, MC_SHEAR, PLANE, near_atoms, wall_primitive_compute
from ..registry import style
from .base import Fix

# primitive wall styles: name -> (kind, axis, number of parameters)
PRIMITIVES = {
    "xplane": (PLANE, 0, 1),
    "yplane": (PLANE, 1, 1),
    "zplane": (PLANE, 2, 1),
    "xcylinder": (CYLINDER, 0, 3),
    "ycylinder": (CYLINDER, 1, 3),
    "zcylinder": (CYLINDER, 2, 3),
}

_EMPTY1 = np.zeros(0)
_EMPTY2 = np.zeros((0, 0))


class MeshContacts:
    """Per-atom contact slots of one mesh wall (triangle index, mark, history)."""

    def __init__(self, fix_mesh, dnum, natoms, nslot=4):
        self.fix_mesh = fix_mesh
        self.mesh = fix_mesh.mesh
        self.dnum = max(dnum, 1)
        self.partner = -np.ones((natoms, nslot), dtype=np.int64)
        self.keep = np.zeros((natoms, nslot), dtype=np.bool_)
        self.used = np.zeros(natoms, dtype=np.int64)  # one past each atom's last slot in use
        self.hist = np.zeros((natoms, nslot, self.dnum))
        self.cand_ptr = np.zeros(self.mesh.ntri + 1, dtype=np.int64)
        self.cand_idx = np.zeros(0, dtype=np.int64)
        # the atoms whose slots a step marks and frees: the candidates and any atom still holding a
        # slot from before the last rebuild (every other atom has none)
        self.sweep = np.zeros(0, dtype=np.int64)
        # surface multicontact: per-slot radius corrections, empty when the model is off
        self.radius_add = _EMPTY2

    def grow_slots(self):
        n, s = self.partner.shape
        self.partner = np.concatenate([self.partner, -np.ones((n, s), dtype=np.int64)], axis=1)
        self.keep = np.concatenate([self.keep, np.zeros((n, s), dtype=np.bool_)], axis=1)
        self.hist = np.concatenate([self.hist, np.zeros((n, s, self.dnum))], axis=1)
        if self.radius_add.shape[0]:
            self.radius_add = np.concatenate([self.radius_add, np.zeros((n, s))], axis=1)

    def resize_atoms(self, keep_rows):
        """Follow an atom removal (``keep_rows`` boolean) or an append (longer state)."""
        self.partner = self.partner[keep_rows]
        self.used = self.used[keep_rows]
        self.sweep = np.arange(len(self.partner), dtype=np.int64)
        self.keep = self.keep[keep_rows]
        self.hist = self.hist[keep_rows]
        if self.radius_add.shape[0]:
            self.radius_add = self.radius_add[keep_rows]

    def ensure_atoms(self, n):
        extra = n - self.partner.shape[0]
        if extra > 0:
            s = self.partner.shape[1]
            self.partner = np.concatenate([self.partner, -np.ones((extra, s), dtype=np.int64)])
            self.keep = np.concatenate([self.keep, np.zeros((extra, s), dtype=np.bool_)])
            self.used = np.concatenate([self.used, np.zeros(extra, dtype=np.int64)])
            self.hist = np.concatenate([self.hist, np.zeros((extra, s, self.dnum))])

    def set_width(self, dnum, multicontact):
        """History values per slot, and whether the slots carry multicontact corrections."""
        if dnum != self.dnum:
            n, s = self.partner.shape
            self.dnum = dnum
            self.hist = np.zeros((n, s, dnum))
        n, s = self.partner.shape
        self.radius_add = np.zeros((n, s)) if multicontact else _EMPTY2


def _primitive(params, tail):
    """``primitive type T style a [b c]``: as many parameters as the style has."""
    if params.mesh:
        return "'mesh' and 'primitive' are incompatible, choose either of them"
    nparam = PRIMITIVES[tail[2]][2] if len(tail) > 2 and tail[2] in PRIMITIVES else 0
    return ((Choice("type", message="expecting keyword 'type'").when_missing("expecting keyword 'type'"),
             Int().when_missing("not enough arguments"),
             Choice(*PRIMITIVES, message="unknown primitive wall style").when_missing(_FEW_PRIMITIVE))
            + tuple(Float().when_missing(_FEW_PRIMITIVE) for _ in range(nparam)))


def _meshes(params, tail):
    if not params.n_meshes:
        return "have to define 'n_meshes' before 'meshes'"
    if len(tail) < params.n_meshes:
        return "not enough arguments"
    return tuple(ID() for _ in range(params.n_meshes))


_FEW_PRIMITIVE = "not enough arguments for primitive wall"
# the wall's own keywords, read after the sub-models; the first other word starts the settings
WALL = Signature("fix wall/gran", messages=Messages(missing="not enough arguments"), keywords=(
    Keyword("primitive", _primitive, meta=("type", "T", "style", "args"),
            doc="an analytic wall: " + ", ".join(f"{name} ({n} value{'s' if n > 1 else ''})"
                                                for name, (_, _, n) in PRIMITIVES.items())),
    Keyword("mesh", (), doc="the wall is the meshes of 'meshes'"),
    Keyword("n_meshes", Int(gt=0, message="'n_meshes' > 0 required"), default=0, meta=("N",),
            requires=("mesh", "have to use keyword 'mesh' before using 'n_meshes'"),
            doc="how many meshes follow 'meshes'"),
    Keyword("meshes", _meshes, repeat="list", meta=("ID1", "..."), doc="the fix mesh/surface IDs",
            requires=("mesh", "have to use keyword 'mesh' before using 'meshes'")),
), refused=("shear", "store_force", "store_force_contact", "store_force_contact_every",
            "store_force_contact_stress", "contact_area", "temperature", "track_energy",
            "allow_special_domain_periodic"))


def _wall_after_models(params, error):
    chosen_model(params, error)
    return WALL


SIGNATURE = Chain("fix wall/gran", (MODELS, _wall_after_models, lambda params, error: settings_of(params.model)),
                  syntax="fix ID group-ID wall/gran model M [tangential T] [cohesion C] [rolling_friction R] "
                         "[surface S] primitive type T style args | mesh n_meshes N meshes ID1 ... "
                         "[setting on|off ...]", later=SETTINGS_HELP, shown=(MODELS, WALL))


@style("fix", "wall/gran")
class FixWallGran(Fix):
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        params = self.params
        self.model = params.model
        self.primitive = None
        if params.primitive is not None:
            _, self.wall_type, name, *values = params.primitive
            if self.wall_type < 1 or self.wall_type > sim.ntypes:
                raise self.fix_error("1 <= type <= max type as defined in create_box'")
            kind, axis, _ = PRIMITIVES[name]
            self.primitive = (kind, axis, np.array(values, dtype=float), name)
        self.meshes = [self._mesh_fix(ident) for group in params.meshes for ident in group]
        apply_settings(params, self.model, self.fix_error)
        if params.primitive is None and not params.mesh:
            raise self.fix_error("Need to use define style 'mesh' or 'primitive'")
        if params.mesh and not self.meshes:
            raise self.fix_error("have to define 'n_meshes' and 'meshes'")
        self.contacts = [MeshContacts(fm, self.model.history_values, sim.atoms.n) for fm in self.meshes]
        self.hist = np.zeros((sim.atoms.n, max(self.model.history_values, 1)))
        # surface multicontact: per-atom radius corrections for a primitive wall
        self.radius_add = _EMPTY1
        self.close = np.zeros(2)
        self.near = np.zeros(0, dtype=np.int64)  # atoms within reach, refreshed at each rebuild

    def _mesh_fix(self, ident):
        fm = self.sim.find_fix(ident)
        if fm is None:
            raise self.fix_error("could not find fix mesh id you provided")
        if not fm.style_name.startswith("mesh/surface"):
            raise self.fix_error("the fix belonging to the id you provided is not of type mesh")
        return fm

    # --- run --------------------------------------------------------------------------------------
    def init(self):
        sim = self.sim
        # the wall's own model and its parameters, whatever the pair style's are
        self.mat, self.char_vel = materials.mix(sim, self.model)
        self.flags = self.model.flags()
        n = sim.atoms.n
        self.multicontact = sim.active_multicontact() if self.model.surface == "multicontact" else None
        if self.model.surface == "multicontact" and not sim.fixes_of_style("multicontact/halfspace"):
            raise self.cmd.error("No suitable multicontact fix found.")
        width = max(self.model.history_values, 1) + (MC_SHEAR if self.multicontact else 0)
        if self.hist.shape[1] != width:
            self.hist = np.zeros((n, width))
        if self.hist.shape[0] < n:
            self.hist = np.concatenate([self.hist, np.zeros((n - self.hist.shape[0], self.hist.shape[1]))])
        self.radius_add = np.zeros(n) if self.multicontact else _EMPTY1
        self.close = np.array(sim.contact_reach()[2:])
        for c in self.contacts:
            c.ensure_atoms(n)
            c.set_width(width, self.multicontact is not None)

    def _near_atoms(self):
        """The atoms this wall can reach before the next rebuild (``wall_primitive.near_atoms``):
        all of them where no bound holds, i.e. without the displacement check of the neighbour
        list, or with multicontact corrections, which may enlarge an atom by up to its radius."""
        sim = self.sim
        a = sim.atoms
        if not sim.neigh_check or self.radius_add.shape[0]:
            return np.arange(a.n, dtype=np.int64)
        kind, axis, params, _ = self.primitive
        return near_atoms(kind, axis, params, a.x, a.radius, a.n, self.close, sim.neighbor_skin, self.hist,
                          chunks_for_atoms(a.n))

    def atoms_removed(self, keep):
        self.hist = self.hist[keep]
        if self.radius_add.shape[0]:
            self.radius_add = self.radius_add[keep]
        for c in self.contacts:
            c.resize_atoms(keep)

    def atoms_added(self, n_before):
        """Atoms appended (an insertion): no history, no corrections, no mesh contacts yet."""
        n = self.sim.atoms.n
        extra = n - self.hist.shape[0]
        if extra > 0:
            self.hist = np.concatenate([self.hist, np.zeros((extra, self.hist.shape[1]))])
        if self.radius_add.shape[0] and self.radius_add.shape[0] < n:
            self.radius_add = np.concatenate([self.radius_add, np.zeros(n - self.radius_add.shape[0])])
        for c in self.contacts:
            c.ensure_atoms(n)
            if c.radius_add.shape[0] and c.radius_add.shape[0] < n:
                extra = n - c.radius_add.shape[0]
                c.radius_add = np.concatenate([c.radius_add, np.zeros((extra, c.radius_add.shape[1]))])

    def pre_neighbor(self):
        a = self.sim.atoms
        if self.primitive is not None:
            self.near = self._near_atoms()
        for c in self.contacts:
            m = c.mesh
            face_out = m.face_out if not m.turning else np.zeros_like(m.face_out)
            c.cand_ptr, c.cand_idx = mesh_candidates(m.nodes, m.edge_vec, m.edge_len, m.normal, m.rbound,
                                                     m.obtuse, face_out, a.x, a.radius, a.n,
                                                     self.sim.neighbor_skin, self.close)
            m.nodes_last_rebuild = m.nodes.copy()
            c.sweep, most = sweep_atoms(c.cand_idx, c.used, a.n)
            # an atom can touch at most the triangles it is a candidate of: size the slots for that
            while c.partner.shape[1] < 2 * most:  # stale slots free only at step end
                c.grow_slots()

    def compiled_part(self, plan):
        if self.primitive is not None:
            plan.add_primitive_wall(self)
        return plan.add_mesh_walls(self) if self.contacts else None

    def setup(self):
        self.pre_neighbor()
        self.post_force()

    def post_force(self):
        sim = self.sim
        a = sim.atoms
        update = not sim.setupflag
        if self.primitive is not None:
            kind, axis, params, _ = self.primitive
            wall_primitive_compute(kind, axis, params, a.x, a.v, a.omega, a.radius, a.rmass, a.type,
                                   a.mask, self.groupbit, a.f, a.torque, self.hist, self.flags, self.mat,
                                   self.char_vel, self.wall_type, sim.dt, update, self.radius_add,
                                   self.close, self.near, thread_chunks())
        for c in self.contacts:
            m = c.mesh
            wall_type = c.fix_mesh.atom_type_wall
            if wall_type > sim.ntypes:
                raise self.cmd.error(f"Fix mesh/surface (id {c.fix_mesh.id}): type {wall_type} is larger "
                                     f"than the number of atom types")
            bad = wall_mesh_compute(m.nodes, m.node_velocity, m.edge_vec, m.edge_len, m.normal, m.rbound,
                                    m.obtuse, m.edge_active, m.corner_active, m.face_out, m.coplanar_ptr,
                                    m.coplanar_idx, c.cand_ptr, c.cand_idx, c.sweep, a.x, a.v, a.omega, a.radius,
                                    a.rmass, a.type, a.mask, self.groupbit, a.f, a.torque, c.partner,
                                    c.keep, c.used, c.hist, self.flags, self.mat, self.char_vel, wall_type,
                                    sim.dt, update, m.f_tri, m.f_total, m.torque_total,
                                    c.fix_mesh.reference_point, c.radius_add, self.close)
            if bad >= 0:
                raise RuntimeError(f"mesh contact slots of atom {bad} overflowed")
