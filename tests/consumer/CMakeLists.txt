# SPDX-License-Identifier: GPL-3.0-or-later
# A program of its own that uses an installed delfs (docs/cpp.md, "Using delfs from C++"); built
# and run by the test `package_consumer` (tests/consumer/run_consumer_test.cmake):
#   cmake -S tests/consumer -B build/consumer -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/consumer
cmake_minimum_required(VERSION 3.25)
project(delfs_consumer LANGUAGES CXX)

find_package(delfs 0.1 REQUIRED)

add_executable(delfs_consumer consumer.cpp)
target_compile_features(delfs_consumer PRIVATE cxx_std_20)
target_link_libraries(delfs_consumer PRIVATE delfs::io)  # delfs::io brings delfs::core

# The test also checks that the headers found are the version the package says it is.
if(DEFINED DELFS_EXPECTED_VERSION)
  target_compile_definitions(delfs_consumer PRIVATE
    DELFS_EXPECTED_VERSION="${DELFS_EXPECTED_VERSION}" DELFS_PACKAGE_VERSION="${delfs_VERSION}")
endif()

# The optional CGAL header (delfs/cgal_sizing.h): the package's CGAL (found by
# find_package(delfs)) is the one its user links.
add_executable(delfs_cgal_consumer cgal_consumer.cpp)
target_compile_features(delfs_cgal_consumer PRIVATE cxx_std_20)
target_link_libraries(delfs_cgal_consumer PRIVATE delfs::core CGAL::CGAL)
