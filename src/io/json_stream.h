// SPDX-License-Identifier: GPL-3.0-or-later
/// \file json_stream.h
/// Private: a JSON object written field by field, byte for byte as nlohmann's dump(1) of
/// the whole object would write it, so that NAME.lfs.json's per-item arrays are written
/// record by record instead of first becoming one document in memory. Each value (and each
/// record of an array) is dumped by nlohmann and indented to its depth: dump(1) puts
/// every nested value on its own line with one space per level, so the text of a value at
/// depth d is its own dump(1) with d spaces after every newline.
#pragma once

#include <charconv>
#include <cmath>
#include <cstring>
#include <concepts>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <type_traits>

#include "io/text_stream.h"

namespace delfs {

class JsonObjectStream {
 public:
  /// Opens the object ("{").
  explicit JsonObjectStream(TextStream& out) : out_(out) { out_ += '{'; }

  /// A field whose value is written whole.
  void field(std::string_view key, const nlohmann::ordered_json& value) {
    begin_field(key);
    indented(value.dump(1), 1);
  }
  /// A field holding an array of `count` records; record(i) gives the i-th one.
  template <class Record>
  void array_field(std::string_view key, std::size_t count, Record&& record) {
    records(key, count, [&](std::size_t i) {
      indented(nlohmann::ordered_json(record(i)).dump(1), 2);
    });
  }
  /// A field holding an array of `count` flat records (numbers, booleans and nulls only):
  /// record(i, rec) calls rec.field(key, value) for the i-th record's fields in order. The
  /// bytes are array_field's with the same records, without building them as JSON values
  /// (a tenth of the time on the large arrays).
  template <class Record>
  void flat_array_field(std::string_view key, std::size_t count, Record&& record) {
    FlatRecord rec(out_);
    records(key, count, [&](std::size_t i) {
      rec.append("{");
      rec.fields = 0;
      record(i, rec);
      rec.append(rec.fields == 0 ? "}" : "\n  }");
      rec.flush();
    });
  }

  /// One record of flat_array_field, at depth 2: its fields at depth 3, as dump(1) writes
  /// them (numbers as nlohmann's serializer writes them: integers in decimal, doubles by
  /// its to_chars, not finite ones as null). The record's text collects in a buffer of its
  /// own and goes to the stream whole.
  struct FlatRecord {
    explicit FlatRecord(TextStream& stream) : out(stream) {}
    FlatRecord(const FlatRecord&) = delete;
    FlatRecord& operator=(const FlatRecord&) = delete;
    TextStream& out;
    std::size_t fields = 0;
    char text[512];
    char* end = text;
    void append(std::string_view t) {
      if (t.size() > static_cast<std::size_t>(text + sizeof text - end)) flush();
      if (t.size() > sizeof text) {
        out += t;
        return;
      }
      std::memcpy(end, t.data(), t.size());
      end += t.size();
    }
    void flush() {
      out += std::string_view(text, static_cast<std::size_t>(end - text));
      end = text;
    }
    void key(std::string_view k) {
      append(fields++ == 0 ? "\n   \"" : ",\n   \"");
      append(k);
      append("\": ");
    }
    template <std::integral I>
    void field(std::string_view k, I value) {
      key(k);
      if constexpr (std::is_same_v<I, bool>) {
        append(value ? "true" : "false");
      } else {
        char digits[24];
        append({digits, static_cast<std::size_t>(
                            std::to_chars(digits, digits + sizeof digits, value).ptr - digits)});
      }
    }
    void field(std::string_view k, double value) {
      key(k);
      if (!std::isfinite(value)) {
        append("null");
        return;
      }
      char digits[64];
      append({digits, static_cast<std::size_t>(
                          nlohmann::detail::to_chars(digits, digits + 64, value) - digits)});
    }
    void field(std::string_view k, std::nullptr_t) {
      key(k);
      append("null");
    }
  };

  /// Closes the object ("}" on a line of its own, or "{}" when it has no field).
  void close() { out_ += fields_ == 0 ? "}" : "\n}"; }

 private:
  /// An array field of `count` records at depth 2, write(i) writing the i-th.
  template <class Write>
  void records(std::string_view key, std::size_t count, Write&& write) {
    begin_field(key);
    if (count == 0) {
      out_ += "[]";
      return;
    }
    out_ += '[';
    for (std::size_t i = 0; i < count; ++i) {
      out_ += i == 0 ? "\n  " : ",\n  ";
      write(i);
    }
    out_ += "\n ]";
  }
  void begin_field(std::string_view key) {
    out_ += fields_++ == 0 ? "\n " : ",\n ";
    out_ += nlohmann::ordered_json(std::string(key)).dump();
    out_ += ": ";
  }
  void indented(const std::string& text, int depth) {
    const std::string_view spaces =
        std::string_view("  ").substr(0, static_cast<std::size_t>(depth));
    std::size_t from = 0;
    for (std::size_t nl = text.find('\n'); nl != std::string::npos; nl = text.find('\n', from)) {
      out_ += std::string_view(text).substr(from, nl + 1 - from);
      out_ += spaces;
      from = nl + 1;
    }
    out_ += std::string_view(text).substr(from);
  }

  TextStream& out_;
  std::size_t fields_ = 0;
};

/// NAME.lfs.json's "plan" (RunInfo::plan_json): the plan's JSON text as a value; text that
/// is not JSON is kept as a string, so that the file stays JSON.
inline nlohmann::ordered_json plan_record(const std::string& plan_json) {
  nlohmann::ordered_json plan = nlohmann::ordered_json::parse(plan_json, nullptr, false);
  if (plan.is_discarded()) return plan_json;
  return plan;
}

}  // namespace delfs
