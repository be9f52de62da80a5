// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.Result (result.h): a result's arrays and its meshio.Mesh.
#include "result.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "delfs/sizing.h"
#include "delfs/write.h"
#include "options.h"
#include "run.h"

namespace delfs::python {

void PyResult::set(Estimate2dResult&& r) {
  VertexSizing f = vertex_sizing_2d(r, size_options(plan.outputs));
  spacing = std::move(f.spacing);
  sizing = std::move(f.sizing);
  r2 = std::make_shared<const Estimate2dResult>(std::move(r));
}

void PyResult::set(Estimate3dResult&& r) {
  VertexSizing f = vertex_sizing_3d(r, size_options(plan.outputs));
  spacing = std::move(f.spacing);
  sizing = std::move(f.sizing);
  r3 = std::make_shared<const Estimate3dResult>(std::move(r));
}

namespace {

py::array_t<double> vertices_of(const PyResult& r) {
  if (r.dimension == 2) {
    const auto& v = r.r2->vertices;
    return points_array<2>(v.size(), [&](std::size_t i) { return v[i].p; });
  }
  const auto& v = r.r3->vertices;
  return points_array<3>(v.size(), [&](std::size_t i) { return v[i].p; });
}

std::vector<std::uint8_t> kinds_of(const PyResult& r) {
  std::vector<std::uint8_t> k;
  if (r.dimension == 2) {
    for (const auto& v : r.r2->vertices) k.push_back(static_cast<std::uint8_t>(v.kind));
  } else {
    for (const auto& v : r.r3->vertices) k.push_back(static_cast<std::uint8_t>(v.kind));
  }
  return k;
}

std::vector<std::uint32_t> features_of(const PyResult& r) {
  std::vector<std::uint32_t> f;
  if (r.dimension == 2) {
    for (const auto& v : r.r2->vertices) f.push_back(v.feature);
  } else {
    for (const auto& v : r.r3->vertices) f.push_back(v.feature);
  }
  return f;
}

py::array_t<std::uint32_t> face_triangles_of(const PyResult& r) {
  if (r.dimension == 2) return no_cells(3);
  const auto& t = r.r3->face_triangles;
  return array_2d<std::uint32_t>(t.size(), 3, [&](std::size_t i, std::size_t j) { return t[i].v[j]; });
}
py::array_t<std::uint32_t> face_triangle_faces_of(const PyResult& r) {
  std::vector<std::uint32_t> f;
  if (r.dimension == 3) {
    for (const FaceTriangle& t : r.r3->face_triangles) f.push_back(t.face.value);
  }
  return array_1d(f);
}

py::list steps_of(const PyResult& r) {
  py::list steps;
  auto add = [&](const StepRecord& s) { steps.append(py::make_tuple(s.step, s.vertices, s.seconds)); };
  if (r.dimension == 2) {
    for (const StepRecord& s : r.r2->steps) add(s);
  } else {
    for (const StepSnapshot& s : r.r3->steps) add(s);
  }
  return steps;
}

/// A meshio.Mesh with the points, cells, point data and cell data of NAME.vtu: its arrays
/// as the writer makes them (vtu_data_2d/3d), cell data split by cell block.
py::object to_meshio(const PyResult& r, bool tets) {
  py::module_ meshio = py::module_::import("meshio");
  const VertexSizing field{r.spacing, r.sizing};
  const VtuData d = r.dimension == 2 ? vtu_data_with_field_2d(*r.plc2, *r.r2, field)
                                     : vtu_data_with_field_3d(*r.plc3, *r.r3, field, tets);
  auto coordinate_of = [&d](std::size_t i, std::size_t j) { return coordinate(d.points[i], j); };
  py::array_t<double> points = array_2d<double>(d.points.size(), 3, coordinate_of);
  py::dict point_data;
  point_data["estimate"] = array_1d(d.estimate);
  point_data["sizing"] = array_1d(d.sizing);
  point_data["feature_kind"] = array_1d(d.feature_kind);
  point_data["feature_id"] = array_1d(d.feature_id);
  // Every cell block carries every cell data array: zeros and -1 where it does not apply.
  py::list cells, lengths, segment_ids, face_ids;
  std::size_t first = 0;
  for (const VtuCellBlock& block : d.blocks) {
    const std::size_t count = block.size();
    const char* type = block.type == VtkCellType::kLine       ? "line"
                       : block.type == VtkCellType::kTriangle ? "triangle"
                                                              : "tetra";
    auto corner = [&block](std::size_t c, std::size_t j) { return block.connectivity[c * block.corners + j]; };
    cells.append(py::make_tuple(type, array_2d<std::uint32_t>(count, block.corners, corner)));
    auto slice = [first, count](const auto& v) {
      return array_1d(std::vector(v.begin() + static_cast<std::ptrdiff_t>(first),
                                  v.begin() + static_cast<std::ptrdiff_t>(first + count)));
    };
    lengths.append(slice(d.subsegment_length));
    segment_ids.append(slice(d.segment_id));
    if (d.has_face_id) face_ids.append(slice(d.face_id));
    first += count;
  }
  py::dict cell_data;
  cell_data["subsegment_length"] = lengths;
  cell_data["segment_id"] = segment_ids;
  if (d.has_face_id) cell_data["face_id"] = face_ids;
  return meshio.attr("Mesh")(points, cells, py::arg("point_data") = point_data,
                             py::arg("cell_data") = cell_data);
}

}  // namespace

void bind_result(py::module_& m) {
  const OutputOptions out = RunPlan{}.outputs;
  py::class_<PyResult> result(m, "Result",
                              "The outcome of delfs.estimate, or of a step run's finish() or "
                              "snapshot() (arrays are copies).");
  result.def_property_readonly("dimension", [](const PyResult& r) { return r.dimension; })
      .def_property_readonly("plc", [](const PyResult& r) -> py::object {
        if (r.dimension == 2) return py::cast(PyPlc2{r.plc2, warning_sentences(r.plc2->warnings, r.plc2->source), r.plan.read});
        return py::cast(PyPlc3{r.plc3, warning_sentences(r.plc3->warnings, r.plc3->source), r.plan.read});
      })
      .def_property_readonly("status", [](const PyResult& r) { return std::string(run_status_name(r.status())); })
      .def_property_readonly("partial", [](const PyResult& r) {
        return r.unfinished || r.status() != RunStatus::kComplete;
      })
      .def_property_readonly("stop_message", [](const PyResult& r) {
        return r.dimension == 2 ? r.r2->stop_message : r.r3->stop_message;
      })
      .def_property_readonly("stopped_in_step", [](const PyResult& r) {
        return r.dimension == 2 ? r.r2->stopped_in_step : r.r3->stopped_in_step;
      })
      .def_property_readonly("algorithm", [](const PyResult& r) {
        const std::string name = r.dimension == 2 ? "algorithm" : "step2a";
        const std::string value = py::str(option_value(*find_plan_option(name), r.plan));
        return r.dimension == 2 ? value : "algorithm4-" + value;
      })
      .def_property_readonly("gradation", [](const PyResult& r) { return r.plan.outputs.gradation; })
      .def_property_readonly("options", [](const PyResult& r) { return option_values(r.plan); },
                             "The options of the run as delfs.estimate's keywords (a dict).")
      .def_property_readonly("input_points", [](const PyResult& r) {
        return r.dimension == 2 ? r.r2->input_points : r.r3->input_points;
      })
      .def_property_readonly("vertices", &vertices_of)
      .def_property_readonly("kinds", [](const PyResult& r) { return array_1d(kinds_of(r)); })
      .def_property_readonly("features", [](const PyResult& r) { return array_1d(features_of(r)); })
      .def_property_readonly("subsegments", [](const PyResult& r) {
        return r.dimension == 2 ? subsegment_ends(r.r2->subsegments) : subsegment_ends(r.r3->subsegments);
      })
      .def_property_readonly("subsegment_segments", [](const PyResult& r) {
        return r.dimension == 2 ? subsegment_segments(r.r2->subsegments) : subsegment_segments(r.r3->subsegments);
      })
      .def_property_readonly("face_triangles", &face_triangles_of)
      .def_property_readonly("face_triangle_faces", &face_triangle_faces_of)
      .def_property_readonly("triangles", [](const PyResult& r) {
        return r.dimension == 2 ? cells_array(r.r2->triangles) : no_cells(3);
      })
      .def_property_readonly("tetrahedra", [](const PyResult& r) {
        return r.dimension == 3 ? cells_array(r.r3->tetrahedra) : no_cells(4);
      })
      .def_property_readonly("estimates", [](const PyResult& r) {
        return array_1d(r.dimension == 2 ? r.r2->nearest_distance : r.r3->nearest_distance);
      })
      .def_property_readonly("nearest", [](const PyResult& r) {
        return array_1d(r.dimension == 2 ? r.r2->nearest : r.r3->nearest);
      })
      .def_property_readonly("spacing", [](const PyResult& r) { return array_1d(r.spacing); })
      .def_property_readonly("sizing", [](const PyResult& r) { return array_1d(r.sizing); })
      .def_property_readonly("steps", &steps_of)
      .def_property_readonly("unsafe_triangles", [](const PyResult& r) {
        return r.dimension == 3 ? r.r3->unsafe_triangles : std::size_t{0};
      })
      .def("to_meshio", &to_meshio, py::arg("tets") = out.tets,
           "A meshio.Mesh with the points, cells and data of NAME.vtu (tets: add the tetrahedra).")
      .def("__repr__", [](const PyResult& r) {
        return "<delfs.Result " + std::to_string(r.dimension) + "D " + run_status_name(r.status()) + ": " +
               std::to_string(r.vertex_count()) + " vertices>";
      });
  // write's options are the table's outputs (options.h), its signature in the doc.
  py::options signatures;
  signatures.disable_function_signatures();
  result.def("write", &write_result, py::arg("folder"), py::kw_only(), py::arg("name") = py::none(),
           keyword_doc("write(self, folder, *, name=None", {{PlanOption::Group::kOutput}, 0},
                       "Write the files `delfs estimate` writes for the same options into folder "
                       "(NAME: name, or the input file's, or \"plc\"); returns their paths. The "
                       "outputs are the estimate's unless given here.")
               .c_str());
}

}  // namespace delfs::python
