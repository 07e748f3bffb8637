"""Run one deck through one engine in a scratch copy of the deck's folder.

This is the machinery ``crosscheck`` (and later ``chart``) shares: :func:`run_engine` copies the
deck's directory tree, optionally truncates its runs (``--until``), runs the engine as a subprocess
with LIGGGHTS' command-line flags (``-in``, ``-echo none``, ``-log``, ``-var``) and returns what it
wrote.
"""

from __future__ import annotations

import fnmatch
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .deckscan import ScanError, apply_until, output_patterns

__all__ = [
    "CrosscheckError",
    "Engine",
    "RunResult",
    "liggghts_engine",
    "prepare_scratch",
    "pyliggghts_engine",
    "run_engine",
]

SCRATCH_MARKER = ".crosscheck-scratch"
# log files of earlier runs in a deck's folder: never inputs, so not copied
OLD_LOGS = ("log.liggghts", "log.pyliggghts", "log.lammps")
SKIP_DIRS = (".git", "__pycache__", ".pytest_cache", ".ruff_cache")


class CrosscheckError(Exception):
    """A usage or set-up problem: printed as ``ERROR: ...``, exit status 2."""


@dataclass(frozen=True)
class Engine:
    """How to start one engine: an argv prefix that accepts LIGGGHTS' command-line flags."""

    name: str
    command: tuple[str, ...]
    log_name: str

    def argv(self, deck: str, vars_: Sequence[tuple[str, str]] = ()) -> list[str]:
        argv = [*self.command, "-in", deck, "-echo", "none", "-log", self.log_name]
        for name, value in vars_:
            argv += ["-var", str(name), str(value)]
        return argv


def liggghts_engine(path: str | None = None, name: str = "liggghts") -> Engine:
    """Debian's ``liggghts``: the one on PATH, or ``path``; a clear error when it is absent."""
    exe = shutil.which(path or "liggghts")
    if exe is None:
        if path:
            raise CrosscheckError(f"LIGGGHTS executable not found: {path}")
        raise CrosscheckError(
            "liggghts not found on PATH (install Debian's liggghts package, "
            "or give its path with --liggghts PATH)"
        )
    return Engine(name, (exe,), f"log.{name}")


def pyliggghts_engine(command: str | Sequence[str] | None = None, name: str = "pyliggghts") -> Engine:
    """pyliggghts run by this interpreter, or ``command`` (any program with LIGGGHTS' flags)."""
    if command is None:
        return Engine(name, (sys.executable, "-m", "pyliggghts"), f"log.{name}")
    words = shlex.split(command) if isinstance(command, str) else list(command)
    if not words:
        raise CrosscheckError("--pyliggghts needs a command")
    exe = shutil.which(words[0])
    if exe is None:
        raise CrosscheckError(f"command not found: {words[0]}")
    return Engine(name, (exe, *words[1:]), f"log.{name}")


@dataclass
class RunResult:
    returncode: int
    wall_seconds: float
    stdout: str
    stderr: str
    outputs: dict[str, Path]  # relative path -> file, every file the run created or modified
    engine: str = ""
    command: list[str] = field(default_factory=list)
    workdir: Path | None = None
    deck: str = ""  # deck path relative to workdir
    log: Path | None = None
    until_note: str | None = None
    edit_note: str | None = None  # what the ``edit`` hook of run_engine changed in the copy
    timed_out: bool = False
    excluded: list[str] = field(default_factory=list)  # earlier outputs left out of the copy

    @property
    def failed(self) -> bool:
        return self.timed_out or self.returncode != 0

    def error_lines(self) -> list[str]:
        """The ``ERROR`` lines the engine printed (LIGGGHTS prints them on stdout)."""
        lines = [ln.strip() for ln in (self.stderr + "\n" + self.stdout).splitlines()]
        return [ln for ln in lines if ln.startswith("ERROR")]

    def tail(self, n: int = 15) -> str:
        """Last lines of stderr; LIGGGHTS' error lines from stdout when stderr says nothing."""
        err = self.stderr.strip().splitlines()
        if not err:
            err = self.error_lines() or self.stdout.strip().splitlines()
        return "\n".join(err[-n:])


def _engine_of(engine: Engine | str) -> Engine:
    if isinstance(engine, Engine):
        return engine
    if engine == "liggghts":
        return liggghts_engine()
    if engine == "pyliggghts":
        return pyliggghts_engine()
    raise CrosscheckError(f"unknown engine: {engine}")


def prepare_scratch(
    deck: Path, workdir: Path, vars_: Sequence[tuple[str, str]] = (), exclude: Iterable[Path] = ()
) -> list[str]:
    """Copy the deck's folder to ``workdir``; leave out earlier outputs of the deck.

    ``workdir`` must not exist, or be a scratch folder made by an earlier call (it is replaced).
    ``exclude`` names folders never to copy (crosscheck's own output folder).  Returns the relative
    paths of the files left out as earlier outputs.
    """
    deck = Path(deck).resolve()
    src = deck.parent
    workdir = Path(workdir).absolute()
    if workdir.exists():
        if not (workdir / SCRATCH_MARKER).exists():
            raise CrosscheckError(f"{workdir} exists and is not a crosscheck scratch folder")
        shutil.rmtree(workdir)
    resolved_excludes = {Path(p).resolve() for p in exclude} | {workdir.resolve()}
    try:
        patterns, inputs = output_patterns(deck, vars_, cwd=src)
    except (ScanError, OSError):
        patterns, inputs = [], set()
    inputs = {os.path.normpath(p) for p in inputs} | {deck.name}
    left_out: list[str] = []

    def ignore(dirpath: str, names: list[str]) -> set[str]:
        here = Path(dirpath).resolve()
        skipped = set()
        for name in names:
            path = here / name
            rel = os.path.relpath(path, src)
            if path.is_dir():
                if (
                    name in SKIP_DIRS
                    or path.resolve() in resolved_excludes
                    or (path / "crosscheck.json").exists()
                    or (path / SCRATCH_MARKER).exists()
                ):
                    skipped.add(name)
                continue
            if rel in inputs:
                continue
            if rel in OLD_LOGS or any(fnmatch.fnmatchcase(rel, p) for p in patterns):
                skipped.add(name)
                left_out.append(rel)
        return skipped

    shutil.copytree(src, workdir, ignore=ignore)
    (workdir / SCRATCH_MARKER).write_text("scratch copy made by pyliggghts crosscheck\n")
    return sorted(left_out)


def _snapshot(root: Path) -> dict[str, tuple[int, int]]:
    state = {}
    for dirpath, _dirnames, filenames in os.walk(root):
        for name in filenames:
            path = Path(dirpath) / name
            try:
                st = path.stat()
            except OSError:
                continue
            state[os.path.relpath(path, root)] = (st.st_size, st.st_mtime_ns)
    return state


def _kill_group(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def _python_path_env() -> dict[str, str]:
    # the pyliggghts subprocess must import this very checkout, installed or not
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def run_engine(
    engine: Engine | str,
    deck: str | Path,
    workdir: str | Path,
    vars: Sequence[tuple[str, str]] = (),  # noqa: A002 - the name the chart command uses too
    until: int | None = None,
    timeout: float | None = None,
    exclude: Iterable[Path] = (),
    edit: Callable[[Path], str | None] | None = None,
) -> RunResult:
    """Run ``deck`` through ``engine`` in ``workdir`` (a fresh copy of the deck's folder).

    ``vars`` are ``-var NAME VALUE`` pairs; ``until`` truncates the runs of the copy so that the
    engine stops at that step; ``timeout`` (seconds) kills the engine's process group.  ``edit``
    (used by ``chart``) is called with the copy of the deck before ``until`` is applied; it may
    rewrite that file and returns a note of what it changed.
    """
    engine = _engine_of(engine)
    deck = Path(deck)
    if not deck.is_file():
        raise CrosscheckError(f"cannot open input script {deck}")
    workdir = Path(workdir).absolute()
    vars_ = [(str(n), str(v)) for n, v in vars]
    excluded = prepare_scratch(deck, workdir, vars_, exclude)
    local_deck = workdir / deck.name
    until_note = None
    edit_note = edit(local_deck) if edit is not None else None
    if until is not None:
        try:
            truncated = apply_until(local_deck, until, vars_, cwd=workdir)
        except ScanError as exc:
            raise CrosscheckError(str(exc)) from None
        for path, text in truncated.files.items():
            path.write_text(text, encoding="utf-8", errors="surrogateescape")
        until_note = truncated.summary()
    before = _snapshot(workdir)
    argv = engine.argv(deck.name, vars_)
    start = time.perf_counter()
    timed_out = False
    try:
        proc = subprocess.Popen(
            argv,
            cwd=workdir,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            env=_python_path_env(),
            start_new_session=True,
        )
    except OSError as exc:
        raise CrosscheckError(f"cannot start {engine.name} ({argv[0]}): {exc.strerror}") from None
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        _kill_group(proc)
        out, err = proc.communicate()
    except BaseException:
        # Ctrl-C reaches only our process: the engine runs in its own session, so stop it here
        _kill_group(proc)
        proc.wait()
        raise
    wall = time.perf_counter() - start
    after = _snapshot(workdir)
    outputs = {
        rel: workdir / rel
        for rel, state in sorted(after.items())
        if rel != SCRATCH_MARKER and before.get(rel) != state
    }
    log = workdir / engine.log_name
    return RunResult(
        returncode=proc.returncode if not timed_out else -signal.SIGKILL,
        wall_seconds=wall,
        stdout=out.decode("utf-8", "replace"),
        stderr=err.decode("utf-8", "replace"),
        outputs=outputs,
        engine=engine.name,
        command=argv,
        workdir=workdir,
        deck=deck.name,
        log=log if log.exists() else None,
        until_note=until_note,
        edit_note=edit_note,
        timed_out=timed_out,
        excluded=excluded,
    )
