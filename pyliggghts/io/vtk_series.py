"""ParaView's time index of a series of legacy VTK files: ``NAME.vtk.series``.

A text dump holds step numbers and a file series only its order, so ParaView's time axis counts
files unless told their times.  ParaView (5.5 on) reads that from a JSON file beside the files:

    {"file-series-version": "1.0", "files": [{"name": "part100.vtk", "time": 0.001}, ...]}

Opening ``part.vtk.series`` instead of ``part*.vtk`` then shows the simulation's time.
"""

import json
import os


def series_path(pattern):
    """``post/part*.vtk`` -> ``post/part.vtk.series`` (``%``, the processor, is dropped too)."""
    folder, base = os.path.split(pattern)
    base = base.replace("*", "").replace("%", "")
    if base.endswith(".vtk"):
        base = base[:-4]
    return os.path.join(folder, (base or "dump") + ".vtk.series")


def write_series(path, entries):
    """Write the index of ``entries`` [(file name, time)] (names relative to the index's folder),
    sorted by time as ParaView expects."""
    folder = os.path.dirname(os.path.abspath(path))
    files = [{"name": os.path.relpath(os.path.abspath(name), folder), "time": float(t)}
             for name, t in sorted(entries, key=lambda e: e[1])]
    text = json.dumps({"file-series-version": "1.0", "files": files}, indent=1)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as fp:
        fp.write(text + "\n")
    os.replace(tmp, path)  # a reader never sees half an index
