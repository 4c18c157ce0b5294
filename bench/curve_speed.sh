#!/bin/sh
# SPDX-License-Identifier: MIT
# Issue 13's speed criterion for the cheap scene curves: whole process, 8.4 MP RGBE to PNG,
# hdrtone against `luminance-hdr-cli --tmo X` (its defaults, PNG out).
#   bench/curve_speed.sh [BUILD_DIR] [BEFORE_BUILD_DIR]   (defaults: build, none)
# Input: forest_slope_1k tiled to 4096x2048 by `hdrtone tile` (Luminance HDR aborts on the
# atrium's zero pixels with kimkautz, vanhateren and ashikhmin). Every run alternates the
# reference, this build and (when given) a BEFORE build, operator by operator; RUNS rounds
# (default 3). Per job: the best wall time, and the user + sys CPU time of that run, from
# /usr/bin/time; the load average is printed before and after (the machine is shared).
# OPS="mai11 ..." chooses the operators.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
before=${2:-}
hdrtone=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../../shared/data}
runs=${RUNS:-3}
ops=${OPS:-"mai11 kimkautz08 vanhateren06 ferwerda96 pattanaik00 ashikhmin02 lischinski06"}
command -v luminance-hdr-cli >/dev/null 2>&1 || apt-get install -y luminance-hdr >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$hdrtone" tile "$data/hdr/forest_slope_1k.hdr" "$work/big.hdr" --width 4096 --height 2048 2>/dev/null

lhdr_name() {
    case $1 in mai11) echo mai ;; kimkautz08) echo kimkautz ;; vanhateren06) echo vanhateren ;;
        ferwerda96) echo ferwerda ;; pattanaik00) echo pattanaik ;; ashikhmin02) echo ashikhmin ;;
        lischinski06) echo lischinski ;; esac
}
timed() {  # label command...: one line "label wall user sys" (or "label fail")
    label=$1
    shift
    if /usr/bin/time -f '%e %U %S' -o "$work/t" "$@" >/dev/null 2>&1; then
        echo "$label $(tail -1 "$work/t")" >> "$work/times"
    else
        echo "$label fail" >> "$work/times"
    fi
}

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
: > "$work/times"
i=0
while [ "$i" -lt "$runs" ]; do
    for op in $ops; do
        timed "$op:lhdr" luminance-hdr-cli -l "$work/big.hdr" --tmo "$(lhdr_name "$op")" -o "$work/l.png"
        timed "$op:ours" "$hdrtone" "$op" "$work/big.hdr" "$work/o.png" --force
        [ -z "$before" ] || timed "$op:before" "$before/bin/hdrtone" "$op" "$work/big.hdr" "$work/b.png" --force
    done
    i=$((i + 1))
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/python3 - "$work/times" "$ops" <<'EOF'
import sys
best = {}
for line in open(sys.argv[1]):
    label, *t = line.split()
    if t == ["fail"]:
        best.setdefault(label, None)
        continue
    wall, user, sys_ = map(float, t)
    if best.get(label) is None or wall < best[label][0]:
        best[label] = (wall, user + sys_)
def cell(k):
    v = best.get(k)
    return "fail" if v is None else f"{v[0]:.2f} s ({v[1]:.2f} s CPU)"
have_before = any(k.endswith(":before") for k in best)
head = "| operator | luminance-hdr-cli | hdrtone |" + (" hdrtone before |" if have_before else "") + " LHDR / hdrtone, wall | CPU |"
print(head)
print("|" + "---|" * (head.count("|") - 1))
for op in sys.argv[2].split():
    l, o = best.get(op + ":lhdr"), best.get(op + ":ours")
    ratio = f"{l[0] / o[0]:.1f}x | {l[1] / o[1]:.1f}x" if l and o else "- | -"
    row = f"| {op} | {cell(op + ':lhdr')} | {cell(op + ':ours')} |"
    if have_before:
        row += f" {cell(op + ':before')} |"
    print(row + f" {ratio} |")
EOF
