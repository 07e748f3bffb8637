"""The dry run (``pyliggghts check DECK``, ``pyliggghts -in DECK --dry-run``): the whole deck is
read as a run reads it, nothing is integrated, nothing is written.

The deck language runs as in a run (variables, loops, if/jump, include, labels), every command
builds its command and style objects as in a run, and the data and mesh files are read.  What
differs is kept in the simulation (``sim.dry_run``, ``sim.files``) and in this interpreter:

* a ``run`` makes its own checks and LIGGGHTS' set-up checks (``Simulation.init_run``: every
  style's ``init``, the thermo columns, the neighbour bins), then moves the step counter to the
  run's end; the atoms stay where they are, and no kernel is compiled or called;
* no file or folder is made (``io/output_files.DryOutputFiles``), no log opened, no shell
  command run; a file that could not be made (its folder missing) is still an error;
* an error does not stop the deck: each is reported as ``ERROR: ... (file:line)`` on standard
  error, and the deck goes on at the next line.

Values that only a run gives (kinetic energy, forces, positions after the steps) are those of
the atoms as read, so a deck that branches on them may take another branch than in a run.
"""

import os
import sys

from ..errors import DeckError
from ..io.output_files import DryOutputFiles
from .interpreter import Interpreter

# a deck that loops on a value only a run changes (``if "${ke} > 1e-6" then "jump SELF"``)
# would loop for ever without the steps: the dry run stops after this many lines
MAX_LINES = 1_000_000


class LineLimit(Exception):
    """The dry run read MAX_LINES lines."""


class DryRun(Interpreter):
    """An Interpreter that reports every error and goes on; ``errors`` lists them."""

    def __init__(self, report=None, out=None, sim=None):
        if sim is None:
            from ..engine.simulation import Simulation

            sim = Simulation()
        sim.dry_run = True
        sim.files = DryOutputFiles()
        super().__init__(sim=sim, screen=False, log=None)
        self.report = sys.stderr if report is None else report
        self.out = sys.stdout if out is None else out  # warnings and the summary
        self.errors = []
        self.warnings = []
        self.runs = 0
        self.lines = 0

    # ---- reporting --------------------------------------------------------------------------
    def record(self, err):
        self.errors.append(err)
        self.report.write(f"{err}\n")
        self.report.flush()

    def warning(self, text):
        self.warnings.append(text)
        self.out.write(f"WARNING: {text} ({self.current_file}:{self.current_line})\n")

    def set_log(self, path, append=False):
        """``log file``: no log is opened, but one that could not be is an error."""
        self.close_log()
        if path != "none":
            try:
                self.sim.files.open(path, "a" if append else "w").close()
            except (OSError, ValueError):
                raise DeckError(f"Cannot open logfile {path}") from None

    # ---- reading ----------------------------------------------------------------------------
    def loop(self):
        depth = len(self.files) - 1
        while len(self.files) > depth and not self.done:
            try:
                super().loop()
            except DeckError as err:  # a label not found: reported at the jump that looked for it
                self.label_active = False
                self.record(err)

    def execute_line(self, text, file="<input>", line=0):
        self.lines += 1
        if self.lines > MAX_LINES:
            raise LineLimit()
        try:
            super().execute_line(text, file, line)
        except DeckError as err:
            self.record(err.located(file, line))

    # ---- runs -------------------------------------------------------------------------------
    def dry_steps(self, sim, nsteps, upto=False, pre=True, post=True, every=None, commands=(), ctx=None):
        """What the run command hands its steps to in a dry run (commands/run.py)."""
        from ..engine import verlet

        verlet.run(sim, nsteps, upto=upto, pre=pre, post=post, every=every, commands=commands, ctx=self,
                   chunk=set_up_only)
        self.runs += 1


def set_up_only(sim, nsteps):
    """A run's set-up checks (LIGGGHTS' init and setup before the first step), then its last step
    as the current one."""
    from ..engine.verlet import Verlet
    from ..io.schedule import OutputSchedule

    sim.init_run()
    schedule = OutputSchedule(sim)
    schedule.check()
    schedule.thermo.init()
    Verlet(sim).check_bins()
    sim.firststep = sim.ntimestep
    sim.laststep = sim.ntimestep + nsteps
    sim.ntimestep = sim.laststep


def check_deck(path, variables=(), report=None, out=None, commands=()):
    """Dry-run the deck at ``path`` (None: standard input; ``variables``: (name, [values]) as
    ``-var`` gives them; ``commands``: lines run before the deck, as ``-package`` gives them);
    returns the DryRun, whose ``errors`` are what it found."""
    interp = DryRun(report=report, out=out)
    cwd = os.getcwd()  # a deck's `shell cd` moves the process: the caller gets its folder back
    try:
        for name, values in variables:
            interp.variables.set_index(name, list(values))
        for text in commands:
            interp.one(text)
        if path is None:
            interp.run_text(sys.stdin.read(), "<stdin>")
        elif not os.path.isfile(path):
            raise DeckError(f"Cannot open input script {path}")
        else:
            interp.run_file(path)
    except DeckError as err:
        interp.record(err)
    except LineLimit:
        interp.record(DeckError(f"The dry run stopped after {MAX_LINES} deck lines: the deck may loop on a "
                                "value that only a run changes"))
    finally:
        os.chdir(cwd)
        interp.close()
    return interp


def summary(interp, path):
    """The dry run's last line on standard output."""
    runs = f"{interp.runs} run" + ("" if interp.runs == 1 else "s")
    errors = len(interp.errors)
    found = "no errors" if not errors else f"{errors} error" + ("" if errors == 1 else "s")
    skipped = len(interp.sim.files.skipped)
    shell = f", {skipped} shell command{'' if skipped == 1 else 's'} not run" if skipped else ""
    return f"{path}: {interp.lines} lines executed, {runs} set up (not integrated){shell}, {found}"


def main(argv):
    """``pyliggghts check DECK [liggghts' flags]``: exit status 1 when the dry run found an error."""
    from ..cli import parse_args

    if not argv or argv[0] in ("-h", "--help"):
        sys.stdout.write("Usage: pyliggghts check DECK [-var NAME VALUE ...] [-package ...]\n"
                         "Reads the whole deck as a run would, integrates nothing, writes no file, and "
                         "reports every error (docs/dry-run.md).\n")
        return 0 if argv else 1
    try:
        opts = parse_args(["-in", argv[0], *argv[1:]])
    except DeckError as err:
        print(err, file=sys.stderr)
        return 1
    return dry_run(opts)


def dry_run(opts):
    """The dry run of the command line's deck (``-in``, or standard input)."""
    from ..numba_support import hide_optional_imports

    hide_optional_imports()  # as a run loads numba (cli._load_numba): what no kernel needs, unread
    interp = check_deck(opts.infile, opts.variables, commands=opts.commands)
    interp.out.write(summary(interp, opts.infile or "<stdin>") + "\n")
    return 1 if interp.errors else 0
