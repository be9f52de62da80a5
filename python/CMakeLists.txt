# SPDX-License-Identifier: GPL-3.0-or-later
# The Python module delfs (pybind11; docs/python.md, "Using delfs from Python"). Built two ways:
# - by the main build (add_subdirectory(python) in ../CMakeLists.txt), against its targets;
# - on its own against an installed delfs (the test python.package does this):
#     cmake -S python -B build/python -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/python
#   The installed static libraries must be position-independent: they are when the build
#   that installed them built the module too (DELFS_BUILD_PYTHON).
# Either way the module is BINARY_DIR/delfs.cpython-*.so and uses the public headers only.
cmake_minimum_required(VERSION 3.25)
project(delfs_python LANGUAGES CXX)

if(NOT TARGET delfs::io)
  find_package(delfs REQUIRED)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  add_compile_options(-Wall -Wextra)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")  # as the main build
endif()

include("${CMAKE_CURRENT_LIST_DIR}/find_python.cmake")
if(NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "The Python module needs ${DELFS_PYTHON_EXECUTABLE} and pybind11 "
                      "(scripts/install-deps.sh installs pybind11-dev and python3-pybind11).")
endif()

# NO_EXTRAS: no link-time optimisation (the libraries are not built for it) and no strip.
pybind11_add_module(delfs_python MODULE NO_EXTRAS
  module.cpp
  errors.cpp
  plc.cpp
  options.cpp
  result.cpp
  run.cpp
  cancel.cpp
  steps.cpp
  check.cpp
  report.cpp
)
set_target_properties(delfs_python PROPERTIES
  OUTPUT_NAME delfs
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(delfs_python PRIVATE delfs::io delfs::core)

# Debian's interpreter looks in PREFIX/lib/python3.X/dist-packages (/usr/local by default).
set(DELFS_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the module, relative to the prefix")
install(TARGETS delfs_python LIBRARY DESTINATION "${DELFS_PYTHON_INSTALL_DIR}")
