"""What LIGGGHTS' dump styles share (dump.cpp, the SortBuffer and the per-atom selection of
dump_custom.cpp / dump_particle.cpp), so that custom, custom/vtk and mesh/vtk only format.

The VTK styles (LIGGGHTS' dump_vtk.cpp) share :class:`VtkDump` on top of this: one whole legacy
``.vtk`` file per snapshot (see :mod:`pyliggghts.io.vtk_legacy`); LIGGGHTS' XML variants
(``.vtp``, ``.vtu``, ``.pvtp``, ``.pvtu``) are refused with a clear message.

A dump is built as ``cls(sim, cmd)`` with ``cmd.args = (ID, group, style, N, file, fields...)``.
The simulation decides when a dump writes (LIGGGHTS' Output: every ``every`` steps, at the setup of
a run if the step is a multiple of ``every`` or, once, if ``first`` is set); the dump only writes:

* ``id``, ``every`` (int; 0 when ``dump_modify every v_name`` set ``every_variable``), ``first``;
* ``init()`` at each run setup (LIGGGHTS opens a single-file dump there), ``write()`` writes the
  state at ``sim.ntimestep``, ``close()`` flushes and closes;
* ``modify(cmd, words)`` applies ``dump_modify`` keywords (``words`` follow the dump ID).

File names follow dump.cpp: ``*`` is replaced by the step (zero-padded to ``pad`` digits), ``%`` by
the processor (always 0 here), and the folders of the file name are created when the dump is.
"""

import operator
import os

import numpy as np

from ..deck import numbers
from ..deck.signature import (
    ID,
    Arg,
    Choice,
    File,
    Float,
    GroupID,
    Int,
    Keyword,
    Messages,
    Signature,
    StyleName,
    Value,
    Word,
)
from ..errors import DeckError
from ..io.cformat import check_format

IMGMAX = 512  # LIGGGHTS' image flag offset (32-bit image ints)

# per-atom properties LIGGGHTS knows but the granular atom styles pyliggghts runs do not allocate
UNALLOCATED = {
    "mol", "id_multisphere", "q", "mux", "muy", "muz", "mu", "angmomx", "angmomy", "angmomz",
    "spin", "eradius", "ervel", "erforce", "shapex", "shapey", "shapez", "quat1", "quat2", "quat3",
    "quat4", "blockiness1", "blockiness2", "roundness1", "roundness2", "inertiax", "inertiay",
    "inertiaz", "p", "rho",
}

THRESH_OPS = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge,
              "==": operator.eq, "!=": operator.ne}


ILLEGAL_MODIFY = "Illegal dump_modify command"

# the words after a dump's style name that every style starts with
N_FILE = (Arg("N", Int(gt=0, message="Invalid dump frequency"), attr="every", doc="steps between two snapshots"),
          Arg("file", File(), attr="filename", doc="'*': the step, '%': the processor"))
# Output::add_dump: the five words every dump line starts with, then the style's own
DUMP_HEAD = Signature("dump", messages=Messages(too_few="Illegal dump command"), args=(
    Arg("ID", ID(), attr="id"), Arg("group-ID", GroupID(), attr="group"), Arg("style", StyleName()))
    + N_FILE, rest=Arg("args", Word()))


def check_dump_args(sim, cmd):
    """Output::add_dump's checks, in its order (before the style is even looked up): the count,
    the ID, the group, then N.  Returns the line's Params (``id``, ``group``, ``style``, ``every``,
    ``filename``, ``args``)."""

    def names():
        if any(d.id == cmd.args[0] for d in sim.dumps):
            raise cmd.error("Reuse of dump ID")
        if cmd.args[1] not in sim.groups:
            raise cmd.error("Could not find dump group ID")

    return DUMP_HEAD.parse(cmd.args, cmd, cmd.error, counted=names)


def boundary_string(sim):
    """Domain::boundary_string: two letters (lo, hi) per dimension, e.g. ``ff ff pp``."""
    parts = []
    for spec in sim.boundary:
        spec = str(spec)
        parts.append(spec * 2 if len(spec) == 1 else spec[:2])
    return " ".join(parts)


def box_bounds(sim):
    if sim.box is None:
        return np.zeros(3), np.zeros(3)
    lo, hi = sim.box
    return np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64)


def region_match(region, x):
    """Region::match for every atom."""
    return np.asarray(region.match(x), dtype=bool)


class Dump:
    """dump.cpp: file naming, opening, and the keywords every dump style accepts."""

    style_name = None
    buffer_allow = False  # dump_modify buffer yes
    percent_allowed = True  # '%' in the file name (the VTK styles refuse it)

    signature = None  # the words after the style's name (read by the style: ``read_words``)

    def __init__(self, sim, cmd):
        head = check_dump_args(sim, cmd)
        self.sim = sim
        self.cmd = cmd
        self.id = head.id
        self.group = head.group
        self.groupbit = sim.groups[head.group]
        self.style = head.style
        self.every = head.every
        self.every_variable = None
        self.filename = head.filename
        self.fields = list(head.args)

        # LIGGGHTS creates the folders of the dump file name right away
        folder = os.path.dirname(self.filename)
        if folder:
            sim.files.make_folders(folder)

        self.first = False
        self.flush_flag = True
        self.append = False
        self.buffer = self.buffer_allow
        self.padflag = 0
        self.format_user = None
        self.sort_key = None  # None, "id" or a signed 1-based column number
        self.clearstep = False
        self.fp = None
        self.singlefile_opened = False
        self.multiproc = "%" in self.filename
        if self.multiproc and not self.percent_allowed:
            raise cmd.error(
                f"dump {self.style}: It is no longer allowed to enable parallel writing by setting the "
                "% character, please see the documentation for help. Allowed file extensions for this "
                f"dump style are: {' '.join(self.allowed_suffixes())}")
        self.multifile = "*" in self.filename
        self.binary = self.filename.endswith(".bin") and len(self.filename) > 4
        self.compressed = self.filename.endswith(".gz") and len(self.filename) > 3

    def read_words(self):
        """The words after the style's name, through the style's signature; each style reads
        them where LIGGGHTS' constructor does (after the file name's checks)."""
        return self.signature.parse(self.cmd.args[3:], self.cmd, self.style_error)

    def style_error(self, text):
        return self.cmd.error(text)

    def allowed_suffixes(self):
        return []

    # ---- file names and files ----------------------------------------------------------------
    def current_filename(self):
        name = self.filename
        if self.multiproc:
            name = name.replace("%", "0", 1)  # one process: processor 0 writes everything
        if self.multifile:
            star = name.index("*")
            step = self.sim.ntimestep
            text = f"{step:0{self.padflag}d}" if self.padflag else str(step)
            name = name[:star] + text + name[star + 1:]
        return name

    def openfile(self):
        if self.singlefile_opened:
            return
        if not self.multifile:
            self.singlefile_opened = True
        name = self.current_filename()
        try:
            if self.compressed:
                self.fp = self.sim.files.open_gzip(name)
            elif self.binary:
                self.fp = self.sim.files.open(name, "wb")
            else:
                self.fp = self.sim.files.open(name, "ab" if self.append else "wb")
        except OSError:
            raise self.cmd.error("Cannot open dump file") from None

    def init(self):
        """Output::init -> Dump::init at the setup of each run."""
        self.init_style()
        if not self.multifile and self.fp is None and not self.singlefile_opened:
            self.openfile()

    def init_style(self):
        pass

    def write(self):
        """Dump::write: open the file of this step if needed, header, data, flush."""
        if self.fp is None or self.multifile:
            self.openfile()
        self.write_snapshot(self.fp)
        if self.flush_flag:
            self.fp.flush()
        if self.multifile:
            self.fp.close()
            self.fp = None

    def write_snapshot(self, fp):
        raise NotImplementedError

    def flush(self):
        if self.fp is not None:
            self.fp.flush()

    def close(self):
        if self.fp is not None:
            try:
                self.fp.close()
            finally:
                self.fp = None

    # ---- dump_modify -------------------------------------------------------------------------
    @staticmethod
    def modify_keywords(dump):
        """Dump::modify_params' keywords, then SortBuffer's ``sort``; ``dump`` is the dump the
        line modifies (None for the help): a keyword whose values depend on it asks it then."""

        def per_file(key):
            def values(params, tail):
                if tail and not dump.multiproc:
                    return f"Cannot use dump_modify {key} without % in dump file name"
                return (Int(gt=0, message=ILLEGAL_MODIFY),)
            return Keyword(key, values, meta=("N",), doc="one process writes one file whatever N")

        return (
            Keyword("append", MODIFY_YES_NO, default="no", doc="append to the file instead of writing it anew"),
            Keyword("buffer", MODIFY_YES_NO, doc="yes only for the styles that allow it"),
            Keyword("every", DumpEvery(), doc="steps between snapshots, or an equal-style variable"),
            Keyword("first", MODIFY_YES_NO, default="no", doc="a snapshot at the first step of the run"),
            per_file("fileper"),
            per_file("nfile"),
            Keyword("flush", MODIFY_YES_NO, default="yes", doc="flush the file after each snapshot"),
            Keyword("format", Word(), meta=("format|none",), doc="a C format for the whole line"),
            Keyword("pad", Int(ge=0, message=ILLEGAL_MODIFY), default=0,
                    doc="digits the step of a '*' file name is padded to"),
            Keyword("sort", SortKey(), default="off", missing="Illegal sort buffer command",
                    doc="the order of the atoms: off, id, or column N (-N: descending)"),
        )

    _modify_signature = None

    @classmethod
    def modify_signature(cls, dump=None):
        """The signature of ``dump_modify ID ...`` for this style (the keywords' order: the
        style's override the shared ones of the same name)."""
        table = {k.name: k for k in cls.modify_keywords(dump)}
        return Signature(f"dump_modify ({cls.style_name or 'any style'})", keywords=tuple(table.values()),
                         messages=Messages(missing=ILLEGAL_MODIFY, unknown=ILLEGAL_MODIFY))

    def modify(self, cmd, words):
        """Dump::modify_params: the keywords of ``modify_signature``, applied in the line's order."""
        if self._modify_signature is None:
            self._modify_signature = self.modify_signature(self)
        params = self._modify_signature.parse(words, cmd, cmd.error)
        if not params.given:
            raise cmd.error(ILLEGAL_MODIFY)
        for key, value in params.sequence:
            self.modify_apply(cmd, key, value)

    def modify_apply(self, cmd, key, value):
        """One keyword of dump_modify; a style applies its own and hands the others here."""
        if key in ("append", "first", "flush"):
            setattr(self, "flush_flag" if key == "flush" else key, value == "yes")
        elif key == "buffer":
            self.buffer = value == "yes"
            if self.buffer and not self.buffer_allow:
                raise cmd.error("Dump_modify buffer yes not allowed for this style")
        elif key == "every":
            self.every, self.every_variable = (0, value) if isinstance(value, str) else (value, None)
        elif key == "format":
            self.modify_format(cmd, value)
        elif key == "pad":
            self.padflag = value
        elif key == "sort":
            self.sort_key = None if value == "off" else value
        # fileper, nfile: one process writes one file whatever the grouping

    def modify_format(self, cmd, value):
        """LIGGGHTS 3.8 takes one string, the format of a whole line (``none`` resets it)."""
        if value != "none":
            check_format(value, "dump_modify format")
        self.format_user = None if value == "none" else value


MODIFY_YES_NO = Choice("yes", "no", message=ILLEGAL_MODIFY)


class DumpEvery(Value):
    """dump_modify every: N > 0, or ``v_name``, an equal-style variable that gives the next step."""

    meta = "N|v_name"

    def read(self, word):
        if word.startswith("v_"):
            return word[2:]
        every = numbers.inumeric(word)
        if every <= 0:
            raise DeckError(ILLEGAL_MODIFY)
        return every


class SortKey(Value):
    """SortBuffer's ``sort off|id|N|-N``: off, id, or a signed 1-based column number."""

    meta = "off|id|N"

    def read(self, word):
        if word in ("off", "id"):
            return word
        col = numbers.inumeric(word)
        if col == 0:
            raise DeckError(ILLEGAL_MODIFY)
        return col


class AtomDump(Dump):
    """The per-atom part of dump custom and dump custom/vtk: which atoms, which values, which order.

    ``wording`` is the name LIGGGHTS uses in the error messages of the style ("dump custom" for
    dump_custom.cpp, "dump particle" for the VTK style, which is built on dump_particle.cpp).
    """

    wording = "dump custom"

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.clearstep = True
        self.region = None
        self.thresholds = []  # (getter, op, value)
        self.typenames = None  # dump_modify element

    # ---- values --------------------------------------------------------------------------------
    def atom_getter(self, name, cmd, wording=None):
        """``(kind, getter)`` for one dump field; ``getter()`` gives the value of every atom.

        ``kind`` is "int", "double" or "string" (element names).
        """
        wording = wording or self.wording
        sim = self.sim

        def comp(k, get):
            return lambda: get(sim.atoms)[:, k]

        simple = {
            "id": ("int", lambda: sim.atoms.tag),
            "type": ("int", lambda: sim.atoms.type),
            "element": ("string", lambda: sim.atoms.type),
            "mass": ("double", lambda: sim.atoms.rmass),
            "radius": ("double", lambda: sim.atoms.radius),
            "diameter": ("double", lambda: 2.0 * sim.atoms.radius),
            "density": ("double", lambda: sim.atoms.density),
        }
        if name in simple:
            return simple[name]
        vectors = {"": lambda a: a.x, "v": lambda a: a.v, "f": lambda a: a.f,
                   "omega": lambda a: a.omega, "tq": lambda a: a.torque}
        for prefix, get in vectors.items():
            for k, c in enumerate("xyz"):
                if name == (prefix + c if prefix else c):
                    return "double", comp(k, get)
        for k, c in enumerate("xyz"):
            if name == "i" + c:
                return "int", lambda k=k: sim.atoms.image[:, k]
            if name == c + "s":
                return "double", lambda k=k: self._scaled(k)
            if name == c + "u":
                return "double", lambda k=k: self._unwrapped(k)
            if name == c + "su":
                return "double", lambda k=k: self._scaled_unwrapped(k)
        if name in UNALLOCATED:
            raise cmd.error("Dumping an atom property that isn't allocated")
        if name.startswith(("c_", "f_")):
            return "double", self._reference_getter(name, cmd, wording)
        if name.startswith("v_"):
            return "double", self._variable_getter(name[2:], cmd, wording)
        return None

    def _scaled(self, k):
        lo, hi = box_bounds(self.sim)
        inv = 1.0 / (hi[k] - lo[k])
        return (self.sim.atoms.x[:, k] - lo[k]) * inv

    def _unwrapped(self, k):
        lo, hi = box_bounds(self.sim)
        # x + ((image & IMGMASK) - IMGMAX) * prd, with the image stored already shifted
        return self.sim.atoms.x[:, k] + self.sim.atoms.image[:, k] * (hi[k] - lo[k])

    def _scaled_unwrapped(self, k):
        # (x - lo)/prd + (image & IMGMASK) - IMGMAX: the shifted image is added, then IMGMAX removed
        return (self._scaled(k) + (self.sim.atoms.image[:, k] + IMGMAX)) - IMGMAX

    def _reference_getter(self, name, cmd, wording):
        kind = "compute" if name[0] == "c" else "fix"
        suffix = name[2:]
        index = 0
        if "[" in suffix:
            if not suffix.endswith("]"):
                raise cmd.error(f"Invalid attribute in {wording} command")
            suffix, _, rest = suffix.partition("[")
            index = int(rest[:-1]) if rest[:-1].isdigit() else 0
        cap = wording[0].upper() + wording[1:]
        if kind == "compute":
            obj = self.sim.computes.get(suffix)
            if obj is None:
                raise cmd.error(f"Could not find {wording} compute ID")
        else:
            obj = self.sim.find_fix(suffix)
            if obj is None:
                raise cmd.error(f"Could not find {wording} fix ID")
        if not getattr(obj, "peratom_flag", False):
            raise cmd.error(f"{cap} {kind} does not compute per-atom info")
        cols = getattr(obj, "size_peratom_cols", 0)
        verb = "calculate" if kind == "compute" else "compute"
        if index == 0 and cols > 0:
            raise cmd.error(f"{cap} {kind} does not {verb} per-atom vector")
        if index > 0 and cols == 0:
            raise cmd.error(f"{cap} {kind} does not {verb} per-atom array")
        if index > cols:
            raise cmd.error(f"{cap} {kind} vector is accessed out-of-range")

        def get():
            if kind == "compute" and hasattr(obj, "compute_peratom"):
                obj.compute_peratom()
            if index == 0:
                return np.asarray(obj.vector_atom, dtype=np.float64)
            return np.asarray(obj.array_atom, dtype=np.float64)[:, index - 1]

        return get

    def _variable_getter(self, vname, cmd, wording):
        ctx = self.sim.ctx
        table = getattr(ctx, "variables", None)
        cap = wording[0].upper() + wording[1:]
        if table is not None:
            if vname not in table:
                raise cmd.error(f"Could not find {wording} variable name")
            if table[vname].style != "atom":
                raise cmd.error(f"{cap} variable is not atom-style variable")

        def get():
            evaluate = getattr(ctx, "atom_variable", None)
            if evaluate is None:
                raise cmd.error("Atom-style variables in dumps are not supported by pyliggghts")
            return np.asarray(evaluate(vname, self.groupbit), dtype=np.float64)

        return get

    # ---- selection and order -----------------------------------------------------------------
    def selection(self):
        """Indices of the atoms this snapshot writes, in the order it writes them."""
        atoms = self.sim.atoms
        choose = (atoms.mask & self.groupbit) != 0 if self.group != "all" else np.ones(atoms.n, bool)
        if self.region is not None:
            choose &= region_match(self.region, atoms.x)
        for getter, op, value in self.thresholds:
            choose &= op(getter(), value)
        idx = np.flatnonzero(choose)
        return self.sort_selection(idx)

    def sort_selection(self, idx):
        if self.sort_key is None or len(idx) < 2:
            return idx
        if self.sort_key == "id":
            keys = self.sim.atoms.tag[idx]
            return idx[np.argsort(keys, kind="stable")]
        col = abs(self.sort_key)
        keys = np.asarray(self.sort_column(col), dtype=np.float64)[idx]
        order = np.argsort(keys, kind="stable") if self.sort_key > 0 else np.argsort(-keys, kind="stable")
        return idx[order]

    def sort_column(self, col):
        """Values of the 1-based output column ``col`` for every atom (dump_modify sort N)."""
        if col > len(self.fields):
            raise self.cmd.error("Dump sort column is invalid")
        kind, getter = self.atom_getter(self.fields[col - 1], self.cmd)
        return getter()

    # ---- dump_modify keywords of the per-atom styles -------------------------------------------
    @staticmethod
    def modify_keywords(dump):
        def element(params, tail):  # one name per atom type
            return tuple(Word().when_missing(dump.element_mismatch) for _ in range(dump.ntypes()))

        def thresh(params, tail):  # 'none', or an attribute, an operator and a value
            return (Word(),) if tail[:1] == ("none",) else (Word(), Word(), Float())

        return Dump.modify_keywords(dump) + (
            Keyword("region", Word(), meta=("region-ID|none",), doc="only the atoms in the region"),
            Keyword("element", element, meta=("name1", "name2", "..."), doc="one name per atom type"),
            Keyword("thresh", thresh, repeat="list", meta=("attribute", "operator", "value|none"),
                    doc="only the atoms whose attribute compares so with the value"),
        )

    def modify_apply(self, cmd, key, value):
        if key == "region":
            if value == "none":
                self.region = None
                return
            region = getattr(self.sim, "regions", {}).get(value)
            if region is None:
                raise cmd.error("Dump_modify region ID does not exist")
            self.region = region
        elif key == "element":
            self.typenames = list(value)
        elif key == "thresh":
            self.modify_thresh(cmd, value)
        else:
            super().modify_apply(cmd, key, value)

    def modify_thresh(self, cmd, value):
        if value == ("none",):
            self.thresholds = []
            return
        attribute, operator_word, number = value
        found = self.atom_getter(attribute, cmd, "dump modify")
        if found is None or found[0] == "string":
            raise cmd.error("Invalid dump_modify threshhold operator")
        op = THRESH_OPS.get(operator_word)
        if op is None:
            raise cmd.error("Invalid dump_modify threshhold operator")
        self.thresholds.append((found[1], op, number))

    element_mismatch = "Dump modify element names do not match atom types"

    def ntypes(self):
        ntypes = getattr(self.sim, "ntypes", None)
        if ntypes is None:
            ntypes = int(self.sim.atoms.type.max()) if self.sim.atoms.n else 1
        return int(ntypes)

    def element_names(self, types):
        names = self.typenames or ["C"] * self.ntypes()
        table = np.array([""] + list(names), dtype=object)
        return table[np.asarray(types, dtype=np.int64)].tolist()


# ---- the VTK styles ------------------------------------------------------------------------------
SUFFIXES = {"vtk": ".vtk", "vtp": ".vtp", "vtu": ".vtu", "pvtp": ".pvtp", "pvtu": ".pvtu"}


class VtkDump:
    """Mixin for Dump subclasses that write one legacy VTK file per snapshot."""

    allowed = ("vtk",)  # LIGGGHTS' allowed extensions of the style, in its order
    percent_allowed = False

    def allowed_suffixes(self):
        return [SUFFIXES[a] for a in self.allowed]

    def vtk_init(self, cmd):
        self.vtk_binary = False
        self.vtk_compressor = None
        dot = self.filename.rfind(".")
        suffix = self.filename[dot:] if dot >= 0 else ""
        listed = " ".join(self.allowed_suffixes())
        if len(suffix) not in (4, 5):
            raise cmd.error(f"dump {self.style}: Could not find allowed filetype for writing of VTK file. "
                            f"Allowed file extensions for this dump style are: {listed}")
        serial = len(suffix) == 4
        if suffix not in self.allowed_suffixes():
            kind = "serial" if serial else "parallel"
            raise cmd.error(f"dump {self.style}: Could not find allowed filetype for {kind} writing. "
                            f"Allowed file extensions for this dump style are: {listed}")
        if suffix != ".vtk":
            raise cmd.error(f"dump {self.style}: pyliggghts writes legacy .vtk files only, not {suffix}")

    @staticmethod
    def vtk_keywords():
        """DumpVTK::modify_param's keywords."""
        return (
            Keyword("binary", Choice("yes", "no", message="Illegal dump_modify command [binary]"), default="no",
                    missing="Illegal dump_modify command [binary]", doc="binary VTK files"),
            Keyword("compressor", Choice("zlib", "lz4", "none", message="Illegal dump_modify command [compressor]"),
                    default="none", missing="Illegal dump_modify command [compressor]",
                    doc="turns binary on; legacy .vtk files are not compressed"),
        )

    def modify_vtk(self, cmd, key, value):
        """Apply ``binary`` or ``compressor``; False for another keyword."""
        if key == "binary":
            self.vtk_binary = value == "yes"
        elif key == "compressor":
            self.vtk_compressor = None if value == "none" else value
            if self.vtk_compressor and not self.vtk_binary:
                self.sim.warning("Vtk dump will switch to binary writing as compressor is used")
                self.vtk_binary = True
        else:
            return False
        return True

    def write_file(self, name, data):
        if self.vtk_compressor:
            self.sim.warning("Vtk compressor enabled but data format does not support compression. "
                             "To avoid this message do not use the *.vtk file ending")
        try:
            with self.sim.files.open(name, "wb") as fp:
                fp.write(data)
        except OSError:
            raise self.cmd.error(f"Cannot open dump file {name}") from None

    def record_series(self, name):
        """A dump with ``*`` in its file name keeps each snapshot's time for its ``.vtk.series``
        index (ParaView's time axis is then the simulation's); the index is written at the end of
        each run and when the dump closes."""
        if not self.multifile:
            return
        series = getattr(self, "series", None)
        if series is None:
            series = self.series = {}
        series[name] = self.sim.thermo_keyword("time")  # a file written again keeps its latest time

    def write_series(self):
        from ..io.vtk_series import series_path, write_series

        series = getattr(self, "series", None)
        if series:
            path = series_path(self.filename)
            try:
                write_series(path, list(series.items()))
            except OSError:
                raise self.cmd.error(f"Cannot open dump file {path}") from None

    # a VTK dump keeps no file open between snapshots
    def init(self):
        self.init_style()

    def flush(self):
        self.write_series()

    def close(self):
        self.write_series()


def bounding_box_name(dump, current):
    """DumpCustomVTK::setFileCurrent: the box file beside the particle file.

    ``post/part*.vtk`` at step 100 -> ``post/partboundingBox_100.vtk``; ``post/one.vtk`` ->
    ``post/one_boundingBox.vtk``.
    """
    if dump.multifile:
        star = dump.filename.replace("%", "0", 1).index("*")
        return current[:star] + "boundingBox_" + current[star:]
    stem, ext = os.path.splitext(current)
    return stem + "_boundingBox" + ext

