// SPDX-License-Identifier: GPL-3.0-or-later
/// \file validate_common.h
/// Private helpers shared by 2D and 3D validation: message text, bounding boxes for
/// candidate pairs, and picking which of several offending pairs to report.
#pragma once

#include <CGAL/Bbox_2.h>
#include <CGAL/Bbox_3.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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

inline Box2 point_box(const Point2& p, std::uint32_t info) {
  return Box2(CGAL::Bbox_2(p.x, p.y, p.x, p.y), info);
}
inline Box3 point_box(const Point3& p, std::uint32_t info) {
  return Box3(CGAL::Bbox_3(p.x, p.y, p.z, p.x, p.y, p.z), info);
}
inline CGAL::Bbox_2 bbox_of(const Point2& p) { return CGAL::Bbox_2(p.x, p.y, p.x, p.y); }
inline CGAL::Bbox_3 bbox_of(const Point3& p) { return CGAL::Bbox_3(p.x, p.y, p.z, p.x, p.y, p.z); }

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

}  // namespace delfs::validate_detail
