// SPDX-License-Identifier: GPL-3.0-or-later
/// \file text_stream.h
/// Private: text formatted with fmt straight into an OutputStream (output_stream.h). The
/// text collects in a fmt::memory_buffer handed to the stream in pieces of about 1 MiB,
/// which the stream passes on to its sink without another copy; so a writer formats a
/// file of any size with a buffer of constant size.
#pragma once

#include <fmt/format.h>

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "delfs/output_stream.h"

namespace delfs {

/// A coordinate or size as the output files write it: 17 significant digits ({:.17g}),
/// which read back bit for bit. `real(x)` in a format's arguments formats without making
/// a string first.
struct Real {
  double value;
};
inline Real real(double x) { return {x}; }

class TextStream {
 public:
  explicit TextStream(OutputStream& out) : out_(out) {}
  ~TextStream() { flush(); }
  TextStream(const TextStream&) = delete;
  TextStream& operator=(const TextStream&) = delete;

  template <class... T>
  void format(fmt::format_string<T...> f, T&&... args) {
    fmt::format_to(fmt::appender(buffer_), f, std::forward<T>(args)...);
    flush_when_full();
  }
  TextStream& operator+=(std::string_view text) {
    buffer_.append(text);
    flush_when_full();
    return *this;
  }
  TextStream& operator+=(char c) {
    buffer_.push_back(c);
    flush_when_full();
    return *this;
  }
  /// Hands the formatted text to the stream.
  void flush() {
    if (buffer_.size() == 0) return;
    out_.write({buffer_.data(), buffer_.size()});
    buffer_.clear();
  }
  /// The stream, with everything formatted so far written to it (for binary data).
  OutputStream& stream() {
    flush();
    return out_;
  }

 private:
  static constexpr std::size_t kFlushAt = std::size_t{1} << 20;
  void flush_when_full() {
    if (buffer_.size() >= kFlushAt) flush();
  }
  OutputStream& out_;
  fmt::memory_buffer buffer_;
};

/// fmt::format_to for the two kinds of text a writer builds: a TextStream, or a small
/// std::string that is written later (an SVG path's "d" data, say).
template <class... T>
void format_into(TextStream& out, fmt::format_string<T...> f, T&&... args) {
  out.format(f, std::forward<T>(args)...);
}
template <class... T>
void format_into(std::string& out, fmt::format_string<T...> f, T&&... args) {
  fmt::format_to(std::back_inserter(out), f, std::forward<T>(args)...);
}

/// The bytes a streaming writer writes, as a string: `write(OutputStream&)` is called on a
/// StringOutputStream (the string-returning writers of write.h).
template <class Write>
std::string collect_text(Write&& write) {
  StringOutputStream out;
  write(out);
  return out.take();
}

}  // namespace delfs

template <>
struct fmt::formatter<delfs::Real> {
  constexpr auto parse(fmt::format_parse_context& ctx) { return ctx.begin(); }
  template <class Context>
  auto format(delfs::Real x, Context& ctx) const {
    return fmt::format_to(ctx.out(), "{:.17g}", x.value);
  }
};
