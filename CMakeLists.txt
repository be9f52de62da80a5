# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(delfs VERSION 0.1.0 LANGUAGES CXX)

option(DELFS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DELFS_BUILD_BENCH "Build the benchmark program (bench/, run by make bench)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

# CGAL is header-only here; it wants Boost, GMP and MPFR, all from Debian.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

add_compile_options(-Wall -Wextra)

# --- delfs::core: PLC model, validation, predicates, refinement, oracle (no I/O) ---
add_library(delfs_core STATIC
  src/core/error.cpp
  src/core/topology.cpp
  src/core/validate_2d.cpp
  src/core/validate_3d.cpp
  src/core/face_geometry.cpp
  src/core/merge_coplanar.cpp
  src/oracle/oracle.cpp
  src/oracle/check.cpp
  src/oracle/check_3d.cpp
  src/oracle/report.cpp
  src/core/examples.cpp
  src/refine2d/mesh_2d.cpp
  src/refine2d/estimate_2d.cpp
  src/refine2d/algorithm1.cpp
  src/refine2d/algorithm3.cpp
  src/refine3d/face_mesh.cpp
  src/refine3d/mesh_3d.cpp
  src/refine3d/step0.cpp
  src/refine3d/witness.cpp
  src/refine3d/step1a.cpp
  src/refine3d/step1b.cpp
  src/refine3d/step2a.cpp
  src/refine3d/step2b.cpp
  src/refine3d/estimate_3d.cpp
  src/core/sizing.cpp
)
target_include_directories(delfs_core PUBLIC include PRIVATE src)
target_link_libraries(delfs_core PUBLIC CGAL::CGAL)
add_library(delfs::core ALIAS delfs_core)

# --- delfs::io: readers and writers ---
add_library(delfs_io STATIC
  src/io/text_scanner.cpp
  src/io/read_triangle.cpp
  src/io/read_tetgen.cpp
  src/io/read_off.cpp
  src/io/read_stl.cpp
  src/io/read_file.cpp
  src/io/write_2d.cpp
  src/io/svg.cpp
  src/io/write_3d.cpp
  src/io/svg_3d.cpp
  src/io/vtu.cpp
  src/io/sizing_files.cpp
  src/io/report_io.cpp
  src/io/plot.cpp
)
target_include_directories(delfs_io PUBLIC include PRIVATE src)
target_link_libraries(delfs_io PUBLIC delfs_core PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
add_library(delfs::io ALIAS delfs_io)

# --- the command-line tool ---
add_executable(delfs
  apps/delfs/main.cpp
)
target_include_directories(delfs PRIVATE src)
target_link_libraries(delfs PRIVATE delfs_io delfs_core fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11)

if(DELFS_BUILD_BENCH)
  add_executable(delfs-bench bench/delfs_bench.cpp)
  target_link_libraries(delfs-bench PRIVATE delfs_io delfs_core fmt::fmt nlohmann_json::nlohmann_json)
endif()

if(DELFS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(DELFS_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data")
  function(delfs_test name)
    add_executable(${name} ${ARGN})
    target_include_directories(${name} PRIVATE src tests)
    target_link_libraries(${name} PRIVATE delfs_io delfs_core fmt::fmt nlohmann_json::nlohmann_json
                          GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      DELFS_DATA_DIR="${DELFS_DATA_DIR}"
      DELFS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      DELFS_BINARY="$<TARGET_FILE:delfs>")
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_MODE PRE_TEST
                         PROPERTIES TIMEOUT 300)
  endfunction()
  delfs_test(io_test tests/io_test.cpp)
  delfs_test(validate_test tests/validate_test.cpp)
  delfs_test(oracle_test tests/oracle_test.cpp)
  delfs_test(refine2d_test tests/refine2d_test.cpp tests/random_plc.cpp)
  delfs_test(refine3d_test tests/refine3d_test.cpp tests/random_plc_3d.cpp)
  delfs_test(write_test tests/write_test.cpp)
  delfs_test(check_test tests/check_test.cpp)
  delfs_test(cli_test tests/cli_test.cpp)
  add_dependencies(cli_test delfs)
  delfs_test(outputs_test tests/outputs_test.cpp)
  add_dependencies(outputs_test delfs)
  delfs_test(report_test tests/report_test.cpp)
  add_dependencies(report_test delfs)
  delfs_test(robustness_test tests/robustness_test.cpp)
  add_dependencies(robustness_test delfs)
  delfs_test(planar_test tests/planar_test.cpp tests/random_plc_3d.cpp)
  add_dependencies(planar_test delfs)
endif()
