#!/bin/sh
# SPDX-License-Identifier: MIT
# Checks durand02 and mantiuk06 against Debian's pfstmo on real images, and writes
# side-by-side PNGs (pfstmo | hdrtone, and Luminance HDR | hdrtone) under $OUT (default /tmp/bilateral_ops).
#   bench/validate_bilateral_ops.sh [BUILD_DIR]
# Both results are display-linear; compare_display.py divides each by its own 99.5th
# percentile luminance, applies gamma 2.2 and prints the PSNR (pixels where pfstmo wrote NaN
# are counted and skipped).
# Parameter mapping (operators.md 2.5): pfstmo's durand02 works in ln units with the range
# kernel exp(-d^2 / sigma^2) and base contrast as ln ratio; ours in log10 with exp(-d^2 / (2 sigma^2))
# and a plain ratio: -r 0.4 -> --sigma-range 0.4 / (sqrt 2 ln 10) = 0.123, -c 5 -> --contrast e^5 = 148.4.
# pfstmo's frequency-domain Gaussian has an effective sigma of about s / pi horizontally
# (s ny / (pi nx) vertically), so -s 31.4 is compared with --sigma-spatial 10.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
hdrtone=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../../shared/data}
python=/usr/bin/python3
out=${OUT:-/tmp/bilateral_ops}
mkdir -p "$out"
compare="$python $here/compare_display.py"

command -v pfstmo_durand02 >/dev/null 2>&1 || apt-get install -y pfstools pfstmo >/dev/null
$python -c 'import numpy' 2>/dev/null || apt-get install -y python3-numpy >/dev/null

ops=${OPS:-durand02 mantiuk06}
for image in mpi_atrium_3 kiara_1_dawn_1k forest_slope_1k empty_warehouse_01_1k potsdamer_platz_1k; do
    hdr=$data/hdr/$image.hdr
    echo "== $image"
    for op in $ops; do
        case $op in
        durand02)
            pfsin "$hdr" 2>/dev/null | pfstmo_durand02 -s 31.4 -r 0.4 -c 5 2>/dev/null | pfsout "$out/ref_$op.pfm"
            "$hdrtone" durand02 "$hdr" "$out/our_$op.pfm" --encode linear --sigma-spatial 10 \
                --sigma-range 0.123 --contrast 148.4 --color mantiuk09 ;;
        mantiuk06)
            # pfstmo stops at 200 CG iterations; --verbose says whether it reached its tolerance.
            pfsin "$hdr" 2>/dev/null | pfstmo_mantiuk06 --factor 0.1 --saturation 0.8 --verbose 2>"$out/log" \
                | pfsout "$out/ref_$op.pfm"
            grep -o 'Not converged.*' "$out/log" | sed 's/^/  pfstmo: /' || true
            "$hdrtone" mantiuk06 "$hdr" "$out/our_$op.pfm" --encode linear --factor 0.1 --saturation 0.8 ;;
        esac
        printf '  %-10s vs pfstmo: ' "$op"
        $compare "$out/ref_$op.pfm" "$out/our_$op.pfm" --png "$out/${image}_${op}_pfstmo_vs_ours.png"
        # Luminance HDR (its defaults; it applies the sRGB curve itself) next to ours with
        # --encode srgb, both as 8-bit PNG, for looking at (different parameters: no PSNR bound).
        if command -v luminance-hdr-cli >/dev/null 2>&1; then
            lhdr_op=$op; [ "$op" = durand02 ] && lhdr_op=durand
            luminance-hdr-cli -l "$hdr" --tmo "$lhdr_op" -o "$out/lhdr.png" >/dev/null 2>&1
            "$hdrtone" "$op" "$hdr" "$out/ours.png" 2>/dev/null
            "$hdrtone" convert "$out/lhdr.png" "$out/lhdr.pfm" 2>/dev/null
            "$hdrtone" convert "$out/ours.png" "$out/ours.pfm" 2>/dev/null
            printf '  %-10s vs LHDR (defaults, encoded): ' "$op"
            $compare "$out/lhdr.pfm" "$out/ours.pfm" --raw --png "$out/${image}_${op}_lhdr_vs_ours.png"
        fi
    done
done
