"""Copy the tutorials of tests/tutorials.py into tests/data/tutorials/ and write LIGGGHTS' logs
of each, cut at its ``until``: as the deck is, and with the neighbour skin 1.5 times larger.

    python tests/make_reference_tutorials.py [NAME ...]      (LIGGGHTS=path/to/liggghts)
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from tutorials import BY_NAME, SOURCE, TUTORIALS  # noqa: E402

from pyliggghts.crosscheck.deckscan import apply_until  # noqa: E402

NEIGHBOR = re.compile(r"^(neighbor\s+)(\S+)(\s+bin)", re.M)


def cut_deck(work, tut, skin_factor=1.0):
    """Write the deck cut at ``until`` (and its skin scaled) into ``work``."""
    deck = work / tut.deck
    result = apply_until(deck, tut.until)
    text = result.files.get(deck.resolve(), deck.read_text())
    if skin_factor != 1.0:
        text, n = NEIGHBOR.subn(lambda m: f"{m[1]}{float(m[2]) * skin_factor:.6g}{m[3]}", text)
        assert n == 1, tut.name
    deck.write_text(text)


def copy_tutorial(tut, dest):
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy(SOURCE / tut.folder / tut.deck, dest / tut.deck)
    for sub in tut.files:
        shutil.copytree(SOURCE / tut.folder / sub, dest / sub, dirs_exist_ok=True)


def liggghts_log(tut, skin_factor):
    exe = os.environ.get("LIGGGHTS", "liggghts")
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp) / tut.name
        shutil.copytree(tut.data, work, ignore=shutil.ignore_patterns("log_*"))
        (work / "post").mkdir(exist_ok=True)
        cut_deck(work, tut, skin_factor)
        subprocess.run([exe, "-in", tut.deck, "-log", "log.txt"], cwd=work, check=True, capture_output=True)
        return (work / "log.txt").read_text()


def main(names):
    for tut in (BY_NAME[n] for n in names) if names else TUTORIALS:
        copy_tutorial(tut, tut.data)
        (tut.data / "log_liggghts.txt").write_text(liggghts_log(tut, 1.0))
        (tut.data / "log_liggghts_skin.txt").write_text(liggghts_log(tut, 1.5))
        print(f"wrote {tut.data}")


if __name__ == "__main__":
    main(sys.argv[1:])
