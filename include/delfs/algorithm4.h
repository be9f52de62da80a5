// SPDX-License-Identifier: GPL-3.0-or-later
/// \file algorithm4.h
/// Algorithm 4 one step at a time (Section 5): Step 0 (the meshes of the input points),
/// then Steps 1a, 1b, 2a and 2b, with the state after any step available as a result.
/// `estimate_3d` (estimate_3d.h) is `start(...)` followed by `finish_and_release()`;
/// driving the steps yourself and calling `finish()` gives the same result, and lets a
/// program (or a test) look at the mesh between steps, where the paper's intermediate
/// lemmas hold (docs/ALGORITHMS.md §4):
///   after Step 1a, N(q0) = lfs_0(q0)/3 at every input point on a segment (Lemma 5's
///   setting); after Step 1b, fs_1(s)/4 <= |s| <= sqrt(2) fs_1(s) (Lemmas 6 and 7); after
///   Step 2a, fs_1(s)/16 <= |s| (Lemma 9) and, in fourths, |s| <= lfs_1(s)/(2 sqrt 2)
///   (Lemma 8); throughout Step 2b, min(fs_1(s)/16, lfs(s)/4) <= |s| (Lemma 10).
///
///     auto run = delfs::Algorithm4::start(plc, options);   // plc must outlive `run`
///     while (run->run_next_step()) inspect(run->snapshot());
///     delfs::Result<delfs::Estimate3dResult> result = run->finish();
///
/// Every call is allowed in any order. Once finished (every step run, or a budget, the
/// precision limit or a cancel stopped the run), run_next_step() does nothing and returns
/// false, and finish() returns the result again. After finish_and_release() the mesh is
/// gone: snapshot() holds the steps and the status only, and finish() and
/// finish_and_release() return the error kRunReleased. A moved-from object behaves as one
/// finished and released before any step ran: no steps, status kComplete.
#pragma once

#include <memory>
#include <span>

#include "delfs/error.h"
#include "delfs/estimate_3d.h"
#include "delfs/plc.h"

namespace delfs {

class Algorithm4 {
 public:
  /// The names of the steps, in the order they run: "0", "1a", "1b", "2a", "2b"
  /// (StepRecord::step, next_step(), current_step()).
  static std::span<const char* const> steps();

  /// Prepares a run on a valid 3D PLC (validate() returned nothing, topology built); no
  /// step has run yet. The PLC is referenced, not copied: it must outlive the object.
  /// Errors: kNoPoints (fewer than two input points).
  static Result<Algorithm4> start(const Plc3& plc, const Estimate3dOptions& options = {});

  Algorithm4(Algorithm4&&) noexcept;
  Algorithm4& operator=(Algorithm4&&) noexcept;
  ~Algorithm4();

  /// The step the next run_next_step() runs ("0" first), or "" when the run is over.
  const char* next_step() const;
  /// The last step run, "" before Step 0.
  const char* current_step() const;
  /// Every step has run, or a budget (vertices, time, precision) or a cancel stopped the run.
  bool finished() const;
  /// kComplete unless a budget or a cancel stopped the run (then the result is partial).
  RunStatus status() const;

  /// Runs the next step to its end (or to a budget stop). Returns false, doing nothing,
  /// when the run is already finished.
  bool run_next_step();

  /// The state now, shaped as the final result: the vertices, subsegments and face
  /// triangles so far, N(q0) in the current mesh, the steps run so far, the status.
  /// Before Step 0, and after finish_and_release(), it holds no vertices (only the steps
  /// and the status). `tetrahedra`: also the Delaunay tetrahedra.
  Estimate3dResult snapshot(bool tetrahedra = false) const;

  /// Runs the remaining steps and returns the result (as estimate_3d does). The object is
  /// finished afterwards; snapshot() and finish() still work. Error: kRunReleased after
  /// finish_and_release() (or on a moved-from object).
  Result<Estimate3dResult> finish();
  /// As finish(), but the mesh is freed while the result is built, so that only the
  /// vertex list is ever held beside the whole mesh (estimate_3d does this). Afterwards
  /// the object is finished and released: snapshot() holds only the steps and the status.
  /// Error: kRunReleased when called again (or on a moved-from object).
  Result<Estimate3dResult> finish_and_release();

 private:
  struct Impl;
  explicit Algorithm4(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace delfs
