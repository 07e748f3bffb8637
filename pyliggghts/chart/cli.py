"""``pyliggghts chart DECK --vary timestep=...``: the speed-accuracy chart of a deck.

Exit status: 0 when the chart was made (runs that failed are part of the chart), 2 for usage
errors, a missing ``liggghts``, a deck the variation cannot be applied to, or a reference run that
failed.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

from ..crosscheck.engines import CrosscheckError, liggghts_engine, pyliggghts_engine
from .plot import value_label, write_plot
from .quantity import parse_quantity
from .runner import ChartOptions, make_chart
from .variation import ChartError, parse_scale_steps, parse_vary

__all__ = ["build_parser", "format_table", "main"]

PROG = "pyliggghts chart"


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description=(
            "Run DECK through LIGGGHTS and pyliggghts for every value of one setting (the time step, "
            "the neighbour skin or a variable), time every run and measure the error of an output "
            "against a reference; plot error against time (chart.png) and write every number "
            "(chart.json)."
        ),
        epilog="Exit status: 0 chart made, 2 usage error, missing liggghts or failed reference run.",
    )
    p.add_argument("deck", metavar="DECK", nargs="?", help="input deck (run from its own folder)")
    p.add_argument("--vary", metavar="WHAT=V1,V2,...",
                   help="timestep=..., skin=... or var:NAME=... (one variation per chart)")
    p.add_argument("--quantity", action="append", default=[], metavar="FILE:COLUMN",
                   help="a column (header name or 1-based number; 1 is the step) of a file the deck "
                   "writes, or thermo:COLUMN (repeatable)")
    p.add_argument("--measure", metavar="SCRIPT.py",
                   help="a script with measure(outputs, dt) -> {name: number}: numbers to judge")
    p.add_argument("--exact", action="append", default=[], metavar="NAME=VALUE",
                   help="the exact value of a judged number (instead of the reference run's)")
    p.add_argument("--reference", metavar="FILE",
                   help="reference output (same layout as the quantity's file) instead of the LIGGGHTS run "
                   "at the smallest time step (largest skin, first value of a variable)")
    p.add_argument("--reference-dt", type=float, metavar="DT",
                   help="time step of --reference FILE's step column (default: the deck's)")
    p.add_argument("--normalize", choices=("none", "peak"), default="none",
                   help="peak: errors as a fraction of the reference's largest |value| (shown in %%)")
    p.add_argument("--scale-steps", action="append", default=[], metavar="ITEMS",
                   help="with --vary timestep: var:NAME scales that variable with the step counts; "
                   "none keeps every count as written (default: literal counts are scaled)")
    p.add_argument("--until", type=int, metavar="STEP",
                   help="stop at STEP of the deck as written (scaled with the time step)")
    p.add_argument("--no-dumps", action="store_true", help="drop dump commands from the deck copies")
    p.add_argument("--check-timestep", type=int, metavar="N",
                   help="add fix check/timestep/gran every N steps (scaled) to the copies and chart "
                   "the largest dt/t_Rayleigh and dt/t_Hertz it reports")
    p.add_argument("--repeats", type=int, default=1, metavar="N", help="runs per engine and value (median)")
    p.add_argument("--timeout", type=float, metavar="SECONDS", help="kill a run that takes longer")
    p.add_argument("--ke-limit", type=float, default=10.0, metavar="F",
                   help="a run whose KinEng exceeds F x the reference's largest fails (default 10)")
    p.add_argument("--engines", default="liggghts,pyliggghts", metavar="LIST",
                   help="engines to run, comma-separated (default liggghts,pyliggghts)")
    p.add_argument("--liggghts", metavar="PATH", help="LIGGGHTS executable (default: liggghts on PATH)")
    p.add_argument("--pyliggghts", metavar="CMD", help="command that runs pyliggghts (default: python -m pyliggghts)")
    p.add_argument("-var", "--var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"),
                   help="index-style variable passed to every run (repeatable)")
    p.add_argument("--threads", type=int, metavar="N",
                   help="numba threads of each pyliggghts run (NUMBA_NUM_THREADS; default: numba's)")
    p.add_argument("--no-warmup", action="store_true",
                   help="do not run each engine once (10 steps) before timing")
    p.add_argument("--time", choices=("wall", "loop"), default="wall",
                   help="x axis: wall time of the process (default) or the sum of the logs' Loop times")
    p.add_argument("--title", help="figure title")
    p.add_argument("--out", default="chart", metavar="DIR",
                   help="output folder: chart.json, chart.png, runs/ (default chart/)")
    p.add_argument("--figure", metavar="FILE", help="write the figure here too (e.g. docs/figures/x.png)")
    p.add_argument("--json", metavar="FILE", help="write the chart data here too")
    p.add_argument("--replot", metavar="CHART_JSON", help="only redraw the figure of an earlier chart.json")
    return p


def _fmt(x) -> str:
    if x is None:
        return "-"
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return f"{x:.3g}"


def format_table(data: dict) -> str:
    names = [q["name"] for q in data["quantities"]]
    percent = {q["name"]: q.get("normalize") == "peak" for q in data["quantities"]}
    time_key = data["options"].get("time", "wall")
    head = [data["vary"]["name"], "engine", f"{time_key} (s)"] + [
        f"{n}{' (%)' if percent[n] else ''}" for n in names] + ["status"]
    rows = []
    for r in sorted(data["runs"], key=lambda r: (_key(r["value"]), r["engine"])):
        cells = [value_label(r["value"]), r["engine"], _fmt(r.get(time_key))]
        for n in names:
            e = r["errors"].get(n)
            cells.append(_fmt(None if e is None else e * (100 if percent[n] else 1)))
        f = r["failure"]
        cells.append("ok" if f is None else f"FAILED {f['reason']}"
                     + ("" if f.get("step") is None else f" {'after' if f.get('after') else 'at'} step {f['step']}"))
        rows.append(cells)
    widths = [max(len(h), *(len(c[i]) for c in rows)) for i, h in enumerate(head)] if rows else [len(h) for h in head]
    lines = ["  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)) for cells in rows]
    return "\n".join(lines)


def _key(value):
    try:
        return (0, float(value))
    except ValueError:
        return (1, value)


def _engines(args):
    out = []
    for name in (w.strip() for w in args.engines.split(",")):
        if not name:
            continue
        if name == "liggghts":
            out.append(liggghts_engine(args.liggghts))
        elif name == "pyliggghts":
            out.append(pyliggghts_engine(args.pyliggghts))
        else:
            raise ChartError(f"--engines: unknown engine '{name}' (liggghts, pyliggghts)")
    if not out:
        raise ChartError("--engines: no engine")
    return out


def _exact(items) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.rpartition("=")
        try:
            out[name] = float(value)
        except ValueError:
            sep = ""
        if not sep or not name:
            raise ChartError(f"--exact {item}: expected NAME=NUMBER")
    return out


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.replot:
            data = json.loads(Path(args.replot).read_text())
            target = Path(args.figure) if args.figure else Path(args.replot).with_name("chart.png")
            if write_plot(data, target) is None:
                raise ChartError("matplotlib is not installed: no figure")
            print(format_table(data))
            print(f"figure: {target}")
            return 0
        if not args.deck or not args.vary:
            raise ChartError("give DECK and --vary (or --replot CHART_JSON)")
        scale, scale_vars = parse_scale_steps(args.scale_steps)
        if args.threads is not None and args.threads < 1:
            raise ChartError("--threads must be >= 1")
        opts = ChartOptions(
            deck=Path(args.deck),
            variation=parse_vary(args.vary),
            quantities=[parse_quantity(q) for q in args.quantity],
            measure=args.measure,
            exact=_exact(args.exact),
            reference_file=args.reference,
            reference_dt=args.reference_dt,
            normalize=args.normalize,
            scale_steps=scale,
            scale_vars=scale_vars,
            until=args.until,
            no_dumps=args.no_dumps,
            repeats=args.repeats,
            timeout=args.timeout,
            out=Path(args.out),
            engines=_engines(args),
            vars_=[(n, v) for n, v in args.var],
            ke_limit=args.ke_limit,
            warmup=not args.no_warmup,
            check_timestep=args.check_timestep,
            time=args.time,
            title=args.title,
            log=lambda line: print(line, flush=True),
        )
        if opts.variation.kind != "timestep" and (scale_vars or not scale):
            raise ChartError("--scale-steps applies to --vary timestep only")
        saved = os.environ.get("NUMBA_NUM_THREADS")
        if args.threads is not None:
            # the engines inherit the environment; chart.json records the setting
            os.environ["NUMBA_NUM_THREADS"] = str(args.threads)
        try:
            data = make_chart(opts)
        finally:
            if saved is None:
                os.environ.pop("NUMBA_NUM_THREADS", None)
            else:
                os.environ["NUMBA_NUM_THREADS"] = saved
    except (ChartError, CrosscheckError) as exc:
        print(f"ERROR: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("ERROR: interrupted", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    text = json.dumps(data, indent=1) + "\n"
    (out / "chart.json").write_text(text)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(text)
    figure = write_plot(data, out / "chart.png")
    if args.figure and figure is not None:
        write_plot(data, Path(args.figure))
    print(format_table(data))
    print(f"chart data: {out / 'chart.json'}")
    if figure is not None:
        print(f"figure: {figure}" + (f" and {args.figure}" if args.figure else ""))
    else:
        print("matplotlib is not installed: no figure")
    return 0


if __name__ == "__main__":
    sys.exit(main())
