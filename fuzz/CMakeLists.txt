# SPDX-License-Identifier: MIT
# libFuzzer targets (clang only, -DHDRTONE_FUZZ=ON; see fuzz/run.sh). The library and the CLI
# code are instrumented by the top-level CMakeLists; the targets link libFuzzer's main.
add_executable(read_fuzzer read_fuzzer.cpp)
target_link_libraries(read_fuzzer PRIVATE hdrtone::hdrtone)
add_executable(cli_fuzzer cli_fuzzer.cpp)
target_link_libraries(cli_fuzzer PRIVATE hdrtone_cli)
add_executable(zlib_fuzzer zlib_fuzzer.cpp)
target_link_libraries(zlib_fuzzer PRIVATE hdrtone::hdrtone)
target_include_directories(zlib_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(read_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src)  # io/row_io.hpp
foreach(t read_fuzzer cli_fuzzer zlib_fuzzer)
    target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
