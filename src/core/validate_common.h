// SPDX-License-Identifier: GPL-3.0-or-later
/// \file validate_common.h
/// Private helpers shared by 2D and 3D validation: message text, bounding boxes for
/// candidate pairs, and picking which of several offending pairs to report.
#pragma once

#include <CGAL/Bbox_2.h>
#include <CGAL/Bbox_3.h>
#include <CGAL/Intersections_2/Segment_2_Segment_2.h>
#include <CGAL/Intersections_3/Segment_3_Segment_3.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/predicates.h"
#include "delfs/error.h"
#include "delfs/plc.h"

namespace delfs::validate_detail {

/// Shortest text that reads back as the same double ("0.1", "1e-09", "nan").
inline std::string number_text(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

/// Two significant digits, for relative sizes in messages ("4.1e-06").
inline std::string rough_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2g", v);
  return buffer;
}

inline std::string point_text(const Point2& p) {
  return "(" + number_text(p.x) + ", " + number_text(p.y) + ")";
}
inline std::string point_text(const Point3& p) {
  return "(" + number_text(p.x) + ", " + number_text(p.y) + ", " + number_text(p.z) + ")";
}

/// The magnitudes a non-zero input coordinate may have (docs/ALGORITHMS.md §5, item 7):
/// inside them, coordinate differences, their squares and the fourth powers that
/// circumcentres and face frames are built from stay normal doubles, so no distance or
/// estimate overflows to infinity or underflows to zero.
inline constexpr double kSmallestCoordinate = 1e-50;
inline constexpr double kLargestCoordinate = 1e50;

/// Is v zero or of a magnitude from kSmallestCoordinate to kLargestCoordinate? (v finite.)
inline bool coordinate_in_range(double v) {
  const double a = v < 0 ? -v : v;
  return a == 0 || (a >= kSmallestCoordinate && a <= kLargestCoordinate);
}

/// The sentence's end for a coordinate outside that range, after "point 3 has ...".
inline std::string out_of_range_text(double v) {
  return std::string(" coordinate ") + number_text(v) + ", " +
         ((v < 0 ? -v : v) > kLargestCoordinate ? "too large" : "too small") +
         " for double precision arithmetic (non-zero coordinates must have magnitudes "
         "from 1e-50 to 1e50; scale the input).";
}

/// Line of record i, or 0 when the PLC was built in memory.
inline std::size_t line_at(const std::vector<std::size_t>& lines, std::size_t i) {
  return i < lines.size() ? lines[i] : 0;
}

/// Builds the Error for `plc` (any PLC type with `source`).
template <class Plc>
Error make_error(const Plc& plc, PlcError kind, std::size_t line, std::vector<std::int64_t> ids,
                 std::string message) {
  return Error{kind, plc.source, line, std::move(ids), std::move(message)};
}

/// Boxes carrying the index of what they bound. Explicit ids: box_intersection_d copies
/// and reorders its input, so ids from box addresses would not survive.
using Box2 = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::uint32_t,
                                                       CGAL::Box_intersection_d::ID_EXPLICIT>;
using Box3 = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::uint32_t,
                                                       CGAL::Box_intersection_d::ID_EXPLICIT>;

inline CGAL::Bbox_2 bbox_of(const Point2& p) { return CGAL::Bbox_2(p.x, p.y, p.x, p.y); }
inline CGAL::Bbox_3 bbox_of(const Point3& p) { return CGAL::Bbox_3(p.x, p.y, p.z, p.x, p.y, p.z); }
inline Box2 point_box(const Point2& p, std::uint32_t info) { return Box2(bbox_of(p), info); }
inline Box3 point_box(const Point3& p, std::uint32_t info) { return Box3(bbox_of(p), info); }

/// Closed boxes (the default topology), so that touching boxes are candidates too.
template <class Box, class Callback>
void box_pairs(std::vector<Box>& a, std::vector<Box>& b, Callback callback) {
  CGAL::box_intersection_d(a.begin(), a.end(), b.begin(), b.end(),
                           [&](const Box& x, const Box& y) { callback(x.info(), y.info()); });
}
template <class Box, class Callback>
void box_self_pairs(std::vector<Box>& boxes, Callback callback) {
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(),
                                [&](const Box& x, const Box& y) { callback(x.info(), y.info()); });
}

/// Keeps the offending pair that comes first in reading order, so that the report does
/// not depend on the order in which candidate pairs happen to be found. A pair is ranked
/// by its later record, then by its earlier one.
class FirstPair {
 public:
  void offer(std::uint32_t later, std::uint32_t earlier) {
    const auto key = std::make_pair(later, earlier);
    if (!best_ || key < *best_) best_ = key;
  }
  /// Two records of the same kind: the later one is the larger id.
  void offer_unordered(std::uint32_t x, std::uint32_t y) {
    offer(std::max(x, y), std::min(x, y));
  }
  bool found() const { return best_.has_value(); }
  std::uint32_t later() const { return best_->first; }
  std::uint32_t earlier() const { return best_->second; }

 private:
  std::optional<std::pair<std::uint32_t, std::uint32_t>> best_;
};

inline std::array<double, 2> coordinates(const Point2& p) { return {p.x, p.y}; }
inline std::array<double, 3> coordinates(const Point3& p) { return {p.x, p.y, p.z}; }

/// User-facing id of record i.
template <class Plc>
std::int64_t user_id(const Plc& plc, std::uint32_t i) {
  return static_cast<std::int64_t>(i) + plc.first_id;
}

/// kDuplicatePoint: sort by coordinates and compare neighbours exactly.
template <class Plc>
std::optional<Error> check_duplicate_points(const Plc& plc) {
  std::vector<std::uint32_t> order(plc.points.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const auto ca = coordinates(plc.points[a]), cb = coordinates(plc.points[b]);
    return ca != cb ? ca < cb : a < b;
  });
  FirstPair first;
  for (std::size_t i = 1, run = 0; i < order.size(); ++i) {
    if (coordinates(plc.points[order[i]]) == coordinates(plc.points[order[run]])) {
      first.offer(order[i], order[run]);  // within a run ids ascend: order[run] is the first
    } else {
      run = i;
    }
  }
  if (!first.found()) return std::nullopt;
  const std::uint32_t a = first.earlier(), b = first.later();
  return make_error(plc, PlcError::kDuplicatePoint, line_at(plc.point_lines, b),
                    {user_id(plc, a), user_id(plc, b)},
                    "points " + std::to_string(user_id(plc, a)) + " and " +
                        std::to_string(user_id(plc, b)) + " are at the same place " +
                        point_text(plc.points[a]) + ".");
}

/// How two distinct segments meet.
enum class Meeting {
  kNone,     ///< disjoint, or only a shared end (or the same two ends)
  kOverlap,  ///< collinear and sharing more than one point
  kCross,    ///< any other common point
};

/// Exact classification of segments u and v, with `at(PointId)` giving the CGAL point (2D,
/// or 3D; for points of one plane, their exact projection in a face frame). Points with
/// different ids are assumed to be at different places.
template <class At>
Meeting segment_meeting(const Segment& u, const Segment& v, At at) {
  using CPoint = std::decay_t<decltype(at(PointId{}))>;
  using CSegment = std::conditional_t<std::is_same_v<CPoint, CPoint2>, Kernel::Segment_2,
                                      Kernel::Segment_3>;
  const bool aa = u.a == v.a, ab = u.a == v.b, ba = u.b == v.a, bb = u.b == v.b;
  if ((aa && bb) || (ab && ba)) return Meeting::kNone;  // duplicates are reported apart
  if (aa || ab || ba || bb) {
    // One shared end p, other ends q and r: they overlap when q and r lie on the same
    // ray from p; otherwise they meet only at p.
    const PointId p = (aa || ab) ? u.a : u.b;
    const PointId q = (aa || ab) ? u.b : u.a;
    const PointId r = (aa || ba) ? v.b : v.a;
    const CPoint cp = at(p), cq = at(q), cr = at(r);
    return CGAL::collinear(cp, cq, cr) && !CGAL::collinear_are_ordered_along_line(cq, cp, cr)
               ? Meeting::kOverlap
               : Meeting::kNone;
  }
  const CPoint ua = at(u.a), ub = at(u.b), va = at(v.a), vb = at(v.b);
  if (!CGAL::do_intersect(CSegment(ua, ub), CSegment(va, vb))) return Meeting::kNone;
  return CGAL::collinear(ua, ub, va) && CGAL::collinear(ua, ub, vb) ? Meeting::kOverlap
                                                                    : Meeting::kCross;
}

template <class Plc>
std::string joins_text(const Plc& plc, std::uint32_t s) {
  const Segment& seg = plc.segments[s];
  return "segment " + std::to_string(user_id(plc, s)) + " joins points " +
         std::to_string(user_id(plc, seg.a.value)) + " and " +
         std::to_string(user_id(plc, seg.b.value));
}

/// The segment-level checks shared by 2D and 3D, in this order of kinds: kDuplicateSegment,
/// kSegmentsOverlap, kPointOnSegment, kSegmentsCross. Candidates come from bounding boxes;
/// every decision is an exact predicate on the input coordinates. Preconditions: ids in
/// range, no zero-length segment, no duplicate point.
template <class Plc>
std::optional<Error> check_segments(const Plc& plc) {
  using PointType = std::decay_t<decltype(plc.points[0])>;
  using CPoint = decltype(to_cgal(std::declval<PointType>()));
  using Box = std::conditional_t<std::is_same_v<PointType, Point2>, Box2, Box3>;
  const auto& segments = plc.segments;
  auto at = [&](PointId id) -> CPoint { return to_cgal(plc.points[id.value]); };
  auto seg_line = [&](std::uint32_t s) { return segments[s].line; };

  // Duplicate segments: the same unordered pair of ends.
  {
    std::vector<std::uint32_t> order(segments.size());
    for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](std::uint32_t s) {
      return std::make_pair(std::min(segments[s].a, segments[s].b),
                            std::max(segments[s].a, segments[s].b));
    };
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return key(a) != key(b) ? key(a) < key(b) : a < b;
    });
    FirstPair first;
    for (std::size_t i = 1, run = 0; i < order.size(); ++i) {
      if (key(order[i]) == key(order[run])) {
        first.offer(order[i], order[run]);
      } else {
        run = i;
      }
    }
    if (first.found()) {
      const std::uint32_t a = first.earlier(), b = first.later();
      const Segment& seg = segments[a];
      return make_error(plc, PlcError::kDuplicateSegment, std::max(seg_line(a), seg_line(b)),
                        {user_id(plc, a), user_id(plc, b)},
                        "segments " + std::to_string(user_id(plc, a)) + " and " +
                            std::to_string(user_id(plc, b)) + " both join points " +
                            std::to_string(user_id(plc, seg.a.value)) + " and " +
                            std::to_string(user_id(plc, seg.b.value)) + ".");
    }
  }

  std::vector<Box> segment_boxes;
  segment_boxes.reserve(segments.size());
  for (std::uint32_t s = 0; s < segments.size(); ++s) {
    segment_boxes.emplace_back(
        bbox_of(plc.points[segments[s].a.value]) + bbox_of(plc.points[segments[s].b.value]), s);
  }

  // Pairs of segments meeting other than at a shared end.
  FirstPair overlap, cross;
  box_self_pairs(segment_boxes, [&](std::uint32_t s, std::uint32_t t) {
    switch (segment_meeting(segments[s], segments[t], at)) {
      case Meeting::kOverlap: overlap.offer_unordered(s, t); break;
      case Meeting::kCross: cross.offer_unordered(s, t); break;
      case Meeting::kNone: break;
    }
  });
  auto report_pair = [&](PlcError kind, const FirstPair& pair, const char* verb) {
    const std::uint32_t s = pair.earlier(), t = pair.later();
    return make_error(plc, kind, std::max(seg_line(s), seg_line(t)),
                      {user_id(plc, s), user_id(plc, t)},
                      "segments " + std::to_string(user_id(plc, s)) + " and " +
                          std::to_string(user_id(plc, t)) + " " + verb + " (" +
                          joins_text(plc, s) + ", " + joins_text(plc, t) + ").");
  };
  // An overlap always also puts an end of one segment inside the other; it is reported
  // as the overlap, which says more.
  if (overlap.found()) return report_pair(PlcError::kSegmentsOverlap, overlap, "overlap");

  // An input point strictly inside a segment.
  {
    std::vector<Box> point_boxes;
    point_boxes.reserve(plc.points.size());
    for (std::uint32_t p = 0; p < plc.points.size(); ++p) {
      point_boxes.push_back(point_box(plc.points[p], p));
    }
    FirstPair first;  // (segment, point): segments come after points in every format
    box_pairs(point_boxes, segment_boxes, [&](std::uint32_t p, std::uint32_t s) {
      const Segment& seg = segments[s];
      if (seg.a.value == p || seg.b.value == p) return;
      const CPoint a = at(seg.a), b = at(seg.b), q = to_cgal(plc.points[p]);
      if (CGAL::collinear(a, q, b) && CGAL::collinear_are_strictly_ordered_along_line(a, q, b)) {
        first.offer(s, p);
      }
    });
    if (first.found()) {
      const std::uint32_t s = first.later(), p = first.earlier();
      return make_error(plc, PlcError::kPointOnSegment,
                        std::max(line_at(plc.point_lines, p), seg_line(s)),
                        {user_id(plc, p), user_id(plc, s)},
                        "point " + std::to_string(user_id(plc, p)) + " lies inside segment " +
                            std::to_string(user_id(plc, s)) + ", which joins points " +
                            std::to_string(user_id(plc, segments[s].a.value)) + " and " +
                            std::to_string(user_id(plc, segments[s].b.value)) + ".");
    }
  }

  if (cross.found()) return report_pair(PlcError::kSegmentsCross, cross, "cross");
  return std::nullopt;
}

}  // namespace delfs::validate_detail
