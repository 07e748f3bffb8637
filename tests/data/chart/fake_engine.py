"""A stand-in engine for chart's tests: a harmonic oscillator driven by a LIGGGHTS-like deck.

    python fake_engine.py [--scheme euler|verlet] [--cost SECONDS] -in DECK -log LOG [-var N V]...

It knows ``&`` continuations, ``#`` comments, ``variable NAME index|equal VALUE`` (a number) and
``${NAME}``, and obeys ``timestep DT``, ``thermo N``, ``run N [upto]``, ``fix ID G ave/time E R F v_x file PATH``
(writes x every F steps) and ``dump ID G custom N PATH ...`` (writes x v every N steps).  Other
commands are ignored.  The one "atom" has x'' = -omega^2 x with omega = 2 pi 100 1/s, x(0) = 1,
v(0) = 0, integrated by symplectic Euler or velocity Verlet: both are unstable beyond
omega dt = 2 (dt > 3.18e-3 s).  When |x| exceeds 100 the atom is lost: thermo shows Atoms 0 and
the engine stops with ``ERROR: Lost atoms: original 1 current 0``.  ``--cost`` adds that many
seconds per step (busy wait), so that wall time follows the step count.
"""

import math
import re
import sys
import time
from pathlib import Path

OMEGA = 2 * math.pi * 100


def logical_lines(text):
    """Comment-free lines with '&' continuations joined (no quotes in these decks)."""
    out, joined = [], ""
    for raw in text.split("\n"):
        raw = raw.split("#")[0].rstrip()
        if raw.endswith("&"):
            joined += raw[:-1] + " "
            continue
        out.append(joined + raw)
        joined = ""
    return out


def main(argv):
    scheme, cost = "verlet", 0.0
    deck = log = None
    variables = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--scheme":
            scheme, i = argv[i + 1], i + 2
        elif a == "--cost":
            cost, i = float(argv[i + 1]), i + 2
        elif a == "-in":
            deck, i = argv[i + 1], i + 2
        elif a == "-log":
            log, i = argv[i + 1], i + 2
        elif a == "-echo":
            i += 2
        elif a == "-var":
            variables.append((argv[i + 1], argv[i + 2]))
            i += 3
        else:
            print(f"unknown flag {a}", file=sys.stderr)
            return 2
    out = open(log, "w") if log and log != "none" else None

    def say(text):
        print(text)
        if out:
            out.write(text + "\n")

    say(f"FAKE ({scheme})")
    values = dict(variables)  # -var wins over the deck's definitions
    dt, thermo_every, step = 1e-3, 0, 0
    x, v = 1.0, 0.0
    averages, dumps = [], []
    for line in logical_lines(Path(deck).read_text()):
        words = re.sub(r"\$\{(\w+)\}", lambda m: values[m.group(1)], line).split()
        if not words:
            continue
        cmd, args = words[0], words[1:]
        if cmd == "variable":
            if args[1] == "equal" or args[0] not in values:
                values[args[0]] = args[2]
        elif cmd == "timestep":
            dt = float(args[0])
        elif cmd == "thermo":
            thermo_every = int(args[0])
        elif cmd == "fix" and len(args) >= 8 and args[2] == "ave/time":
            path = Path(args[args.index("file") + 1])
            path.parent.mkdir(parents=True, exist_ok=True)
            f = path.open("w")
            f.write(f"# Time-averaged data for fix {args[0]}\n# TimeStep v_x\n")
            averages.append((int(args[5]), f))
        elif cmd == "dump":
            path = Path(args[4])
            path.parent.mkdir(parents=True, exist_ok=True)
            dumps.append((int(args[3]), path.open("w")))
        elif cmd == "run":
            n = int(args[0])
            if "upto" in args[1:]:
                n -= step
            say("    Step    Atoms         KinEng ")
            say(f"{step:8d} {1:8d} {0.5 * v * v:14.8g} ")
            for f_every, f in averages + dumps:
                if step % f_every == 0 and step == 0:
                    f.write(f"{step} {x:.15g}\n" if (f_every, f) in averages else f"{step} {x:.15g} {v:.15g}\n")
            start = time.perf_counter()
            for _ in range(n):
                step += 1
                if scheme == "euler":
                    v -= OMEGA * OMEGA * x * dt
                    x += v * dt
                else:
                    v -= 0.5 * OMEGA * OMEGA * x * dt
                    x += v * dt
                    v -= 0.5 * OMEGA * OMEGA * x * dt
                if cost:
                    until = time.perf_counter() + cost
                    while time.perf_counter() < until:
                        pass
                for f_every, f in averages:
                    if step % f_every == 0:
                        f.write(f"{step} {x:.15g}\n")
                for d_every, f in dumps:
                    if step % d_every == 0:
                        f.write(f"{step} {x:.15g} {v:.15g}\n")
                lost = abs(x) > 100
                if (thermo_every and step % thermo_every == 0) or lost:
                    say(f"{step:8d} {0 if lost else 1:8d} {0.5 * v * v:14.8g} ")
                if lost:
                    for _, f in averages + dumps:
                        f.close()
                    say("ERROR: Lost atoms: original 1 current 0 (fake_engine.py:1)")
                    return 1
            say(f"Loop time of {time.perf_counter() - start:g} on 1 procs for {n} steps with 1 atoms")
    for _, f in averages + dumps:
        f.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
