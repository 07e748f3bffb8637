"""``pyliggghts crosscheck DECK``: run a deck through LIGGGHTS and pyliggghts, compare every output.

Exit status: 0 when every difference is within ``--rtol``/``--atol``, 1 when one is not (or atoms,
timesteps or files are on one side only), 2 for usage errors, a missing ``liggghts``, a deck
``--until`` cannot truncate, or an engine that fails.
"""

from __future__ import annotations

import argparse
import re
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .compare import Tolerance, compare_outputs
from .engines import CrosscheckError, RunResult, liggghts_engine, pyliggghts_engine, run_engine
from .report import format_table, write_json, write_plot

__all__ = ["build_parser", "main"]

PROG = "pyliggghts crosscheck"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description=(
            "Run DECK through Debian's LIGGGHTS and through pyliggghts, each in a scratch copy of the "
            "deck's folder, and compare every output both wrote: text dumps, custom/vtk and mesh/vtk "
            "dumps, fix ave/time and print files, and the thermo columns of the logs."
        ),
        epilog="Exit status: 0 all within tolerance, 1 a difference fails, 2 usage error or engine failure.",
    )
    p.add_argument("deck", metavar="DECK", help="input deck (run from its own folder, like liggghts -in)")
    p.add_argument(
        "-var",
        "--var",
        nargs=2,
        action="append",
        default=[],
        metavar=("NAME", "VALUE"),
        help="index-style variable passed to both engines (repeatable)",
    )
    p.add_argument(
        "--until",
        type=int,
        metavar="STEP",
        help="stop both engines at STEP (runs in the deck copies are truncated, later runs dropped)",
    )
    p.add_argument("--rtol", type=float, default=1e-6, help="relative tolerance (default 1e-6)")
    p.add_argument("--atol", type=float, default=1e-12, help="absolute tolerance (default 1e-12)")
    p.add_argument(
        "--out",
        default="crosscheck",
        metavar="DIR",
        help="output folder: crosscheck.json, crosscheck.png and the two run folders "
        "(default: crosscheck/ in the current folder)",
    )
    p.add_argument("--liggghts", metavar="PATH", help="LIGGGHTS executable (default: liggghts on PATH)")
    p.add_argument(
        "--liggghts-deck", metavar="FILE", help="give LIGGGHTS this deck instead of DECK (same -var values)"
    )
    p.add_argument(
        "--pyliggghts",
        metavar="CMD",
        help="command that runs the tested side instead of 'python -m pyliggghts' "
        "(any program taking LIGGGHTS' flags; e.g. 'liggghts' measures LIGGGHTS "
        "against itself)",
    )
    p.add_argument("--timeout", type=float, metavar="SECONDS", help="kill an engine that runs longer")
    p.add_argument(
        "--ignore",
        action="append",
        default=[],
        metavar="GLOB",
        help="leave output files matching GLOB (relative path) out of the comparison",
    )
    p.add_argument(
        "--allow-missing",
        action="store_true",
        help="timesteps, rows or files written by one engine only are reported but do not fail",
    )
    p.add_argument(
        "--serial", action="store_true", help="run the engines one after the other (default: both at once)"
    )
    p.add_argument("--no-plot", action="store_true", help="do not write crosscheck.png")
    return p


def _error(message: str) -> int:
    print(f"ERROR: {message}", file=sys.stderr)
    return 2


def _strip_location(line: str) -> str:
    # LIGGGHTS ends an error with (source.cpp:123), pyliggghts with (deck:line): compare the words;
    # pyliggghts names the misspelt style after LIGGGHTS' "Invalid fix style" (and a guess)
    line = re.sub(r"\s*\([^()]*:\d+\)\s*$", "", line).strip()
    return re.sub(r"^(ERROR: Invalid \w+ style): \S+( \(did you mean \S+\?\))?$", r"\1", line)


def _indent(text: str) -> str:
    return "\n".join("    " + ln for ln in text.splitlines()) or "    (no output)"


def _failure_report(ref: RunResult, test: RunResult) -> str:
    def what(r: RunResult) -> str:
        return "timed out" if r.timed_out else f"exit status {r.returncode}"

    if ref.failed and test.failed:
        er, et = ref.error_lines(), test.error_lines()
        if er and et and _strip_location(er[-1]) == _strip_location(et[-1]):
            return f"both engines fail the same way: {er[-1]}"
        return (
            f"both engines failed, differently:\n  {ref.engine} ({what(ref)}):\n{_indent(ref.tail())}\n"
            f"  {test.engine} ({what(test)}):\n{_indent(test.tail())}"
        )
    bad = ref if ref.failed else test
    return f"{bad.engine} failed ({what(bad)}):\n{_indent(bad.tail())}"


def _run_summary(r: RunResult) -> dict:
    return {
        "engine": r.engine,
        "command": r.command,
        "returncode": r.returncode,
        "timed_out": r.timed_out,
        "wall_seconds": round(r.wall_seconds, 3),
        "workdir": str(r.workdir),
        "deck": r.deck,
        "until": r.until_note,
        "outputs": sorted(r.outputs),
        "left_out_of_copy": r.excluded,
    }


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    deck = Path(args.deck)
    lig_deck = Path(args.liggghts_deck) if args.liggghts_deck else deck
    for d in (deck, lig_deck):
        if not d.is_file():
            return _error(f"Cannot open input script {d}")
    if args.rtol < 0 or args.atol < 0:
        return _error("--rtol and --atol must be >= 0")
    if args.until is not None and args.until < 0:
        return _error("--until must be >= 0")
    out = Path(args.out)
    try:
        ref_engine = liggghts_engine(args.liggghts)
        test_engine = pyliggghts_engine(args.pyliggghts)
        out.mkdir(parents=True, exist_ok=True)
        vars_ = [tuple(v) for v in args.var]
        jobs = [
            (ref_engine, lig_deck, out / ref_engine.name),
            (test_engine, deck, out / test_engine.name),
        ]

        def run(job):
            engine, d, work = job
            return run_engine(engine, d, work, vars_, args.until, args.timeout, exclude=[out])

        if args.serial:
            ref, test = [run(j) for j in jobs]
        else:
            with ThreadPoolExecutor(max_workers=2) as pool:
                ref, test = list(pool.map(run, jobs))
    except CrosscheckError as exc:
        return _error(str(exc))
    except KeyboardInterrupt:
        print("interrupted: both engines stopped", file=sys.stderr)
        return 130
    except OSError as exc:
        return _error(f"{exc.filename}: {exc.strerror}" if exc.filename else str(exc))

    for r in (ref, test):
        print(f"{r.engine}: {' '.join(r.command)}")
        print(
            f"    exit {r.returncode}{' (timed out)' if r.timed_out else ''}, {r.wall_seconds:.2f} s, "
            f"{len(r.outputs)} output file(s) in {r.workdir}"
        )
        if r.until_note:
            print(f"    {r.until_note}")
        if r.excluded:
            print(f"    left out of the copy as earlier outputs: {len(r.excluded)} file(s)")
    runs = {"reference": _run_summary(ref), "tested": _run_summary(test)}
    if ref.failed or test.failed:
        message = _failure_report(ref, test)
        write_json(
            out / "crosscheck.json", compare_outputs({}, {}), runs, {"error": message, "passed": False}
        )
        return _error(message)

    labels = (ref.engine, test.engine)
    cmp = compare_outputs(
        ref.outputs,
        test.outputs,
        Tolerance(args.rtol, args.atol),
        ref_log=ref.log,
        test_log=test.log,
        ignore=args.ignore,
        allow_missing=args.allow_missing,
        labels=labels,
        skip={ref_engine.log_name, test_engine.log_name},
    )
    print()
    if cmp.series:
        print(format_table(cmp))
    else:
        print("nothing to compare: neither a common output file nor thermo output")
    for issue in cmp.issues:
        tag = "FAIL" if issue.fatal else "note"
        print(f"{tag}: {issue.file}: {issue.message}")
    write_json(out / "crosscheck.json", cmp, runs, {"deck": str(deck), "liggghts_deck": str(lig_deck)})
    plotted = False
    if not args.no_plot:
        title = f"{deck.name}: {labels[1]} vs {labels[0]}"
        if args.pyliggghts:
            title += f" (tested side run by '{args.pyliggghts}')"
        plotted = write_plot(out / "crosscheck.png", cmp, title=title)
    print()
    written = "crosscheck.json" + (", crosscheck.png" if plotted else "")
    nfail = len(cmp.failing)
    nfatal = sum(1 for i in cmp.issues if i.fatal)
    if cmp.passed and not cmp.series and not cmp.compared:
        verdict = "PASS (but nothing was compared)"
    elif cmp.passed:
        verdict = f"PASS: {len(cmp.series)} quantities within rtol {args.rtol:g}, atol {args.atol:g}"
    else:
        verdict = f"FAIL: {nfail} quantit{'y' if nfail == 1 else 'ies'} outside tolerance, {nfatal} issue(s)"
    print(f"{verdict}; {written} in {out}/")
    return 0 if cmp.passed else 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main(sys.argv[1:]))
