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
if [ ${#need[@]} -gt 0 ]; then
    echo "installing: ${need[*]}"
    sudo=""; [ "$(id -u)" -eq 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}"
fi
