// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.check: a result's estimates against lfs (and fs_1 in 3D) recomputed by brute force
// (check.h), and the theorem bounds.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "delfs/check.h"
#include "result.h"

namespace delfs::python {

namespace {

py::dict bound_dict(const BoundCheck& b) {
  py::dict d;
  d["name"] = b.name;
  d["bound"] = b.bound;
  d["is_lower"] = b.is_lower;
  d["worst_ratio"] = b.worst_ratio;
  d["worst_item"] = b.worst_item;
  d["worst_estimate"] = b.worst_estimate;
  d["worst_reference"] = b.worst_reference;
  d["holds"] = b.holds;
  return d;
}

py::list bounds_list(const std::vector<BoundCheck>& bounds) {
  py::list out;
  for (const BoundCheck& b : bounds) out.append(bound_dict(b));
  return out;
}

/// The positions of a result's vertices (MeshVertex2 or MeshVertex3).
template <class Vertex>
auto positions(const std::vector<Vertex>& vertices) {
  std::vector<decltype(Vertex::p)> out;
  for (const Vertex& v : vertices) out.push_back(v.p);
  return out;
}

py::dict check_2d(const PyPlc2& plc, const PyResult& r) {
  expect_same_plc(*plc.plc, *r.plc2);
  const std::vector<Point2> vertices = positions(r.r2->vertices);
  const CheckReport2d report = without_gil([&] { return delfs::check_2d(*plc.plc, vertices); });
  py::dict out;
  out["dimension"] = 2;
  out["estimates"] = array_1d(report.estimates);
  out["lfs"] = array_1d(report.lfs);
  out["bounds"] = bounds_list(report.bounds);
  out["all_hold"] = report.all_hold();
  return out;
}

py::dict check_3d(const PyPlc3& plc, const PyResult& r) {
  expect_same_plc(*plc.plc, *r.plc3);
  const std::vector<Point3> vertices = positions(r.r3->vertices);
  std::vector<CheckedSubsegment3> subs;
  for (const Subsegment3& s : r.r3->subsegments) {
    CheckedSubsegment3 c;
    c.a = s.a;
    c.b = s.b;
    c.segment = s.segment;
    // An end segment has an input point as an end (Definition 3), as thin_items_3d says.
    c.end_segment = s.a < r.r3->input_points || s.b < r.r3->input_points;
    subs.push_back(c);
  }
  const CheckReport3d report = without_gil([&] { return delfs::check_3d(*plc.plc, vertices, subs); });
  std::vector<double> length, fs1, lfs;
  std::vector<std::uint8_t> end;
  std::vector<std::uint32_t> segment;
  for (const CheckedSubsegment3& c : report.subsegments) {
    length.push_back(c.length);
    fs1.push_back(c.fs_1);
    lfs.push_back(c.lfs);
    end.push_back(c.end_segment ? 1 : 0);
    segment.push_back(c.segment.value);
  }
  py::dict out;
  out["dimension"] = 3;
  out["length"] = array_1d(length);
  out["fs_1"] = array_1d(fs1);
  out["lfs"] = array_1d(lfs);
  out["end_segment"] = py::module_::import("numpy").attr("asarray")(array_1d(end), "bool");
  out["segment"] = array_1d(segment);
  out["bounds"] = bounds_list(report.bounds);
  out["lower_holds"] = report.lower_holds;
  out["lower_worst_item"] = report.lower_worst_item;
  out["lower_worst_ratio"] = report.lower_worst_ratio;
  out["all_hold"] = report.all_hold();
  return out;
}

}  // namespace

void bind_check(py::module_& m) {
  m.def(
      "check",
      [](const py::object& plc, const PyResult& r) {
        return r.dimension == 2 ? check_2d(plc.cast<const PyPlc2&>(), r) : check_3d(plc.cast<const PyPlc3&>(), r);
      },
      py::arg("plc"), py::arg("result"),
      "Recompute lfs (and fs_1 in 3D) by brute force and check the theorem bounds; returns a dict.");
}

}  // namespace delfs::python
