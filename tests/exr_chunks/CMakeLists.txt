# SPDX-License-Identifier: MIT
# Test-only: a helper linked to Debian's libopenexr-dev that extracts raw chunks and OpenEXR's
# decompression of them, and writes files from chunks made by hdrtone's encoder (see
# exr_chunks.cpp). The EXR codec tests find it through HDRTONE_EXR_CHUNKS.
add_executable(exr_chunks exr_chunks.cpp)
target_link_libraries(exr_chunks PRIVATE PkgConfig::OpenEXR)
foreach(test_target test_io_exr_piz test_io_exr_pxr24 test_io_exr_b44)
    if(TARGET ${test_target})
        add_dependencies(${test_target} exr_chunks)
        target_compile_definitions(${test_target} PRIVATE HDRTONE_EXR_CHUNKS="$<TARGET_FILE:exr_chunks>")
    endif()
endforeach()
