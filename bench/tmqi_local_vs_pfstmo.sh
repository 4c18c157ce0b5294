#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Issue 12's quality check: TMQI of hdrtone's 8-bit output (defaults, sRGB) against TMQI of
# pfstmo's output of the same operator (its defaults) brought to the display the way the issue
# states: divided by its own 99.5th-percentile luminance, clipped, gamma 2.2, 8 bits. Both are
# scored by `hdrtone score` against the same HDR. Prints a markdown table.
# usage: bench/tmqi_local_vs_pfstmo.sh [BUILD_DIR] [IMAGE...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
shift || true
hdrtone=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../../shared/data}
images=("$@")
[ ${#images[@]} -gt 0 ] || images=(mpi_atrium_3 kiara_1_dawn_1k forest_slope_1k potsdamer_platz_1k)
command -v pfstmo_fattal02 >/dev/null 2>&1 || apt-get install -y -qq pfstools pfstmo >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
normalise() {  # PFM -> 8-bit PNG: / p99.5 luminance, clip, gamma 2.2
    /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, numpy as np, cv2
a = cv2.imread(sys.argv[1], cv2.IMREAD_UNCHANGED).astype(np.float64)  # BGR
a[~np.isfinite(a)] = 0
y = 0.0722 * a[..., 0] + 0.7152 * a[..., 1] + 0.2126 * a[..., 2]
p = np.percentile(y, 99.5)
a = np.clip(a / (p if p > 0 else 1), 0, 1) ** (1 / 2.2)
cv2.imwrite(sys.argv[2], np.round(a * 255).astype(np.uint8))
PY
}
q() { "$hdrtone" score "$1" "$2" | awk '$1 == "Q" || $1 == "Q:" {print $NF; exit}'; }
echo "| image | operator | TMQI hdrtone | TMQI pfstmo (normalised) | difference |"
echo "|---|---|---|---|---|"
for image in "${images[@]}"; do
    hdr=$data/hdr/$image.hdr
    pfsin "$hdr" > "$work/in.pfs"
    for op in durand02 fattal02 mantiuk06 ferradans11; do
        pfstmo_$op < "$work/in.pfs" 2>/dev/null | pfsout "$work/ref.pfm"
        normalise "$work/ref.pfm" "$work/ref.png"
        "$hdrtone" "$op" "$hdr" "$work/ours.png" 2>/dev/null
        a=$(q "$hdr" "$work/ours.png"); b=$(q "$hdr" "$work/ref.png")
        printf '| %s | %s | %s | %s | %+.4f |\n' "$image" "$op" "$a" "$b" "$(echo "$a - $b" | bc -l)"
    done
done
