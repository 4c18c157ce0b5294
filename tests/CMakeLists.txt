# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(hdrtone_test_support STATIC support/test_support.cpp)
target_link_libraries(hdrtone_test_support PUBLIC hdrtone::hdrtone GTest::gtest)
target_include_directories(hdrtone_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(hdrtone_test_support PRIVATE
    HDRTONE_DEFAULT_DATA="${HDRTONE_DATA}"
    HDRTONE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# One test program per *_test.cpp under tests/ (mirroring src/ and tools/): test_<dir>_<name>.
# HDRTONE_OPERATOR_NAMES: set by tools/CMakeLists.txt from src/tmo/operators.def.
# The corpus tests have one test per file of tests/corpus and tests/fuzz/regressions: a new
# file there rebuilds them, and so gtest_discover_tests finds its test.
file(GLOB_RECURSE HDRTONE_CORPUS_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/corpus/*"
     "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/*")
set_source_files_properties(io/corpus_test.cpp io/fuzz_regressions_test.cpp tools/corpus_cli_test.cpp
                            PROPERTIES OBJECT_DEPENDS "${HDRTONE_CORPUS_FILES}")
file(GLOB_RECURSE HDRTONE_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
foreach(source IN LISTS HDRTONE_TEST_SOURCES)
    file(RELATIVE_PATH rel "${CMAKE_CURRENT_SOURCE_DIR}" "${source}")
    string(REGEX REPLACE "_test\\.cpp$" "" name "${rel}")
    string(REPLACE "/" "_" name "test_${name}")
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE hdrtone_test_support GTest::gtest_main)
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wno-missing-field-initializers -Wno-restrict)
    target_compile_definitions(${name} PRIVATE HDRTONE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(HDRTONE_BUILD_TOOLS AND rel MATCHES "^tools/")
        # The tool tests run the executables: build them first. Some test the CLI's pieces too.
        target_link_libraries(${name} PRIVATE hdrtone_cli)
        add_dependencies(${name} hdrtone)
        foreach(op IN LISTS HDRTONE_OPERATOR_NAMES)
            add_dependencies(${name} hdrtone-${op})
        endforeach()
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()

# The library as a user's renderer sees it: installed, then found with find_package.
add_test(NAME package.find_package_consumer
    COMMAND ${CMAKE_COMMAND}
        -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
        -DBUILD_DIR=${PROJECT_BINARY_DIR}
        -DWORK_DIR=${PROJECT_BINARY_DIR}/package-test
        -P ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.cmake)
set_tests_properties(package.find_package_consumer PROPERTIES TIMEOUT 600)

add_subdirectory(view)

# OpenEXR's own library (Debian's libopenexr-dev), test-only: the reference decoder the EXR
# tests compare whole files with, and the chunk helper the codec tests compare blocks with.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
    pkg_check_modules(OPENEXR IMPORTED_TARGET OpenEXR)
    pkg_check_modules(OpenEXR QUIET IMPORTED_TARGET OpenEXR)
endif()
if(OPENEXR_FOUND)
    add_subdirectory(exr_reference)
    add_subdirectory(exr_chunks)
endif()
