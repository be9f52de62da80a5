// SPDX-License-Identifier: GPL-3.0-or-later
/// \file json_stream.h
/// Private: a JSON object written field by field, byte for byte as nlohmann's dump(1) of
/// the whole object would write it, so that NAME.lfs.json's per-item arrays are written
/// record by record instead of first becoming one document in memory. Each value (and each
/// record of an array) is dumped by nlohmann and indented to its depth: dump(1) puts
/// every nested value on its own line with one space per level, so the text of a value at
/// depth d is its own dump(1) with d spaces after every newline.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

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
    begin_field(key);
    if (count == 0) {
      out_ += "[]";
      return;
    }
    out_ += '[';
    for (std::size_t i = 0; i < count; ++i) {
      out_ += i == 0 ? "\n  " : ",\n  ";
      indented(nlohmann::ordered_json(record(i)).dump(1), 2);
    }
    out_ += "\n ]";
  }
  /// Closes the object ("}" on a line of its own, or "{}" when it has no field).
  void close() { out_ += fields_ == 0 ? "}" : "\n}"; }

 private:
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
