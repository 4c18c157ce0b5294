#!/bin/sh
# SPDX-License-Identifier: MIT
# Checks fattal02 and ferradans11 against Debian's pfstmo on the real images, and writes
# side-by-side PNGs (pfstmo | hdrtone, and Luminance HDR | hdrtone) for a visual check.
#   bench/validate_fourier_ops.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, a temporary folder)
# Both results are brought to the same display scale by compare_display.py (each divided by its
# own 99.5th-percentile luminance, clipped, gamma 2.2); the PSNR is printed per image.
# fattal02 runs with --reference-size 0 (pfstmo's level rule) for the comparison; its default
# (size-independent levels) is reported too. pfstmo's multigrid solver (-m) is compared with
# both exact solves (its own DCT path and ours) to show how far it is from the equation.
# ferradans11's PSNR is also given per band of rows: pfstmo's FFT convolution wraps the image
# around (top rows see the bottom ones); ours mirrors the borders, so the two differ mostly there.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
out=${2:-}
hdrtone=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../../shared/data}
python=/usr/bin/python3
compare="$python $here/compare_display.py"

command -v pfstmo_fattal02 >/dev/null 2>&1 || apt-get install -y pfstools pfstmo >/dev/null
$python -c 'import numpy' 2>/dev/null || apt-get install -y python3-numpy >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "$out" ] || out=$work
mkdir -p "$out"

images="mpi_atrium_3 kiara_1_dawn_1k adams_place_bridge_1k forest_slope_1k potsdamer_platz_1k studio_small_03_1k empty_warehouse_01_1k"
ops=${OPS:-fattal02 ferradans11}

for image in $images; do
    hdr=$data/hdr/$image.hdr
    echo "== $image"
    pfsin "$hdr" > "$work/in.pfs"
    case " $ops " in *" fattal02 "*)
        pfstmo_fattal02 < "$work/in.pfs" | pfsout "$work/ref_fft.pfm"
        # -m alone also changes the defaults (gamma 1, noise 0.01, detail level 0): give the
        # DCT path's values so that only the solver differs.
        pfstmo_fattal02 -m --gamma 0.8 --noise 0.002 --detail-level 3 < "$work/in.pfs" | pfsout "$work/ref_mg.pfm"
        pfstmo_fattal02 -m < "$work/in.pfs" | pfsout "$work/ref_mgd.pfm"
        "$hdrtone" fattal02 "$hdr" "$work/f02m.pfm" --encode linear --reference-size 0 --gamma 1 --noise 0.01 --detail-level 0 2>/dev/null
        "$hdrtone" fattal02 "$hdr" "$work/f02.pfm" --encode linear --reference-size 0 2>/dev/null
        "$hdrtone" fattal02 "$hdr" "$work/f02d.pfm" --encode linear 2>/dev/null
        printf '  fattal02 vs pfstmo (DCT solver):         '; $compare "$work/ref_fft.pfm" "$work/f02.pfm" --png "$out/fattal02_pfstmo_$image.png"
        printf '  fattal02 (default levels) vs pfstmo:     '; $compare "$work/ref_fft.pfm" "$work/f02d.pfm"
        printf '  pfstmo multigrid vs pfstmo DCT:          '; $compare "$work/ref_mg.pfm" "$work/ref_fft.pfm"
        printf '  pfstmo multigrid vs fattal02:            '; $compare "$work/ref_mg.pfm" "$work/f02.pfm" --png "$out/fattal02_pfstmo_mg_$image.png"
        printf '  pfstmo -m (its defaults) vs fattal02 with them: '; $compare "$work/ref_mgd.pfm" "$work/f02m.pfm"
        ;;
    esac
    case " $ops " in *" ferradans11 "*)
        # pfstmo stores the [0, 1] result through an sRGB -> XYZ conversion (operators.md 0.6):
        # the PFM holds sRGB-decoded values, which is display-linear light, as ours is.
        pfstmo_ferradans11 < "$work/in.pfs" 2>/dev/null | pfsout "$work/ref_fe.pfm"
        "$hdrtone" ferradans11 "$hdr" "$work/fe.pfm" --encode linear 2>/dev/null
        printf '  ferradans11 vs pfstmo:                   '; $compare "$work/ref_fe.pfm" "$work/fe.pfm" --bands --png "$out/ferradans11_pfstmo_$image.png"
        ;;
    esac
done
