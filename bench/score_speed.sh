#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Whole-process speed of `hdrtone score` on a 2 MP pair (target <= 0.3 s) and of
# `hdrtone reinhard02 --auto` on a 2 MP image (target <= 5 s): best of 5 wall times with
# /usr/bin/time, file reading and writing included. The 2 MP input is kiara_1_dawn_1k.hdr
# (1024x512) tiled, mirrored at the seams, to 2048x1024 (2.1 MP) as Radiance RGBE; the LDR is
# its drago03 result as an 8-bit PNG.
#   bash bench/score_speed.sh [build/bin/hdrtone] [data folder] [threads]
set -euo pipefail
cd "$(dirname "$0")/.."
hdrtone=${1:-build/bin/hdrtone}
data=${2:-${HDRTONE_DATA:-../shared/data}}
threads=${3:-2}
[ -x /usr/bin/time ] || { echo "/usr/bin/time is missing (apt-get install time)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

best_of_5() {  # prints the fastest wall time of the command, in seconds, and its CPU time
    local best="" best_cpu=""
    for _ in 1 2 3 4 5; do
        /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$@" >/dev/null 2>&1
        read -r wall cpu < <(awk '{ printf "%.2f %.2f\n", $1, $2 + $3 }' "$tmp/time")
        if [ -z "$best" ] || awk -v a="$wall" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$wall; fi
        if [ -z "$best_cpu" ] || awk -v a="$cpu" -v b="$best_cpu" 'BEGIN { exit !(a < b) }'; then best_cpu=$cpu; fi
    done
    echo "$best s wall (cpu $best_cpu s)"
}

"$hdrtone" tile "$data/hdr/kiara_1_dawn_1k.hdr" "$tmp/big.hdr" --width 2048 --height 1024
"$hdrtone" drago03 "$tmp/big.hdr" "$tmp/big.png"
echo "input: 2048x1024 RGBE + 8-bit PNG, --threads $threads, $(nproc) cores"
echo "read only (hdrtone info, HDR):       $(best_of_5 "$hdrtone" info "$tmp/big.hdr" --threads "$threads")"
echo "read only (hdrtone info, PNG):       $(best_of_5 "$hdrtone" info "$tmp/big.png" --threads "$threads")"
echo "hdrtone score HDR LDR:               $(best_of_5 "$hdrtone" score "$tmp/big.hdr" "$tmp/big.png" --threads "$threads")"
echo "hdrtone score HDR LDR --map m.png:   $(best_of_5 "$hdrtone" score "$tmp/big.hdr" "$tmp/big.png" --map "$tmp/map.png" --threads "$threads")"
echo "hdrtone reinhard02 (defaults):       $(best_of_5 "$hdrtone" reinhard02 "$tmp/big.hdr" "$tmp/out.png" --threads "$threads")"
echo "hdrtone reinhard02 --auto:           $(best_of_5 "$hdrtone" reinhard02 "$tmp/big.hdr" "$tmp/auto.png" --auto --threads "$threads")"
