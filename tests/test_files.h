// SPDX-License-Identifier: GPL-3.0-or-later
/// \file test_files.h
/// The files a test reads back and the folders it writes into, for every test program.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace delfs_test {

/// A file's whole content, byte for byte (empty when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// An empty folder `<temp>/<program>/<pid>/<name>`, made afresh: ctest runs the tests in
/// parallel processes, and each has folders of its own.
inline std::filesystem::path fresh_dir(const std::string& program, const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / program / std::to_string(::getpid()) / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace delfs_test
