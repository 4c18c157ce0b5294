# SPDX-License-Identifier: MIT
# A test-only program built on Debian's OpenEXR library (never linked into hdrtone): decodes a
# file with OpenEXR itself into a PFM, and writes the kinds of files OpenEXR's command-line tools
# cannot make (layers, luminance/chroma, data-window offsets, UINT). tests/io/exr_reference_test.cpp
# compares hdrtone's reader with it.
add_executable(exr_reference exr_reference.cpp)
target_link_libraries(exr_reference PRIVATE PkgConfig::OPENEXR)
target_compile_features(exr_reference PRIVATE cxx_std_17)
