// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: delfs::parse_stl on arbitrary bytes (STL, ASCII or binary). Any input must
// give a PLC or an Error, never a crash, a hang or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "delfs/io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto result = delfs::parse_stl(text, "fuzz.stl");
  // A rejection is one sentence: a message that is empty or lacks its full stop is a finding.
  if (!result.ok()) {
    const std::string& message = result.error().message;
    if (message.empty() || message.back() != '.') __builtin_trap();
  }
  return 0;
}
