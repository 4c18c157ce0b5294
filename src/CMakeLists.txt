# SPDX-License-Identifier: MIT
# Every .cpp under src/ belongs to the library; new formats and operators are new files.
file(GLOB_RECURSE HDRTONE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
find_package(Threads REQUIRED)
# The target is hdrtone_lib (the executable is hdrtone); users see it as hdrtone::hdrtone.
add_library(hdrtone_lib STATIC ${HDRTONE_SOURCES})
add_library(hdrtone::hdrtone ALIAS hdrtone_lib)
set_target_properties(hdrtone_lib PROPERTIES OUTPUT_NAME hdrtone EXPORT_NAME hdrtone)
target_compile_features(hdrtone_lib PUBLIC cxx_std_20)
target_include_directories(hdrtone_lib
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hdrtone_lib PUBLIC Threads::Threads)
target_compile_definitions(hdrtone_lib PRIVATE HDRTONE_VERSION="${PROJECT_VERSION}")
target_compile_options(hdrtone_lib PRIVATE -Wall -Wextra -Wpedantic -Wno-missing-field-initializers
    -Wno-restrict)  # GCC 12 reports false -Wrestrict positives in std::string operator+
set_target_properties(hdrtone_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)
