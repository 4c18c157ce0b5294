#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench/exr_speed.sh [BUILD_DIR] [RUNS]: whole-process OpenEXR -> PFM, hdrtone against
# ImageMagick's convert and pfstools (pfsinexr | pfsoutpfm), on an 8.4 MP HALF image (3840 x
# 2200, made by OpenCV from ../shared/data/exr/KernerEnvLatLong.exr) in ZIP and PIZ. Prints the
# best wall time of RUNS runs (default 5) of each, and hdrtone's speed-up over the fastest other.
# hdrtone runs as `hdrtone convert IN OUT.pfm` once the CLI reads EXR, else as
# bench/micro/exr_to_pfm.cpp (configure with -DHDRTONE_BUILD_BENCH=ON).
# Needs: python3-opencv, imagemagick (with its EXR coder), pfstools.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
runs=${2:-5}
data=${HDRTONE_DATA:-$here/../../shared/data}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 - "$data/exr/KernerEnvLatLong.exr" "$work" <<'PY'
import sys, cv2, numpy as np
img = cv2.imread(sys.argv[1], cv2.IMREAD_UNCHANGED)[:, :, :3]
big = np.maximum(cv2.resize(img, (3840, 2200), interpolation=cv2.INTER_CUBIC), 0).astype(np.float32)
for name, c in (("zip", cv2.IMWRITE_EXR_COMPRESSION_ZIP), ("piz", cv2.IMWRITE_EXR_COMPRESSION_PIZ)):
    cv2.imwrite(f"{sys.argv[2]}/big_{name}.exr", big,
                [cv2.IMWRITE_EXR_TYPE, cv2.IMWRITE_EXR_TYPE_HALF, cv2.IMWRITE_EXR_COMPRESSION, c])
PY

ours() {
    if "$build/bin/hdrtone" convert "$1" "$2" >/dev/null 2>&1; then
        "$build/bin/hdrtone" convert "$1" "$2"
    else
        "$build/bin/hdrtone_exr_to_pfm" "$1" "$2"
    fi
}

best() {  # best wall time in seconds of $runs runs of "$@"
    local best=999999 t
    for _ in $(seq "$runs"); do
        /usr/bin/time -o "$work/time" -f "%e" "$@" >/dev/null 2>&1
        t=$(tail -1 "$work/time")
        best=$(python3 -c "print(min($best, $t))")
    done
    echo "$best"
}

export -f ours
export build
printf "| file | hdrtone | convert | pfsinexr + pfsoutpfm | speed-up |\n|---|---|---|---|---|\n"
for c in zip piz; do
    in=$work/big_$c.exr
    if ! ours "$in" "$work/ours.pfm" 2>"$work/err"; then
        printf "| %s | (%s) | | | |\n" "$c" "$(head -c 80 "$work/err")"
        continue
    fi
    h=$(best bash -c 'ours "$0" "$1"' "$in" "$work/ours.pfm")
    m=$(best /usr/bin/convert "$in" "$work/im.pfm")
    p=$(best sh -c 'pfsinexr "$0" | pfsoutpfm "$1"' "$in" "$work/pfs.pfm")
    printf "| %s | %s s | %s s | %s s | %.2fx |\n" "$c" "$h" "$m" "$p" "$(python3 -c "print(min($m, $p) / $h)")"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
