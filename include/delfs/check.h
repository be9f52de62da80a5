// SPDX-License-Identifier: GPL-3.0-or-later
/// \file check.h
/// Checking any estimate against the brute-force oracle and the paper's theorem bounds.
/// This is `delfs check`: it takes a final vertex set (ours or another tool's, input points
/// first) and recomputes everything from the definitions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "delfs/oracle.h"
#include "delfs/plc.h"

namespace delfs {

/// One bound: ratio = estimate / reference must lie on the right side of `bound`.
struct BoundCheck {
  std::string name;          ///< e.g. "N(q0) >= lfs(q0)/2"
  double bound = 0;          ///< the constant (0.5, sqrt 2, ...)
  bool is_lower = true;      ///< ratio >= bound (lower) or ratio <= bound (upper)
  double worst_ratio = 0;    ///< the smallest (lower) or largest (upper) ratio seen
  std::int64_t worst_item = -1;  ///< the input point (user's numbering) attaining it
  double worst_estimate = 0, worst_reference = 0;
  bool holds = true;
};

struct CheckReport2d {
  std::size_t points = 0;
  std::vector<double> estimates;   ///< N(q0) per input point
  std::vector<double> lfs;         ///< oracle lfs(q0) per input point
  std::vector<BoundCheck> bounds;  ///< lower (1/2) and upper (sqrt 2)
  bool all_hold() const;
};

/// Relative slack for rounding in the computed distances (both sides are computed in
/// double from exact inputs): a ratio within 1e-9 of its bound counts as on it.
inline constexpr double kCheckSlack = 1e-9;

/// N(q0) for every input point from `vertices` (input points first, in input order; the
/// nearest neighbour found with a Delaunay triangulation of all vertices), lfs(q0) from the
/// oracle, and the Theorem 1/2/3 bounds lfs/2 <= N <= sqrt(2) lfs.
/// Precondition: vertices[i] == plc.points[i] for every input point i.
CheckReport2d check_2d(const Plc2& plc, const std::vector<Point2>& vertices);

/// Nearest-neighbour distance of each of the first `count` vertices among all `vertices`
/// (Delaunay triangulation; exact predicates, distances in double).
std::vector<double> nearest_neighbour_distances(const std::vector<Point2>& vertices,
                                                std::size_t count);

/// A subsegment of a checked 3D result and its reference values.
struct CheckedSubsegment3 {
  std::uint32_t a = 0, b = 0;  ///< vertex indices into the checked vertex list
  SegmentId segment;
  bool end_segment = false;
  double length = 0, fs_1 = 0, lfs = 0;
};

struct CheckReport3d {
  std::vector<CheckedSubsegment3> subsegments;
  /// Theorem 4: |s| >= fs_1/16 and |s| >= lfs/4 (each worst ratio reported; the theorem
  /// needs only one of the two per subsegment: `lower_holds`), Theorem 5: |s| <= sqrt(2)
  /// fs_1 and |s| <= 5/3 lfs. For each, `worst_item` is the subsegment index.
  std::vector<BoundCheck> bounds;  ///< fs_1/16, lfs/4, sqrt(2) fs_1, 5/3 lfs, in that order
  bool lower_holds = true;         ///< min(fs_1/16, lfs/4) <= |s| for every subsegment
  std::int64_t lower_worst_item = -1;
  double lower_worst_ratio = 0;    ///< min over s of |s| / min(fs_1/16, lfs/4)
  bool all_hold() const;
};

/// Forms the subsegments of every input segment from `vertices` (input points first, in
/// input order): the vertices lying on the segment (within 1e-9 of its length, a rounding
/// allowance for inserted points), sorted along it; then checks Theorems 4 and 5 with the
/// oracle. Errors (returned as a sentence in `problem`) when a vertex lies on two segments.
CheckReport3d check_3d(const Plc3& plc, const std::vector<Point3>& vertices, std::string& problem);

/// The same when the subsegments are known (a delfs result): no geometric matching.
CheckReport3d check_3d(const Plc3& plc, const std::vector<Point3>& vertices,
                       const std::vector<CheckedSubsegment3>& subsegments);

}  // namespace delfs
