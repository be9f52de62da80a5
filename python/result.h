// SPDX-License-Identifier: GPL-3.0-or-later
/// \file result.h
/// delfs.Result: the outcome of delfs.estimate, of a step run's finish() or snapshot(), as
/// numpy arrays (copies) and a meshio.Mesh.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/plc.h"
#include "delfs/run_plan.h"
#include "plc.h"

namespace delfs::python {

namespace py = pybind11;

/// The SizingFields that Result.sizing_at built, one per knob set (result.cpp).
struct SizingFields;

struct PyResult {
  int dimension = 2;
  std::shared_ptr<const Plc2> plc2;
  std::shared_ptr<const Plc3> plc3;
  std::shared_ptr<const Estimate2dResult> r2;
  std::shared_ptr<const Estimate3dResult> r3;
  std::vector<double> spacing, sizing;
  /// How the result was computed and what write() writes by default: the run's plan, its
  /// PLC pointers cleared (`input` is the PLC's file, "" for arrays; `name` its stem).
  RunPlan plan;
  /// The run's figures recorded in NAME.lfs.json (seconds of reading); no PLC, no result.
  RunManifest run;
  /// 3D: the result kept its per-step snapshots (request_output_data, outputs.h).
  bool kept_snapshots = false;
  /// A snapshot of a step run not finished yet: partial whatever its status.
  bool unfinished = false;
  /// Result.sizing_at's fields, made by set(); shared by the copies of one result.
  std::shared_ptr<SizingFields> fields;

  PyResult() = default;
  PyResult(const PyPlc2& plc, const RunPlan& p) : dimension(2), plc2(plc.plc), plan(p) { run.dimension = 2; }
  PyResult(const PyPlc3& plc, const RunPlan& p) : dimension(3), plc3(plc.plc), plan(p) { run.dimension = 3; }

  /// Takes the library's result and derives the per-vertex spacing and sizing (sizing.h)
  /// with the plan's gradation. Needs no GIL: call it in the run's GIL-free stretch.
  void set(Estimate2dResult&& r);
  void set(Estimate3dResult&& r);

  RunStatus status() const { return dimension == 2 ? r2->status : r3->status; }
  const std::string& source() const { return dimension == 2 ? plc2->source : plc3->source; }
  int first_id() const { return dimension == 2 ? plc2->first_id : plc3->first_id; }
  std::size_t vertex_count() const { return dimension == 2 ? r2->vertices.size() : r3->vertices.size(); }
};

}  // namespace delfs::python
