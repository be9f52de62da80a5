// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 4's driver: Step 0 (the meshes of the input points), then Steps 1a, 1b, 2a,
// 2b in order, recording the vertex count and time after each, within the budgets.
#include "delfs/estimate_3d.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "refine3d/mesh_3d.h"
#include "refine3d/steps.h"

namespace delfs {

namespace refine3d {

namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// "60 s", "0.5 s": the limit as the user wrote it, without std::to_string's six decimals.
std::string fmt_seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g s", s);
  return buffer;
}
}  // namespace

void StepContext::begin(const char* step) {
  step_ = step;
  start_ = std::chrono::steady_clock::now();
}

double StepContext::seconds() const { return since(start_); }

bool StepContext::may_insert(std::size_t queued) {
  if (mesh.vertex_count() >= options.max_vertices) {
    result.status = RunStatus::kVertexBudget;
    result.stopped_in_step = step_;
    result.stop_message = "vertex budget of " + std::to_string(options.max_vertices) +
                          " reached in Step " + step_ + " with " + std::to_string(queued) +
                          " simplices still queued";
    return false;
  }
  return (count_ & 63) != 0 || !time_up();
}

bool StepContext::poll() {
  if (stopped()) return false;
  return (++polls_ & 255) != 0 || !time_up();
}

bool StepContext::time_up() {
  if (options.time_limit_seconds <= 0 || since(run_start_) <= options.time_limit_seconds) return false;
  result.status = RunStatus::kTimeBudget;
  result.stopped_in_step = step_;
  result.stop_message = "time limit of " + fmt_seconds(options.time_limit_seconds) +
                        " reached in Step " + step_ + " with " + std::to_string(mesh.vertex_count()) +
                        " vertices";
  return true;
}

void StepContext::precision_stop(const std::string& what) {
  result.status = RunStatus::kPrecisionLimit;
  result.stopped_in_step = step_;
  result.stop_message = what + " rounds onto an existing vertex in Step " + std::string(step_) +
                        ": the input's features are too close for double precision";
}

void StepContext::inserted(std::size_t queued) {
  ++count_;
  if (options.progress && (count_ & 1023) == 0) {
    options.progress(Progress{step_, mesh.vertex_count(), queued, since(start_)});
  }
}

}  // namespace refine3d

Result<Estimate3dResult> estimate_3d(const Plc3& plc, const Estimate3dOptions& options) {
  if (plc.points.size() < 2) {
    return Error{PlcError::kNoPoints, plc.source, 0, {},
                 "the input has " + std::to_string(plc.points.size()) +
                     " point(s); local feature size needs at least two."};
  }
  Estimate3dResult result;
  result.step2a = options.step2a;
  const auto t0 = std::chrono::steady_clock::now();
  refine3d::Mesh3d mesh(plc);
  refine3d::StepContext ctx(mesh, options, result);

  auto record = [&](const char* name, double seconds, std::size_t before) {
    StepSnapshot snap;
    snap.step = name;
    snap.vertices = mesh.vertex_count();
    snap.seconds = seconds;
    snap.inserted = mesh.vertex_count() - before;
    if (options.keep_snapshots) {
      snap.subsegments = mesh.subsegments();
      snap.face_triangles = mesh.face_triangles();
    }
    result.steps.push_back(std::move(snap));
  };
  record("0", refine3d::since(t0), 0);

  using StepFn = void (*)(refine3d::StepContext&);
  const std::pair<const char*, StepFn> steps[] = {{"1a", refine3d::step1a},
                                                  {"1b", refine3d::step1b},
                                                  {"2a", refine3d::step2a},
                                                  {"2b", refine3d::step2b}};
  for (const auto& [name, run] : steps) {
    const std::size_t before = mesh.vertex_count();
    ctx.begin(name);
    run(ctx);
    record(name, ctx.seconds(), before);
    if (ctx.stopped()) break;
  }
  mesh.export_result(result, options.keep_tetrahedra);
  return result;
}

}  // namespace delfs
