# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.25)
project(hdrtone VERSION 0.1.0 DESCRIPTION "HDR image I/O and tone mapping" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HDRTONE_BUILD_TOOLS "Build the hdrtone command-line tools" ${PROJECT_IS_TOP_LEVEL})
option(HDRTONE_BUILD_TESTS "Build the test suite (needs GoogleTest)" ${PROJECT_IS_TOP_LEVEL})
option(HDRTONE_BUILD_BENCH "Build the in-memory microbenchmarks of bench/" OFF)
option(HDRTONE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(HDRTONE_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets in fuzz/ (clang only; fuzz/run.sh builds them into build-fuzz/). Everything
# is instrumented for coverage and built with ASan and UBSan; the targets link libFuzzer.
option(HDRTONE_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(HDRTONE_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "HDRTONE_FUZZ needs clang (e.g. CXX=clang++-14)")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer -g -Wno-unknown-warning-option)
    add_link_options(-fsanitize=address,undefined)
endif()
set(HDRTONE_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real HDR test images (hdr/, pfm/, ppm/)")

if(PROJECT_IS_TOP_LEVEL)
    set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()

include(GNUInstallDirs)
add_subdirectory(src)
if(HDRTONE_BUILD_TOOLS)
    add_subdirectory(tools)
endif()
if(HDRTONE_BUILD_BENCH)
    add_subdirectory(bench)
endif()
if(HDRTONE_FUZZ)
    add_subdirectory(fuzz)
endif()
if(HDRTONE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()

# Package for find_package(hdrtone) after cmake --install.
include(CMakePackageConfigHelpers)
install(TARGETS hdrtone_lib EXPORT hdrtoneTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/hdrtone DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hdrtoneTargets NAMESPACE hdrtone::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdrtone)
configure_package_config_file(cmake/hdrtoneConfig.cmake.in
    "${PROJECT_BINARY_DIR}/hdrtoneConfig.cmake"
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdrtone)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/hdrtoneConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/hdrtoneConfig.cmake"
              "${PROJECT_BINARY_DIR}/hdrtoneConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hdrtone)
