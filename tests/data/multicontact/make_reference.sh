#!/bin/sh
# Regenerates the LIGGGHTS outputs of this folder (Debian's liggghts 3.8.0 on PATH).
set -e
cd "$(dirname "$0")"
liggghts -in in.stack -log none -echo none -screen none
# A: the sphere that moves away (z 0.011 -> 0.017); B: on the wall; C on top of A, E on top of B
liggghts -in in.alias -log none -echo none -screen none -var name alias_ABC \
    -var x1 0 -var z1 0.011 -var x2 0.05 -var z2 0.0099 -var x3 0 -var z3 0.0309 -var moving "1 3"
liggghts -in in.alias -log none -echo none -screen none -var name alias_BAC \
    -var x1 0.05 -var z1 0.0099 -var x2 0 -var z2 0.011 -var x3 0 -var z3 0.0309 -var moving "2 3"
liggghts -in in.alias -log none -echo none -screen none -var name alias_ABE \
    -var x1 0 -var z1 0.011 -var x2 0.05 -var z2 0.0099 -var x3 0.05 -var z3 0.0298 -var moving 1
liggghts -in in.alias -log none -echo none -screen none -var name alias_BAE \
    -var x1 0.05 -var z1 0.0099 -var x2 0 -var z2 0.011 -var x3 0.05 -var z3 0.0298 -var moving 2
