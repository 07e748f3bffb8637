"""Rewrite tests/bad_lines/expected.txt from Debian's LIGGGHTS.

    python tests/bad_lines/generate.py            # run every case of cases.txt through liggghts
    python tests/bad_lines/generate.py --check    # only say whether expected.txt still holds

A case LIGGGHTS runs to the end, or stops on without a message, is reported and left out.
"""

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cases  # noqa: E402


def record(liggghts):
    rows, left_out = [], []
    for name, line, text in cases.cases():
        with tempfile.TemporaryDirectory() as tmp:
            got = cases.liggghts_error(tmp, line, text, liggghts)
        if got is None or got[0] is None:
            left_out.append(name)
        else:
            rows.append(f"{name}\t{got[0]}\t{got[1]}")
    return rows, left_out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    ap.add_argument("--liggghts", default="liggghts", help="the LIGGGHTS binary")
    args = ap.parse_args(argv)
    if shutil.which(args.liggghts) is None:
        sys.exit(f"{args.liggghts} not found on PATH")
    rows, left_out = record(args.liggghts)
    text = "\n".join(rows) + "\n"
    for name in left_out:
        print(f"no LIGGGHTS error: {name}")
    if args.check:
        same = cases.EXPECTED.exists() and cases.EXPECTED.read_text() == text
        print("expected.txt holds" if same else "expected.txt differs")
        return 0 if same else 1
    cases.EXPECTED.write_text(text)
    print(f"{len(rows)} cases written, {len(left_out)} left out")
    return 0


if __name__ == "__main__":
    sys.exit(main())
