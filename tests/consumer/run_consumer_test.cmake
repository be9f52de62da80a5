# SPDX-License-Identifier: GPL-3.0-or-later
# CTest test `package_consumer` (CMakeLists.txt): proves the installed package works.
#   1. cmake --install DELFS_BUILD_DIR --prefix DELFS_WORK_DIR/prefix
#   2. the installed tree has the headers, both static libraries, the executable and the
#      package files
#   3. configure and build tests/consumer against that prefix only (find_package(delfs))
#   4. run the consumer: it estimates a 2D and a 3D PLC built in code and checks the
#      theorem bounds with delfs's own check; non-zero exit on any failure
# Run by ctest with -D DELFS_BUILD_DIR, DELFS_CONSUMER_SOURCE, DELFS_WORK_DIR,
# DELFS_GENERATOR, DELFS_CXX_COMPILER, DELFS_CXX_COMPILER_LAUNCHER, DELFS_VERSION and the
# build's CMAKE_INSTALL_{INCLUDE,LIB,BIN}DIR.
cmake_minimum_required(VERSION 3.25)

foreach(var DELFS_BUILD_DIR DELFS_CONSUMER_SOURCE DELFS_WORK_DIR DELFS_GENERATOR DELFS_VERSION
            CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_BINDIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "package_consumer: ${var} is not set (run this script through ctest)")
  endif()
endforeach()

set(prefix "${DELFS_WORK_DIR}/prefix")
set(build "${DELFS_WORK_DIR}/consumer-build")
file(REMOVE_RECURSE "${DELFS_WORK_DIR}")
file(MAKE_DIRECTORY "${DELFS_WORK_DIR}")

function(run_step what)
  string(TIMESTAMP start "%s")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP stop "%s")
  math(EXPR seconds "${stop} - ${start}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "package_consumer: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "package_consumer: ${what}: ${seconds} s")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step("install" "${CMAKE_COMMAND}" --install "${DELFS_BUILD_DIR}" --prefix "${prefix}")

# What a user of the package relies on: the layout is part of the contract.
foreach(file
    "${CMAKE_INSTALL_INCLUDEDIR}/delfs/delfs.h"
    "${CMAKE_INSTALL_INCLUDEDIR}/delfs/load.h"
    "${CMAKE_INSTALL_INCLUDEDIR}/delfs/outputs.h"
    "${CMAKE_INSTALL_INCLUDEDIR}/delfs/version.h"
    "${CMAKE_INSTALL_INCLUDEDIR}/delfs/cgal_sizing.h"
    "${CMAKE_INSTALL_LIBDIR}/libdelfs_core.a"
    "${CMAKE_INSTALL_LIBDIR}/libdelfs_io.a"
    "${CMAKE_INSTALL_BINDIR}/delfs"
    "${CMAKE_INSTALL_LIBDIR}/cmake/delfs/delfsConfig.cmake"
    "${CMAKE_INSTALL_LIBDIR}/cmake/delfs/delfsConfigVersion.cmake"
    "${CMAKE_INSTALL_LIBDIR}/cmake/delfs/delfsTargets.cmake")
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "package_consumer: the install did not write ${file}")
  endif()
endforeach()
# The public headers must not need CGAL (it is a private dependency), except the optional
# cgal_sizing.h (CGAL Mesh_3's sizing functor), which no other header includes.
file(GLOB headers "${prefix}/${CMAKE_INSTALL_INCLUDEDIR}/delfs/*.h")
list(FILTER headers EXCLUDE REGEX "/cgal_sizing\\.h$")
foreach(header IN LISTS headers)
  file(STRINGS "${header}" sizing REGEX "#include[ \t]*[<\"]delfs/cgal_sizing\\.h")
  if(sizing)
    message(FATAL_ERROR "package_consumer: ${header} includes the optional cgal_sizing.h")
  endif()
  file(STRINGS "${header}" cgal REGEX "#include[ \t]*[<\"]CGAL/")
  if(cgal)
    message(FATAL_ERROR "package_consumer: ${header} includes CGAL: ${cgal}")
  endif()
endforeach()

set(configure "${CMAKE_COMMAND}" -S "${DELFS_CONSUMER_SOURCE}" -B "${build}"
    -G "${DELFS_GENERATOR}" "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release
    "-DDELFS_EXPECTED_VERSION=${DELFS_VERSION}")
if(DELFS_CXX_COMPILER)
  list(APPEND configure "-DCMAKE_CXX_COMPILER=${DELFS_CXX_COMPILER}")
endif()
# The consumer is compiled and linked as this build was (the sanitize preset's
# -fsanitize flags: instrumented static libraries need the sanitizer runtime).
if(DELFS_CXX_FLAGS)
  list(APPEND configure "-DCMAKE_CXX_FLAGS=${DELFS_CXX_FLAGS}")
endif()
if(DELFS_EXE_LINKER_FLAGS)
  list(APPEND configure "-DCMAKE_EXE_LINKER_FLAGS=${DELFS_EXE_LINKER_FLAGS}")
endif()
if(DELFS_CXX_COMPILER_LAUNCHER)
  list(APPEND configure "-DCMAKE_CXX_COMPILER_LAUNCHER=${DELFS_CXX_COMPILER_LAUNCHER}")
endif()
run_step("configure the consumer" ${configure})
run_step("build the consumer" "${CMAKE_COMMAND}" --build "${build}")
run_step("run the consumer" "${build}/delfs_consumer" "${DELFS_WORK_DIR}")
message(STATUS "${step_output}")
run_step("run the CGAL consumer" "${build}/delfs_cgal_consumer")
message(STATUS "${step_output}")
