// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 4's driver: Step 0 (the meshes of the input points), then Steps 1a, 1b, 2a,
// 2b in order, recording the vertex count and time after each, within the budgets; one
// step at a time through Algorithm4 (algorithm4.h), or all at once through estimate_3d.
#include "delfs/estimate_3d.h"

#include "delfs/algorithm4.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "refine3d/mesh_3d.h"
#include "refine3d/steps.h"

namespace delfs {

namespace refine3d {

namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

}  // namespace refine3d

namespace {

/// finish() or finish_and_release() on a run whose mesh is gone.
Error run_released_error(const char* call) {
  return Error{PlcError::kRunReleased, "", 0, {},
               std::string(call) + " was called on an Algorithm4 whose mesh is gone (after "
               "finish_and_release(), or moved from); its result was returned then."};
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Algorithm4: the steps in order. Step 0 builds the meshes; every later step runs in the
// same StepContext (budgets count from the end of Step 0).

struct Algorithm4::Impl {
  Impl(const Plc3& plc, const Estimate3dOptions& options) : plc(plc), options(options) {
    result.step2a = options.step2a;
  }
  const Plc3& plc;
  Estimate3dOptions options;
  Estimate3dResult result;  // status, stop message and the steps so far
  std::unique_ptr<refine3d::Mesh3d> mesh;
  std::unique_ptr<refine3d::StepContext> ctx;
  std::size_t next = 0;     // index into kSteps of the step to run next
  bool stopped = false;
  bool released = false;    // finish_and_release() freed the mesh

  void record(const char* name, double seconds, std::size_t before) {
    StepSnapshot snap;
    snap.step = name;
    snap.vertices = mesh->vertex_count();
    snap.seconds = seconds;
    snap.inserted = mesh->vertex_count() - before;
    if (options.keep_snapshots) {
      snap.subsegments = mesh->subsegments();
      snap.face_triangles = mesh->face_triangles();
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

// A moved-from object (impl_ null) answers as one finished and released before any step.
bool Algorithm4::finished() const {
  return impl_ == nullptr || impl_->stopped || impl_->next >= kSteps.size();
}

const char* Algorithm4::next_step() const { return finished() ? "" : kSteps[impl_->next]; }

const char* Algorithm4::current_step() const {
  return impl_ == nullptr || impl_->next == 0 ? "" : kSteps[impl_->next - 1];
}

RunStatus Algorithm4::status() const { return impl_ == nullptr ? RunStatus::kComplete : impl_->result.status; }

bool Algorithm4::run_next_step() {
  if (finished()) return false;
  Impl& r = *impl_;
  const char* name = kSteps[r.next++];
  if (r.mesh == nullptr) {  // Step 0: the Delaunay meshes of the input points
    const auto t0 = std::chrono::steady_clock::now();
    r.mesh = std::make_unique<refine3d::Mesh3d>(r.plc);
    r.ctx = std::make_unique<refine3d::StepContext>(*r.mesh, r.options, r.result);
    r.record(name, refine3d::since(t0), 0);
    if (!r.mesh->precision_problem().empty()) {
      r.result.status = RunStatus::kPrecisionLimit;
      r.result.stop_message = r.mesh->precision_problem() +
                              " in Step 0: the input's features are too close for double "
                              "precision beside its extent";
      r.result.stopped_in_step = name;
      r.stopped = true;
    }
    return true;
  }
  using StepFn = void (*)(refine3d::StepContext&);
  const StepFn steps[] = {refine3d::step1a, refine3d::step1b, refine3d::step2a, refine3d::step2b};
  const std::size_t before = r.mesh->vertex_count();
  r.ctx->begin(name);
  steps[r.next - 2](*r.ctx);
  r.record(name, r.ctx->seconds(), before);
  if (r.ctx->stopped()) r.stopped = true;
  return true;
}

Estimate3dResult Algorithm4::snapshot(bool tetrahedra) const {
  if (impl_ == nullptr) return {};
  Estimate3dResult out = impl_->result;
  if (impl_->mesh != nullptr) impl_->mesh->export_result(out, tetrahedra);
  return out;
}

Result<Estimate3dResult> Algorithm4::finish() {
  if (impl_ == nullptr || impl_->released) return run_released_error("finish()");
  while (run_next_step()) {
  }
  Impl& r = *impl_;
  Estimate3dResult out = r.result;
  r.mesh->export_result(out, r.options.keep_tetrahedra);
  return out;
}

Result<Estimate3dResult> Algorithm4::finish_and_release() {
  if (impl_ == nullptr || impl_->released) return run_released_error("finish_and_release()");
  while (run_next_step()) {
  }
  Impl& r = *impl_;
  Estimate3dResult out = r.result;
  r.ctx.reset();
  r.mesh->release_into(out, r.options.keep_tetrahedra);
  r.mesh.reset();
  r.released = true;
  return out;
}

Result<Estimate3dResult> estimate_3d(const Plc3& plc, const Estimate3dOptions& options) {
  Result<Algorithm4> run = Algorithm4::start(plc, options);
  if (!run) return run.error();
  return run->finish_and_release();
}

}  // namespace delfs
