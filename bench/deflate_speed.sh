#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# bench/deflate_speed.sh [BUILD_DIR] [RUNS]: DEFLATE / INFLATE against zlib, and the whole-process
# jobs that depend on them against ImageMagick.
#  1. In memory, on real data: the filtered rows of a tone-mapped real image (the inflated IDAT
#     of the PNG hdrtone writes of the 8.4 MP atrium, clamp-gamma) and the raw, predicted half
#     data of an OpenEXR ZIP file (its blocks inflated): hdrtone's zlib_compress (levels 1, 6;
#     all threads and one) and zlib_decompress (bench/micro/deflate_bench.cpp) against Python's
#     zlib (the system zlib; one thread), sizes and MB/s of uncompressed bytes, wall and CPU.
#  2. 8-bit P6 -> PNG of the 8.4 MP atrium (4096 x 2048), whole process, `hdrtone convert` against
#     ImageMagick's `convert` (zlib level 7, adaptive filters), alternating, best of RUNS; sizes.
#  3. bench/exr_speed.sh (EXR HALF ZIP -> PFM against ImageMagick and pfstools).
# Needs a build with -DHDRTONE_BUILD_BENCH=ON, python3 (+ python3-opencv for 3), imagemagick.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
runs=${2:-5}
data=${HDRTONE_DATA:-$here/../../shared/data}
ht=$build/bin/hdrtone
im=/usr/bin/convert-im6.q16
[ -x "$im" ] || im=/usr/bin/convert
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$ht" tile "$data/hdr/mpi_atrium_3.hdr" "$work/big.pfm" --width 4096 --height 2048 >/dev/null
"$ht" clamp-gamma "$work/big.pfm" "$work/big.ppm" --binary --force >/dev/null
"$ht" convert "$work/big.ppm" "$work/ours.png" --force >/dev/null

OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 - "$data/exr/KernerEnvLatLong.exr" "$work" <<'PY'
import sys, struct, zlib, cv2, numpy as np
work = sys.argv[2]
# The PNG's filtered rows: its IDAT data inflated.
b = open(f"{work}/ours.png", "rb").read(); p = 8; idat = b""
while p < len(b):
    n, = struct.unpack(">I", b[p:p + 4])
    if b[p + 4:p + 8] == b"IDAT": idat += b[p + 8:p + 8 + n]
    p += 12 + n
open(f"{work}/png_rows.raw", "wb").write(zlib.decompress(idat))
# An 8.4 MP HALF ZIP EXR (as bench/exr_speed.sh makes it) and its blocks inflated.
img = cv2.imread(sys.argv[1], cv2.IMREAD_UNCHANGED)[:, :, :3]
big = np.maximum(cv2.resize(img, (3840, 2200), interpolation=cv2.INTER_CUBIC), 0).astype(np.float32)
cv2.imwrite(f"{work}/big_zip.exr", big, [cv2.IMWRITE_EXR_TYPE, cv2.IMWRITE_EXR_TYPE_HALF,
            cv2.IMWRITE_EXR_COMPRESSION, cv2.IMWRITE_EXR_COMPRESSION_ZIP])
e = open(f"{work}/big_zip.exr", "rb").read(); p = 8; height = None
while e[p] != 0:  # attributes: name\0 type\0 size value
    name_end = e.index(b"\0", p); type_end = e.index(b"\0", name_end + 1)
    size, = struct.unpack("<i", e[type_end + 1:type_end + 5])
    if e[p:name_end] == b"dataWindow":
        x0, y0, x1, y1 = struct.unpack("<4i", e[type_end + 5:type_end + 21]); height = y1 - y0 + 1
    p = type_end + 5 + size
p += 1
chunks = (height + 15) // 16  # ZIP: 16 scan lines per block
offsets = struct.unpack(f"<{chunks}Q", e[p:p + 8 * chunks])
raw = bytearray()
for o in offsets:
    n, = struct.unpack("<i", e[o + 4:o + 8])
    raw += zlib.decompress(e[o + 8:o + 8 + n])
open(f"{work}/exr_half.raw", "wb").write(raw)
PY

python_zlib() {  # FILE RUNS: Python's zlib, best of RUNS
    /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, time, zlib
d = open(sys.argv[1], "rb").read(); runs = int(sys.argv[2]); mb = len(d) / 1e6
def best(f):
    w = c = 1e9
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time(); f()
        w, c = min(w, time.perf_counter() - t0), min(c, time.process_time() - c0)
    return w, c
for level in (1, 6):
    z = zlib.compress(d, level)
    cw, cc = best(lambda: zlib.compress(d, level))
    dw, dc = best(lambda: zlib.decompress(z, 15, len(d)))  # output buffer of the known size
    print(f"zlib    level {level} threads 1: size {len(z)} ({100 * len(z) / len(d):.2f}%), compress "
          f"{mb / cw:.1f} MB/s wall {mb / cc:.1f} MB/s cpu, decompress into a new buffer "
          f"{mb / dw:.1f} MB/s wall {mb / dc:.1f} MB/s cpu")
PY
}

for f in png_rows exr_half; do
    echo "## $f.raw ($(stat -c %s "$work/$f.raw") bytes)"
    "$build/bin/hdrtone_deflate_bench" "$work/$f.raw" "$runs"
    python_zlib "$work/$f.raw" "$runs"
done

best() {  # LABEL CMD...: best wall and CPU (user + system) of one run each call
    /usr/bin/time -o "$work/time" -f "%e %U %S %M" "${@:2}" >/dev/null 2>&1
    read -r w u s m < "$work/time"
    echo "$1 $w $(python3 -c "print(round($u + $s, 2))") $m"
}
echo "## 8-bit P6 -> PNG, 4096 x 2048, $runs alternating runs (wall s, CPU s, peak KB)"
for _ in $(seq "$runs"); do
    best hdrtone "$ht" convert "$work/big.ppm" "$work/ours.png" --force
    best ImageMagick "$im" "$work/big.ppm" "$work/im.png"
done | sort | awk '{ if (!($1 in w) || $2 < w[$1]) w[$1] = $2; if (!($1 in c) || $3 < c[$1]) c[$1] = $3; m[$1] = $4 }
    END { for (k in w) printf "%s: best wall %.2f s, best CPU %.2f s, peak %d KB\n", k, w[k], c[k], m[k] }'
echo "sizes: hdrtone $(stat -c %s "$work/ours.png"), ImageMagick $(stat -c %s "$work/im.png") bytes"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"

echo "## EXR HALF ZIP -> PFM (bench/exr_speed.sh)"
bash "$here/exr_speed.sh" "$build" "$runs"
