#!/bin/sh
# Run one tutorial's deck, as it is, through Debian LIGGGHTS and through pyliggghts, each in its
# own folder (NAME/liggghts, NAME/pyliggghts), and through LIGGGHTS once more with a neighbour
# skin 1.5 times larger (NAME/liggghts_skin: LIGGGHTS' own spread); keep each run's log and last
# snapshot, and draw them (NAME/NAME.png).
#
#     examples/tutorials/run_both.sh NAME          (NAME: packing or movingMeshGran)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
name=$1
cd "$here/$name"
deck=$(ls in.* | head -n 1)
for engine in liggghts pyliggghts liggghts_skin; do
    rm -rf "$engine"
    mkdir -p "$engine/post"
    cp "$deck" "$engine/"
    [ -d meshes ] && cp -r meshes "$engine/"
    if [ "$engine" = liggghts_skin ]; then
        python - "$engine/$deck" <<'PY'
import re, sys
path = sys.argv[1]
text = open(path).read()
text = re.sub(r"^(neighbor\s+)(\S+)", lambda m: f"{m[1]}{float(m[2]) * 1.5:g}", text, count=1, flags=re.M)
open(path, "w").write(text)
PY
    fi
    if [ "$engine" != pyliggghts ]; then
        (cd "$engine" && liggghts -in "$deck" -log log.txt > /dev/null)
    else
        (cd "$engine" && python -m pyliggghts -in "$deck" -log log.txt > /dev/null)
    fi
    # the last snapshot is enough for the picture; the others would only weigh on the repository
    # (custom/vtk also writes each snapshot's bounding box, *_boundingBox_N.vtk)
    last=$(ls "$engine"/post/*.vtk | grep -v boundingBox | sed 's/.*_\([0-9]*\)\.vtk$/\1 &/' | sort -n |
           tail -n 1 | cut -d' ' -f2)
    find "$engine/post" -type f ! -path "$last" -delete
done
python "$here/plot_tutorial.py" "$name"
