#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets with clang (-fsanitize=fuzzer,address,undefined) into build-fuzz/ ($HDRTONE_FUZZ_DIR)
# and runs each target for SECONDS (default 60), one after the other on one core:
#   bash fuzz/run.sh [SECONDS] [TARGET...]
# Targets: read-<format> for every entry of the format table (asked from the binary, so a new
# format is fuzzed without changes here), rows-<format> for every format with a row reader (the
# streamed path, checked against read_image on the same file), zlib (our INFLATE and DEFLATE below PNG), read-auto
# (decode_image's sniffing) and cli (the command-line parser and tone_map).
# Seeds: fuzz/seeds/<format>/, the hostile corpus tests/corpus/<format>/, and the small real
# images of $HDRTONE_DATA (default ../shared/data). Each target's corpus grows in
# build-fuzz/corpus/<target>/; crashes land in build-fuzz/artifacts/<target>/ and make the
# script fail. Summary per target (executions, coverage) at the end and in build-fuzz/summary.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=${HDRTONE_FUZZ_DIR:-build-fuzz}  # build and output folder
shift || true
if ! command -v clang++-14 >/dev/null || [ ! -e /usr/lib/llvm-14/lib/clang/14*/lib/linux/libclang_rt.fuzzer-x86_64.a ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq clang-14 libclang-rt-14-dev >/dev/null
fi
CXX=clang++-14 cmake -S . -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHDRTONE_FUZZ=ON \
    -DHDRTONE_BUILD_TESTS=OFF >/dev/null
cmake --build "$out" -j"${HDRTONE_FUZZ_BUILD_JOBS:-2}" --target read_fuzzer cli_fuzzer zlib_fuzzer >/dev/null
bin=$out/bin
data=${HDRTONE_DATA:-../shared/data}

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    for f in $("$bin/read_fuzzer" --list-formats); do targets+=("read-$f"); done
    for f in $("$bin/read_fuzzer" --list-row-formats); do targets+=("rows-$f"); done
    targets+=(zlib read-auto cli)
fi

# Small real images (< 64 KiB) as extra seeds, sorted into a folder per format by the reader.
small=$out/seeds-data
rm -rf "$small" && mkdir -p "$small"
if [ -d "$data" ]; then
    find "$data" -type f -size -64k \( -name '*.hdr' -o -name '*.pfm' -o -name '*.ppm' -o -name '*.pgm' \
        -o -name '*.bmp' -o -name '*.png' \) -exec cp {} "$small/" \;
fi

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
: > "$out/summary.txt"
for t in "${targets[@]}"; do
    corpus=$out/corpus/$t
    artifacts=$out/artifacts/$t
    mkdir -p "$corpus" "$artifacts"
    seeds=()
    case $t in
        cli) exe=$bin/cli_fuzzer; args=(); seeds+=(fuzz/seeds/cli) ;;
        zlib) exe=$bin/zlib_fuzzer; args=(); seeds+=(fuzz/seeds/zlib) ;;
        read-auto) exe=$bin/read_fuzzer; args=(--format=auto)
                   for d in fuzz/seeds/* tests/corpus/*; do
                       [ -d "$d" ] && [ "$d" != fuzz/seeds/cli ] && [ "$d" != fuzz/seeds/zlib ] && seeds+=("$d")
                   done
                   seeds+=("$small") ;;
        read-* | rows-*) exe=$bin/read_fuzzer; f=${t#*-}; args=(--format="$f")
                [ "${t%%-*}" = rows ] && args=(--rows)
                for d in "fuzz/seeds/$f" "tests/corpus/$f"; do [ -d "$d" ] && seeds+=("$d"); done
                seeds+=("$small") ;;
        *) echo "fuzz/run.sh: unknown target $t" >&2; exit 2 ;;
    esac
    log=$out/$t.log
    echo "== $t: ${seconds}s (log $log)"
    set +e
    "$exe" "${args[@]}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$artifacts/" "$corpus" "${seeds[@]}" >"$log" 2>&1
    rc=$?
    set -e
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1 || echo '?')
    line="$t: ${seconds}s, ${execs:-?} executions, ${cov:-no coverage line}, corpus $(ls "$corpus" | wc -l) files"
    if [ $rc -ne 0 ]; then
        line+=", FAILED (exit $rc): $(ls "$artifacts" | head -3 | tr '\n' ' ')"
        grep -m3 -E 'ERROR|SUMMARY|_fuzzer: ' "$log" >&2 || true
        status=1
    fi
    echo "$line" | tee -a "$out/summary.txt"
done
exit $status
