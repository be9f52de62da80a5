// SPDX-License-Identifier: GPL-3.0-or-later
/// \file plc.h
/// delfs.Plc2, delfs.Plc3 and delfs.read: validated PLCs as Python sees them.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "delfs/load.h"
#include "delfs/plc.h"

namespace delfs::python {

namespace py = pybind11;

/// A validated PLC as Python sees it. `warnings` are the reader's sentences (what it
/// accepted as Triangle and TetGen do, and did: README, "What delfs accepts that Triangle
/// and TetGen accept"); empty for PLCs built from arrays. Results and step runs share the
/// PLC (the library references it), so it lives as long as the last of them.
struct PyPlc2 {
  std::shared_ptr<const Plc2> plc;
  std::vector<std::string> warnings;
};
struct PyPlc3 {
  std::shared_ptr<const Plc3> plc;
  std::vector<std::string> warnings;
  /// How the file was read (recorded in the command line of NAME.lfs.json).
  bool merge_coplanar = false;
  double weld_tolerance = 0;
};

/// The read options of delfs.read and delfs.estimate (a path): the command line's
/// (RunPlan's) with these set. ValueError for a negative tolerance.
ReadOptions read_options(bool merge_coplanar, double weld_tolerance, std::size_t max_records,
                         bool strict, double planarity_tolerance);

/// Reads and validates through the library's front door (load.h), as `delfs estimate`
/// does; a PyPlc2 or PyPlc3. Raises delfs.InputError.
py::object read_plc(const std::string& path, const ReadOptions& options);

bool same_point(const Point2& p, const Point2& q);
bool same_point(const Point3& p, const Point3& q);

/// The PLC a result was computed from must be the one passed (same points, same order):
/// ValueError otherwise.
template <class Plc>
void expect_same_plc(const Plc& given, const Plc& used) {
  bool same = given.points.size() == used.points.size() && given.segments.size() == used.segments.size();
  for (std::size_t i = 0; same && i < given.points.size(); ++i) same = same_point(given.points[i], used.points[i]);
  if (!same) throw py::value_error("the result was not computed from this PLC");
}

}  // namespace delfs::python
