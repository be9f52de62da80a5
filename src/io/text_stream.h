// SPDX-License-Identifier: GPL-3.0-or-later
/// \file text_stream.h
/// Private: text formatted with fmt straight into an OutputStream (output_stream.h). The
/// text collects in a fmt::memory_buffer handed to the stream in pieces of about 1 MiB,
/// which the stream passes on to its sink without another copy; so a writer formats a
/// file of any size with a buffer of constant size.
#pragma once

#include <fmt/format.h>

#include <charconv>
#include <concepts>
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

/// Writes x at `first` as {:.17g} formats it, returning the end (at most 25 characters):
/// std::to_chars in the general format with 17 digits is printf's %.17g, which fmt's
/// {:.17g} also follows (tests/write_test.cpp compares them on millions of values), and
/// costs a fraction of fmt's formatting at a precision.
inline char* write_real(char* first, double x) {
  return std::to_chars(first, first + 32, x, std::chars_format::general, 17).ptr;
}

/// One line of numbers, formatted in place and handed to a TextStream whole: the per-line
/// text of the large files (NAME.1.node, .ele, .edge, .face), without a call into the
/// stream's buffer for every number. Holds up to 200 characters (a dozen numbers).
class Line {
 public:
  template <std::integral I>
  Line& put(I n) {
    end_ = std::to_chars(end_, buf_ + sizeof buf_, n).ptr;
    return *this;
  }
  Line& put(Real x) {
    end_ = write_real(end_, x.value);
    return *this;
  }
  Line& put(char c) {
    *end_++ = c;
    return *this;
  }
  std::string_view text() const { return {buf_, static_cast<std::size_t>(end_ - buf_)}; }

 private:
  char buf_[256];
  char* end_ = buf_;
};

class TextStream {
 public:
  explicit TextStream(OutputStream& out) : out_(out) {}
  // A stop (OutputStopped) that comes in this last flush is the stream's failure, which
  // its owner reads at the end: a destructor must not throw.
  ~TextStream() {
    try {
      flush();
    } catch (const OutputStopped&) {
    }
  }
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
  /// A number, without fmt's parsing of a format: an integer in decimal, a Real as
  /// {:.17g} (write_real). For the large files' per-line text.
  template <std::integral I>
  TextStream& put(I n) {
    char digits[24];
    buffer_.append(digits, std::to_chars(digits, digits + sizeof digits, n).ptr);
    flush_when_full();
    return *this;
  }
  TextStream& put(Real x) {
    char digits[32];
    buffer_.append(digits, write_real(digits, x.value));
    flush_when_full();
    return *this;
  }
  TextStream& put(char c) { return *this += c; }
  TextStream& put(const Line& line) { return *this += line.text(); }
  TextStream& put(std::string_view text) { return *this += text; }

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
    char digits[32];
    const char* end = delfs::write_real(digits, x.value);
    return std::copy(static_cast<const char*>(digits), end, ctx.out());
  }
};
