#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# What `hdrtone sheet` costs, and what tone mapping at full size before downscaling would cost
# instead: the wall time of the sheet (area downscale to the panel, every operator on the
# panel, TMQI of every panel, the PNG) against the sum of every operator's run at full size
# (`hdrtone OP IN out.pfm`, the tone mapping the other order needs before any downscale or
# score). Best of 3 for the sheet, one run per operator.
#   bash bench/sheet.sh [build/bin/hdrtone] [input] [panel width] [threads]
set -euo pipefail
cd "$(dirname "$0")/.."
hdrtone=${1:-build/bin/hdrtone}
input=${2:-${HDRTONE_DATA:-../shared/data}/hdr/empty_warehouse_01_1k.hdr}
width=${3:-240}
threads=${4:-2}
[ -x /usr/bin/time ] || { echo "/usr/bin/time is missing (apt-get install time)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

wall() {  # the wall time of one run, in seconds
    /usr/bin/time -f "%e" -o "$tmp/time" "$@" >/dev/null 2>&1
    cat "$tmp/time"
}

best=""
for _ in 1 2 3; do
    t=$(wall "$hdrtone" sheet "$input" "$tmp/sheet.png" --width "$width" --threads "$threads")
    if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$t; fi
done
total=0
for op in $("$hdrtone" list --names); do
    t=$(wall "$hdrtone" "$op" "$input" "$tmp/$op.pfm" --threads "$threads")
    total=$(awk -v a="$total" -v b="$t" 'BEGIN { printf "%.2f", a + b }')
done
echo "input: $input, panels $width wide, $("$hdrtone" list --names | wc -l) operators, --threads $threads, $(nproc) cores"
echo "hdrtone sheet (downscale, then tone-map each panel):  $best s wall"
echo "every operator at full size (hdrtone OP IN out.pfm):  $total s wall"
