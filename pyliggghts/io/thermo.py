"""Thermodynamic output as LIGGGHTS 3.8 prints it (thermo.cpp, finish.cpp).

``Thermo(sim, args, cmd)`` is one ``thermo_style`` (``args`` = its words).  The simulation owns the
schedule (LIGGGHTS' Output): at the setup of a run it prints ``header()`` and then ``line()``, during
the run ``line()`` every ``every`` steps and on the last step, and after the run ``summary(...)``.
``emit_header()``/``emit_line()`` do the printing through ``sim.message`` (and honour
``thermo_modify flush``); ``header()`` is None for ``thermo_modify line multi``, which prints no
header.

Styles: ``one`` (LIGGGHTS 3.8's default, ``step atoms ke cpu``), ``multi`` (the same keywords, three
per line) and ``custom``.  LIGGGHTS 3.8 has no temp/press/pe keywords: its ``one`` style is not
LAMMPS' (step temp epair emol etotal press).

Layout (one line): integers ``%8d`` and floats ``%14.8g``, each followed by a space; the header
prints the column names right-aligned in the same widths.  A ``c_ID``/``f_ID``/``v_name`` column is
named by the first 8 characters after the prefix (``f_piston_m[1]`` -> ``piston_m``).
"""

import math
import time

import numpy as np

from ..deck.command import Command
from ..deck.signature import YES_NO, Arg, Choice, Keyword, Messages, Signature, Variants, Word
from ..errors import SimulationError
from ..styles.compute_erotate_sphere import rotational_energy
from ..styles.compute_ke import kinetic_energy
from .cformat import check_format, inumeric, to_python

ONE = "step atoms ke cpu"
IGNORE, WARN, ERROR = "ignore", "warn", "error"
INT, FLOAT, BIGINT = "int", "float", "bigint"

# keyword -> (column name, type); the values are computed in Thermo._value
KEYWORDS = {
    "step": ("Step", BIGINT),
    "elapsed": ("Elapsed", BIGINT),
    "elaplong": ("Elaplong", BIGINT),
    "dt": ("Dt", FLOAT),
    "time": ("Time", FLOAT),
    "cpu": ("CPU", FLOAT),
    "tpcpu": ("T/CPU", FLOAT),
    "spcpu": ("S/CPU", FLOAT),
    "cpuremain": ("CPULeft", FLOAT),
    "part": ("Part", INT),
    "cu": ("Cu", FLOAT),
    "atoms": ("Atoms", BIGINT),
    "ke": ("KinEng", FLOAT),
    "erotate": ("RotEng", FLOAT),
    "vol": ("Volume", FLOAT),
    "density": ("Density", FLOAT),
    "lx": ("Lx", FLOAT),
    "ly": ("Ly", FLOAT),
    "lz": ("Lz", FLOAT),
    "xlo": ("Xlo", FLOAT),
    "xhi": ("Xhi", FLOAT),
    "ylo": ("Ylo", FLOAT),
    "yhi": ("Yhi", FLOAT),
    "zlo": ("Zlo", FLOAT),
    "zhi": ("Zhi", FLOAT),
    "xy": ("Xy", FLOAT),
    "xz": ("Xz", FLOAT),
    "yz": ("Yz", FLOAT),
    "xlat": ("Xlat", FLOAT),
    "ylat": ("Ylat", FLOAT),
    "zlat": ("Zlat", FLOAT),
    "fmax": ("Fmax", FLOAT),
    "fnorm": ("Fnorm", FLOAT),
    "cella": ("Cella", FLOAT),
    "cellb": ("Cellb", FLOAT),
    "cellc": ("Cellc", FLOAT),
    "cellalpha": ("CellAlpha", FLOAT),
    "cellbeta": ("CellBeta", FLOAT),
    "cellgamma": ("CellGamma", FLOAT),
}

FORMAT_ONE = {FLOAT: "%14.8g", INT: "%8d", BIGINT: "%8ld"}
FORMAT_MULTI = {FLOAT: "%14.4f", INT: "%14d", BIGINT: "%14ld"}
MULTI_HEAD = "---------------- Step %8d ----- CPU = %11.4f (sec) ----------------"


def _brackets(cmd, text):
    """Variable::int_between_brackets for ``[i]`` at the start of ``text``: (index, rest)."""
    end = text.find("]")
    if end < 0:
        raise cmd.error("Mismatched brackets in variable")
    inner = text[1:end]
    if inner == "":
        raise cmd.error("Empty brackets in variable")
    if not inner.isdigit():
        raise cmd.error("Non digit character between brackets in variable")
    index = int(inner)
    if index <= 0:
        raise cmd.error("Index between variable brackets must be positive")
    return index, text[end + 1:]


class Field:
    __slots__ = ("keyword", "word", "vtype", "kind", "ident", "index1", "index2", "obj")

    def __init__(self, keyword, word, vtype, kind=None, ident=None, index1=0, index2=0):
        self.keyword = keyword  # the column name
        self.word = word  # the thermo_style word
        self.vtype = vtype
        self.kind = kind  # None (a keyword) or "c", "f", "v"
        self.ident = ident
        self.index1 = index1
        self.index2 = index2
        self.obj = None


ILLEGAL_MODIFY = "Illegal thermo_modify command"
_YES_NO_MODIFY = Choice(*YES_NO.words, message=ILLEGAL_MODIFY)
THERMO_MODIFY = Signature("thermo_modify", messages=Messages(missing=ILLEGAL_MODIFY, unknown=ILLEGAL_MODIFY),
                          keywords=(
    Keyword("lost", Choice(IGNORE, WARN, ERROR, message=ILLEGAL_MODIFY), default=ERROR,
            doc="what a lost atom does"),
    Keyword("norm", _YES_NO_MODIFY, doc="extensive values divided by the atoms (default: yes in lj units)"),
    Keyword("flush", _YES_NO_MODIFY, default="no", doc="flush the output after each thermo line"),
    Keyword("line", Choice("one", "multi", message=ILLEGAL_MODIFY), default="one"),
    Keyword("format", (Word(), Word()), repeat="list", meta=("int|float|N", "format"),
            doc="a C format for the integers, the floats or column N"),
))


class ThermoKeyword(Word):
    """A column of thermo_style custom: a thermo keyword (step, atoms, ke, …) or c_ID, f_ID, v_name
    with their [i] or [i][j].  Each is checked when its column is made (``Thermo._parse``), in
    the line's order, as LIGGGHTS checks them: a missing compute before a later unknown word."""

    meta = "keyword|c_ID|f_ID|v_name"


_PRESET = Arg("ignored", Word(), doc="not read")
THERMO_STYLE = Variants("thermo_style", at=0, missing="Illegal thermo_style command",
                        unknown="Illegal thermo style command", table={
    "one": Signature("thermo_style", args=(Arg("style", Choice("one")),), rest=_PRESET),
    "multi": Signature("thermo_style", args=(Arg("style", Choice("multi")),), rest=_PRESET),
    "custom": Signature("thermo_style", args=(Arg("style", Choice("custom")),),
                        rest=Arg("columns", ThermoKeyword(), missing="Illegal thermo style custom command")),
})


class Thermo:
    def __init__(self, sim, args=("one",), cmd=None):
        args = list(args)
        if cmd is None:
            cmd = Command("thermo_style", tuple(args))
        params = THERMO_STYLE.parse(args, cmd, cmd.error)
        self.sim = sim
        self.cmd = cmd
        self.style = params.variant
        self.lineflag = "multi" if self.style == "multi" else "one"
        words = list(params.columns) if self.style == "custom" else ONE.split()

        self.every = 0  # thermo N; 0 = first and last step of a run only
        self.every_variable = None  # thermo v_name
        self.modified = False
        self.normuserflag = False
        self.normuser = False
        self.lostflag = IGNORE
        self.lostflag_user = False  # thermo_modify lost given: an explicit ignore silences every loss
        self.lostbefore = False
        self.flushflag = False
        self.last_natoms = 0
        self.format_float_user = None
        self.format_int_user = None
        self.format_user = {}  # column index (0-based) -> format
        self.fields = [self._parse(word, cmd) for word in words]
        self.nfield_initial = len(self.fields)
        self.active = list(self.fields)
        self._firstflag = False
        self._last_step = self._last_time = 0.0
        self._last_tpcpu = self._last_spcpu = 0.0
        self.formats = None

    # ---- thermo_style words ------------------------------------------------------------------
    def _parse(self, word, cmd):
        if word in KEYWORDS:
            name, vtype = KEYWORDS[word]
            return Field(name, word, vtype)
        if word[:2] not in ("c_", "f_", "v_"):
            raise cmd.error("Invalid keyword in thermo_style custom command")
        kind = word[0]
        ident = word[2:]
        keyword = ident[:8]  # LIGGGHTS keeps at most 8 characters of the ID, brackets included
        index1 = index2 = 0
        if "[" in ident:
            ident, _, rest = ident.partition("[")
            index1, rest = _brackets(cmd, "[" + rest)
            if rest.startswith("["):
                index2, rest = _brackets(cmd, rest)
        field = Field(keyword, word, FLOAT, kind, ident, index1, index2)
        sim = self.sim
        if kind in "cf":
            what = "compute" if kind == "c" else "fix"
            obj = sim.computes.get(ident) if kind == "c" else sim.find_fix(ident)
            if obj is None:
                raise cmd.error(f"Could not find thermo custom {what} ID")
            cap = "Thermo " + what
            if index1 == 0 and not getattr(obj, "has_scalar", False):
                raise cmd.error(f"{cap} does not compute scalar")
            if index1 > 0 and index2 == 0:
                if not getattr(obj, "size_vector", 0):
                    raise cmd.error(f"{cap} does not compute vector")
                if index1 > obj.size_vector:
                    raise cmd.error(f"{cap} vector is accessed out-of-range")
            if index1 > 0 and index2 > 0:
                rows = getattr(obj, "size_array_rows", 0)
                if not rows:
                    raise cmd.error(f"{cap} does not compute array")
                if index1 > rows or index2 > getattr(obj, "size_array_cols", 0):
                    raise cmd.error(f"{cap} array is accessed out-of-range")
        else:
            table = getattr(sim.ctx, "variables", None)
            if table is not None:
                if ident not in table:
                    raise cmd.error("Could not find thermo custom variable name")
                if table[ident].style != "equal":
                    raise cmd.error("Thermo custom variable is not equal-style variable")
            if index1:
                raise cmd.error("Thermo custom variable cannot be indexed")
        return field

    # ---- thermo_modify -----------------------------------------------------------------------
    def modify(self, cmd, words):
        """thermo_modify's keywords (``THERMO_MODIFY``), in the order the line gives them."""
        params = THERMO_MODIFY.parse(words, cmd, cmd.error)
        if not params.given:
            raise cmd.error(ILLEGAL_MODIFY)
        self.modified = True
        for key, value in params.sequence:
            if key == "lost":
                self.lostflag = value
                self.lostflag_user = True
            elif key == "norm":
                self.normuserflag = True
                self.normuser = value == "yes"
            elif key == "flush":
                self.flushflag = value == "yes"
            elif key == "line":
                self.lineflag = value
            else:
                self.set_format(cmd, *value)
        self.formats = None

    def set_format(self, cmd, what, fmt):
        check_format(fmt, "thermo_modify format")
        if what == "int":
            if "d" not in fmt:
                raise cmd.error("Thermo_modify int format does not contain d character")
            self.format_int_user = fmt
        elif what == "float":
            self.format_float_user = fmt
        else:
            col = inumeric(cmd, what) - 1
            if col < 0 or col >= self.nfield_initial:
                raise cmd.error(ILLEGAL_MODIFY)
            self.format_user[col] = fmt

    # ---- setup of a run ------------------------------------------------------------------------
    def init(self):
        """Thermo::init: normalisation, the Volume column, formats, fix frequencies."""
        sim = self.sim
        if self.normuserflag:
            self.normvalue = self.normuser
        else:
            self.normvalue = sim.units == "lj"
        self.active = list(self.fields)
        if getattr(sim, "box_change", False) and self.style != "custom":
            self.active.append(Field("Volume", "vol", FLOAT))
        formats = []
        for i, field in enumerate(self.active):
            if i in self.format_user:
                fmt = self.format_user[i]
            elif field.vtype == FLOAT and self.format_float_user:
                fmt = self.format_float_user
            elif field.vtype in (INT, BIGINT) and self.format_int_user:
                # LIGGGHTS 3.8 splices "%ld" into the user's int format for bigint columns and
                # prints "%ld" literally; pyliggghts applies the format as the user wrote it
                fmt = self.format_int_user
            else:
                fmt = (FORMAT_ONE if self.lineflag == "one" else FORMAT_MULTI)[field.vtype]
            formats.append(to_python(fmt))
        self.formats = formats
        for field in self.active:
            if field.kind == "c":
                field.obj = sim.computes.get(field.ident)
                if field.obj is None:
                    raise self.cmd.error("Could not find thermo compute ID")
            elif field.kind == "f":
                field.obj = sim.find_fix(field.ident)
                if field.obj is None:
                    raise self.cmd.error("Could not find thermo fix ID")
                freq = getattr(field.obj, "global_freq", 1) or 1
                if self.every % freq:
                    raise self.cmd.error("Thermo and fix not computed at compatible times")
        self.last_natoms = 0

    def header(self):
        """Thermo::header (after init): the column names, or None with ``line multi``."""
        self.init()
        self._firstflag = False
        if self.lineflag == "multi":
            return None
        parts = []
        for field in self.active:
            width = 14 if field.vtype == FLOAT else 8
            parts.append(f"{field.keyword:>{width}} ")
        return "".join(parts)

    def line(self, firststep=None):
        """Thermo::compute: the values at ``sim.ntimestep`` (no trailing newline).

        ``firststep`` is LIGGGHTS' flag (0 for the line printed at the setup of a run, where cpu
        is 0); by default the first line after ``header()`` is that line.
        """
        if self.formats is None:
            self.init()
        if firststep is None:
            firststep = self._firstflag
        self._firstflag = True
        self._flag = bool(firststep)
        natoms = self.lost_check()
        self._normflag = self.normvalue and natoms != 0
        self._natoms = natoms
        out = []
        if self.lineflag == "multi":
            cpu = self._cpu() if self._flag else 0.0
            out.append(MULTI_HEAD % (self.sim.ntimestep, cpu))
        for i, (field, fmt) in enumerate(zip(self.active, self.formats, strict=True)):
            value = self._value(field)
            if field.vtype != FLOAT:
                value = int(value)
            if self.lineflag == "multi":
                if i % 3 == 0:
                    out.append("\n")
                out.append(f"{field.keyword:<8} = " + fmt % value + " ")
            else:
                out.append(fmt % value + " ")
        return "".join(out)

    def emit_header(self):
        text = self.header()
        if text is not None:
            self.sim.message(text)

    def emit_line(self, firststep=None):
        self.sim.message(self.line(firststep))
        if self.flushflag:
            flush = getattr(self.sim.ctx, "flush", None)
            if flush is not None:
                flush()

    # ---- values ------------------------------------------------------------------------------
    def lost_check(self):
        """Thermo::lost_check: fewer atoms than at the last thermo line of this run.

        LIGGGHTS 3.8 recounts its atoms at every exchange of atoms, so its message gives the
        current count as the original one too ("original 2 current 2"); pyliggghts prints the same
        words, and has said which atoms were lost, and when, as it lost them."""
        ntotal = int(self.sim.atoms.n)
        lost = ntotal < self.last_natoms
        self.last_natoms = ntotal
        if not lost or self.lostflag == IGNORE:
            return ntotal
        if self.lostflag == WARN and self.lostbefore:
            return ntotal
        text = f"Lost atoms: original {ntotal} current {ntotal}"
        if self.lostflag == ERROR:
            raise SimulationError(text)
        self.sim.warning(text)
        self.lostbefore = True
        return ntotal

    def _cpu(self):
        return float(self.sim.thermo_keyword("cpu"))

    def _norm(self, value, extensive):
        return value / self._natoms if (self._normflag and extensive) else value

    def _value(self, field):
        sim = self.sim
        if field.kind == "v":
            return float(sim.ctx.variable_value(field.ident))
        if field.kind in ("c", "f"):
            obj = field.obj
            if field.index1 == 0:
                value = sim.reference(field.kind, field.ident, None)
                return self._norm(value, getattr(obj, "extscalar", 0))
            if field.index2 == 0:
                value = sim.reference(field.kind, field.ident, field.index1)
                ext = getattr(obj, "extvector", 0)
                if ext == -1:
                    ext = getattr(obj, "extlist", [0] * field.index1)[field.index1 - 1]
                return self._norm(value, ext)
            value = obj.array(field.index1, field.index2)
            return self._norm(value, getattr(obj, "extarray", 0))
        word = field.word
        step = sim.ntimestep
        if word == "step":
            return step
        if word == "elapsed":
            return step - sim.firststep
        if word == "elaplong":
            return step - getattr(sim, "beginstep", sim.firststep)
        if word == "atoms":
            return sim.atoms.n
        if word == "part":
            return 0
        if word == "cpu":
            return self._cpu() if self._flag else 0.0
        if word in ("tpcpu", "spcpu", "cu"):
            return self._rate(word)
        if word == "cpuremain":
            if not self._flag or step == sim.firststep:
                return 0.0
            return self._cpu() * (sim.laststep - step) / (step - sim.firststep)
        if word == "ke":
            # LIGGGHTS' thermo_kin_eng is a compute ke of group all: the same sum, to the last digit
            return self._norm(kinetic_energy(sim), True)
        if word == "erotate":
            return self._norm(rotational_energy(sim), True)
        if word == "density":
            return float(np.sum(sim.atoms.rmass)) / float(sim.thermo_keyword("vol"))
        if word in ("xy", "xz", "yz"):
            return 0.0
        if word in ("xlat", "ylat", "zlat"):
            spacing = getattr(sim, "lattice_spacing", (1.0, 1.0, 1.0))
            return float(spacing["xyz".index(word[0])])
        if word == "fmax":
            f = sim.atoms.f
            return float(np.max(np.abs(f))) if f.size else 0.0
        if word == "fnorm":
            return math.sqrt(float(np.sum(sim.atoms.f * sim.atoms.f)))
        if word in ("cella", "cellb", "cellc"):
            return float(sim.thermo_keyword("l" + "xyz"["abc".index(word[-1])]))
        if word in ("cellalpha", "cellbeta", "cellgamma"):
            return 90.0
        return float(sim.thermo_keyword(word))

    def _rate(self, word):
        """tpcpu / spcpu / cu: time, steps or atom-steps per CPU second since the last line."""
        step = self.sim.ntimestep
        if word == "tpcpu":
            new_time = step * (self.sim.dt or 0.0)
            if not self._flag:
                value, new_cpu = 0.0, 0.0
            else:
                new_cpu = self._cpu()
                dcpu, dtime = new_cpu - self._last_tpcpu, new_time - self._last_time
                value = dtime / dcpu if dtime > 0.0 and dcpu > 0.0 else 0.0
            self._last_time, self._last_tpcpu = new_time, new_cpu
            return value
        if not self._flag:
            value, new_cpu = 0.0, 0.0
        else:
            new_cpu = self._cpu()
            dcpu = new_cpu - self._last_spcpu
            value = (step - self._last_step) / dcpu if dcpu > 0.0 else 0.0
            if word == "cu":
                value *= self.sim.atoms.n
        self._last_step, self._last_spcpu = step, new_cpu
        return value

    # ---- end of a run --------------------------------------------------------------------------
    def summary(self, loop_seconds, nsteps, integrator=None, natoms=None, timings=None,
                neighbors=None, neighbor_builds=None, dangerous_builds=None):
        """Finish::end: the lines LIGGGHTS prints after a run (one process), without newlines.

        Always the ``Loop time`` line (and the empty line after it).  The rest of LIGGGHTS' block
        needs numbers only the engine knows, taken from the arguments or from ``integrator``
        (attributes ``timings``, ``nneighbors``, ``nbuilds``, ``ndanger``):

        * ``timings`` {"pair", "neigh", "comm", "output"} (seconds): the ``Pair/Neigh/Comm/Outpt/
          Other time (%)`` lines;
        * ``neighbors`` (entries of the pair list): the ``Nlocal/Nghost/Neighs`` statistics and the
          ``Total # of neighbors`` / ``Ave neighs/atom`` lines;
        * ``neighbor_builds``, ``dangerous_builds``: the last two lines.
        """
        if integrator is not None:
            timings = timings if timings is not None else getattr(integrator, "timings", None)
            neighbors = neighbors if neighbors is not None else getattr(integrator, "nneighbors", None)
            if neighbor_builds is None:
                neighbor_builds = getattr(integrator, "nbuilds", None)
            if dangerous_builds is None:
                dangerous_builds = getattr(integrator, "ndanger", None)
        natoms = self.sim.atoms.n if natoms is None else natoms
        lines = [f"Loop time of {loop_seconds:g} on 1 procs for {nsteps} steps with {natoms} atoms, "
                 f"finish time {time.ctime()}", ""]
        if timings is not None:
            total = loop_seconds if loop_seconds != 0.0 else 1.0
            parts = [("Pair ", timings.get("pair", 0.0)), ("Neigh", timings.get("neigh", 0.0)),
                     ("Comm ", timings.get("comm", 0.0)), ("Outpt", timings.get("output", 0.0))]
            other = loop_seconds - sum(t for _, t in parts)
            lines.append("")
            for label, seconds in parts + [("Other", other)]:
                lines.append(f"{label} time (%) = {seconds:g} ({seconds / total * 100.0:g})")
            lines.append("")
        if neighbors is not None:
            histo = "Histogram: 1 0 0 0 0 0 0 0 0 0"  # one process: every value in the first bin
            for label, value in (("Nlocal:", natoms), ("Nghost:", 0), ("Neighs:", neighbors)):
                lines.append(f"{label:<10} {value:g} ave {value:g} max {value:g} min")
                lines.append(histo)
            lines.append("")
            if neighbors < 2.0e9:
                lines.append(f"Total # of neighbors = {int(neighbors)}")
            else:
                lines.append(f"Total # of neighbors = {neighbors:g}")
            if natoms > 0:
                lines.append(f"Ave neighs/atom = {neighbors / natoms:g}")
        if neighbor_builds is not None or dangerous_builds is not None:
            lines.append(f"Neighbor list builds = {neighbor_builds or 0}")
            lines.append(f"Dangerous builds = {dangerous_builds or 0}")
        return lines


def get_thermo(sim, cmd=None):
    """The simulation's Thermo, creating LIGGGHTS' default (style one) on first use."""
    if sim.thermo is None:
        sim.thermo = Thermo(sim, ["one"], cmd or Command("thermo_style", ("one",)))
    return sim.thermo
