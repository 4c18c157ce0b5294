#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# hdrtone view: the page's size against the same image as a Radiance .hdr written by hdrtone, for
# real images, and the time to the first frame of a 2 MP page in headless chromium (software
# WebGL), measured through the DevTools protocol (bench/view_first_frame.mjs, 5 fresh pages), also
# opened on mantiuk08, and mantiuk08's statistics and curve solve in the page (bench/view_mantiuk08.mjs).
#   bash bench/view.sh [build/bin/hdrtone] [data folder] [node_modules parent, default build/view-node]
set -euo pipefail
cd "$(dirname "$0")/.."
hdrtone=${1:-build/bin/hdrtone}
data=${2:-${HDRTONE_DATA:-../shared/data}}
node_dir=${3:-build/view-node}
command -v chromium >/dev/null || { echo "chromium is missing (bash scripts/deps.sh)" >&2; exit 1; }
[ -d "$node_dir/node_modules/puppeteer-core" ] ||
    npm install --prefix "$node_dir" --no-audit --no-fund --silent puppeteer-core@26 >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "| image | size | .hdr bytes | page bytes | page / .hdr |"
echo "|---|---|---|---|---|"
for f in hdr/empty_warehouse_01_1k.hdr hdr/mpi_atrium_3.hdr hdr/kiara_1_dawn_1k.hdr hdr/studio_small_03_1k.hdr \
         exr/Desk.exr exr/MtTamWest.exr exr/Cannon.exr; do
    "$hdrtone" convert "$data/$f" "$tmp/same.hdr" >/dev/null
    "$hdrtone" view "$data/$f" "$tmp/page.html"
    size=$("$hdrtone" info "$data/$f" | awk '/^size:/ { print $2 "x" $4 }')
    h=$(stat -c %s "$tmp/same.hdr"); p=$(stat -c %s "$tmp/page.html")
    echo "| $f | $size | $h | $p | $(awk -v p="$p" -v h="$h" 'BEGIN { printf "%.2f", p / h }') |"
done

echo
"$hdrtone" tile "$data/hdr/empty_warehouse_01_1k.hdr" "$tmp/big.hdr" --width 2048 --height 1024
"$hdrtone" view "$tmp/big.hdr" "$tmp/big.html"
echo "2 MP page (empty_warehouse_01_1k tiled to 2048x1024): $(stat -c %s "$tmp/big.html") bytes, .hdr $(stat -c %s "$tmp/big.hdr") bytes"
echo "time to first frame (ms; first_frame_ms from navigation start, wall_ms from page.goto in node):"
node bench/view_first_frame.mjs "$tmp/big.html" "$(realpath "$node_dir")/node_modules" 5
echo
echo "the same page opened on mantiuk08 (the page solves its tone curve before the first frame):"
node bench/view_first_frame.mjs "$tmp/big.html#op=mantiuk08" "$(realpath "$node_dir")/node_modules" 5
echo
echo "mantiuk08 in the 2 MP page: statistics and tone-curve solve per setting (ms):"
node bench/view_mantiuk08.mjs "$tmp/big.html" "$(realpath "$node_dir")/node_modules"
