"""The speed-accuracy chart: error against time per run, log-log, one panel per quantity.

One marker per run, one line per engine through its runs in the order of the varied value, each
marker labelled with its value.  The reference run itself (error 0) sits on the bottom edge with
an open marker; a failed run is a cross in the band at the top, labelled with the step and why it
failed.  matplotlib is imported here only, with the Agg backend.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

__all__ = ["value_label", "write_plot"]

STYLE = {
    "liggghts": {"color": "#1f77b4", "marker": "o"},
    "pyliggghts": {"color": "#d62728", "marker": "s"},
}
OTHER = [{"color": "#2ca02c", "marker": "^"}, {"color": "#9467bd", "marker": "D"}]


def value_label(value: str) -> str:
    """A varied value as the user wrote it, exponents without leading zeros (1e-05 -> 1e-5)."""
    return value.strip().replace("e-0", "e-").replace("e+0", "e+")


def _rayleigh(run: dict, show: bool) -> str:
    """`` (44% t_R)`` when fix check/timestep/gran reported the run's Rayleigh fraction."""
    pct = (run.get("check") or {}).get("rayleigh_percent_max")
    if not show or pct is None:
        return ""
    return f" ({pct:.2g}% t_R)" if pct < 10 else f" ({pct:.0f}% t_R)"


def _numeric_key(value: str):
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, value)


def write_plot(data: dict, path: Path) -> Path | None:
    """Write the chart as PNG; None (and nothing written) when matplotlib is missing."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.ticker import FuncFormatter
    except ImportError:
        return None
    quantities = data["quantities"]
    runs = data["runs"]
    time_key = data.get("options", {}).get("time", "wall")
    engines = []
    for r in runs:
        if r["engine"] not in engines:
            engines.append(r["engine"])
    styles = {}
    for k, e in enumerate(engines):
        styles[e] = STYLE.get(e, OTHER[k % len(OTHER)])
    n = len(quantities)
    fig, axes = plt.subplots(1, n, figsize=(6.6 * n, 5.4), squeeze=False)
    vary = data["vary"]["name"]
    for ax, q in zip(axes[0], quantities, strict=True):
        name = q["name"]
        percent = q.get("normalize") == "peak"
        factor = 100.0 if percent else 1.0
        errs = [r["errors"].get(name) for r in runs]
        positive = [e * factor for e in errs if e is not None and e > 0 and math.isfinite(e)]
        lo = min(positive) / 4 if positive else 1e-6
        hi = max(positive) * 4 if positive else 1.0
        any_failed = any(r["failure"] is not None for r in runs)
        # failed runs get the top third of the panel: crosses low in it, the list of why above them
        bottom, top_ok = math.log10(lo / 1.5), math.log10(hi * 1.6)
        band = 0.5 * (top_ok - bottom) if any_failed else 0.0
        y_top = 10 ** (top_ok + band)
        y_fail = 10 ** (top_ok + 0.2 * band)
        failures = []
        floor = lo
        times = [r[time_key] for r in runs if r.get(time_key)]
        notes = []
        first_errors = {r["value"]: r["errors"].get(name) for r in runs
                        if r["engine"] == engines[0] and r["failure"] is None}
        for engine in engines:
            st = styles[engine]
            mine = sorted((r for r in runs if r["engine"] == engine), key=lambda r: _numeric_key(r["value"]))
            ok = [r for r in mine if r["failure"] is None and r["errors"].get(name) is not None]
            xs = [r[time_key] for r in ok]
            ys = [max(r["errors"][name] * factor, floor) for r in ok]
            same = 0
            for i, (r, x, y) in enumerate(zip(ok, xs, ys, strict=True)):
                err = r["errors"][name]
                zero = err == 0
                if zero:
                    ax.plot([x], [y], marker=st["marker"], ms=9, mfc="white", mec=st["color"], ls="none", zorder=3)
                if engine != engines[0]:
                    other = first_errors.get(r["value"])
                    if other is not None and abs(err - other) <= 0.01 * max(abs(other), 1e-300):
                        same += 1  # the same error as the first engine's: its label says it
                        continue
                tag = ""
                if zero:
                    tag = " (reference)" if r.get("reference") else " (identical)"
                text = value_label(r["value"]) + _rayleigh(r, engine == engines[0]) + tag
                right = i % 2 == 0 or zero
                ax.annotate(text, (x, y), textcoords="offset points", xytext=(6 if right else -6, 2),
                            ha="left" if right else "right", va="center", fontsize=7, color=st["color"])
            ax.plot(xs, ys, "-", color=st["color"], marker=st["marker"], ms=6, lw=1.4, label=engine)
            if same:
                notes.append((f"{engine}: the same error as {engines[0]} at {same} of {len(ok)} values "
                              "(not labelled)", st["color"]))
            failed = [r for r in mine if r["failure"] is not None]
            placed: list[float] = []
            for r in failed:
                x = r[time_key] or (min(times) if times else 1.0)
                # crosses at nearly the same time: stack their labels instead of overprinting
                stack = sum(1 for p in placed if abs(math.log10(x / p)) < 0.06)
                placed.append(x)
                ax.plot([x], [y_fail], marker="x", ms=10, mew=2.2, color=st["color"], ls="none")
                f = r["failure"]
                where = ""
                if f.get("step") is not None:
                    where = f" {'after' if f.get('after') else 'at'} step {f['step']}"
                ax.annotate(value_label(r["value"]), (x, y_fail), textcoords="offset points",
                            xytext=(0, -11 - 8 * stack if engine == engines[0] else 8 + 8 * stack), ha="center",
                            fontsize=7,
                            color=st["color"])
                failures.append((f"{engine} {value_label(r['value'])}{_rayleigh(r, True)}: {f['reason']}{where}",
                                 st["color"]))
        if any_failed:
            ax.axhspan(10 ** top_ok, y_top, color="0.93", zorder=0)
            shown = failures[:6]
            if len(failures) > len(shown):
                shown.append((f"... and {len(failures) - len(shown)} more (chart.json)", "0.35"))
            for k, (text, color) in enumerate([("failed runs (x):", "0.35"), *shown]):
                ax.text(0.01, 0.985 - 0.034 * k, text, transform=ax.transAxes, fontsize=7, va="top", color=color)
        ax.set_xscale("log")
        ax.set_yscale("log")
        plain = FuncFormatter(lambda x, _pos: f"{x:g}")
        ax.xaxis.set_major_formatter(plain)
        ax.xaxis.set_minor_formatter(FuncFormatter(lambda x, _pos: f"{x:g}" if f"{x:g}"[0] in "25" else ""))
        ax.set_ylim(lo / 1.5, y_top if any_failed else hi * 2)
        if times:
            ax.set_xlim(min(times) / 2.5, max(times) * 2.2)
        what = "RMS error" if q["kind"] == "series" else "error"
        unit = " (% of the reference's peak)" if percent else ""
        ax.set_ylabel(f"{what} of {name}{unit}")
        ax.set_xlabel(f"{'wall' if time_key == 'wall' else 'loop'} time per run (s)")
        ax.set_title("\n".join([f"{name}: against {q['reference']}"] + [t for t, _ in notes]), fontsize=9, pad=8)
        ax.grid(True, which="both", alpha=0.25)
    m = data.get("machine", {})
    title = data.get("title") or f"{Path(data['deck']).name}: varying {vary}"
    fig.suptitle("\n".join(textwrap.wrap(title, 80 * n)), fontsize=11)
    foot = (f"{m.get('cpu', m.get('machine', ''))}, {m.get('cpus', '?')} cores, {m.get('date', '')[:10]}, "
            f"load average {(m.get('load_average') or ['?'])[0]}; median of {data['options']['repeats']} "
            f"run(s); labels: {vary}")
    if any((r.get("check") or {}).get("rayleigh_percent_max") is not None for r in runs):
        foot += "\n(t_R: the time step in % of the Rayleigh time, from fix check/timestep/gran)"
    foot = "\n".join(textwrap.fill(part, 80 + 100 * (n - 1)) for part in foot.split("\n"))
    fig.text(0.01, 0.01, foot, fontsize=7, color="0.4", va="bottom")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower right", ncol=len(engines), fontsize=9, frameon=False)
    fig.tight_layout(rect=(0, 0.015 + 0.022 * (foot.count("\n") + 1), 1, 0.95))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
