// SPDX-License-Identifier: GPL-3.0-or-later
// The "read" record of NAME.lfs.json: how the input was read (load.h's ReadOptions), as
// fields, so that `delfs report` reads the input again the same way (report_io.cpp).
#pragma once

#include <nlohmann/json.hpp>

#include "delfs/load.h"

namespace delfs {

inline nlohmann::ordered_json read_options_record(const ReadOptions& read) {
  return {{"merge_coplanar", read.merge_coplanar},
          {"weld_tolerance", read.stl_weld_tolerance},
          {"strict", read.strict},
          {"planarity_tolerance", read.planarity_tolerance}};
}

}  // namespace delfs
