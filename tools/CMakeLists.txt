# SPDX-License-Identifier: MIT
file(GLOB HDRTONE_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp")
add_library(hdrtone_cli STATIC ${HDRTONE_CLI_SOURCES})
target_link_libraries(hdrtone_cli PUBLIC hdrtone::hdrtone)
target_include_directories(hdrtone_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(hdrtone_cli PRIVATE -Wall -Wextra -Wno-missing-field-initializers -Wno-restrict)

add_executable(hdrtone hdrtone.cpp)
target_link_libraries(hdrtone PRIVATE hdrtone_cli)
install(TARGETS hdrtone RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# One independent executable per operator (hdrtone-<name>), as the assignment asks.
# tests/tools checks that this list and the registry name the same operators.
include(operators.cmake)
foreach(op IN LISTS HDRTONE_OPERATOR_NAMES)
    add_executable(hdrtone-${op} operator_main.cpp)
    target_compile_definitions(hdrtone-${op} PRIVATE HDRTONE_OPERATOR="${op}")
    target_link_libraries(hdrtone-${op} PRIVATE hdrtone_cli)
    install(TARGETS hdrtone-${op} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
