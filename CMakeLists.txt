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
endif()

# --- Python bindings (python/, tests/python/; README "Using delfs from Python") ---
# For Debian's /usr/bin/python3 with Debian's pybind11. ON by default when both are found;
# the sanitize preset turns it OFF (an ASan-instrumented extension cannot load into an
# uninstrumented interpreter).
set(DELFS_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "Python the bindings are built for")
set(Python_EXECUTABLE "${DELFS_PYTHON_EXECUTABLE}")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  set(delfs_python_default ON)
else()
  set(delfs_python_default OFF)
endif()
option(DELFS_BUILD_PYTHON "Build the Python module delfs (pybind11)" ${delfs_python_default})

if(DELFS_BUILD_PYTHON)
  if(NOT (Python_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "DELFS_BUILD_PYTHON needs ${DELFS_PYTHON_EXECUTABLE} and pybind11 "
                        "(scripts/install-deps.sh installs pybind11-dev and python3-pybind11).")
  endif()
  # The extension is a shared object, so the static libraries it links must be PIC.
  set_target_properties(delfs_core delfs_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # NO_EXTRAS: no link-time optimisation (the libraries are not built for it) and no strip.
  pybind11_add_module(delfs_python MODULE NO_EXTRAS python/delfs_module.cpp)
  set_target_properties(delfs_python PROPERTIES
    OUTPUT_NAME delfs
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/python")
  target_include_directories(delfs_python PRIVATE src)
  target_link_libraries(delfs_python PRIVATE delfs_io delfs_core fmt::fmt)
  # Debian's interpreter looks in PREFIX/lib/python3.X/dist-packages (/usr/local by default).
  set(DELFS_PYTHON_INSTALL_DIR
      "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
      CACHE STRING "Where cmake --install puts the module, relative to the prefix")
  install(TARGETS delfs_python LIBRARY DESTINATION "${DELFS_PYTHON_INSTALL_DIR}")

  if(DELFS_BUILD_TESTS)
    # pytest files under tests/python, one CTest test each (ctest -j2 runs them side by
    # side); pytest's exit code is the test's result.
    set(delfs_pytest_env
        "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
        "DELFS_BINARY=$<TARGET_FILE:delfs>"
        "DELFS_DATA_DIR=${DELFS_DATA_DIR}"
        "DELFS_NODE_DIR=${CMAKE_BINARY_DIR}/node"
        "MPLBACKEND=Agg"
        "PYTHONDONTWRITEBYTECODE=1")
    foreach(file plc estimate examples triangle)
      add_test(NAME python.${file}
               COMMAND "${DELFS_PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                       "${CMAKE_SOURCE_DIR}/tests/python/test_${file}.py"
               WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
      set_tests_properties(python.${file} PROPERTIES ENVIRONMENT "${delfs_pytest_env}" TIMEOUT 600)
    endforeach()
    # Triangle (npm triangle-wasm, pinned) into the build tree before its test.
    add_test(NAME python.install_triangle_wasm
             COMMAND "${CMAKE_SOURCE_DIR}/scripts/install-triangle-wasm.sh" "${CMAKE_BINARY_DIR}/node")
    set_tests_properties(python.install_triangle_wasm PROPERTIES FIXTURES_SETUP triangle_wasm TIMEOUT 300)
    set_tests_properties(python.triangle PROPERTIES FIXTURES_REQUIRED triangle_wasm)
  endif()
endif()
