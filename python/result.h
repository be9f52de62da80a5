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
#include "options.h"
#include "plc.h"

namespace delfs::python {

namespace py = pybind11;

struct PyResult {
  int dimension = 2;
  std::shared_ptr<const Plc2> plc2;
  std::shared_ptr<const Plc3> plc3;
  bool merge_coplanar = false;
  double weld_tolerance = 0;
  std::shared_ptr<const Estimate2dResult> r2;
  std::shared_ptr<const Estimate3dResult> r3;
  std::vector<double> spacing, sizing;
  RunOptions options;
  /// A snapshot of a step run not finished yet: partial whatever its status.
  bool unfinished = false;

  PyResult() = default;
  PyResult(const PyPlc2& plc, const RunOptions& o) : dimension(2), plc2(plc.plc), options(o) {}
  PyResult(const PyPlc3& plc, const RunOptions& o)
      : dimension(3), plc3(plc.plc), merge_coplanar(plc.merge_coplanar),
        weld_tolerance(plc.weld_tolerance), options(o) {}

  /// Takes the library's result and derives the per-vertex spacing and sizing (sizing.h).
  /// Needs no GIL: call it in the run's GIL-free stretch.
  void set(Estimate2dResult&& r);
  void set(Estimate3dResult&& r);

  RunStatus status() const { return dimension == 2 ? r2->status : r3->status; }
  const std::string& source() const { return dimension == 2 ? plc2->source : plc3->source; }
  int first_id() const { return dimension == 2 ? plc2->first_id : plc3->first_id; }
  std::size_t vertex_count() const { return dimension == 2 ? r2->vertices.size() : r3->vertices.size(); }
};

}  // namespace delfs::python
