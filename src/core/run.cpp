// SPDX-License-Identifier: GPL-3.0-or-later
// What 2D and 3D runs share (run.h).
#include "delfs/run.h"

namespace delfs {

const char* run_status_name(RunStatus status) {
  switch (status) {
    case RunStatus::kComplete: return "complete";
    case RunStatus::kVertexBudget: return "vertex-budget";
    case RunStatus::kTimeBudget: return "time-budget";
    case RunStatus::kPrecisionLimit: return "precision-limit";
    case RunStatus::kCancelled: return "cancelled";
  }
  return "unknown";
}

}  // namespace delfs
