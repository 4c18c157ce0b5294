#!/bin/bash
# SPDX-License-Identifier: MIT
# Sequence smoothing (issue 16): 60 frames of a real scene whose top fifth is 50 times brighter
# from frame 30 on, tone-mapped with reinhard02 frame by frame and as a sequence
# (SequenceToneMapper, 25 fps, 0.5 s); prints the lower part's mean code value per frame.
#   bash bench/sequence_flicker.sh [BUILD_DIR] [WORK_DIR] [IMAGE]
# BUILD_DIR is configured with -DHDRTONE_BUILD_BENCH=ON (default: build-bench).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build-bench}
work=${2:-/tmp/hdrtone-sequence}
data=${HDRTONE_DATA:-$here/../shared/data}
image=${3:-$data/hdr/mpi_atrium_3.hdr}
prog=$build/bench/hdrtone_sequence_flicker
[ -x "$prog" ] || prog=$build/bin/hdrtone_sequence_flicker
[ -f "$work/frame_059.pfm" ] || "$prog" make "$image" "$work" 60 30 50
"$prog" run "$work" reinhard02 25 0.5
