# SPDX-License-Identifier: MIT
# The viewer (hdrtone view) in a real browser: Debian's chromium, headless, software WebGL,
# driven by puppeteer-core, which the test installs into the build folder when it is missing.
# Skipped (exit 77) only when chromium is missing and cannot be installed.
find_program(HDRTONE_NODE node)
if(HDRTONE_NODE AND HDRTONE_BUILD_TOOLS)
    add_test(NAME view.browser
        COMMAND ${HDRTONE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view_test.mjs
            --hdrtone $<TARGET_FILE:hdrtone>
            --work ${CMAKE_CURRENT_BINARY_DIR}/work
            --node-modules ${PROJECT_BINARY_DIR}/view-node
            --data ${HDRTONE_DATA})
    set_tests_properties(view.browser PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
else()
    message(STATUS "node not found: the browser test of hdrtone view is not registered")
endif()
