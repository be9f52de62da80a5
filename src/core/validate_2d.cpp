// SPDX-License-Identifier: GPL-3.0-or-later
// Validation of a 2D PLC (Triangle's .poly): every geometric decision is an exact
// predicate, and candidate pairs come from bounding boxes, so the cost is
// O(n log n + k) for k touching boxes. Refinement of an invalid PLC need not terminate,
// so this runs before any estimate.
#include <cmath>
#include <string>

#include "core/predicates.h"
#include "core/validate_common.h"
#include "delfs/validate.h"

namespace delfs {

using validate_detail::line_at;
using validate_detail::make_error;
using validate_detail::point_text;
using validate_detail::user_id;

std::optional<Error> validate(const Plc2& plc) {
  if (plc.points.empty()) {
    return make_error(plc, PlcError::kNoPoints, 0, {}, "the PLC has no points.");
  }
  for (std::uint32_t p = 0; p < plc.points.size(); ++p) {
    const Point2& q = plc.points[p];
    if (std::isfinite(q.x) && std::isfinite(q.y)) continue;
    return make_error(plc, PlcError::kNonFiniteCoordinate, line_at(plc.point_lines, p),
                      {user_id(plc, p)},
                      "point " + std::to_string(user_id(plc, p)) +
                          " has a non-finite coordinate " + point_text(q) + ".");
  }
  for (std::uint32_t p = 0; p < plc.points.size(); ++p) {
    const Point2& q = plc.points[p];
    for (double v : {q.x, q.y}) {
      if (validate_detail::coordinate_in_range(v)) continue;
      return make_error(plc, PlcError::kCoordinateOutOfRange, line_at(plc.point_lines, p),
                        {user_id(plc, p)},
                        "point " + std::to_string(user_id(plc, p)) + " " + point_text(q) +
                            " has a" + validate_detail::out_of_range_text(v));
    }
  }
  const std::size_t n = plc.points.size();
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    const Segment& seg = plc.segments[s];
    for (PointId end : {seg.a, seg.b}) {
      if (end.value < n) continue;
      return make_error(plc, PlcError::kIndexOutOfRange, seg.line,
                        {user_id(plc, s), user_id(plc, end.value)},
                        "segment " + std::to_string(user_id(plc, s)) + " refers to point " +
                            std::to_string(user_id(plc, end.value)) +
                            ", which does not exist (the points are numbered " +
                            std::to_string(plc.first_id) + " to " +
                            std::to_string(user_id(plc, static_cast<std::uint32_t>(n - 1))) +
                            ").");
    }
  }
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    const Segment& seg = plc.segments[s];
    if (seg.a != seg.b) continue;
    return make_error(plc, PlcError::kZeroLengthSegment, seg.line,
                      {user_id(plc, s), user_id(plc, seg.a.value)},
                      "segment " + std::to_string(user_id(plc, s)) + " joins point " +
                          std::to_string(user_id(plc, seg.a.value)) + " to itself.");
  }
  if (auto error = validate_detail::check_duplicate_points(plc)) return error;
  return validate_detail::check_segments(plc);
}

}  // namespace delfs
