#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# PNG size and speed against ImageMagick: each real image is tone-mapped once to an 8-bit P6
# PPM (clamp-gamma, default settings), then that same PPM is encoded to PNG by `hdrtone convert`
# and by ImageMagick's `convert` (its defaults: zlib level 7, adaptive filters). Times are the
# best of 3 runs of the whole command, reading the PPM included.
#   bash bench/png_size.sh [build/bin/hdrtone] [data folder]
set -euo pipefail
cd "$(dirname "$0")/.."
hdrtone=${1:-build/bin/hdrtone}
data=${2:-${HDRTONE_DATA:-../shared/data}}
# /usr/bin first: a stand-in `convert` may sit earlier on PATH.
magick=$(PATH=/usr/bin:$PATH command -v convert)
command -v "$magick" >/dev/null || { echo "ImageMagick convert is missing (bash scripts/deps.sh)" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "/usr/bin/time is missing (apt-get install time)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

best_of_3() {  # prints "wall/cpu": the fastest wall and user + system times of the command, in ms
    local best_wall="" best_cpu=""
    for _ in 1 2 3; do
        /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$@" >/dev/null 2>&1
        local wall cpu
        read -r wall cpu < <(awk '{ printf "%d %d\n", 1000 * $1, 1000 * ($2 + $3) }' "$tmp/time")
        if [ -z "$best_wall" ] || [ "$wall" -lt "$best_wall" ]; then best_wall=$wall; fi
        if [ -z "$best_cpu" ] || [ "$cpu" -lt "$best_cpu" ]; then best_cpu=$cpu; fi
    done
    echo "$best_wall/$best_cpu"
}

printf "%-28s %11s %10s %10s %7s %12s %12s\n" image pixels hdrtone magick size% "ours ms" "IM ms"
total_ours=0 total_magick=0
for f in "$data"/ppm/*.ppm "$data"/hdr/*.hdr "$data"/pfm/*.pfm; do
    [ -f "$f" ] || continue
    name=$(basename "$f")
    if ! "$hdrtone" clamp-gamma "$f" "$tmp/in.ppm" --binary --force >/dev/null 2>&1; then
        printf "%-28s skipped: this build cannot read it\n" "$name"
        continue
    fi
    pixels=$("$hdrtone" info "$tmp/in.ppm" | sed -n 's/^size: .*(\([0-9]*\) pixels)/\1/p')
    [ "$pixels" -ge 4096 ] || { printf "%-28s skipped: only %s pixels\n" "$name" "$pixels"; continue; }
    t_ours=$(best_of_3 "$hdrtone" convert "$tmp/in.ppm" "$tmp/ours.png" --force)
    t_magick=$(best_of_3 "$magick" "$tmp/in.ppm" "$tmp/magick.png")
    ours=$(stat -c %s "$tmp/ours.png")
    magick_size=$(stat -c %s "$tmp/magick.png")
    total_ours=$((total_ours + ours))
    total_magick=$((total_magick + magick_size))
    printf "%-28s %11s %10s %10s %6s%% %12s %12s\n" "$name" "$pixels" "$ours" "$magick_size" \
        "$(awk -v a="$ours" -v b="$magick_size" 'BEGIN { printf "%+.1f", 100 * (a - b) / b }')" "$t_ours" "$t_magick"
done
printf "%-28s %11s %10s %10s %6s%%\n" total "" "$total_ours" "$total_magick" \
    "$(awk -v a="$total_ours" -v b="$total_magick" 'BEGIN { printf "%+.1f", 100 * (a - b) / b }')"
echo "(size% = how much larger our PNG is; ImageMagick's PNG also carries gAMA, cHRM, bKGD, tIME and tEXt chunks)"
