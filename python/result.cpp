// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.Result (result.h): a result's arrays and its meshio.Mesh.
#include "result.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "delfs/sizing.h"
#include "delfs/write.h"
#include "options.h"
#include "run.h"

namespace delfs::python {

/// The fields sizing_at built, the most recent last: at most kKept knob sets, the oldest
/// dropped (a field of a large 3D result is tens of megabytes). Threads that ask for a
/// knob set not there yet may each build it; the first one stored is kept.
struct SizingFields {
  static constexpr std::size_t kKept = 4;
  struct Entry {
    SizeOptions options;
    std::shared_ptr<const SizingField> field;
  };
  std::mutex mutex;
  std::vector<Entry> entries;
};

void PyResult::set(Estimate2dResult&& r) {
  VertexSizing f = vertex_sizing_2d(r, size_options(plan.outputs));
  spacing = std::move(f.spacing);
  sizing = std::move(f.sizing);
  r2 = std::make_shared<const Estimate2dResult>(std::move(r));
  fields = std::make_shared<SizingFields>();
}

void PyResult::set(Estimate3dResult&& r) {
  VertexSizing f = vertex_sizing_3d(r, size_options(plan.outputs));
  spacing = std::move(f.spacing);
  sizing = std::move(f.sizing);
  r3 = std::make_shared<const Estimate3dResult>(std::move(r));
  fields = std::make_shared<SizingFields>();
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

bool same_knobs(const SizeOptions& a, const SizeOptions& b) {
  return a.size_scale == b.size_scale && a.hmin == b.hmin && a.hmax == b.hmax && a.gradation == b.gradation;
}

/// The field of knob set `o`, built on first use. Without the GIL. The run's own knobs
/// take the h the result holds (Result.sizing, what the files hold), so that the field is
/// exactly it at the vertices; other knobs compute h again (vertex_sizing_2d/3d).
std::shared_ptr<const SizingField> field_for(const PyResult& r, const SizeOptions& o) {
  SizingFields& cache = *r.fields;
  {
    std::lock_guard lock(cache.mutex);
    for (const SizingFields::Entry& e : cache.entries) {
      if (same_knobs(e.options, o)) return e.field;
    }
  }
  std::shared_ptr<const SizingField> field;
  if (same_knobs(o, size_options(r.plan.outputs))) {
    std::vector<Point3> p;
    p.reserve(r.vertex_count());
    if (r.dimension == 2) {
      for (const MeshVertex2& v : r.r2->vertices) p.push_back({v.p.x, v.p.y, 0});
    } else {
      for (const MeshVertex3& v : r.r3->vertices) p.push_back(v.p);
    }
    field = std::make_shared<const SizingField>(SizingField::from_vertices(r.dimension, std::move(p), r.sizing, o.gradation));
  } else {
    field = std::make_shared<const SizingField>(r.dimension == 2 ? SizingField::from_2d(*r.r2, o)
                                                                 : SizingField::from_3d(*r.r3, o));
  }
  std::lock_guard lock(cache.mutex);
  for (const SizingFields::Entry& e : cache.entries) {
    if (same_knobs(e.options, o)) return e.field;
  }
  if (cache.entries.size() == SizingFields::kKept) cache.entries.erase(cache.entries.begin());
  cache.entries.push_back({o, field});
  return field;
}

constexpr const char* kKnobs[] = {"size_scale", "hmin", "hmax", "gradation"};

/// Result.sizing_at: h at (n, 2) or (n, 3) points. The knobs given (None: the run's) go
/// through the run plan's table, so that a bad value gets delfs.estimate's sentence.
py::array_t<double> sizing_at(const PyResult& r, const py::object& points, const py::kwargs& keywords) {
  SizeOptions o = size_options(r.plan.outputs);
  if (!keywords.empty()) {
    py::kwargs given;
    for (auto [key, value] : keywords) {
      const std::string name = py::str(key);
      if (std::find_if(std::begin(kKnobs), std::end(kKnobs), [&](const char* k) { return name == k; }) ==
          std::end(kKnobs)) {
        throw py::type_error("sizing_at() got an unexpected keyword argument '" + name +
                             "'; its keywords are size_scale, hmin, hmax, gradation");
      }
      if (!value.is_none()) given[key] = value;
    }
    RunPlan plan = r.plan;
    set_keyword_options(plan, given, "sizing_at()", {{PlanOption::Group::kOutput}, 0});
    o = size_options(plan.outputs);
  }
  if (const std::string e = size_options_error(o); !e.empty()) throw py::value_error(e);
  if (r.vertex_count() == 0) {
    throw py::value_error("this result has no vertices (its run stopped before inserting the input points), "
                          "so it has no sizing.");
  }
  const Float2d a = Float2d::ensure(points);
  const std::string want = r.dimension == 2 ? "an (n, 2) or (n, 3) array of numbers for a 2D result (z is ignored)"
                                            : "an (n, 3) array of numbers for a 3D result";
  if (!a) {
    PyErr_Clear();
    throw py::value_error("points must be " + want + ".");
  }
  const py::ssize_t columns = a.ndim() == 2 ? a.shape(1) : -1;
  if (a.ndim() != 2 || !(columns == 3 || (columns == 2 && r.dimension == 2))) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    throw py::value_error("points must be " + want + ", not an array of shape " + shape + ".");
  }
  // The coordinates copied with the GIL held (another thread may change the array later).
  const std::size_t n = static_cast<std::size_t>(a.shape(0));
  const std::size_t d = static_cast<std::size_t>(r.dimension);
  std::vector<double> xyz(n * d);
  const auto view = a.unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < d; ++j) xyz[i * d + j] = view(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j));
  }
  std::vector<double> h(n);
  {
    py::gil_scoped_release nogil;
    field_for(r, o)->h(xyz, h);
  }
  return array_1d(h);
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
  const auto number = [](double v) { return py::repr(py::float_(v)).cast<std::string>(); };
  const std::string sizing_at_doc =
      "sizing_at(self, points, *, size_scale=None, hmin=None, hmax=None, gradation=None)\n--\n\n"
      "The mesh size h at any points (docs/sizing.md, \"Sizing function\"): an (n,) float array for points "
      "given as an (n, 3) array, or (n, 2) for a 2D result (a 2D result ignores z).\n\n"
      "h is located in the result's final Delaunay triangulation (tetrahedralization) and "
      "interpolated linearly; outside it, it is the gradation rule min over vertices u of "
      "h(u) + g |u - x|; NaN at points with a NaN or infinite coordinate. At the result's vertices "
      "with the run's knobs it is exactly Result.sizing, what the sizing files hold.\n\n"
      "Knobs (None: the run's own, delfs.estimate's keywords of the same names, whose defaults are "
      "size_scale=" + number(out.size_scale) + ", hmin=" + number(out.hmin) + ", hmax=" + number(out.hmax) +
      ", gradation=" + number(out.gradation) + "): size_scale, the target size as a multiple of the "
      "estimated lfs; hmin and hmax, bounds on h (0: none); gradation g, h's slope. A bad value or "
      "shape raises ValueError (a bad value with delfs.estimate's sentence).\n\n"
      "The field of a knob set is built on its first call and kept on the Result (the last 4 knob "
      "sets), so later calls only locate points; the query runs without the GIL, and threads may "
      "call it at once. Each call costs a few microseconds besides its points: give many points "
      "per call where the caller allows it.";
  result.def("sizing_at", &sizing_at, py::arg("points"), sizing_at_doc.c_str());
  result.def("write", &write_result, py::arg("folder"), py::kw_only(), py::arg("name") = py::none(),
           keyword_doc("write(self, folder, *, name=None", {{PlanOption::Group::kOutput}, 0},
                       "Write the files `delfs estimate` writes for the same options into folder "
                       "(NAME: name, or the input file's, or \"plc\"); returns their paths. The "
                       "outputs are the estimate's unless given here. A PLC built from arrays "
                       "is saved first as NAME.poly (Triangle's format in 2D, TetGen's in 3D), "
                       "the input that NAME.lfs.json names and delfs report reads back; a "
                       "different file already there raises FileExistsError.")
               .c_str());
}

}  // namespace delfs::python
