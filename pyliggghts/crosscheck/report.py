"""Crosscheck's outputs: the table on screen, ``crosscheck.json`` and the difference plot."""

from __future__ import annotations

import json
import math
from pathlib import Path

from .compare import Comparison, Series

__all__ = ["format_table", "write_json", "write_plot"]


def _g(v: float) -> str:
    if isinstance(v, float) and math.isinf(v):
        return "inf"
    return f"{v:.3g}"


def _step(v) -> str:
    if v is None:
        return "-"
    return str(v)


def format_table(cmp: Comparison) -> str:
    """One row per quantity and file: max abs and rel difference, worst step, verdict."""
    header = ("quantity", "file", "max abs diff", "max rel diff", "worst step", "")
    rows = [header]
    for s in sorted(cmp.series.values(), key=lambda s: (s.file, _quantity_order(s))):
        verdict = "ok" if s.passed else "FAIL"
        worst = _step(s.worst_step) if s.max_abs > 0 else "-"
        rows.append((s.quantity, s.file, _g(s.max_abs), _g(s.max_rel), worst, verdict))
    widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
    lines = []
    for k, r in enumerate(rows):
        cells = [r[0].ljust(widths[0]), r[1].ljust(widths[1])]
        cells += [r[i].rjust(widths[i]) for i in (2, 3, 4)]
        cells.append(r[5])
        lines.append("  ".join(cells).rstrip())
        if k == 0:
            lines.append("  ".join("-" * w for w in widths[:5]))
    return "\n".join(lines)


def _quantity_order(s: Series):
    order = ["x", "v", "omega", "f", "tq", "points"]
    return (order.index(s.quantity) if s.quantity in order else len(order), s.quantity)


def write_json(path: Path, cmp: Comparison, runs: dict, extra: dict | None = None) -> None:
    doc = {
        "passed": cmp.passed,
        "rtol": cmp.tol.rtol,
        "atol": cmp.tol.atol,
        "runs": runs,
        "files": {"compared": cmp.compared, "not_compared": cmp.not_compared},
        "issues": [i.to_json() for i in cmp.issues],
        "quantities": [s.to_json() for s in cmp.series.values()],
    }
    if extra:
        doc.update(extra)
    Path(path).write_text(json.dumps(doc, indent=1) + "\n")


def write_plot(path: Path, cmp: Comparison, title: str = "") -> bool:
    """Max |difference| per step, one line per quantity, log scale; False without matplotlib."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    fig, ax = plt.subplots(figsize=(10, 6))
    drawn = 0
    zero = []
    for s in sorted(cmp.series.values(), key=lambda s: (s.file, _quantity_order(s))):
        steps = [k[0] if isinstance(k, tuple) else k for k in s.steps]
        values = s.per_step("max_abs")
        pts = [(x, y) for x, y in zip(steps, values, strict=True) if y > 0 and math.isfinite(y)]
        label = f"{s.quantity} ({s.file})"
        if not pts:
            zero.append(label)
            continue
        xs, ys = zip(*pts, strict=True)
        ax.plot(
            xs, ys, marker="." if len(xs) < 60 else None, lw=1.2, label=label, ls="-" if s.passed else "--"
        )
        drawn += 1
    if drawn:
        ax.set_yscale("log")
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    else:
        ax.text(0.5, 0.5, "no nonzero differences", ha="center", va="center", transform=ax.transAxes)
    ax.set_xlabel("step")
    ax.set_ylabel("max |difference|")
    subtitle = f"rtol {cmp.tol.rtol:g}, atol {cmp.tol.atol:g}; dashed: fails"
    if zero:
        subtitle += f"; identical (not drawn): {len(zero)}"
    ax.set_title((title + "\n" if title else "") + subtitle, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True
