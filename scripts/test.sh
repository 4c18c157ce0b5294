#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds hdrtone with its tests (Release) and runs the whole suite with CTest.
# The real-image tests read ../shared/data (override with HDRTONE_DATA=folder).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DHDRTONE_BUILD_TESTS=ON >/dev/null
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)"
