"""The bad-line cases: ``in.base`` is a small valid deck, and each case of ``cases.txt`` replaces
one of its lines.  ``generate.py`` records what Debian's LIGGGHTS says about each case in
``expected.txt`` (name, the deck line it stopped at, its message), which the tests compare with
pyliggghts' run and dry run."""

import re
import shutil
import subprocess
from pathlib import Path

HERE = Path(__file__).resolve().parent
BASE = HERE / "in.base"
EXPECTED = HERE / "expected.txt"
INPUTS = ("data.two", "plane.stl")
# LIGGGHTS' error line: the message, then the C++ source file and line that raised it
ERROR = re.compile(r"ERROR(?: on proc \d+)?: (.*?)(?: \([^()]*:\d+\))?\s*\Z")


def cases():
    """(name, line, text) of every case of cases.txt."""
    out = []
    for row in (HERE / "cases.txt").read_text().splitlines():
        if row and not row.startswith("#"):
            name, line, text = row.split("\t")
            out.append((name, int(line), text))
    return out


def expected():
    """name -> (line, message), as recorded from LIGGGHTS."""
    out = {}
    for row in EXPECTED.read_text().splitlines():
        name, line, message = row.split("\t")
        out[name] = (int(line), message)
    return out


def deck_text(line, text):
    lines = BASE.read_text().splitlines()
    lines[line - 1] = text
    return "\n".join(lines) + "\n"


def prepare(workdir, line, text):
    """The deck of one case, with its data and mesh files and an empty post/ folder, in workdir."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for name in INPUTS:
        shutil.copy(HERE / name, workdir / name)
    (workdir / "post").mkdir(exist_ok=True)
    deck = workdir / "in.deck"
    deck.write_text(deck_text(line, text))
    return deck


def liggghts_error(workdir, line, text, liggghts="liggghts"):
    """(deck line, message) of LIGGGHTS' error on this case, or None when it ran to the end; the
    line is the last deck line LIGGGHTS echoed before the message."""
    deck = prepare(workdir, line, text)
    deck_lines = deck.read_text().splitlines()
    proc = subprocess.run([liggghts, "-in", deck.name, "-echo", "screen", "-log", "none"], cwd=workdir,
                          capture_output=True, text=True, errors="replace", timeout=120)
    at = None
    for out_line in proc.stdout.splitlines() + proc.stderr.splitlines():
        match = ERROR.match(out_line)
        if match:
            return at, match.group(1)
        if out_line in deck_lines:
            at = deck_lines.index(out_line) + 1
    return None
