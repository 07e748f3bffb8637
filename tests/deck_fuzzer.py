"""A seeded fuzzer of decks: mutates the example and conformance decks and sorts what each mutant
does into outcome classes.

A deck may do only two things: end cleanly (exit 0) or stop with ``ERROR: <what> (<file>:<line>)``
and exit 1.  A Python traceback, a Python warning on the screen, an ERROR without its location,
a signal or a hang is a bug of pyliggghts.

Mutants run through ``pyliggghts.cli.main`` inside worker processes (one process start per mutant
would cost seconds of numba loading each); a worker that dies takes only its current mutant with
it, which is then classed ``signal``, and one that stops answering is killed and classed ``hang``.
Data files and meshes are damaged the same ways in one mutant of five.
The worker runs every run command for at most ``MAX_STEPS`` steps and every deck for at most
``MAX_LINES`` executed lines, so that a mutant that asks for millions of steps, or a loop whose
``next`` was deleted (an endless deck in LIGGGHTS too), ends in a bounded time: those end as
``clean`` or ``endless`` respectively.

    python tests/deck_fuzzer.py                 # the CI set (the test suite runs the same set)
    python tests/deck_fuzzer.py --many 2000     # 2000 mutants from another seed
    python tests/deck_fuzzer.py --show 17       # write mutant 17 of the CI set to stdout
"""

import argparse
import io
import multiprocessing as mp
import os
import random
import re
import shutil
import sys
import tempfile
import traceback
import warnings
from collections import Counter
from pathlib import Path

TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent

# (folder, deck) of the decks mutated; each runs in a fresh copy of its folder
SEEDS = [
    ("examples/collision", "in.collision"),
    ("examples/hydrogel", "in.hydrogel_default"),
    ("examples/hydrogel", "in.hydrogel_multicontact"),
    ("tests/data/check_timestep", "in.check_timestep"),
    ("tests/data/check_timestep", "in.check_timestep_error"),
    ("tests/data/collision", "in.collision_oblique"),
    ("tests/data/crosscheck", "in.two_spheres"),
] + [("tests/conformance/decks", p.name) for p in sorted((TESTS / "conformance" / "decks").glob("in.*"))
     if p.name != "in.variables"]  # that one needs -var

MAX_STEPS = 200  # steps per run command inside the worker
MAX_LINES = 20000  # executed deck lines per mutant
CI_SEED = 25
CI_COUNT = 300
HANG_SECONDS = 300  # far above any mutant's run on a warm cache: only a hang reaches it

BAD_NUMBERS = ["nan", "NaN", "inf", "-inf", "1e999", "-1e999", "1e-999", "99999999999999999999",
               "-99999999999999999999", "", '""', "0x10", "1_0", "1e", "-", ".", "1.5", "-1", "0", "1e308",
               "2147483648", "9223372036854775808", "1,5", "+-1"]
JUNK = ["foo", "$", "${", "$(", "}", ")", "&", "#", '"', "'", '"""', "*", "NULL", "-", "..", "=", "%", "v_",
        "c_", "f_", "v_nope", "${nope}", "$(1/0)", "$(v_x)", "all", "none", "yes", "\\", "~", "1e5", "-1e5",
        "%.nang", "%.99999999999999999999g", "%d", "%s %s %s", "[1]", "f_x[999]", "upto", "every", "0"]
QUOTES = ['"', "'", '"""', "$(", "${", "$(1+", "${a", "$((((", "&"]
NUMBER = re.compile(r"(?<![\w.$])[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?(?![\w.])")


def seed_decks():
    """[(folder, deck name, deck lines as bytes)] of every seed: ``shell`` lines are left out, so
    that no mutant runs commands of the system or leaves its scratch folder."""
    decks = []
    for folder, name in SEEDS:
        lines = (REPO / folder / name).read_bytes().split(b"\n")
        lines = [line for line in lines if not line.lstrip().startswith(b"shell")]
        decks.append((folder, name, lines))
    return decks


# ---- mutations: each takes (rng, lines) and returns new lines ---------------------------------------
def _pick(rng, lines):
    return rng.randrange(len(lines)) if lines else 0


def delete_line(rng, lines):
    if lines:
        del lines[_pick(rng, lines)]
    return lines


def duplicate_line(rng, lines):
    if lines:
        i = _pick(rng, lines)
        lines.insert(rng.randrange(len(lines) + 1), lines[i])
    return lines


def swap_lines(rng, lines):
    if len(lines) > 1:
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
    return lines


def bad_number(rng, lines):
    candidates = [(i, m) for i, line in enumerate(lines) for m in NUMBER.finditer(line.decode("latin-1"))]
    if not candidates:
        return junk_token(rng, lines)
    i, m = rng.choice(candidates)
    text = lines[i].decode("latin-1")
    lines[i] = (text[: m.start()] + rng.choice(BAD_NUMBERS) + text[m.end():]).encode("latin-1")
    return lines


def _insert_word(rng, lines, word):
    if not lines:
        return [word.encode("latin-1")]
    i = _pick(rng, lines)
    words = lines[i].split(b" ")
    words.insert(rng.randrange(len(words) + 1), word.encode("latin-1"))
    lines[i] = b" ".join(words)
    return lines


def junk_token(rng, lines):
    return _insert_word(rng, lines, rng.choice(JUNK))


def replace_token(rng, lines):
    if not lines:
        return lines
    i = _pick(rng, lines)
    words = lines[i].split()
    if words:
        words[rng.randrange(len(words))] = rng.choice(JUNK + BAD_NUMBERS).encode("latin-1")
        lines[i] = b" ".join(words)
    return lines


def unbalanced(rng, lines):
    if not lines:
        return lines
    i = _pick(rng, lines)
    k = rng.randrange(len(lines[i]) + 1)
    lines[i] = lines[i][:k] + rng.choice(QUOTES).encode() + lines[i][k:]
    return lines


def truncate(rng, lines):
    text = b"\n".join(lines)
    return text[: rng.randrange(len(text) + 1)].split(b"\n")


def long_line(rng, lines):
    word = rng.choice([b"x", b"1", b"${a}", b"$(1+", b"all", b"0.5 "])
    # LIGGGHTS echoes a line after each of its substitutions: n references cost n echoes of the
    # whole line in LIGGGHTS too, so references repeat fewer times
    line = word * rng.choice([1000, 10000, 100000] if b"$" not in word else [100, 1000])
    if rng.random() < 0.5 and lines:
        i = _pick(rng, lines)
        lines[i] = lines[i] + b" " + line
    else:
        lines.insert(rng.randrange(len(lines) + 1), line)
    return lines


def binary_bytes(rng, lines):
    if not lines:
        lines = [b""]
    i = _pick(rng, lines)
    blob = bytes(rng.choice([0, 1, 7, 8, 13, 27, 127, 128, 0xC3, 0xFE, 0xFF, rng.randrange(256)])
                 for _ in range(rng.randint(1, 16)))
    k = rng.randrange(len(lines[i]) + 1)
    lines[i] = lines[i][:k] + blob + lines[i][k:]
    return lines


MUTATIONS = [delete_line, duplicate_line, swap_lines, bad_number, bad_number, bad_number, junk_token,
             replace_token, unbalanced, truncate, long_line, binary_bytes]


FILE_MUTATIONS = [delete_line, duplicate_line, swap_lines, bad_number, bad_number, truncate, binary_bytes]


def input_files(folder):
    """The data files and meshes of a seed folder (relative paths), which mutants may damage."""
    root = REPO / folder
    return sorted(str(p.relative_to(root)) for p in root.rglob("*")
                  if p.is_file() and (p.suffix == ".stl" or p.name.startswith("data.") or p.suffix == ".data"))


def mutant(seed, index, decks):
    """Mutant ``index`` of the set ``seed``: (folder, deck name, bytes, [mutation names], {file: bytes}).

    One mutant in five damages one of the deck's data files or meshes instead of the deck."""
    rng = random.Random(f"{seed}:{index}")
    folder, name, lines = rng.choice(decks)
    files = input_files(folder)
    if files and rng.random() < 0.2:
        path = rng.choice(files)
        file_lines = (REPO / folder / path).read_bytes().split(b"\n")
        op = rng.choice(FILE_MUTATIONS)
        return folder, name, b"\n".join(lines), [f"{op.__name__}({path})"], {path: b"\n".join(op(rng, file_lines))}
    lines = list(lines)
    names = []
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        op = rng.choice(MUTATIONS)
        lines = op(rng, lines)
        names.append(op.__name__)
    return folder, name, b"\n".join(lines), names, {}


# ---- running one deck inside a worker --------------------------------------------------------------
LOCATED = re.compile(r"^ERROR: .* \([^()]*:\d+\)$")


def classify(status, stdout, stderr, crashed=None):
    """The outcome class of one run (``crashed``: 'traceback', 'endless', 'warning' or None)."""
    if crashed:
        return crashed
    if "Traceback (most recent call last)" in stderr + stdout:
        return "traceback"
    if status == 0:
        return "clean"
    # split at newlines only: a deck's bytes may hold other line separators of str.splitlines()
    errors = [line for line in stderr.split("\n") if line.startswith("ERROR")]
    if status == 1 and errors:
        return "error" if all(LOCATED.match(line) for line in errors) else "unlocated"
    return f"exit {status}"


class _Endless(BaseException):
    """Raised inside the worker when a mutant executed more than MAX_LINES lines."""


def _bounded_engine():
    """Cap every run at MAX_STEPS steps and every deck at MAX_LINES executed lines (see above)."""
    from pyliggghts.commands import run as run_commands
    from pyliggghts.deck import interpreter
    from pyliggghts.engine import verlet

    if getattr(verlet, "_fuzz_bounded", False):
        return
    verlet._fuzz_bounded = True
    chunk = verlet.run_chunk

    def run_chunk(sim, nsteps):
        return chunk(sim, min(nsteps, MAX_STEPS))

    verlet.run_chunk = run_chunk
    # `run N upto` counts from the current step, which the cap keeps small
    original = verlet.run

    def run(sim, nsteps, upto=False, **kw):
        if upto:
            nsteps = min(nsteps, sim.ntimestep + MAX_STEPS)
        return original(sim, nsteps, upto=upto, **kw)

    run_commands.verlet_run = run
    execute = interpreter.Interpreter.execute_line

    def execute_line(self, *args, **kw):
        self._fuzz_lines = getattr(self, "_fuzz_lines", 0) + 1
        if self._fuzz_lines > MAX_LINES:
            raise _Endless()
        return execute(self, *args, **kw)

    interpreter.Interpreter.execute_line = execute_line


def run_in_process(workdir, deck_name, extra_args=()):
    """Run ``pyliggghts -in deck_name`` in ``workdir`` in this process: (class, stdout, stderr)."""
    from pyliggghts import cli, numba_support

    _bounded_engine()
    out, err = io.StringIO(), io.StringIO()
    saved = sys.stdout, sys.stderr, os.getcwd()
    crashed = None
    status = None
    os.chdir(workdir)
    sys.stdout, sys.stderr = out, err
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            # what the engine silences knowingly stays silent (numba's note on first-class functions)
            numba_support.quiet_experimental_feature_warnings()
            try:
                status = cli.main(["-in", deck_name, "-log", "log.fuzz", *extra_args])
            except _Endless:
                crashed = "endless"
            except BaseException:  # what the command line would show as a traceback
                err.write(traceback.format_exc())
                crashed = "traceback"
            if caught and crashed is None:
                err.write("".join(f"{w.category.__name__}: {w.message}\n" for w in caught))
                crashed = "warning"
    finally:
        sys.stdout, sys.stderr = saved[0], saved[1]
        os.chdir(saved[2])
    return classify(status, out.getvalue(), err.getvalue(), crashed), out.getvalue(), err.getvalue()


def prepare(root, folder, name, data, files=None):
    """A fresh copy of ``folder`` under ``root`` with the deck ``name`` replaced by ``data`` and
    the files named in ``files`` by their damaged contents."""
    work = Path(tempfile.mkdtemp(dir=root))
    shutil.copytree(REPO / folder, work, dirs_exist_ok=True)
    (work / "post").mkdir(exist_ok=True)
    (work / name).write_bytes(data)
    for path, content in (files or {}).items():
        (work / path).write_bytes(content)
    return work


def _worker(tasks, results, root):
    # numba's threads would only compete with the other workers
    os.environ["NUMBA_NUM_THREADS"] = "1"
    while True:
        task = tasks.get()
        if task is None:
            return
        index, folder, name, data, files = task
        work = prepare(root, folder, name, data, files)
        try:
            outcome, out, err = run_in_process(work, name)
        finally:
            shutil.rmtree(work, ignore_errors=True)
        results.put((index, outcome, err[-2000:]))


def run_mutants(items, workers=2, hang_seconds=HANG_SECONDS, root=None, progress=None):
    """Run [(index, folder, name, bytes, {file: bytes})] on ``workers`` processes:
    {index: (class, stderr tail)}."""
    ctx = mp.get_context("forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn")
    root = root or tempfile.mkdtemp(prefix="fuzz-")
    pending = list(items)
    outcomes = {}
    procs = []

    def start():
        tasks, results = ctx.Queue(), ctx.Queue()
        proc = ctx.Process(target=_worker, args=(tasks, results, root), daemon=True)
        proc.start()
        return {"proc": proc, "tasks": tasks, "results": results, "task": None}

    try:
        procs = [start() for _ in range(max(1, workers))]
        while pending or any(w["task"] is not None for w in procs):
            for k, w in enumerate(procs):
                if w["task"] is None and pending:
                    w["task"] = pending.pop(0)
                    w["since"] = None
                    w["tasks"].put(w["task"])
                if w["task"] is None:
                    continue
                try:
                    index, outcome, err = w["results"].get(timeout=0.05)
                except Exception:  # queue.Empty: still running, or dead
                    import time

                    now = time.monotonic()
                    w["since"] = w["since"] or now
                    dead = not w["proc"].is_alive()
                    if dead or now - w["since"] > hang_seconds:
                        index = w["task"][0]
                        if dead:
                            outcome, err = f"signal {-w['proc'].exitcode}", ""
                        else:
                            outcome, err = "hang", ""
                            w["proc"].kill()
                        w["proc"].join()
                        procs[k] = start()
                        outcomes[index] = (outcome, err)
                        if progress:
                            progress(index, outcome)
                    continue
                outcomes[index] = (outcome, err)
                w["task"] = None
                if progress:
                    progress(index, outcome)
    finally:
        for w in procs:
            if w["proc"].is_alive():
                w["tasks"].put(None)
        for w in procs:
            w["proc"].join(timeout=10)
            if w["proc"].is_alive():
                w["proc"].kill()
        shutil.rmtree(root, ignore_errors=True)
    return outcomes


BUGS = ("traceback", "unlocated", "warning", "hang", "signal", "exit")


def is_bug(outcome):
    return outcome.startswith(BUGS)


def mutant_set(seed, count):
    decks = seed_decks()
    items = []
    for i in range(count):
        folder, name, data, _, files = mutant(seed, i, decks)
        items.append((i, folder, name, data, files))
    return items


def warm_items():
    """Every seed deck unchanged: run first, so that no mutant pays for numba's first loading."""
    return [(-1 - k, folder, name, b"\n".join(lines), {}) for k, (folder, name, lines) in enumerate(seed_decks())]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--many", type=int, help="run this many mutants of the seed --seed (default 1)")
    parser.add_argument("--seed", type=int, default=None)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--show", type=int, help="print one mutant's deck and exit")
    args = parser.parse_args(argv)
    seed = args.seed if args.seed is not None else (CI_SEED if args.many is None else 1)
    count = args.many or CI_COUNT
    if args.show is not None:
        folder, name, data, names, files = mutant(seed, args.show, seed_decks())
        sys.stderr.write(f"# {folder}/{name}: {' '.join(names)}\n")
        sys.stdout.buffer.write(files[next(iter(files))] if files else data)
        return 0
    warm = run_mutants(warm_items(), workers=1, hang_seconds=3600)  # one process fills the cache
    items = mutant_set(seed, count)
    done = []

    def progress(index, outcome):
        done.append(outcome)
        if is_bug(outcome):
            print(f"mutant {index}: {outcome}", flush=True)
        if len(done) % 100 == 0:
            print(f"{len(done)}/{count}", flush=True)

    outcomes = run_mutants(items, workers=args.workers, progress=progress)
    counts = Counter(o for o, _ in outcomes.values())
    print(f"seed {seed}, {count} mutants:", ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    for index, (outcome, err) in sorted(outcomes.items()):
        if is_bug(outcome):
            print(f"--- mutant {index} ({outcome}): python tests/deck_fuzzer.py --seed {seed} --show {index}")
            print(err[-600:])
    bad_warm = {i: o for i, o in warm.items() if is_bug(o[0])}
    return 1 if bad_warm or any(is_bug(o) for o, _ in outcomes.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
