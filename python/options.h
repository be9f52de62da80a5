// SPDX-License-Identifier: GPL-3.0-or-later
/// \file options.h
/// The options of a run as Python names them. Their defaults are the command line's, taken
/// from delfs::RunPlan (run_plan.h), so that a changed C++ default changes Python's.
#pragma once

#include <pybind11/pybind11.h>

#include <cstddef>
#include <string>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/run_plan.h"

namespace delfs::python {

namespace py = pybind11;

/// The command line's defaults.
inline const RunPlan& defaults() {
  static const RunPlan plan;
  return plan;
}

/// "lfs" (Algorithm 3) or "ruppert" (Algorithm 1).
inline const char* algorithm_name(Algorithm2d a) { return a == Algorithm2d::kRuppert ? "ruppert" : "lfs"; }
inline Algorithm2d parse_algorithm(const std::string& name) {
  if (name == "lfs") return Algorithm2d::kLfs;
  if (name == "ruppert") return Algorithm2d::kRuppert;
  throw py::value_error("algorithm must be 'lfs' (Algorithm 3) or 'ruppert' (Algorithm 1)");
}

/// "fourths" (the paper's proof) or "halves".
inline const char* step2a_name(Step2aSplit s) { return s == Step2aSplit::kHalves ? "halves" : "fourths"; }
inline Step2aSplit parse_step2a(const std::string& name) {
  if (name == "fourths") return Step2aSplit::kFourths;
  if (name == "halves") return Step2aSplit::kHalves;
  throw py::value_error("step2a must be 'fourths' (the paper's proof) or 'halves'");
}

/// How a result was computed: the refinement options (for write() and its JSON record,
/// and for the Result's attributes).
struct RunOptions {
  Algorithm2d algorithm = defaults().algorithm;
  bool force = defaults().force;
  Step2aSplit step2a = defaults().step2a;
  std::size_t max_vertices = defaults().max_vertices;
  double time_limit = defaults().time_limit_seconds;
  double gradation = defaults().outputs.gradation;
  bool snapshots = false;  ///< 3D: the result kept its per-step snapshots
};

/// The checks every run makes on its options (ValueError, TypeError).
void check_run_options(const RunOptions& o, const py::object& progress);

}  // namespace delfs::python
