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
/// accepted as Triangle and TetGen do, and did: docs/formats.md, "What delfs accepts that Triangle
/// and TetGen accept"); empty for PLCs built from arrays. Results and step runs share the
/// PLC (the library references it), so it lives as long as the last of them.
/// `read`: how the file was read (a run on the PLC records it in NAME.lfs.json); the
/// defaults for a PLC built from arrays.
struct PyPlc2 {
  std::shared_ptr<const Plc2> plc;
  std::vector<std::string> warnings;
  ReadOptions read;
};
struct PyPlc3 {
  std::shared_ptr<const Plc3> plc;
  std::vector<std::string> warnings;
  ReadOptions read;
};

/// The reader's warnings about a PLC as sentences ("FILE:LINE: ...", as the command line
/// prints them).
std::vector<std::string> warning_sentences(const std::vector<InputWarning>& warnings,
                                           const std::string& source);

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
