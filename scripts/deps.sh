#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what building and testing need, from Debian's packages, when it is missing.
set -euo pipefail
need=()
command -v cmake >/dev/null || need+=(cmake)
command -v g++ >/dev/null || need+=(g++)
[ -f /usr/include/gtest/gtest.h ] || need+=(libgtest-dev)
[ -f /usr/lib/x86_64-linux-gnu/libgtest.a ] || [ -f /usr/lib/libgtest.a ] || need+=(libgtest-dev)
# Independent decoders the format tests compare against (they fail, not skip, without them).
command -v pfsin >/dev/null || need+=(pfstools)
command -v ppmtobmp >/dev/null || need+=(netpbm)
# The PNG tests check our files with pngcheck and ImageMagick's compare (convert may be a stand-in).
command -v pngcheck >/dev/null || need+=(pngcheck)
command -v compare >/dev/null || need+=(imagemagick)
# The OpenEXR tests: OpenEXR's library for the reference decoder (tests/exr_reference, found
# with pkg-config), its tools (exrheader, exrmaketiled, exrmultipart, exrstdattr) and OpenCV's
# Python module, which make the test files; bench/exr_speed.sh also times ImageMagick's EXR coder.
command -v pkg-config >/dev/null || need+=(pkg-config)
pkg-config --exists OpenEXR 2>/dev/null || need+=(libopenexr-dev)
command -v exrmaketiled >/dev/null || need+=(openexr)
/usr/bin/python3 -c "import cv2" 2>/dev/null || need+=(python3-opencv)
[ -n "$(find /usr/lib -path '*coders/exr.so' 2>/dev/null | head -1)" ] || need+=(libmagickcore-6.q16-6-extra)
# The viewer's browser test (tests/view): headless chromium with software WebGL, driven from node.
command -v chromium >/dev/null || need+=(chromium)
# The same in Firefox (view.firefox): Debian's firefox-esr in a window on a virtual X server.
command -v firefox-esr >/dev/null || need+=(firefox-esr)
command -v Xvfb >/dev/null || need+=(xvfb)
command -v node >/dev/null || need+=(nodejs)
command -v npm >/dev/null || need+=(npm)
if [ ${#need[@]} -gt 0 ]; then
    echo "installing: ${need[*]}"
    sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}"
fi
