"""Shared by generate.py (runs Debian's liggghts) and the conformance tests (run pyliggghts).

Each deck ``decks/in.*`` runs in a fresh copy of ``decks/`` with ``-echo screen -log none`` plus
the arguments of its ``# args:`` line and ``PYLIGGGHTS_CONFORMANCE=hello`` in the environment.
The transcript compared is: every screen line after the version banner (echoed deck lines,
substitution steps and printed text), the first ERROR line reduced to its message, then every
file the deck wrote, in name order.
"""

import contextlib
import io
import os
import re
import shlex
import shutil
import subprocess
from pathlib import Path

HERE = Path(__file__).resolve().parent
DECKS = HERE / "decks"
EXPECTED = HERE / "expected"
ENV = {"PYLIGGGHTS_CONFORMANCE": "hello"}
# files LIGGGHTS writes by itself (universe variables leave a lock file behind)
IGNORED_FILES = re.compile(r"(tmp\.lammps\.variable.*|log\.liggghts)\Z")
_ERROR = re.compile(r"ERROR(?: on proc \d+)?: (.*?)(?: \([^()]*:\d+\))?\s*\Z")


def deck_names():
    return sorted(p.name for p in DECKS.glob("in.*"))


def deck_args(name):
    for line in (DECKS / name).read_text().splitlines():
        if line.startswith("# args:"):
            return shlex.split(line[len("# args:") :])
    return []


def normalize(stdout, stderr=""):
    """Screen lines after the banner; the first ERROR (from either stream) becomes 'ERROR: msg'."""
    lines = stdout.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    out = []
    seen_banner = False
    for line in lines:
        if not seen_banner:
            seen_banner = line.startswith("LIGGGHTS (Version")
            continue
        m = _ERROR.match(line)
        if m:
            out.append(f"ERROR: {m.group(1)}")
            return out
        out.append(line)
    for line in stderr.split("\n"):
        m = _ERROR.match(line)
        if m:
            out.append(f"ERROR: {m.group(1)}")
            break
    return out


def written_files(workdir, before):
    out = []
    for path in sorted(Path(workdir).rglob("*")):
        rel = path.relative_to(workdir).as_posix()
        if path.is_file() and rel not in before and not IGNORED_FILES.match(path.name):
            out.append(f"=== file {rel}")
            out += path.read_text(errors="replace").split("\n")
    return out


def prepare(workdir):
    shutil.copytree(DECKS, workdir, dirs_exist_ok=True)
    return {p.relative_to(workdir).as_posix() for p in Path(workdir).rglob("*")}


def transcript_liggghts(name, workdir, liggghts="liggghts"):
    before = prepare(workdir)
    cmd = [liggghts, "-in", name, "-echo", "screen", "-log", "none", *deck_args(name)]
    if shutil.which("stdbuf"):
        # LIGGGHTS aborts through MPI on some errors; line buffering keeps what it printed
        cmd = ["stdbuf", "-oL", *cmd]
    proc = subprocess.run(
        cmd,
        cwd=workdir,
        env={**os.environ, **ENV},
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
        errors="replace",
    )
    return normalize(proc.stdout) + written_files(workdir, before)


def transcript_pyliggghts(name, workdir):
    """Run the deck in this process through the CLI entry point."""
    from pyliggghts import cli

    before = prepare(workdir)
    out, err = io.StringIO(), io.StringIO()
    old_cwd = os.getcwd()
    saved_env = {k: os.environ.get(k) for k in ENV}
    os.environ.update(ENV)
    try:
        os.chdir(workdir)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = cli.main(["-in", name, "-echo", "screen", "-log", "none", *deck_args(name)])
    finally:
        os.chdir(old_cwd)
        for k, v in saved_env.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    lines = normalize(out.getvalue(), err.getvalue()) + written_files(workdir, before)
    return lines, status


def expected(name):
    return (EXPECTED / f"{name}.out").read_text().split("\n")[:-1]


def same(theirs, ours):
    """Line-by-line equality, except that our ERROR message may add detail after LIGGGHTS' text."""
    if len(theirs) != len(ours):
        return False
    for a, b in zip(theirs, ours, strict=True):
        if a == b:
            continue
        if a.startswith("ERROR: ") and b.startswith(a):
            continue
        return False
    return True
