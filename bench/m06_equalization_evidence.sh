#!/bin/sh
# SPDX-License-Identifier: MIT
# mantiuk06 --contrast-equalization against pfstmo_mantiuk06 -e 0.1, and why they differ
# (bench/results/2026-12-18_mantiuk06_equalization_pfstmo_bug.md). Needs pfstools + pfstmo, /usr/bin/python3
# with numpy, and a build with -DHDRTONE_BUILD_BENCH=ON (hdrtone, hdrtone_m06_evidence).
#
#   bench/m06_equalization_evidence.sh [BUILD_DIR] [WORK_DIR] [IMAGE...]
#
# Images are names under the shared data folder's hdr/ (default: five 1k images and the atrium).
# Outputs already in WORK_DIR are reused. One Markdown table row per image on stdout.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
work=${2:-/tmp/m06_evidence}
[ $# -ge 2 ] && shift 2 || shift $#
data=${HDRTONE_DATA:-$here/../../shared/data}/hdr
images=${*:-forest_slope_1k kiara_1_dawn_1k adams_place_bridge_1k potsdamer_platz_1k empty_warehouse_01_1k mpi_atrium_3}
tool=$build/bin/hdrtone_m06_evidence
cli=$build/bin/hdrtone
psnr() { /usr/bin/python3 "$here/compare_display.py" "$1" "$2" | sed 's/PSNR //; s/ dB//'; }
mkdir -p "$work"
cd "$work"
echo "| image | ours vs pfstmo | re-impl. vs pfstmo | re-impl. 2000 vs pfstmo 2000 | pfstmo 200 / 2000 err | re-impl. err | floor | pfstmo's picture in pfstmo's / the paper's system | pfstmo's algorithm, paper targets: its. / vs ours | pfstmo's equation solved vs pfstmo / vs ours | re-impl. 2000 vs ours | bench paper system vs ours |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for i in $images; do
    in=$data/$i.hdr
    [ -s $i.pfs ] || pfsin "$in" > $i.pfs
    [ -s $i.pf200.pfm ] || pfstmo_mantiuk06 -e 0.1 -v < $i.pfs 2> $i.pf200.log | pfsout $i.pf200.pfm
    [ -s $i.pf200s1.pfm ] || pfstmo_mantiuk06 -e 0.1 -s 1 < $i.pfs 2> $i.pf200s1.log | pfsout $i.pf200s1.pfm
    [ -s $i.pf2000.pfm ] || pfstmo_mantiuk06 -e 0.1 --itmax 2000 < $i.pfs 2> $i.pf2000.log | pfsout $i.pf2000.pfm
    [ -s $i.ours.pfm ] || "$cli" mantiuk06 "$in" $i.ours.pfm --contrast-equalization --encode linear > /dev/null
    err200=$(sed -n 's/.*error = \([0-9.e-]*\).*/\1/p' $i.pf200.log)
    err2000=$(sed -n 's/.*error = \([0-9.e-]*\).*/\1/p' $i.pf2000.log)
    "$tool" "$in" --targets pfstmo --solver plain-cg --out $i.re200.pfm --at $i.pf200s1.pfm > $i.re200.txt
    "$tool" "$in" --targets pfstmo --solver plain-cg --itmax 2000 --out $i.re2000.pfm > $i.re2000.txt
    "$tool" "$in" --targets paper --solver plain-cg --itmax 2000 --out $i.papercg.pfm --at $i.pf200s1.pfm > $i.papercg.txt
    "$tool" "$in" --targets pfstmo --solver ours --out $i.quirksolved.pfm > $i.quirksolved.txt
    "$tool" "$in" --targets paper --solver ours --out $i.paperours.pfm > $i.paperours.txt
    floor=$(sed -n 's/.*floor .* \([0-9.]*\)$/\1/p' $i.re200.txt)
    re_err=$(sed -n 's/.*reported error \([0-9.]*\).*/\1/p' $i.re200.txt)
    at_pf=$(sed -n 's/^at .*relative residual \([0-9.]*\).*/\1/p' $i.re200.txt)
    at_paper=$(sed -n 's/^at .*relative residual \([0-9.]*\).*/\1/p' $i.papercg.txt)
    its=$(sed -n 's/.*plain-cg: \([0-9]*\) iterations.*/\1/p' $i.papercg.txt)
    echo "| $i | $(psnr $i.ours.pfm $i.pf200.pfm) | $(psnr $i.re200.pfm $i.pf200.pfm) | $(psnr $i.re2000.pfm $i.pf2000.pfm) | $err200 / $err2000 | $re_err | $floor | $at_pf / $at_paper | $its / $(psnr $i.papercg.pfm $i.ours.pfm) | $(psnr $i.quirksolved.pfm $i.pf200.pfm) / $(psnr $i.quirksolved.pfm $i.ours.pfm) | $(psnr $i.re2000.pfm $i.ours.pfm) | $(psnr $i.paperours.pfm $i.ours.pfm) |"
done
