#!/bin/sh
# SPDX-License-Identifier: MIT
# Checks the scene operators of issue 13 (mai11, kimkautz08, vanhateren06, ferwerda96,
# pattanaik00) against the reference tools on the real images, and times them on the 8.4 MP
# benchmark image.
#   bench/validate_scene_ops.sh [BUILD_DIR] [OUT_DIR]   (defaults: build, a temporary folder)
# 1. pfstmo (pattanaik00 global and --local, mai11): both results at the same display scale
#    (compare_display.py: each divided by its own 99.5th-percentile luminance, gamma 2.2), PSNR.
#    pfstmo reads the image as hdrtone decoded it (a PFM written by `hdrtone convert`): pfsin
#    does not divide out a Radiance EXPOSURE header, hdrtone does, and the models are not
#    scale-invariant (absolute cd/m^2). pattanaik00's default --luminance-scale 179 (Radiance's
#    luminous efficacy) is pfstmo's -m 179. pfstmo --local never computes the adaptation state
#    from the image (its display mapping keeps the model's initial 60 cd/m^2); ours does, so
#    the local column is also given against ours with --cone 60 --rod 60, the same state.
# 2. Luminance HDR (`luminance-hdr-cli --tmo X`, its defaults): TMQI (`hdrtone score`) of its
#    8-bit PNG and of ours (defaults, --encode srgb for the display-linear ones). Its CLI writes
#    linear operators without a transfer curve unless -G is given, so it is scored both ways
#    and the better one is its score; an exit status other than 0 is shown as "fail".
# 3. Timings: whole processes, 4096x2048 (mpi_atrium_3 tiled by `hdrtone tile`), LHDR with
#    PNG output; ours with PNG, PFM and PPM output, and `hdrtone convert` (read + write, no
#    operator) to show where the time goes. /usr/bin/time elapsed seconds, best of RUNS (2).
# PARTS="pfstmo lhdr time" (the default) chooses the sections. Side-by-side PNGs (reference | hdrtone) go to OUT_DIR.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
out=${2:-}
hdrtone=$build/bin/hdrtone
data=${HDRTONE_DATA:-$here/../../shared/data}
python=/usr/bin/python3
compare="$python $here/compare_display.py"
runs=${RUNS:-2}

command -v pfstmo_pattanaik00 >/dev/null 2>&1 || apt-get install -y pfstools pfstmo >/dev/null
command -v luminance-hdr-cli >/dev/null 2>&1 || apt-get install -y luminance-hdr >/dev/null
$python -c 'import numpy' 2>/dev/null || apt-get install -y python3-numpy >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "$out" ] || out=$work
mkdir -p "$out"

images=${IMAGES:-"mpi_atrium_3 kiara_1_dawn_1k adams_place_bridge_1k forest_slope_1k potsdamer_platz_1k studio_small_03_1k"}
ops="mai11 kimkautz08 vanhateren06 ferwerda96 pattanaik00"

lhdr_name() {
    case $1 in mai11) echo mai ;; kimkautz08) echo kimkautz ;; vanhateren06) echo vanhateren ;;
        ferwerda96) echo ferwerda ;; pattanaik00) echo pattanaik ;; esac
}
q() { "$hdrtone" score "$1" "$2" 2>/dev/null | sed -n 's/^Q //p'; }

parts=${PARTS:-"pfstmo lhdr time"}  # which of the three sections to run
case " $parts " in *" pfstmo "*)
echo "## pfstmo (PSNR at the same display scale; >= 20 dB required)"
echo "| image | pattanaik00 | pattanaik00 --local | --local, state 60 cd/m^2 | mai11 | mai11 raw values |"
echo "|---|---|---|---|---|---|"
for image in $images; do
    hdr=$data/hdr/$image.hdr
    "$hdrtone" convert "$hdr" "$work/in.pfm" --force 2>/dev/null
    pfsin "$work/in.pfm" > "$work/in.pfs"
    pfstmo_pattanaik00 -m 179 < "$work/in.pfs" 2>/dev/null | pfsout "$work/ref_p.pfm" 2>/dev/null
    pfstmo_pattanaik00 -m 179 --local < "$work/in.pfs" 2>/dev/null | pfsout "$work/ref_pl.pfm" 2>/dev/null
    pfstmo_mai11 < "$work/in.pfs" 2>/dev/null | pfsout "$work/ref_m.pfm" 2>/dev/null
    "$hdrtone" pattanaik00 "$hdr" "$work/p.pfm" --encode linear 2>/dev/null
    "$hdrtone" pattanaik00 "$hdr" "$work/pl.pfm" --encode linear --local 2>/dev/null
    "$hdrtone" pattanaik00 "$hdr" "$work/pl60.pfm" --encode linear --local --cone 60 --rod 60 2>/dev/null
    "$hdrtone" mai11 "$hdr" "$work/m.pfm" 2>/dev/null
    p=$($compare "$work/ref_p.pfm" "$work/p.pfm" --png "$out/pattanaik00_pfstmo_$image.png")
    pl=$($compare "$work/ref_pl.pfm" "$work/pl.pfm" --png "$out/pattanaik00_local_pfstmo_$image.png")
    m=$($compare "$work/ref_m.pfm" "$work/m.pfm" --png "$out/mai11_pfstmo_$image.png")
    mr=$($compare "$work/ref_m.pfm" "$work/m.pfm" --raw)
    pl60=$($compare "$work/ref_pl.pfm" "$work/pl60.pfm")
    echo "| $image | ${p#PSNR } | ${pl#PSNR } | ${pl60#PSNR } | ${m#PSNR } | ${mr#PSNR } |"
done
;; esac

case " $parts " in *" lhdr "*)
echo
echo "## Luminance HDR (TMQI Q of the 8-bit PNGs; ours must be >= LHDR's - 0.02)"
echo "| image | operator | hdrtone | LHDR | LHDR -G 2.2 | ok |"
echo "|---|---|---|---|---|---|"
for image in $images; do
    hdr=$data/hdr/$image.hdr
    for op in $ops; do
        name=$(lhdr_name "$op")
        "$hdrtone" "$op" "$hdr" "$work/ours.png" 2>/dev/null
        qo=$(q "$hdr" "$work/ours.png")
        ql=fail; qg=fail
        rm -f "$work/lhdr.png" "$work/lhdr_g.png"
        if luminance-hdr-cli -l "$hdr" --tmo "$name" -o "$work/lhdr.png" >/dev/null 2>&1 && [ -s "$work/lhdr.png" ]; then
            ql=$(q "$hdr" "$work/lhdr.png")
            "$hdrtone" convert "$work/lhdr.png" "$work/lhdr.pfm" --force 2>/dev/null
            "$hdrtone" convert "$work/ours.png" "$work/ours.pfm" --force 2>/dev/null
            $compare "$work/lhdr.pfm" "$work/ours.pfm" --raw --png "$out/${op}_lhdr_$image.png" >/dev/null
        fi
        if luminance-hdr-cli -l "$hdr" --tmo "$name" -G 2.2 -o "$work/lhdr_g.png" >/dev/null 2>&1 && [ -s "$work/lhdr_g.png" ]; then
            qg=$(q "$hdr" "$work/lhdr_g.png")
        fi
        ok=$($python -c "import sys
v=[float(x) for x in sys.argv[2:] if x != 'fail']
print('yes' if not v or float(sys.argv[1]) >= max(v) - 0.02 else 'NO')" "$qo" "$ql" "$qg")
        echo "| $image | $op | $qo | $ql | $qg | $ok |"
    done
done
;; esac

case " $parts " in *" time "*)
echo
echo "## Whole-process time, 4096x2048 (best of $runs; seconds)"
"$hdrtone" tile "$data/hdr/mpi_atrium_3.hdr" "$work/big.hdr" --width 4096 --height 2048 2>/dev/null
best() {  # best elapsed time of $runs runs of the command
    b=
    i=0
    while [ $i -lt "$runs" ]; do
        if /usr/bin/time -f '%e' -o "$work/time" "$@" >/dev/null 2>&1; then t=$(tail -1 "$work/time"); else t=fail; fi
        if [ -z "$b" ] || { [ "$t" != fail ] && [ "$b" != fail ] && $python -c "import sys; sys.exit(0 if float(sys.argv[1]) < float(sys.argv[2]) else 1)" "$t" "$b"; }; then b=$t; fi
        i=$((i + 1))
    done
    echo "$b"
}
echo "| operator | LHDR (PNG) | hdrtone PNG | hdrtone PFM | hdrtone PPM | speed-up (PNG) |"
echo "|---|---|---|---|---|---|"
for op in $ops pattanaik00-local; do
    case $op in pattanaik00-local) o=pattanaik00; extra=--local; lextra="--tmoPatLocal true" ;; *) o=$op; extra=; lextra= ;; esac
    # shellcheck disable=SC2086
    tl=$(RUNS=1 best luminance-hdr-cli -l "$work/big.hdr" --tmo "$(lhdr_name "$o")" $lextra -o "$work/l.png")
    # shellcheck disable=SC2086
    tp=$(best "$hdrtone" "$o" "$work/big.hdr" "$work/o.png" $extra)
    # shellcheck disable=SC2086
    tf=$(best "$hdrtone" "$o" "$work/big.hdr" "$work/o.pfm" $extra)
    # shellcheck disable=SC2086
    tq=$(best "$hdrtone" "$o" "$work/big.hdr" "$work/o.ppm" --binary $extra)
    s=$($python -c "import sys
try: print(f'{float(sys.argv[1]) / float(sys.argv[2]):.1f}x')
except ValueError: print('-')" "$tl" "$tp")
    echo "| $op | $tl | $tp | $tf | $tq | $s |"
done
echo
echo "I/O alone (no operator): read the HDR and write, seconds:"
for ext in png pfm; do
    printf '  convert big.hdr -> %s: %s\n' "$ext" "$(best "$hdrtone" convert "$work/big.hdr" "$work/c.$ext")"
done
printf '  convert big.hdr -> ppm (P6): %s\n' "$(best "$hdrtone" convert "$work/big.hdr" "$work/c.ppm" --binary)"
printf '  info big.hdr (read only): %s\n' "$(best "$hdrtone" info "$work/big.hdr")"
;; esac
