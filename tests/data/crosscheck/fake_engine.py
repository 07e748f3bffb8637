"""A stand-in engine for crosscheck's tests: takes LIGGGHTS' flags, obeys a tiny deck language.

    copy SRC DST     copy a file of the deck's folder to an output path
    thermo SRC       append SRC (thermo blocks) to the log
    vars DST         write the -var values it received, one 'name value' per line
    fail MESSAGE     print 'ERROR: MESSAGE (fake_engine.py:1)' on stdout and exit 1
    sleep SECONDS    wait
Every other line (LIGGGHTS commands such as run or dump) is ignored.  ${name} is replaced by
-var values.
"""

import re
import shutil
import sys
import time
from pathlib import Path


def main(argv):
    deck = log = None
    variables = {}
    i = 0
    while i < len(argv):
        if argv[i] == "-in":
            deck, i = argv[i + 1], i + 2
        elif argv[i] == "-log":
            log, i = argv[i + 1], i + 2
        elif argv[i] == "-var":
            variables[argv[i + 1]] = argv[i + 2]
            i += 3
        elif argv[i] == "-echo":
            i += 2
        else:
            print(f"unknown flag {argv[i]}", file=sys.stderr)
            return 2
    logfile = open(log, "w") if log and log != "none" else None
    if logfile:
        logfile.write("fake engine\n")
    for raw in Path(deck).read_text().splitlines():
        line = re.sub(r"\$\{(\w+)\}", lambda m: variables.get(m.group(1), ""), raw.split("#")[0])
        words = line.split()
        if not words:
            continue
        if words[0] == "copy":
            Path(words[2]).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(words[1], words[2])
        elif words[0] == "thermo" and logfile:
            logfile.write(Path(words[1]).read_text())
        elif words[0] == "vars":
            Path(words[1]).write_text("".join(f"{k} {v}\n" for k, v in variables.items()))
        elif words[0] == "fail":
            print(f"ERROR: {' '.join(words[1:])} (fake_engine.py:1)")
            return 1
        elif words[0] == "sleep":
            time.sleep(float(words[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
