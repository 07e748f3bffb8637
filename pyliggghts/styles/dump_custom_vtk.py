"""dump custom/vtk: particles as a legacy VTK POLYDATA file, as LIGGGHTS 3.8 writes it
(dump_custom_vtk.cpp + dump_particle.cpp through VTK 9.1's vtkPolyDataWriter).

Per snapshot two files: the particles (positions as float points, one VERTEX cell each, the
requested values as point-data FIELD arrays) and the simulation box as a 2x2x2 RECTILINEAR_GRID
(``post/part*.vtk`` -> ``post/partboundingBox_<step>.vtk``).  Without ``*`` the same two files are
rewritten at every snapshot.

The arrays do not follow the order of the dump command: LIGGGHTS keeps them in a map keyed by its
attribute enum, so the built-in ones come first in the order id, type, element, mass, xs/ys/zs,
xu.., xsu.., ix.., vx.., fx.., radius, diameter, omegax.., tqx.., density, then the c_/f_/v_
values in command order.  x y z are always the points (listing them adds nothing); a repeated
keyword gives one array.  When all three components of ix/vx/fx/omegax/tqx... are listed they
form one 3-component array named by the part before the first 'x' (``i``, ``v``, ``f``,
``omega``, ``tq``); three consecutive ``c_ID[i]`` become ``c_ID[i-k]``.  Integer values are
``int`` arrays, all others ``double``.
"""

import numpy as np

from ..deck.signature import Arg, Signature
from ..io import vtk_legacy
from ..registry import style
from .dump_base import N_FILE, AtomDump, VtkDump, bounding_box_name, box_bounds
from .dump_custom import Attribute, label_keyword

# LIGGGHTS' attribute enum order for the keywords pyliggghts can dump (x y z are the points)
ENUM_ORDER = [
    "id", "type", "element", "mass",
    "xs", "ys", "zs", "xu", "yu", "zu", "xsu", "ysu", "zsu", "ix", "iy", "iz",
    "vx", "vy", "vz", "fx", "fy", "fz", "radius", "diameter",
    "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz", "density",
]
VECTOR_STARTS = ("xs", "xu", "xsu", "ix", "vx", "fx", "omegax", "tqx")
POINTS = ("x", "y", "z")


@style("dump", "custom/vtk")
class DumpCustomVTK(VtkDump, AtomDump):
    wording = "dump particle"
    allowed = ("vtk", "vtu", "pvtu", "vtp", "pvtp")
    element_mismatch = "Dump modify: number of element names do not match atom types"
    signature = Signature("dump custom/vtk", args=N_FILE, rest=Arg(
        "attribute", Attribute(), attr="fields", missing="No dump custom/vtk arguments specified",
        doc="x y z are the points; a first word particle_properties is skipped"))

    @staticmethod
    def modify_keywords(dump):
        return AtomDump.modify_keywords(dump) + (label_keyword(),) + VtkDump.vtk_keywords()

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.fields = self.read_words().fields
        self.vtk_init(cmd)
        self.label = None
        words = self.fields[1:] if self.fields[0] == "particle_properties" else self.fields
        builtin = {}
        attributes = []  # (position, word)
        for pos, word in enumerate(words):
            if word in POINTS:
                continue
            found = self.atom_getter(word, cmd)
            if found is None:
                raise cmd.error("Could not identify particle_property in dump/catalyst")
            if word.startswith(("c_", "f_", "v_")):
                attributes.append((pos, word, found))
            else:
                builtin[word] = found
        self.arrays = self._group(builtin, attributes)

    def _group(self, builtin, attributes):
        """[(name, vtype, [getters])]: LIGGGHTS' identify_vectors on the enum-ordered fields."""
        arrays = []
        done = set()
        for word in ENUM_ORDER:
            if word not in builtin or word in done:
                continue
            if word in VECTOR_STARTS:
                k = ENUM_ORDER.index(word)
                trio = ENUM_ORDER[k:k + 3]
                if all(w in builtin for w in trio):
                    name = word[: word.index("x")]
                    kind = builtin[word][0]
                    arrays.append((name, kind, [builtin[w][1] for w in trio]))
                    done.update(trio)
                    continue
            kind, getter = builtin[word]
            arrays.append((word, kind, [getter]))
            done.add(word)
        names = {pos: (word if not word.startswith("v_") else word[2:]) for pos, word, _ in attributes}
        found = {pos: f for pos, _, f in attributes}
        skip = set()
        for pos, word, _ in attributes:
            if pos in skip:
                continue
            name = names[pos]
            if "[" in word and pos + 1 in names and pos + 2 in names:
                n = len(name) - 3
                if name[:n] == names[pos + 1][:n] and name[:n] == names[pos + 2][:n]:
                    last = words_index(names[pos + 2])
                    arrays.append((name[:-1] + f"-{last}]", "double",
                                   [found[pos][1], found[pos + 1][1], found[pos + 2][1]]))
                    skip.update((pos + 1, pos + 2))
                    continue
            arrays.append((name, "double", [found[pos][1]]))
        return arrays

    def modify_apply(self, cmd, key, value):
        if key == "label":
            self.label = value
        elif not self.modify_vtk(cmd, key, value):
            super().modify_apply(cmd, key, value)

    def sort_column(self, col):
        """``sort N`` counts LIGGGHTS' packed columns: x, y, z, then the arrays' components."""
        getters = [lambda k=k: self.sim.atoms.x[:, k] for k in range(3)]
        for _, _, parts in self.arrays:
            getters += parts
        if col > len(getters):
            raise self.cmd.error("Dump sort column is invalid")
        return getters[col - 1]()

    def write(self):
        self.sim.output_job(self.prepare())

    def prepare(self):
        """Copy what this snapshot shows; the returned job formats and writes it (maybe later)."""
        sim = self.sim
        idx = self.selection()
        current = self.current_filename()
        self.record_series(current)
        title = self.label if self.label is not None else "Generated by LIGGGHTS"
        arrays = []
        for name, kind, getters in self.arrays:
            if kind == "string":
                arrays.append(vtk_legacy.Array(name, self.element_names(np.asarray(getters[0]())[idx]),
                                               "string"))
                continue
            cols = [np.array(np.asarray(g())[idx]) for g in getters]
            values = cols[0] if len(cols) == 1 else np.column_stack(cols)
            arrays.append(vtk_legacy.Array(name, values, "int" if kind == "int" else "double",
                                           ncomp=len(cols)))
        points = np.array(sim.atoms.x[idx])
        lo, hi = (np.array(b) for b in box_bounds(sim))
        binary = self.vtk_binary

        def job():
            offsets, connectivity = vtk_legacy.vertices(len(points))
            try:
                data = vtk_legacy.polydata(title, points, "VERTICES", offsets, connectivity,
                                           point_arrays=arrays, binary=binary)
            except ValueError as err:
                raise self.cmd.error(f"dump {self.style}: {err}") from None
            self.write_file(current, data)
            self.write_file(bounding_box_name(self, current),
                            vtk_legacy.rectilinear_box(title, lo, hi, binary=binary))

        return job

def words_index(name):
    """The integer between the last brackets of ``name`` (``c_f[3]`` -> 3)."""
    inner = name[name.rfind("[") + 1:-1]
    return int(inner) if inner.isdigit() else 0
