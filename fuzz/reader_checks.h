// SPDX-License-Identifier: GPL-3.0-or-later
// What every reader target asserts about a result: a rejection is one sentence (a message
// that is empty or lacks its full stop is a finding), and so is every warning. Each input is
// read twice, with and without `strict` (docs/formats.md, "What delfs accepts that Triangle and TetGen
// accept"): strict never accepts what the default refuses, and accepts nothing with a warning.
#pragma once

#include <string>
#include <string_view>
#include <utility>

#include "delfs/io.h"

namespace fuzz {

inline void sentence(const std::string& message) {
  if (message.empty() || message.back() != '.') __builtin_trap();
}

/// `read(strict)` returns a Result<Plc2> or Result<Plc3>.
template <class Read>
void check_reader(const Read& read) {
  const auto lenient = read(false);
  const auto strict = read(true);
  if (!lenient.ok()) sentence(lenient.error().message);
  if (!strict.ok()) sentence(strict.error().message);
  if (lenient.ok()) {
    for (const auto& w : lenient->warnings) sentence(w.message);
  }
  if (strict.ok() && !strict->warnings.empty()) __builtin_trap();
  // Strict accepts a subset: what it reads, the default reads too.
  if (strict.ok() && !lenient.ok()) __builtin_trap();
}

/// The text before the first NUL byte is the file, the text after it the NAME.node beside
/// it (the bare "0" part 1 case); without a NUL there is no companion.
inline std::pair<std::string_view, std::string_view> split_companion(std::string_view bytes) {
  const std::size_t nul = bytes.find('\0');
  if (nul == std::string_view::npos) return {bytes, {}};
  return {bytes.substr(0, nul), bytes.substr(nul + 1)};
}

}  // namespace fuzz
