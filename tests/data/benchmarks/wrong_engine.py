"""A stand-in reference engine that is wrong on purpose: it runs pyliggghts on a copy of the deck
whose gravity is 4 m/s^2 instead of 9.81, so the benchmark's state check must flag the other engine."""

import os
import subprocess
import sys
from pathlib import Path


def main(argv):
    argv = list(argv)
    k = argv.index("-in")
    deck = Path(argv[k + 1])
    wrong = deck.with_name(deck.name + ".wrong")
    wrong.write_text(deck.read_text().replace("gravity 9.81", "gravity 4.0"))
    argv[k + 1] = str(wrong)
    return subprocess.call([sys.executable, "-m", "pyliggghts", *argv], env=dict(os.environ))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
