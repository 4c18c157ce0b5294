#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's default-vs---auto pictures: an operator at its defaults beside the same operator
# with the values --auto chose, each labelled with its TMQI Q, for two real images.
#   bash scripts/auto_pictures.sh [build/bin/hdrtone] [data folder]
# Writes docs/auto_<image>_<operator>.png (ImageMagick joins and labels the two halves).
set -euo pipefail
cd "$(dirname "$0")/.."
hdrtone=${1:-build/bin/hdrtone}
data=${2:-${HDRTONE_DATA:-../shared/data}}
command -v convert >/dev/null || apt-get install -y -qq imagemagick >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
q() { "$hdrtone" score "$1" "$2" | awk '$1 == "Q" || $1 == "Q:" {print $NF; exit}'; }
for pair in studio_small_03_1k:reinhard05 kiara_1_dawn_1k:mantiuk08; do
    image=${pair%%:*} op=${pair##*:}
    hdr=$data/hdr/$image.hdr
    "$hdrtone" "$op" "$hdr" "$tmp/default.png"
    chose=$("$hdrtone" "$op" "$hdr" "$tmp/auto.png" --auto 2>&1 >/dev/null | sed -n 's/.*--auto: \(--.*\)/\1/p' | head -1 || true)
    qd=$(q "$hdr" "$tmp/default.png") qa=$(q "$hdr" "$tmp/auto.png")
    label() { convert "$1" -resize 512x -gravity south -background '#202020' -fill white -pointsize 15 \
        -splice 0x24 -annotate +0+4 "$2" "$3"; }
    label "$tmp/default.png" "$op defaults: Q $qd" "$tmp/a.png"
    label "$tmp/auto.png" "$op --auto ($chose): Q $qa" "$tmp/b.png"
    convert "$tmp/a.png" "$tmp/b.png" +append "docs/auto_${image}_$op.png"
    echo "docs/auto_${image}_$op.png: default Q $qd, --auto Q $qa ($chose)"
done
