#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# What --auto gains: TMQI Q of the full-resolution 8-bit result at the defaults and with --auto,
# for reinhard02, drago03, reinhard05 and mantiuk08 on every image of the data folder's hdr/
# (images below 11x11 are skipped: TMQI needs an 11x11 window). Writes a markdown table to
# bench/results/auto_gain.md (or the file given) and prints it.
#   bash bench/auto_gain.sh [build/bin/hdrtone] [data folder] [output.md]
set -euo pipefail
cd "$(dirname "$0")/.."
hdrtone=${1:-build/bin/hdrtone}
data=${2:-${HDRTONE_DATA:-../shared/data}}
out=${3:-bench/results/auto_gain.md}
threads=${THREADS:-2}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

q_of() { "$hdrtone" score "$1" "$2" --threads "$threads" | awk '$1 == "Q" { print $2 }'; }

{
    echo "# --auto: TMQI Q at the defaults and with --auto (full image)"
    echo
    echo "\`bash bench/auto_gain.sh\` ($(date -u +%Y-%m-%d), $("$hdrtone" version)). Q of the whole 8-bit"
    echo "result; --auto searches on a proxy of at most 0.5 Mpx (40 renders), keeps the choice only if"
    echo "the full image scores no lower than without --auto (else \"--auto chose\" shows the defaults),"
    echo "and renders the full image with the values it prints. Default --encode srgb for reinhard02 and"
    echo "drago03. Search boxes: reinhard02 --key [0.02, 0.8] and --white [0.5, 64] (log), drago03"
    echo "--bias [0.5, 1], reinhard05 --brightness [-8, 8] and --contrast [0.3, 1], mantiuk08 --contrast"
    echo "[0.5, 2] (log); a choice on a bound (--white 64, --bias 1, --contrast 2) means the box limited it."
    echo "Times are whole processes on a shared 2-core machine (load average about 5), --threads $threads."
    echo
    echo "| image | size | operator | Q default | Q --auto | gain | --auto chose | time --auto |"
    echo "|---|---|---|---|---|---|---|---|"
    for f in "$data"/hdr/*.hdr; do
        name=$(basename "$f")
        size=$("$hdrtone" info "$f" | sed -n 's/^size: \([0-9]*\) x \([0-9]*\).*/\1x\2/p')
        w=${size%x*}; h=${size#*x}
        if [ "$w" -lt 11 ] || [ "$h" -lt 11 ]; then
            echo "| $name | $size | (all) | skipped: below TMQI's 11x11 window | | | | |"
            continue
        fi
        for op in reinhard02 drago03 reinhard05 mantiuk08; do
            "$hdrtone" "$op" "$f" "$tmp/default.png" --force --threads "$threads" 2>/dev/null
            start=$(date +%s.%N)
            "$hdrtone" "$op" "$f" "$tmp/auto.png" --auto --force --threads "$threads" 2>"$tmp/err"
            seconds=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.2f s", e - s }')
            chose=$(sed -n "s/^hdrtone $op: --auto: \(--.*\)/\1/p" "$tmp/err")
            qd=$(q_of "$f" "$tmp/default.png")
            qa=$(q_of "$f" "$tmp/auto.png")
            gain=$(awk -v a="$qa" -v d="$qd" 'BEGIN { printf "%+.4f", a - d }')
            echo "| $name | $size | $op | $qd | $qa | $gain | \`${chose:-(defaults kept)}\` | $seconds |"
        done
    done
} > "$out"
cat "$out"
