// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithms 1 and 3: the theorems' bounds against the brute-force oracle, on the real
// files, on seeded random PLCs and on transformed copies; conformity for Algorithm 1; the
// rules one by one; budgets; determinism.
#include <gtest/gtest.h>

#include "test_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/predicates.h"
#include "delfs/check.h"
#include "delfs/estimate_2d.h"
#include "delfs/io.h"
#include "delfs/oracle.h"
#include "delfs/refinement_2d.h"
#include "delfs/validate.h"
#include "random_plc.h"
#include "same_result.h"
#include "refine2d/mesh_2d.h"
#include "refine2d/rules.h"

namespace delfs {
namespace {

using testing::Family2d;

// Theorem 1 (Algorithm 1) and Theorems 2, 3 (Algorithm 3): lfs/2 <= N(q0) <= sqrt(2) lfs.
constexpr double kLowerBound = 0.5;
constexpr double kUpperBound = std::numbers::sqrt2;

struct Worst {
  double lower = std::numeric_limits<double>::infinity();  // smallest N/lfs seen
  double upper = 0;                                        // largest N/lfs seen
  std::string lower_where, upper_where;
  std::size_t runs = 0, points = 0, vertices = 0;
  void print(const char* what) const {
    std::printf("[ worst    ] %s: %zu runs, %zu input points, %zu final vertices; "
                "min N/lfs = %.6f (%s), max N/lfs = %.6f (%s)\n",
                what, runs, points, vertices, lower, lower_where.c_str(), upper, upper_where.c_str());
  }
};

Estimate2dOptions ruppert_options(bool force) {
  Estimate2dOptions options;
  options.algorithm = Algorithm2d::kRuppert;
  options.force = force;
  return options;
}

Estimate2dResult run(const Plc2& plc, Algorithm2d algorithm) {
  Estimate2dOptions options;
  options.algorithm = algorithm;
  options.force = true;  // callers only pass non-acute input to Algorithm 1
  Result<Estimate2dResult> r = estimate_2d(plc, options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : Estimate2dResult{};
}

// Checks the theorem bounds at every input point against the oracle; also that the
// reported N(q0) is the true nearest-neighbour distance among all final vertices.
void expect_bounds(const Plc2& plc, const Estimate2dResult& r, Worst& worst) {
  ASSERT_EQ(r.status, RunStatus::kComplete) << plc.source << ": " << r.stop_message;
  ASSERT_EQ(r.nearest_distance.size(), plc.points.size());
  Oracle oracle(plc);
  std::vector<Point2> vertices;
  for (const MeshVertex2& v : r.vertices) vertices.push_back(v.p);
  const std::vector<double> nn = nearest_neighbour_distances(vertices, plc.points.size());
  for (std::uint32_t i = 0; i < plc.points.size(); ++i) {
    const double lfs = oracle.lfs_at_point(PointId{i}).value;
    const double n = r.nearest_distance[i];
    EXPECT_EQ(n, nn[i]) << plc.source << " point " << i;
    const double ratio = n / lfs;
    EXPECT_GE(ratio, kLowerBound * (1 - kCheckSlack)) << plc.source << " point " << i
                                                      << " N=" << n << " lfs=" << lfs;
    EXPECT_LE(ratio, kUpperBound * (1 + kCheckSlack)) << plc.source << " point " << i
                                                      << " N=" << n << " lfs=" << lfs;
    if (ratio < worst.lower) {
      worst.lower = ratio;
      worst.lower_where = plc.source + " point " + std::to_string(i + plc.first_id);
    }
    if (ratio > worst.upper) {
      worst.upper = ratio;
      worst.upper_where = plc.source + " point " + std::to_string(i + plc.first_id);
    }
  }
  ++worst.runs;
  worst.points += plc.points.size();
  worst.vertices += r.vertices.size();
}

// Algorithm 1's output conforms: no vertex strictly inside any subsegment's diametral disk
// (checked against every vertex, not only Delaunay neighbours).
void expect_conforming(const Estimate2dResult& r) {
  for (const Subsegment2& s : r.subsegments) {
    const CPoint2 a = to_cgal(r.vertices[s.a].p), b = to_cgal(r.vertices[s.b].p);
    for (std::uint32_t v = 0; v < r.vertices.size(); ++v) {
      ASSERT_FALSE(in_diametral_disk(a, b, to_cgal(r.vertices[v].p)))
          << "vertex " << v << " encroaches subsegment " << s.a << "-" << s.b;
    }
  }
}

/// The floating-point filter in front of in_diametral_disk / in_diametral_ball agrees with
/// CGAL's exact predicates, on points exactly on the circle (Thales: a right angle at p),
/// a few ulps off it, far from it, and at extreme scales.
TEST(Predicates, DiametralFilterAgreesWithTheExactPredicate) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(-1, 1);
  int decided_inside = 0, decided_outside = 0;
  for (double scale : {1e-150, 1e-12, 1.0, 1e12, 1e150}) {
    for (int i = 0; i < 4000; ++i) {
      const double ax = unit(rng) * scale, ay = unit(rng) * scale;
      const double bx = unit(rng) * scale, by = unit(rng) * scale;
      // A point on the circle of diameter ab, rounded, then nudged by 0..3 ulps.
      const double cx = (ax + bx) / 2, cy = (ay + by) / 2;
      const double r = std::hypot(bx - ax, by - ay) / 2, t = unit(rng) * 3.2;
      double px = cx + r * std::cos(t), py = cy + r * std::sin(t);
      for (int k = 0; k < i % 4; ++k) px = std::nextafter(px, i % 8 < 4 ? 0.0 : 1e300);
      if (i % 5 == 0) px = cx + 0.5 * (px - cx);  // clearly inside
      if (i % 7 == 0) py = cy + 3 * (py - cy);    // usually outside
      const CPoint2 a(ax, ay), b(bx, by), p(px, py);
      const bool exact2 = Kernel::Side_of_bounded_circle_2()(a, b, p) == CGAL::ON_BOUNDED_SIDE;
      ASSERT_EQ(in_diametral_disk(a, b, p), exact2) << ax << " " << ay << " " << bx << " " << by;
      (exact2 ? decided_inside : decided_outside)++;
      const double z = unit(rng) * scale;
      const CPoint3 a3(ax, ay, z), b3(bx, by, z), p3(px, py, z);
      const bool exact3 = Kernel::Side_of_bounded_sphere_3()(a3, b3, p3) == CGAL::ON_BOUNDED_SIDE;
      ASSERT_EQ(in_diametral_ball(a3, b3, p3), exact3);
    }
  }
  // Both answers occur many times (the draws are near the boundary, on both sides).
  EXPECT_GT(decided_inside, 2000);
  EXPECT_GT(decided_outside, 2000);
  // Exactly on the circle does not count as inside.
  EXPECT_FALSE(in_diametral_disk(CPoint2(0, 0), CPoint2(2, 0), CPoint2(1, 1)));
  EXPECT_TRUE(in_diametral_disk(CPoint2(0, 0), CPoint2(2, 0), CPoint2(1, std::nextafter(1.0, 0.0))));
  EXPECT_FALSE(in_diametral_ball(CPoint3(0, 0, 0), CPoint3(2, 0, 0), CPoint3(1, 0, 1)));
}

/// closer_than's floating-point filter and its Mpzf fallback agree with CGAL's exact
/// Compare_distance on equal lengths (a segment and its translate, rotated copies with
/// exactly equal squared lengths), lengths a few ulps apart, random ones, at extreme scales.
TEST(Predicates, CloserThanAgreesWithTheExactPredicate) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  int closer = 0, not_closer = 0, ties = 0;
  for (double scale : {1e-150, 1e-12, 1.0, 1e12, 1e150}) {
    for (int i = 0; i < 4000; ++i) {
      double c[12];
      for (double& x : c) x = unit(rng) * scale;
      const CPoint3 p(c[0], c[1], c[2]), q(c[3], c[4], c[5]);
      CPoint3 a(c[6], c[7], c[8]), b(c[9], c[10], c[11]);
      switch (i % 4) {
        case 0:  // b - a = q - p exactly when the sums round back: often an exact tie
          b = CPoint3(c[6] + (c[3] - c[0]), c[7] + (c[4] - c[1]), c[8] + (c[5] - c[2]));
          break;
        case 1:  // the same coordinates permuted and negated: an exact tie
          a = CPoint3(-c[1], c[2], c[0]);
          b = CPoint3(-c[4], c[5], c[3]);
          break;
        case 2:  // a tie nudged by one ulp
          a = CPoint3(c[0], c[1], c[2]);
          b = CPoint3(std::nextafter(c[3], i % 8 < 4 ? 0.0 : 1e300), c[4], c[5]);
          break;
        default: break;
      }
      const bool exact3 = Kernel::Compare_distance_3()(p, q, a, b) == CGAL::SMALLER;
      ASSERT_EQ(closer_than(p, q, a, b), exact3) << i << " at scale " << scale;
      ties += Kernel::Compare_distance_3()(p, q, a, b) == CGAL::EQUAL ? 1 : 0;
      (exact3 ? closer : not_closer)++;
      const CPoint2 p2(p.x(), p.y()), q2(q.x(), q.y()), a2(a.x(), a.y()), b2(b.x(), b.y());
      ASSERT_EQ(closer_than(p2, q2, a2, b2), Kernel::Compare_distance_2()(p2, q2, a2, b2) == CGAL::SMALLER);
    }
  }
  EXPECT_GT(closer, 2000);
  EXPECT_GT(not_closer, 2000);
  EXPECT_GT(ties, 4000);  // the fallback is exercised, not only the filter
  EXPECT_FALSE(closer_than(CPoint3(0, 0, 0), CPoint3(1, 2, 2), CPoint3(5, 5, 5), CPoint3(8, 5, 5)));  // 3 = 3
}

Plc2 read_2d(const std::string& name) {
  Result<Plc2> plc = read_plc2(delfs_test::data_dir() + "/2d/" + name);
  EXPECT_TRUE(plc.ok()) << (plc.ok() ? "" : format_error(plc.error()));
  if (!plc.ok()) return {};
  EXPECT_FALSE(validate(*plc).has_value()) << name;
  plc->source = name;
  return *plc;
}

const std::vector<std::string> kRealFiles = {
    "A.poly",         "box.poly",         "double_hex.poly",         "double_hex3.poly",
    "face.poly",      "fish-and-rectangle.poly", "la.poly", "spiral.node",
    "square_circle_hole.poly"};

TEST(Algorithm3, TheoremBoundsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  Worst worst;
  for (const std::string& name : kRealFiles) {
    const Plc2 plc = read_2d(name);
    ASSERT_FALSE(plc.points.empty()) << name;
    const Estimate2dResult r = run(plc, Algorithm2d::kLfs);
    std::printf("[ counts   ] %s: %zu input points, %zu segments -> %zu vertices (Algorithm 3)\n",
                name.c_str(), plc.points.size(), plc.segments.size(), r.vertices.size());
    expect_bounds(plc, r, worst);
  }
  worst.print("Algorithm 3, real files");
}

TEST(Algorithm1, TheoremBoundsAndConformityOnNonAcuteRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  Worst worst;
  int non_acute = 0;
  for (const std::string& name : kRealFiles) {
    const Plc2 plc = read_2d(name);
    if (smallest_input_angle(plc).degrees < 90) {
      // Refused without --force, with the acute-angle error.
      Result<Estimate2dResult> refused = estimate_2d(plc, ruppert_options(false));
      ASSERT_FALSE(refused.ok()) << name;
      EXPECT_EQ(refused.error().kind, PlcError::kAcuteInputAngle) << name;
      continue;
    }
    ++non_acute;
    const Estimate2dResult r = run(plc, Algorithm2d::kRuppert);
    std::printf("[ counts   ] %s: %zu input points -> %zu vertices (Algorithm 1)\n", name.c_str(),
                plc.points.size(), r.vertices.size());
    expect_bounds(plc, r, worst);
    expect_conforming(r);
  }
  EXPECT_GE(non_acute, 4);  // box, double_hex, double_hex3, spiral, square_circle_hole
  worst.print("Algorithm 1, non-acute real files");
}

class RandomPlc : public ::testing::TestWithParam<Family2d> {};

// 6 families x 40 seeds = 240 random PLCs for Algorithm 3.
TEST_P(RandomPlc, Algorithm3TheoremBounds) {
  Worst worst;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const Plc2 plc = testing::random_plc_2d(GetParam(), seed);
    ASSERT_GE(plc.points.size(), 2u) << testing::family_name(GetParam()) << " " << seed;
    expect_bounds(plc, run(plc, Algorithm2d::kLfs), worst);
  }
  worst.print((std::string("Algorithm 3, ") + testing::family_name(GetParam())).c_str());
}

// Algorithm 1 on the non-acute draws of each family (all of them for rectilinear).
TEST_P(RandomPlc, Algorithm1TheoremBoundsAndConformityWhenNonAcute) {
  Worst worst;
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const Plc2 plc = testing::random_plc_2d(GetParam(), seed);
    if (smallest_input_angle(plc).degrees < 90) continue;
    const Estimate2dResult r = run(plc, Algorithm2d::kRuppert);
    expect_bounds(plc, r, worst);
    expect_conforming(r);
  }
  if (GetParam() == Family2d::kRectilinear) {
    EXPECT_EQ(worst.runs, 40u);
  }
  if (worst.runs > 0) worst.print((std::string("Algorithm 1, ") + testing::family_name(GetParam())).c_str());
}

// Scaling by a power of two changes no predicate and no rounding: estimates scale exactly.
// Other transformations (translation, rotation, scaling by 3) keep the bounds.
TEST_P(RandomPlc, TransformedCopies) {
  Worst worst;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const Plc2 plc = testing::random_plc_2d(GetParam(), seed);
    const Estimate2dResult base = run(plc, Algorithm2d::kLfs);
    // Also near both ends of the coordinate range (docs/ALGORITHMS.md §5, item 7).
    for (double k : {0.125, 1024.0, 0x1p160, 0x1p-140}) {
      const Plc2 scaled = testing::transformed(plc, k, 0, 0, 0);
      ASSERT_FALSE(validate(scaled)) << plc.source << " scaled by " << k;
      const Estimate2dResult r = run(scaled, Algorithm2d::kLfs);
      ASSERT_EQ(r.vertices.size(), base.vertices.size());
      for (std::size_t i = 0; i < plc.points.size(); ++i) {
        EXPECT_EQ(r.nearest_distance[i], k * base.nearest_distance[i]) << plc.source << " point " << i;
      }
    }
    struct T {
      double scale, theta, tx, ty;
    };
    for (const T& t : {T{1, 0, 1000.5, -37.25}, T{1, 0.7, 0, 0}, T{3, 2.1, -5, 9}, T{1e-6, 0, 0, 0}}) {
      Plc2 copy = testing::transformed(plc, t.scale, t.theta, t.tx, t.ty);
      if (validate(copy)) continue;  // rounding made it invalid (e.g. a point now on a segment)
      copy.source = plc.source + " transformed";
      expect_bounds(copy, run(copy, Algorithm2d::kLfs), worst);
    }
  }
  worst.print((std::string("Algorithm 3, transformed ") + testing::family_name(GetParam())).c_str());
}

INSTANTIATE_TEST_SUITE_P(Families, RandomPlc,
                         ::testing::Values(Family2d::kFan, Family2d::kNearlyTouching,
                                           Family2d::kFreePoints, Family2d::kGrid,
                                           Family2d::kRandomSegments, Family2d::kRectilinear),
                         [](const auto& info) {
                           std::string n = testing::family_name(info.param);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// A fan of segments 1 degree apart: Algorithm 1 would refine without end near the apex;
// Algorithm 3 terminates with the bounds.
// estimate_2d frees the mesh while it builds the result (Refinement2d::finish_and_release,
// Mesh2d::release_into); the result must be finish()'s, field for field, for both
// algorithms, complete or stopped by a budget.
TEST(Refinement2d, FinishAndReleaseGivesFinishsResult) {
  std::size_t compared = 0;
  for (Family2d family : {Family2d::kFan, Family2d::kRandomSegments, Family2d::kRectilinear}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const Plc2 plc = testing::random_plc_2d(family, seed);
      for (std::size_t budget : {std::size_t{0}, std::size_t{300}}) {
        for (Algorithm2d algorithm : {Algorithm2d::kLfs, Algorithm2d::kRuppert}) {
          Estimate2dOptions options;
          options.algorithm = algorithm;
          options.force = true;  // Algorithm 1 on acute input: a budget ends it if need be
          options.max_vertices = budget > 0 ? budget : 200'000;
          auto kept = Refinement2d::start(plc, options), released = Refinement2d::start(plc, options);
          ASSERT_TRUE(kept.ok() && released.ok());
          const Result<Estimate2dResult> ra = kept->finish(), rb = released->finish_and_release();
          ASSERT_TRUE(ra.ok() && rb.ok());
          const Estimate2dResult &a = *ra, &b = *rb;
          SCOPED_TRACE(plc.source + " budget " + std::to_string(budget));
          testing::expect_same_result(a, b);
          EXPECT_GT(b.vertices.size(), plc.points.size());  // refined: something to free
          EXPECT_EQ(a.triangles, b.triangles);
          EXPECT_TRUE(released->finished());
          EXPECT_FALSE(released->run_next_step());
          const Estimate2dResult after = released->snapshot();
          EXPECT_TRUE(after.vertices.empty());
          EXPECT_EQ(after.steps.size(), b.steps.size());
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 36u);
}

TEST(Algorithm3, OneDegreeFanTerminatesWithBounds) {
  Plc2 plc;
  plc.source = "fan-1-degree";
  plc.points.push_back({0, 0});
  for (int i = 0; i < 5; ++i) {
    const double th = i * std::numbers::pi / 180.0;
    plc.points.push_back({std::cos(th), std::sin(th)});
    plc.segments.push_back(Segment{PointId{0}, PointId{static_cast<std::uint32_t>(i + 1)}, 0, 0});
  }
  ASSERT_FALSE(validate(plc));
  Worst worst;
  expect_bounds(plc, run(plc, Algorithm2d::kLfs), worst);
}

TEST(Algorithm1, RefusesAcuteInputUnlessForced) {
  Plc2 plc;
  plc.source = "acute.poly";
  plc.points = {{0, 0}, {1, 0}, {1, 0.5}};
  plc.segments = {Segment{PointId{0}, PointId{1}, 0, 4}, Segment{PointId{0}, PointId{2}, 0, 5}};
  Result<Estimate2dResult> r = estimate_2d(plc, ruppert_options(false));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, PlcError::kAcuteInputAngle);
  EXPECT_NE(r.error().message.find("26.57"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().line, 5u);
  Result<Estimate2dResult> forced =
      estimate_2d(plc, ruppert_options(true));
  EXPECT_TRUE(forced.ok());
}

TEST(Algorithm1, RightAngleIsNotAcute) {
  Plc2 plc;
  plc.points = {{0, 0}, {1, 0}, {0, 1}};
  plc.segments = {Segment{PointId{0}, PointId{1}}, Segment{PointId{0}, PointId{2}}};
  EXPECT_EQ(smallest_input_angle(plc).degrees, 90.0);
  EXPECT_TRUE(estimate_2d(plc, ruppert_options(false)).ok());
}

TEST(Estimate2d, NeedsTwoPoints) {
  Plc2 plc;
  plc.points = {{0, 0}};
  Result<Estimate2dResult> r = estimate_2d(plc);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, PlcError::kNoPoints);
}

TEST(Estimate2d, PointsOnlyGiveNearestNeighbourExactly) {
  Plc2 plc;
  plc.points = {{0, 0}, {3, 0}, {0, 1}, {10, 10}};
  const Estimate2dResult r = run(plc, Algorithm2d::kLfs);
  EXPECT_EQ(r.vertices.size(), 4u);
  EXPECT_EQ(r.nearest_distance[0], 1.0);
  EXPECT_EQ(r.nearest_distance[1], 3.0);
  EXPECT_EQ(r.nearest_distance[3], std::sqrt(7.0 * 7.0 + 10.0 * 10.0));
  EXPECT_EQ(r.nearest[0], 2u);
}

// The result's shape is 3D's: one record per step ("0", then "refine"), counts adding
// up to the final vertex list, and the step a partial run stopped in.
TEST(Estimate2d, ResultRecordsEveryStep) {
  const Plc2 plc = testing::random_plc_2d(Family2d::kNearlyTouching, 3);
  const Estimate2dResult r = run(plc, Algorithm2d::kLfs);
  ASSERT_EQ(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[0].step, "0");
  EXPECT_EQ(r.steps[0].vertices, plc.points.size());
  EXPECT_EQ(r.steps[0].inserted, plc.points.size());
  EXPECT_EQ(r.steps[1].step, "refine");
  EXPECT_EQ(r.steps[1].vertices, r.vertices.size());
  EXPECT_EQ(r.steps[1].inserted, r.vertices.size() - plc.points.size());
  EXPECT_TRUE(r.stopped_in_step.empty());
  Estimate2dOptions options;
  options.max_vertices = plc.points.size() + 2;
  const Result<Estimate2dResult> partial = estimate_2d(plc, options);
  ASSERT_TRUE(partial.ok());
  EXPECT_EQ(partial->stopped_in_step, "refine");
  ASSERT_EQ(partial->steps.size(), 2u);
  EXPECT_EQ(partial->steps[1].vertices, plc.points.size() + 2);
}

// A cancel (Estimate2dOptions::cancel) set during the run, here from the progress callback,
// stops it at the next check with status kCancelled and the partial result a vertex
// budget at the same count gives; a flag set before the run stops it in Step 0, with no
// vertices (testing::cancel_runs).
TEST(Estimate2d, CancelStopsWithPartialResult) {
  // Two parallel segments 1e-4 apart, the short one's ends in the long one's diametral
  // disk: Algorithm 3 splits them down to about that length.
  Plc2 plc;
  plc.points = {{0, 0}, {1, 0}, {0.3, 1e-4}, {0.7, 1e-4}};
  plc.segments = {{PointId{0}, PointId{1}}, {PointId{2}, PointId{3}}};
  ASSERT_FALSE(validate(plc));
  const auto runs = testing::cancel_runs<Estimate2dOptions>(
      plc, [](const Plc2& p, const Estimate2dOptions& o) { return estimate_2d(p, o); });
  const Estimate2dResult& r = runs.cancelled;
  EXPECT_STREQ(run_status_name(r.status), "cancelled");
  EXPECT_EQ(r.stopped_in_step, "refine");
  EXPECT_NE(r.stop_message.find("cancelled in the refinement step"), std::string::npos) << r.stop_message;
  EXPECT_GE(r.vertices.size(), plc.points.size() + 1024);
  EXPECT_EQ(r.triangles, runs.budget.triangles);
}

TEST(Estimate2d, VertexBudgetStopsWithPartialResult) {
  const Plc2 plc = testing::random_plc_2d(Family2d::kNearlyTouching, 3);
  const Estimate2dResult full = run(plc, Algorithm2d::kLfs);
  ASSERT_GT(full.vertices.size(), plc.points.size() + 2);
  Estimate2dOptions options;
  options.max_vertices = plc.points.size() + 2;
  Result<Estimate2dResult> r = estimate_2d(plc, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, RunStatus::kVertexBudget);
  EXPECT_EQ(r->vertices.size(), plc.points.size() + 2);
  EXPECT_NE(r->stop_message.find("vertex budget"), std::string::npos);
  EXPECT_EQ(r->nearest_distance.size(), plc.points.size());
}

TEST(Estimate2d, Deterministic) {
  const Plc2 plc = testing::random_plc_2d(Family2d::kGrid, 7);
  const Estimate2dResult a = run(plc, Algorithm2d::kLfs), b = run(plc, Algorithm2d::kLfs);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i].p.x, b.vertices[i].p.x);
    EXPECT_EQ(a.vertices[i].p.y, b.vertices[i].p.y);
  }
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(Estimate2d, SubsegmentsChainEachSegmentInOrder) {
  const Plc2 plc = testing::random_plc_2d(Family2d::kFan, 5);
  const Estimate2dResult r = run(plc, Algorithm2d::kLfs);
  std::size_t k = 0;
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    ASSERT_LT(k, r.subsegments.size());
    EXPECT_EQ(r.subsegments[k].a, plc.segments[s].a.value);
    while (r.subsegments[k].b != plc.segments[s].b.value) {
      EXPECT_EQ(r.subsegments[k].segment.value, s);
      EXPECT_EQ(r.subsegments[k + 1].a, r.subsegments[k].b);
      ++k;
    }
    ++k;
  }
  EXPECT_EQ(k, r.subsegments.size());
}

// The rules, one by one, on a hand-made mesh. Segments at p0 = (0, 0): 0 to (4, 0),
// 1 to (4, 2) (26.6 degrees from segment 0), 3 to (0, 4) (90 degrees); segment 2 is far away.
class Rules : public ::testing::Test {
 protected:
  void SetUp() override {
    plc_.points = {{0, 0}, {4, 0}, {4, 2}, {10, 10}, {11, 10}, {0, 4}};
    plc_.segments = {Segment{PointId{0}, PointId{1}}, Segment{PointId{0}, PointId{2}},
                     Segment{PointId{3}, PointId{4}}, Segment{PointId{0}, PointId{5}}};
    mesh_ = std::make_unique<refine2d::Mesh2d>(plc_);
  }
  Plc2 plc_;
  std::unique_ptr<refine2d::Mesh2d> mesh_;
};

TEST_F(Rules, OneFeatureSizeWitnessFromLabels) {
  using refine2d::Sub;
  const Sub s0{0, 1, SegmentId{0}};
  EXPECT_FALSE(refine2d::is_1fs_witness(*mesh_, 0, s0));  // its own end
  EXPECT_TRUE(refine2d::is_1fs_witness(*mesh_, 2, s0));   // an input point not on s
  EXPECT_TRUE(refine2d::is_1fs_witness(*mesh_, 3, s0));
  // m = (2, 1) lies inside segment 1, which holds p0, an end of s0: not a witness...
  const refine2d::VertexIndex m = mesh_->split(Sub{0, 2, SegmentId{1}});
  EXPECT_FALSE(refine2d::is_1fs_witness(*mesh_, m, s0));
  // ...but it is one for a piece of segment 0 that does not reach p0.
  const refine2d::VertexIndex m1 = mesh_->split(s0);                         // (2, 0)
  const refine2d::VertexIndex m2 = mesh_->split(Sub{m1, 1, SegmentId{0}});   // (3, 0)
  EXPECT_TRUE(refine2d::is_1fs_witness(*mesh_, m, Sub{m1, m2, SegmentId{0}}));
  // A vertex inside s's own input segment never is.
  EXPECT_FALSE(refine2d::is_1fs_witness(*mesh_, m1, Sub{m2, 1, SegmentId{0}}));
}

TEST_F(Rules, SpindleLengthRule) {
  using refine2d::Sub;
  const Sub s0{0, 1, SegmentId{0}};  // length 4
  // Segment 3 split once: its end piece at p0 has length 2, and 4 is not MORE than twice 2.
  const refine2d::VertexIndex m = mesh_->split(Sub{0, 5, SegmentId{3}});   // (0, 2)
  EXPECT_FALSE(refine2d::longer_than_twice_spindle_min(*mesh_, s0));
  // Split again: length 1, and now 4 > 2.
  const refine2d::VertexIndex m2 = mesh_->split(Sub{0, m, SegmentId{3}});  // (0, 1)
  EXPECT_TRUE(refine2d::longer_than_twice_spindle_min(*mesh_, s0));
  EXPECT_FALSE(refine2d::longer_than_twice_spindle_min(*mesh_, Sub{0, m2, SegmentId{3}}));
  // A non-end segment's spindle is itself alone.
  EXPECT_FALSE(refine2d::longer_than_twice_spindle_min(*mesh_, Sub{m2, m, SegmentId{3}}));
}

TEST_F(Rules, Algorithm3NeedsAWitnessOrALongSpindleMember) {
  using refine2d::Sub;
  const Sub s0{0, 1, SegmentId{0}};
  refine2d::Algorithm3Rule rule;
  refine2d::Algorithm1Rule ruppert;
  // Segment 0's diametral disk (centre (2, 0), radius 2) holds no vertex.
  EXPECT_FALSE(rule.is_unacceptable(*mesh_, s0));
  EXPECT_FALSE(ruppert.is_unacceptable(*mesh_, s0));
  // (2, 1) is inside it but on an adjacent segment (no witness), and 4 is not more than
  // twice |(0,0)-(2,1)| = 4.47: acceptable for Algorithm 3, encroached for Algorithm 1.
  const refine2d::VertexIndex m = mesh_->split(Sub{0, 2, SegmentId{1}});
  EXPECT_FALSE(rule.is_unacceptable(*mesh_, s0));
  EXPECT_TRUE(ruppert.is_unacceptable(*mesh_, s0));
  // After (1, 0.5) the spindle's shortest member is 1.12 and 4 > 2.24: unacceptable.
  mesh_->split(Sub{0, m, SegmentId{1}});
  EXPECT_TRUE(rule.is_unacceptable(*mesh_, s0));
  // An input point inside the disk is a witness: (2, 0.5) would be; check with a PLC.
  Plc2 plc = plc_;
  plc.points.push_back({2, -0.5});
  refine2d::Mesh2d mesh(plc);
  EXPECT_TRUE(rule.is_unacceptable(mesh, s0));
}

}  // namespace
}  // namespace delfs
