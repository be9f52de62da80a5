// SPDX-License-Identifier: GPL-3.0-or-later
/// \file test_data.h
/// Where the tests find the real input files that are not part of the repository (the
/// project's `../shared/data/`, with `2d/` and `3d/` inside). The environment variable
/// DELFS_DATA_DIR overrides the default (`<source>/../shared/data`, compiled in).
///
/// Every test that reads these files has "RealFile" in its full name (suite or test name):
/// CMake gives those tests the CTest label `needs-data`, and `make test` leaves them out,
/// saying how many, when the folder is absent (scripts/run-tests.sh). Such a test starts
/// with DELFS_NEEDS_REAL_FILES(), so that run on its own without the folder it is skipped
/// with a message, or fails under CI (CI=true), where the folder must be there.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace delfs_test {

/// The folder holding `2d/` and `3d/`.
inline std::string data_dir() {
  const char* env = std::getenv("DELFS_DATA_DIR");
  if (env != nullptr && *env != '\0') return env;
  return DELFS_DEFAULT_DATA_DIR;
}

inline bool have_real_files() {
  std::error_code ec;
  return std::filesystem::is_directory(std::filesystem::path(data_dir()) / "2d", ec) &&
         std::filesystem::is_directory(std::filesystem::path(data_dir()) / "3d", ec);
}

inline bool under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace delfs_test

#define DELFS_NEEDS_REAL_FILES()                                                              \
  do {                                                                                        \
    if (!::delfs_test::have_real_files()) {                                                   \
      if (::delfs_test::under_ci()) {                                                         \
        FAIL() << "the real input files are not in " << ::delfs_test::data_dir()             \
               << " (CI=true: they must be; set DELFS_DATA_DIR)";                             \
      }                                                                                       \
      GTEST_SKIP() << "needs the real input files in " << ::delfs_test::data_dir()           \
                   << " (set DELFS_DATA_DIR)";                                                \
    }                                                                                         \
  } while (false)
