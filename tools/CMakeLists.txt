# SPDX-License-Identifier: MIT
file(GLOB HDRTONE_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_library(hdrtone_cli STATIC ${HDRTONE_CLI_SOURCES})
target_link_libraries(hdrtone_cli PUBLIC hdrtone::hdrtone)
target_include_directories(hdrtone_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(hdrtone_cli PRIVATE -Wall -Wextra -Wno-missing-field-initializers -Wno-restrict)

# hdrtone view: the page template, its script and one GLSL file per live operator, embedded as
# raw strings (tools/view/embed.cmake); the view command also uses the library's internal zlib,
# half-float and luminance-statistics code (src/).
file(GLOB HDRTONE_VIEW_SHADERS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/view/shaders/*.glsl")
list(SORT HDRTONE_VIEW_SHADERS)
# The page's scripts, in the order they are joined (later files use what earlier ones declare).
set(HDRTONE_VIEW_SCRIPTS data operators qp mantiuk08 state render controls probe main)
list(TRANSFORM HDRTONE_VIEW_SCRIPTS PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/view/js/")
list(TRANSFORM HDRTONE_VIEW_SCRIPTS APPEND ".js")
string(REPLACE ";" "|" HDRTONE_VIEW_SCRIPT_ARG "${HDRTONE_VIEW_SCRIPTS}")
string(REPLACE ";" "|" HDRTONE_VIEW_SHADER_ARG "${HDRTONE_VIEW_SHADERS}")  # one argument
set(HDRTONE_VIEW_ASSETS "${CMAKE_CURRENT_BINARY_DIR}/generated/cli/view_assets.hpp")
add_custom_command(OUTPUT "${HDRTONE_VIEW_ASSETS}"
    COMMAND ${CMAKE_COMMAND} -DOUT=${HDRTONE_VIEW_ASSETS}
        -DPAGE=${CMAKE_CURRENT_SOURCE_DIR}/view/page.html
        "-DSCRIPTS=${HDRTONE_VIEW_SCRIPT_ARG}"
        "-DSHADERS=${HDRTONE_VIEW_SHADER_ARG}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/view/embed.cmake ${CMAKE_CURRENT_SOURCE_DIR}/view/page.html
        ${HDRTONE_VIEW_SCRIPTS} ${HDRTONE_VIEW_SHADERS}
    COMMENT "Embedding the viewer page and shaders" VERBATIM)
target_sources(hdrtone_cli PRIVATE "${HDRTONE_VIEW_ASSETS}")
target_include_directories(hdrtone_cli PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated" "${PROJECT_SOURCE_DIR}/src")

add_executable(hdrtone hdrtone.cpp)
target_link_libraries(hdrtone PRIVATE hdrtone_cli)
install(TARGETS hdrtone RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# One independent executable per operator (hdrtone-<name>), as the assignment asks, for every
# line of the one operator list.
file(STRINGS "${PROJECT_SOURCE_DIR}/src/tmo/operators.def" operator_lines REGEX "^HDRTONE_OPERATOR\\(")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/tmo/operators.def")
set(HDRTONE_OPERATOR_NAMES)
foreach(line IN LISTS operator_lines)
    string(REGEX REPLACE "^HDRTONE_OPERATOR\\([a-z0-9_]+, \"([a-z0-9-]+)\"\\).*$" "\\1" op "${line}")
    list(APPEND HDRTONE_OPERATOR_NAMES ${op})
endforeach()
set(HDRTONE_OPERATOR_NAMES ${HDRTONE_OPERATOR_NAMES} PARENT_SCOPE)
foreach(op IN LISTS HDRTONE_OPERATOR_NAMES)
    add_executable(hdrtone-${op} operator_main.cpp)
    target_compile_definitions(hdrtone-${op} PRIVATE HDRTONE_OPERATOR="${op}")
    target_link_libraries(hdrtone-${op} PRIVATE hdrtone_cli)
    install(TARGETS hdrtone-${op} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
