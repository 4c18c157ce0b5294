#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds hdrtone (Release), writes the bundled sample scene, and tone-maps it with every
# operator of the registry into demo-out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
out=demo-out
mkdir -p "$out"
build/bin/hdrtone scene "$out/sample.ppm"
for op in $(build/bin/hdrtone list --names); do
    build/bin/hdrtone "$op" "$out/sample.ppm" "$out/$op.ppm"
    echo "wrote $out/$op.ppm"
done
echo "sample HDR scene: $out/sample.ppm; results of every operator: $out/"
