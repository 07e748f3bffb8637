#!/bin/sh
# Regenerate the LIGGGHTS outputs under tests/data/lost/, tests/data/shrink/ and
# tests/data/run_bounds/ by running the `liggghts` binary (Debian LIGGGHTS-PUBLIC 3.8.0 produced
# the committed files).  tests/data/lost: the deck as it is (LIGGGHTS' default, lost ignore), and
# with `thermo_modify lost warn` / `lost error` inserted after its `thermo` line (as the tests do).
#
# Usage: tests/make_reference_boundaries.sh        Environment: LIGGGHTS=path/to/binary
set -eu

here=$(cd "$(dirname "$0")" && pwd)
LIGGGHTS=${LIGGGHTS:-liggghts}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

lost="$here/data/lost"
for mode in default warn error; do
    mkdir "$tmp/$mode"
    cp "$lost/data.lost" "$tmp/$mode/"
    if [ "$mode" = default ]; then
        cp "$lost/in.lost" "$tmp/$mode/in.lost"
    else
        sed "s/^thermo\t\t100\$/thermo\t\t100\nthermo_modify\tlost $mode/" "$lost/in.lost" > "$tmp/$mode/in.lost"
    fi
    (cd "$tmp/$mode" && "$LIGGGHTS" -in in.lost -log none -echo none > screen.txt 2>&1 || true)
    cp "$tmp/$mode/screen.txt" "$lost/screen_$mode.txt"
    [ "$mode" = warn ] || cp "$tmp/$mode/dump_lost.txt" "$lost/dump_$mode.txt"
done

shrink="$here/data/shrink"
mkdir "$tmp/shrink"
cp "$shrink/in.shrink" "$shrink/data.shrink" "$tmp/shrink/"
(cd "$tmp/shrink" && "$LIGGGHTS" -in in.shrink -log none -echo none > "$shrink/screen_liggghts.txt" 2>&1)
cp "$tmp/shrink/dump_shrink.txt" "$shrink/dump_liggghts.txt"

bounds="$here/data/run_bounds"
mkdir "$tmp/bounds"
cp "$bounds/in.ramp" "$bounds/data.three" "$tmp/bounds/"
(cd "$tmp/bounds" && "$LIGGGHTS" -in in.ramp -log none -echo none > "$bounds/screen_liggghts.txt" 2>&1)
