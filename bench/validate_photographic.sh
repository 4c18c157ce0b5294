#!/bin/sh
# SPDX-License-Identifier: MIT
# Checks reinhard02 (global), drago03 and reinhard05 against Debian's pfstmo on the real images.
#   bench/validate_photographic.sh [BUILD_DIR]   (default: build; needs build/bin/hdrtone)
# Installs pfstools and pfstmo when missing. pfstools reads the Radiance originals (hdr/);
# hdrtone reads their PPM copies (ppm/, the same radiance with EXPOSURE divided out), writes
# --encode linear results unclamped as HDR PPM (--hdr-output), and compare_images.py prints the
# PSNR over R, G, B (peak 1), skipping the pixels where pfstmo wrote NaN (zero luminance).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
hdrtone=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../../shared/data}
python=/usr/bin/python3
compare="$python $here/compare_images.py"

if ! command -v pfstmo_reinhard02 >/dev/null 2>&1; then
    apt-get install -y pfstools pfstmo >/dev/null
fi
$python -c 'import numpy' 2>/dev/null || apt-get install -y python3-numpy >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

timed() {  # timed LABEL command...: runs the command, prints its wall time
    label=$1; shift
    start=$(date +%s.%N)
    "$@"
    end=$(date +%s.%N)
    printf '  %-34s %.2f s\n' "$label" "$(echo "$end - $start" | bc)"
}

for image in mpi_atrium_3 kiara_1_dawn_1k; do
    hdr=$data/hdr/$image.hdr
    ppm=$data/ppm/$image.ppm
    echo "== $image"
    timed "pfstmo_reinhard02 (with pfsin/out)" sh -c "pfsin '$hdr' | pfstmo_reinhard02 | pfsout '$work/ref_r02.pfm'"
    timed "hdrtone reinhard02 (with PPM I/O)" "$hdrtone" reinhard02 "$ppm" "$work/r02.ppm" --encode linear --hdr-output
    printf '  reinhard02 global: '; $compare "$work/ref_r02.pfm" "$work/r02.ppm"

    timed "pfstmo_drago03" sh -c "pfsin '$hdr' | pfstmo_drago03 | pfsout '$work/ref_d03.pfm'"
    timed "hdrtone drago03" "$hdrtone" drago03 "$ppm" "$work/d03.ppm" --encode linear --hdr-output
    printf '  drago03: '; $compare "$work/ref_d03.pfm" "$work/d03.ppm"

    # pfstmo stores the Reinhard-Devlin response through an sRGB -> XYZ conversion, so the PFM
    # holds the sRGB-decoded response: encode it back before comparing (operators.md 0.6).
    # The Debian binary (it reports pfstools 2.1.0) defaults to --chromatic 0.5 --light 0.75
    # (see --verbose), not the 0 / 1 of its man page and of the paper, so both are given.
    timed "pfstmo_reinhard05" sh -c "pfsin '$hdr' | pfstmo_reinhard05 --chromatic 0 --light 1 | pfsout '$work/ref_r05.pfm'"
    timed "hdrtone reinhard05" "$hdrtone" reinhard05 "$ppm" "$work/r05.ppm" --hdr-output
    printf '  reinhard05 (c 0, l 1): '; $compare "$work/ref_r05.pfm" "$work/r05.ppm" --ref-transform srgb-encode --affine
    pfsin "$hdr" | pfstmo_reinhard05 | pfsout "$work/ref_r05d.pfm"
    "$hdrtone" reinhard05 "$ppm" "$work/r05d.ppm" --hdr-output --chromatic 0.5 --light 0.75
    printf '  reinhard05 (c 0.5, l 0.75, pfstmo defaults): '
    $compare "$work/ref_r05d.pfm" "$work/r05d.ppm" --ref-transform srgb-encode --affine
    # pfstmo's key uses ln(min L) with zero pixels included, so an image with a black pixel
    # (mpi_atrium_3 has 6 zero values) gets k = 0 and m = 0.3; ours takes the smallest positive
    # L. With m forced to 0.3 the two agree on that image (and, as expected, no longer on the
    # images without black pixels).
    "$hdrtone" reinhard05 "$ppm" "$work/r05m.ppm" --hdr-output --contrast 0.3
    printf '  reinhard05 (c 0, l 1) --contrast 0.3: '
    $compare "$work/ref_r05.pfm" "$work/r05m.ppm" --ref-transform srgb-encode --affine
done
