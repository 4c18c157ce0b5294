# SPDX-License-Identifier: MIT
# Installs hdrtone into a temporary prefix, builds examples/gradient against it with
# find_package(hdrtone), and also against the source tree with add_subdirectory; runs both.
file(REMOVE_RECURSE "${WORK_DIR}")
function(run)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
    endif()
    set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/gradient" -B "${WORK_DIR}/installed"
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/installed")
run("${WORK_DIR}/installed/gradient" "${WORK_DIR}/installed.ppm")
if(NOT last_output MATCHES "256x64, max 100")
    message(FATAL_ERROR "unexpected output of the installed-package consumer: ${last_output}")
endif()
file(STRINGS "${WORK_DIR}/installed.ppm" header LIMIT_COUNT 4)
list(GET header 1 max_line)
if(NOT max_line STREQUAL "#MAX=100")
    message(FATAL_ERROR "expected #MAX=100 as the second line, got ${max_line}")
endif()
if(NOT EXISTS "${WORK_DIR}/installed.ppm.png")
    message(FATAL_ERROR "the consumer did not write its tone-mapped PNG")
endif()

run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/gradient" -B "${WORK_DIR}/subdir"
    -DCMAKE_BUILD_TYPE=Release "-DHDRTONE_SOURCE_DIR=${SOURCE_DIR}")
run(${CMAKE_COMMAND} --build "${WORK_DIR}/subdir" --target gradient)
run("${WORK_DIR}/subdir/gradient" "${WORK_DIR}/subdir.ppm")
file(SHA256 "${WORK_DIR}/installed.ppm" a)
file(SHA256 "${WORK_DIR}/subdir.ppm" b)
if(NOT a STREQUAL b)
    message(FATAL_ERROR "the two consumers wrote different files")
endif()
message(STATUS "both consumers built, ran and wrote the same HDR PPM")
