// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the brute-force oracle (oracle.h): hand-made PLCs with closed-form answers,
// transformation invariance, and many seeded random PLCs compared against an independent
// all-pairs brute force written here (own distance code, dense sampling on segments).

#include "delfs/oracle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "core/face_geometry.h"
#include "core/predicates.h"

namespace delfs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kDegree = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------
// Building PLCs.

Plc2 make_plc2(std::vector<Point2> points, const std::vector<std::array<std::uint32_t, 2>>& segments) {
  Plc2 plc;
  plc.points = std::move(points);
  for (const auto& s : segments) plc.segments.push_back({PointId{s[0]}, PointId{s[1]}});
  return plc;
}

using PolygonIds = std::vector<std::uint32_t>;

struct FaceSpec {
  std::vector<PolygonIds> polygons;
  std::vector<Point3> holes;
};

Plc3 make_plc3(std::vector<Point3> points, const std::vector<FaceSpec>& faces,
               const std::vector<std::array<std::uint32_t, 2>>& free_segments = {}) {
  Plc3 plc;
  plc.points = std::move(points);
  for (const auto& s : free_segments) plc.segments.push_back({PointId{s[0]}, PointId{s[1]}});
  for (const FaceSpec& spec : faces) {
    Face3 face;
    for (const PolygonIds& ids : spec.polygons) {
      Polygon3 polygon;
      for (std::uint32_t id : ids) polygon.corners.push_back(PointId{id});
      face.polygons.push_back(polygon);
    }
    face.holes = spec.holes;
    plc.faces.push_back(face);
  }
  build_topology(plc);
  return plc;
}

/// The square [x0, x1] x [y0, y1] at height z as four points appended to `points`;
/// returns the face's corner ids.
PolygonIds add_square(std::vector<Point3>& points, double x0, double y0, double x1, double y1,
                      double z) {
  const auto base = static_cast<std::uint32_t>(points.size());
  points.push_back({x0, y0, z});
  points.push_back({x1, y0, z});
  points.push_back({x1, y1, z});
  points.push_back({x0, y1, z});
  return {base, base + 1, base + 2, base + 3};
}

// ---------------------------------------------------------------------------------------
// The independent brute force: every pair of features, own distance code.

Point3 minus(const Point3& u, const Point3& v) { return {u.x - v.x, u.y - v.y, u.z - v.z}; }
double inner(const Point3& u, const Point3& v) { return u.x * v.x + u.y * v.y + u.z * v.z; }
Point3 plus_scaled(const Point3& a, const Point3& u, double s) {
  return {a.x + s * u.x, a.y + s * u.y, a.z + s * u.z};
}
double length(const Point3& u) { return std::sqrt(inner(u, u)); }

double brute_point_segment(const Point3& p, const Point3& a, const Point3& b) {
  const Point3 ab = minus(b, a);
  double t = inner(minus(p, a), ab) / inner(ab, ab);
  t = std::clamp(t, 0.0, 1.0);
  return length(minus(p, plus_scaled(a, ab, t)));
}

/// Closest point on a triangle by its Voronoi regions (vertex, edge, interior).
Point3 brute_closest_on_triangle(const Point3& p, const Point3& a, const Point3& b,
                                 const Point3& c) {
  const Point3 ab = minus(b, a), ac = minus(c, a), ap = minus(p, a);
  const double d1 = inner(ab, ap), d2 = inner(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Point3 bp = minus(p, b);
  const double d3 = inner(ab, bp), d4 = inner(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return plus_scaled(a, ab, d1 / (d1 - d3));
  const Point3 cp = minus(p, c);
  const double d5 = inner(ab, cp), d6 = inner(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return plus_scaled(a, ac, d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return plus_scaled(b, minus(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double scale = 1.0 / (va + vb + vc);
  return plus_scaled(plus_scaled(a, ab, vb * scale), ac, vc * scale);
}

struct BruteFeature {
  FeatureRef ref;
  int dimension = 0;
  std::vector<std::uint32_t> points;           // sorted point set
  Point3 a, b;                                 // point (a) or segment (a, b)
  std::vector<std::array<Point3, 3>> triangles;  // face
};

struct BruteValues {
  double lfs = kInf, lfs_1 = kInf, mfs_1 = kInf;
};

class BruteForce {
 public:
  explicit BruteForce(const Plc2& plc) {
    std::vector<Point3> points;
    for (const Point2& p : plc.points) points.push_back({p.x, p.y, 0});
    add_low(points, plc.segments);
    finish();
  }
  explicit BruteForce(const Plc3& plc) {
    add_low(plc.points, plc.segments);
    for (std::size_t k = 0; k < plc.faces.size(); ++k) {
      BruteFeature f;
      f.ref = {FeatureRef::Kind::kFace, static_cast<std::uint32_t>(k)};
      f.dimension = 2;
      for (PointId p : plc.faces[k].points) f.points.push_back(p.value);
      for (const auto& t : triangulate_face(plc, FaceId{static_cast<std::uint32_t>(k)})) {
        f.triangles.push_back({plc.points[t[0].value], plc.points[t[1].value],
                               plc.points[t[2].value]});
      }
      features_.push_back(f);
    }
    finish();
  }

  double distance(const Point3& x, const BruteFeature& f) const {
    if (f.dimension == 0) return length(minus(x, f.a));
    if (f.dimension == 1) return brute_point_segment(x, f.a, f.b);
    double best = kInf;
    for (const auto& t : f.triangles) {
      best = std::min(best, length(minus(x, brute_closest_on_triangle(x, t[0], t[1], t[2]))));
    }
    return best;
  }
  double distance(const Point3& x, FeatureRef ref) const { return distance(x, find(ref)); }

  const BruteFeature& find(FeatureRef ref) const {
    for (const BruteFeature& f : features_) {
      if (f.ref == ref) return f;
    }
    ADD_FAILURE() << "no such feature";
    return features_.front();
  }

  bool disjoint(FeatureRef f, FeatureRef g) const {
    const BruteFeature& p = find(f);
    const BruteFeature& q = find(g);
    for (std::uint32_t i : p.points) {
      if (std::find(q.points.begin(), q.points.end(), i) != q.points.end()) return false;
    }
    return true;
  }

  BruteValues at_point(const Point3& x) const {
    std::vector<double> d(features_.size());
    for (std::size_t i = 0; i < features_.size(); ++i) d[i] = distance(x, features_[i]);
    BruteValues v;
    const std::size_t n = features_.size();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const double value = std::max(d[i], d[j]);
        const bool low = features_[i].dimension <= 1 && features_[j].dimension <= 1;
        if (low) v.mfs_1 = std::min(v.mfs_1, value);
        if (disjoint_[i * n + j]) {
          v.lfs = std::min(v.lfs, value);
          if (low) v.lfs_1 = std::min(v.lfs_1, value);
        }
      }
    }
    return v;
  }

  /// Minimum over kSamples evenly spaced points of [a, b].
  BruteValues on_segment(const Point3& a, const Point3& b) const {
    BruteValues best;
    const Point3 d = minus(b, a);
    for (int k = 0; k < kSamples; ++k) {
      const BruteValues v = at_point(plus_scaled(a, d, static_cast<double>(k) / (kSamples - 1)));
      best.lfs = std::min(best.lfs, v.lfs);
      best.lfs_1 = std::min(best.lfs_1, v.lfs_1);
      best.mfs_1 = std::min(best.mfs_1, v.mfs_1);
    }
    return best;
  }

  static constexpr int kSamples = 2001;

 private:
  void add_low(const std::vector<Point3>& points, const std::vector<Segment>& segments) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      BruteFeature f;
      f.ref = {FeatureRef::Kind::kPoint, static_cast<std::uint32_t>(i)};
      f.dimension = 0;
      f.points = {static_cast<std::uint32_t>(i)};
      f.a = points[i];
      features_.push_back(f);
    }
    for (std::size_t j = 0; j < segments.size(); ++j) {
      BruteFeature f;
      f.ref = {FeatureRef::Kind::kSegment, static_cast<std::uint32_t>(j)};
      f.dimension = 1;
      f.points = {segments[j].a.value, segments[j].b.value};
      f.a = points[segments[j].a.value];
      f.b = points[segments[j].b.value];
      features_.push_back(f);
    }
  }
  void finish() {
    const std::size_t n = features_.size();
    disjoint_.assign(n * n, false);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        disjoint_[i * n + j] = disjoint(features_[i].ref, features_[j].ref);
      }
    }
  }

  std::vector<BruteFeature> features_;
  std::vector<bool> disjoint_;
};

int dimension_of(FeatureRef ref) {
  return ref.kind == FeatureRef::Kind::kPoint ? 0 : ref.kind == FeatureRef::Kind::kSegment ? 1 : 2;
}

enum class Function { kLfs, kLfs1, kMfs1 };

double pick(const BruteValues& v, Function f) {
  return f == Function::kLfs ? v.lfs : f == Function::kLfs1 ? v.lfs_1 : v.mfs_1;
}

/// The returned pair attains the returned value at `where`, nearer first, and is a pair
/// of the right kind (disjoint for lfs and lfs_1, distinct for mfs_1, dimensions).
void expect_attaining_pair(const BruteForce& brute, const OracleValue& v, Function f) {
  const double d1 = brute.distance(v.where, v.first);
  const double d2 = brute.distance(v.where, v.second);
  EXPECT_LE(d1, d2 + 1e-12);
  EXPECT_NEAR(std::max(d1, d2), v.value, 1e-12 * (1 + v.value));
  if (f == Function::kMfs1) {
    EXPECT_FALSE(v.first == v.second);
  } else {
    EXPECT_TRUE(brute.disjoint(v.first, v.second));
  }
  if (f != Function::kLfs) {
    EXPECT_LE(dimension_of(v.first), 1);
    EXPECT_LE(dimension_of(v.second), 1);
  }
}

OracleValue evaluate(const Oracle& oracle, Function f, const Point3& x) {
  return f == Function::kLfs ? oracle.lfs(x) : f == Function::kLfs1 ? oracle.lfs_1(x)
                                                                      : oracle.mfs_1(x);
}
OracleValue evaluate(const Oracle& oracle, Function f, const Point3& a, const Point3& b) {
  return f == Function::kLfs ? oracle.lfs(a, b) : f == Function::kLfs1 ? oracle.lfs_1(a, b)
                                                                         : oracle.mfs_1(a, b);
}

constexpr std::array<Function, 3> kFunctions{Function::kLfs, Function::kLfs1, Function::kMfs1};

void compare_at_point(const Oracle& oracle, const BruteForce& brute, const Point3& x) {
  const BruteValues expected = brute.at_point(x);
  for (Function f : kFunctions) {
    const OracleValue v = evaluate(oracle, f, x);
    EXPECT_NEAR(v.value, pick(expected, f), 1e-12) << "function " << static_cast<int>(f);
    if (v.value > 0 && v.value < kInf) expect_attaining_pair(brute, v, f);
  }
}

void compare_on_segment(const Oracle& oracle, const BruteForce& brute, const Point3& a,
                        const Point3& b) {
  const BruteValues sampled = brute.on_segment(a, b);
  const double spacing = length(minus(b, a)) / (BruteForce::kSamples - 1);
  for (Function f : kFunctions) {
    const OracleValue v = evaluate(oracle, f, a, b);
    const double s = pick(sampled, f);
    // The oracle minimises exactly; the samples only see a 1-Lipschitz function at a
    // spacing, so their minimum is above the true one by at most half a spacing.
    EXPECT_LE(v.value, s + 1e-12) << "function " << static_cast<int>(f);
    EXPECT_GE(v.value, s - spacing) << "function " << static_cast<int>(f);
    if (v.value > 0 && v.value < kInf) expect_attaining_pair(brute, v, f);
    // `where` lies on the query segment.
    const Point3 d = minus(b, a);
    const double t = inner(minus(v.where, a), d) / inner(d, d);
    EXPECT_GE(t, -1e-12);
    EXPECT_LE(t, 1 + 1e-12);
    EXPECT_LE(length(minus(v.where, plus_scaled(a, d, t))), 1e-12);
  }
}

Point3 lift(const Point2& p) { return {p.x, p.y, 0}; }

Point3 at(const Point3& a, const Point3& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

// ---------------------------------------------------------------------------------------
// 2D, hand-made.

TEST(Oracle2d, ParallelSegmentsThousandthApart) {
  const double gap = 1e-3;
  const Plc2 plc = make_plc2({{0, 0}, {1, 0}, {0, gap}, {1, gap}}, {{0, 1}, {2, 3}});
  const Oracle oracle(plc);
  EXPECT_EQ(oracle.feature_count(), 6u);
  for (std::uint32_t p = 0; p < 4; ++p) {
    EXPECT_NEAR(oracle.lfs_at_point(PointId{p}).value, gap, 1e-15) << "point " << p;
  }
  // Near the middle of the lower segment the upper one is the other feature.
  const OracleValue mid = oracle.lfs({0.5, 0, 0});
  EXPECT_NEAR(mid.value, gap, 1e-15);
  EXPECT_EQ(mid.first, (FeatureRef{FeatureRef::Kind::kSegment, 0}));
  EXPECT_EQ(mid.second, (FeatureRef{FeatureRef::Kind::kSegment, 1}));
  EXPECT_NEAR(oracle.lfs({0.4, 0, 0}, {0.6, 0, 0}).value, gap, 1e-15);
  EXPECT_NEAR(oracle.mfs_1({0.4, 0, 0}, {0.6, 0, 0}).value, gap, 1e-15);
}

/// A fan of `count` unit segments from the origin at angles 0, 1, 2, ... degrees.
/// Point 0 is the apex, point i (i >= 1) the far end of segment i - 1.
Plc2 fan(int count) {
  std::vector<Point2> points{{0, 0}};
  std::vector<std::array<std::uint32_t, 2>> segments;
  for (int i = 0; i < count; ++i) {
    points.push_back({std::cos(i * kDegree), std::sin(i * kDegree)});
    segments.push_back({0, static_cast<std::uint32_t>(i + 1)});
  }
  return make_plc2(points, segments);
}

TEST(Oracle2d, FanApexAndFarEnds) {
  const Plc2 plc = fan(5);
  const Oracle oracle(plc);
  // Every feature holds the apex except the far ends, all at distance 1.
  const OracleValue apex = oracle.lfs_at_point(PointId{0});
  EXPECT_NEAR(apex.value, 1.0, 1e-15);
  EXPECT_EQ(apex.second.kind, FeatureRef::Kind::kPoint);
  // At a far end the nearest disjoint feature is the neighbouring segment.
  for (std::uint32_t p = 1; p <= 5; ++p) {
    const OracleValue v = oracle.lfs_at_point(PointId{p});
    EXPECT_NEAR(v.value, std::sin(kDegree), 1e-15) << "point " << p;
    EXPECT_EQ(v.second.kind, FeatureRef::Kind::kSegment);
  }
  // In 2D lfs is lfs_1.
  EXPECT_EQ(oracle.lfs_1(lift(plc.points[3])).value, oracle.lfs_at_point(PointId{3}).value);
}

TEST(Oracle2d, FanSubsegments) {
  const Plc2 plc = fan(5);
  const Oracle oracle(plc);
  const Point3 apex{0, 0, 0};
  const auto on_first = [](double t) { return Point3{t, 0, 0}; };
  // End subsegment [apex, r u0], r <= 1/2: the apex and the far end of segment 0 (or
  // another segment and that far end) are both within 1 - r of the point at r.
  const OracleValue end = oracle.lfs_1(apex, on_first(0.25));
  EXPECT_NEAR(end.value, 0.75, 1e-13);
  EXPECT_NEAR(end.where.x, 0.25, 1e-12);
  EXPECT_EQ(oracle.fs_1(apex, on_first(0.25), true).value, end.value);
  EXPECT_EQ(oracle.lfs(apex, on_first(0.25)).value, end.value);
  // Non-end subsegment [0.4, 0.6] of segment 0: the nearest distinct feature is the
  // neighbouring segment, sin(1 degree) away per unit distance from the apex.
  const OracleValue inner_mfs = oracle.mfs_1(on_first(0.4), on_first(0.6));
  EXPECT_NEAR(inner_mfs.value, 0.4 * std::sin(kDegree), 1e-13);
  EXPECT_NEAR(inner_mfs.where.x, 0.4, 1e-9);
  EXPECT_EQ(oracle.fs_1(on_first(0.4), on_first(0.6), false).value, inner_mfs.value);
  // Its lfs_1: the far end of segment 0 against a segment at the apex, at t = 0.6.
  EXPECT_NEAR(oracle.lfs_1(on_first(0.4), on_first(0.6)).value, 0.4, 1e-13);
  // mfs_1 of an end subsegment is 0: the apex point and segment 0 both hold the apex.
  EXPECT_EQ(oracle.mfs_1(apex, on_first(0.25)).value, 0.0);
}

TEST(Oracle2d, NearlyTouchingSegments) {
  const double gap = 1e-4;
  // A T whose stem stops `gap` short of the bar.
  const Plc2 plc = make_plc2({{0, 0}, {1, 0}, {0.5, gap}, {0.5, 1}}, {{0, 1}, {2, 3}});
  const Oracle oracle(plc);
  const Point3 a{0.3, 0, 0}, b{0.7, 0, 0};
  EXPECT_NEAR(oracle.mfs_1(a, b).value, gap, 1e-15);
  EXPECT_NEAR(oracle.lfs_1(a, b).value, gap, 1e-15);
  EXPECT_NEAR(oracle.lfs(a, b).where.x, 0.5, 1e-12);
  // End subsegment [(0, 0), (0.2, 0)]: the stem is nearest at the far end.
  const OracleValue end = oracle.lfs_1({0, 0, 0}, {0.2, 0, 0});
  EXPECT_NEAR(end.value, std::sqrt(0.09 + gap * gap), 1e-13);
  EXPECT_NEAR(end.where.x, 0.2, 1e-12);
  EXPECT_NEAR(oracle.lfs_at_point(PointId{2}).value, gap, 1e-15);
}

TEST(Oracle2d, MeshFeatureSizeCanBeZero) {
  const Plc2 plc = make_plc2({{0, 0}, {1, 0}, {0, 2}}, {{0, 1}});
  const Oracle oracle(plc);
  // An input point lies on its segment: two distinct features at distance 0.
  EXPECT_EQ(oracle.mfs_1({0, 0, 0}).value, 0.0);
  // Inside the segment: the segment, and the nearest other feature (point 0 at 0.25).
  const OracleValue inside = oracle.mfs_1({0.25, 0, 0});
  EXPECT_NEAR(inside.value, 0.25, 1e-15);
  EXPECT_EQ(inside.first, (FeatureRef{FeatureRef::Kind::kSegment, 0}));
  EXPECT_EQ(inside.second, (FeatureRef{FeatureRef::Kind::kPoint, 0}));
  // lfs there: the segment's two ends, disjoint points (the free point 2 is farther).
  const OracleValue lfs = oracle.lfs({0.25, 0, 0});
  EXPECT_NEAR(lfs.value, 0.75, 1e-15);
  EXPECT_EQ(lfs.first, (FeatureRef{FeatureRef::Kind::kPoint, 0}));
  EXPECT_EQ(lfs.second, (FeatureRef{FeatureRef::Kind::kPoint, 1}));
}

TEST(Oracle2d, NoPairIsInfinite) {
  const Plc2 plc = make_plc2({{0.5, 0.5}}, {});
  const Oracle oracle(plc);
  EXPECT_EQ(oracle.lfs({0, 0, 0}).value, kInf);
  EXPECT_EQ(oracle.mfs_1({0, 0, 0}, {1, 0, 0}).value, kInf);
}

// ---------------------------------------------------------------------------------------
// 3D, hand-made.

TEST(Oracle3d, PointAboveSquareFace) {
  const double h = 0.05;
  std::vector<Point3> points;
  const PolygonIds square = add_square(points, 0, 0, 1, 1, 0);
  points.push_back({0.5, 0.5, h});
  const Plc3 plc = make_plc3(points, {{{square}, {}}});
  const Oracle oracle(plc);
  EXPECT_EQ(oracle.feature_count(), 5u + 4u + 1u);
  const OracleValue v = oracle.lfs_at_point(PointId{4});
  EXPECT_NEAR(v.value, h, 1e-15);
  EXPECT_EQ(v.second, (FeatureRef{FeatureRef::Kind::kFace, 0}));
  // Without faces the nearest features are the square's sides.
  EXPECT_NEAR(oracle.lfs_1(points[4]).value, std::sqrt(0.25 + h * h), 1e-15);
}

TEST(Oracle3d, SegmentParallelToFace) {
  const double h = 0.01;
  std::vector<Point3> points;
  const PolygonIds square = add_square(points, 0, 0, 1, 1, 0);
  points.push_back({0.2, 0.5, h});
  points.push_back({0.8, 0.5, h});
  const Plc3 plc = make_plc3(points, {{{square}, {}}}, {{4, 5}});
  const Oracle oracle(plc);
  const Point3 a{0.3, 0.5, h}, b{0.7, 0.5, h};
  EXPECT_NEAR(oracle.lfs(a, b).value, h, 1e-15);
  EXPECT_NEAR(oracle.lfs_at_point(PointId{4}).value, h, 1e-15);
  // Points and segments only: the free segment's two ends, 0.3 from its middle, are
  // nearer than the square's sides (at least sqrt(0.09 + h^2) away).
  const OracleValue low = oracle.lfs_1(a, b);
  EXPECT_NEAR(low.value, 0.3, 1e-13);
  EXPECT_NEAR(low.where.x, 0.5, 1e-12);
  EXPECT_EQ(low.first.kind, FeatureRef::Kind::kPoint);
  EXPECT_EQ(low.second.kind, FeatureRef::Kind::kPoint);
  // A vertical segment from the face past the free segment, offset e from it: at height
  // z the face is z away and the free segment sqrt(e^2 + (z - h)^2); they are equal at
  // z = (h^2 + e^2) / (2 h), which is the value.
  const double e = 1e-3;
  const OracleValue up = oracle.lfs(Point3{0.5, 0.5 + e, 0}, Point3{0.5, 0.5 + e, 2 * h});
  EXPECT_NEAR(up.value, (h * h + e * e) / (2 * h), 1e-15);
  EXPECT_NEAR(up.where.z, (h * h + e * e) / (2 * h), 1e-12);
}

TEST(Oracle3d, SandwichFaces) {
  const double gap = 1e-3;
  std::vector<Point3> points;
  const PolygonIds bottom = add_square(points, 0, 0, 1, 1, 0);
  const PolygonIds top = add_square(points, 0.25, 0.25, 0.75, 0.75, gap);
  const Plc3 plc = make_plc3(points, {{{bottom}, {}}, {{top}, {}}});
  const Oracle oracle(plc);
  for (std::uint32_t p = 4; p < 8; ++p) {
    EXPECT_NEAR(oracle.lfs_at_point(PointId{p}).value, gap, 1e-15) << "point " << p;
    EXPECT_NEAR(oracle.lfs_1(points[p]).value, std::sqrt(0.0625 + gap * gap), 1e-15);
  }
  EXPECT_NEAR(oracle.lfs_at_point(PointId{0}).value, std::sqrt(0.125 + gap * gap), 1e-15);
  // A subsegment of a top side: the bottom face is right below.
  const Point3 a{0.4, 0.25, gap}, b{0.6, 0.25, gap};
  EXPECT_NEAR(oracle.lfs(a, b).value, gap, 1e-15);
  // mfs_1: the top side itself and the nearest other top side, 0.15 along.
  EXPECT_NEAR(oracle.mfs_1(a, b).value, 0.15, 1e-13);
  EXPECT_NEAR(oracle.fs_1(a, b, false).value, 0.15, 1e-13);
}

TEST(Oracle3d, FaceWithHoleIsNotMetOverTheHole) {
  const double h = 0.05;
  std::vector<Point3> points;
  const PolygonIds outer = add_square(points, 0, 0, 1, 1, 0);
  const PolygonIds hole = add_square(points, 0.4, 0.4, 0.6, 0.6, 0);
  points.push_back({0.45, 0.5, h});
  const Plc3 plc = make_plc3(points, {{{outer, hole}, {{0.5, 0.5, 0}}}});
  const Oracle oracle(plc);
  // Straight below is the hole; the nearest part of the face is across it, on the
  // hole's side x = 0.4.
  const OracleValue v = oracle.lfs_at_point(PointId{8});
  EXPECT_NEAR(v.value, std::hypot(0.05, h), 1e-15);
  // A segment over the hole at the same height: the face is nearest at its ends.
  EXPECT_NEAR(oracle.lfs(Point3{0.45, 0.45, h}, Point3{0.55, 0.55, h}).value,
              std::hypot(0.05, h), 1e-12);
}

TEST(Oracle3d, NonConvexFace) {
  const double h = 0.1;
  // An L: [0,2]x[0,1] with [0,1]x[1,2]; the notch is [1,2]x[1,2].
  std::vector<Point3> points{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0},
                             {1.5, 1.5, h}};
  const Plc3 plc = make_plc3(points, {{{{0, 1, 2, 3, 4, 5}}, {}}});
  const Oracle oracle(plc);
  EXPECT_NEAR(oracle.lfs_at_point(PointId{6}).value, std::sqrt(0.25 + h * h), 1e-15);
}

TEST(Oracle3d, WedgeOfOneDegree) {
  // Two triangles on the edge A B (the y axis), 1 degree apart; the far corner of one is
  // sin(1 degree) from the other (its foot falls inside it), nearer than the other's
  // far corner (2 sin(1/2 degree)).
  std::vector<Point3> points{{0, 0, 0}, {0, 2, 0}, {1, 1, 0},
                             {std::cos(kDegree), 1, std::sin(kDegree)}};
  const Plc3 plc = make_plc3(points, {{{{0, 1, 2}}, {}}, {{{0, 1, 3}}, {}}});
  const Oracle oracle(plc);
  const OracleValue v = oracle.lfs_at_point(PointId{2});
  EXPECT_NEAR(v.value, std::sin(kDegree), 1e-15);
  EXPECT_EQ(v.second, (FeatureRef{FeatureRef::Kind::kFace, 1}));
  const BruteForce brute(plc);
  compare_at_point(oracle, brute, points[2]);
  compare_at_point(oracle, brute, points[3]);
  compare_on_segment(oracle, brute, points[2], at(points[2], points[0], 0.5));
  compare_on_segment(oracle, brute, at(points[2], points[1], 0.2), at(points[2], points[1], 0.7));
}

// ---------------------------------------------------------------------------------------
// Random PLCs.

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// `segment_count` non-crossing segments (some sharing ends) and `free_count` free points
/// in the unit square, built by rejection with exact predicates.
Plc2 random_plc2(std::uint32_t seed, int segment_count, int free_count) {
  std::mt19937 rng(seed);
  std::vector<Point2> points;
  std::vector<std::array<std::uint32_t, 2>> segments;
  const auto fits = [&](std::uint32_t ia, const Point2& a, std::uint32_t ib, const Point2& b) {
    const Kernel::Segment_2 s(to_cgal(a), to_cgal(b));
    for (const auto& t : segments) {
      const Kernel::Segment_2 u(to_cgal(points[t[0]]), to_cgal(points[t[1]]));
      const bool shares = t[0] == ia || t[1] == ia || t[0] == ib || t[1] == ib;
      if (shares) {
        if (CGAL::collinear(s.source(), s.target(), u.source()) &&
            CGAL::collinear(s.source(), s.target(), u.target())) {
          return false;
        }
      } else if (CGAL::do_intersect(s, u)) {
        return false;
      }
    }
    for (std::uint32_t i = 0; i < points.size(); ++i) {
      if (i != ia && i != ib && s.has_on(to_cgal(points[i]))) return false;
    }
    return true;
  };
  while (static_cast<int>(segments.size()) < segment_count) {
    const bool reuse = !points.empty() && uniform(rng, 0, 1) < 0.35;
    const auto new_id = static_cast<std::uint32_t>(points.size());
    const std::uint32_t ia =
        reuse ? std::uniform_int_distribution<std::uint32_t>(0, new_id - 1)(rng) : new_id;
    const Point2 a = reuse ? points[ia] : Point2{uniform(rng, 0, 1), uniform(rng, 0, 1)};
    const double angle = uniform(rng, 0, 2 * std::numbers::pi);
    const double len = uniform(rng, 0.03, 0.35);
    const Point2 b{a.x + len * std::cos(angle), a.y + len * std::sin(angle)};
    const std::uint32_t ib = reuse ? new_id : new_id + 1;
    if (!fits(ia, a, ib, b)) continue;
    if (!reuse) points.push_back(a);
    points.push_back(b);
    segments.push_back({ia, ib});
  }
  for (int k = 0; k < free_count;) {
    const Point2 p{uniform(rng, 0, 1), uniform(rng, 0, 1)};
    bool on_segment = false;
    for (const auto& t : segments) {
      on_segment = on_segment ||
                   Kernel::Segment_2(to_cgal(points[t[0]]), to_cgal(points[t[1]])).has_on(to_cgal(p));
    }
    if (on_segment) continue;
    points.push_back(p);
    ++k;
  }
  return make_plc2(points, segments);
}

/// A few random disjoint triangles, free segments and free points in the unit cube.
Plc3 random_plc3(std::uint32_t seed, int triangle_count, int segment_count, int point_count) {
  std::mt19937 rng(seed);
  const auto random_point = [&rng]() {
    return Point3{uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)};
  };
  std::vector<Kernel::Triangle_3> triangles;
  std::vector<Kernel::Segment_3> segments;
  std::vector<Point3> points;
  std::vector<FaceSpec> faces;
  std::vector<std::array<std::uint32_t, 2>> free_segments;
  while (static_cast<int>(triangles.size()) < triangle_count) {
    const Point3 c = random_point();
    std::array<Point3, 3> v;
    for (Point3& p : v) {
      p = {c.x + uniform(rng, -0.3, 0.3), c.y + uniform(rng, -0.3, 0.3), c.z + uniform(rng, -0.3, 0.3)};
    }
    const Kernel::Triangle_3 t(to_cgal(v[0]), to_cgal(v[1]), to_cgal(v[2]));
    if (t.is_degenerate()) continue;
    bool clear = true;
    for (const auto& u : triangles) clear = clear && !CGAL::do_intersect(t, u);
    if (!clear) continue;
    triangles.push_back(t);
    const auto base = static_cast<std::uint32_t>(points.size());
    points.insert(points.end(), v.begin(), v.end());
    faces.push_back({{{base, base + 1, base + 2}}, {}});
  }
  while (static_cast<int>(segments.size()) < segment_count) {
    const Point3 a = random_point();
    const Point3 b{a.x + uniform(rng, -0.3, 0.3), a.y + uniform(rng, -0.3, 0.3), a.z + uniform(rng, -0.3, 0.3)};
    const Kernel::Segment_3 s(to_cgal(a), to_cgal(b));
    bool clear = true;
    for (const auto& u : triangles) clear = clear && !CGAL::do_intersect(s, u);
    for (const auto& u : segments) clear = clear && !CGAL::do_intersect(s, u);
    if (!clear) continue;
    segments.push_back(s);
    const auto base = static_cast<std::uint32_t>(points.size());
    points.push_back(a);
    points.push_back(b);
    free_segments.push_back({base, base + 1});
  }
  for (int k = 0; k < point_count;) {
    const Point3 p = random_point();
    bool clear = true;
    for (const auto& u : triangles) clear = clear && !u.has_on(to_cgal(p));
    for (const auto& u : segments) clear = clear && !u.has_on(to_cgal(p));
    if (!clear) continue;
    points.push_back(p);
    ++k;
  }
  return make_plc3(points, faces, free_segments);
}

/// A height field over a `size` x `size` grid in the unit square: triangles sharing
/// edges and corners (random heights, random diagonals), and free points above it.
Plc3 random_height_field(std::uint32_t seed, int size, int free_count) {
  std::mt19937 rng(seed);
  std::vector<Point3> points;
  const auto id = [size](int i, int j) { return static_cast<std::uint32_t>(i * size + j); };
  for (int i = 0; i < size; ++i) {
    for (int j = 0; j < size; ++j) {
      points.push_back({static_cast<double>(i) / (size - 1), static_cast<double>(j) / (size - 1),
                        uniform(rng, 0, 0.3)});
    }
  }
  std::vector<FaceSpec> faces;
  for (int i = 0; i + 1 < size; ++i) {
    for (int j = 0; j + 1 < size; ++j) {
      if (uniform(rng, 0, 1) < 0.5) {
        faces.push_back({{{id(i, j), id(i + 1, j), id(i + 1, j + 1)}}, {}});
        faces.push_back({{{id(i, j), id(i + 1, j + 1), id(i, j + 1)}}, {}});
      } else {
        faces.push_back({{{id(i, j), id(i + 1, j), id(i, j + 1)}}, {}});
        faces.push_back({{{id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)}}, {}});
      }
    }
  }
  for (int k = 0; k < free_count; ++k) {
    points.push_back({uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0.35, 0.6)});
  }
  return make_plc3(points, faces);
}

/// Random axis-aligned rectangles (faces of two triangles each), disjoint, by rejection.
Plc3 random_rectangles(std::uint32_t seed, int count) {
  std::mt19937 rng(seed);
  std::vector<Point3> points;
  std::vector<FaceSpec> faces;
  std::vector<Kernel::Triangle_3> triangles;
  while (static_cast<int>(faces.size()) < count) {
    const int normal_axis = std::uniform_int_distribution<int>(0, 2)(rng);
    const double level = uniform(rng, 0, 1);
    const double u0 = uniform(rng, 0, 0.7), v0 = uniform(rng, 0, 0.7);
    const double u1 = u0 + uniform(rng, 0.05, 0.3), v1 = v0 + uniform(rng, 0.05, 0.3);
    const auto corner = [&](double u, double v) {
      return normal_axis == 0 ? Point3{level, u, v} : normal_axis == 1 ? Point3{u, level, v}
                                                                       : Point3{u, v, level};
    };
    const std::array<Point3, 4> c{corner(u0, v0), corner(u1, v0), corner(u1, v1), corner(u0, v1)};
    const Kernel::Triangle_3 t1(to_cgal(c[0]), to_cgal(c[1]), to_cgal(c[2]));
    const Kernel::Triangle_3 t2(to_cgal(c[0]), to_cgal(c[2]), to_cgal(c[3]));
    bool clear = true;
    for (const auto& u : triangles) {
      clear = clear && !CGAL::do_intersect(t1, u) && !CGAL::do_intersect(t2, u);
    }
    if (!clear) continue;
    triangles.push_back(t1);
    triangles.push_back(t2);
    const auto base = static_cast<std::uint32_t>(points.size());
    points.insert(points.end(), c.begin(), c.end());
    faces.push_back({{{base, base + 1, base + 2, base + 3}}, {}});
  }
  return make_plc3(points, faces);
}

/// Random subsegments of input segments (an end one and a non-end one each) and random
/// free query segments, compared with the brute force.
template <class Plc>
void compare_random_segments(const Plc& plc, const std::vector<Point3>& points,
                             const Oracle& oracle, const BruteForce& brute, std::mt19937& rng,
                             int subsegment_count, int free_count, bool in_space) {
  for (int k = 0; k < subsegment_count && !plc.segments.empty(); ++k) {
    const Segment& s = plc.segments[std::uniform_int_distribution<std::size_t>(
        0, plc.segments.size() - 1)(rng)];
    const Point3 a = points[s.a.value], b = points[s.b.value];
    double t1 = uniform(rng, 0.05, 0.95), t2 = uniform(rng, 0.05, 0.95);
    if (t1 > t2) std::swap(t1, t2);
    compare_on_segment(oracle, brute, a, at(a, b, t1));
    compare_on_segment(oracle, brute, at(a, b, t1), at(a, b, t2));
  }
  for (int k = 0; k < free_count; ++k) {
    Point3 a{uniform(rng, 0, 1), uniform(rng, 0, 1), 0};
    Point3 b{uniform(rng, 0, 1), uniform(rng, 0, 1), 0};
    if (in_space) {
      a.z = uniform(rng, 0, 1);
      b.z = uniform(rng, 0, 1);
    }
    compare_on_segment(oracle, brute, a, b);
  }
}

TEST(OracleRandom2d, MatchesAllPairsBruteForce) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const Plc2 plc = random_plc2(seed, 20, 4);
    const Oracle oracle(plc);
    const BruteForce brute(plc);
    std::vector<Point3> points;
    for (const Point2& p : plc.points) points.push_back(lift(p));
    for (const Point3& p : points) compare_at_point(oracle, brute, p);
    std::mt19937 rng(1000 + seed);
    for (int k = 0; k < 10; ++k) {
      compare_at_point(oracle, brute, {uniform(rng, 0, 1), uniform(rng, 0, 1), 0});
    }
    compare_random_segments(plc, points, oracle, brute, rng, 6, 3, false);
  }
}

TEST(OracleRandom3d, MatchesAllPairsBruteForce) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const Plc3 plc = random_plc3(seed, 4, 2, 3);
    const Oracle oracle(plc);
    const BruteForce brute(plc);
    for (const Point3& p : plc.points) compare_at_point(oracle, brute, p);
    std::mt19937 rng(2000 + seed);
    for (int k = 0; k < 10; ++k) {
      compare_at_point(oracle, brute, {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)});
    }
    compare_random_segments(plc, plc.points, oracle, brute, rng, 6, 4, true);
  }
}

/// The unindexed oracle (the benchmarks' brute-force reference) finds the same values and
/// pairs as the indexed one.
TEST(OracleIndex, NoIndexGivesTheSameValues) {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const Plc2 plc2 = random_plc2(seed, 30, 5);
    const Oracle indexed2(plc2), plain2(plc2, OracleIndex::kNone);
    for (std::size_t p = 0; p < plc2.points.size(); ++p) {
      const PointId id{static_cast<std::uint32_t>(p)};
      EXPECT_DOUBLE_EQ(indexed2.lfs_at_point(id).value, plain2.lfs_at_point(id).value);
    }
    const Plc3 plc3 = random_plc3(seed, 5, 2, 3);
    const Oracle indexed3(plc3), plain3(plc3, OracleIndex::kNone);
    for (const Segment& s : plc3.segments) {
      const Point3& a = plc3.points[s.a.value];
      const Point3& b = plc3.points[s.b.value];
      EXPECT_NEAR(indexed3.lfs(a, b).value, plain3.lfs(a, b).value, 1e-12);
      EXPECT_NEAR(indexed3.mfs_1(a, b).value, plain3.mfs_1(a, b).value, 1e-12);
    }
  }
}

TEST(OracleRandom3d, HeightFieldMatchesAllPairsBruteForce) {
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const Plc3 plc = random_height_field(seed, 4, 2);
    const Oracle oracle(plc);
    const BruteForce brute(plc);
    for (const Point3& p : plc.points) compare_at_point(oracle, brute, p);
    std::mt19937 rng(3000 + seed);
    for (int k = 0; k < 10; ++k) {
      compare_at_point(oracle, brute, {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 0.5)});
    }
    compare_random_segments(plc, plc.points, oracle, brute, rng, 5, 3, true);
  }
}

TEST(OracleRandom3d, RectanglesMatchAllPairsBruteForce) {
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(testing::Message() << "seed " << seed);
    const Plc3 plc = random_rectangles(seed, 5);
    const Oracle oracle(plc);
    const BruteForce brute(plc);
    for (const Point3& p : plc.points) compare_at_point(oracle, brute, p);
    std::mt19937 rng(4000 + seed);
    for (int k = 0; k < 10; ++k) {
      compare_at_point(oracle, brute, {uniform(rng, 0, 1), uniform(rng, 0, 1), uniform(rng, 0, 1)});
    }
    compare_random_segments(plc, plc.points, oracle, brute, rng, 5, 4, true);
  }
}

// ---------------------------------------------------------------------------------------
// Transformations: values scale with the model and ignore translation.

Plc2 transformed(const Plc2& plc, double k, const Point2& shift) {
  Plc2 out = plc;
  for (Point2& p : out.points) p = {k * p.x + shift.x, k * p.y + shift.y};
  return out;
}

TEST(OracleInvariance, ScalingAndTranslation2d) {
  const Plc2 plc = random_plc2(77, 20, 4);
  const Oracle base(plc);
  for (const auto& [k, shift] : std::vector<std::pair<double, Point2>>{
           {3.7, {0, 0}}, {1e-3, {0, 0}}, {1, {0.3, -1.7}}, {2.5, {5, 3}}}) {
    const Plc2 moved_plc = transformed(plc, k, shift);
    const Oracle moved(moved_plc);
    const auto map = [&](const Point3& p) {
      return Point3{k * p.x + shift.x, k * p.y + shift.y, 0};
    };
    for (std::uint32_t i = 0; i < plc.points.size(); ++i) {
      const Point3 p = lift(plc.points[i]);
      for (Function f : kFunctions) {
        const double expected = k * evaluate(base, f, p).value;
        if (expected == 0) continue;
        EXPECT_NEAR(evaluate(moved, f, map(p)).value, expected, 1e-12 * expected);
      }
    }
    for (const Segment& s : plc.segments) {
      const Point3 a = lift(plc.points[s.a.value]), b = lift(plc.points[s.b.value]);
      const Point3 m1 = at(a, b, 0.3), m2 = at(a, b, 0.6);
      for (Function f : kFunctions) {
        for (const auto& [p, q] : {std::pair{a, m1}, std::pair{m1, m2}}) {
          const double expected = k * evaluate(base, f, p, q).value;
          if (expected == 0) continue;
          EXPECT_NEAR(evaluate(moved, f, map(p), map(q)).value, expected, 1e-12 * expected);
        }
      }
    }
  }
}

TEST(OracleInvariance, ScalingAndTranslation3d) {
  const Plc3 plc = random_plc3(78, 4, 2, 3);
  const Oracle base(plc);
  for (const auto& [k, shift] : std::vector<std::pair<double, Point3>>{
           {3.7, {0, 0, 0}}, {1e-3, {0, 0, 0}}, {1, {0.3, -1.7, 2.1}}}) {
    Plc3 moved_plc = plc;
    const auto map = [&](const Point3& p) {
      return Point3{k * p.x + shift.x, k * p.y + shift.y, k * p.z + shift.z};
    };
    for (Point3& p : moved_plc.points) p = map(p);
    const Oracle moved(moved_plc);
    for (const Point3& p : plc.points) {
      for (Function f : kFunctions) {
        const double expected = k * evaluate(base, f, p).value;
        if (expected == 0) continue;
        EXPECT_NEAR(evaluate(moved, f, map(p)).value, expected, 1e-12 * expected);
      }
    }
    for (const Segment& s : plc.segments) {
      const Point3 a = plc.points[s.a.value], b = plc.points[s.b.value];
      const Point3 m1 = at(a, b, 0.3), m2 = at(a, b, 0.6);
      for (Function f : kFunctions) {
        for (const auto& [p, q] : {std::pair{a, m1}, std::pair{m1, m2}}) {
          const double expected = k * evaluate(base, f, p, q).value;
          if (expected == 0) continue;
          EXPECT_NEAR(evaluate(moved, f, map(p), map(q)).value, expected, 1e-12 * expected);
        }
      }
    }
  }
}

}  // namespace
}  // namespace delfs
