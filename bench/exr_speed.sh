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

# hdrtone: the CLI when it reads EXR, else the bench program (decided once, outside the timing).
probe=$work/probe.exr
cp "$work/big_zip.exr" "$probe"
if [ -x "$build/bin/hdrtone" ] && "$build/bin/hdrtone" convert "$probe" "$work/probe.pfm" >/dev/null 2>&1; then
    ours=("$build/bin/hdrtone" convert)
else
    ours=("$build/bin/hdrtone_exr_to_pfm")
fi
echo "hdrtone: ${ours[*]}"

best() {  # "wall cpu": the best wall and the best user + system time (s) of $runs runs of "$@"
    local best=999999 cpu=999999 t
    for _ in $(seq "$runs"); do
        /usr/bin/time -o "$work/time" -f "%e %U %S" "$@" >/dev/null 2>&1
        read -r t u s < <(tail -1 "$work/time")
        best=$(python3 -c "print(min($best, $t))")
        cpu=$(python3 -c "print(round(min($cpu, $u + $s), 2))")
    done
    echo "$best $cpu"
}

# On a loaded machine the wall time measures the scheduler; CPU time (user + system) is shown
# too. pfstools' CPU time is that of /usr/bin/time's child, sh, which includes both processes.
printf "| file | hdrtone wall / CPU | convert wall / CPU | pfsinexr + pfsoutpfm wall / CPU | wall speed-up |\n|---|---|---|---|---|\n"
for c in zip piz; do
    in=$work/big_$c.exr
    if ! "${ours[@]}" "$in" "$work/ours.pfm" 2>"$work/err"; then
        printf "| %s | (%s) | | | |\n" "$c" "$(head -c 80 "$work/err")"
        continue
    fi
    read -r h hc < <(best "${ours[@]}" "$in" "$work/ours.pfm")
    read -r m mc < <(best /usr/bin/convert "$in" "$work/im.pfm")
    read -r p pc < <(best sh -c 'pfsinexr "$0" | pfsoutpfm "$1"' "$in" "$work/pfs.pfm")
    printf "| %s | %s / %s s | %s / %s s | %s / %s s | %.2fx |\n" "$c" "$h" "$hc" "$m" "$mc" "$p" "$pc" \
        "$(python3 -c "print(min($m, $p) / $h)")"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
