# SPDX-License-Identifier: MIT
# The viewer (hdrtone view) in a real browser: Debian's chromium, headless, software WebGL,
# driven by puppeteer-core, which the test installs into the build folder when it is missing.
# Skipped (exit 77) only when chromium is missing and cannot be installed. view.firefox: the
# same in firefox-esr.
find_program(HDRTONE_NODE node)
if(HDRTONE_NODE AND HDRTONE_BUILD_TOOLS)
    add_test(NAME view.browser
        COMMAND ${HDRTONE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view_test.mjs
            --hdrtone $<TARGET_FILE:hdrtone>
            --work ${CMAKE_CURRENT_BINARY_DIR}/work
            --node-modules ${PROJECT_BINARY_DIR}/view-node
            --data ${HDRTONE_DATA})
    set_tests_properties(view.browser PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
    # The same script in Debian's firefox-esr (WebDriver BiDi, a window on Xvfb, llvmpipe) on a
    # few operators; skipped (exit 77) when firefox-esr or Xvfb is not installed. RESOURCE_LOCK:
    # one browser at a time on 2 cores, and one npm install into view-node.
    add_test(NAME view.firefox
        COMMAND ${HDRTONE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view_test.mjs --browser firefox
            --hdrtone $<TARGET_FILE:hdrtone>
            --work ${CMAKE_CURRENT_BINARY_DIR}/work-firefox
            --node-modules ${PROJECT_BINARY_DIR}/view-node
            --data ${HDRTONE_DATA})
    set_tests_properties(view.firefox PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK view-node)
    set_tests_properties(view.browser PROPERTIES RESOURCE_LOCK view-node)
else()
    message(STATUS "node not found: the browser test of hdrtone view is not registered")
endif()
