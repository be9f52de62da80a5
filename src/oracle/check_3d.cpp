// SPDX-License-Identifier: GPL-3.0-or-later
// Checking a 3D result against Theorems 4 and 5 (Section 5) with the brute-force oracle:
//   min(fs_1(s)/16, lfs(s)/4) <= |s| <= min(sqrt(2) fs_1(s), 5/3 lfs(s))
// for every subsegment s. A result from another tool comes as bare vertices, so its
// subsegments are recovered geometrically: the vertices lying on each input segment,
// sorted along it.
#include <CGAL/Bbox_3.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/predicates.h"
#include "core/vec3.h"
#include "delfs/check.h"
#include "delfs/estimate_3d.h"

namespace delfs {

namespace {

/// A vertex counts as lying on an input segment when it is within this fraction of the
/// segment's length of it: inserted points are rounded to doubles, so they are almost
/// never exactly on the segment. The same fraction pads the segment's box.
constexpr double kOnSegmentTolerance = 1e-9;

using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t,
                                                      CGAL::Box_intersection_d::ID_EXPLICIT>;

void record(BoundCheck& b, double estimate, double reference, std::int64_t item) {
  const double ratio = estimate / reference;
  const bool worse =
      b.worst_item < 0 || (b.is_lower ? ratio < b.worst_ratio : ratio > b.worst_ratio);
  if (worse) {
    b.worst_ratio = ratio;
    b.worst_item = item;
    b.worst_estimate = estimate;
    b.worst_reference = reference;
  }
  const bool ok =
      b.is_lower ? ratio >= b.bound * (1 - kCheckSlack) : ratio <= b.bound * (1 + kCheckSlack);
  if (!ok) b.holds = false;
}

using vec3::squared_distance;

// Where along segment [a, b] the projection of p falls: 0 at a, 1 at b.
double parameter_along(const Point3& a, const Point3& b, const Point3& p) {
  const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  return ((p.x - a.x) * dx + (p.y - a.y) * dy + (p.z - a.z) * dz) / (dx * dx + dy * dy + dz * dz);
}

}  // namespace

bool CheckReport3d::all_hold() const {
  // bounds[0] and bounds[1] are informative: Theorem 4 needs only one of them per
  // subsegment, which is `lower_holds`.
  return lower_holds && bounds.size() == 4 && bounds[2].holds && bounds[3].holds;
}

CheckReport3d check_3d(const Plc3& plc, const std::vector<Point3>& vertices,
                       const std::vector<CheckedSubsegment3>& subsegments) {
  CheckReport3d report;
  BoundCheck lower_fs1{"|s| >= fs_1/16", 1.0 / 16, true};
  BoundCheck lower_lfs{"|s| >= lfs/4", 1.0 / 4, true};
  BoundCheck upper_fs1{"|s| <= sqrt(2) fs_1", std::numbers::sqrt2, false};
  BoundCheck upper_lfs{"|s| <= 5/3 lfs", 5.0 / 3, false};
  report.subsegments = subsegments;
  if (!subsegments.empty()) {
    const Oracle oracle(plc);
    const std::size_t input_points = plc.points.size();
    for (std::size_t i = 0; i < report.subsegments.size(); ++i) {
      CheckedSubsegment3& s = report.subsegments[i];
      const Point3& a = vertices[s.a];
      const Point3& b = vertices[s.b];
      s.end_segment = is_end_segment(s.a, s.b, input_points);
      s.length = std::sqrt(squared_distance(a, b));
      s.fs_1 = oracle.fs_1(a, b, s.end_segment).value;
      s.lfs = oracle.lfs(a, b).value;
      const auto item = static_cast<std::int64_t>(i);
      record(lower_fs1, s.length, s.fs_1, item);
      record(lower_lfs, s.length, s.lfs, item);
      record(upper_fs1, s.length, s.fs_1, item);
      record(upper_lfs, s.length, s.lfs, item);
      // Theorem 4 as stated: the smaller of the two lower bounds.
      const double ratio = s.length / std::min(s.fs_1 / 16, s.lfs / 4);
      if (report.lower_worst_item < 0 || ratio < report.lower_worst_ratio) {
        report.lower_worst_ratio = ratio;
        report.lower_worst_item = item;
      }
      if (ratio < 1 - kCheckSlack) report.lower_holds = false;
    }
  }
  report.bounds = {lower_fs1, lower_lfs, upper_fs1, upper_lfs};
  return report;
}

CheckReport3d check_3d(const Plc3& plc, const std::vector<Point3>& vertices, std::string& problem) {
  problem.clear();
  const std::size_t input_points = plc.points.size();
  if (vertices.size() < input_points) {
    problem = "the checked result has " + std::to_string(vertices.size()) +
              " vertices, fewer than the " + std::to_string(input_points) +
              " input points it must start with.";
    return check_3d(plc, vertices, std::vector<CheckedSubsegment3>{});
  }

  // Candidate (vertex, segment) pairs from box intersection: a point box against the
  // segment's box padded by the tolerance, so that no vertex within it is missed and no
  // all-pairs scan is needed.
  std::vector<Box> segment_boxes;
  segment_boxes.reserve(plc.segments.size());
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    const Point3& a = plc.points[plc.segments[s].a.value];
    const Point3& b = plc.points[plc.segments[s].b.value];
    const double pad = kOnSegmentTolerance * std::sqrt(squared_distance(a, b));
    const CGAL::Bbox_3 box(std::min(a.x, b.x) - pad, std::min(a.y, b.y) - pad,
                           std::min(a.z, b.z) - pad, std::max(a.x, b.x) + pad,
                           std::max(a.y, b.y) + pad, std::max(a.z, b.z) + pad);
    segment_boxes.emplace_back(box, s);
  }
  std::vector<Box> vertex_boxes;
  vertex_boxes.reserve(vertices.size() - input_points);
  for (std::size_t v = input_points; v < vertices.size(); ++v) {
    const Point3& p = vertices[v];
    vertex_boxes.emplace_back(CGAL::Bbox_3(p.x, p.y, p.z, p.x, p.y, p.z),
                              static_cast<std::uint32_t>(v));
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> on_segment;  // (vertex, segment)
  CGAL::box_intersection_d(
      vertex_boxes.begin(), vertex_boxes.end(), segment_boxes.begin(), segment_boxes.end(),
      [&](const Box& vertex_box, const Box& segment_box) {
        const std::uint32_t v = vertex_box.info(), s = segment_box.info();
        const Segment& seg = plc.segments[s];
        const CPoint3 a = to_cgal(plc.points[seg.a.value]), b = to_cgal(plc.points[seg.b.value]);
        // A tolerance test by definition (rounded points), so a computed distance is
        // compared with a computed length; both are squared the same way.
        const double squared_distance =
            CGAL::squared_distance(to_cgal(vertices[v]), Kernel::Segment_3(a, b));
        const double allowed =
            kOnSegmentTolerance * kOnSegmentTolerance * CGAL::squared_distance(a, b);
        if (squared_distance <= allowed) on_segment.emplace_back(v, s);
      });
  std::sort(on_segment.begin(), on_segment.end());

  // A vertex on two segments is near their shared end or a crossing: the result is not a
  // refinement of this PLC's segments, and its subsegments cannot be told apart.
  for (std::size_t i = 1; i < on_segment.size(); ++i) {
    if (on_segment[i].first != on_segment[i - 1].first) continue;
    const std::uint32_t v = on_segment[i].first;
    problem = "vertex " + std::to_string(v + plc.first_id) + " lies on input segments " +
              std::to_string(on_segment[i - 1].second + plc.first_id) + " and " +
              std::to_string(on_segment[i].second + plc.first_id) +
              " (within 1e-9 of their lengths), so its subsegments are ambiguous.";
    return check_3d(plc, vertices, std::vector<CheckedSubsegment3>{});
  }

  // Each segment's vertices in order along it, between its two input ends.
  std::vector<std::vector<std::pair<double, std::uint32_t>>> along(plc.segments.size());
  for (const auto& [v, s] : on_segment) {
    const Segment& seg = plc.segments[s];
    along[s].emplace_back(
        parameter_along(plc.points[seg.a.value], plc.points[seg.b.value], vertices[v]), v);
  }
  std::vector<CheckedSubsegment3> subsegments;
  subsegments.reserve(plc.segments.size() + on_segment.size());
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    std::sort(along[s].begin(), along[s].end());
    std::uint32_t previous = plc.segments[s].a.value;
    for (const auto& [t, v] : along[s]) {
      subsegments.push_back(CheckedSubsegment3{previous, v, SegmentId{s}});
      previous = v;
    }
    subsegments.push_back(CheckedSubsegment3{previous, plc.segments[s].b.value, SegmentId{s}});
  }
  return check_3d(plc, vertices, subsegments);
}

}  // namespace delfs
