"""What a restart file holds, and how it is put back (docs/restart.md).

A restart file holds what LIGGGHTS' holds (units, atom style, box and boundaries, groups, the
atoms with every per-atom value, the step) and the state of the styles that keep any: the pair
style's contact history (keyed by the two atoms' tags), each ``fix wall/gran``'s per-atom and
per-triangle contact history, each mesh's current nodes, node velocities and stress sums.  The
styles themselves (pair_style, fixes, dumps, thermo) are declared again by the deck that reads
it, as in LIGGGHTS; a fix of the same ID and style takes its state back when it is declared.

**Exact continuation.**  LIGGGHTS' run set-up computes the forces again from the full-step
velocities, so that a restarted run of a granular deck drifts away from the run that went on
(its read_restart page says so).  A file written at the end of a step of a run (``restart N``,
a stop by signal, or ``write_restart`` right after a run, nothing changed since) also holds that
step's forces and torques, the neighbour lists as they were last built (the pair list, each
wall's near atoms and mesh candidates, the positions they were built at and the steps since) and
each mesh's stress sums.  The first run after ``read_restart`` then takes them as they are instead
of setting up afresh, when nothing that they depend on changed in between: the atoms (positions,
velocities, angular velocities, radii, masses, types, tags, groups), the neighbour skin, the
pair style's history width and reach, and the same ``fix wall/gran`` and mesh fixes (IDs, styles,
meshes).  That run is then the same, to the last bit, as the run that wrote the file had it
gone on.  Otherwise the run is set up as LIGGGHTS does (neighbour lists built again, the contact
history carried over by tags, forces computed again), and pyliggghts says why.
"""

import zlib

import numpy as np

from .. import __version__
from ..engine.state import FIELDS, AtomState
from ..errors import DeckError
from . import restart_file

WALL = "wall/gran"
MESH_STYLES = ("mesh/surface", "mesh/surface/stress")
MESH_ARRAYS = ("nodes", "node_velocity", "edge_vec", "edge_len", "normal", "rbound", "obtuse", "area",
               "face_out", "nodes_last_rebuild", "f_tri", "f_total", "torque_total")
# a mesh's arrays a step changes at its end (stress sums, node velocities): put back after set-up
MESH_STEP_END = ("node_velocity", "f_tri", "f_total", "torque_total")
CONTACT_HISTORY = ("partner", "keep", "used", "hist")
CONTACT_LISTS = ("cand_ptr", "cand_idx", "sweep", "radius_add")
PAIR_HISTORY = ("keys", "order", "hist")
PAIR_LISTS = ("pi", "pj", "gap", "touch")
# what makes two states of the atoms the same, for the continuation
FINGERPRINT_FIELDS = ("x", "v", "omega", "radius", "rmass", "type", "tag", "mask")


def fingerprint(atoms):
    """A checksum of the atoms' values (CRC-32 per field: about 10 ms for 100 000 atoms): what tells
    whether they changed since a run ended or since read_restart."""
    sums = [atoms.n]
    for name in FINGERPRINT_FIELDS:
        sums.append(zlib.crc32(np.ascontiguousarray(atoms.field(name)).data))
    return sums


def mark_step_end(sim, integrator):
    """A run ended at the end of a step: what a later write_restart compares against."""
    sim.restart_step_end = (sim.ntimestep, fingerprint(sim.atoms), integrator)


def step_file_name(name, step):
    """``*`` in a restart file name is the step (LIGGGHTS replaces the first one)."""
    return name.replace("*", str(step), 1)


# ---- writing ------------------------------------------------------------------------------------

def write(sim, path, integrator=None):
    """Write the simulation's state to ``path``.  ``integrator``: the run's, when the state is
    the end of one of its steps; None between runs (then the continuation is written when the
    last run ended here and nothing changed since)."""
    import os

    if integrator is None:
        end = getattr(sim, "restart_step_end", None)
        if end is not None and end[0] == sim.ntimestep and end[1] == fingerprint(sim.atoms):
            integrator = end[2]
    # a dry run's meshes have no contact geometry to save: only the file's way is tried
    meta, arrays = gather(sim, integrator) if not sim.dry_run else ({}, {})
    folder = os.path.dirname(path)
    try:
        if folder:
            sim.files.make_folders(folder)  # as LIGGGHTS makes the folders of the name
        restart_file.write(path, meta, arrays, sim.files)
    except OSError:
        raise DeckError(f"Cannot open restart file {path}") from None


def gather(sim, integrator):
    a = sim.atoms
    lo, hi = sim.box
    meta = {
        "program": f"pyliggghts {__version__}",
        "ntimestep": int(sim.ntimestep),
        "units": sim.units,
        "atom_style": sim.atom_style,
        "boundary": list(sim.boundary),
        "ntypes": int(sim.ntypes),
        "groups": dict(sim.groups),
        "natoms": int(a.n),
        "natoms_original": int(sim.natoms_original),
        "continuation": integrator is not None,
        "fixes": [],
    }
    arrays = {"box/lo": np.asarray(lo, dtype=np.float64), "box/hi": np.asarray(hi, dtype=np.float64)}
    if getattr(sim, "box_small", None) is not None:
        arrays["box/small"] = np.asarray(sim.box_small, dtype=np.float64)
        arrays["box/minimum_lo"] = np.asarray(sim.box_minimum[0], dtype=np.float64)
        arrays["box/minimum_hi"] = np.asarray(sim.box_minimum[1], dtype=np.float64)
    for name in FIELDS:
        arrays[f"atoms/{name}"] = a.field(name)
    lst = getattr(sim.pair, "list", None)
    if lst is not None:
        meta["pair"] = {"width": int(lst.hist.shape[1]), "dnum": int(lst.dnum), "span": int(lst.span),
                        "close": [float(c) for c in sim.pair.close]}
        for name in PAIR_HISTORY + PAIR_LISTS:
            arrays[f"pair/{name}"] = getattr(lst, name)
        arrays["pair/radius_add"] = sim.pair.radius_add
    if integrator is not None:
        meta["neighbor"] = {"skin": float(sim.neighbor_skin), "ago": int(integrator.ago),
                            "next_reneighbor": int(sim.next_reneighbor)}
        arrays["neighbor/xhold"] = integrator.xhold if integrator.xhold is not None else np.zeros((0, 3))
    for fix in sim.fixes:
        if fix.style_name == WALL:
            key = f"fix/{fix.id}"
            meta["fixes"].append({"id": fix.id, "style": fix.style_name, "width": int(fix.hist.shape[1]),
                                  "meshes": [c.fix_mesh.id for c in fix.contacts]})
            arrays[f"{key}/hist"] = fix.hist[:a.n]
            arrays[f"{key}/radius_add"] = fix.radius_add
            arrays[f"{key}/near"] = fix.near
            for k, c in enumerate(fix.contacts):
                for name in CONTACT_HISTORY + CONTACT_LISTS:
                    arrays[f"{key}/contact{k}/{name}"] = getattr(c, name)
        elif fix.style_name in MESH_STYLES:
            key = f"fix/{fix.id}"
            m = fix.mesh
            entry = {"id": fix.id, "style": fix.style_name, "ntri": int(m.ntri)}
            for name in MESH_ARRAYS:
                arrays[f"{key}/{name}"] = getattr(m, name)
            arrays[f"{key}/reference_point"] = fix.reference_point
            if fix.track_stress:
                arrays[f"{key}/f_total_old"] = fix.f_total_old
                arrays[f"{key}/torque_total_old"] = fix.torque_total_old
                entry["updated"] = bool(fix.updated)
            meta["fixes"].append(entry)
    return meta, arrays


# ---- reading ------------------------------------------------------------------------------------

def read(ctx, cmd, path):
    """``read_restart``: the box, the atoms and the step now; the styles' state when they are declared."""
    meta, arrays = restart_file.read(path)
    try:
        _read_into(ctx, meta, arrays)
    except (KeyError, ValueError, TypeError, AttributeError):  # a well-formed container of other contents
        raise DeckError(f"Restart file {path} is truncated or damaged") from None


def _read_into(ctx, meta, arrays):
    sim = ctx.sim
    if meta.get("units") != sim.units:
        from ..commands.box import UNITS_DT

        sim.units = meta["units"]
        sim.dt = UNITS_DT[sim.units]
    sim.atom_style = meta.get("atom_style") or sim.atom_style or "sphere"
    sim.boundary = tuple(meta["boundary"])
    sim.box = (arrays["box/lo"].copy(), arrays["box/hi"].copy())
    if "box/small" in arrays:
        sim.box_small = arrays["box/small"].copy()
        sim.box_minimum = (arrays["box/minimum_lo"].copy(), arrays["box/minimum_hi"].copy())
    from ..engine.domain import shrink_wrapped

    sim.box_change = shrink_wrapped(sim)
    sim.ntypes = int(meta["ntypes"])
    sim.groups = {str(k): int(v) for k, v in meta["groups"].items()}
    sim.ntimestep = int(meta["ntimestep"])
    atoms = AtomState()
    n = int(meta["natoms"])
    if n:
        atoms.add(**{name: arrays[f"atoms/{name}"] for name in FIELDS})
    sim.atoms = atoms
    sim.natoms_original = int(meta.get("natoms_original", n))
    lo, hi = sim.box
    ctx.message(f"  orthogonal box = ({lo[0]:g} {lo[1]:g} {lo[2]:g}) to ({hi[0]:g} {hi[1]:g} {hi[2]:g})")
    ctx.message("  1 by 1 by 1 MPI processor grid")
    ctx.message(f"  {n} atoms")
    sim.restart_pending = Pending(meta, arrays, fingerprint(atoms))


class Pending:
    """What read_restart keeps for the styles the deck declares next, and for its first run."""

    def __init__(self, meta, arrays, print_):
        self.meta = meta
        self.arrays = arrays
        self.fingerprint = print_
        self.fixes = {(e["id"], e["style"]): e for e in meta.get("fixes", [])}
        self.claimed = {}  # fix ID -> the fix that took its state

    def offer(self, sim, fix):
        """A fix was declared: one of the same ID and style takes its state (LIGGGHTS' message)."""
        entry = self.fixes.get((fix.id, fix.style_name))
        if entry is None:
            return
        if fix.style_name in MESH_STYLES:
            self._restore_mesh(fix, entry)
            kind = "global"
        else:
            kind = "per-atom"
        self.claimed[fix.id] = fix
        sim.message(f"Resetting {kind} state of Fix {fix.id} Style {fix.style_name} from restart file info")

    def _restore_mesh(self, fix, entry):
        m = fix.mesh
        key = f"fix/{fix.id}"
        if int(entry["ntri"]) != m.ntri:
            raise fix.fix_error(f"the mesh of the restart file has {entry['ntri']} triangles, this one {m.ntri}")
        for name in MESH_ARRAYS:
            setattr(m, name, self.arrays[f"{key}/{name}"].copy())
        fix.reference_point[:] = self.arrays[f"{key}/reference_point"]
        if fix.track_stress and f"{key}/f_total_old" in self.arrays:
            fix.f_total_old[:] = self.arrays[f"{key}/f_total_old"]
            fix.torque_total_old[:] = self.arrays[f"{key}/torque_total_old"]
            fix.updated = bool(entry.get("updated", False))

    # ---- the first run ---------------------------------------------------------------------------
    def claimed_fix(self, sim, ident):
        fix = self.claimed.get(ident)
        return fix if fix is not None and fix in sim.fixes else None

    def why_not_exact(self, sim):
        """None when the first run can continue the file's step exactly, else the reason."""
        meta = self.meta
        if not meta.get("continuation"):
            return "the file was not written at the end of a step"
        if fingerprint(sim.atoms) != self.fingerprint:
            return "the atoms changed after read_restart"
        if float(meta["neighbor"]["skin"]) != float(sim.neighbor_skin):
            return "the neighbor skin is not the file's"
        pair_meta = meta.get("pair")
        lst = getattr(sim.pair, "list", None)
        if (pair_meta is None) != (lst is None):
            return "the pair style is not the file's"
        if lst is not None and (int(pair_meta["width"]) != lst.hist.shape[1]
                                or [float(c) for c in sim.pair.close] != list(pair_meta["close"])):
            return "the pair style is not the file's"
        saved = {e["id"] for e in meta["fixes"]}
        now = {f.id for f in sim.fixes if f.style_name == WALL or f.style_name in MESH_STYLES}
        if saved != now or any(self.claimed_fix(sim, ident) is None for ident in saved):
            return "the deck's fix wall/gran and mesh fixes are not the file's"
        for e in meta["fixes"]:
            if e["style"] != WALL:
                continue
            fix = self.claimed_fix(sim, e["id"])
            if [c.fix_mesh.id for c in fix.contacts] != e["meshes"] or fix.hist.shape[1] != int(e["width"]):
                return f"fix {fix.id} is not the file's"
        return None

    def before_setup(self, sim, integrator):
        """After the styles' init(), before the set-up of the first run: put the contact history
        back, and return the continuation (``Continuation``) when the run can take it, else None."""
        sim.restart_pending = None
        reason = self.why_not_exact(sim)
        self._restore_history(sim)
        if reason is None:
            return Continuation(self, sim, integrator)
        if self.meta.get("continuation"):
            sim.message(f"pyliggghts: the run is set up afresh from the restart file, as LIGGGHTS does "
                        f"({reason}): it does not continue the file's run exactly")
        return None

    def _restore_history(self, sim):
        """The contact history, by tags (pair) and by atom (walls); the set-up's rebuild carries the
        pair history over to the pairs that still overlap."""
        arr = self.arrays
        n = sim.atoms.n
        lst = getattr(sim.pair, "list", None)
        pair_meta = self.meta.get("pair")
        if lst is not None and pair_meta is not None and int(pair_meta["width"]) == lst.hist.shape[1]:
            lst.keys = arr["pair/keys"].copy()
            lst.order = arr["pair/order"].copy()
            lst.hist = arr["pair/hist"].copy()
        for e in self.meta.get("fixes", []):
            fix = self.claimed_fix(sim, e["id"])
            if fix is None or e["style"] != WALL:
                continue
            key = f"fix/{fix.id}"
            hist = arr[f"{key}/hist"]
            if hist.shape == fix.hist[:n].shape:
                fix.hist = hist.copy()
            for k, c in enumerate(fix.contacts):
                if k >= len(e["meshes"]) or e["meshes"][k] != c.fix_mesh.id:
                    continue
                ckey = f"{key}/contact{k}"
                saved = arr[f"{ckey}/hist"]
                if saved.shape[0] != n or saved.shape[2] != c.hist.shape[2]:
                    continue
                for name in CONTACT_HISTORY:
                    setattr(c, name, arr[f"{ckey}/{name}"].copy())
                if c.radius_add.shape[0]:
                    c.radius_add = np.zeros(c.partner.shape)


class Continuation:
    """The first run after read_restart continues the file's step: its lists, forces and stress
    sums as they were (``Verlet.setup`` hands its set-up to ``setup``)."""

    def __init__(self, pending, sim, integrator):
        self.p = pending
        arr = pending.arrays
        meta = pending.meta
        lst = getattr(sim.pair, "list", None)
        if lst is not None:
            for name in PAIR_LISTS:
                setattr(lst, name, arr[f"pair/{name}"].copy())
            lst.span = int(meta["pair"]["span"])
            npair = lst.pi.shape[0]
            lst.work = np.empty((npair, 10))
            lst.cross = np.empty(npair, np.int64)
            lst._fresh_cut()
            sim.pair.radius_add = arr["pair/radius_add"].copy()
        for e in meta["fixes"]:
            fix = pending.claimed_fix(sim, e["id"])
            key = f"fix/{fix.id}"
            if e["style"] == WALL:
                fix.radius_add = arr[f"{key}/radius_add"].copy()
                fix.near = arr[f"{key}/near"].copy()
                for k, c in enumerate(fix.contacts):
                    for name in CONTACT_LISTS:
                        setattr(c, name, arr[f"{key}/contact{k}/{name}"].copy())
        self.sim = sim
        self.integrator = integrator

    def _step_end(self):
        """The forces, torques, node velocities and stress sums the file's step ended with."""
        sim = self.sim
        arr = self.p.arrays
        a = sim.atoms
        a.f[:] = arr["atoms/f"]
        a.torque[:] = arr["atoms/torque"]
        for e in self.p.meta["fixes"]:
            if e["style"] in MESH_STYLES:
                fix = self.p.claimed_fix(sim, e["id"])
                for name in MESH_STEP_END:
                    getattr(fix.mesh, name)[...] = arr[f"fix/{fix.id}/{name}"]
                if fix.track_stress and f"fix/{fix.id}/f_total_old" in arr:
                    fix.f_total_old[:] = arr[f"fix/{fix.id}/f_total_old"]
                    fix.torque_total_old[:] = arr[f"fix/{fix.id}/torque_total_old"]
                    fix.updated = bool(e.get("updated", False))

    def setup(self, integrator):
        """The run's set-up: no rebuild and no force computation (the file's step has them); the
        other fixes' set-up as usual (outputs, mesh motions), then the step's end put back."""
        sim = self.sim
        nb = self.p.meta["neighbor"]
        xhold = self.p.arrays["neighbor/xhold"]
        integrator.xhold = xhold.copy() if xhold.shape[0] else None
        if integrator.xhold is not None:
            # the list's ghost rows: the images the file's last rebuild made, from its positions
            integrator.borders(integrator.xhold)
        integrator.ago = int(nb["ago"])
        integrator.nbuilds = 0
        sim.next_reneighbor = int(nb["next_reneighbor"])
        self._step_end()
        for fix in sim.fixes:
            # a wall's set-up is a rebuild of its lists and a force computation: both are the file's
            if fix.style_name != WALL:
                fix.setup()
        self._step_end()


# ---- restart N ----------------------------------------------------------------------------------

class RestartOutput:
    """The ``restart`` command's files: every ``every`` steps to ``single`` (its ``*`` the step)
    and/or in turn to the two names of ``double`` (LIGGGHTS' Output keeps both modes)."""

    def __init__(self):
        self.single = None  # (every, name)
        self.double = None  # (every, name a, name b)
        self.toggle = 0
        self.last = -1  # the step of the last file written

    @property
    def on(self):
        return self.single is not None or self.double is not None

    def next_step(self, step):
        """The first step after ``step`` at which a file is due (None: none)."""
        due = [(step // mode[0]) * mode[0] + mode[0] for mode in (self.single, self.double) if mode is not None]
        return min(due) if due else None

    def write_due(self, sim, integrator):
        """The files due at this step (the run's end of a step)."""
        step = sim.ntimestep
        if step == self.last:
            return
        if self.single is not None and step % self.single[0] == 0:
            write(sim, step_file_name(self.single[1], step), integrator)
        if self.double is not None and step % self.double[0] == 0:
            self._write_double(sim, integrator)
        self.last = step

    def _write_double(self, sim, integrator):
        write(sim, self.double[1 + self.toggle], integrator)
        self.toggle = 1 - self.toggle

    def write_at_stop(self, sim, integrator):
        """A signal stopped the run at the end of this step: one file now (the single name, else
        the next of the two), unless this step's is written already.  Returns its name or None."""
        step = sim.ntimestep
        if step == self.last or not self.on:
            return None
        if self.single is not None:
            name = step_file_name(self.single[1], step)
            write(sim, name, integrator)
        else:
            name = self.double[1 + self.toggle]
            self._write_double(sim, integrator)
        self.last = step
        return name
