// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.report: the thinnest spots of a result and the features that make them thin
// (report.h).
#include <pybind11/stl.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bindings.h"
#include "delfs/report.h"
#include "result.h"

namespace delfs::python {

namespace {

/// The spots as `delfs report` writes them in NAME.report.json (thin_report_json): one
/// shape for the command line, the JSON and Python.
py::list report_result(const py::object& plc_obj, const PyResult& r, std::size_t top,
                       ThinRanking ranking) {
  ThinReport report;
  report.dimension = r.dimension;
  report.ranking = ranking;
  ThinOptions options;
  options.ranking = ranking;
  if (r.dimension == 2) {
    const PyPlc2& plc = plc_obj.cast<const PyPlc2&>();
    expect_same_plc(*plc.plc, *r.plc2);
    report.first_id = plc.plc->first_id;
    report.items = std::min(r.r2->nearest_distance.size(), plc.plc->points.size());
    options.complete = r.r2->status == RunStatus::kComplete && !r.unfinished;
    py::gil_scoped_release nogil;
    report.spots = find_thin_spots_2d(*plc.plc, r.r2->nearest_distance, top, options);
  } else {
    const PyPlc3& plc = plc_obj.cast<const PyPlc3&>();
    expect_same_plc(*plc.plc, *r.plc3);
    report.first_id = plc.plc->first_id;
    report.items = r.r3->subsegments.size();
    options.complete = r.r3->status == RunStatus::kComplete && !r.unfinished;
    py::gil_scoped_release nogil;
    report.spots = find_thin_spots_3d(*plc.plc, thin_items_3d(*r.r3), top, options);
  }
  report.input = r.plan.input;
  const py::object parsed = py::module_::import("json").attr("loads")(thin_report_json(report));
  return parsed["spots"].cast<py::list>();
}

}  // namespace

void bind_report(py::module_& m) {
  m.def(
      "report",
      [](const py::object& plc, const PyResult& result, std::size_t top, const std::string& by) {
        if (top == 0) throw py::value_error("top must be positive");
        if (by != "lfs" && by != "estimate") {
          throw py::value_error("by must be one of lfs, estimate, not '" + by + "'.");
        }
        return report_result(plc, result, top, by == "lfs" ? ThinRanking::kLfs : ThinRanking::kEstimate);
      },
      // 10 and "lfs" as `delfs report --top --by` (the command line's defaults).
      py::arg("plc"), py::arg("result"), py::arg("top") = 10, py::arg("by") = "lfs",
      "The top thinnest spots, thinnest first, as the \"spots\" of NAME.report.json (delfs report): "
      "by=\"lfs\" ranks walls and gaps by lfs, grouped (rank, location, estimate, lfs, between, "
      "width, extent, sentence, ...); by=\"estimate\" ranks the smallest estimates, fs_1-driven "
      "spots last (with fs_1 in 3D).");
}

}  // namespace delfs::python
