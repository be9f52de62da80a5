# SPDX-License-Identifier: GPL-3.0-or-later
# CTest test `python.package` (CMakeLists.txt): the Python module builds against the
# installed package, as tests/consumer does for a C++ program.
#   1. cmake --install DELFS_BUILD_DIR --prefix DELFS_WORK_DIR/prefix
#   2. configure and build python/ against that prefix only (find_package(delfs))
#   3. import the module built there and run tests/python/package_check.py with it: the
#      version is the package's, a tiny 2D and 3D estimate are complete
# Run by ctest with -D DELFS_BUILD_DIR, DELFS_PYTHON_SOURCE, DELFS_CHECK_SCRIPT,
# DELFS_WORK_DIR, DELFS_GENERATOR, DELFS_CXX_COMPILER, DELFS_CXX_COMPILER_LAUNCHER,
# DELFS_PYTHON_EXECUTABLE and DELFS_VERSION.
cmake_minimum_required(VERSION 3.25)

foreach(var DELFS_BUILD_DIR DELFS_PYTHON_SOURCE DELFS_CHECK_SCRIPT DELFS_WORK_DIR DELFS_GENERATOR
            DELFS_PYTHON_EXECUTABLE DELFS_VERSION)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "python.package: ${var} is not set (run this script through ctest)")
  endif()
endforeach()

set(prefix "${DELFS_WORK_DIR}/prefix")
set(build "${DELFS_WORK_DIR}/python-build")
file(REMOVE_RECURSE "${DELFS_WORK_DIR}")
file(MAKE_DIRECTORY "${DELFS_WORK_DIR}")

# Runs one step; stops the test with its output when it fails.
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "python.package: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "python.package: ${what}: done\n${out}")
endfunction()

step("install" "${CMAKE_COMMAND}" --install "${DELFS_BUILD_DIR}" --prefix "${prefix}")

# Only the prefix: CMAKE_PREFIX_PATH finds delfs there, and nothing of the build tree.
set(configure "${CMAKE_COMMAND}" -S "${DELFS_PYTHON_SOURCE}" -B "${build}"
    -G "${DELFS_GENERATOR}" "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release
    "-DDELFS_PYTHON_EXECUTABLE=${DELFS_PYTHON_EXECUTABLE}")
if(DELFS_CXX_COMPILER)
  list(APPEND configure "-DCMAKE_CXX_COMPILER=${DELFS_CXX_COMPILER}")
endif()
if(DELFS_CXX_COMPILER_LAUNCHER)
  list(APPEND configure "-DCMAKE_CXX_COMPILER_LAUNCHER=${DELFS_CXX_COMPILER_LAUNCHER}")
endif()
step("configure python/" ${configure})
step("build python/" "${CMAKE_COMMAND}" --build "${build}")
step("import and estimate"
     "${CMAKE_COMMAND}" -E env "PYTHONPATH=${build}" PYTHONDONTWRITEBYTECODE=1
     "${DELFS_PYTHON_EXECUTABLE}" "${DELFS_CHECK_SCRIPT}" "${build}" "${DELFS_VERSION}")
