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
set(DELFS_CGAL_VERSION_REQUIRED 5.5)
find_package(CGAL ${DELFS_CGAL_VERSION_REQUIRED} REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# cairo draws the PNG pictures' text and overlays and encodes them (src/io/png_picture.cpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
include(GNUInstallDirs)

add_compile_options(-Wall -Wextra)

# The one place the version is written: include/delfs/version.h is generated from it.
configure_file(cmake/version.h.in "${PROJECT_BINARY_DIR}/include/delfs/version.h" @ONLY)

# --- delfs::core: PLC model, validation, predicates, refinement, oracle (no I/O) ---
add_library(delfs_core STATIC
  src/core/error.cpp
  src/core/run.cpp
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
  src/core/domain_2d.cpp
  src/core/sizing.cpp
  src/core/sizing_field.cpp
  src/core/mesh_count.cpp
)
# The public headers include no CGAL: it is a private dependency (installed consumers still
# link its libraries, see cmake/delfsConfig.cmake.in).
target_include_directories(delfs_core PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
  PRIVATE src)
target_link_libraries(delfs_core PRIVATE CGAL::CGAL)
# The public headers are C++20 (ids.h: operator<=>): so are the programs that use them.
target_compile_features(delfs_core PUBLIC cxx_std_20)
set_target_properties(delfs_core PROPERTIES EXPORT_NAME core)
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
  src/io/load.cpp
  src/io/outputs.cpp
  src/io/output_stream.cpp
  src/io/run_plan.cpp
  src/io/write_tetgen_poly.cpp
  src/io/write_tetgen_sizing.cpp
  src/io/picture_scene.cpp
  src/io/png_picture.cpp
)
# The generated delfs/version.h (build tree; installed beside the other headers). The core
# does not use it, which keeps the core's compile lines, and so the compiler cache, as they were.
target_include_directories(delfs_io PUBLIC
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include;${PROJECT_BINARY_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
  PRIVATE src)
target_link_libraries(delfs_io PUBLIC delfs_core
                      PRIVATE CGAL::CGAL fmt::fmt nlohmann_json::nlohmann_json PkgConfig::CAIRO)
set_target_properties(delfs_io PROPERTIES EXPORT_NAME io)
add_library(delfs::io ALIAS delfs_io)

# --- the command-line tool ---
add_executable(delfs
  apps/delfs/main.cpp
)
target_include_directories(delfs PRIVATE src)
target_link_libraries(delfs PRIVATE delfs_io delfs_core fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11)

if(DELFS_BUILD_BENCH)
  add_executable(delfs-bench bench/delfs_bench.cpp)
  target_include_directories(delfs-bench PRIVATE src)
  target_link_libraries(delfs-bench PRIVATE delfs_io delfs_core CGAL::CGAL fmt::fmt
                        nlohmann_json::nlohmann_json)
  # The report's spot 1 against the global minimum of lfs on real files
  # (bench/report_oracle.cpp; --target report-oracle).
  add_executable(report-oracle EXCLUDE_FROM_ALL bench/report_oracle.cpp)
  target_link_libraries(report-oracle PRIVATE delfs_io delfs_core)
  # CGAL Mesh_3 with a constant size against delfs's field (bench/mesh3_bench.cpp). Built
  # only when asked for (--target mesh3-bench): Mesh_3 takes minutes and gigabytes to
  # compile, and the suite's mesh3_test already compiles it once.
  add_executable(mesh3-bench EXCLUDE_FROM_ALL bench/mesh3_bench.cpp)
  target_include_directories(mesh3-bench PRIVATE tests)
  target_link_libraries(mesh3-bench PRIVATE delfs_io delfs_core CGAL::CGAL)
endif()

# --- the installable package: cmake --install build/release --prefix PREFIX ---
# PREFIX/include/delfs/*.h (cgal_sizing.h among them: the one that includes CGAL, for CGAL
# Mesh_3 users), PREFIX/lib/libdelfs_{core,io}.a, PREFIX/bin/delfs and
# PREFIX/lib/cmake/delfs/ (delfsConfig.cmake, its version file, targets delfs::core, delfs::io).
option(DELFS_INSTALL "Generate the install rules and the CMake package" ${PROJECT_IS_TOP_LEVEL})
if(DELFS_INSTALL)
  include(CMakePackageConfigHelpers)
  set(DELFS_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/delfs")
  install(DIRECTORY include/delfs "${PROJECT_BINARY_DIR}/include/delfs"
          DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" FILES_MATCHING PATTERN "*.h")
  install(TARGETS delfs_core delfs_io EXPORT delfsTargets
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS delfs RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(EXPORT delfsTargets NAMESPACE delfs:: DESTINATION "${DELFS_CMAKE_DIR}")
  configure_package_config_file(cmake/delfsConfig.cmake.in
    "${PROJECT_BINARY_DIR}/delfsConfig.cmake" INSTALL_DESTINATION "${DELFS_CMAKE_DIR}")
  # 0.x: a new minor version may change the API, so only the same minor version matches.
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/delfsConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/delfsConfig.cmake"
                "${PROJECT_BINARY_DIR}/delfsConfigVersion.cmake"
          DESTINATION "${DELFS_CMAKE_DIR}")
endif()

if(DELFS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # The real input files are not in the repository: by default they are the project's
  # ../shared/data beside the checkout; DELFS_DATA_DIR in the environment points the tests
  # elsewhere at run time (tests/test_data.h). Tests that read them have "RealFile" in their
  # name and get the label `needs-data`; scripts/run-tests.sh leaves them out, and says so,
  # when the folder is absent (and fails under CI=true).
  set(DELFS_DEFAULT_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data")
  function(delfs_test name)
    add_executable(${name} ${ARGN})
    target_include_directories(${name} PRIVATE src tests)
    target_link_libraries(${name} PRIVATE delfs_io delfs_core CGAL::CGAL fmt::fmt
                          nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      DELFS_DEFAULT_DATA_DIR="${DELFS_DEFAULT_DATA_DIR}"
      DELFS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      DELFS_BINARY="$<TARGET_FILE:delfs>")
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_MODE PRE_TEST
                         TEST_FILTER "-*RealFile*"
                         PROPERTIES TIMEOUT 300)
    gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_MODE PRE_TEST
                         TEST_FILTER "*RealFile*"
                         PROPERTIES TIMEOUT 300 LABELS needs-data)
  endfunction()
  delfs_test(io_test tests/io_test.cpp)
  delfs_test(formats_test tests/formats_test.cpp)
  delfs_test(validate_test tests/validate_test.cpp)
  delfs_test(oracle_test tests/oracle_test.cpp)
  delfs_test(refine2d_test tests/refine2d_test.cpp tests/random_plc.cpp)
  delfs_test(refine3d_test tests/refine3d_test.cpp tests/random_plc_3d.cpp)
  delfs_test(lemmas_test tests/lemmas_test.cpp tests/random_plc.cpp tests/random_plc_3d.cpp)
  delfs_test(misuse_test tests/misuse_test.cpp tests/random_plc_3d.cpp)
  delfs_test(write_test tests/write_test.cpp tests/random_plc.cpp tests/random_plc_3d.cpp)
  delfs_test(check_test tests/check_test.cpp)
  delfs_test(cli_test tests/cli_test.cpp)
  add_dependencies(cli_test delfs)
  delfs_test(outputs_test tests/outputs_test.cpp)
  add_dependencies(outputs_test delfs)
  delfs_test(run_plan_test tests/run_plan_test.cpp)
  delfs_test(stop_test tests/stop_test.cpp)
  add_dependencies(stop_test delfs)
  delfs_test(report_test tests/report_test.cpp tests/random_plc.cpp tests/random_plc_3d.cpp)
  add_dependencies(report_test delfs)
  delfs_test(robustness_test tests/robustness_test.cpp)
  add_dependencies(robustness_test delfs)
  delfs_test(package_test tests/package_test.cpp)
  add_dependencies(package_test delfs)
  delfs_test(planar_test tests/planar_test.cpp tests/random_plc_3d.cpp)
  add_dependencies(planar_test delfs)
  # CGAL Mesh_3 sized by include/delfs/cgal_sizing.h on a real part (label needs-data).
  # One translation unit: Mesh_3 takes a minute or two to compile.
  delfs_test(mesh3_test tests/mesh3_test.cpp)
  delfs_test(png_picture_test tests/png_picture_test.cpp)
  target_link_libraries(png_picture_test PRIVATE PkgConfig::CAIRO)
  delfs_test(sizing_field_test tests/sizing_field_test.cpp tests/random_plc.cpp tests/random_plc_3d.cpp)
  delfs_test(picture_scene_test tests/picture_scene_test.cpp)
  # The fuzz targets replayed (fuzz/replay_main.cpp): each libFuzzer target compiled with a
  # plain main() and run once on every input of the repository (tests/data, examples), so
  # a target that no longer compiles, or an input that trips its assertions, fails here and
  # not only under `make fuzz` (clang, CI only).
  foreach(target IN ITEMS parse_triangle_poly parse_triangle_node parse_tetgen_poly
                 parse_tetgen_smesh parse_off parse_stl read_validate_estimate)
    add_executable(fuzz_replay_${target} fuzz/${target}.cpp fuzz/replay_main.cpp)
    target_include_directories(fuzz_replay_${target} PRIVATE fuzz)
    target_link_libraries(fuzz_replay_${target} PRIVATE delfs_io delfs_core)
    if(NOT target STREQUAL "read_validate_estimate")
      add_test(NAME fuzz_replay.${target}
               COMMAND fuzz_replay_${target} "${CMAKE_SOURCE_DIR}/tests/data"
                       "${CMAKE_SOURCE_DIR}/examples")
      set_tests_properties(fuzz_replay.${target} PROPERTIES TIMEOUT 300)
    endif()
  endforeach()
  # The pipeline target once per format byte (0 Triangle .poly, 1 .node, 2 TetGen .poly,
  # 3 .smesh, 4 OFF, 5 STL), each on every input: those of its format reach the refinement.
  foreach(byte RANGE 5)
    add_test(NAME fuzz_replay.read_validate_estimate.${byte}
             COMMAND fuzz_replay_read_validate_estimate --first-byte ${byte}
                     "${CMAKE_SOURCE_DIR}/tests/data" "${CMAKE_SOURCE_DIR}/examples")
    set_tests_properties(fuzz_replay.read_validate_estimate.${byte} PROPERTIES TIMEOUT 300)
  endforeach()
  # The package proven: install this build into a temporary prefix, then configure, build
  # and run tests/consumer (find_package(delfs), a 2D and a 3D PLC estimated and checked).
  # Off in the sanitize preset: nobody installs sanitizer-instrumented libraries.
  option(DELFS_TEST_PACKAGE "Test the installed package with a consumer project" ON)
  if(DELFS_INSTALL AND DELFS_TEST_PACKAGE)
    add_test(NAME package_consumer
             COMMAND "${CMAKE_COMMAND}"
                     "-DDELFS_BUILD_DIR=${PROJECT_BINARY_DIR}"
                     "-DDELFS_CONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/tests/consumer"
                     "-DDELFS_WORK_DIR=${PROJECT_BINARY_DIR}/package-test"
                     "-DDELFS_GENERATOR=${CMAKE_GENERATOR}"
                     "-DDELFS_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
                     "-DDELFS_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                     "-DDELFS_VERSION=${PROJECT_VERSION}"
                     "-DDELFS_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
                     "-DDELFS_EXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                     "-DCMAKE_INSTALL_INCLUDEDIR=${CMAKE_INSTALL_INCLUDEDIR}"
                     "-DCMAKE_INSTALL_LIBDIR=${CMAKE_INSTALL_LIBDIR}"
                     "-DCMAKE_INSTALL_BINDIR=${CMAKE_INSTALL_BINDIR}"
                     -P "${PROJECT_SOURCE_DIR}/tests/consumer/run_consumer_test.cmake")
    set_tests_properties(package_consumer PROPERTIES TIMEOUT 600)
  endif()
endif()

# --- Python bindings (python/, tests/python/; docs/python.md, "Using delfs from Python") ---
# python/ is a CMake project of its own (it also builds against an installed delfs). ON by
# default when the interpreter and pybind11 are found; the sanitize preset turns it OFF (an
# ASan-instrumented extension cannot load into an uninstrumented interpreter).
include(python/find_python.cmake)
if(Python_FOUND AND pybind11_FOUND)
  set(delfs_python_default ON)
else()
  set(delfs_python_default OFF)
endif()
option(DELFS_BUILD_PYTHON "Build the Python module delfs (pybind11)" ${delfs_python_default})

if(DELFS_BUILD_PYTHON)
  # The extension is a shared object, so the static libraries it links must be PIC (the
  # installed ones too: python/ built against them needs it).
  set_target_properties(delfs_core delfs_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)

  if(DELFS_BUILD_TESTS)
    # pytest files under tests/python, one CTest test each (ctest -j2 runs them side by
    # side); pytest's exit code is the test's result.
    set(delfs_pytest_env
        "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
        "DELFS_BINARY=$<TARGET_FILE:delfs>"
        "DELFS_NODE_DIR=${CMAKE_BINARY_DIR}/node"
        "MPLBACKEND=Agg"
        "PYTHONDONTWRITEBYTECODE=1")
    # The tests marked needs_data (they read the real input files, DELFS_DATA_DIR as for
    # the C++ tests) are a CTest test of their own per file, with the label needs-data.
    foreach(file plc estimate examples triangle steps cancel sizing_at gmsh_callback)
      add_test(NAME python.${file}
               COMMAND "${DELFS_PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                       -m "not needs_data" "${CMAKE_SOURCE_DIR}/tests/python/test_${file}.py"
               WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
      set_tests_properties(python.${file} PROPERTIES ENVIRONMENT "${delfs_pytest_env}" TIMEOUT 600)
    endforeach()
    foreach(file plc estimate triangle gmsh_callback)
      add_test(NAME python.${file}.real_files
               COMMAND "${DELFS_PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider
                       -m needs_data "${CMAKE_SOURCE_DIR}/tests/python/test_${file}.py"
               WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
      set_tests_properties(python.${file}.real_files PROPERTIES
                           ENVIRONMENT "${delfs_pytest_env}" TIMEOUT 600 LABELS needs-data)
    endforeach()
    # Triangle (npm triangle-wasm, pinned) into the build tree before its test.
    add_test(NAME python.install_triangle_wasm
             COMMAND "${CMAKE_SOURCE_DIR}/scripts/install-triangle-wasm.sh" "${CMAKE_BINARY_DIR}/node")
    set_tests_properties(python.install_triangle_wasm PROPERTIES FIXTURES_SETUP triangle_wasm TIMEOUT 300)
    set_tests_properties(python.triangle python.triangle.real_files PROPERTIES
                         FIXTURES_REQUIRED triangle_wasm)
    # The module built on its own against this build installed into a temporary prefix
    # (tests/python/run_package_test.cmake), as package_consumer does for C++.
    if(DELFS_INSTALL AND DELFS_TEST_PACKAGE)
      add_test(NAME python.package
               COMMAND "${CMAKE_COMMAND}"
                       "-DDELFS_BUILD_DIR=${PROJECT_BINARY_DIR}"
                       "-DDELFS_PYTHON_SOURCE=${PROJECT_SOURCE_DIR}/python"
                       "-DDELFS_CHECK_SCRIPT=${PROJECT_SOURCE_DIR}/tests/python/package_check.py"
                       "-DDELFS_WORK_DIR=${PROJECT_BINARY_DIR}/python-package-test"
                       "-DDELFS_GENERATOR=${CMAKE_GENERATOR}"
                       "-DDELFS_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
                       "-DDELFS_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
                       "-DDELFS_PYTHON_EXECUTABLE=${DELFS_PYTHON_EXECUTABLE}"
                       "-DDELFS_VERSION=${PROJECT_VERSION}"
                       -P "${PROJECT_SOURCE_DIR}/tests/python/run_package_test.cmake")
      set_tests_properties(python.package PROPERTIES TIMEOUT 900)
    endif()
  endif()
endif()

# --- the benchmark driver's tests (bench/delfsbench, tests/bench) ---
# Pure Python on hand-made data (no binary, no input file), a few seconds: one CTest test
# for the folder, so that pytest starts once.
if(DELFS_BUILD_TESTS AND EXISTS "${DELFS_PYTHON_EXECUTABLE}")
  add_test(NAME bench.driver
           COMMAND "${DELFS_PYTHON_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${CMAKE_SOURCE_DIR}/tests/bench"
           WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
  set_tests_properties(bench.driver PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 120)
endif()

# --- the documentation (docs/, mkdocs.yml, Doxyfile; docs/testing.md, "The documentation") ---
# README.md's and docs/'s links, anchors and figures (scripts/check_docs.py), the site built
# with mkdocs --strict and the API with Doxygen, both in a temporary folder: a few seconds.
# Without mkdocs or doxygen those parts are skipped with the reason (-rs), under CI=true they fail.
if(DELFS_BUILD_TESTS AND EXISTS "${DELFS_PYTHON_EXECUTABLE}")
  add_test(NAME docs.build
           COMMAND "${DELFS_PYTHON_EXECUTABLE}" -m pytest -q -rs -p no:cacheprovider "${CMAKE_SOURCE_DIR}/tests/docs"
           WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
  set_tests_properties(docs.build PROPERTIES ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1" TIMEOUT 120 LABELS docs)
endif()
