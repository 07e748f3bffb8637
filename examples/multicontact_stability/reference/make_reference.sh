#!/bin/sh
# LIGGGHTS 3.8 (Debian's liggghts) on in.layer: the standard model (geometric_prefactor 2) and the
# deck without multicontact. Writes piston_force_liggghts_{standard,default}.txt and the error
# line LIGGGHTS stops with (liggghts_standard_error.txt) into this folder.
#   sh reference/make_reference.sh        (from examples/multicontact_stability)
set -e
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
cp -r "$here/../data" "$here/../meshes" "$here"/../in.layer "$here"/../mc_*.in "$work"/
mkdir "$work/post"
cd "$work"
# LIGGGHTS stops with an MPI abort: its error line only reaches a pipe unbuffered
stdbuf -o0 -e0 liggghts -in in.layer -var fixfile mc_liggghts38.in -var tag standard -log none -echo none \
    > screen_standard.txt 2>&1 || true
grep '^ERROR' screen_standard.txt > "$here/liggghts_standard_error.txt"
liggghts -in in.layer -var surf default -var tag default -log none -echo none > screen_default.txt 2>&1
cp post/piston_force_standard.txt "$here/piston_force_liggghts_standard.txt"
cp post/piston_force_default.txt "$here/piston_force_liggghts_default.txt"
rm -rf "$work"
