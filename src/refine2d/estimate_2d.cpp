// SPDX-License-Identifier: GPL-3.0-or-later
// The 2D driver: Step 0 (Delaunay triangulation of the input points), then one refinement
// level (Algorithm 1's or Algorithm 3's rule) driven by the engine (core/refinement.h).
#include "delfs/estimate_2d.h"

#include "delfs/refinement_2d.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "core/longest_first.h"
#include "core/refinement.h"
#include "core/run_steps.h"
#include "refine2d/mesh_2d.h"
#include "refine2d/rules.h"

namespace delfs {

namespace {

using refine2d::Mesh2d;
using refine2d::Sub;
using refine2d::VertexIndex;

// Angular order of directions from q (exact): upper half-plane first, then by orientation.
bool direction_before(const CPoint2& q, const CPoint2& a, const CPoint2& b) {
  auto lower = [&](const CPoint2& p) {
    const auto cy = CGAL::compare(p.y(), q.y());
    return cy == CGAL::SMALLER || (cy == CGAL::EQUAL && CGAL::compare(p.x(), q.x()) == CGAL::SMALLER);
  };
  const bool la = lower(a), lb = lower(b);
  if (la != lb) return lb;
  return CGAL::orientation(q, a, b) == CGAL::LEFT_TURN;
}

double angle_degrees(const CPoint2& q, const CPoint2& a, const CPoint2& b) {
  const double ax = a.x() - q.x(), ay = a.y() - q.y(), bx = b.x() - q.x(), by = b.y() - q.y();
  return std::atan2(std::abs(ax * by - ay * bx), ax * bx + ay * by) * 180.0 / std::numbers::pi;
}

/// Algorithm 1's or Algorithm 3's subsegments as a refinement level (core/refinement.h):
/// longest first; the rule says what is unacceptable and what an insertion re-queues; the
/// action is the midpoint; every split is safe (no veto).
class SubsegmentLevel2d : public LongestFirstLevel<Mesh2d> {
 public:
  SubsegmentLevel2d(Mesh2d& mesh, const refine2d::SegmentRule& rule)
      : LongestFirstLevel(mesh), rule_(rule), offer_([this](const Sub& s) { offer(s); }),
        push_([this](const Sub& s) { queue_.push(s); }) {}

  /// Every input segment (one subsegment each before refinement), tested in full.
  bool scan(refine::RunControl& run) {
    const Plc2& plc = mesh_.plc();
    for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
      if (!run.poll(mesh_.vertex_count())) return false;
      offer(Sub{plc.segments[s].a.value, plc.segments[s].b.value, SegmentId{s}});
    }
    return true;
  }

  bool is_unacceptable(const Element& e) const {
    return mesh_.alive(e.sub) && rule_.is_unacceptable(mesh_, e.sub);
  }
  VertexIndex insert(const Element& e) { return mesh_.split(e.sub); }
  std::string describe(const Element& e) const {
    return "the midpoint of a subsegment of segment " +
           std::to_string(e.sub.segment.value + mesh_.plc().first_id);
  }
  void after_insertion(const Element& e, VertexIndex m) { rule_.requeue(mesh_, m, e.sub, offer_, push_); }

 private:
  void offer(const Sub& s) {
    if (mesh_.alive(s) && rule_.is_unacceptable(mesh_, s)) queue_.push(s);
  }

  const refine2d::SegmentRule& rule_;
  const std::function<void(const Sub&)> offer_, push_;
};

}  // namespace

SmallestAngle smallest_input_angle(const Plc2& plc) {
  SmallestAngle best;
  std::vector<std::vector<SegmentId>> at(plc.points.size());
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    at[plc.segments[s].a.value].push_back(SegmentId{s});
    at[plc.segments[s].b.value].push_back(SegmentId{s});
  }
  for (std::uint32_t q = 0; q < plc.points.size(); ++q) {
    auto& segs = at[q];
    if (segs.size() < 2) continue;
    const CPoint2 cq = to_cgal(plc.points[q]);
    auto other = [&](SegmentId s) {
      const Segment& seg = plc.segments[s.value];
      return to_cgal(plc.points[seg.a.value == q ? seg.b.value : seg.a.value]);
    };
    std::sort(segs.begin(), segs.end(), [&](SegmentId x, SegmentId y) {
      return direction_before(cq, other(x), other(y));
    });
    // The smallest angle at q is between two angular neighbours.
    for (std::size_t i = 0; i < segs.size(); ++i) {
      if (segs.size() == 2 && i == 1) break;
      const SegmentId s = segs[i], t = segs[(i + 1) % segs.size()];
      const CPoint2 a = other(s), b = other(t);
      const bool acute = CGAL::angle(a, cq, b) == CGAL::ACUTE;
      const double deg = angle_degrees(cq, a, b);
      // An exactly acute angle is reported as under 90 even if rounding says 90.0.
      const double shown = acute ? std::min(deg, std::nextafter(90.0, 0.0)) : std::max(deg, 90.0);
      if (shown < best.degrees) best = SmallestAngle{shown, PointId{q}, s, t};
    }
  }
  return best;
}

namespace {

using StepContext2d = refine::RunContext<Plc2, Estimate2dOptions, Estimate2dResult, Mesh2d>;

/// Step 0: the Delaunay triangulation of the input points. A cancel while the points go
/// in leaves no mesh (the result holds no vertices, as before Step 0).
void step0(StepContext2d& ctx) {
  refine::RunControl& run = ctx.run;
  ctx.mesh = std::make_unique<Mesh2d>(ctx.plc, [&run] { return run.poll_cancel(0); });
  if (!ctx.mesh->has_all_points()) ctx.mesh.reset();
  ctx.run.start_time_limit();
}

/// The refinement: Algorithm 1's or Algorithm 3's rule as one level.
void refine_step(StepContext2d& ctx) {
  std::unique_ptr<refine2d::SegmentRule> rule;
  if (ctx.options.algorithm == Algorithm2d::kRuppert) {
    rule = std::make_unique<refine2d::Algorithm1Rule>();
  } else {
    rule = std::make_unique<refine2d::Algorithm3Rule>();
  }
  SubsegmentLevel2d level(*ctx.mesh, *rule);
  refine::refine(ctx.run, level);
}

/// The 2D steps in the order they run: the one list of them.
constexpr std::array<refine::Step<StepContext2d>, 2> kSteps = {{
    {"0", "Step 0", step0}, {"refine", "the refinement step", refine_step}}};
constexpr auto kStepNames = refine::step_names(kSteps);


}  // namespace

struct Refinement2d::Impl {
  Impl(const Plc2& plc, const Estimate2dOptions& options)
      : options(options), ctx(plc, this->options, result), steps(kSteps) {
    result.algorithm = options.algorithm;
  }
  Estimate2dOptions options;
  Estimate2dResult result;  // status, stop message and the steps so far
  StepContext2d ctx;
  refine::StepSequence<StepContext2d, kSteps.size()> steps;
  bool released = false;    // finish_and_release() freed the mesh
};

Refinement2d::Refinement2d(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Refinement2d::Refinement2d(Refinement2d&&) noexcept = default;
Refinement2d& Refinement2d::operator=(Refinement2d&&) noexcept = default;
Refinement2d::~Refinement2d() = default;

Result<Refinement2d> Refinement2d::start(const Plc2& plc, const Estimate2dOptions& options) {
  if (plc.points.size() < 2) {
    return Error{PlcError::kNoPoints, plc.source, 0, {},
                 "the input has " + std::to_string(plc.points.size()) +
                     " point(s); local feature size needs at least two."};
  }
  if (options.algorithm == Algorithm2d::kRuppert && !options.force) {
    const SmallestAngle angle = smallest_input_angle(plc);
    if (angle.degrees < 90.0) {
      const Segment& s = plc.segments[angle.first.value];
      const Segment& t = plc.segments[angle.second.value];
      char deg[32];
      std::snprintf(deg, sizeof deg, "%.4g", angle.degrees);
      return Error{PlcError::kAcuteInputAngle, plc.source, std::max(s.line, t.line),
                   {static_cast<std::int64_t>(angle.first.value) + plc.first_id,
                    static_cast<std::int64_t>(angle.second.value) + plc.first_id},
                   "segments " + std::to_string(angle.first.value + plc.first_id) + " and " +
                       std::to_string(angle.second.value + plc.first_id) + " meet at point " +
                       std::to_string(angle.apex.value + plc.first_id) + " at " + deg +
                       " degrees; Algorithm 1 (--algorithm ruppert) needs angles of at least "
                       "90 degrees (use --algorithm lfs, or --force to run anyway)."};
    }
  }

  return Refinement2d(std::make_unique<Impl>(plc, options));
}

std::span<const char* const> Refinement2d::steps() { return kStepNames; }

// A moved-from object (impl_ null) answers as one finished and released before any step.
bool Refinement2d::finished() const { return impl_ == nullptr || impl_->steps.finished(impl_->ctx); }
const char* Refinement2d::next_step() const {
  return impl_ == nullptr ? "" : impl_->steps.next_step(impl_->ctx);
}
const char* Refinement2d::current_step() const { return impl_ == nullptr ? "" : impl_->steps.current_step(); }
RunStatus Refinement2d::status() const { return impl_ == nullptr ? RunStatus::kComplete : impl_->result.status; }

bool Refinement2d::run_next_step() {
  if (impl_ == nullptr) return false;
  Impl& r = *impl_;
  return r.steps.run_next(r.ctx, [&](const char* name, double seconds, std::size_t before) {
    const std::size_t vertices = r.ctx.vertex_count();
    r.result.steps.push_back(StepRecord{name, vertices, seconds, vertices - before});
  });
}

Estimate2dResult Refinement2d::snapshot() const {
  if (impl_ == nullptr) return {};
  Estimate2dResult out = impl_->result;
  if (impl_->ctx.mesh != nullptr) impl_->ctx.mesh->export_result(out);
  return out;
}

Result<Estimate2dResult> Refinement2d::finish() {
  if (impl_ == nullptr || impl_->released) {
    return refine::run_released_error("a Refinement2d", "finish()");
  }
  while (run_next_step()) {
  }
  return snapshot();
}

Result<Estimate2dResult> Refinement2d::finish_and_release() {
  if (impl_ == nullptr || impl_->released) {
    return refine::run_released_error("a Refinement2d", "finish_and_release()");
  }
  while (run_next_step()) {
  }
  Estimate2dResult out = impl_->result;
  if (impl_->ctx.mesh != nullptr) {
    impl_->ctx.mesh->release_into(out);
    impl_->ctx.mesh.reset();
  }
  impl_->released = true;
  return out;
}

Result<Estimate2dResult> estimate_2d(const Plc2& plc, const Estimate2dOptions& options) {
  Result<Refinement2d> run = Refinement2d::start(plc, options);
  if (!run) return run.error();
  return run->finish_and_release();
}

}  // namespace delfs
