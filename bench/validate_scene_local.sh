#!/bin/sh
# SPDX-License-Identifier: MIT
# ashikhmin02 and lischinski06 against luminance-hdr-cli (--tmo ashikhmin / --tmo lischinski,
# both with -G 2.2 since their output is linear) on the real images: TMQI of both 8-bit results
# (hdrtone score), side-by-side PNGs (Luminance HDR | hdrtone) in OUT_DIR, then whole-process
# timings and peak RSS on the 8.4 MP benchmark input (mpi_atrium_3 tiled to 4096x2048).
#   bench/validate_scene_local.sh [BUILD_DIR] [OUT_DIR] [RUNS]   (defaults: build, a temporary folder, 3)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
out=${2:-}
runs=${3:-3}
hdrtone=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../../shared/data}
python=/usr/bin/python3

if ! command -v luminance-hdr-cli >/dev/null 2>&1; then
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
    $SUDO apt-get install -y luminance-hdr >/dev/null
fi
[ -x /usr/bin/time ] || apt-get install -y time >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "$out" ] || out=$work
mkdir -p "$out"

q() { "$hdrtone" score "$1" "$2" | awk '$1 == "Q" { print $2 }'; }

images="mpi_atrium_3 kiara_1_dawn_1k adams_place_bridge_1k forest_slope_1k potsdamer_platz_1k studio_small_03_1k empty_warehouse_01_1k"
for pair in ashikhmin02:ashikhmin lischinski06:lischinski; do
    op=${pair%%:*}
    ref=${pair#*:}
    echo "== $op vs luminance-hdr-cli --tmo $ref -G 2.2: TMQI Q of the 8-bit results"
    echo "| image | Luminance HDR | hdrtone | difference |"
    echo "|---|---|---|---|"
    for image in $images; do
        hdr=$data/hdr/$image.hdr
        luminance-hdr-cli -l "$hdr" --tmo "$ref" -G 2.2 -o "$work/lhdr.png" >/dev/null 2>&1
        "$hdrtone" "$op" "$hdr" "$work/ours.png" 2>/dev/null
        ql=$(q "$hdr" "$work/lhdr.png")
        qo=$(q "$hdr" "$work/ours.png")
        echo "| $image | $ql | $qo | $(echo "$qo $ql" | awk '{ printf "%+.4f", $1 - $2 }') |"
        $python -c "
import cv2, numpy as np, sys
a, b = cv2.imread(sys.argv[1]), cv2.imread(sys.argv[2])
cv2.imwrite(sys.argv[3], np.concatenate([a, b], axis=1))" "$work/lhdr.png" "$work/ours.png" "$out/${op}_$image.png"
    done
done

echo "== whole process, 8.4 MP (mpi_atrium_3 tiled to 4096x2048, RGBE in), $runs runs each"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$hdrtone" tile "$data/hdr/mpi_atrium_3.hdr" "$work/big.hdr" --width 4096 --height 2048
echo "| job | wall s (median) | CPU s (user+sys, median) | peak RSS MB (max) |"
echo "|---|---|---|---|"
measure() {  # name command...: runs it $runs times, prints one row
    name=$1
    shift
    : > "$work/times"
    i=0
    while [ $i -lt "$runs" ]; do
        /usr/bin/time -f "%e %U %S %M" -o "$work/t" "$@" >/dev/null 2>&1
        cat "$work/t" >> "$work/times"
        i=$((i + 1))
    done
    $python -c "
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
wall = statistics.median(r[0] for r in rows); cpu = statistics.median(r[1] + r[2] for r in rows)
print(f'| {sys.argv[2]} | {wall:.2f} | {cpu:.2f} | {max(r[3] for r in rows) / 1024:.0f} |')" "$work/times" "$name"
}
for pair in ashikhmin02:ashikhmin lischinski06:lischinski; do
    op=${pair%%:*}
    ref=${pair#*:}
    measure "hdrtone $op (P6 out)" "$hdrtone" "$op" "$work/big.hdr" "$work/big.ppm" --binary
    measure "luminance-hdr-cli --tmo $ref (JPEG out)" luminance-hdr-cli -l "$work/big.hdr" --tmo "$ref" -G 2.2 -o "$work/big.jpg"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
