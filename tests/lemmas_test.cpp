// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 4 one step at a time (algorithm4.h), and the paper's intermediate lemmas
// checked between the steps against the brute-force oracle (docs/ALGORITHMS.md §4):
// Step 1a's properties (the setting of Lemma 5's base case), Lemmas 6 and 7 after Step 1b,
// Lemmas 8 and 9 after Step 2a, Lemma 10 during and after Step 2b. "Throughout a step" is
// checked by stopping the step part way with a vertex budget and looking at the mesh then.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "delfs/algorithm4.h"
#include "delfs/estimate_2d.h"
#include "delfs/refinement_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/oracle.h"
#include "delfs/validate.h"
#include "random_plc.h"
#include "random_plc_3d.h"

namespace delfs {
namespace {

using testing::Family3d;

// Both sides of every bound are computed in floating point.
constexpr double kSlack = 1e-9;

struct Named {
  std::string name;
  Plc3 plc;
};

// The paper's four examples and three seeds of every random family.
std::vector<Named> inputs() {
  std::vector<Named> out;
  for (const std::string& name : paper_example_names()) out.push_back({name, *paper_example(name)});
  for (Family3d f : {Family3d::kDihedral, Family3d::kParallel, Family3d::kNonConvex,
                     Family3d::kHoles, Family3d::kFreeSegments}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      out.push_back({std::string(testing::family_name(f)) + "#" + std::to_string(seed),
                     testing::random_plc_3d(f, seed)});
    }
  }
  for (Named& n : out) {
    build_topology(n.plc);
    EXPECT_FALSE(validate(n.plc).has_value()) << n.name;
  }
  return out;
}

double distance(const Point3& a, const Point3& b) {
  return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

Point3 lerp(const Point3& a, const Point3& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

double point_segment_distance(const Point3& p, const Point3& a, const Point3& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z;
  const double len2 = dx * dx + dy * dy + dz * dz;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy + (p.z - a.z) * dz) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, lerp(a, b, t));
}

// The distance between segments [a, b] and [c, d]: the four end-to-segment distances, and
// the interior pair where the two lines come closest when it lies inside both.
double segment_distance(const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
  double best = std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                          point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = d.x - c.x, vy = d.y - c.y, vz = d.z - c.z;
  const double wx = a.x - c.x, wy = a.y - c.y, wz = a.z - c.z;
  const double uu = ux * ux + uy * uy + uz * uz, uv = ux * vx + uy * vy + uz * vz;
  const double vv = vx * vx + vy * vy + vz * vz, uw = ux * wx + uy * wy + uz * wz;
  const double vw = vx * wx + vy * wy + vz * wz;
  const double den = uu * vv - uv * uv;
  if (den > 1e-12 * uu * vv) {
    const double s = (uv * vw - vv * uw) / den, t = (uu * vw - uv * uw) / den;
    if (s > 0 && s < 1 && t > 0 && t < 1) best = std::min(best, distance(lerp(a, b, s), lerp(c, d, t)));
  }
  return best;
}

// One subsegment of a snapshot, with what the lemmas need.
struct Piece {
  Point3 a, b;
  double length = 0;
  bool end_segment = false;
  std::uint32_t va = 0, vb = 0;
  SegmentId segment;
};

std::vector<Piece> pieces(const Estimate3dResult& r) {
  std::vector<Piece> out;
  for (const Subsegment3& s : r.subsegments) {
    Piece p;
    p.va = s.a;
    p.vb = s.b;
    p.a = r.vertices[s.a].p;
    p.b = r.vertices[s.b].p;
    p.length = distance(p.a, p.b);
    p.end_segment = is_end_segment(s.a, s.b, r.input_points);
    p.segment = s.segment;
    out.push_back(p);
  }
  return out;
}

// Checks `lower * reference(s) <= |s|` (or `|s| <= upper * reference(s)`) on every piece.
void expect_lower(const std::string& what, const std::vector<Piece>& ps, double factor,
                  const std::function<double(const Piece&)>& reference) {
  double worst = INFINITY;
  for (const Piece& p : ps) {
    const double ref = reference(p);
    worst = std::min(worst, p.length / (factor * ref));
    EXPECT_GE(p.length, factor * ref * (1 - kSlack))
        << what << ": |s| = " << p.length << ", reference " << ref << " on segment " << p.segment.value;
  }
  std::printf("  %s: worst |s| / bound = %.4f over %zu subsegments\n", what.c_str(), worst, ps.size());
}
void expect_upper(const std::string& what, const std::vector<Piece>& ps, double factor,
                  const std::function<double(const Piece&)>& reference) {
  double worst = 0;
  for (const Piece& p : ps) {
    const double ref = reference(p);
    worst = std::max(worst, p.length / (factor * ref));
    EXPECT_LE(p.length, factor * ref * (1 + kSlack))
        << what << ": |s| = " << p.length << ", reference " << ref << " on segment " << p.segment.value;
  }
  std::printf("  %s: worst |s| / bound = %.4f over %zu subsegments\n", what.c_str(), worst, ps.size());
}

// Runs a fresh Algorithm4 until `step` is next, then runs that step under a vertex budget
// `extra` vertices above the count before it: the mesh part way through the step.
Estimate3dResult part_way_through(const Plc3& plc, const std::string& step, std::size_t extra,
                                  Step2aSplit split = Step2aSplit::kFourths) {
  Estimate3dOptions options;
  options.step2a = split;
  auto probe = Algorithm4::start(plc, options);
  EXPECT_TRUE(probe.ok());
  while (probe->next_step() != step) probe->run_next_step();
  options.max_vertices = probe->snapshot().vertices.size() + extra;
  auto run = Algorithm4::start(plc, options);
  while (run->next_step() != step) run->run_next_step();
  run->run_next_step();
  return run->snapshot();
}

TEST(Algorithm4Steps, StepByStepGivesEstimate3dsResult) {
  for (const Named& in : inputs()) {
    SCOPED_TRACE(in.name);
    auto run = Algorithm4::start(in.plc);
    ASSERT_TRUE(run.ok());
    EXPECT_STREQ(run->current_step(), "");
    EXPECT_STREQ(run->next_step(), "0");
    EXPECT_TRUE(run->snapshot().vertices.empty());
    std::vector<std::string> seen;
    std::size_t last = 0;
    while (!run->finished()) {
      const std::string next = run->next_step();
      ASSERT_TRUE(run->run_next_step());
      EXPECT_EQ(run->current_step(), next);
      seen.push_back(next);
      const Estimate3dResult now = run->snapshot();
      EXPECT_GE(now.vertices.size(), last);  // steps only insert
      last = now.vertices.size();
      ASSERT_EQ(now.steps.size(), seen.size());
      EXPECT_EQ(now.steps.back().step, next);
      EXPECT_EQ(now.steps.back().vertices, now.vertices.size());
    }
    EXPECT_EQ(seen, std::vector<std::string>(Algorithm4::steps().begin(), Algorithm4::steps().end()));
    EXPECT_FALSE(run->run_next_step());
    const Result<Estimate3dResult> finished = run->finish();
    ASSERT_TRUE(finished.ok());
    const Estimate3dResult& stepped = *finished;
    auto whole = estimate_3d(in.plc);
    ASSERT_TRUE(whole.ok());
    ASSERT_EQ(stepped.vertices.size(), whole->vertices.size());
    for (std::size_t i = 0; i < stepped.vertices.size(); ++i) {
      ASSERT_EQ(stepped.vertices[i].p.x, whole->vertices[i].p.x);
      ASSERT_EQ(stepped.vertices[i].p.y, whole->vertices[i].p.y);
      ASSERT_EQ(stepped.vertices[i].p.z, whole->vertices[i].p.z);
    }
    EXPECT_EQ(stepped.subsegments.size(), whole->subsegments.size());
    EXPECT_EQ(stepped.face_triangles.size(), whole->face_triangles.size());
    EXPECT_EQ(stepped.nearest_distance, whole->nearest_distance);
  }
}

TEST(Algorithm4Steps, TooFewPointsIsAnError) {
  Plc3 plc;
  plc.points.push_back({0, 0, 0});
  auto run = Algorithm4::start(plc);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error().kind, PlcError::kNoPoints);
}

TEST(Algorithm4Steps, ABudgetStopFinishesTheRunInItsStep) {
  const Plc3 plc = *paper_example("wheel");
  Estimate3dOptions options;
  options.max_vertices = 300;  // Step 1a ends at 176 vertices, Step 1b at 504
  auto run = Algorithm4::start(plc, options);
  ASSERT_TRUE(run.ok());
  while (run->run_next_step()) {
  }
  EXPECT_STREQ(run->current_step(), "1b");
  EXPECT_STREQ(run->next_step(), "");
  EXPECT_EQ(run->status(), RunStatus::kVertexBudget);
  EXPECT_EQ(run->snapshot().vertices.size(), 300u);
}

// After Step 1a (the setting of Lemma 5 and of Lemma 6's base case): N(q0) = lfs_0(q0)/3 at
// every input point on a segment, where lfs_0(q0) is N(q0) after Step 0; a non-end
// subsegment is at least as long as an end segment next to it; end segments at different
// input points are at least as far apart as the longer of the two.
TEST(Lemmas, StepOneAProperties) {
  for (const Named& in : inputs()) {
    SCOPED_TRACE(in.name);
    auto run = Algorithm4::start(in.plc);
    ASSERT_TRUE(run.ok());
    run->run_next_step();
    const std::vector<double> lfs0 = run->snapshot().nearest_distance;
    run->run_next_step();
    const Estimate3dResult r = run->snapshot();
    std::vector<bool> on_segment(in.plc.points.size(), false);
    for (const Segment& s : in.plc.segments) on_segment[s.a.value] = on_segment[s.b.value] = true;
    for (std::size_t q = 0; q < lfs0.size(); ++q) {
      if (on_segment[q]) {
        EXPECT_NEAR(r.nearest_distance[q], lfs0[q] / 3, kSlack * lfs0[q]) << "point " << q;
      } else {
        EXPECT_GE(r.nearest_distance[q], lfs0[q] / 3 * (1 - kSlack)) << "point " << q;
      }
    }
    const std::vector<Piece> ps = pieces(r);
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      // Pieces of one segment are listed along it.
      if (i + 1 < ps.size() && ps[i + 1].segment == ps[i].segment &&
          ps[i].end_segment != ps[i + 1].end_segment) {
        const Piece& e = ps[i].end_segment ? ps[i] : ps[i + 1];
        const Piece& n = ps[i].end_segment ? ps[i + 1] : ps[i];
        EXPECT_GE(n.length, e.length * (1 - kSlack)) << "segment " << ps[i].segment.value;
      }
      if (!ps[i].end_segment) continue;
      const std::uint32_t qi = ps[i].va < r.input_points ? ps[i].va : ps[i].vb;
      for (std::size_t j = i + 1; j < ps.size(); ++j) {
        if (!ps[j].end_segment) continue;
        const std::uint32_t qj = ps[j].va < r.input_points ? ps[j].va : ps[j].vb;
        if (qi == qj) continue;  // the same spindle
        ++pairs;
        const double d = segment_distance(ps[i].a, ps[i].b, ps[j].a, ps[j].b);
        EXPECT_GE(d, std::max(ps[i].length, ps[j].length) * (1 - kSlack))
            << "end segments at points " << qi << " and " << qj;
      }
    }
    EXPECT_GT(pairs, 0u);
  }
}

// Lemma 6 (throughout Step 1b): fs_1(s)/4 <= |s|. Lemma 7 (at its end): |s| <= sqrt(2) fs_1(s).
TEST(Lemmas, SixAndSevenInStepOneB) {
  for (const Named& in : inputs()) {
    SCOPED_TRACE(in.name);
    const Oracle oracle(in.plc);
    auto fs1 = [&](const Piece& p) { return oracle.fs_1(p.a, p.b, p.end_segment).value; };
    for (std::size_t extra : {5u, 40u}) {
      const std::vector<Piece> during = pieces(part_way_through(in.plc, "1b", extra));
      expect_lower(in.name + " Lemma 6 during Step 1b", during, 0.25, fs1);
    }
    auto run = Algorithm4::start(in.plc);
    ASSERT_TRUE(run.ok());
    for (int k = 0; k < 3; ++k) run->run_next_step();
    ASSERT_STREQ(run->current_step(), "1b");
    const std::vector<Piece> after = pieces(run->snapshot());
    expect_lower(in.name + " Lemma 6 after Step 1b", after, 0.25, fs1);
    expect_upper(in.name + " Lemma 7 after Step 1b", after, std::sqrt(2.0), fs1);
  }
}

// After Step 2a: Lemma 9, fs_1(s)/16 <= |s|, in fourths and in halves; Lemma 8,
// |s| <= lfs_1(s)/(2 sqrt 2), in fourths (its proof needs them).
TEST(Lemmas, EightAndNineAfterStepTwoA) {
  for (const Named& in : inputs()) {
    SCOPED_TRACE(in.name);
    const Oracle oracle(in.plc);
    auto fs1 = [&](const Piece& p) { return oracle.fs_1(p.a, p.b, p.end_segment).value; };
    auto lfs1 = [&](const Piece& p) { return oracle.lfs_1(p.a, p.b).value; };
    for (Step2aSplit split : {Step2aSplit::kFourths, Step2aSplit::kHalves}) {
      Estimate3dOptions options;
      options.step2a = split;
      auto run = Algorithm4::start(in.plc, options);
      ASSERT_TRUE(run.ok());
      for (int k = 0; k < 4; ++k) run->run_next_step();
      ASSERT_STREQ(run->current_step(), "2a");
      const std::vector<Piece> after = pieces(run->snapshot());
      const std::string tag = split == Step2aSplit::kFourths ? " (fourths)" : " (halves)";
      expect_lower(in.name + " Lemma 9" + tag, after, 1.0 / 16, fs1);
      if (split == Step2aSplit::kFourths) {
        expect_upper(in.name + " Lemma 8" + tag, after, 1 / (2 * std::sqrt(2.0)), lfs1);
      }
    }
  }
}

// Lemma 10 (throughout Step 2b): min(fs_1(s)/16, lfs(s)/4) <= |s|, part way and at the end.
TEST(Lemmas, TenThroughoutStepTwoB) {
  for (const Named& in : inputs()) {
    SCOPED_TRACE(in.name);
    const Oracle oracle(in.plc);
    auto bound = [&](const Piece& p) {
      return std::min(oracle.fs_1(p.a, p.b, p.end_segment).value / 16, oracle.lfs(p.a, p.b).value / 4);
    };
    for (std::size_t extra : {10u, 200u}) {
      const std::vector<Piece> during = pieces(part_way_through(in.plc, "2b", extra));
      expect_lower(in.name + " Lemma 10 during Step 2b", during, 1.0, bound);
    }
    auto run = Algorithm4::start(in.plc);
    ASSERT_TRUE(run.ok());
    const Result<Estimate3dResult> finished = run->finish();
    ASSERT_TRUE(finished.ok());
    const Estimate3dResult& r = *finished;
    ASSERT_EQ(r.status, RunStatus::kComplete);
    expect_lower(in.name + " Lemma 10 after Step 2b", pieces(r), 1.0, bound);
  }
}

}  // namespace
}  // namespace delfs

namespace delfs {
namespace {

// 2D: the same step-by-step object, and Theorem 2's "at any point during Algorithm 3":
// lfs(q0)/2 <= N(q0) part way through the refinement (stopped by a vertex budget), not
// only at its end.
TEST(Refinement2dSteps, StepByStepGivesEstimate2dsResultAndTheoremTwoHoldsPartWay) {
  using testing::Family2d;
  for (Family2d f : {Family2d::kFan, Family2d::kNearlyTouching, Family2d::kFreePoints,
                     Family2d::kGrid, Family2d::kRandomSegments}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const Plc2 plc = testing::random_plc_2d(f, seed);
      SCOPED_TRACE(std::string(testing::family_name(f)) + "#" + std::to_string(seed));
      ASSERT_FALSE(validate(plc).has_value());
      auto run = Refinement2d::start(plc);
      ASSERT_TRUE(run.ok());
      EXPECT_STREQ(run->next_step(), "0");
      EXPECT_TRUE(run->snapshot().vertices.empty());
      ASSERT_TRUE(run->run_next_step());
      EXPECT_STREQ(run->current_step(), "0");
      const Estimate2dResult step0 = run->snapshot();
      EXPECT_EQ(step0.vertices.size(), plc.points.size());
      const Result<Estimate2dResult> finished = run->finish();
      ASSERT_TRUE(finished.ok());
      const Estimate2dResult& stepped = *finished;
      EXPECT_TRUE(run->finished());
      EXPECT_STREQ(run->current_step(), "refine");
      EXPECT_FALSE(run->run_next_step());
      auto whole = estimate_2d(plc);
      ASSERT_TRUE(whole.ok());
      EXPECT_EQ(stepped.nearest_distance, whole->nearest_distance);
      ASSERT_EQ(stepped.vertices.size(), whole->vertices.size());
      EXPECT_EQ(stepped.steps.back().inserted, whole->steps.back().inserted);
      EXPECT_EQ(whole->steps.back().inserted, whole->vertices.size() - plc.points.size());

      const Oracle oracle(plc);
      const std::size_t inserted = whole->vertices.size() - plc.points.size();
      for (std::size_t part : {inserted / 4, inserted / 2}) {
        Estimate2dOptions options;
        options.max_vertices = plc.points.size() + part;
        auto partial = Refinement2d::start(plc, options);
        ASSERT_TRUE(partial.ok());
        const Result<Estimate2dResult> finished = partial->finish();
        ASSERT_TRUE(finished.ok());
        const Estimate2dResult& r = *finished;
        for (std::uint32_t q = 0; q < plc.points.size(); ++q) {
          const double lfs = oracle.lfs_at_point(PointId{q}).value;
          EXPECT_GE(r.nearest_distance[q], lfs / 2 * (1 - kSlack)) << "point " << q << " after " << part;
        }
      }
    }
  }
}

TEST(Refinement2dSteps, AlgorithmOneRefusesAcuteInputAtStart) {
  const Plc2 plc = testing::random_plc_2d(testing::Family2d::kFan, 1);
  Estimate2dOptions options;
  options.algorithm = Algorithm2d::kRuppert;
  auto run = Refinement2d::start(plc, options);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error().kind, PlcError::kAcuteInputAngle);
}

}  // namespace
}  // namespace delfs
