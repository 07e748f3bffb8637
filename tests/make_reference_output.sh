#!/bin/sh
# Regenerate the LIGGGHTS output-layout references under tests/data/output/ by running the `liggghts`
# binary (Debian LIGGGHTS-PUBLIC 3.8.0 produced the committed files) on the decks kept there:
#   in.output  thermo, dump custom (several dump_modify variants), custom/vtk, mesh/vtk, fix ave/time
#   in.avetime in.output without dumps and with `thermo 1` printing, with 17 digits, every value the
#              ave/time fixes sample (derived from in.output by sed), so tests can replay the sampling
#   in.edge    empty groups, binary VTK, dump_modify every, thermo one/norm/format
#   in.mesh    dump mesh/vtk with two meshes, a rotating plate and the three output modes
# Usage: tests/make_reference_output.sh        Environment: LIGGGHTS=path/to/binary (default: liggghts)
set -eu

here=$(cd "$(dirname "$0")" && pwd)
data=$here/data/output
LIGGGHTS=${LIGGGHTS:-liggghts}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

vals=''
for i in 1 2 3 4 5 6 7 8 9; do vals="$vals f_plate[$i]"; done
sed -E \
    -e '/^(dump|dump_modify)[[:space:]]/d' \
    -e "s/^thermo_style[[:space:]].*/thermo_style\tcustom step$vals c_rke c_kec v_zz\\
thermo_modify\tformat float %.17g/" \
    -e 's/^thermo[[:space:]]+40$/thermo\t\t1/' \
    -e 's/^# Thermo, dump.*/# in.output without dumps, printing every value the ave\/time fixes sample (17 digits)./' \
    -e '/^# The .exact. dump/d' \
    "$data/in.output" > "$data/in.avetime"

run() {  # run DECK NAME
    work=$tmp/$2
    mkdir -p "$work/post"
    cp -r "$data/meshes" "$work/"
    cp "$data/$1" "$work/"
    (cd "$work" && "$LIGGGHTS" -in "$1" -log log.liggghts -echo none > /dev/null)
    mkdir -p "$data/$2"
    rm -rf "${data:?}/$2"/*
    cp "$work/log.liggghts" "$data/$2/log.txt"
    cp "$work"/post/* "$data/$2/"
}

run in.output output
run in.avetime avetime
run in.edge edge
run in.mesh mesh

# keep the references small: drop the per-step files tests do not read
cd "$data/output"
rm -f dump150.liggghts dump250.liggghts exact150.txt exact250.txt
cd "$data/edge"
rm -f bin0.vtk bin20.vtk bin30.vtk bin40.vtk binboundingBox_[0234]*.vtk \
      empty20.vtk empty30.vtk empty40.vtk emptyboundingBox_[1234]*.vtk m0.vtk m20.vtk m30.vtk m40.vtk \
      atoms1*.bin atoms2*.bin atoms3*.bin atoms4*.bin
cd "$data/mesh"
rm -f face0.vtk interp0.vtk orig0.vtk plateonly0.vtk
