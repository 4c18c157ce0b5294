#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Validates hdrtone's mantiuk08 against Debian's pfstmo_mantiuk08 (pfstools 2.2.0) on the real
# images: same display preset, same pixels per degree, both 8-bit, PSNR over all channels.
#
#   bench/validate_mantiuk08.sh [BUILD_DIR] [DISPLAY] [PPD]     (defaults: build lcd 30)
#
# Needs root or sudo for apt-get (pfstools, pfstmo) and python3 (PSNR, no numpy needed).
# Exit status 1 when an image falls below 32 dB.
#
# How the reference is made: `pfsin x.hdr | pfstmo_mantiuk08 -d pd=lcd -s ppd=30 | pfsout ref.pfm`.
# pfstmo_mantiuk08 applies the inverse display model itself and stores the resulting pixel
# values as if they were linear RGB (it converts them RGB -> XYZ into the pfs stream and tags
# LUMINANCE=DISPLAY). pfsout without --srgb/--gamma converts XYZ -> RGB and writes the
# values as they are, so ref.pfm holds exactly the display-encoded values, with no further
# gamma (pfstmo's man page: "the output ... should not be gamma corrected"); they are
# quantised to 8 bits below with hdrtone's rounding (pfsout's PPM writer truncates instead).
#
# Inputs: both read exactly the same floats: hdrtone the PPM copy (ppm/) of each image, pfstools
# a bit-exact PFM that hdrtone converts from it. (Feeding pfstools the Radiance originals instead
# costs about 10 dB: pfsin decodes RGBE without Radiance's +0.5 mantissa offset, 0.4 % darker.)
#
# Known, explained differences (what is left below ~0.5 code values on average):
#  * pfstmo's `if( ~gradient_exist )` is always true, so it adds +-1 "fake gradient" counts to
#    every background bin; the paper (and hdrtone by default) only to bins with no contrast.
#    --pfstmo-statistics reproduces the bug (and pfstmo's neighbour loop, which skips the
#    +0.7 contrast bin, and its rounding of negative bins); both PSNRs are printed, and the
#    largest difference of the two tone curves (pfstmo -o vs hdrtone --print-curve): with the
#    switch the curves agree to ~1e-4 log10, so what remains comes from the points below.
#  * pfstmo evaluates the display-side CSF through a 0.1-log10 lookup table, hdrtone exactly.
#  * pfstmo interpolates the tone curve linearly in linear luminance between 0.1-log10 nodes,
#    hdrtone in log-log as the paper defines the curve (pfstmo's table differs by < 1e-3 log10).
#  * pfstmo uses the XYZ Y row 0.2126729/0.7151522/0.0721750, hdrtone the Rec.709 0.2126/0.7152/0.0722.
#  * pfstmo ignores its own display size (-s): statistics and CSF always use 30 ppd. With a PPD
#    other than 30 the two programs differ by design.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
display=${2:-lcd}
ppd=${3:-30}
data=${HDRTONE_DATA:-$here/../shared/data}
images=(mpi_atrium_3 kiara_1_dawn_1k)

if ! command -v pfstmo_mantiuk08 >/dev/null || ! command -v pfsin >/dev/null; then
    sudo=""
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    $sudo apt-get install -y pfstools pfstmo >/dev/null
fi
if [ ! -x "$build/bin/hdrtone" ]; then
    cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$build" -j2 --target hdrtone >/dev/null
fi
hdrtone=$build/bin/hdrtone
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

psnr() {  # psnr OURS.ppm REF.pfm -> "PSNR_dB max_abs_diff mean_abs_diff" in 8-bit code values
    # The reference is kept as floats (PFM) and quantised here with the same rounding as
    # hdrtone's LDR writer, round(clamp(v, 0, 1) * 255): pfsout's own PPM writer truncates
    # (pixval)(v * 255), which alone would cost ~4 dB.
    python3 - "$1" "$2" <<'EOF'
import math, struct, sys
def read_ppm(path):
    data = open(path, 'rb').read()
    fields, i = [], 0
    while len(fields) < 4:
        while data[i:i + 1].isspace(): i += 1
        if data[i:i + 1] == b'#':
            while data[i:i + 1] != b'\n': i += 1
            continue
        j = i
        while not data[j:j + 1].isspace(): j += 1
        fields.append(data[i:j]); i = j
    if fields[0] != b'P6' or fields[3] != b'255': sys.exit('%s: not an 8-bit P6 file' % path)
    return int(fields[1]), int(fields[2]), data[i + 1:]
def read_pfm(path):
    data = open(path, 'rb').read()
    lines, i = [], 0
    while len(lines) < 3:
        j = data.index(b'\n', i); lines.append(data[i:j].strip()); i = j + 1
    if lines[0] != b'PF': sys.exit('%s: not a colour PFM' % path)
    w, h = map(int, lines[1].split()); scale = float(lines[2])
    values = struct.unpack(('<' if scale < 0 else '>') + '%df' % (3 * w * h), data[i:i + 12 * w * h])
    rows = [values[3 * w * y:3 * w * (y + 1)] for y in range(h)][::-1]  # PFM is bottom row first
    code = lambda v: int(min(max(v, 0.0), 1.0) * 255 + 0.5)
    return w, h, bytes(code(v) for row in rows for v in row)
wa, ha, a = read_ppm(sys.argv[1]); wb, hb, b = read_pfm(sys.argv[2])
if (wa, ha) != (wb, hb): sys.exit('sizes differ: %dx%d vs %dx%d' % (wa, ha, wb, hb))
diffs = [abs(x - y) for x, y in zip(a, b)]
mse = sum(d * d for d in diffs) / len(diffs)
print('%.2f %d %.3f' % (10 * math.log10(255 ** 2 / mse) if mse else 99.0, max(diffs), sum(diffs) / len(diffs)))
EOF
}

curve_diff() {  # curve_diff pfstmo_curve.csv our_table.txt -> largest |y difference| (log10)
    python3 - "$1" "$2" <<'EOF'
import sys
ref = {round(float(f[1]), 2): float(f[2]) for f in (l.split(',') for l in open(sys.argv[1]))}
ours = [l.split() for l in open(sys.argv[2]) if not l.startswith('#')]
print('%.5f' % max(abs(float(f[1]) - ref[round(float(f[0]), 2)]) for f in ours))
EOF
}

seconds() {  # the shortest of three runs (the machine is shared)
    local best=
    for _ in 1 2 3; do
        /usr/bin/time -f %e -o "$work/time" "$@" >/dev/null 2>&1
        best=$(python3 -c "print(min(float('$(cat "$work/time")'), float('${best:-inf}')))")
    done
    echo "$best"
}

status=0
echo "PSNR of the 8-bit results against pfstmo (max and mean |difference| in code values);"
echo "curve: largest |difference| of the tone curves in log10 display luminance"
printf '%-16s %-34s %-34s %s\n' image "paper statistics (default)" "--pfstmo-statistics" \
    "time pfstmo_mantiuk08 / hdrtone mantiuk08 (s)"
for name in "${images[@]}"; do
    ppm=$data/ppm/$name.ppm
    "$hdrtone" convert "$ppm" "$work/$name.pfm" --force
    pfsin "$work/$name.pfm" >"$work/$name.pfs"
    pfstmo_mantiuk08 -q -d "pd=$display" -s "ppd=$ppd" -o "$work/${name}_ref.csv" <"$work/$name.pfs" 2>/dev/null |
        pfsout "$work/${name}_ref.pfm" 2>/dev/null  # it warns that display values go to an HDR file
    "$hdrtone" mantiuk08 "$ppm" "$work/${name}_ours.ppm" --binary --display "$display" --ppd "$ppd" \
        --print-curve 2>"$work/${name}_ours.txt"
    "$hdrtone" mantiuk08 "$ppm" "$work/${name}_bug.ppm" --binary --display "$display" --ppd "$ppd" \
        --pfstmo-statistics --print-curve 2>"$work/${name}_bug.txt"
    c_paper=$(curve_diff "$work/${name}_ref.csv" "$work/${name}_ours.txt")
    c_bug=$(curve_diff "$work/${name}_ref.csv" "$work/${name}_bug.txt")
    read -r p_paper max_paper mean_paper < <(psnr "$work/${name}_ours.ppm" "$work/${name}_ref.pfm")
    read -r p_bug max_bug mean_bug < <(psnr "$work/${name}_bug.ppm" "$work/${name}_ref.pfm")
    # Operator times: pfstmo on a decoded pfs stream; hdrtone's whole run minus a plain
    # read-and-write of the same file (its P3 parsing is most of the I/O).
    t_ref=$(seconds sh -c 'pfstmo_mantiuk08 -q -d "pd=$1" <"$2"' sh "$display" "$work/$name.pfs")
    t_all=$(seconds "$hdrtone" mantiuk08 "$ppm" "$work/t.ppm" --binary --display "$display")
    t_io=$(seconds "$hdrtone" convert "$ppm" "$work/t.ppm" --binary --force)
    t_ours=$(python3 -c "print('%.2f' % max(0.0, $t_all - $t_io))")
    printf '%-16s %-34s %-34s %s / %s (whole run %s, of it I/O %s)\n' "$name" \
        "$p_paper dB ($max_paper, $mean_paper) curve $c_paper" "$p_bug dB ($max_bug, $mean_bug) curve $c_bug" \
        "$t_ref" "$t_ours" "$t_all" "$t_io"
    python3 -c "import sys; sys.exit(0 if $p_paper >= 32 and $p_bug >= 32 else 1)" || status=1
done
[ "$status" -eq 0 ] && echo "ok: every image >= 32 dB" || echo "FAIL: an image is below 32 dB"
exit "$status"
