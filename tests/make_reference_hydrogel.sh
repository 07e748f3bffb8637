#!/bin/sh
# Regenerate the LIGGGHTS reference trajectories under tests/data/hydrogel/traj_*/ and the
# two-sphere collision outputs under tests/data/collision/ by running the `liggghts` binary
# (Debian LIGGGHTS-PUBLIC 3.8.0 produced the committed files).
#
# Usage: tests/make_reference_hydrogel.sh [default] [multicontact] [default_skin0.0041] [collision]
#        (no argument: all four, one after the other; separate invocations may run in parallel)
# Environment: LIGGGHTS=path/to/binary (default: liggghts)
#
# Hydrogel decks: the tutorial decks in examples/hydrogel/ with three changes, applied by sed so the
# rest of each deck stays byte-identical:
#   - a text dump `traj` of id x y z vx vy vz omegax omegay omegaz fx fy fz with 15 significant
#     digits, sorted by id, defined before the first `run 1` with period 1 (so steps 0 and 1 are
#     written) and switched to every 1000 steps right after it;
#   - the first `run ${ts_move} upto` becomes `run 10000 upto` and everything after it is dropped;
#   - variant default_skin0.0041 also changes `neighbor 0.004 bin` to `neighbor 0.0041 bin`, which
#     should only affect speed and therefore measures LIGGGHTS' own spread.
# The dumps dmp/dmp2 (VTK) stay in the decks; dumps change nothing in the trajectory.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
LIGGGHTS=${LIGGGHTS:-liggghts}
fmt='%d'
for _ in 1 2 3 4 5 6 7 8 9 10 11 12; do fmt="$fmt %.15g"; done

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

now() { date +%s.%N; }

make_traj_deck() {  # make_traj_deck SOURCE_DECK SKIN
    sed -E \
        -e "s/^neighbor([[:space:]]+)0\\.004 bin\$/neighbor\\1$2 bin/" \
        -e "/^run[[:space:]]+1\$/i dump\t\ttraj all custom 1 post/traj_*.txt id x y z vx vy vz omegax omegay omegaz fx fy fz\\
dump_modify\ttraj format \"$fmt\" sort id" \
        -e "/^run[[:space:]]+1\$/a dump_modify\ttraj every 1000" \
        -e 's/^run[[:space:]]+\$\{ts_move\} upto$/run\t\t10000 upto/' \
        -e '/^run\t\t10000 upto$/q' \
        "$1"
}

run_hydrogel() {  # run_hydrogel VARIANT
    case $1 in
        default)            deck=in.hydrogel_default;      skin=0.004;  force=piston_force_default.txt ;;
        multicontact)       deck=in.hydrogel_multicontact; skin=0.004;  force=piston_force_multicontact.txt ;;
        default_skin0.0041) deck=in.hydrogel_default;      skin=0.0041; force=piston_force_default.txt ;;
        *) echo "unknown variant $1" >&2; exit 2 ;;
    esac
    work=$tmp/$1
    cp -r "$root/examples/hydrogel" "$work"
    rm -f "$work"/post/*
    make_traj_deck "$work/$deck" "$skin" > "$work/in.traj_$1"
    grep -q '^run		10000 upto$' "$work/in.traj_$1" || { echo "sed did not find the run line" >&2; exit 1; }
    t0=$(now)
    (cd "$work" && "$LIGGGHTS" -in "in.traj_$1" -log log.txt > /dev/null)
    t1=$(now)
    out=$root/tests/data/hydrogel/traj_$1
    rm -rf "$out"
    mkdir -p "$out"
    cp "$work/in.traj_$1" "$work/log.txt" "$work/post/$force" "$work"/post/traj_*.txt "$out/"
    echo "$1: 10000 steps, wall time $(awk "BEGIN{printf \"%.1f\", $t1 - $t0}") s"
}

run_collision() {
    work=$tmp/collision
    cp -r "$root/tests/data/collision" "$work"
    mkdir -p "$work/post"
    for c in headon oblique; do
        deck=in.collision_$c
        [ $c = headon ] && deck=in.collision
        (cd "$work" && "$LIGGGHTS" -in "$deck" -log "log_$c.txt" > /dev/null)
        cp "$work/post/dump_$c.txt" "$work/log_$c.txt" "$root/tests/data/collision/"
    done
    echo "collision: done"
}

[ $# -eq 0 ] && set -- default multicontact default_skin0.0041 collision
for v in "$@"; do
    if [ "$v" = collision ]; then run_collision; else run_hydrogel "$v"; fi
done
