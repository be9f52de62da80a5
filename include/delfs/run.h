// SPDX-License-Identifier: GPL-3.0-or-later
/// \file run.h
/// What 2D and 3D runs share: why a run stopped, the progress reports of long runs, and
/// the record of one step (`Estimate2dResult::steps`, `Estimate3dResult::steps`).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace delfs {

/// Why a run stopped.
enum class RunStatus {
  kComplete,         ///< the queue emptied: the theorems hold
  kVertexBudget,     ///< --max-vertices reached; the result is partial
  kTimeBudget,       ///< --time-limit reached; the result is partial
  kPrecisionLimit,   ///< a midpoint rounded onto an existing vertex (features near 1e-16 relative)
  kCancelled,        ///< the caller's cancel flag was set (Ctrl-C); the result is partial
};
/// Its short stable name: "complete", "vertex-budget", "time-budget", "precision-limit",
/// "cancelled" (the JSON's "status", messages).
const char* run_status_name(RunStatus status);

/// Reported to the caller during long runs (the core never prints).
struct Progress {
  const char* step = "";          ///< e.g. "refine"
  std::size_t vertices = 0;       ///< vertices in the mesh now
  std::size_t queued = 0;         ///< entries waiting in the queue
  double seconds = 0;             ///< since the step started
};

/// One step of a run, in the order run: Step 0 (the Delaunay triangulation of the input
/// points) and then the refinement steps: "refine" in 2D, "1a", "1b", "2a", "2b" in 3D.
struct StepRecord {
  std::string step;          ///< "0", "refine" (2D); "0", "1a", "1b", "2a", "2b" (3D)
  std::size_t vertices = 0;  ///< vertices [0, vertices) of the final list existed after it
  double seconds = 0;        ///< time the step took
  std::size_t inserted = 0;  ///< vertices the step inserted
};

/// The time all the steps of a run took (StepRecord or StepSnapshot).
template <class Step>
double total_seconds(const std::vector<Step>& steps) {
  double seconds = 0;
  for (const StepRecord& s : steps) seconds += s.seconds;
  return seconds;
}

/// The time step `name` took, 0 if it has not run.
template <class Step>
double step_seconds(const std::vector<Step>& steps, const std::string& name) {
  for (const StepRecord& s : steps) {
    if (s.step == name) return s.seconds;
  }
  return 0;
}

}  // namespace delfs
