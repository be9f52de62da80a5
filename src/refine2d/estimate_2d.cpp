// SPDX-License-Identifier: GPL-3.0-or-later
// The 2D driver: Step 0 (Delaunay triangulation of the input points), then the paper's
// Algorithm 2 loop with Algorithm 1's or Algorithm 3's rule.
#include "delfs/estimate_2d.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <queue>
#include <string>

#include "refine2d/mesh_2d.h"
#include "refine2d/rules.h"

namespace delfs {

const char* run_status_name(RunStatus status) {
  switch (status) {
    case RunStatus::kComplete: return "complete";
    case RunStatus::kVertexBudget: return "vertex-budget";
    case RunStatus::kTimeBudget: return "time-budget";
    case RunStatus::kPrecisionLimit: return "precision-limit";
  }
  return "unknown";
}

namespace {

using refine2d::Mesh2d;
using refine2d::Sub;
using refine2d::VertexIndex;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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

Result<Estimate2dResult> estimate_2d(const Plc2& plc, const Estimate2dOptions& options) {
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

  Estimate2dResult result;
  result.algorithm = options.algorithm;
  const auto t0 = Clock::now();
  Mesh2d mesh(plc);
  result.seconds_triangulate = seconds_since(t0);

  std::unique_ptr<refine2d::SegmentRule> rule;
  if (options.algorithm == Algorithm2d::kRuppert) {
    rule = std::make_unique<refine2d::Algorithm1Rule>();
  } else {
    rule = std::make_unique<refine2d::Algorithm3Rule>();
  }

  const auto t1 = Clock::now();
  std::priority_queue<SubEntry, std::vector<SubEntry>, LongestFirst> queue;
  auto push = [&](const Sub& s) {
    queue.push(SubEntry{CGAL::squared_distance(mesh.point(s.a), mesh.point(s.b)), s});
  };
  auto offer = [&](const Sub& s) {
    if (mesh.alive(s) && rule->is_unacceptable(mesh, s)) push(s);
  };
  // Queue all unacceptable simplices (each input segment is one subsegment now).
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    offer(Sub{plc.segments[s].a.value, plc.segments[s].b.value, SegmentId{s}});
  }
  const std::function<void(const Sub&)> offer_fn = offer;
  const std::function<void(const Sub&)> push_fn = push;
  std::size_t iterations = 0;
  while (!queue.empty()) {
    const SubEntry e = queue.top();
    queue.pop();
    // The popped subsegment may be gone (split) or fixed since it was queued.
    if (!mesh.alive(e.sub) || !rule->is_unacceptable(mesh, e.sub)) continue;
    if (mesh.vertex_count() >= options.max_vertices) {
      result.status = RunStatus::kVertexBudget;
      result.stop_message = "vertex budget of " + std::to_string(options.max_vertices) +
                            " reached in the refinement step after " +
                            std::to_string(result.splits) + " splits, with " +
                            std::to_string(queue.size() + 1) + " subsegments still queued";
      break;
    }
    if (options.time_limit_seconds > 0 && (++iterations & 255) == 0 &&
        seconds_since(t1) > options.time_limit_seconds) {
      result.status = RunStatus::kTimeBudget;
      char limit[32];
      std::snprintf(limit, sizeof limit, "%g s", options.time_limit_seconds);
      result.stop_message = "time limit of " + std::string(limit) +
                            " reached in the refinement step with " +
                            std::to_string(mesh.vertex_count()) + " vertices, after " +
                            std::to_string(result.splits) + " splits";
      break;
    }
    const VertexIndex m = mesh.split(e.sub);
    if (m == refine2d::kNoVertex) {
      result.status = RunStatus::kPrecisionLimit;
      result.stop_message = "the midpoint of a subsegment of segment " +
                            std::to_string(e.sub.segment.value + plc.first_id) +
                            " of length " +
                            std::to_string(std::sqrt(e.squared_length)) +
                            " rounds onto an existing vertex: the input's features are too "
                            "close for double precision";
      break;
    }
    ++result.splits;
    rule->requeue(mesh, m, e.sub, offer_fn, push_fn);
    if (options.progress && (result.splits & 4095) == 0) {
      options.progress(Progress{"refine", mesh.vertex_count(), queue.size(), seconds_since(t1)});
    }
  }
  result.seconds_refine = seconds_since(t1);
  mesh.export_result(result);
  return result;
}

}  // namespace delfs
