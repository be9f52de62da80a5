// SPDX-License-Identifier: GPL-3.0-or-later
/// \file run_steps.h
/// A run as a list of steps, for 2D (Refinement2d: "0", "refine") and 3D (Algorithm4: "0",
/// "1a", "1b", "2a", "2b") alike: each algorithm lists its steps once, as a table of
/// (name, phrase, function), and one StepSequence runs them in order. Step 0 is a step like
/// the others: it makes the mesh in the context, and every later step refines it.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>

#include "core/refinement.h"
#include "delfs/error.h"

namespace delfs::refine {

/// What every step of a run needs: the input, the options, the result being built (its
/// status, stop message and step records), the run control shared by all steps (budgets,
/// time limit, progress, cancel, precision stop), and the mesh, which Step 0 makes.
template <class Plc, class Options, class Result, class Mesh>
struct RunContext {
  RunContext(const Plc& plc, const Options& options, Result& result)
      : plc(plc),
        options(options),
        result(result),
        run(options.max_vertices, options.time_limit_seconds, options.progress, options.cancel,
            result.status, result.stop_message, result.stopped_in_step) {}

  const Plc& plc;
  const Options& options;
  Result& result;
  RunControl run;
  std::unique_ptr<Mesh> mesh;  ///< null before Step 0 (and after a release)

  bool stopped() const { return run.stopped(); }
  std::size_t vertex_count() const { return mesh != nullptr ? mesh->vertex_count() : 0; }
};

/// One step: its name (StepRecord::step, progress reports), how messages name it, and
/// what it does.
template <class Context>
struct Step {
  const char* name;    ///< "0", "1a", "refine"
  const char* phrase;  ///< "Step 1a", "the refinement step"
  void (*run)(Context&);
};

/// The names of a list of steps, in order.
template <class Context, std::size_t N>
constexpr std::array<const char*, N> step_names(const std::array<Step<Context>, N>& steps) {
  std::array<const char*, N> names{};
  for (std::size_t i = 0; i < N; ++i) names[i] = steps[i].name;
  return names;
}

/// Where a run is in its list of steps: the next step to run, until all have run or the
/// run has stopped (a budget, the precision limit, a cancel).
template <class Context, std::size_t N>
class StepSequence {
 public:
  explicit StepSequence(const std::array<Step<Context>, N>& steps) : steps_(steps) {}

  bool finished(const Context& ctx) const { return ctx.stopped() || next_ >= N; }
  /// The step run_next runs, or "" when finished.
  const char* next_step(const Context& ctx) const { return finished(ctx) ? "" : steps_[next_].name; }
  /// The last step run, "" before the first.
  const char* current_step() const { return next_ == 0 ? "" : steps_[next_ - 1].name; }

  /// Runs the next step, then `record(name, seconds, vertices before it)`. False, doing
  /// nothing, when finished.
  template <class Record>
  bool run_next(Context& ctx, Record&& record) {
    if (finished(ctx)) return false;
    const Step<Context>& step = steps_[next_++];
    const std::size_t before = ctx.vertex_count();
    ctx.run.begin(step.name, step.phrase);
    step.run(ctx);
    record(step.name, ctx.run.seconds(), before);
    return true;
  }

 private:
  const std::array<Step<Context>, N>& steps_;
  std::size_t next_ = 0;
};

/// The error of finish() or finish_and_release() (`call`) on a run (`run_class`) whose
/// mesh is gone: released by finish_and_release(), or moved from.
inline Error run_released_error(const char* run_class, const char* call) {
  return Error{PlcError::kRunReleased, "", 0, {},
               std::string(call) + " was called on " + run_class + " whose mesh is gone (after "
               "finish_and_release(), or moved from); its result was returned then."};
}

}  // namespace delfs::refine
