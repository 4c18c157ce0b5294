#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench/batch.sh [BUILD_DIR] [RUNS]: the batch form over a folder of real images.
#  1. The acceptance case: every image of ../shared/data/{hdr,exr,pfm,ppm} plus one broken file
#     (a PPM whose raster is cut short), tone-mapped by reinhard02 into one folder: prints the
#     exit status, the files written and the report.
#  2. The parallelism choice: the same folder with files at once, each single-threaded
#     (--jobs N, N = --threads), against one after another with the pool inside each (--jobs 1),
#     for reinhard02 (global), reinhard02 --local and convert to PFM. Best wall time of RUNS runs
#     (default 3, alternating) and the peak resident memory (/usr/bin/time -f %M).
# Needs: time (Debian's package, for /usr/bin/time).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
runs=${2:-3}
threads=${THREADS:-$(nproc)}
data=${HDRTONE_DATA:-$here/../../shared/data}
hdrtone=$build/bin/hdrtone
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

inputs=()
for f in "$data"/hdr/* "$data"/exr/* "$data"/pfm/* "$data"/ppm/*; do inputs+=("$f"); done
printf 'P6\n4 4\n255\nab' >"$work/broken.ppm"
# Inputs whose stems repeat (kiara_1_dawn_1k.hdr and .ppm, mpi_atrium_3.hdr and .ppm) would be
# a usage error in one folder: the second of each is left out.
declare -A seen
set_inputs=()
for f in "${inputs[@]}" "$work/broken.ppm"; do
    stem=$(basename "${f%.*}")
    [ -n "${seen[$stem]:-}" ] && continue
    seen[$stem]=1
    set_inputs+=("$f")
done

echo "## acceptance: ${#set_inputs[@]} files, one broken"
echo
set +e
"$hdrtone" reinhard02 "${set_inputs[@]}" --out-dir "$work/out" 2>"$work/err"
status=$?
set -e
echo "exit status: $status"
echo "files written: $(ls "$work/out" | wc -l) of $((${#set_inputs[@]} - 1)) good inputs"
echo "report:"
sed 's/^/    /' "$work/err"
echo

# One run: prints "wall_seconds peak_kib cpu_seconds" (cpu: user + system).
run() {
    rm -rf "$work/o"
    /usr/bin/time -f '%e %M %U %S' -o "$work/time" "$hdrtone" "$@" --out-dir "$work/o" --quiet --threads "$threads" \
        2>/dev/null || true
    # The last line: /usr/bin/time puts "Command exited with non-zero status N" before it.
    read -r wall kib user sys < <(tail -n 1 "$work/time")
    echo "$wall $kib $(python3 -c "print($user + $sys)")"
}

echo "## files at once (--jobs $threads, each single-threaded) vs one after another (--jobs 1, $threads threads inside)"
echo
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
echo
echo "| command | --jobs 1: best s | CPU s | peak MB | --jobs $threads: best s | CPU s | peak MB | speed-up |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
good=("${set_inputs[@]:0:${#set_inputs[@]}-1}")
for cmd in "reinhard02" "reinhard02 --local" "convert --format pfm"; do
    best1=1e9 best2=1e9 mem1=0 mem2=0 cpu1=1e9 cpu2=1e9
    for ((i = 0; i < runs; i++)); do
        read -r t m c < <(run $cmd "${good[@]}" --jobs 1)
        best1=$(python3 -c "print(min($best1, $t))"); mem1=$((m > mem1 ? m : mem1)); cpu1=$(python3 -c "print(round(min($cpu1, $c), 2))")
        read -r t m c < <(run $cmd "${good[@]}" --jobs "$threads")
        best2=$(python3 -c "print(min($best2, $t))"); mem2=$((m > mem2 ? m : mem2)); cpu2=$(python3 -c "print(round(min($cpu2, $c), 2))")
    done
    echo "| $cmd | $best1 | $cpu1 | $((mem1 / 1024)) | $best2 | $cpu2 | $((mem2 / 1024)) | $(python3 -c "print(f'{$best1 / $best2:.2f}')") |"
done
