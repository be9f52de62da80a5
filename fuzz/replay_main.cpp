// SPDX-License-Identifier: GPL-3.0-or-later
// A main() for a fuzz target without libFuzzer: runs LLVMFuzzerTestOneInput once on each
// file named on the command line (a directory: each regular file in it, in name order);
// `--first-byte N` first puts byte N before each file's bytes (the pipeline target's format
// byte, fuzz/read_validate_estimate.cpp).
// The main build compiles every target with it (CMakeLists.txt, "fuzz targets replayed"),
// so `make test` fails when a target no longer compiles against the library, and replays
// the repository's small inputs through each target's assertions (a finding traps).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

bool replay(const std::filesystem::path& file, int first_byte) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s.\n", file.string().c_str());
    return false;
  }
  std::string bytes;
  if (first_byte >= 0) bytes.push_back(static_cast<char>(first_byte));
  bytes.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t count = 0;
  bool ok = true;
  int first_byte = -1;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--first-byte" && i + 1 < argc) {
      first_byte = std::stoi(argv[++i]) & 0xff;
      continue;
    }
    const std::filesystem::path arg(argv[i]);
    std::vector<std::filesystem::path> files;
    if (std::filesystem::is_directory(arg)) {
      for (const auto& entry : std::filesystem::recursive_directory_iterator(arg))
        if (entry.is_regular_file()) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(arg);
    }
    for (const auto& file : files) {
      ok = replay(file, first_byte) && ok;
      ++count;
    }
  }
  std::printf("replay: %zu inputs, no finding.\n", count);
  return ok && count > 0 ? 0 : 1;
}
