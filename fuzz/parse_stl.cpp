// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: delfs::parse_stl on arbitrary bytes (STL, ASCII or binary), with and without
// `strict`. Any input must give a PLC or an Error, never a crash, a hang or a sanitizer
// report; errors and warnings are sentences (reader_checks.h).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "delfs/io.h"
#include "reader_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::check_reader([&](bool strict) {
    delfs::Read3Options options;
    options.strict = strict;
    return delfs::parse_stl(text, "fuzz.stl", options);
  });
  return 0;
}
