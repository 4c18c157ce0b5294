# SPDX-License-Identifier: MIT
# A tiny renderer that uses hdrtone: renders a gradient and saves it as HDR PPM.
# Either with an installed hdrtone (cmake -DCMAKE_PREFIX_PATH=<prefix>) or with a source
# checkout next to it (cmake -DHDRTONE_SOURCE_DIR=<checkout>).
cmake_minimum_required(VERSION 3.25)
project(gradient LANGUAGES CXX)
if(HDRTONE_SOURCE_DIR)
    add_subdirectory(${HDRTONE_SOURCE_DIR} hdrtone)
else()
    find_package(hdrtone 0.1 REQUIRED)
endif()
add_executable(gradient main.cpp)
target_link_libraries(gradient PRIVATE hdrtone::hdrtone)
