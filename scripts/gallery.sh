#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates docs/gallery.png, the README's picture of one real image through every operator
# (with default parameters), each panel labelled with its name and TMQI: `hdrtone sheet` draws
# the whole contact sheet itself (no ImageMagick). Needs a build (scripts/demo.sh); the input is
# a CC0 Poly Haven panorama from ../shared/data.
#   bash scripts/gallery.sh [input] [hdrtone]
set -euo pipefail
cd "$(dirname "$0")/.."
input=${1:-../shared/data/hdr/empty_warehouse_01_1k.hdr}
hdrtone=${2:-build/bin/hdrtone}
"$hdrtone" sheet "$input" docs/gallery.png --columns 4 --width 240
echo "wrote docs/gallery.png from $input"
