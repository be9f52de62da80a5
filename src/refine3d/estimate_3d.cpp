// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 4's driver: the steps of refine3d::kSteps in order (Step 0, the meshes of the
// input points, then Steps 1a, 1b, 2a, 2b), recording the vertex count and time after
// each, within the budgets; one step at a time through Algorithm4 (algorithm4.h), or all at
// once through estimate_3d.
#include "delfs/estimate_3d.h"

#include "delfs/algorithm4.h"

#include <memory>
#include <string>

#include "core/run_steps.h"
#include "refine3d/mesh_3d.h"
#include "refine3d/steps.h"

namespace delfs {

namespace {

constexpr auto kStepNames = refine::step_names(refine3d::kSteps);


}  // namespace

// ---------------------------------------------------------------------------------------
// Algorithm4: the steps of refine3d::kSteps in order, all in one StepContext.

struct Algorithm4::Impl {
  Impl(const Plc3& plc, const Estimate3dOptions& options)
      : options(options), ctx(plc, this->options, result), steps(refine3d::kSteps) {
    result.step2a = options.step2a;
  }
  Estimate3dOptions options;
  Estimate3dResult result;  // status, stop message and the steps so far
  refine3d::StepContext ctx;
  refine::StepSequence<refine3d::StepContext, refine3d::kSteps.size()> steps;
  bool released = false;    // finish_and_release() freed the mesh

  void record(const char* name, double seconds, std::size_t before) {
    StepSnapshot snap;
    snap.step = name;
    snap.vertices = ctx.vertex_count();
    snap.seconds = seconds;
    snap.inserted = snap.vertices - before;
    if (options.keep_snapshots && ctx.mesh != nullptr) {
      snap.subsegments = ctx.mesh->subsegments();
      snap.face_triangles = ctx.mesh->face_triangles();
    }
    result.steps.push_back(std::move(snap));
  }
};

Algorithm4::Algorithm4(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Algorithm4::Algorithm4(Algorithm4&&) noexcept = default;
Algorithm4& Algorithm4::operator=(Algorithm4&&) noexcept = default;
Algorithm4::~Algorithm4() = default;

Result<Algorithm4> Algorithm4::start(const Plc3& plc, const Estimate3dOptions& options) {
  if (plc.points.size() < 2) {
    return Error{PlcError::kNoPoints, plc.source, 0, {},
                 "the input has " + std::to_string(plc.points.size()) +
                     " point(s); local feature size needs at least two."};
  }
  return Algorithm4(std::make_unique<Impl>(plc, options));
}

std::span<const char* const> Algorithm4::steps() { return kStepNames; }

// A moved-from object (impl_ null) answers as one finished and released before any step.
bool Algorithm4::finished() const { return impl_ == nullptr || impl_->steps.finished(impl_->ctx); }

const char* Algorithm4::next_step() const {
  return impl_ == nullptr ? "" : impl_->steps.next_step(impl_->ctx);
}

const char* Algorithm4::current_step() const { return impl_ == nullptr ? "" : impl_->steps.current_step(); }

RunStatus Algorithm4::status() const { return impl_ == nullptr ? RunStatus::kComplete : impl_->result.status; }

bool Algorithm4::run_next_step() {
  if (impl_ == nullptr) return false;
  Impl& r = *impl_;
  return r.steps.run_next(r.ctx, [&](const char* name, double seconds, std::size_t before) {
    r.record(name, seconds, before);
  });
}

Estimate3dResult Algorithm4::snapshot(bool tetrahedra) const {
  if (impl_ == nullptr) return {};
  Estimate3dResult out = impl_->result;
  if (impl_->ctx.mesh != nullptr) impl_->ctx.mesh->export_result(out, tetrahedra);
  return out;
}

Result<Estimate3dResult> Algorithm4::finish() {
  if (impl_ == nullptr || impl_->released) {
    return refine::run_released_error("an Algorithm4", "finish()");
  }
  while (run_next_step()) {
  }
  return snapshot(impl_->options.keep_tetrahedra);
}

Result<Estimate3dResult> Algorithm4::finish_and_release() {
  if (impl_ == nullptr || impl_->released) {
    return refine::run_released_error("an Algorithm4", "finish_and_release()");
  }
  while (run_next_step()) {
  }
  Impl& r = *impl_;
  Estimate3dResult out = r.result;
  if (r.ctx.mesh != nullptr) {
    r.ctx.mesh->release_into(out, r.options.keep_tetrahedra);
    r.ctx.mesh.reset();
  }
  r.released = true;
  return out;
}

Result<Estimate3dResult> estimate_3d(const Plc3& plc, const Estimate3dOptions& options) {
  Result<Algorithm4> run = Algorithm4::start(plc, options);
  if (!run) return run.error();
  return run->finish_and_release();
}

}  // namespace delfs
