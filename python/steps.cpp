// SPDX-License-Identifier: GPL-3.0-or-later
// delfs.Algorithm4 and delfs.Refinement2d: a run one step at a time (include/delfs/
// algorithm4.h, refinement_2d.h), each step without the GIL and cancellable as
// delfs.estimate is (cancel.h).
//
// Misuse has a defined outcome: after finish(), run_next_step() returns False and
// finish() and snapshot() return the Result finish() returned; a call while another
// thread is inside one of the object's steps raises RuntimeError.
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "bindings.h"
#include "cancel.h"
#include "delfs/algorithm4.h"
#include "delfs/refinement_2d.h"
#include "errors.h"
#include "options.h"
#include "run.h"

namespace delfs::python {

namespace {

Estimate2dResult snapshot_of(const Refinement2d& run, bool) { return run.snapshot(); }
Estimate3dResult snapshot_of(const Algorithm4& run, bool tetrahedra) { return run.snapshot(tetrahedra); }

/// Marks the object busy for the length of a call (checked and set with the GIL held).
class BusyGuard {
 public:
  explicit BusyGuard(bool& busy) : busy_(busy) {
    if (busy_) throw std::runtime_error("this run is inside a step in another thread");
    busy_ = true;
  }
  ~BusyGuard() { busy_ = false; }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  bool& busy_;
};

/// A step run (Run: Algorithm4 or Refinement2d) on a PLC it keeps alive.
template <class Run, class Plc>
class StepRun {
 public:
  template <class Options>
  StepRun(Plc plc, const RunPlan& plan, Options library_options, py::object progress)
      : plc_(std::move(plc)), plan_(plan), control_(std::make_unique<CancelControl>(std::move(progress))) {
    if constexpr (std::is_same_v<Options, Estimate3dOptions>) kept_snapshots_ = library_options.keep_snapshots;
    control_->connect(library_options);
    run_.emplace(take(Run::start(*plc_.plc, library_options)));
    refresh();
  }

  const Plc& plc() const { return plc_; }
  const std::string& next_step() const { return next_; }
  const std::string& current_step() const { return current_; }
  bool finished() const { return finished_; }
  RunStatus status() const { return status_; }

  bool run_next_step() {
    if (final_) return false;
    BusyGuard busy(busy_);
    const bool ran = control_->run([&] { return run_->run_next_step(); });
    refresh();
    control_->conclude(status_);
    return ran;
  }

  py::object snapshot(bool tetrahedra) {
    if (final_) return final_;
    BusyGuard busy(busy_);
    PyResult out = result();
    out.unfinished = !finished_;
    {
      py::gil_scoped_release nogil;
      out.set(snapshot_of(*run_, tetrahedra));
    }
    return py::cast(std::move(out));
  }

  py::object finish() {
    if (final_) return final_;
    BusyGuard busy(busy_);
    auto r = control_->run([&] { return run_->finish_and_release(); });
    refresh();
    PyResult out = result();
    {
      auto value = take(std::move(r));
      py::gil_scoped_release nogil;
      out.set(std::move(value));
    }
    final_ = py::cast(std::move(out));
    control_->conclude(status_);
    return final_;
  }

 private:
  /// The run's state, kept for the properties, which must not read the run while a step
  /// changes it in another thread.
  PyResult result() const {
    PyResult out(plc_, plan_);
    out.kept_snapshots = kept_snapshots_;
    return out;
  }

  void refresh() {
    next_ = run_->next_step();
    current_ = run_->current_step();
    finished_ = run_->finished();
    status_ = run_->status();
  }

  Plc plc_;                                 // referenced by run_: declared before it
  RunPlan plan_;
  bool kept_snapshots_ = false;
  std::unique_ptr<CancelControl> control_;  // pointed at by run_'s options
  std::optional<Run> run_;
  py::object final_;  // the Result of finish()
  bool busy_ = false;
  std::string next_, current_;
  bool finished_ = false;
  RunStatus status_ = RunStatus::kComplete;
};

using Steps2 = StepRun<Refinement2d, PyPlc2>;
using Steps3 = StepRun<Algorithm4, PyPlc3>;

/// The properties and methods both classes share.
template <class Steps, class Run>
void bind_common(py::class_<Steps>& c, const char* name) {
  const auto names = Run::steps();
  py::tuple steps(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) steps[i] = py::str(names[i]);
  c.attr("steps") = steps;
  c.def("run_next_step", &Steps::run_next_step,
        "run_next_step(self)\n--\n\n"
        "Run the next step to its end (or to a budget stop, Ctrl-C, progress returning False); "
        "False, doing nothing, when the run is over.")
      .def("finish", &Steps::finish,
           "finish(self)\n--\n\n"
           "Run the remaining steps and return the Result (the same Result on later calls).")
      .def_property_readonly("plc", [](const Steps& s) { return s.plc(); })
      .def_property_readonly("next_step", &Steps::next_step,
                             "The step run_next_step() runs next, \"\" when the run is over.")
      .def_property_readonly("current_step", &Steps::current_step, "The last step run, \"\" before Step 0.")
      .def_property_readonly("finished", &Steps::finished,
                             "Every step has run, or a budget (or a cancel) stopped the run.")
      .def_property_readonly("status", [](const Steps& s) { return std::string(run_status_name(s.status())); })
      .def("__repr__", [name](const Steps& s) {
        return std::string("<delfs.") + name + " " +
               (s.finished() ? "finished, " + std::string(run_status_name(s.status()))
                             : "next step " + s.next_step()) +
               ">";
      });
}

/// A step run's plan: the PLC's, with the refinement and output options of `filter` given.
template <class PyPlc>
RunPlan step_plan(const PyPlc& plc, const py::object& progress, const py::kwargs& options,
                  const char* function, const OptionFilter& filter) {
  check_progress(progress);
  RunPlan plan = plan_on(plc);
  set_keyword_options(plan, options, function, filter);
  return plan;
}

}  // namespace

void bind_steps(py::module_& m) {
  // The options are the plan's table (options.h): the refinement options and the outputs
  // (a finished run's Result.write writes them; 3D: they decide what Algorithm 4 keeps).
  const OptionFilter options_2d_run{{PlanOption::Group::kRefine, PlanOption::Group::kOutput}, 2};
  const OptionFilter options_3d_run{{PlanOption::Group::kRefine, PlanOption::Group::kOutput}, 3};
  py::options signatures;
  signatures.disable_function_signatures();
  py::class_<Steps2> refinement(m, "Refinement2d",
                                "Algorithm 3 (or 1) one step at a time: Step \"0\" (the Delaunay "
                                "triangulation of the input points), then \"refine\".");
  refinement.def(
      py::init([options_2d_run](const PyPlc2& plc, const py::object& progress, const py::kwargs& options) {
        const RunPlan plan = step_plan(plc, progress, options, "Refinement2d()", options_2d_run);
        return std::make_unique<Steps2>(plc, plan, options_2d(plan), progress);
      }),
      py::arg("plc"), py::kw_only(), py::arg("progress") = py::none(),
      keyword_doc("__init__(self, plc, *, progress=None", options_2d_run,
                  "Prepare a run (no step has run yet); the options are delfs.estimate's. Raises "
                  "delfs.InputError (no-points, acute-input-angle).")
          .c_str());
  refinement.def(
      "snapshot", [](Steps2& s) { return s.snapshot(false); },
      "snapshot(self)\n--\n\n"
      "The state now as a Result (no vertices before Step 0; partial until the run is over).");
  bind_common<Steps2, Refinement2d>(refinement, "Refinement2d");

  py::class_<Steps3> algorithm4(m, "Algorithm4",
                                "Algorithm 4 one step at a time: Steps \"0\", \"1a\", \"1b\", \"2a\", "
                                "\"2b\"; between steps the paper's intermediate lemmas hold.");
  algorithm4.def(
      py::init([options_3d_run](const PyPlc3& plc, const py::object& progress, const py::kwargs& options) {
        const RunPlan plan = step_plan(plc, progress, options, "Algorithm4()", options_3d_run);
        return std::make_unique<Steps3>(plc, plan, options_3d(plan, *plc.plc), progress);
      }),
      py::arg("plc"), py::kw_only(), py::arg("progress") = py::none(),
      keyword_doc("__init__(self, plc, *, progress=None", options_3d_run,
                  "Prepare a run (no step has run yet); the options are delfs.estimate's (what "
                  "Algorithm 4 keeps follows from the outputs, as there). Raises "
                  "delfs.InputError (no-points).")
          .c_str());
  algorithm4.def("snapshot", &Steps3::snapshot, py::arg("tetrahedra") = false,
                 "snapshot(self, tetrahedra=False)\n--\n\n"
                 "The state now as a Result (no vertices before Step 0; partial until the run is "
                 "over). tetrahedra: also the Delaunay tetrahedra (and the full sizing graph).");
  bind_common<Steps3, Algorithm4>(algorithm4, "Algorithm4");
}

}  // namespace delfs::python
