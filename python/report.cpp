// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.report: the thinnest spots of a result and the features that make them thin
// (report.h).
#include <pybind11/stl.h>

#include <cstdint>
#include <vector>

#include "bindings.h"
#include "delfs/report.h"
#include "result.h"

namespace delfs::python {

namespace {

py::dict feature_dict(const FeatureRef& f, int first_id) {
  py::dict d;
  d["kind"] = f.kind == FeatureRef::Kind::kPoint ? "point" : f.kind == FeatureRef::Kind::kSegment ? "segment" : "face";
  d["id"] = static_cast<std::int64_t>(f.id) + first_id;
  return d;
}

py::dict oracle_dict(const OracleValue& v, int first_id) {
  py::dict d;
  d["value"] = v.value;
  d["first"] = feature_dict(v.first, first_id);
  d["second"] = feature_dict(v.second, first_id);
  d["where"] = py::make_tuple(v.where.x, v.where.y, v.where.z);
  return d;
}

py::list report_result(const py::object& plc_obj, const PyResult& r, std::size_t top) {
  std::vector<ThinSpot> spots;
  int first_id = 0;
  if (r.dimension == 2) {
    const PyPlc2& plc = plc_obj.cast<const PyPlc2&>();
    expect_same_plc(*plc.plc, *r.plc2);
    first_id = plc.plc->first_id;
    py::gil_scoped_release nogil;
    spots = find_thin_spots_2d(*plc.plc, r.r2->nearest_distance, top);
  } else {
    const PyPlc3& plc = plc_obj.cast<const PyPlc3&>();
    expect_same_plc(*plc.plc, *r.plc3);
    first_id = plc.plc->first_id;
    py::gil_scoped_release nogil;
    spots = find_thin_spots_3d(*plc.plc, thin_items_3d(*r.r3), top);
  }
  py::list out;
  std::size_t rank = 1;
  for (const ThinSpot& s : spots) {
    py::dict d;
    d["rank"] = rank++;
    d["item"] = s.item;
    d["location"] = r.dimension == 2 ? py::make_tuple(s.location.x, s.location.y)
                                     : py::make_tuple(s.location.x, s.location.y, s.location.z);
    d["estimate"] = s.estimate;
    d["measure"] = s.measure == ThinMeasure::kLfs ? "lfs" : "fs_1";
    d["feature_size"] = s.measure == ThinMeasure::kLfs ? s.reason.value : s.fs_1.value;
    d["lfs"] = oracle_dict(s.reason, first_id);
    if (r.dimension == 3) {
      d["fs_1"] = oracle_dict(s.fs_1, first_id);
      d["segment"] = static_cast<std::int64_t>(s.segment.value) + first_id;
      d["end_segment"] = s.end_segment;
    }
    d["merged"] = s.merged;
    d["sentence"] = thin_spot_sentence(s, r.dimension, first_id);
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_report(py::module_& m) {
  m.def(
      "report",
      [](const py::object& plc, const PyResult& result, std::size_t top) {
        if (top == 0) throw py::value_error("top must be positive");
        return report_result(plc, result, top);
      },
      // 10 as `delfs report --top` (the command line's own default; no library struct has it).
      py::arg("plc"), py::arg("result"), py::arg("top") = 10,
      "The top thinnest spots (list of dicts, thinnest first) and the features that make them thin.");
}

}  // namespace delfs::python
