# SPDX-License-Identifier: GPL-3.0-or-later
# Finds the interpreter the bindings are built for and pybind11, quietly: sets Python_FOUND
# and pybind11_FOUND. Included by CMakeLists.txt (to decide DELFS_BUILD_PYTHON's default)
# and by python/CMakeLists.txt. For Debian's /usr/bin/python3 with Debian's pybind11.
set(DELFS_PYTHON_EXECUTABLE "/usr/bin/python3" CACHE FILEPATH "Python the bindings are built for")
set(Python_EXECUTABLE "${DELFS_PYTHON_EXECUTABLE}")
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
