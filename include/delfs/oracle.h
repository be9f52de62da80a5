// SPDX-License-Identifier: GPL-3.0-or-later
/// \file oracle.h
/// The brute-force oracle: local feature size and its relatives computed from their
/// definitions (paper, Definitions 2 and 3; docs/ALGORITHMS.md §3), for checking results.
/// It is what "what users do today" costs: no Delaunay information, only distances, with
/// a bounding-volume hierarchy so that each query visits features nearest first and stops
/// as soon as no farther pair can improve the answer.
///
/// Features are the input points, the input segments (closed) and, in 3D, the input faces
/// (closed; non-convex faces and faces with holes are split into triangles, which are
/// pieces of one feature). Two features are disjoint exactly when their point sets (the
/// input points lying on them) share no point; this is combinatorial, no distance is used.
/// A 2D PLC is embedded in the plane z = 0.
///
/// Definitions, for a point x and closed sets:
/// - lfs(x): radius of the smallest closed ball centred at x meeting two disjoint features
///   (all dimensions: points, segments, faces). In 2D lfs = lfs_1.
/// - lfs_1(x): the same with features of dimension <= 1 only (points, segments).
/// - mfs_1(x): the smallest ball meeting two *distinct* features of dimension <= 1.
/// - On a segment s = [a, b]: f(s) = inf over x in s of f(x). The inner problem per pair
///   of features, min over x in s of max(dist(x, F), dist(x, G)), is convex in x.
/// - fs_1(s) = lfs_1(s) for an end segment (an end is an input point), mfs_1(s) otherwise.
/// No value is squared. All values are distances in model units.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "delfs/plc.h"

namespace delfs {

/// Which input feature.
struct FeatureRef {
  enum class Kind : std::uint8_t { kPoint, kSegment, kFace };
  Kind kind = Kind::kPoint;
  std::uint32_t id = 0;  ///< PointId / SegmentId / FaceId value (0-based)
  bool operator==(const FeatureRef&) const = default;
};

/// A value and the pair of features that attains it.
struct OracleValue {
  double value = 0;     ///< the feature size (a distance, not squared)
  FeatureRef first;     ///< the nearer feature of the attaining pair
  FeatureRef second;    ///< the farther one
  Point3 where;         ///< the point x (on the query segment, or the query point) attaining it
};

/// How the oracle finds the features near a query. Both give the same values (the test
/// suite compares them); kNone is the plain brute force, every feature measured at every
/// query, kept as the reference "what users do today" of the benchmarks.
enum class OracleIndex {
  kBvh,   ///< a bounding-volume hierarchy, searched best-first (the default)
  kNone,  ///< no index: the distance to every feature, then the same best-first walk
};

class Oracle {
 public:
  /// Preconditions: the PLC is valid (validate() returned no error); for Plc3,
  /// build_topology has been called.
  explicit Oracle(const Plc2& plc, OracleIndex index = OracleIndex::kBvh);
  explicit Oracle(const Plc3& plc, OracleIndex index = OracleIndex::kBvh);
  ~Oracle();
  Oracle(Oracle&&) noexcept;
  Oracle& operator=(Oracle&&) noexcept;

  // At a point.
  OracleValue lfs(const Point3& x) const;
  OracleValue lfs_1(const Point3& x) const;
  OracleValue mfs_1(const Point3& x) const;

  // Infimum over a segment [a, b] (a subsegment of some input segment, or any segment).
  OracleValue lfs(const Point3& a, const Point3& b) const;
  OracleValue lfs_1(const Point3& a, const Point3& b) const;
  OracleValue mfs_1(const Point3& a, const Point3& b) const;
  /// fs_1 of a subsegment: lfs_1 if `end_segment`, else mfs_1 (Definition 3).
  OracleValue fs_1(const Point3& a, const Point3& b, bool end_segment) const;

  /// lfs at input point `p` (convenience for the 2D theorems).
  OracleValue lfs_at_point(PointId p) const;

  std::size_t feature_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace delfs
