#!/bin/bash
# SPDX-License-Identifier: MIT
# Streaming (issue 16): peak memory and time of clamp-gamma, reinhard02 and mantiuk08 from a
# 134 MP (16384x8192) Radiance file, streamed, against the 8.4 MP (4096x2048) run of the same job.
# CPU time (user + sys) as well as wall time: on the shared machine the wall time is noisy.
#   bash bench/streaming.sh [BUILD_DIR] [WORK_DIR]     (defaults: build, /tmp/hdrtone-streaming)
# Needs /usr/bin/time (Debian package time). Prints a Markdown table.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
work=${2:-/tmp/hdrtone-streaming}
bin=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../shared/data}
mkdir -p "$work"
src=$data/hdr/mpi_atrium_3.hdr
[ -f "$work/atrium_4k.hdr" ] || "$bin" tile "$src" "$work/atrium_4k.hdr" --width 4096 --height 2048
[ -f "$work/atrium_16k.hdr" ] || "$bin" tile "$src" "$work/atrium_16k.hdr" --width 16384 --height 8192 --max-memory 20G

# One run: wall seconds, CPU seconds (user + sys) and peak RSS (MB) from /usr/bin/time -v.
measure() {
    local log=$work/time.log
    /usr/bin/time -v "$@" 2> "$log" > /dev/null || { cat "$log" >&2; return 1; }
    local wall cpu rss
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s}' "$log")
    cpu=$(awk -F': ' '/(User|System) time \(seconds\)/ {s += $2} END {printf "%.2f", s}' "$log")
    rss=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2 / 1024}' "$log")
    echo "$wall $cpu $rss"
}

echo "| job | input | output | path | wall s | CPU s | ns / px (wall) | peak RSS MB |"
echo "|---|---|---|---|---|---|---|---|"
for op in clamp-gamma reinhard02 mantiuk08; do
    for out in ppm pfm; do
        extra=(); [ "$out" = ppm ] && extra=(--binary)
        for size in 4k 16k; do
            in=$work/atrium_$size.hdr
            px=$([ $size = 4k ] && echo 8388608 || echo 134217728)
            # 4k: the in-memory path (a pipe as input: read whole, as before); 16k: streamed.
            if [ $size = 4k ]; then
                read -r wall cpu rss < <(measure bash -c "\"$bin\" $op - \"$work/out.$out\" --format $out ${extra[*]} < \"$in\"")
                path="in memory (stdin)"
            else
                read -r wall cpu rss < <(measure "$bin" $op "$in" "$work/out.$out" "${extra[@]}")
                path="streamed"
            fi
            nspx=$(awk -v w="$wall" -v p="$px" 'BEGIN {printf "%.1f", w * 1e9 / p}')
            echo "| $op | $size | $out | $path | $wall | $cpu | $nspx | $rss |"
        done
    done
done
rm -f "$work/out.ppm" "$work/out.pfm" "$work/time.log"
echo
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
