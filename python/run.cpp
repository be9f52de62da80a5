// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.estimate and Result.write (run.h).
#include "run.h"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "bindings.h"
#include "cancel.h"
#include "delfs/io.h"
#include "delfs/outputs.h"
#include "errors.h"
#include "options.h"

namespace delfs::python {

namespace {

template <class Plc>
RunPlan plan_on_plc(const Plc& plc, const ReadOptions& read) {
  RunPlan plan;
  plan.read = read;
  plan.input = plc.source;
  if (!plc.source.empty()) plan.name = std::filesystem::path(plc.source).stem().string();
  return plan;
}

/// The plan of a run on a PLC in memory: its `pointer` (plc2 or plc3) at the PLC, which
/// `keep` shares for as long as the run.
template <class PyPlc, class Plc>
RunPlan plan_in_memory(const PyPlc& in, const Plc* RunPlan::*pointer, std::shared_ptr<const Plc>& keep) {
  RunPlan plan = plan_on(in);
  plan.*pointer = in.plc.get();
  keep = in.plc;
  return plan;
}

/// A PLC in memory was read already: a reading option given to estimate must be the one it
/// was read with (NAME.lfs.json records the plan's).
void check_read_unchanged(const RunPlan& plan, const RunPlan& as_read,
                          const std::vector<const PlanOption*>& given) {
  for (const PlanOption* o : given) {
    if (o->group != PlanOption::Group::kRead || same_value(*o, plan, as_read)) continue;
    const std::string how = plan.input.empty() ? "was built from arrays" : "was read from " + plan.input;
    throw py::value_error(std::string(o->name) + " says how a file is read, but this PLC " + how +
                          " already: pass " + o->name + " to delfs.read, or give delfs.estimate the path");
  }
}

/// The Result of a run: the PLC (the one given, or the one read), the result, the plan
/// without its PLC pointers and the run's figures. No GIL needed.
PyResult result_of(const RunPlan& plan, RunManifest&& m, std::shared_ptr<const Plc2> plc2,
                   std::shared_ptr<const Plc3> plc3) {
  PyResult out;
  out.dimension = m.dimension;
  out.plan = plan;
  out.plan.plc2 = nullptr;
  out.plan.plc3 = nullptr;
  if (m.dimension == 2) {
    out.plc2 = plc2 ? std::move(plc2) : std::make_shared<const Plc2>(std::move(*m.plc2));
    out.set(std::move(*m.result_2d));
  } else {
    out.plc3 = plc3 ? std::move(plc3) : std::make_shared<const Plc3>(std::move(*m.plc3));
    out.kept_snapshots = options_3d(plan, *out.plc3).keep_snapshots;
    out.set(std::move(*m.result_3d));
  }
  m.plc2.reset();
  m.plc3.reset();
  m.result_2d.reset();
  m.result_3d.reset();
  out.run = std::move(m);
  return out;
}

PyResult estimate(const py::object& what, const py::object& progress, const py::kwargs& keywords) {
  check_progress(progress);
  RunPlan plan;
  std::shared_ptr<const Plc2> plc2;
  std::shared_ptr<const Plc3> plc3;
  int dimension = 0;  // 0: a path, known once read
  if (py::isinstance<py::str>(what) || py::hasattr(what, "__fspath__")) {
    plan.input = py::module_::import("os").attr("fspath")(what).cast<std::string>();
    plan.name = std::filesystem::path(plan.input).stem().string();
  } else if (py::isinstance<PyPlc2>(what)) {
    plan = plan_in_memory(what.cast<const PyPlc2&>(), &RunPlan::plc2, plc2);
    dimension = 2;
  } else if (py::isinstance<PyPlc3>(what)) {
    plan = plan_in_memory(what.cast<const PyPlc3&>(), &RunPlan::plc3, plc3);
    dimension = 3;
  } else {
    throw py::type_error("estimate takes a delfs.Plc2, a delfs.Plc3 or a path, not " +
                         py::str(py::type::handle_of(what).attr("__name__")).cast<std::string>());
  }
  const RunPlan as_given = plan;
  const std::vector<const PlanOption*> given = set_keyword_options(plan, keywords, "estimate()", all_options());
  if (dimension != 0) check_read_unchanged(plan, as_given, given);
  if (needs_dimension(plan, given)) {
    if (dimension == 0) dimension = take(detect_dimension(plan.input)) == InputDimension::k3 ? 3 : 2;
    check_dimension(plan, given, dimension);
  }
  // Python estimates and keeps the result; Result.write writes it.
  plan.write = false;
  plan.keep_result = true;
  plan.summary_spots = 0;
  // What execute keeps follows from the outputs (request_output_data): the tetrahedra too,
  // which Result.tetrahedra and Result.sizing's graph need whatever is written.
  RunPlan run = plan;
  run.outputs.tets = true;

  CancelControl control(progress);
  RunHooks hooks;
  control.connect(hooks);
  PyResult out;
  std::optional<Error> error = control.run([&]() -> std::optional<Error> {
    Result<RunManifest> m = execute(run, hooks);
    if (!m) return m.error();
    out = result_of(plan, std::move(*m), plc2, plc3);
    return std::nullopt;
  });
  if (error) raise_input_error(*error);
  control.conclude(out.status());
  return out;
}

}  // namespace

RunPlan plan_on(const PyPlc2& plc) { return plan_on_plc(*plc.plc, plc.read); }
RunPlan plan_on(const PyPlc3& plc) { return plan_on_plc(*plc.plc, plc.read); }

void check_progress(const py::object& progress) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr())) {
    throw py::type_error("progress must be callable: progress(step, vertices, queued, seconds)");
  }
}

Estimate2dOptions options_2d(const RunPlan& plan) { return estimate_options_2d(plan); }

Estimate3dOptions options_3d(const RunPlan& plan, const Plc3& plc) {
  Estimate3dOptions out = estimate_options_3d(plan, plc);
  out.keep_tetrahedra = true;  // Result.tetrahedra and Result.sizing need them
  return out;
}

/// FOLDER/NAME.poly for a PLC built from arrays: written atomically, or left as it is
/// when it already holds this text. Raises FileExistsError rather than replace a file with
/// other content (it may be the user's own input), OSError when it cannot be written.
std::string save_array_plc(const PyResult& r, const std::string& folder, const std::string& stem) {
  const std::string path = output_base(stem + ".poly", folder.empty() ? "." : folder) + ".poly";
  const std::string title = "delfs: the PLC that Result.write() wrote " + stem + ".* from (built from arrays)";
  const std::string text = r.dimension == 2 ? triangle_poly_text(*r.plc2, title)
                                            : tetgen_poly_text(*r.plc3, title, r.plc3->first_id);
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    Result<std::string> old = read_file(path);
    if (old && *old == text) return path;
    PyErr_SetString(PyExc_FileExistsError,
                    (path + " exists and is not this PLC; Result.write() saves a PLC built "
                            "from arrays there so that delfs report can read it, and does not "
                            "replace another file: give another name= or folder.")
                        .c_str());
    throw py::error_already_set();
  }
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  const std::string err = write_text_file(path, text);
  if (!err.empty()) {
    PyErr_SetString(PyExc_OSError, err.c_str());
    throw py::error_already_set();
  }
  return path;
}

py::list write_result(const PyResult& r, const std::filesystem::path& folder_path,
                      const std::optional<std::string>& name, const py::kwargs& outputs) {
  RunPlan plan = r.plan;
  const std::vector<const PlanOption*> given =
      set_keyword_options(plan, outputs, "Result.write()", {{PlanOption::Group::kOutput}, 0});
  check_dimension(plan, given, r.dimension);
  if (r.dimension == 3 && !r.kept_snapshots &&
      (plan.outputs.snapshots || writes_face_pictures(*r.plc3, plan.outputs))) {
    throw py::value_error(
        "this result kept no per-step snapshots; estimate with snapshots=True to write the "
        "per-step files and pictures (or pass svg=False)");
  }
  const std::optional<Error> refused =
      r.dimension == 2 ? plan_refusal(plan, *r.plc2) : plan_refusal(plan, *r.plc3);
  if (refused) raise_input_error(*refused);
  const std::string stem = name.value_or(plan.name);
  if (stem.empty() || stem.find('/') != std::string::npos) throw py::value_error("name must be a file name without '/'");
  const std::string folder = folder_path.string();
  plan.out_dir = folder;
  plan.name = stem;
  // A PLC built from arrays is saved beside its results as NAME.poly (Triangle's format in
  // 2D, TetGen's in 3D), so that the recorded command line is one that can be run and
  // `delfs report` can read the input back; a file's PLC is named by its path.
  std::string saved_plc;
  if (plan.input.empty()) {
    saved_plc = save_array_plc(r, folder, stem);
    plan.input = saved_plc;
  }
  plan.command_line = plan_command_line(plan);
  RunManifest m = r.run;
  m.input = plan.input;
  m.base = output_base(stem + ".plc", folder.empty() ? "." : folder);
  {
    py::gil_scoped_release nogil;
    if (r.dimension == 2) {
      write_outputs(plan, *r.plc2, *r.r2, m);
    } else {
      write_outputs(plan, *r.plc3, *r.r3, m);
    }
  }
  if (!m.write_error.empty()) {
    PyErr_SetString(PyExc_OSError, m.write_error.c_str());
    throw py::error_already_set();
  }
  py::list paths;
  if (!saved_plc.empty()) paths.append(saved_plc);
  for (const WrittenOutput& w : m.files) paths.append(w.path);
  return paths;
}

void bind_run(py::module_& m) {
  // The options are the plan's table (options.h); the signature is in the doc.
  py::options signatures;
  signatures.disable_function_signatures();
  m.def("estimate", &estimate, py::arg("plc_or_path"), py::kw_only(), py::arg("progress") = py::none(),
        keyword_doc("estimate(plc_or_path, *, progress=None", all_options(),
                    "Estimate lfs (2D: Algorithm 3 or 1; 3D: Algorithm 4) as `delfs estimate` "
                    "does, without holding the GIL; returns a Result (write() writes its "
                    "files). plc_or_path: a Plc2, a Plc3, or a file read with the reading "
                    "options. A budget stop returns a Result with partial == True; so does "
                    "Ctrl-C (status 'cancelled', with a RuntimeWarning; a second Ctrl-C raises "
                    "KeyboardInterrupt) or progress(step, vertices, queued, seconds) returning "
                    "False. Options of one dimension only are refused (ValueError) on the other "
                    "dimension's input unless at their defaults.")
            .c_str());
  m.def("plan_options", &option_table,
        "The run plan's options (delfs::plan_options()) that delfs.estimate, delfs.read, "
        "Result.write and the step runs take as keywords: a list of dicts name, help, group "
        "('read', 'refine', 'output'), dimension (0: both), default, choices.");
}

}  // namespace delfs::python
