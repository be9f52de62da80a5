// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.Plc2, delfs.Plc3 and delfs.read (plc.h): arrays or a file in, a validated PLC out.
#include "plc.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <variant>

#include "bindings.h"
#include "convert.h"
#include "delfs/io.h"
#include "delfs/run_plan.h"
#include "delfs/validate.h"
#include "errors.h"
#include "options.h"

namespace delfs::python {

namespace {

/// A point id given from Python (0-based), with the reader's sentence when it cannot be one.
PointId point_id(std::int64_t v, const char* record, std::size_t index, std::size_t points) {
  if (v < 0 || v >= static_cast<std::int64_t>(points)) raise_point_reference_error(record, index, v, points);
  return PointId{static_cast<std::uint32_t>(v)};
}

std::vector<Segment> segments_from(const Int2d& segments, std::size_t points) {
  expect_columns(segments, 2, "segments");
  std::vector<Segment> out;
  auto s = segments.unchecked<2>();
  for (py::ssize_t i = 0; i < s.shape(0); ++i) {
    Segment seg;
    seg.a = point_id(s(i, 0), "segment", static_cast<std::size_t>(i), points);
    seg.b = point_id(s(i, 1), "segment", static_cast<std::size_t>(i), points);
    out.push_back(seg);
  }
  return out;
}

PyPlc2 make_plc2(const Float2d& points, const std::optional<Int2d>& segments,
                 const std::optional<Float2d>& holes) {
  expect_columns(points, 2, "points");
  auto plc = std::make_shared<Plc2>();
  auto p = points.unchecked<2>();
  for (py::ssize_t i = 0; i < p.shape(0); ++i) plc->points.push_back({p(i, 0), p(i, 1)});
  if (segments) plc->segments = segments_from(*segments, plc->points.size());
  if (holes) {
    expect_columns(*holes, 2, "holes");
    auto h = holes->unchecked<2>();
    for (py::ssize_t i = 0; i < h.shape(0); ++i) plc->holes.push_back({h(i, 0), h(i, 1)});
  }
  if (auto e = validate(*plc)) raise_input_error(*e);
  return {plc, {}, RunPlan{}.read};
}

/// One polygon from a sequence of point ids.
Polygon3 polygon_from(const py::handle& seq, std::size_t face, std::size_t points) {
  Polygon3 poly;
  for (py::handle c : py::reinterpret_borrow<py::iterable>(seq)) {
    poly.corners.push_back(point_id(py::cast<std::int64_t>(c), "face", face, points));
  }
  return poly;
}

bool is_index(const py::handle& h) { return PyIndex_Check(h.ptr()) != 0; }

PyPlc3 make_plc3(const Float2d& points, const py::object& faces, const std::optional<Int2d>& segments) {
  expect_columns(points, 3, "points");
  auto plc = std::make_shared<Plc3>();
  auto p = points.unchecked<2>();
  for (py::ssize_t i = 0; i < p.shape(0); ++i) plc->points.push_back({p(i, 0), p(i, 1), p(i, 2)});
  if (segments) plc->segments = segments_from(*segments, plc->points.size());
  if (!faces.is_none()) {
    std::size_t f = 0;
    for (py::handle face : py::reinterpret_borrow<py::iterable>(faces)) {
      Face3 out;
      // A face is one polygon (a sequence of ids) or several (a sequence of sequences).
      py::list items;
      for (py::handle item : py::reinterpret_borrow<py::iterable>(face)) items.append(item);
      if (items.empty()) {
        out.polygons.push_back({});
      } else if (is_index(items[0])) {
        out.polygons.push_back(polygon_from(items, f, plc->points.size()));
      } else {
        for (py::handle poly : items) out.polygons.push_back(polygon_from(poly, f, plc->points.size()));
      }
      plc->faces.push_back(std::move(out));
      ++f;
    }
  }
  build_topology(*plc);
  if (auto e = validate(*plc)) raise_input_error(*e);
  return {plc, {}, RunPlan{}.read};
}

py::list faces_list(const Plc3& plc) {
  py::list faces;
  for (const Face3& f : plc.faces) {
    py::list polys;
    for (const Polygon3& poly : f.polygons) {
      py::list corners;
      for (PointId c : poly.corners) corners.append(c.value);
      polys.append(corners);
    }
    faces.append(polys);
  }
  return faces;
}

template <class Plc>
std::string repr(const char* type, const Plc& plc, const std::string& rest) {
  return std::string("<delfs.") + type + " " + (plc.source.empty() ? std::string("(arrays)") : plc.source) +
         ": " + std::to_string(plc.points.size()) + " points, " + std::to_string(plc.segments.size()) +
         " segments" + rest + ">";
}

/// Reads and validates through the library's front door (load.h), as `delfs estimate`
/// does; a PyPlc2 or PyPlc3. Raises delfs.InputError.
py::object read_plc(const std::string& path, const ReadOptions& options) {
  AnyPlc any = take(load_plc(path, options));
  if (Plc2* plc2 = std::get_if<Plc2>(&any)) {
    auto plc = std::make_shared<const Plc2>(std::move(*plc2));
    return py::cast(PyPlc2{plc, warning_sentences(plc->warnings, plc->source), options});
  }
  auto plc = std::make_shared<const Plc3>(std::move(std::get<Plc3>(any)));
  return py::cast(PyPlc3{plc, warning_sentences(plc->warnings, plc->source), options});
}

}  // namespace

std::vector<std::string> warning_sentences(const std::vector<InputWarning>& warnings,
                                           const std::string& source) {
  std::vector<std::string> out;
  for (const InputWarning& w : warnings) out.push_back(format_warning(w, source));
  return out;
}

bool same_point(const Point2& p, const Point2& q) { return p.x == q.x && p.y == q.y; }
bool same_point(const Point3& p, const Point3& q) { return p.x == q.x && p.y == q.y && p.z == q.z; }

void bind_plc(py::module_& m) {
  py::class_<PyPlc2>(m, "Plc2",
                     "A valid 2D PLC: points (n, 2) and segments (m, 2) of 0-based point ids.")
      .def(py::init(&make_plc2), py::arg("points"), py::arg("segments") = py::none(),
           py::arg("holes") = py::none(),
           "Build from arrays and validate (raises delfs.InputError with the reader's sentence).")
      .def_property_readonly("dimension", [](const PyPlc2&) { return 2; })
      .def_property_readonly("points", [](const PyPlc2& p) { return points_2d(p.plc->points); })
      .def_property_readonly("segments", [](const PyPlc2& p) { return segments_array(p.plc->segments); })
      .def_property_readonly("segment_markers", [](const PyPlc2& p) {
        std::vector<std::int32_t> m;
        for (const Segment& s : p.plc->segments) m.push_back(s.marker);
        return array_1d(m);
      })
      .def_property_readonly("holes", [](const PyPlc2& p) { return points_2d(p.plc->holes); })
      .def_property_readonly("source", [](const PyPlc2& p) { return p.plc->source; })
      .def_property_readonly("first_id", [](const PyPlc2& p) { return p.plc->first_id; })
      .def_property_readonly("warnings", [](const PyPlc2& p) { return p.warnings; })
      .def("__repr__", [](const PyPlc2& p) { return repr("Plc2", *p.plc, ""); });

  py::class_<PyPlc3>(m, "Plc3",
                     "A valid 3D PLC: points (n, 3), faces (each a list of polygons of 0-based "
                     "point ids), segments (m, 2): the faces' edges, then free segments.")
      .def(py::init(&make_plc3), py::arg("points"), py::arg("faces"), py::arg("segments") = py::none(),
           "Build from arrays and validate. faces: an (f, k) integer array (one polygon per "
           "face) or a list whose items are one polygon (a list of ids) or several (a list of "
           "lists). segments: free segments (m, 2), optional.")
      .def_property_readonly("dimension", [](const PyPlc3&) { return 3; })
      .def_property_readonly("points", [](const PyPlc3& p) { return points_3d(p.plc->points); })
      .def_property_readonly("segments", [](const PyPlc3& p) { return segments_array(p.plc->segments); })
      .def_property_readonly("faces", [](const PyPlc3& p) { return faces_list(*p.plc); })
      .def_property_readonly("source", [](const PyPlc3& p) { return p.plc->source; })
      .def_property_readonly("first_id", [](const PyPlc3& p) { return p.plc->first_id; })
      .def_property_readonly("warnings", [](const PyPlc3& p) { return p.warnings; })
      .def("__repr__", [](const PyPlc3& p) {
        return repr("Plc3", *p.plc, ", " + std::to_string(p.plc->faces.size()) + " faces");
      });

  // The reading options of the plan's table (options.h); the signature is in the doc.
  const OptionFilter reading{{PlanOption::Group::kRead}, 0};
  py::options signatures;
  signatures.disable_function_signatures();
  m.def(
      "read",
      [reading](const std::filesystem::path& path, const py::kwargs& options) {
        RunPlan plan;
        set_keyword_options(plan, options, "read()", reading);
        return read_plc(path.string(), plan.read);
      },
      py::arg("path"),
      keyword_doc("read(path, *", reading,
                  "Read and validate a PLC file (2D Triangle .poly/.node; 3D TetGen .poly/.smesh, "
                  "OFF, STL) as `delfs estimate` does; returns a Plc2 or Plc3, raises "
                  "delfs.InputError.")
          .c_str());
}

}  // namespace delfs::python
