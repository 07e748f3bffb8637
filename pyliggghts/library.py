"""``pyliggghts.LIGGGHTS``: LAMMPS' Python module (``lammps.lammps``) for what pyliggghts has.

    from pyliggghts import LIGGGHTS
    with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
        lmp.file("in.deck")
        x = lmp.extract_atom("x")      # (natoms, 3) view of the positions
        lmp.extract_atom("v")[:] = 0.0  # writes through: the next run starts at rest
        lmp.command("run 1000")

The calls are LAMMPS' (``command``, ``commands_list``, ``commands_string``, ``file``,
``extract_atom``, ``extract_global``, ``get_natoms``, ``extract_compute``, ``extract_fix``,
``extract_variable``, ``set_fix_external_callback``, ``close``), with two differences that come
from pyliggghts being Python: the extract functions return numpy arrays and Python numbers
directly (``lmp.numpy`` is the object itself, for code written as ``lmp.numpy.extract_atom``),
and a deck error raises ``pyliggghts.errors.DeckError``, whose text is the ``ERROR: ...`` line.

A per-atom array is a view of the engine's own storage, valid until the number of atoms changes
(``read_data``, ``create_atoms``, atoms lost through a fixed boundary): take it again after that,
as one takes LAMMPS' pointers again after atoms move between processors.
"""

import numpy as np

from . import __version__
from .errors import DeckError

# LAMMPS' constants of extract_compute / extract_fix / extract_variable
LMP_STYLE_GLOBAL, LMP_STYLE_ATOM, LMP_STYLE_LOCAL = 0, 1, 2
LMP_TYPE_SCALAR, LMP_TYPE_VECTOR, LMP_TYPE_ARRAY = 0, 1, 2
LMP_VAR_EQUAL, LMP_VAR_ATOM, LMP_VAR_VECTOR, LMP_VAR_STRING = 0, 1, 2, 3

# extract_atom names -> the engine's per-atom fields
ATOM_FIELDS = {"x": "x", "v": "v", "f": "f", "omega": "omega", "torque": "torque", "radius": "radius",
               "rmass": "rmass", "density": "density", "type": "type", "mask": "mask", "id": "tag",
               "image": "image"}


class LIGGGHTS:
    """One pyliggghts instance: an interpreter and its simulation, driven from Python.

    ``cmdargs`` are ``liggghts``' command-line flags (``-log``, ``-screen``, ``-echo``, ``-var``;
    ``-in`` is not run: read a deck with ``file()``).  As with ``liggghts``, the log goes to
    ``log.liggghts`` unless ``-log`` says otherwise, and the screen to standard output.
    """

    def __init__(self, name="", cmdargs=None):
        from .cli import parse_args
        from .deck.interpreter import BANNER, Interpreter

        if name:
            raise ValueError("pyliggghts has one build: name must be ''")
        opts = parse_args(list(cmdargs or []))
        if opts.help or opts.list_styles or opts.version or opts.infile is not None:
            raise DeckError("Invalid command-line argument for the Python interface "
                            "(-in, -h, --list-styles and --version belong to the pyliggghts command)")
        self._own_screen = None
        if opts.screen is None:
            screen = None
        elif opts.screen == "none":
            screen = False
        else:
            try:
                screen = self._own_screen = open(opts.screen, "w", encoding="utf-8", errors="surrogateescape")
            except (OSError, ValueError):
                raise DeckError(f"Cannot open screen file {opts.screen}") from None
        self.interp = Interpreter(screen=screen, log=None if opts.log == "none" else opts.log)
        if opts.echo is not None:
            self.interp.echo_screen = opts.echo in ("screen", "both")
            self.interp.echo_log = opts.echo in ("log", "both")
        self.interp.message(BANNER.format(version=__version__))
        for warning in opts.warnings:
            self.interp.warning(warning)
        for var, values in opts.variables:
            self.interp.variables.set_index(var, values)
        for text in opts.commands:
            self.interp.one(text)
        self._ncommand = 0
        self._closed = False

    # ---- running input ------------------------------------------------------------------------
    def _live(self):
        if self._closed:
            raise DeckError("This LIGGGHTS instance is closed")
        return self.interp

    def command(self, cmd):
        """Execute one deck line."""
        interp = self._live()
        self._ncommand += 1
        interp.execute_line(cmd, "<python>", self._ncommand)

    def commands_string(self, text):
        """Execute several lines at once (``&`` continuations, labels and jumps work across them)."""
        self._live().run_text(text, "<string>")

    def commands_list(self, cmdlist):
        """Execute a list of lines, joined as one text (LAMMPS' lammps_commands_list)."""
        self.commands_string("\n".join(cmdlist) + "\n")

    def file(self, path):
        """Read and execute a deck file, as ``-in`` would."""
        interp = self._live()
        import os

        if not os.path.exists(path):
            raise DeckError(f"Cannot open input script {path}")
        interp.run_file(str(path))

    # ---- reading state ------------------------------------------------------------------------
    @property
    def sim(self):
        return self._live().sim

    @property
    def numpy(self):
        """The extract functions already return numpy arrays: ``lmp.numpy`` is ``lmp``."""
        return self

    def get_natoms(self):
        return int(self.sim.atoms.n)

    def extract_atom(self, name):
        """A view of per-atom data (``x``, ``v``, ``f``, ``omega``, ``torque``, ``radius``,
        ``rmass``, ``density``, ``type``, ``mask``, ``id``, ``image``) that reads and writes the
        engine's arrays; None for a name pyliggghts does not store."""
        field = ATOM_FIELDS.get(name)
        if field is None:
            return None
        return getattr(self.sim.atoms, field)

    def extract_global(self, name):
        """A global value by LAMMPS' name; None for one pyliggghts does not have."""
        sim = self.sim
        box = sim.box
        values = {
            "ntimestep": lambda: int(sim.ntimestep),
            "dt": lambda: sim.dt,
            "atime": lambda: sim.ntimestep * (sim.dt or 0.0),
            "natoms": lambda: int(sim.atoms.n),
            "nlocal": lambda: int(sim.atoms.n),
            "nghost": lambda: 0,
            "nmax": lambda: int(sim.atoms.capacity),
            "ntypes": lambda: int(sim.ntypes),
            "units": lambda: sim.units,
            "atom_style": lambda: sim.atom_style,
            "triclinic": lambda: 0,
            "xy": lambda: 0.0, "xz": lambda: 0.0, "yz": lambda: 0.0,
            "periodicity": lambda: [int(b == "p") for b in sim.boundary[:3]],
            "boundary": lambda: tuple(sim.boundary),
            "skin": lambda: sim.neighbor_skin,
        }
        if box is not None:
            lo, hi = box
            values["boxlo"] = lambda: [float(v) for v in lo]
            values["boxhi"] = lambda: [float(v) for v in hi]
            for d, c in enumerate("xyz"):
                values[f"box{c}lo"] = lambda d=d: float(lo[d])
                values[f"box{c}hi"] = lambda d=d: float(hi[d])
        get = values.get(name)
        return None if get is None else get()

    def extract_compute(self, cid, cstyle=LMP_STYLE_GLOBAL, ctype=LMP_TYPE_SCALAR):
        """A compute's global scalar or vector (numpy array), evaluated now; None for what the
        compute does not have (pyliggghts has no per-atom or local computes)."""
        comp = self.sim.computes.get(cid)
        return None if comp is None else _global_value(comp, cstyle, ctype)

    def extract_fix(self, fid, fstyle=LMP_STYLE_GLOBAL, ftype=LMP_TYPE_SCALAR, nrow=-1, ncol=-1):
        """A fix's global scalar, or its vector: element ``nrow`` (from 0) or, with ``nrow`` -1,
        the whole vector as a numpy array."""
        fix = self.sim.find_fix(fid)
        if fix is None:
            return None
        if ftype == LMP_TYPE_VECTOR and nrow >= 0 and fstyle == LMP_STYLE_GLOBAL:
            return float(fix.vector(nrow + 1)) if nrow < fix.size_vector else None
        return _global_value(fix, fstyle, ftype)

    def extract_variable(self, name, group=None, vartype=None):
        """An equal-style variable evaluated now (float), or another style's text (str); None when
        no such variable exists or it is exhausted."""
        interp = self._live()
        variables = interp.variables
        if name not in variables:
            return None
        var = variables[name]
        if var.style == "atom" or vartype == LMP_VAR_ATOM:
            raise DeckError(f"Variable {name}: pyliggghts does not evaluate atom-style variables")
        if var.style == "equal" or vartype == LMP_VAR_EQUAL:
            return variables.value(name)
        return variables.retrieve(name)

    # ---- callbacks ----------------------------------------------------------------------------
    def _external(self, fix_id):
        fix = self.sim.find_fix(fix_id)
        if fix is None or fix.style_name != "external":
            raise DeckError(f"Cannot find fix external with ID {fix_id}")
        return fix

    def set_fix_external_callback(self, fix_id, callback, caller=None):
        """``callback(caller, ntimestep, nlocal, tag, x, fexternal)`` for ``fix ID group external
        pf/callback``: called at post_force every Ncall steps (and at a run's setup); it fills
        ``fexternal`` (nlocal, 3), which the fix adds to the forces every Napply steps."""
        self._external(fix_id).set_callback(callback, caller)

    def fix_external_get_force(self, fix_id):
        """The (nlocal, 3) force array of a fix external (``pf/array``: set it between runs)."""
        return self._external(fix_id).force_array()

    # ---- lifetime -----------------------------------------------------------------------------
    def version(self):
        return __version__

    def close(self):
        """Flush the outputs and close the log (LAMMPS' close); later calls raise."""
        if self._closed:
            return
        self._closed = True
        try:
            self.interp.close()
        finally:
            if self._own_screen is not None:
                self._own_screen.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def _global_value(obj, style, kind):
    if style != LMP_STYLE_GLOBAL:
        return None
    if kind == LMP_TYPE_SCALAR:
        return float(obj.scalar()) if obj.has_scalar else None
    if kind == LMP_TYPE_VECTOR:
        if not obj.size_vector:
            return None
        return np.array([obj.vector(i) for i in range(1, obj.size_vector + 1)], dtype=np.float64)
    return None
