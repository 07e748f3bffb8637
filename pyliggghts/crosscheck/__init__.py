"""Cross-check pyliggghts against Debian's LIGGGHTS: run one deck through both, compare the outputs.

``run_engine`` (the run-both-engines machinery, shared with the ``chart`` command) lives in
:mod:`.engines`; the readers of dumps, VTK, logs and tables in :mod:`.readers`; the comparison in
:mod:`.compare`; the command line in :mod:`.cli`.
"""

from .compare import Comparison, Issue, Series, Tolerance, compare_outputs
from .engines import (
    CrosscheckError,
    Engine,
    RunResult,
    liggghts_engine,
    pyliggghts_engine,
    run_engine,
)

__all__ = [
    "Comparison",
    "CrosscheckError",
    "Engine",
    "Issue",
    "RunResult",
    "Series",
    "Tolerance",
    "compare_outputs",
    "liggghts_engine",
    "main",
    "pyliggghts_engine",
    "run_engine",
]


def main(argv=None) -> int:
    from .cli import main as _main

    return _main(argv)
