#!/bin/sh
# Regenerates tests/data/insertion_stream/ with Debian's LIGGGHTS 3.8.0 (`liggghts`, one process):
# the insert_stream and meshGran tutorials, shortened, with a 15-digit text dump at the steps the
# tests compare (tests/data/insertion_stream/README.md).
set -e
TUT=${TUT:-/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public}
OUT=$(cd "$(dirname "$0")" && pwd)/data/insertion_stream
FORMAT='"%d %d %.15g %.15g %.15g %.15g %.15g %.15g %.15g"'

make_case() {  # name deck edits...
    name=$1; deck=$2; shift 2
    rm -rf "$OUT/$name"; mkdir -p "$OUT/$name/post"
    cp -r "$TUT/$name/meshes" "$OUT/$name/"
    cp "$TUT/$name/$deck" "$OUT/$name/$deck"
    for edit in "$@"; do python3 -c "$edit" "$OUT/$name/$deck"; done
    (cd "$OUT/$name" && liggghts -in "$deck" > /dev/null && rm -f post/*.vtk post/*.restart && mv log.liggghts log.txt)
}

# the edits: python one-liners replacing a whole line of the deck
REPL='import sys; p=sys.argv[1]; s=open(p).read(); old, new = OLD, NEW; assert old in s, old; open(p, "w").write(s.replace(old, new, 1))'

make_case insert_stream in.insert_stream \
    "$(echo "$REPL" | sed "s|OLD, NEW|'run\\\\t\\\\t100000', 'run\\\\t\\\\t60100'|")" \
    "$(echo "$REPL" | sed "s|OLD, NEW|'#insert particles\\\\n', '#15-digit text dump at the compared steps: every 500 steps to 3001, then each insertion step\\\\nvariable\\\\tdstep equal (step<3001)*(step+500)+(step>=3001)*(floor((step-1)/30000+1)*30000+1)\\\\ndump\\\\t\\\\td all custom 1 post/dump.txt id type x y z vx vy vz radius\\\\ndump_modify\\\\td every v_dstep first yes format $FORMAT\\\\n\\\\n#insert particles\\\\n'|")"

make_case meshGran in.meshGran \
    "$(echo "$REPL" | sed "s|OLD, NEW|'run\\\\t\\\\t\\\\t10000 upto', 'run\\\\t\\\\t\\\\t4000 upto'|")" \
    "$(echo "$REPL" | sed "s|OLD, NEW|'run\\\\t\\\\t\\\\t40000 upto', 'run\\\\t\\\\t\\\\t5000 upto'|")" \
    "$(echo "$REPL" | sed "s|OLD, NEW|'dump \\\\t\\\\tdmpstl all mesh/stl 300 post/dump*.stl\\\\n', '#15-digit text dump at the compared steps: each insertion step (1, 401, 801, ...)\\\\nvariable\\\\tdstep equal (step<1)+(step>=1)*((floor((step-1)/400)+1)*400+1)\\\\ndump\\\\t\\\\td all custom 1 post/dump.txt id type x y z vx vy vz radius\\\\ndump_modify\\\\td every v_dstep first yes format $FORMAT\\\\n'|")"

# variants of the insert_stream deck: the other keywords of the stream (insertion steps 1, 20001)
OLD_FIX="'nparticles 5000 &\\n\\t\\tvel constant 0. -0.5 -2. particlerate 1000 &\\n\\t\\toverlapcheck yes insertion_face ins_mesh extrude_length 0.6'"
variant() {  # name, the fix's words after distributiontemplate pdd1
    rm -rf "$OUT/$1"; mkdir -p "$OUT/$1/post"
    cp -r "$OUT/insert_stream/meshes" "$OUT/$1/"
    sed -e "s|^run\t\t60100|run\t\t20001|" \
        -e "s|^variable\tdstep equal .*|variable\tdstep equal (floor((step-1)/20000+1)*20000+1)|" \
        "$OUT/insert_stream/in.insert_stream" > "$OUT/$1/in.insert_stream"
    python3 -c "import sys; p=sys.argv[1]; s=open(p).read(); old=$OLD_FIX; assert old in s; open(p,'w').write(s.replace(old, sys.argv[2]))" "$OUT/$1/in.insert_stream" "$2"
    (cd "$OUT/$1" && liggghts -in in.insert_stream > /dev/null && rm -f post/*.vtk post/*.restart && mv log.liggghts log.txt)
}
variant stream_uniform "nparticles 5000 vel uniform 0. -0.5 -2. 0.1 0.2 0.3 particlerate 1000 overlapcheck no insert_every 20000 insertion_face ins_mesh duration 10000"
variant stream_gaussian "nparticles 5000 vel gaussian 0. -0.5 -2. 0.1 0.2 0.3 particlerate 1000 insert_every 20000 omega constant 1 2 3 insertion_face ins_mesh parallel yes"
