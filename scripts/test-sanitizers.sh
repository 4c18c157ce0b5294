#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds hdrtone and its tests with AddressSanitizer and UndefinedBehaviorSanitizer into
# build-sanitize/ and runs the whole suite there (CI runs this after scripts/test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHDRTONE_SANITIZE=ON -DHDRTONE_BUILD_TESTS=ON >/dev/null
cmake --build build-sanitize -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The installed-package test builds the example without sanitizers; it is covered by the Release run.
# view.firefox runs hdrtone as view.browser does (a subset): only the Release run has it (CI time).
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" -E '^(package\.|view\.firefox$)'
