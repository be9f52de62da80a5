// SPDX-License-Identifier: GPL-3.0-or-later
/// \file refinement_2d.h
/// The 2D algorithms (Algorithm 1 or 3, by `Estimate2dOptions::algorithm`) one step at a
/// time, as Algorithm4 (algorithm4.h) runs Algorithm 4: Step "0" (the Delaunay
/// triangulation of the input points), then "refine". `estimate_2d` (estimate_2d.h) is
/// `start(...)` followed by `finish_and_release()`; `finish()` gives the same result and
/// keeps the mesh.
///
///     auto run = delfs::Refinement2d::start(plc, options);  // plc must outlive `run`
///     run->run_next_step();                                 // Step 0
///     delfs::Estimate2dResult before = run->snapshot();     // N(q0) = lfs_0(q0) now
///     delfs::Result<delfs::Estimate2dResult> result = run->finish();
///
/// Every call is allowed in any order, as for Algorithm4: once finished, run_next_step()
/// returns false and finish() the result again; after finish_and_release(), snapshot()
/// holds the steps and the status only and finish() and finish_and_release() return the
/// error kRunReleased; a moved-from object behaves as one finished and released before
/// any step ran (no steps, status kComplete).
#pragma once

#include <memory>
#include <span>

#include "delfs/error.h"
#include "delfs/estimate_2d.h"
#include "delfs/plc.h"

namespace delfs {

class Refinement2d {
 public:
  /// The names of the steps, in the order they run: "0", "refine" (StepRecord::step,
  /// next_step(), current_step()).
  static std::span<const char* const> steps();

  /// Prepares a run on a valid 2D PLC (validate() returned nothing); no step has run yet.
  /// The PLC is referenced, not copied: it must outlive the object. Errors: kNoPoints,
  /// kAcuteInputAngle (Algorithm 1 without `force` on input with an angle under 90 degrees).
  static Result<Refinement2d> start(const Plc2& plc, const Estimate2dOptions& options = {});

  Refinement2d(Refinement2d&&) noexcept;
  Refinement2d& operator=(Refinement2d&&) noexcept;
  ~Refinement2d();

  /// The step the next run_next_step() runs ("0" first), or "" when the run is over.
  const char* next_step() const;
  /// The last step run, "" before Step 0.
  const char* current_step() const;
  /// Every step has run, or a budget or a cancel stopped the run.
  bool finished() const;
  RunStatus status() const;
  /// Runs the next step; false, doing nothing, when the run is already finished.
  bool run_next_step();
  /// The state now, shaped as the final result (no vertices before Step 0 and after
  /// finish_and_release(): only the steps and the status).
  Estimate2dResult snapshot() const;
  /// Runs the remaining steps and returns the result (as estimate_2d does); the mesh is
  /// kept. Error: kRunReleased after finish_and_release() (or on a moved-from object).
  Result<Estimate2dResult> finish();
  /// As finish(), but the mesh is freed while the result is built, so that the two are
  /// held together only in part (estimate_2d does this). Afterwards the run is finished
  /// and released: snapshot() holds only the steps and the status. Error: kRunReleased
  /// when called again (or on a moved-from object).
  Result<Estimate2dResult> finish_and_release();

 private:
  struct Impl;
  explicit Refinement2d(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace delfs
