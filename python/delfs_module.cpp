// SPDX-License-Identifier: GPL-3.0-or-later
// The Python module `delfs` (pybind11): PLCs in and results out as numpy arrays, errors as
// Python exceptions carrying the command line's sentence. README, "Using delfs from
// Python", lists the API; this file only converts between Python and the library
// (include/delfs/*.h) and decides nothing about geometry.
//
// Threads: estimate, check and report run without the GIL; the progress callback takes it
// back for the duration of each call. The library keeps no global state, so several
// estimates may run at once in different Python threads.
#include <pybind11/eval.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "delfs/check.h"
#include "delfs/error.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/outputs.h"
#include "delfs/report.h"
#include "delfs/sizing.h"
#include "delfs/validate.h"
#include "delfs/write.h"
#include "io/text_scanner.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace delfs;

namespace {

// ---------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------

// The exception class is written in Python so that it is an ordinary subclass of
// ValueError with plain attributes (pickling, `except ValueError` and tracebacks as users
// expect).
constexpr const char* kInputErrorSource = R"(
class InputError(ValueError):
    """Bad input (a file or arrays that do not describe a valid PLC).

    str(error) is the command line's sentence, "FILE:LINE: MESSAGE".
    Attributes: kind (e.g. "segments-cross", the names of `delfs report`/JSON),
    file (str, "" for arrays), line (int, 0 when none), ids (list of int, the
    offending ids in the input's own numbering), message (the sentence without
    the "FILE:LINE: " prefix).
    """
    def __init__(self, sentence, kind="", file="", line=0, ids=(), message=""):
        super().__init__(sentence)
        self.kind = kind
        self.file = file
        self.line = line
        self.ids = list(ids)
        self.message = message
)";

py::object& input_error_type() {
  // Leaked on purpose: a module-lifetime reference that must not be released after the
  // interpreter has finalized.
  static py::object* type = new py::object();
  return *type;
}

[[noreturn]] void raise_input_error(const Error& e) {
  py::object type = input_error_type();
  py::object exc = type(format_error(e), error_kind_name(e.kind), e.file, e.line, e.ids,
                        e.message);
  PyErr_SetObject(type.ptr(), exc.ptr());
  throw py::error_already_set();
}

template <class T>
T take(Result<T>&& r) {
  if (!r) raise_input_error(r.error());
  return std::move(r.value());
}

// ---------------------------------------------------------------------------------------
// numpy helpers (every array handed to Python is a fresh copy it owns)
// ---------------------------------------------------------------------------------------

template <class T>
py::array_t<T> array_1d(const std::vector<T>& v) {
  py::array_t<T> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

template <class T, class F>
py::array_t<T> array_2d(std::size_t rows, std::size_t cols, F&& at) {
  py::array_t<T> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  auto m = a.template mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t j = 0; j < cols; ++j) m(i, j) = at(i, j);
  }
  return a;
}

py::array_t<double> points_2d(const std::vector<Point2>& p) {
  return array_2d<double>(p.size(), 2, [&](std::size_t i, std::size_t j) { return j == 0 ? p[i].x : p[i].y; });
}
py::array_t<double> points_3d(const std::vector<Point3>& p) {
  return array_2d<double>(p.size(), 3, [&](std::size_t i, std::size_t j) {
    return j == 0 ? p[i].x : j == 1 ? p[i].y : p[i].z;
  });
}
py::array_t<std::uint32_t> segments_array(const std::vector<Segment>& s) {
  return array_2d<std::uint32_t>(s.size(), 2, [&](std::size_t i, std::size_t j) {
    return j == 0 ? s[i].a.value : s[i].b.value;
  });
}

using Float2d = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Int2d = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// Checks that `a` has shape (n, cols); a usage error (ValueError) otherwise.
void expect_columns(const py::array& a, py::ssize_t cols, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != cols) {
    throw py::value_error(std::string(what) + " must be an array of shape (n, " +
                          std::to_string(cols) + ")");
  }
}

/// A point id given from Python (0-based), with the reader's sentence when it cannot be one.
PointId point_id(std::int64_t v, const char* record, std::size_t index, std::size_t points) {
  if (v < 0 || v >= static_cast<std::int64_t>(points)) {
    Error e;
    e.kind = PlcError::kIndexOutOfRange;
    e.ids = {static_cast<std::int64_t>(index), v};
    // The readers' wording (src/io/text_scanner.h, point_reference).
    e.message = std::string(record) + " " + std::to_string(index) + " refers to point " +
                std::to_string(v) + ", but " + io_detail::numbering_phrase("points", points, 0) + ".";
    raise_input_error(e);
  }
  return PointId{static_cast<std::uint32_t>(v)};
}

// ---------------------------------------------------------------------------------------
// PLCs
// ---------------------------------------------------------------------------------------

/// A validated PLC as Python sees it. `warnings` are the reader's sentences (what it
/// accepted as Triangle and TetGen do, and did: README, "What delfs accepts that Triangle
/// and TetGen accept"); empty for PLCs built from arrays.
struct PyPlc2 {
  std::shared_ptr<const Plc2> plc;
  std::vector<std::string> warnings;
};
struct PyPlc3 {
  std::shared_ptr<const Plc3> plc;
  std::vector<std::string> warnings;
  bool merge_coplanar = false;
  double weld_tolerance = 0;
};

PyPlc2 make_plc2(const Float2d& points, const std::optional<Int2d>& segments,
                 const std::optional<Float2d>& holes) {
  expect_columns(points, 2, "points");
  auto plc = std::make_shared<Plc2>();
  auto p = points.unchecked<2>();
  for (py::ssize_t i = 0; i < p.shape(0); ++i) plc->points.push_back({p(i, 0), p(i, 1)});
  if (segments) {
    expect_columns(*segments, 2, "segments");
    auto s = segments->unchecked<2>();
    for (py::ssize_t i = 0; i < s.shape(0); ++i) {
      Segment seg;
      seg.a = point_id(s(i, 0), "segment", static_cast<std::size_t>(i), plc->points.size());
      seg.b = point_id(s(i, 1), "segment", static_cast<std::size_t>(i), plc->points.size());
      plc->segments.push_back(seg);
    }
  }
  if (holes) {
    expect_columns(*holes, 2, "holes");
    auto h = holes->unchecked<2>();
    for (py::ssize_t i = 0; i < h.shape(0); ++i) plc->holes.push_back({h(i, 0), h(i, 1)});
  }
  if (auto e = validate(*plc)) raise_input_error(*e);
  return {plc, {}};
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
  if (segments) {
    expect_columns(*segments, 2, "segments");
    auto s = segments->unchecked<2>();
    for (py::ssize_t i = 0; i < s.shape(0); ++i) {
      Segment seg;
      seg.a = point_id(s(i, 0), "segment", static_cast<std::size_t>(i), plc->points.size());
      seg.b = point_id(s(i, 1), "segment", static_cast<std::size_t>(i), plc->points.size());
      plc->segments.push_back(seg);
    }
  }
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
  return {plc, {}, false, 0};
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

struct PyReadOptions {
  bool merge_coplanar = false;
  double weld_tolerance = 0;
  std::size_t max_records = ReadLimits{}.max_records;
  bool strict = false;
  double planarity_tolerance = kDefaultPlanarityTolerance;
};

/// Read and validate through the library's front door (load.h), as `delfs estimate` does.
py::object read_plc(const std::string& path, const PyReadOptions& o) {
  ReadOptions read;
  read.limits.max_records = o.max_records;
  read.stl_weld_tolerance = o.weld_tolerance;
  read.merge_coplanar = o.merge_coplanar;
  read.strict = o.strict;
  read.planarity_tolerance = o.planarity_tolerance;
  AnyPlc any = take(load_plc(path, read));
  auto sentences = [](const auto& plc) {
    std::vector<std::string> out;
    for (const InputWarning& w : plc.warnings) out.push_back(format_warning(w, plc.source));
    return out;
  };
  if (Plc2* plc2 = std::get_if<Plc2>(&any)) {
    auto plc = std::make_shared<Plc2>(std::move(*plc2));
    return py::cast(PyPlc2{plc, sentences(*plc)});
  }
  auto plc = std::make_shared<Plc3>(std::move(std::get<Plc3>(any)));
  return py::cast(PyPlc3{plc, sentences(*plc), o.merge_coplanar, o.weld_tolerance});
}

// ---------------------------------------------------------------------------------------
// Results
// ---------------------------------------------------------------------------------------

/// The options a result was computed with (for write() and its JSON record).
struct RunOptions {
  std::string algorithm = "lfs";
  bool force = false;
  std::string step2a = "fourths";
  std::size_t max_vertices = Estimate2dOptions{}.max_vertices;
  double time_limit = 0;
  double gradation = kDefaultGradation;
  bool snapshots = false;
};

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

  RunStatus status() const { return dimension == 2 ? r2->status : r3->status; }
  const std::string& source() const { return dimension == 2 ? plc2->source : plc3->source; }
  int first_id() const { return dimension == 2 ? plc2->first_id : plc3->first_id; }
};

/// Calls the Python progress callback with the GIL held. An exception it raises (or a
/// pending KeyboardInterrupt) is kept and re-raised when the run ends: the library has no
/// cancellation, so the run goes on to its end (or its budget) first.
class ProgressRelay {
 public:
  explicit ProgressRelay(py::object callback) : callback_(std::move(callback)) {}
  void operator()(const Progress& p) {
    if (failed_) return;
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      callback_(std::string(p.step), p.vertices, p.queued, p.seconds);
    } catch (py::error_already_set& e) {
      failed_ = true;
      error_ = std::make_unique<py::error_already_set>(std::move(e));
    }
  }
  /// With the GIL held.
  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }
  ~ProgressRelay() {
    if (error_) {
      py::gil_scoped_acquire gil;
      error_.reset();
    }
  }

 private:
  py::object callback_;
  bool failed_ = false;
  std::unique_ptr<py::error_already_set> error_;
};

struct EstimateArgs {
  std::string algorithm = "lfs";
  bool force = false;
  std::string step2a = "fourths";
  std::size_t max_vertices = 20'000'000;
  double time_limit = 0;
  double gradation = kDefaultGradation;
  std::optional<bool> snapshots;
  py::object progress;
};

/// Runs `estimate` (and `derive`, the per-vertex spacing and sizing, on success) with the
/// GIL released; progress reaches Python through a relay that takes the GIL, and an
/// exception raised there is raised once the run is over. Returns the result or raises.
template <class Options, class Estimate, class Derive>
auto run_without_gil(const EstimateArgs& a, Options& o, Estimate estimate, Derive derive) {
  std::optional<ProgressRelay> relay;
  if (!a.progress.is_none()) {
    relay.emplace(a.progress);
    o.progress = [&](const Progress& p) { (*relay)(p); };
  }
  std::optional<decltype(estimate())> r;
  {
    py::gil_scoped_release nogil;
    r.emplace(estimate());
    if (r->ok()) derive(r->value());
  }
  if (relay) relay->rethrow();
  return take(std::move(*r));
}

PyResult estimate_plc2(const PyPlc2& in, const EstimateArgs& a) {
  if (a.algorithm != "lfs" && a.algorithm != "ruppert") {
    throw py::value_error("algorithm must be 'lfs' (Algorithm 3) or 'ruppert' (Algorithm 1)");
  }
  PyResult out;
  out.dimension = 2;
  out.plc2 = in.plc;
  out.options = {a.algorithm, a.force, a.step2a, a.max_vertices, a.time_limit, a.gradation, false};
  Estimate2dOptions o;
  o.algorithm = a.algorithm == "ruppert" ? Algorithm2d::kRuppert : Algorithm2d::kLfs;
  o.force = a.force;
  o.max_vertices = a.max_vertices;
  o.time_limit_seconds = a.time_limit;
  out.r2 = std::make_shared<const Estimate2dResult>(run_without_gil(
      a, o, [&] { return estimate_2d(*in.plc, o); }, [&](const Estimate2dResult& r) {
        out.spacing = local_spacing_2d(r);
        out.sizing = sizing_2d(r, a.gradation);
      }));
  return out;
}

PyResult estimate_plc3(const PyPlc3& in, const EstimateArgs& a) {
  if (a.step2a != "fourths" && a.step2a != "halves") {
    throw py::value_error("step2a must be 'fourths' (the paper's proof) or 'halves'");
  }
  if (a.algorithm != "lfs") {
    throw py::value_error("algorithm applies to 2D input only; 3D input is estimated by Algorithm 4");
  }
  PyResult out;
  out.dimension = 3;
  out.plc3 = in.plc;
  out.merge_coplanar = in.merge_coplanar;
  out.weld_tolerance = in.weld_tolerance;
  Estimate3dOptions o;
  o.step2a = a.step2a == "halves" ? Step2aSplit::kHalves : Step2aSplit::kFourths;
  o.max_vertices = a.max_vertices;
  o.time_limit_seconds = a.time_limit;
  // As the command line: per-step snapshots when the per-face pictures would be drawn
  // (at most 64 faces), and the tetrahedra, whose edges belong to the sizing graph.
  o.keep_snapshots = a.snapshots.value_or(in.plc->faces.size() <= 64);
  o.keep_tetrahedra = true;
  out.options = {a.algorithm, a.force, a.step2a, a.max_vertices, a.time_limit, a.gradation,
                 o.keep_snapshots};
  out.r3 = std::make_shared<const Estimate3dResult>(run_without_gil(
      a, o, [&] { return estimate_3d(*in.plc, o); }, [&](const Estimate3dResult& r) {
        out.spacing = local_spacing_3d(r);
        out.sizing = sizing_3d(r, a.gradation);
      }));
  return out;
}

/// The `estimate` command line equivalent to a run, recorded in NAME.lfs.json ("options")
/// and read back by `delfs report` (--merge-coplanar, --weld-tolerance).
std::string command_line_of(const PyResult& r, const std::string& input, const std::string& folder,
                            bool svg, bool vtu, bool tets, const std::string& sizing,
                            bool snapshots, std::size_t picture_faces) {
  std::string c = "estimate " + input + " -o " + folder;
  const RunOptions& o = r.options;
  if (r.dimension == 2 && o.algorithm != "lfs") c += " --algorithm " + o.algorithm;
  if (o.force) c += " --force";
  if (o.max_vertices != 20'000'000) c += " --max-vertices " + std::to_string(o.max_vertices);
  if (o.time_limit > 0) c += " --time-limit " + py::str(py::float_(o.time_limit)).cast<std::string>();
  if (!svg) c += " --no-svg";
  if (!vtu) c += " --no-vtu";
  if (tets) c += " --tets";
  if (!sizing.empty()) c += " --sizing " + sizing;
  if (o.gradation != kDefaultGradation) c += " --gradation " + py::str(py::float_(o.gradation)).cast<std::string>();
  if (r.dimension == 3) {
    if (o.step2a != "fourths") c += " --step2a " + o.step2a;
    if (snapshots) c += " --snapshots";
    if (r.merge_coplanar) c += " --merge-coplanar";
    if (r.weld_tolerance > 0) c += " --weld-tolerance " + py::str(py::float_(r.weld_tolerance)).cast<std::string>();
    if (picture_faces != 64) c += " --picture-faces " + std::to_string(picture_faces);
  }
  return c;
}

/// The files `delfs estimate` writes for the same options, in the same order: the
/// library's own list (outputs.h), so the module and the command line cannot drift apart.
std::vector<OutputFile> output_files(const PyResult& r, const RunInfo& info, bool svg, bool vtu,
                                     bool tets, const std::string& sizing, bool snapshots,
                                     std::size_t picture_faces) {
  OutputOptions outputs;
  outputs.svg = svg;
  outputs.vtu = vtu;
  outputs.tets = tets;
  outputs.snapshots = snapshots;
  outputs.sizing = sizing;
  outputs.gradation = r.options.gradation;
  outputs.picture_faces = picture_faces;
  if (r.dimension == 2) return run_outputs_2d(*r.plc2, *r.r2, outputs, info);
  return run_outputs_3d(*r.plc3, *r.r3, outputs, info);
}

py::list write_result(const PyResult& r, const fs::path& folder_path, const std::optional<std::string>& name,
                      bool svg, bool vtu, bool tets, const std::optional<std::string>& sizing_opt,
                      bool snapshots, std::size_t picture_faces, bool timings) {
  const std::string folder = folder_path.string();
  const std::string sizing = sizing_opt.value_or("");
  if (!sizing.empty() && sizing != "tetgen" && sizing != "gmsh") {
    throw py::value_error("sizing must be None, 'tetgen' or 'gmsh'");
  }
  if (r.dimension == 3 && (snapshots || (svg && r.plc3->faces.size() <= picture_faces)) &&
      !r.options.snapshots) {
    throw py::value_error(
        "this result kept no per-step snapshots; estimate with snapshots=True to write the "
        "per-step files and pictures (or pass svg=False)");
  }
  const std::string stem = name ? *name : r.source().empty() ? std::string("plc") : fs::path(r.source()).stem().string();
  if (stem.empty() || stem.find('/') != std::string::npos) throw py::value_error("name must be a file name without '/'");
  RunInfo info;
  info.input = r.source().empty() ? stem : r.source();
  info.command_line = command_line_of(r, info.input, folder, svg, vtu, tets, sizing, snapshots, picture_faces);
  info.timings = timings;
  const fs::path base = fs::path(folder.empty() ? "." : folder) / stem;
  std::vector<std::string> written;
  std::string problem;
  {
    py::gil_scoped_release nogil;
    const WrittenFiles w = write_output_files(
        base.string(), output_files(r, info, svg, vtu, tets, sizing, snapshots, picture_faces));
    written = w.paths;
    problem = w.error;
  }
  if (!problem.empty()) {
    PyErr_SetString(PyExc_OSError, problem.c_str());
    throw py::error_already_set();
  }
  py::list paths;
  for (const std::string& w : written) paths.append(w);
  return paths;
}

// --- arrays of a result ---

py::array_t<double> vertices_of(const PyResult& r) {
  if (r.dimension == 2) {
    const auto& v = r.r2->vertices;
    return array_2d<double>(v.size(), 2, [&](std::size_t i, std::size_t j) { return j == 0 ? v[i].p.x : v[i].p.y; });
  }
  const auto& v = r.r3->vertices;
  return array_2d<double>(v.size(), 3, [&](std::size_t i, std::size_t j) {
    return j == 0 ? v[i].p.x : j == 1 ? v[i].p.y : v[i].p.z;
  });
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

template <class Sub>
py::array_t<std::uint32_t> subsegment_ends(const std::vector<Sub>& s) {
  return array_2d<std::uint32_t>(s.size(), 2, [&](std::size_t i, std::size_t j) { return j == 0 ? s[i].a : s[i].b; });
}
template <class Sub>
py::array_t<std::uint32_t> subsegment_segments(const std::vector<Sub>& s) {
  py::array_t<std::uint32_t> a(static_cast<py::ssize_t>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) a.mutable_data()[i] = s[i].segment.value;
  return a;
}

template <std::size_t N>
py::array_t<std::uint32_t> cells_array(const std::vector<std::array<std::uint32_t, N>>& c) {
  return array_2d<std::uint32_t>(c.size(), N, [&](std::size_t i, std::size_t j) { return c[i][j]; });
}

py::array_t<std::uint32_t> face_triangles_of(const PyResult& r) {
  if (r.dimension == 2) return array_2d<std::uint32_t>(0, 3, [](std::size_t, std::size_t) { return 0u; });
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

/// A meshio.Mesh with the points, cells, point data and cell data of NAME.vtu (vtu.cpp).
py::object to_meshio(const PyResult& r, bool tets) {
  py::module_ meshio = py::module_::import("meshio");
  const int first = r.first_id();
  const std::size_t n = r.dimension == 2 ? r.r2->vertices.size() : r.r3->vertices.size();
  py::array_t<double> points({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  {
    auto m = points.mutable_unchecked<2>();
    for (std::size_t i = 0; i < n; ++i) {
      if (r.dimension == 2) {
        const Point2& p = r.r2->vertices[i].p;
        m(i, 0) = p.x, m(i, 1) = p.y, m(i, 2) = 0;
      } else {
        const Point3& p = r.r3->vertices[i].p;
        m(i, 0) = p.x, m(i, 1) = p.y, m(i, 2) = p.z;
      }
    }
  }
  std::vector<std::int32_t> kind;
  std::vector<std::int64_t> id;
  for (std::uint8_t k : kinds_of(r)) kind.push_back(k);
  for (std::uint32_t f : features_of(r)) id.push_back(static_cast<std::int64_t>(f) + first);
  std::vector<double> sizing = r.sizing;
  sizing.resize(n, 0);
  py::dict point_data;
  point_data["estimate"] = array_1d(r.spacing);
  point_data["sizing"] = array_1d(sizing);
  point_data["feature_kind"] = array_1d(kind);
  point_data["feature_id"] = array_1d(id);

  auto coordinate = [&](std::uint32_t v, int axis) -> double {
    if (r.dimension == 2) return axis == 0 ? r.r2->vertices[v].p.x : axis == 1 ? r.r2->vertices[v].p.y : 0.0;
    const Point3& p = r.r3->vertices[v].p;
    return axis == 0 ? p.x : axis == 1 ? p.y : p.z;
  };
  auto line_data = [&](const auto& subsegments, std::vector<double>& length, std::vector<std::int64_t>& segment) {
    for (const auto& s : subsegments) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += (coordinate(s.a, k) - coordinate(s.b, k)) * (coordinate(s.a, k) - coordinate(s.b, k));
      length.push_back(std::sqrt(sum));
      segment.push_back(static_cast<std::int64_t>(s.segment.value) + first);
    }
  };
  py::list cells;
  py::list lengths, segment_ids, face_ids;
  std::vector<double> len;
  std::vector<std::int64_t> seg;
  if (r.dimension == 2) {
    const std::size_t t = r.r2->triangles.size();
    cells.append(py::make_tuple("triangle", cells_array(r.r2->triangles)));
    lengths.append(array_1d(std::vector<double>(t, 0.0)));
    segment_ids.append(array_1d(std::vector<std::int64_t>(t, -1)));
    cells.append(py::make_tuple("line", subsegment_ends(r.r2->subsegments)));
    line_data(r.r2->subsegments, len, seg);
    lengths.append(array_1d(len));
    segment_ids.append(array_1d(seg));
  } else {
    const Estimate3dResult& e = *r.r3;
    const std::size_t t = e.face_triangles.size();
    std::vector<std::int64_t> faces;
    for (const FaceTriangle& f : e.face_triangles) faces.push_back(static_cast<std::int64_t>(f.face.value) + first);
    cells.append(py::make_tuple("triangle", face_triangles_of(r)));
    lengths.append(array_1d(std::vector<double>(t, 0.0)));
    segment_ids.append(array_1d(std::vector<std::int64_t>(t, -1)));
    face_ids.append(array_1d(faces));
    cells.append(py::make_tuple("line", subsegment_ends(e.subsegments)));
    line_data(e.subsegments, len, seg);
    lengths.append(array_1d(len));
    segment_ids.append(array_1d(seg));
    face_ids.append(array_1d(std::vector<std::int64_t>(e.subsegments.size(), -1)));
    if (tets) {
      const std::size_t k = e.tetrahedra.size();
      cells.append(py::make_tuple("tetra", cells_array(e.tetrahedra)));
      lengths.append(array_1d(std::vector<double>(k, 0.0)));
      segment_ids.append(array_1d(std::vector<std::int64_t>(k, -1)));
      face_ids.append(array_1d(std::vector<std::int64_t>(k, -1)));
    }
  }
  py::dict cell_data;
  cell_data["subsegment_length"] = lengths;
  cell_data["segment_id"] = segment_ids;
  if (r.dimension == 3) cell_data["face_id"] = face_ids;
  return meshio.attr("Mesh")(points, cells, py::arg("point_data") = point_data,
                             py::arg("cell_data") = cell_data);
}

// ---------------------------------------------------------------------------------------
// check and report
// ---------------------------------------------------------------------------------------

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

bool same_point(const Point2& p, const Point2& q) { return p.x == q.x && p.y == q.y; }
bool same_point(const Point3& p, const Point3& q) { return p.x == q.x && p.y == q.y && p.z == q.z; }

/// The PLC a result was computed from must be the one passed (same points, same order).
template <class Plc>
void expect_same_plc(const Plc& given, const Plc& used) {
  bool same = given.points.size() == used.points.size() && given.segments.size() == used.segments.size();
  for (std::size_t i = 0; same && i < given.points.size(); ++i) same = same_point(given.points[i], used.points[i]);
  if (!same) throw py::value_error("the result was not computed from this PLC");
}

py::dict check_result(const py::object& plc_obj, const PyResult& r) {
  py::dict out;
  if (r.dimension == 2) {
    const PyPlc2& plc = plc_obj.cast<const PyPlc2&>();
    expect_same_plc(*plc.plc, *r.plc2);
    std::vector<Point2> vertices;
    for (const MeshVertex2& v : r.r2->vertices) vertices.push_back(v.p);
    std::optional<CheckReport2d> report;
    {
      py::gil_scoped_release nogil;
      report.emplace(check_2d(*plc.plc, vertices));
    }
    out["dimension"] = 2;
    out["estimates"] = array_1d(report->estimates);
    out["lfs"] = array_1d(report->lfs);
    py::list bounds;
    for (const BoundCheck& b : report->bounds) bounds.append(bound_dict(b));
    out["bounds"] = bounds;
    out["all_hold"] = report->all_hold();
    return out;
  }
  const PyPlc3& plc = plc_obj.cast<const PyPlc3&>();
  expect_same_plc(*plc.plc, *r.plc3);
  std::vector<Point3> vertices;
  for (const MeshVertex3& v : r.r3->vertices) vertices.push_back(v.p);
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
  std::optional<CheckReport3d> report;
  {
    py::gil_scoped_release nogil;
    report.emplace(check_3d(*plc.plc, vertices, subs));
  }
  std::vector<double> length, fs1, lfs;
  std::vector<std::uint8_t> end;
  std::vector<std::uint32_t> segment;
  for (const CheckedSubsegment3& c : report->subsegments) {
    length.push_back(c.length);
    fs1.push_back(c.fs_1);
    lfs.push_back(c.lfs);
    end.push_back(c.end_segment ? 1 : 0);
    segment.push_back(c.segment.value);
  }
  out["dimension"] = 3;
  out["length"] = array_1d(length);
  out["fs_1"] = array_1d(fs1);
  out["lfs"] = array_1d(lfs);
  out["end_segment"] = py::module_::import("numpy").attr("asarray")(array_1d(end), "bool");
  out["segment"] = array_1d(segment);
  py::list bounds;
  for (const BoundCheck& b : report->bounds) bounds.append(bound_dict(b));
  out["bounds"] = bounds;
  out["lower_holds"] = report->lower_holds;
  out["lower_worst_item"] = report->lower_worst_item;
  out["lower_worst_ratio"] = report->lower_worst_ratio;
  out["all_hold"] = report->all_hold();
  return out;
}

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

const PyResult& as_result(const py::object& o) { return o.cast<const PyResult&>(); }

}  // namespace

PYBIND11_MODULE(delfs, m) {
  m.doc() =
      "Local feature size of piecewise linear complexes by Delaunay refinement (Rand and "
      "Walkington): PLCs in, numpy arrays out. See README, 'Using delfs from Python'.";
  m.attr("__version__") = "0.1.0";

  py::dict globals = m.attr("__dict__");
  py::exec(kInputErrorSource, globals);
  input_error_type() = m.attr("InputError");

  // --- PLCs ---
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
      .def("__repr__", [](const PyPlc2& p) {
        return "<delfs.Plc2 " + (p.plc->source.empty() ? std::string("(arrays)") : p.plc->source) + ": " +
               std::to_string(p.plc->points.size()) + " points, " + std::to_string(p.plc->segments.size()) +
               " segments>";
      });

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
        return "<delfs.Plc3 " + (p.plc->source.empty() ? std::string("(arrays)") : p.plc->source) + ": " +
               std::to_string(p.plc->points.size()) + " points, " + std::to_string(p.plc->segments.size()) +
               " segments, " + std::to_string(p.plc->faces.size()) + " faces>";
      });

  m.def(
      "read",
      [](const fs::path& path, bool merge_coplanar, double weld_tolerance, std::size_t max_records,
         bool strict, double planarity_tolerance) {
        if (!(weld_tolerance >= 0)) throw py::value_error("weld_tolerance must be >= 0");
        if (!(planarity_tolerance >= 0)) throw py::value_error("planarity_tolerance must be >= 0");
        return read_plc(path.string(),
                        {merge_coplanar, weld_tolerance, max_records, strict, planarity_tolerance});
      },
      py::arg("path"), py::kw_only(), py::arg("merge_coplanar") = false, py::arg("weld_tolerance") = 0.0,
      py::arg("max_records") = ReadLimits{}.max_records, py::arg("strict") = false,
      py::arg("planarity_tolerance") = kDefaultPlanarityTolerance,
      "Read and validate a PLC file (2D Triangle .poly/.node; 3D TetGen .poly/.smesh, OFF, STL); "
      "returns a Plc2 or Plc3, raises delfs.InputError.");

  // --- results ---
  py::class_<PyResult>(m, "Result", "The outcome of delfs.estimate (arrays are copies).")
      .def_property_readonly("dimension", [](const PyResult& r) { return r.dimension; })
      .def_property_readonly("plc", [](const PyResult& r) -> py::object {
        if (r.dimension == 2) return py::cast(PyPlc2{r.plc2, {}});
        return py::cast(PyPlc3{r.plc3, {}, r.merge_coplanar, r.weld_tolerance});
      })
      .def_property_readonly("status", [](const PyResult& r) { return std::string(run_status_name(r.status())); })
      .def_property_readonly("partial", [](const PyResult& r) { return r.status() != RunStatus::kComplete; })
      .def_property_readonly("stop_message", [](const PyResult& r) {
        return r.dimension == 2 ? r.r2->stop_message : r.r3->stop_message;
      })
      .def_property_readonly("stopped_in_step", [](const PyResult& r) {
        return r.dimension == 2 ? r.r2->stopped_in_step : r.r3->stopped_in_step;
      })
      .def_property_readonly("algorithm", [](const PyResult& r) {
        return r.dimension == 2 ? r.options.algorithm : std::string("algorithm4-") + r.options.step2a;
      })
      .def_property_readonly("gradation", [](const PyResult& r) { return r.options.gradation; })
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
        if (r.dimension == 2) return cells_array(r.r2->triangles);
        return array_2d<std::uint32_t>(0, 3, [](std::size_t, std::size_t) { return 0u; });
      })
      .def_property_readonly("tetrahedra", [](const PyResult& r) {
        if (r.dimension == 3) return cells_array(r.r3->tetrahedra);
        return array_2d<std::uint32_t>(0, 4, [](std::size_t, std::size_t) { return 0u; });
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
      .def("to_meshio", &to_meshio, py::arg("tets") = false,
           "A meshio.Mesh with the points, cells and data of NAME.vtu (tets: add the tetrahedra).")
      .def("write", &write_result, py::arg("folder"), py::kw_only(), py::arg("name") = py::none(),
           py::arg("svg") = true, py::arg("vtu") = true, py::arg("tets") = false,
           py::arg("sizing") = py::none(), py::arg("snapshots") = false, py::arg("picture_faces") = 64,
           py::arg("timings") = false,
           "Write the files `delfs estimate` writes for the same options into folder; returns "
           "their paths.")
      .def("__repr__", [](const PyResult& r) {
        const std::size_t n = r.dimension == 2 ? r.r2->vertices.size() : r.r3->vertices.size();
        return "<delfs.Result " + std::to_string(r.dimension) + "D " + run_status_name(r.status()) + ": " +
               std::to_string(n) + " vertices>";
      });

  m.def(
      "estimate",
      [](const py::object& what, const std::string& algorithm, bool force, const std::string& step2a,
         std::size_t max_vertices, double time_limit, double gradation, std::optional<bool> snapshots,
         const py::object& progress, bool merge_coplanar, double weld_tolerance, bool strict,
         double planarity_tolerance) {
        if (max_vertices == 0) throw py::value_error("max_vertices must be positive");
        if (!(time_limit >= 0)) throw py::value_error("time_limit must be >= 0 (0: none)");
        if (!(gradation > 0) || !std::isfinite(gradation)) throw py::value_error("gradation must be positive");
        if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
          throw py::type_error("progress must be callable: progress(step, vertices, queued, seconds)");
        }
        py::object plc = what;
        if (py::isinstance<py::str>(what) || py::hasattr(what, "__fspath__")) {
          const std::string path = py::module_::import("os").attr("fspath")(what).cast<std::string>();
          plc = read_plc(path, {merge_coplanar, weld_tolerance, ReadLimits{}.max_records, strict,
                                planarity_tolerance});
        }
        EstimateArgs a{algorithm, force, step2a, max_vertices, time_limit, gradation, snapshots, progress};
        if (py::isinstance<PyPlc2>(plc)) return estimate_plc2(plc.cast<const PyPlc2&>(), a);
        if (py::isinstance<PyPlc3>(plc)) return estimate_plc3(plc.cast<const PyPlc3&>(), a);
        throw py::type_error("estimate takes a delfs.Plc2, a delfs.Plc3 or a path");
      },
      py::arg("plc"), py::kw_only(), py::arg("algorithm") = "lfs", py::arg("force") = false,
      py::arg("step2a") = "fourths", py::arg("max_vertices") = std::size_t{20'000'000},
      py::arg("time_limit") = 0.0, py::arg("gradation") = kDefaultGradation,
      py::arg("snapshots") = py::none(), py::arg("progress") = py::none(),
      py::arg("merge_coplanar") = false, py::arg("weld_tolerance") = 0.0, py::arg("strict") = false,
      py::arg("planarity_tolerance") = kDefaultPlanarityTolerance,
      "Estimate lfs (2D: Algorithm 3 or 1; 3D: Algorithm 4) without holding the GIL. A budget "
      "stop returns a Result with partial == True.");

  m.def(
      "check", [](const py::object& plc, const py::object& result) { return check_result(plc, as_result(result)); },
      py::arg("plc"), py::arg("result"),
      "Recompute lfs (and fs_1 in 3D) by brute force and check the theorem bounds; returns a dict.");
  m.def(
      "report",
      [](const py::object& plc, const py::object& result, std::size_t top) {
        if (top == 0) throw py::value_error("top must be positive");
        return report_result(plc, as_result(result), top);
      },
      py::arg("plc"), py::arg("result"), py::arg("top") = 10,
      "The top thinnest spots (list of dicts, thinnest first) and the features that make them thin.");
}
