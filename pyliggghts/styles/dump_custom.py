"""dump custom: LIGGGHTS' text snapshots (dump_custom.cpp), byte for byte.

    ITEM: TIMESTEP / <step> / [ITEM: LABEL / <label>] / ITEM: NUMBER OF ATOMS / <n> /
    ITEM: BOX BOUNDS ff ff pp / "%g %g" x3 / ITEM: ATOMS <fields, each followed by a space>

then one line per atom, each value printed with its format and a space (``%d`` for integer
fields, ``%g`` for the others, ``%s`` for element).  ``dump_modify format`` replaces the line:
LIGGGHTS 3.8 takes one string whose whitespace-separated words are the per-column formats.
pyliggghts also reads the newer LAMMPS forms ``format line "..."``, ``format float F``,
``format int F`` and ``format N F`` (with which LIGGGHTS 3.8 stops on "Illegal dump_modify command").
A file name ending in ``.bin`` gives LIGGGHTS' binary layout, ``.gz`` a gzipped text file.
"""

import numpy as np

from ..deck.signature import Arg, Keyword, Signature, Word
from ..errors import DeckError
from ..io.cformat import check_format, conversions, format_rows, inumeric, to_python, typed_column
from ..io.cformat_compiled import is_default, write_rows
from ..registry import style
from .dump_base import N_FILE, AtomDump, boundary_string, box_bounds

DEFAULT_FORMAT = {"int": "%d", "double": "%g", "string": "%s"}
BOUNDARY_CODE = {"p": 0, "f": 1, "s": 2, "m": 3}


def one_conversion_each(formats):
    """Each column is printed with its own format (a word of the line format): one without a
    conversion would print its text instead of the value, one with two would read a value that
    is not there (fprintf's undefined behaviour in LIGGGHTS)."""
    for fmt in formats.split(" ") if isinstance(formats, str) else formats:
        if fmt and len(conversions(fmt)) != 1:
            raise DeckError(f"Dump_modify format '{fmt}' must hold exactly one conversion (one per column)")


class Attribute(Word):
    """A per-atom value of a dump (id, type, x, vx, radius, …, c_ID, c_ID[i], f_ID, v_name); each
    is checked when its column is made (``AtomDump.atom_getter``), in the line's order."""

    meta = "attribute"


FORMAT_FORMS = ("line", "float", "int")


def label_keyword():
    return Keyword("label", Word(), missing="Illegal dump_modify command [label]",
                   doc="the line after ITEM: LABEL (custom), or the VTK title (custom/vtk)")


@style("dump", "custom")
class DumpCustom(AtomDump):
    buffer_allow = True
    signature = Signature("dump custom", args=N_FILE, rest=Arg(
        "attribute", Attribute(), attr="fields", missing="No dump custom arguments specified"))

    @staticmethod
    def modify_keywords(dump):
        def format_values(params, tail):  # 'format F', or LAMMPS' 'format line|float|int|N F'
            if tail[:1] and (tail[0] in FORMAT_FORMS or (tail[0].isdigit() and len(tail) >= 2)):
                return (Word(), Word())
            return (Word(),)

        return AtomDump.modify_keywords(dump) + (
            Keyword("format", format_values, meta=("[line|float|int|N]", "format|none"),
                    doc="a C format for the whole line (LIGGGHTS 3.8), or LAMMPS' forms"),
            label_keyword(),
        )

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.fields = self.read_words().fields
        self.columns = []  # (kind, getter)
        for name in self.fields:
            found = self.atom_getter(name, cmd)
            if found is None:
                raise cmd.error("Invalid attribute in dump custom command")
            self.columns.append(found)
        self.label = None
        self.format_float = None  # LAMMPS-style extensions, see the module docstring
        self.format_int = None
        self.format_column = {}
        self.vformat = None

    # ---- formats -------------------------------------------------------------------------------
    def modify_format(self, cmd, value):
        what = value[0]
        if len(value) == 1:
            if what == "none":
                self.format_user = None
                self.format_float = self.format_int = None
                self.format_column = {}
                return
            check_format(what, "dump_modify format")
            one_conversion_each(what)
            self.format_user = what
            return
        fmt = value[1]
        check_format(fmt, "dump_modify format")
        one_conversion_each(fmt if what == "line" else [fmt])
        if what == "line":
            self.format_user = fmt
        elif what == "float":
            self.format_float = fmt
        elif what == "int":
            self.format_int = fmt
        else:
            col = inumeric(cmd, what)
            if col < 1 or col > len(self.fields):
                raise cmd.error("Illegal dump_modify command")
            self.format_column[col - 1] = fmt

    def init_style(self):
        """DumpCustom::init_style: split the line format into one format per column."""
        if self.format_user is not None:
            tokens = self.format_user.split(" ")
            tokens = [t for t in tokens if t]
            if len(tokens) < len(self.columns):
                raise self.cmd.error("Dump_modify format string is too short")
        else:
            tokens = [DEFAULT_FORMAT[kind] for kind, _ in self.columns]
        for j, (kind, _) in enumerate(self.columns):
            if j in self.format_column:
                tokens[j] = self.format_column[j]
            elif self.format_user is None and kind == "double" and self.format_float:
                tokens[j] = self.format_float
            elif self.format_user is None and kind == "int" and self.format_int:
                tokens[j] = self.format_int
        self.vformat = tokens[: len(self.columns)]

    def modify(self, cmd, words):
        super().modify(cmd, words)
        self.vformat = None  # formats are split again before the next snapshot (init_style)

    def modify_apply(self, cmd, key, value):
        if key == "label":
            self.label = value
        else:
            super().modify_apply(cmd, key, value)

    # ---- writing -------------------------------------------------------------------------------
    def write_snapshot(self, fp):
        if self.vformat is None:
            self.init_style()
        idx = self.selection()
        if self.binary:
            self._write_binary(fp, idx)
            return
        sim = self.sim
        lo, hi = box_bounds(sim)
        head = ["ITEM: TIMESTEP\n", f"{sim.ntimestep}\n"]
        if self.label is not None:
            head += ["ITEM: LABEL\n", f"{self.label}\n"]
        head += ["ITEM: NUMBER OF ATOMS\n", f"{len(idx)}\n", f"ITEM: BOX BOUNDS {boundary_string(sim)}\n"]
        head += [f"{lo[k]:g} {hi[k]:g}\n" for k in range(3)]
        head.append("ITEM: ATOMS " + "".join(f"{name} " for name in self.fields) + "\n")
        fp.write("".join(head).encode())
        line = "".join(to_python(f) + " " for f in self.vformat) + "\n"
        values = []
        for kind, getter in self.columns:
            col = np.asarray(getter())[idx]
            if kind == "string":
                values.append(self.element_names(col))
            else:
                values.append(typed_column(col, kind == "int"))
        is_int = [kind == "int" for kind, _ in self.columns]
        if "string" not in (kind for kind, _ in self.columns) and is_default(self.vformat, is_int):
            write_rows(fp, values, is_int, line)
            return
        for chunk in format_rows(line, values, len(idx)):
            fp.write(chunk.encode())

    def _write_binary(self, fp, idx):
        """DumpCustom::header_binary + write_binary (native byte order, one process)."""
        sim = self.sim
        lo, hi = box_bounds(sim)
        bounds = boundary_string(sim).replace(" ", "")
        header = [
            np.array([sim.ntimestep, len(idx)], dtype=np.int64).tobytes(),
            np.array([0], dtype=np.int32).tobytes(),  # triclinic
            np.array([BOUNDARY_CODE.get(c, 1) for c in bounds], dtype=np.int32).tobytes(),
            np.array([lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]], dtype=np.float64).tobytes(),
            np.array([len(self.columns), 1], dtype=np.int32).tobytes(),  # size_one, nprocs
        ]
        buf = np.empty((len(idx), len(self.columns)), dtype=np.float64)
        for j, (_, getter) in enumerate(self.columns):
            buf[:, j] = np.asarray(getter(), dtype=np.float64)[idx]
        fp.write(b"".join(header))
        fp.write(np.array([buf.size], dtype=np.int32).tobytes())
        fp.write(buf.tobytes())
