// SPDX-License-Identifier: GPL-3.0-or-later
// The "read" record of NAME.lfs.json: how the input was read (load.h's ReadOptions), as
// fields, so that `delfs report` reads the input again the same way (report_io.cpp); and
// its "warnings": what the reader accepted and did.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "delfs/load.h"
#include "delfs/plc.h"

namespace delfs {

inline nlohmann::ordered_json read_options_record(const ReadOptions& read) {
  return {{"merge_coplanar", read.merge_coplanar},
          {"weld_tolerance", read.stl_weld_tolerance},
          {"strict", read.strict},
          {"planarity_tolerance", read.planarity_tolerance}};
}

/// What the reader accepted and did (docs/formats.md, "What delfs accepts that Triangle and TetGen
/// accept"), as printed on stderr: {file, line, message} each; an empty array when nothing.
inline nlohmann::ordered_json warnings_record(const std::vector<InputWarning>& warnings,
                                              const std::string& source) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const InputWarning& w : warnings) {
    out.push_back({{"file", w.file.empty() ? source : w.file}, {"line", w.line}, {"message", w.message}});
  }
  return out;
}

}  // namespace delfs
