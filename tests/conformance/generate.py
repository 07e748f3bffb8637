"""Regenerate tests/conformance/expected/ from Debian's LIGGGHTS.

    python tests/conformance/generate.py            # rewrite expected/*.out
    python tests/conformance/generate.py --check    # only report decks whose output changed

Needs the ``liggghts`` binary on PATH (``apt-get install liggghts``).  The expected files are
LIGGGHTS' own output and are committed, so the tests run without LIGGGHTS.
"""

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import harness  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    ap.add_argument("--liggghts", default="liggghts", help="the LIGGGHTS binary")
    args = ap.parse_args(argv)
    if shutil.which(args.liggghts) is None:
        sys.exit(f"{args.liggghts} not found on PATH")
    harness.EXPECTED.mkdir(exist_ok=True)
    changed = 0
    for name in harness.deck_names():
        with tempfile.TemporaryDirectory() as tmp:
            lines = harness.transcript_liggghts(name, tmp, args.liggghts)
        text = "\n".join(lines) + "\n"
        target = harness.EXPECTED / f"{name}.out"
        old = target.read_text() if target.exists() else None
        if old != text:
            changed += 1
            print(f"{'differs' if args.check else 'wrote'}: {target.name}")
            if not args.check:
                target.write_text(text)
    print(f"{len(harness.deck_names())} decks, {changed} {'differ' if args.check else 'changed'}")
    return 1 if (args.check and changed) else 0


if __name__ == "__main__":
    sys.exit(main())
