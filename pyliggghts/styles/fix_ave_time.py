"""fix ave/time: time averages of global scalars and vectors (LIGGGHTS' fix_ave_time.cpp).

    fix ID group ave/time Nevery Nrepeat Nfreq value1 value2 ... [keyword args ...]

values: ``c_ID``, ``c_ID[I]``, ``f_ID``, ``f_ID[I]``, ``v_name``; keywords ``mode scalar|vector``,
``ave one|running|window M``, ``start step``, ``off column``, ``overwrite``, ``file path``,
``title1/2/3 text``.

Sampling: on the steps ``Nfreq*k - (Nrepeat-1)*Nevery``, then every ``Nevery`` steps up to
``Nfreq*k``, the values are summed; at ``Nfreq*k`` their mean is combined (one/running/window) and
written.  ``nvalid`` is the next step on which the fix does something; ``setup`` (start of a run)
samples as well when the current step is such a step.  The file is opened and its comment lines
written when the fix is created, each output line is flushed:

    # Time-averaged data for fix ID
    # TimeStep f_piston_m[1] ...          (mode vector: "# TimeStep Number-of-rows" + "# Row ...")
    <step> %g %g ...

``f_ID[i]`` of this fix gives the last averages (mode vector: the first column of row i, not
divided by the number of averaged Nfreq blocks, as in LIGGGHTS).
"""

import numpy as np

from ..deck.signature import Arg, Choice, File, Int, Keyword, Messages, Signature, Value, Word
from ..deck.values import reference
from ..registry import style
from .base import Fix

ONE, RUNNING, WINDOW = "one", "running", "window"
COMPUTE, FIX, VARIABLE = "c", "f", "v"


ILLEGAL = "Illegal fix ave/time command"


class Reference(Value):
    """A value to average: ``c_ID``, ``c_ID[I]``, ``f_ID``, ``f_ID[I]`` or ``v_name``, read by the
    grammar's ``reference`` rule into a ``Ref`` (LIGGGHTS reads the index with ``atoi``); ``None`` for
    a '[' not closed at the end of the word, which LIGGGHTS refuses after the keywords."""

    meta = "c_ID|c_ID[I]|f_ID|f_ID[I]|v_name"

    @staticmethod
    def accepts(word):
        return word[:2] in ("c_", "f_", "v_")

    def read(self, word):
        return reference(word)


def _ave(params, tail):
    """``ave one|running`` or ``ave window M``."""
    kind = Choice(ONE, RUNNING, WINDOW, message=ILLEGAL)
    return (kind, Int(gt=0, message=ILLEGAL)) if tail and tail[0] == WINDOW else (kind,)


SIGNATURE = Signature("fix ave/time", messages=Messages(missing=ILLEGAL, unknown=ILLEGAL), args=(
    Arg("Nevery", Int(), doc="steps between two samples"),
    Arg("Nrepeat", Int(), doc="samples in one average"),
    Arg("Nfreq", Int(), doc="steps between two averages")),
    series=Arg("value", Reference()), keywords=(
    Keyword("file", File(), doc="where the averages are written"),
    Keyword("ave", _ave, default=(ONE,), meta=("one|running|window", "[M]"), doc="how averages combine"),
    Keyword("start", Int(), default=0, doc="the first step that counts"),
    Keyword("mode", Choice("scalar", "vector", message=ILLEGAL), default="scalar"),
    Keyword("off", Int(), repeat="list", doc="a column not averaged"),
    Keyword("overwrite", (), doc="with ave running: keep only the last average in the file"),
    *(Keyword(f"title{k}", Word(), missing="Illegal fix ave/spatial command",  # LIGGGHTS' wording
              doc="a comment line of the file") for k in (1, 2, 3)),
))


@style("fix", "ave/time")
class FixAveTime(Fix):
    signature = SIGNATURE

    def style_error(self, text):
        return self.cmd.error(text)

    def __init__(self, sim, cmd):
        if len(cmd.args) < 7:  # LIGGGHTS counts the words before it looks at the group
            raise cmd.error(ILLEGAL)
        super().__init__(sim, cmd)
        params = self.params
        self.nevery, self.nrepeat, self.nfreq = params.Nevery, params.Nrepeat, params.Nfreq
        self.global_freq = self.nfreq
        self.options(params)

        # values; in vector mode a global array without index stands for all its columns
        self.which, self.ids, self.argindex = [], [], []
        for ref in params.value:
            if ref is None:
                raise cmd.error(ILLEGAL)
            which, ident, index = ref.kind, ref.name, ref.index or 0
            if self.mode == "vector" and which in (COMPUTE, FIX) and index == 0:
                obj = self._source(which, ident)
                cols = getattr(obj, "size_array_cols", 0) if getattr(obj, "size_array_rows", 0) else 0
                if cols:
                    for icol in range(1, cols + 1):
                        self.which.append(which)
                        self.ids.append(ident)
                        self.argindex.append(icol)
                    continue
            self.which.append(which)
            self.ids.append(ident)
            self.argindex.append(index)
        self.nvalues = len(self.which)

        self.offcol = [False] * self.nvalues
        for col in self.offlist:
            if col < 1 or col > self.nvalues:
                raise cmd.error("Invalid fix ave/time off column")
            self.offcol[col - 1] = True

        if self.nevery <= 0 or self.nrepeat <= 0 or self.nfreq <= 0:
            raise cmd.error("Illegal fix ave/time command")
        if self.nfreq % self.nevery or (self.nrepeat - 1) * self.nevery >= self.nfreq:
            raise cmd.error("Illegal fix ave/time command")
        if self.ave != RUNNING and self.overwrite:
            raise cmd.error("Illegal fix ave/time command")
        if self.nvalues == 0:
            raise cmd.error("Illegal fix ave/time command")
        for which, ident, index in zip(self.which, self.ids, self.argindex, strict=True):
            self._check(which, ident, index)

        self.nrows = 0
        if self.mode == "vector":
            for k, (which, ident, index) in enumerate(zip(self.which, self.ids, self.argindex, strict=True)):
                obj = self._source(which, ident)
                length = getattr(obj, "size_vector", 0) if index == 0 else getattr(obj, "size_array_rows", 0)
                if k == 0:
                    self.nrows = length
                elif length != self.nrows:
                    raise cmd.error("Fix ave/time columns are inconsistent lengths")

        # this fix's own global values
        if self.mode == "scalar":
            self.has_scalar = self.nvalues == 1
            self.size_vector = 0 if self.nvalues == 1 else self.nvalues
        else:
            self.size_vector = self.nrows if self.nvalues == 1 else 0
            self.size_array_rows = self.nrows if self.nvalues > 1 else 0
            self.size_array_cols = self.nvalues if self.nvalues > 1 else 0

        self.fp = None
        self.filepos = 0
        if self.file is not None:
            try:
                self.fp = sim.files.open(self.file, "w", encoding="utf-8", newline="\n")
            except OSError:
                raise cmd.error(f"Cannot open fix ave/time file {self.file}") from None
            self._write_comments([ref.word for ref in params.value])

        shape = (self.nvalues,) if self.mode == "scalar" else (self.nrows, self.nvalues)
        self.values = np.zeros(shape)  # LIGGGHTS' vector / array: the current Nfreq block
        self.total = np.zeros(shape)  # vector_total / array_total
        self.window = np.zeros((self.nwindow,) + shape) if self.ave == WINDOW else None
        self.irepeat = 0
        self.iwindow = 0
        self.window_limit = False
        self.norm = 0
        self.nvalid = self.nextvalid()

    # ---- construction helpers ------------------------------------------------------------------
    def options(self, params):
        self.file = params.file
        self.ave = params.ave[0]
        self.nwindow = params.ave[1] if self.ave == WINDOW else 0
        self.startstep = params.start
        self.mode = params.mode
        self.offlist = list(params.off)
        self.overwrite = params.overwrite
        self.title1, self.title2, self.title3 = params.title1, params.title2, params.title3

    def _source(self, which, ident):
        if which == COMPUTE:
            obj = self.sim.computes.get(ident)
            if obj is None:
                raise self.cmd.error("Compute ID for fix ave/time does not exist")
        else:
            obj = self.sim.find_fix(ident)
            if obj is None:
                raise self.cmd.error("Fix ID for fix ave/time does not exist")
        return obj

    def _check(self, which, ident, index):
        cmd = self.cmd
        if which == VARIABLE:
            table = getattr(self.sim.ctx, "variables", None)
            if table is not None:
                if ident not in table:
                    raise cmd.error("Variable name for fix ave/time does not exist")
                if table[ident].style != "equal":
                    raise cmd.error("Fix ave/time variable is not equal-style variable")
            if self.mode == "vector":
                raise cmd.error("Fix ave/time cannot use variable with vector mode")
            return
        obj = self._source(which, ident)
        what = "compute" if which == COMPUTE else "fix"
        has_vector = getattr(obj, "size_vector", 0) > 0
        has_array = getattr(obj, "size_array_rows", 0) > 0
        if self.mode == "scalar":
            if index == 0 and not getattr(obj, "has_scalar", False):
                raise cmd.error(f"Fix ave/time {what} does not calculate a scalar")
            if index and not has_vector:
                raise cmd.error(f"Fix ave/time {what} does not calculate a vector")
            if index and index > obj.size_vector:
                raise cmd.error(f"Fix ave/time {what} vector is accessed out-of-range")
        else:
            if index == 0 and not has_vector:
                raise cmd.error(f"Fix ave/time {what} does not calculate a vector")
            if index and not has_array:
                raise cmd.error(f"Fix ave/time {what} does not calculate an array")
            if index and index > getattr(obj, "size_array_cols", 0):
                raise cmd.error(f"Fix ave/time {what} array is accessed out-of-range")
        if which == FIX and self.nevery % (getattr(obj, "global_freq", 1) or 1):
            raise cmd.error("Fix for fix ave/time not computed at compatible time")

    def _write_comments(self, words):
        fp = self.fp
        lines = [self.title1 if self.title1 is not None else f"# Time-averaged data for fix {self.id}"]
        if self.title2 is not None:
            lines.append(self.title2)
        elif self.mode == "scalar":
            lines.append("# TimeStep" + "".join(f" {w}" for w in words))
        else:
            lines.append("# TimeStep Number-of-rows")
        if self.mode == "vector":
            if self.title3 is not None:
                lines.append(self.title3)
            else:
                cols = "".join(f" {w}_{i}" + (f"[{k}]" if k else "")
                               for w, i, k in zip(self.which, self.ids, self.argindex, strict=True))
                lines.append("# Row" + cols)
        fp.write("".join(line + "\n" for line in lines))
        fp.flush()
        self.filepos = fp.tell()

    # ---- the schedule ----------------------------------------------------------------------------
    def nextvalid(self):
        """The next step on which end_of_step samples (can be this step)."""
        step = self.sim.ntimestep
        nvalid = (step // self.nfreq) * self.nfreq + self.nfreq
        while nvalid < self.startstep:
            nvalid += self.nfreq
        if nvalid - self.nfreq == step and self.nrepeat == 1:
            nvalid = step
        else:
            nvalid -= (self.nrepeat - 1) * self.nevery
        if nvalid < step:
            nvalid += self.nfreq
        return nvalid

    def init(self):
        for which, ident in zip(self.which, self.ids, strict=True):
            if which == VARIABLE:
                table = getattr(self.sim.ctx, "variables", None)
                if table is not None and ident not in table:
                    raise self.cmd.error("Variable name for fix ave/time does not exist")
            else:
                self._source(which, ident)
        if self.nvalid < self.sim.ntimestep:
            self.irepeat = 0
            self.nvalid = self.nextvalid()

    def setup(self):
        self.end_of_step()

    def compiled_part(self, plan):
        # the compiled step records the mesh's force at every step; which values it can record for
        # this fix, the plan checks once every part is in
        plan.add_mesh_force_average(self)

    def end_of_step(self, sample=None):
        """Sample (and at the end of a repeat window, average and write) on a due step.
        ``sample``: the scalar values of this step when the caller already has them (the
        compiled loop's record of the step), else they are looked up."""
        step = self.sim.ntimestep
        if step != self.nvalid:
            return
        if self.irepeat == 0:
            self.values[...] = 0.0
        if self.mode == "scalar":
            for j in range(self.nvalues):
                value = self._scalar_value(j) if sample is None else sample[j]
                if self.offcol[j]:
                    self.values[j] = value
                else:
                    self.values[j] += value
        else:
            for j in range(self.nvalues):
                column = self._column(j)
                if self.offcol[j]:
                    self.values[:, j] = column
                else:
                    self.values[:, j] += column

        self.irepeat += 1
        if self.irepeat < self.nrepeat:
            self.nvalid += self.nevery
            return
        self._close_block(step)

    def end_of_steps(self, first_step, samples):
        """``end_of_step`` on each of the steps first_step, first_step+1, ... with the scalar
        values ``samples[k]`` of step first_step+k (mode scalar; the compiled loop's records).

        The same additions in the same order as one call per step, a window's samples summed
        by one running accumulation (``np.add.accumulate`` adds left to right) instead of a
        Python call per step.
        """
        last = first_step + samples.shape[0] - 1
        sim = self.sim
        now = sim.ntimestep
        while first_step <= self.nvalid <= last:
            take = min(self.nrepeat - self.irepeat, (last - self.nvalid) // self.nevery + 1)
            rows = samples[self.nvalid - first_step + self.nevery * np.arange(take)]
            if self.irepeat == 0:
                self.values[...] = 0.0
            for j in range(self.nvalues):
                if self.offcol[j]:
                    self.values[j] = rows[-1, j]
                else:
                    self.values[j] = np.add.accumulate(np.concatenate(([self.values[j]], rows[:, j])))[-1]
            self.irepeat += take
            step = self.nvalid + self.nevery * (take - 1)
            if self.irepeat < self.nrepeat:
                self.nvalid = step + self.nevery
                continue
            sim.ntimestep = step
            self._close_block(step)
        sim.ntimestep = now

    def _close_block(self, step):
        """The last sample of a repeat window is in: average, combine, write."""
        self.irepeat = 0
        self.nvalid = step + self.nfreq - (self.nrepeat - 1) * self.nevery

        on = np.logical_not(self.offcol)
        self.values[..., on] /= float(self.nrepeat)
        if self.ave == ONE:
            self.total[...] = self.values
            self.norm = 1
        elif self.ave == RUNNING:
            self.total += self.values
            self.norm += 1
        else:
            self.total += self.values
            if self.window_limit:
                self.total -= self.window[self.iwindow]
            self.window[self.iwindow] = self.values
            self.iwindow += 1
            if self.iwindow == self.nwindow:
                self.iwindow = 0
                self.window_limit = True
            self.norm = self.nwindow if self.window_limit else self.iwindow
        off = np.asarray(self.offcol)
        self.total[..., off] = self.norm * self.values[..., off]

        if self.fp is not None:
            self._write(step)

    def _scalar_value(self, j):
        which, ident, index = self.which[j], self.ids[j], self.argindex[j]
        if which == VARIABLE:
            return float(self.sim.ctx.variable_value(ident))
        return float(self.sim.reference(which, ident, index if index else None))

    def _column(self, j):
        which, ident, index = self.which[j], self.ids[j], self.argindex[j]
        obj = self._source(which, ident)
        if index == 0:
            return np.array([obj.vector(i + 1) for i in range(self.nrows)], dtype=np.float64)
        return np.array([obj.array(i + 1, index) for i in range(self.nrows)], dtype=np.float64)

    def _write(self, step):
        fp = self.fp
        if self.overwrite:
            fp.seek(self.filepos)
        mean = (self.total / self.norm).tolist()
        if self.mode == "scalar":
            text = f"{step}" + "".join(f" {v:g}" for v in mean) + "\n"
        else:
            rows = [f"{i + 1}" + "".join(f" {v:g}" for v in row) + "\n" for i, row in enumerate(mean)]
            text = f"{step} {self.nrows}\n" + "".join(rows)
        fp.write(text)
        fp.flush()
        if self.overwrite:
            fp.truncate()

    # ---- values of this fix ----------------------------------------------------------------------
    def scalar(self):
        if self.mode != "scalar" or self.nvalues != 1:
            return super().scalar()
        return float(self.total[0] / self.norm) if self.norm else 0.0

    def vector(self, i):
        if not 1 <= i <= (self.size_vector or 0):
            raise self.cmd.error(f"Fix {self.id} vector is accessed out-of-range")
        if not self.norm:
            return 0.0
        if self.mode == "scalar":
            return float(self.total[i - 1] / self.norm)
        return float(self.total[i - 1, 0])  # LIGGGHTS returns the sum here, not the mean

    def array(self, i, j):
        if not self.norm:
            return 0.0
        return float(self.total[i - 1, j - 1] / self.norm)

    def close(self):
        if self.fp is not None:
            try:
                self.fp.close()
            finally:
                self.fp = None
