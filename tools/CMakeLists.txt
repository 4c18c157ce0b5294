# SPDX-License-Identifier: MIT
file(GLOB HDRTONE_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_library(hdrtone_cli STATIC ${HDRTONE_CLI_SOURCES})
target_link_libraries(hdrtone_cli PUBLIC hdrtone::hdrtone)
target_include_directories(hdrtone_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(hdrtone_cli PRIVATE -Wall -Wextra -Wno-missing-field-initializers -Wno-restrict)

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
