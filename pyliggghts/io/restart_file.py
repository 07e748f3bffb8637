"""pyliggghts' restart file: a small self-describing binary container (docs/restart.md).

    PYLIGGGHTS-RESTART\\n                  the magic line
    version 1\\n                           the format's version
    header <n>\\n                          the length in bytes of the JSON header that follows
    <n bytes of JSON>                     {"meta": {...}, "arrays": [{"name", "dtype", "shape",
                                           "offset", "nbytes", "crc32"}, ...]}
    <the arrays' bytes, one after the other, C order, at their offsets from here>

Every dtype is spelled with its byte order (``<f8``, ``<i8``, ``|b1``), so the file reads the same
on any machine; each array carries its CRC-32, so that a truncated or damaged file is refused
rather than read wrong.  No Python object is ever unpickled.
"""

import json
import os
import zlib

import numpy as np

from ..errors import DeckError
from .output_files import OutputFiles

MAGIC = b"PYLIGGGHTS-RESTART\n"
VERSION = 1


def liggghts_binary(head):
    """Whether ``head`` (the first bytes of a file) is a LIGGGHTS/LAMMPS binary restart file:
    those start with the int flag VERSION (0), the length of the version string, and the
    string ``Version LIGGGHTS...`` (or LAMMPS' magic string in newer LAMMPS)."""
    if head.startswith(b"LammpS RestartT"):
        return True
    return len(head) >= 24 and head[:4] == b"\0\0\0\0" and head[8:16] == b"Version "


def write(path, meta, arrays, files=None):
    """Write ``meta`` (JSON-able) and ``arrays`` (name -> numpy array) to ``path``, atomically:
    the file appears under its name only once it is complete.  ``files``: the simulation's
    (io/output_files.py), which a dry run makes write nothing."""
    files = OutputFiles() if files is None else files
    entries = []
    blobs = []
    offset = 0
    for name, value in arrays.items():
        a = np.ascontiguousarray(value)
        dtype = a.dtype.newbyteorder("<") if a.dtype.byteorder == ">" else a.dtype
        data = a.astype(dtype, copy=False).tobytes()
        entries.append({"name": name, "dtype": dtype.str, "shape": list(a.shape), "offset": offset,
                        "nbytes": len(data), "crc32": zlib.crc32(data)})
        blobs.append(data)
        offset += len(data)
    header = json.dumps({"meta": meta, "arrays": entries}, sort_keys=True).encode()
    tmp = f"{path}.tmp{os.getpid()}"
    with files.open(tmp, "wb") as f:
        f.write(MAGIC)
        f.write(f"version {VERSION}\n".encode())
        f.write(f"header {len(header)}\n".encode())
        f.write(header)
        for data in blobs:
            f.write(data)
    files.replace(tmp, path)


def read(path):
    """(meta, arrays) of a restart file; DeckError with the reason when it cannot be read."""
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError:
        raise DeckError(f"Cannot open restart file {path}") from None
    if liggghts_binary(raw[:64]):
        raise DeckError(f"Restart file {path} is a LIGGGHTS binary restart file: LIGGGHTS restart files are "
                        "not portable and pyliggghts cannot read them (convert it to a data file with "
                        "'liggghts -r restartfile datafile' and use read_data, or write the restart file "
                        "with pyliggghts)")
    if not raw.startswith(MAGIC):
        raise DeckError(f"Invalid restart file {path}: not a pyliggghts restart file")
    pos = len(MAGIC)
    try:
        end = raw.index(b"\n", pos)
        word, number = raw[pos:end].split()
        if word != b"version":
            raise ValueError
        version = int(number)
        pos = end + 1
        if version > VERSION or version < 1:
            raise DeckError(f"Restart file {path} has format version {version}; this pyliggghts reads "
                            f"version {VERSION}")
        end = raw.index(b"\n", pos)
        word, number = raw[pos:end].split()
        if word != b"header":
            raise ValueError
        size = int(number)
        pos = end + 1
        header = json.loads(raw[pos:pos + size].decode())
        pos += size
        arrays = {}
        for e in header["arrays"]:
            start = pos + int(e["offset"])
            data = raw[start:start + int(e["nbytes"])]
            if len(data) != int(e["nbytes"]) or zlib.crc32(data) != int(e["crc32"]):
                raise ValueError
            dtype = np.dtype(e["dtype"])
            arrays[e["name"]] = np.frombuffer(data, dtype=dtype).reshape(e["shape"]).astype(
                dtype.newbyteorder("="), copy=True)
        return header["meta"], arrays
    except DeckError:
        raise
    except (ValueError, KeyError, TypeError, UnicodeDecodeError, IndexError):
        raise DeckError(f"Restart file {path} is truncated or damaged") from None
