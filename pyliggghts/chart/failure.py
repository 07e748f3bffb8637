"""Did a run fail, and at which step?

A run failed when any of these happened; the earliest step wins:

* a thermo value or a value of the judged quantity is NaN or infinite;
* the thermo column ``Atoms`` fell below its first value (atoms were lost);
* the thermo column ``KinEng`` exceeded ``ke_limit`` times the largest kinetic energy of the
  reference run (a runaway: energy the physics cannot have);
* the engine stopped with an ``ERROR`` (or was killed at the time limit).  The step is the one the
  message names (``... at step N``), else the last step the run reported in thermo or in a judged
  file.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

__all__ = ["Failure", "detect_failure"]

_AT_STEP = re.compile(r"\bat step (\d+)")


@dataclass
class Failure:
    reason: str  # nan, lost atoms, runaway, error, timeout
    step: int | None
    message: str
    after: bool = False  # the step is only the last one reported before the failure

    def to_json(self) -> dict:
        return {"reason": self.reason, "step": self.step, "message": self.message, "after": self.after}

    @classmethod
    def from_json(cls, data: dict | None) -> Failure | None:
        if data is None:
            return None
        return cls(data["reason"], data["step"], data["message"], data.get("after", False))

    def short(self) -> str:
        where = "" if self.step is None else (f" after step {self.step}" if self.after else f" at step {self.step}")
        return f"{self.reason}{where}"


def detect_failure(
    returncode: int,
    timed_out: bool,
    error_lines: list[str],
    thermo_columns: list[str],
    thermo: np.ndarray,
    series_steps: list[tuple[str, np.ndarray, np.ndarray]],
    ke_max_ref: float | None,
    ke_limit: float = 10.0,
    timeout: float | None = None,
) -> Failure | None:
    """``series_steps``: (name, steps, values) of each judged quantity read from the run."""
    found: list[Failure] = []
    if len(thermo):
        steps = thermo[:, 0]
        bad = ~np.isfinite(thermo[:, 1:])
        if bad.any():
            i = int(np.argmax(bad.any(axis=1)))
            col = thermo_columns[1 + int(np.argmax(bad[i]))]
            found.append(Failure("nan", int(steps[i]), f"{col} = {thermo[i, 1 + int(np.argmax(bad[i]))]} in thermo"))
        if "Atoms" in thermo_columns:
            atoms = thermo[:, thermo_columns.index("Atoms")]
            lost = np.flatnonzero(atoms < atoms[0])
            if lost.size:
                i = int(lost[0])
                found.append(Failure("lost atoms", int(steps[i]),
                                     f"atoms {atoms[0]:.0f} -> {atoms[i]:.0f} at step {int(steps[i])}"))
        if "KinEng" in thermo_columns and ke_max_ref is not None and ke_max_ref > 0:
            ke = thermo[:, thermo_columns.index("KinEng")]
            high = np.flatnonzero(np.isfinite(ke) & (ke > ke_limit * ke_max_ref))
            if high.size:
                i = int(high[0])
                found.append(Failure("runaway", int(steps[i]),
                                     f"KinEng {ke[i]:.3g} > {ke_limit:g} x the reference's largest {ke_max_ref:.3g}"))
    for name, steps, values in series_steps:
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size and steps is not None:
            i = int(bad[0])
            found.append(Failure("nan", int(steps[i]), f"{name} = {values[i]}"))
    if timed_out or returncode != 0:
        last = _last_step(thermo, series_steps)
        if timed_out:
            failure = Failure("timeout", last, f"killed after {timeout:g} s" if timeout else "killed", after=True)
        else:
            message = error_lines[-1] if error_lines else f"exit status {returncode}"
            m = _AT_STEP.search(message)
            if m:
                failure = Failure("error", int(m.group(1)), message)
            else:
                failure = Failure("error", last, message, after=True)
        # an engine error reports why the run ended; an earlier sign (NaN, lost atoms) says when
        # it went wrong
        if found:
            first = min(found, key=lambda f: math.inf if f.step is None else f.step)
            first.message += f"; then {failure.message}"
            return first
        return failure
    if found:
        return min(found, key=lambda f: math.inf if f.step is None else f.step)
    return None


def _last_step(thermo: np.ndarray, series_steps) -> int | None:
    steps = []
    if len(thermo):
        steps.append(float(thermo[-1, 0]))
    for _name, s, _v in series_steps:
        if s is not None and len(s):
            steps.append(float(np.max(s)))
    return int(max(steps)) if steps else None
