# SPDX-License-Identifier: GPL-3.0-or-later
# libFuzzer targets (issue 6), a configuration of their own because they need clang:
#   cmake -S fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ && cmake --build build/fuzz
# `make fuzz` does this and runs every target (scripts/fuzz.sh). The library is compiled
# with the same sanitizers and coverage instrumentation as the targets.
cmake_minimum_required(VERSION 3.25)
project(delfs_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(DELFS_BUILD_TESTS OFF CACHE BOOL "" FORCE)
set(DELFS_BUILD_BENCH OFF CACHE BOOL "" FORCE)
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
add_subdirectory(.. delfs EXCLUDE_FROM_ALL)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(fmt REQUIRED)

# The readers alone, with the error names and the topology they use: the reader targets
# build in a minute, without the refinement code.
add_library(delfs_fuzz_readers STATIC
  ../src/io/text_scanner.cpp ../src/io/read_triangle.cpp ../src/io/read_tetgen.cpp
  ../src/io/read_off.cpp ../src/io/read_stl.cpp ../src/io/read_file.cpp ../src/core/error.cpp
  ../src/core/topology.cpp)
target_include_directories(delfs_fuzz_readers PUBLIC ../include PRIVATE ../src)
target_link_libraries(delfs_fuzz_readers PUBLIC CGAL::CGAL fmt::fmt)

foreach(target IN ITEMS parse_triangle_poly parse_triangle_node parse_tetgen_poly
               parse_tetgen_smesh parse_off parse_stl)
  add_executable(fuzz_${target} ${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE delfs_fuzz_readers)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()

add_executable(fuzz_read_validate_estimate read_validate_estimate.cpp)
target_link_libraries(fuzz_read_validate_estimate PRIVATE delfs_io delfs_core)
target_link_options(fuzz_read_validate_estimate PRIVATE -fsanitize=fuzzer)
