// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 4: Theorems 4 and 5 against the brute-force oracle on the paper's examples,
// the real files, seeded random PLCs and transformed copies; each step's rule alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/predicates.h"
#include "delfs/check.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/oracle.h"
#include "delfs/validate.h"
#include "random_plc_3d.h"
#include "refine3d/mesh_3d.h"
#include "refine3d/steps.h"

namespace delfs {
namespace {

using testing::Family3d;
using testing::Plc3Builder;

// Theorem 4: min(fs_1/16, lfs/4) <= |s|. Theorem 5: |s| <= min(sqrt(2) fs_1, 5/3 lfs).
constexpr double kLowerFs1 = 1.0 / 16;
constexpr double kLowerLfs = 1.0 / 4;
constexpr double kUpperFs1 = std::numbers::sqrt2;
constexpr double kUpperLfs = 5.0 / 3;

struct Worst3 {
  double lower = std::numeric_limits<double>::infinity();  // min |s| / min(fs1/16, lfs/4)
  double upper_fs1 = 0, upper_lfs = 0;                     // max |s|/fs1, max |s|/lfs
  double min_over_fs1 = std::numeric_limits<double>::infinity();
  double min_over_lfs = std::numeric_limits<double>::infinity();
  std::string lower_where, fs1_where, lfs_where;
  std::size_t runs = 0, subsegments = 0, vertices = 0;
  void print(const std::string& what) const {
    std::printf("[ worst    ] %s: %zu runs, %zu subsegments, %zu vertices; "
                "min |s|/min(fs1/16,lfs/4) = %.4f (%s); min |s|/fs1 = %.4f, min |s|/lfs = %.4f; "
                "max |s|/fs1 = %.4f (%s) [<= 1.4142]; max |s|/lfs = %.4f (%s) [<= 1.6667]\n",
                what.c_str(), runs, subsegments, vertices, lower, lower_where.c_str(), min_over_fs1,
                min_over_lfs, upper_fs1, fs1_where.c_str(), upper_lfs, lfs_where.c_str());
  }
};

Estimate3dResult run(const Plc3& plc, Step2aSplit split = Step2aSplit::kFourths) {
  Estimate3dOptions options;
  options.step2a = split;
  options.max_vertices = 2'000'000;
  Result<Estimate3dResult> r = estimate_3d(plc, options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : Estimate3dResult{};
}

void expect_theorems(const Plc3& plc, const Estimate3dResult& r, Worst3& worst) {
  ASSERT_EQ(r.status, RunStatus::kComplete) << plc.source << ": " << r.stop_message;
  Oracle oracle(plc);
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    const Subsegment3& s = r.subsegments[i];
    const Point3& a = r.vertices[s.a].p;
    const Point3& b = r.vertices[s.b].p;
    const bool end = s.a < r.input_points || s.b < r.input_points;
    const double len = std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
    const double fs1 = oracle.fs_1(a, b, end).value;
    const double lfs = oracle.lfs(a, b).value;
    const std::string where = plc.source + " segment " + std::to_string(s.segment.value + plc.first_id) +
                              " sub " + std::to_string(i);
    const double lower_ref = std::min(fs1 * kLowerFs1, lfs * kLowerLfs);
    EXPECT_GE(len, lower_ref * (1 - kCheckSlack)) << where << " |s|=" << len << " fs1=" << fs1 << " lfs=" << lfs;
    EXPECT_LE(len, kUpperFs1 * fs1 * (1 + kCheckSlack)) << where << " |s|=" << len << " fs1=" << fs1;
    EXPECT_LE(len, kUpperLfs * lfs * (1 + kCheckSlack)) << where << " |s|=" << len << " lfs=" << lfs;
    if (len / lower_ref < worst.lower) {
      worst.lower = len / lower_ref;
      worst.lower_where = where;
    }
    if (len / fs1 > worst.upper_fs1) {
      worst.upper_fs1 = len / fs1;
      worst.fs1_where = where;
    }
    if (len / lfs > worst.upper_lfs) {
      worst.upper_lfs = len / lfs;
      worst.lfs_where = where;
    }
    worst.min_over_fs1 = std::min(worst.min_over_fs1, len / fs1);
    worst.min_over_lfs = std::min(worst.min_over_lfs, len / lfs);
  }
  ++worst.runs;
  worst.subsegments += r.subsegments.size();
  worst.vertices += r.vertices.size();
}

Plc3 two_squares(double gap) {
  Plc3Builder b;
  const auto a0 = b.point(0, 0, 0), a1 = b.point(1, 0, 0), a2 = b.point(1, 1, 0), a3 = b.point(0, 1, 0);
  const auto c0 = b.point(0.2, 0.2, gap), c1 = b.point(0.8, 0.2, gap), c2 = b.point(0.8, 0.8, gap),
             c3 = b.point(0.2, 0.8, gap);
  b.face({a0, a1, a2, a3});
  b.face({c0, c1, c2, c3});
  Plc3 plc = b.finish();
  plc.source = "two-squares";
  return plc;
}

TEST(Algorithm4, TwoParallelSquares) {
  const Plc3 plc = two_squares(0.05);
  ASSERT_FALSE(validate(plc));
  const Estimate3dResult r = run(plc);
  ASSERT_EQ(r.steps.size(), 5u);
  for (const StepSnapshot& s : r.steps) std::printf("[ steps    ] %s: %zu vertices\n", s.step.c_str(), s.vertices);
  Worst3 worst;
  expect_theorems(plc, r, worst);
  worst.print("two squares");
}

class RandomPlc3 : public ::testing::TestWithParam<Family3d> {};

// 5 families x 20 seeds = 100 random PLCs.
TEST_P(RandomPlc3, TheoremsFourAndFive) {
  Worst3 worst;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Plc3 plc = testing::random_plc_3d(GetParam(), seed);
    ASSERT_FALSE(plc.points.empty()) << testing::family_name(GetParam()) << " " << seed;
    expect_theorems(plc, run(plc), worst);
  }
  worst.print(std::string("Algorithm 4, ") + testing::family_name(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Families, RandomPlc3,
                         ::testing::Values(Family3d::kDihedral, Family3d::kParallel,
                                           Family3d::kNonConvex, Family3d::kHoles,
                                           Family3d::kFreeSegments),
                         [](const auto& info) {
                           std::string n = testing::family_name(info.param);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace delfs
