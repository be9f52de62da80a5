// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.estimate and Result.write (run.h).
#include "run.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <vector>

#include "bindings.h"
#include "cancel.h"
#include "delfs/outputs.h"
#include "errors.h"

namespace delfs::python {

void check_run_options(const RunOptions& o, const py::object& progress) {
  if (o.max_vertices == 0) throw py::value_error("max_vertices must be positive");
  if (!(o.time_limit >= 0)) throw py::value_error("time_limit must be >= 0 (0: none)");
  if (!(o.gradation > 0) || !std::isfinite(o.gradation)) throw py::value_error("gradation must be positive");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    throw py::type_error("progress must be callable: progress(step, vertices, queued, seconds)");
  }
}

Estimate2dOptions options_2d(const RunOptions& o) {
  Estimate2dOptions out;
  out.algorithm = o.algorithm;
  out.force = o.force;
  out.max_vertices = o.max_vertices;
  out.time_limit_seconds = o.time_limit;
  return out;
}

Estimate3dOptions options_3d(const PyPlc3& plc, RunOptions& o, std::optional<bool> snapshots) {
  if (o.algorithm != defaults().algorithm) {
    throw py::value_error("algorithm applies to 2D input only; 3D input is estimated by Algorithm 4");
  }
  Estimate3dOptions out;
  out.step2a = o.step2a;
  out.max_vertices = o.max_vertices;
  out.time_limit_seconds = o.time_limit;
  request_output_data(*plc.plc, defaults().outputs, out);
  if (snapshots) out.keep_snapshots = *snapshots;
  out.keep_tetrahedra = true;
  o.snapshots = out.keep_snapshots;
  return out;
}

namespace {

/// Runs `estimate` (a call returning Result<Estimate2dResult or Estimate3dResult>) and
/// derives the spacing and sizing, without the GIL and cancellable; returns the result or
/// raises.
template <class Options, class Estimate>
PyResult run_estimate(PyResult out, Options& options, const py::object& progress, Estimate estimate) {
  CancelControl control(progress);
  control.connect(options);
  std::optional<Error> error = control.run([&]() -> std::optional<Error> {
    auto r = estimate(options);
    if (!r) return r.error();
    out.set(std::move(r.value()));
    return std::nullopt;
  });
  if (error) raise_input_error(*error);
  control.conclude(out.status());
  return out;
}

PyResult estimate(const py::object& what, const RunOptions& run, std::optional<bool> snapshots,
                  const py::object& progress, const ReadOptions& read) {
  check_run_options(run, progress);
  py::object plc = what;
  if (py::isinstance<py::str>(what) || py::hasattr(what, "__fspath__")) {
    plc = read_plc(py::module_::import("os").attr("fspath")(what).cast<std::string>(), read);
  }
  if (py::isinstance<PyPlc2>(plc)) {
    const PyPlc2& in = plc.cast<const PyPlc2&>();
    Estimate2dOptions o = options_2d(run);
    return run_estimate(PyResult(in, run), o, progress,
                        [&](const Estimate2dOptions& opt) { return estimate_2d(*in.plc, opt); });
  }
  if (py::isinstance<PyPlc3>(plc)) {
    const PyPlc3& in = plc.cast<const PyPlc3&>();
    RunOptions r = run;
    Estimate3dOptions o = options_3d(in, r, snapshots);
    return run_estimate(PyResult(in, r), o, progress,
                        [&](const Estimate3dOptions& opt) { return estimate_3d(*in.plc, opt); });
  }
  throw py::type_error("estimate takes a delfs.Plc2, a delfs.Plc3 or a path");
}

std::string number(double x) { return py::str(py::float_(x)).cast<std::string>(); }

/// The `estimate` command line equivalent to a run, recorded in NAME.lfs.json ("options")
/// and read back by `delfs report` (--merge-coplanar, --weld-tolerance).
std::string command_line_of(const PyResult& r, const std::string& input, const std::string& folder,
                            const OutputOptions& outputs) {
  const RunPlan& d = defaults();
  std::string c = "estimate " + input + " -o " + folder;
  const RunOptions& o = r.options;
  if (r.dimension == 2 && o.algorithm != d.algorithm) c += std::string(" --algorithm ") + algorithm_name(o.algorithm);
  if (o.force) c += " --force";
  if (o.max_vertices != d.max_vertices) c += " --max-vertices " + std::to_string(o.max_vertices);
  if (o.time_limit != d.time_limit_seconds) c += " --time-limit " + number(o.time_limit);
  if (!outputs.svg) c += " --no-svg";
  if (!outputs.vtu) c += " --no-vtu";
  if (outputs.tets) c += " --tets";
  if (!outputs.sizing.empty()) c += " --sizing " + outputs.sizing;
  if (o.gradation != d.outputs.gradation) c += " --gradation " + number(o.gradation);
  if (r.dimension == 3) {
    if (o.step2a != d.step2a) c += std::string(" --step2a ") + step2a_name(o.step2a);
    if (outputs.snapshots) c += " --snapshots";
    if (r.merge_coplanar) c += " --merge-coplanar";
    if (r.weld_tolerance != d.read.stl_weld_tolerance) c += " --weld-tolerance " + number(r.weld_tolerance);
    if (outputs.picture_faces != d.outputs.picture_faces) {
      c += " --picture-faces " + std::to_string(outputs.picture_faces);
    }
  }
  return c;
}

}  // namespace

py::list write_result(const PyResult& r, const std::filesystem::path& folder_path,
                      const std::optional<std::string>& name, bool svg, bool vtu, bool tets,
                      const std::optional<std::string>& sizing, bool snapshots,
                      std::size_t picture_faces, bool timings) {
  OutputOptions outputs = defaults().outputs;
  outputs.svg = svg;
  outputs.vtu = vtu;
  outputs.tets = tets;
  outputs.snapshots = snapshots;
  outputs.sizing = sizing.value_or("");
  outputs.gradation = r.options.gradation;
  outputs.picture_faces = picture_faces;
  if (!outputs.sizing.empty() && outputs.sizing != "tetgen" && outputs.sizing != "gmsh") {
    throw py::value_error("sizing must be None, 'tetgen' or 'gmsh'");
  }
  if (r.dimension == 3 && (snapshots || writes_face_pictures(*r.plc3, outputs)) && !r.options.snapshots) {
    throw py::value_error(
        "this result kept no per-step snapshots; estimate with snapshots=True to write the "
        "per-step files and pictures (or pass svg=False)");
  }
  const std::string folder = folder_path.string();
  const std::string stem = name ? *name
                           : r.source().empty() ? std::string("plc")
                                                : std::filesystem::path(r.source()).stem().string();
  if (stem.empty() || stem.find('/') != std::string::npos) throw py::value_error("name must be a file name without '/'");
  RunInfo info;
  info.input = r.source().empty() ? stem : r.source();
  info.command_line = command_line_of(r, info.input, folder, outputs);
  info.timings = timings;
  const std::filesystem::path base = std::filesystem::path(folder.empty() ? "." : folder) / stem;
  WrittenFiles written;
  {
    // The files `delfs estimate` writes for the same options, in the same order: the
    // library's own list (outputs.h), so the module and the command line cannot drift apart.
    py::gil_scoped_release nogil;
    written = write_output_files(base.string(), r.dimension == 2 ? run_outputs_2d(*r.plc2, *r.r2, outputs, info)
                                                                 : run_outputs_3d(*r.plc3, *r.r3, outputs, info));
  }
  if (!written.error.empty()) {
    PyErr_SetString(PyExc_OSError, written.error.c_str());
    throw py::error_already_set();
  }
  py::list paths;
  for (const std::string& w : written.paths) paths.append(w);
  return paths;
}

void bind_run(py::module_& m) {
  const RunPlan& d = defaults();
  m.def(
      "estimate",
      [](const py::object& what, const std::string& algorithm, bool force, const std::string& step2a,
         std::size_t max_vertices, double time_limit, double gradation, std::optional<bool> snapshots,
         const py::object& progress, bool merge_coplanar, double weld_tolerance, bool strict,
         double planarity_tolerance) {
        RunOptions run;
        run.algorithm = parse_algorithm(algorithm);
        run.force = force;
        run.step2a = parse_step2a(step2a);
        run.max_vertices = max_vertices;
        run.time_limit = time_limit;
        run.gradation = gradation;
        return estimate(what, run, snapshots, progress,
                        read_options(merge_coplanar, weld_tolerance, defaults().read.limits.max_records,
                                     strict, planarity_tolerance));
      },
      py::arg("plc"), py::kw_only(), py::arg("algorithm") = algorithm_name(d.algorithm),
      py::arg("force") = d.force, py::arg("step2a") = step2a_name(d.step2a),
      py::arg("max_vertices") = d.max_vertices, py::arg("time_limit") = d.time_limit_seconds,
      py::arg("gradation") = d.outputs.gradation, py::arg("snapshots") = py::none(),
      py::arg("progress") = py::none(), py::arg("merge_coplanar") = d.read.merge_coplanar,
      py::arg("weld_tolerance") = d.read.stl_weld_tolerance, py::arg("strict") = d.read.strict,
      py::arg("planarity_tolerance") = d.read.planarity_tolerance,
      "Estimate lfs (2D: Algorithm 3 or 1; 3D: Algorithm 4) without holding the GIL. A budget "
      "stop returns a Result with partial == True; so does Ctrl-C (status 'cancelled', with a "
      "RuntimeWarning; a second Ctrl-C raises KeyboardInterrupt) or progress returning False.");
}

}  // namespace delfs::python
