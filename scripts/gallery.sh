#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates docs/gallery.png, the README's picture of one real image through every operator
# (with default parameters). Needs a build (scripts/demo.sh) and ImageMagick for the contact
# sheet; the input is a CC0 Poly Haven panorama from ../shared/data.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v montage >/dev/null || { sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo; $sudo apt-get install -y -qq imagemagick; }
input=${1:-../shared/data/hdr/empty_warehouse_01_1k.hdr}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
names=()
for op in $(build/bin/hdrtone list --names); do
    build/bin/hdrtone "$op" "$input" "$work/$op.png" 2>/dev/null
    names+=("$work/$op.png")
done
/usr/bin/montage -label '%t' "${names[@]}" -tile 4x -geometry 240x120+3+3 -pointsize 11 "$work/sheet.png"
/usr/bin/convert "$work/sheet.png" -strip -colors 256 PNG8:docs/gallery.png
echo "wrote docs/gallery.png from $input"
