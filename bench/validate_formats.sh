#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Validates the Radiance RGBE reader and writer against an independent decoder, pfstools
# (`pfsin x.hdr | pfsout x.pfm`): every .hdr in the data folder (default ../shared/data/hdr)
# decoded by hdrtone and by pfstools, the largest error per file relative to each pixel's
# largest channel; then every file written by hdrtone and read back through pfstools.
# The comparison itself is the test program test_io_rgbe_pfstools, so the script and the
# test suite cannot disagree. Installs pfstools when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v pfsin >/dev/null || ! command -v pfsout >/dev/null; then
    sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq pfstools
fi
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DHDRTONE_BUILD_TESTS=ON >/dev/null
cmake --build "$build" -j2 --target test_io_rgbe_pfstools >/dev/null
echo "RGBE vs pfstools; expected bound 0.5/128 = 0.0039 (half a mantissa step: pfstools decodes"
echo "without Radiance's +0.5), plus 1e-5 of float rounding"
"$build/bin/test_io_rgbe_pfstools" --gtest_brief=1 | grep -E "max relative error|read by pfstools|FAILED|PASSED"
