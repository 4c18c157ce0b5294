# SPDX-License-Identifier: MIT
# In-memory microbenchmarks (configure with -DHDRTONE_BUILD_BENCH=ON); bench/run.sh runs them.
foreach(name io_bench tmo_bench fast_math_bench gaussian_bench sequence_flicker)
    add_executable(hdrtone_${name} micro/${name}.cpp)
    target_link_libraries(hdrtone_${name} PRIVATE hdrtone::hdrtone)
    target_compile_options(hdrtone_${name} PRIVATE -Wall -Wextra)
endforeach()
# fast_math_bench (run by hand; bench.py does not) times an internal header, src/core/fast_math.hpp.
target_include_directories(hdrtone_fast_math_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The Gaussian is an internal building block: its header lives under src/.
target_include_directories(hdrtone_gaussian_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
# tmqi_bench: TMQI of a 2 MP pair (the shared data folder's mpi_atrium_3.hdr, resized).
add_executable(hdrtone_tmqi_bench micro/tmqi_bench.cpp)
target_link_libraries(hdrtone_tmqi_bench PRIVATE hdrtone::hdrtone)
target_compile_options(hdrtone_tmqi_bench PRIVATE -Wall -Wextra)
target_compile_definitions(hdrtone_tmqi_bench PRIVATE HDRTONE_BENCH_DATA="${HDRTONE_DATA}")
# EXR -> PFM through io::read_exr (an internal header), until the CLI reads EXR.
add_executable(hdrtone_exr_to_pfm micro/exr_to_pfm.cpp)
target_link_libraries(hdrtone_exr_to_pfm PRIVATE hdrtone::hdrtone)
target_include_directories(hdrtone_exr_to_pfm PRIVATE ${PROJECT_SOURCE_DIR}/src)
# DEFLATE / INFLATE speed in memory (src/io/deflate.hpp is internal), for bench/deflate_speed.sh.
add_executable(hdrtone_deflate_bench micro/deflate_bench.cpp)
target_link_libraries(hdrtone_deflate_bench PRIVATE hdrtone::hdrtone)
target_include_directories(hdrtone_deflate_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(hdrtone_deflate_bench PRIVATE -Wall -Wextra)
# mantiuk06 -e against pfstmo_mantiuk06 -e: pfstmo's equalised targets and CG on our system
# (bench/results/2026-12-18_mantiuk06_equalization_pfstmo_bug.md); internal headers of src/tmo.
add_executable(hdrtone_m06_evidence micro/m06_evidence.cpp)
target_link_libraries(hdrtone_m06_evidence PRIVATE hdrtone::hdrtone)
target_include_directories(hdrtone_m06_evidence PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(hdrtone_m06_evidence PRIVATE -Wall -Wextra)
