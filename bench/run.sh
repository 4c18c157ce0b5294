#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The benchmark suite, from a fresh clone: bash bench/run.sh [--quick] [--runs N]
# Installs the reference tools from Debian's packages (when missing), builds hdrtone Release
# with the microbenchmarks, makes the big inputs from ../shared/data with `hdrtone tile`, runs
# hdrtone and the reference tools on the same inputs (runs alternate between tools), and writes
# bench/results/<date>.md (and bench/results/latest.md).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"

packages=(pfstools pfstmo luminance-hdr imagemagick netpbm python3-opencv time)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
    echo "installing ${missing[*]}" >&2
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build="$root/build-bench"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DHDRTONE_BUILD_TESTS=OFF \
      -DHDRTONE_BUILD_BENCH=ON >/dev/null
cmake --build "$build" -j"$(nproc)" >/dev/null

exec /usr/bin/python3 "$here/bench.py" --bin "$build/bin" --data "$root/../shared/data" \
     --work "$root/bench/work" --results "$here/results" "$@"
