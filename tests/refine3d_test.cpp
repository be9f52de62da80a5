// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 4: Theorems 4 and 5 against the brute-force oracle on the paper's examples,
// the real files, seeded random PLCs and transformed copies; each step's rule alone.
#include <gtest/gtest.h>

#include "test_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/predicates.h"
#include "core/vec3.h"
#include "delfs/algorithm4.h"
#include "delfs/check.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/oracle.h"
#include "delfs/validate.h"
#include "random_plc_3d.h"
#include "same_result.h"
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
    const bool end = is_end_segment(s.a, s.b, r.input_points);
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

// The result's shape is 2D's: N(q0), the vertex attaining it, and one record per step
// whose counts add up to the final vertex list.
TEST(Algorithm4, ResultRecordsTheNearestVertexAndEveryStep) {
  const Plc3 plc = two_squares(0.05);
  const Estimate3dResult r = run(plc);
  ASSERT_EQ(r.nearest.size(), plc.points.size());
  ASSERT_EQ(r.nearest_distance.size(), plc.points.size());
  for (std::size_t q = 0; q < plc.points.size(); ++q) {
    ASSERT_LT(r.nearest[q], r.vertices.size());
    EXPECT_NE(r.nearest[q], q);
    EXPECT_EQ(vec3::distance(r.vertices[q].p, r.vertices[r.nearest[q]].p), r.nearest_distance[q])
        << "point " << q;
  }
  const std::span<const char* const> names = Algorithm4::steps();
  ASSERT_EQ(r.steps.size(), names.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(r.steps[i].step, names[i]);
    total += r.steps[i].inserted;
    EXPECT_EQ(r.steps[i].vertices, total);
  }
  EXPECT_EQ(total, r.vertices.size());
  EXPECT_TRUE(r.stopped_in_step.empty());
}

TEST(Algorithm4, PaperExamplesFourths) {
  for (const std::string& name : paper_example_names()) {
    std::optional<Plc3> plc = paper_example(name);
    ASSERT_TRUE(plc.has_value()) << name;
    plc->source = name;
    ASSERT_FALSE(validate(*plc)) << name;
    const Estimate3dResult r = run(*plc);
    std::printf("[ steps    ] %s (fourths):", name.c_str());
    for (const StepSnapshot& s : r.steps) std::printf(" %s: %zu", s.step.c_str(), s.vertices);
    std::printf("\n");
    Worst3 worst;
    expect_theorems(*plc, r, worst);
    worst.print(name + ", Step 2a in fourths");
  }
}

// The paper reports that splitting into halves in Step 2a also terminates in practice and
// shrinks the output; its proof of Theorem 5 uses fourths (Lemma 8). We check the same
// bounds on halves too and keep the test: so far they hold on every example.
TEST(Algorithm4, PaperExamplesHalves) {
  for (const std::string& name : paper_example_names()) {
    std::optional<Plc3> plc = paper_example(name);
    ASSERT_TRUE(plc.has_value());
    plc->source = name;
    const Estimate3dResult fourths = run(*plc), halves = run(*plc, Step2aSplit::kHalves);
    std::printf("[ steps    ] %s (halves):", name.c_str());
    for (const StepSnapshot& s : halves.steps) std::printf(" %s: %zu", s.step.c_str(), s.vertices);
    std::printf("\n");
    EXPECT_LT(halves.vertices.size(), fourths.vertices.size()) << name;
    Worst3 worst;
    expect_theorems(*plc, halves, worst);
    worst.print(name + ", Step 2a in halves");
  }
}

// Regression: the wheel with its gap lowered from 0.08 to 0.065. With Step 2b's segment
// rule as the paper states it (the ends of s only), Step 2b split the end segment of one
// spoke's bottom edge at the axis (its lfs, the gap, is under its length) but not its
// neighbours'; the new non-end piece then had its fs_1 realized by the neighbouring
// spoke's long end segment, 18 degrees away, with no vertex on it near enough to be seen:
// |s| = 0.0167 > sqrt(2) fs_1 = sqrt(2) 0.0103 on three subsegments. Lemma 12's proof
// relies on adjacent end segments having equal lengths; with the spindle in Step 2b's
// rule (as in Step 1b's) they are split together and the bound holds.
TEST(Algorithm4, WheelWithLowerGapKeepsTheFs1UpperBound) {
  std::optional<Plc3> plc = paper_example("wheel");
  ASSERT_TRUE(plc.has_value());
  std::size_t moved = 0;
  for (Point3& p : plc->points) {
    if (p.z == 0.08) p.z = 0.065, ++moved;
    if (p.z == 0.88) p.z = 0.865, ++moved;
  }
  ASSERT_EQ(moved, 42u);  // the axis ends and both corners of every spoke's outer edge
  plc->source = "wheel, gap 0.065";
  ASSERT_FALSE(validate(*plc));
  Worst3 worst;
  expect_theorems(*plc, run(*plc), worst);
  worst.print("wheel, gap 0.065");
}

// Five triangles of casting.off around a 3.447-degree corner of one triangle: Step 2b's
// lfs witnesses (on faces) split one end segment at the corner and not the other, and
// the non-end subsegment next to the shorter one then saw no witness although the other
// edge passed 1e-5 from it (|s| / fs_1 = 8.3). Kept: end segments at an input point keep
// one length (longer_than_spindle, docs/algorithm.md, "Notes on the algorithm").
TEST(Algorithm4, CastingCornerKeepsTheFs1UpperBound) {
  Result<Plc3> plc = read_plc3(std::string(DELFS_SOURCE_DIR) + "/tests/data/regress/casting-apex.off");
  ASSERT_TRUE(plc.ok());
  ASSERT_FALSE(validate(*plc));
  Worst3 worst;
  expect_theorems(*plc, run(*plc), worst);
  worst.print("casting-apex.off");
}

// Every real 3D file that is a valid PLC (the two that are not are rejected in
// validate_test: degtri_four.off has a zero-area face, mpi.off non-planar faces).
TEST(Algorithm4, TheoremsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  Worst3 worst;
  for (const char* name : {"L.smesh", "bar2.poly", "cube.off", "cubes.off", "example.poly",
                           "schoenhardt.poly", "slit-1.smesh", "spike-1-10.smesh"}) {
    Result<Plc3> plc = read_plc3(delfs_test::data_dir() + "/3d/" + name);
    ASSERT_TRUE(plc.ok()) << name;
    ASSERT_FALSE(validate(*plc)) << name;
    plc->source = name;
    const Estimate3dResult r = run(*plc);
    std::printf("[ steps    ] %s:", name);
    for (const StepSnapshot& s : r.steps) std::printf(" %s: %zu", s.step.c_str(), s.vertices);
    std::printf("\n");
    expect_theorems(*plc, r, worst);
  }
  worst.print("Algorithm 4, real files");
}

// A 1-degree dihedral wedge: Step 2b refines the faces towards the shared edges (a large
// mesh: about a quarter of a million vertices) and terminates with the bounds.
TEST(Algorithm4, OneDegreeWedgeRealFile) {
  DELFS_NEEDS_REAL_FILES();
  Result<Plc3> plc = read_plc3(delfs_test::data_dir() + "/3d/wedge-1.smesh");
  ASSERT_TRUE(plc.ok());
  plc->source = "wedge-1.smesh";
  const Estimate3dResult r = run(*plc);
  Worst3 worst;
  expect_theorems(*plc, r, worst);
  worst.print("wedge-1.smesh");
}

// Scaling by a power of two changes no predicate and no rounding: the same mesh, every
// length scaled exactly. Rotations and translations (where rounding keeps the faces
// exactly planar, so the copy is still a valid PLC) keep the theorems.
TEST(Algorithm4, TransformedCopies) {
  Worst3 worst;
  std::size_t rotated_checked = 0;
  for (Family3d family : {Family3d::kParallel, Family3d::kNonConvex, Family3d::kFreeSegments}) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const Plc3 plc = testing::random_plc_3d(family, seed);
      const Estimate3dResult base = run(plc);
      // 0.25, and powers of two near both ends of the coordinate range (docs/ALGORITHMS.md
      // §5, item 7), where squares and fourth powers of differences are far from 1.
      for (double k : {0.25, 0x1p160, 0x1p-140}) {
        const Plc3 scaled = testing::transformed(plc, k, 0, {0, 0, 0});
        ASSERT_FALSE(validate(scaled)) << plc.source << " scaled by " << k;
        const Estimate3dResult r = run(scaled);
        ASSERT_EQ(r.vertices.size(), base.vertices.size()) << plc.source << " scaled by " << k;
        for (std::size_t i = 0; i < r.vertices.size(); ++i) {
          EXPECT_EQ(r.vertices[i].p.x, k * base.vertices[i].p.x);
          EXPECT_EQ(r.vertices[i].p.y, k * base.vertices[i].p.y);
          EXPECT_EQ(r.vertices[i].p.z, k * base.vertices[i].p.z);
        }
        for (std::size_t i = 0; i < plc.points.size(); ++i) {
          EXPECT_EQ(r.nearest_distance[i], k * base.nearest_distance[i]) << plc.source << " point " << i;
        }
      }
      Plc3 moved = testing::transformed(plc, 3.0, 0, {10.5, -2.25, 7});
      if (!validate(moved)) {  // translation can round a face off its plane
        moved.source = plc.source + " scaled and translated";
        expect_theorems(moved, run(moved), worst);
      }
    }
  }
  // Rotations round coordinates, so only faces that are triangles stay exactly planar:
  // two triangles a small gap apart and a free segment, turned about (1, 2, 3).
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    Plc3Builder b;
    const double gap = 0.02 * seed;
    b.face({b.point(0, 0, 0), b.point(1, 0, 0), b.point(0, 1, 0)});
    b.face({b.point(0.1, 0.1, gap), b.point(0.9, 0.05, gap), b.point(0.2, 0.8, gap * 2)});
    b.segment(b.point(-0.5, 0.3, 0.2), b.point(0.5, 0.3 + 0.1 * seed, 0.3));
    const Plc3 plc = b.finish();
    for (double theta : {0.5, 2.0}) {
      Plc3 copy = testing::transformed(plc, 3.0, theta, {10.5, -2.25, 7});
      ASSERT_FALSE(validate(copy)) << seed << " " << theta;
      copy.source = "two triangles #" + std::to_string(seed) + " rotated";
      expect_theorems(copy, run(copy), worst);
      ++rotated_checked;
    }
  }
  EXPECT_EQ(rotated_checked, 8u);
  worst.print("Algorithm 4, transformed copies");
}

// --- Each step's rule alone, on the meshes of hand-made PLCs. ---

// Runs Step 0 (on construction), then the steps of refine3d::kSteps up to `last`, as the
// driver does.
struct Stepped {
  explicit Stepped(const Plc3& plc) : ctx(plc, options, result), steps(refine3d::kSteps), mesh(step0()) {}
  void through(const std::string& last) {
    while (steps.current_step() != last && run_next()) {
    }
  }
  bool run_next() { return steps.run_next(ctx, [](const char*, double, std::size_t) {}); }
  refine3d::Mesh3d& step0() {
    run_next();
    return *ctx.mesh;
  }
  Estimate3dOptions options;
  Estimate3dResult result;
  refine3d::StepContext ctx;
  refine::StepSequence<refine3d::StepContext, refine3d::kSteps.size()> steps;
  refine3d::Mesh3d& mesh;
};

double length(const refine3d::Mesh3d& mesh, const Sub& s) {
  return std::sqrt(CGAL::squared_distance(mesh.point(s.a), mesh.point(s.b)));
}

double nearest(const refine3d::Mesh3d& mesh, VertexIndex q) {
  std::vector<VertexIndex> nb;
  mesh.neighbours(q, nb);
  double best = std::numeric_limits<double>::infinity();
  for (VertexIndex p : nb) best = std::min(best, std::sqrt(CGAL::squared_distance(mesh.point(q), mesh.point(p))));
  return best;
}

TEST(Step1a, SplitsEverySegmentAtAThirdOfTheNearestNeighbourDistance) {
  const Plc3 plc = two_squares(0.05);
  Stepped run(plc);
  std::vector<double> n0;
  for (VertexIndex q = 0; q < plc.points.size(); ++q) n0.push_back(nearest(run.mesh, q));
  run.through("1a");
  EXPECT_EQ(run.mesh.vertex_count(), plc.points.size() + 2 * plc.segments.size());
  for (VertexIndex q = 0; q < plc.points.size(); ++q) {
    for (SegmentId s : run.mesh.chains().segments_at(q)) {
      const Sub e = run.mesh.chains().end_sub_at(q, s);
      EXPECT_NEAR(length(run.mesh, e), n0[q] / 3, 1e-15) << "point " << q;
    }
    // Afterwards N(q0) = lfs_0(q0) / 3.
    EXPECT_NEAR(nearest(run.mesh, q), n0[q] / 3, 1e-15) << "point " << q;
  }
}

TEST(Step1b, LongestFirstWithDeterministicTies) {
  LongestFirst order;  // a max-heap comparator: "x before y" is order(y, x)
  const SubEntry longer{4.0, Sub{0, 1, SegmentId{3}}};
  const SubEntry shorter{1.0, Sub{0, 1, SegmentId{0}}};
  const SubEntry tie_low{4.0, Sub{0, 1, SegmentId{2}}};
  EXPECT_TRUE(order(shorter, longer));
  EXPECT_FALSE(order(longer, shorter));
  EXPECT_TRUE(order(longer, tie_low));  // equal length: the lower segment id comes first
  // Step 1b's output satisfies Lemma 7 on its own: |s| <= sqrt(2) fs_1(s).
  const Plc3 plc = testing::random_plc_3d(Family3d::kNonConvex, 3);
  Stepped run(plc);
  run.through("1b");
  Oracle oracle(plc);
  for (const Subsegment3& s : run.mesh.subsegments()) {
    const CPoint3 &a = run.mesh.point(s.a), &b = run.mesh.point(s.b);
    const bool end = is_end_segment(s.a, s.b, plc.points.size());
    const double fs1 = oracle.fs_1({a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}, end).value;
    EXPECT_LE(length(run.mesh, Sub{s.a, s.b, s.segment}), kUpperFs1 * fs1 * (1 + kCheckSlack));
    // Lemma 6: |s| >= fs_1 / 4 throughout Step 1b.
    EXPECT_GE(length(run.mesh, Sub{s.a, s.b, s.segment}), fs1 / 4 * (1 - kCheckSlack));
  }
}

// Step 2b's off-face bounds only skip walks whose answer they know: on every face triangle
// the test gives the same answer with them as without, when they are first set, when they
// are used, and after insertions near the faces (each followed by OffFaceBounds::inserted).
// The neighbour lists kept across insertions (Mesh3d::neighbours) are the lists CGAL's walk
// gives, in the same order, at every use in a whole run of Steps 1a to 2b: random PLCs of
// every family and the sliver of anchor.off, whose Step 2b asks for the same corners most.
TEST(Mesh3d, NeighbourListsKeptAcrossInsertionsAreCurrent) {
  std::vector<Plc3> plcs;
  for (Family3d family : {Family3d::kDihedral, Family3d::kParallel, Family3d::kNonConvex, Family3d::kHoles,
                          Family3d::kFreeSegments}) {
    for (std::uint32_t seed = 1; seed <= 2; ++seed) plcs.push_back(testing::random_plc_3d(family, seed));
  }
  Result<Plc3> sliver = read_plc3(std::string(DELFS_SOURCE_DIR) + "/tests/data/regress/anchor-sliver.off");
  ASSERT_TRUE(sliver.ok());
  plcs.push_back(*sliver);
  std::size_t hits = 0;
  for (std::size_t i = 0; i < plcs.size(); ++i) {
    Stepped run(plcs[i]);
    run.mesh.set_neighbour_cache_check(true);
    run.through("2b");
    ASSERT_FALSE(run.ctx.stopped()) << i;
    EXPECT_EQ(run.mesh.neighbour_cache_mismatches(), 0u) << "PLC " << i;
    hits += run.mesh.neighbour_cache_hits();
  }
  EXPECT_GT(hits, 10000u);
}

TEST(Step2b, OffFaceBoundsNeverChangeTheTrianglesAnswer) {
  std::size_t compared = 0, unacceptable = 0;
  for (Family3d family : {Family3d::kDihedral, Family3d::kParallel, Family3d::kHoles}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const Plc3 plc = testing::random_plc_3d(family, seed);
      Stepped run(plc);
      run.through("2a");
      refine3d::Mesh3d& mesh = run.mesh;
      refine3d::OffFaceBounds bounds;
      std::vector<VertexIndex> scratch, near;
      auto compare_all = [&](const char* when) {
        for (std::uint32_t f = 0; f < mesh.face_count(); ++f) {
          const auto& cdt = mesh.face_mesh(FaceId{f}).cdt();
          for (auto t = cdt.finite_faces_begin(); t != cdt.finite_faces_end(); ++t) {
            if (!refine3d::FaceMesh::inside(t)) continue;
            const std::array<VertexIndex, 3> v = {t->vertex(0)->info(), t->vertex(1)->info(),
                                                  t->vertex(2)->info()};
            const bool plain = refine3d::step2b_triangle_unacceptable(mesh, FaceId{f}, v, scratch);
            const bool with = refine3d::step2b_triangle_unacceptable(mesh, FaceId{f}, v, scratch, &bounds);
            ASSERT_EQ(plain, with) << family_name(family) << " #" << seed << ", face " << f << ", " << when;
            ++compared;
            unacceptable += plain ? 1 : 0;
          }
        }
      };
      compare_all("bounds being set");
      compare_all("bounds set");
      // Split every subsegment, three times over: new vertices on segments come closer to
      // the other faces' vertices than their off-face neighbours were.
      for (int round = 0; round < 3; ++round) {
        for (const Subsegment3& s : mesh.subsegments()) {
          const VertexIndex m = refine3d::insert_midpoint(mesh, Sub{s.a, s.b, s.segment});
          if (m == kNoVertex) continue;
          mesh.neighbours(m, near);
          bounds.inserted(mesh, m, near);
        }
        compare_all("after insertions");
      }
    }
  }
  EXPECT_GT(compared, 1000u);
  EXPECT_GT(unacceptable, 0u);
  EXPECT_LT(unacceptable, compared);
}

TEST(Step2a, SplitsEverySubsegmentIntoFourthsOrHalves) {
  const Plc3 plc = two_squares(0.05);
  for (Step2aSplit split : {Step2aSplit::kFourths, Step2aSplit::kHalves}) {
    Stepped one(plc), two(plc);
    two.options.step2a = split;
    one.through("1b");
    two.through("2a");
    const std::size_t k = split == Step2aSplit::kFourths ? 4 : 2;
    EXPECT_EQ(two.mesh.subsegments().size(), k * one.mesh.subsegments().size());
  }
}

TEST(Witness, FromLabels) {
  // Square A (points 0-3, segments 0-3 in order) and square B above it (points 4-7).
  const Plc3 plc = two_squares(0.05);
  Stepped run(plc);
  run.through("2a");
  const refine3d::Mesh3d& mesh = run.mesh;
  const Sub end_at_0 = mesh.chains().end_sub_at(0, SegmentId{0});  // on segment 0 = (0, 1)
  // Input points: a witness for both unless an end of s (1-fs) or of S (lfs).
  EXPECT_FALSE(refine3d::is_1fs_witness(mesh, 0, end_at_0));
  EXPECT_TRUE(refine3d::is_1fs_witness(mesh, 2, end_at_0));
  EXPECT_FALSE(refine3d::is_lfs_witness(mesh, 1, end_at_0));  // an end of S, not of s
  EXPECT_TRUE(refine3d::is_1fs_witness(mesh, 1, end_at_0));
  // A vertex inside segment 3 = (3, 0), which holds point 0, an end of s.
  const Sub on_3 = mesh.chains().end_sub_at(3, SegmentId{3});
  const VertexIndex inside_3 = on_3.b == 3 ? on_3.a : on_3.b;
  ASSERT_FALSE(mesh.is_input_point(inside_3));
  EXPECT_FALSE(refine3d::is_1fs_witness(mesh, inside_3, end_at_0));
  EXPECT_FALSE(refine3d::is_lfs_witness(mesh, inside_3, end_at_0));
  // ... but it is a 1-fs witness for a piece of segment 0 away from point 0.
  const Sub middle{end_at_0.b, mesh.chains().successor(end_at_0.b, SegmentId{0}), SegmentId{0}};
  EXPECT_TRUE(refine3d::is_1fs_witness(mesh, inside_3, middle));
  EXPECT_FALSE(refine3d::is_lfs_witness(mesh, inside_3, middle));  // segments 0, 3 share point 0
  // Vertices of square B: disjoint from every feature of A.
  const Sub on_b = mesh.chains().end_sub_at(4, SegmentId{4});
  const VertexIndex inside_b = on_b.b == 4 ? on_b.a : on_b.b;
  EXPECT_TRUE(refine3d::is_1fs_witness(mesh, inside_b, end_at_0));
  EXPECT_TRUE(refine3d::is_lfs_witness(mesh, inside_b, end_at_0));
  EXPECT_TRUE(mesh.on_face(inside_b, FaceId{1}));
  EXPECT_FALSE(mesh.on_face(inside_b, FaceId{0}));
  EXPECT_TRUE(mesh.on_face(0, FaceId{0}));
}

TEST(Step2b, FaceVerticesAreLfsWitnessesOnlyForSegmentsOffTheirFace) {
  const Plc3 plc = two_squares(0.05);
  Stepped run(plc);
  run.through("2b");
  const refine3d::Mesh3d& mesh = run.mesh;
  std::size_t face_vertices = 0;
  const Sub on_a = mesh.chains().end_sub_at(0, SegmentId{0});
  for (VertexIndex v = 0; v < mesh.vertex_count(); ++v) {
    if (mesh.kind(v) != VertexKind3::kFaceInterior) continue;
    ++face_vertices;
    EXPECT_FALSE(refine3d::is_1fs_witness(mesh, v, on_a));  // faces have dimension 2
    EXPECT_EQ(refine3d::is_lfs_witness(mesh, v, on_a), mesh.feature(v) == 1);
  }
  EXPECT_GT(face_vertices, 0u);  // Step 2b realized the gap between the squares
}

// The safety rule: a circumcentre outside the face, or one near a subsegment end of the face
// that would be its Delaunay neighbour, is not inserted; one deep inside is.
TEST(Step2b, SafetyRule) {
  const Plc3 plc = two_squares(0.05);
  Stepped run(plc);
  run.through("2a");
  const refine3d::Mesh3d& mesh = run.mesh;
  double longest = 0;
  for (const Subsegment3& s : mesh.subsegments()) longest = std::max(longest, length(mesh, Sub{s.a, s.b, s.segment}));
  std::vector<VertexIndex> scratch;
  std::size_t safe = 0, unsafe_outside = 0, checked_inner = 0;
  const refine3d::FaceMesh& fm = mesh.face_mesh(FaceId{0});
  for (auto t = fm.cdt().finite_faces_begin(); t != fm.cdt().finite_faces_end(); ++t) {
    if (!refine3d::FaceMesh::inside(t)) continue;
    const CPoint3 c = CGAL::circumcenter(mesh.point(t->vertex(0)->info()), mesh.point(t->vertex(1)->info()),
                                         mesh.point(t->vertex(2)->info()));
    refine3d::FaceCandidate candidate;
    const bool ok = refine3d::step2b_triangle_safe(mesh, FaceId{0}, t, c, candidate, scratch);
    // Face 0 is [0,1]^2 at z = 0.
    const bool outside = c.x() < 0 || c.x() > 1 || c.y() < 0 || c.y() > 1;
    if (outside) {
      EXPECT_FALSE(ok);
      ++unsafe_outside;
    }
    const double margin = std::min({c.x(), 1 - c.x(), c.y(), 1 - c.y()});
    if (!outside && margin > 2 * longest) {
      ++checked_inner;
      EXPECT_TRUE(ok) << c;  // no subsegment end of the face within |s| of it
    }
    if (ok) {
      ++safe;
      // A safe circumcentre has no future neighbour q ending a subsegment s of face 0 with
      // |c - q| < |s|: checked here against every subsegment of the face (no locality).
      refine3d::ConflictZone zone;
      mesh.future_neighbours(c, candidate.where, scratch, zone);
      for (VertexIndex q : scratch) {
        mesh.chains().for_each_incident_sub(q, [&](const Sub& s) {
          if (s.segment.value < 4) {
            EXPECT_FALSE(closer_than(c, mesh.point(q), mesh.point(s.a), mesh.point(s.b)));
          }
        });
      }
    }
  }
  EXPECT_GT(safe, 0u);
  EXPECT_GT(checked_inner + unsafe_outside, 0u);
}

// Step 2b drops an unsafe triangle and queues it again whenever one of its corners gets a
// close new neighbour off its face; on slivers (anchor-sliver.off, two triangles of
// anchor.off) that is most insertions, and every re-test walked across the face mesh
// again, asking the mesh's size at every step (a walk around its convex hull). Now a walk
// costs its own steps, its answer is reused while the face mesh is unchanged, and it is
// not made for a point outside the face mesh's slabs (FaceMesh::locate_visible): the same
// mesh as walking every time, with fewer and short walks, and the bounds holding.
TEST(Step2b, ReusedAndSkippedSafetyWalksGiveTheSameMesh) {
  Result<Plc3> plc = read_plc3(std::string(DELFS_SOURCE_DIR) + "/tests/data/regress/anchor-sliver.off");
  ASSERT_TRUE(plc.ok());
  ASSERT_FALSE(validate(*plc));
  Stepped fast(*plc), slow(*plc);
  slow.mesh.set_walk_reuse(false);
  fast.through("2b");
  slow.through("2b");
  ASSERT_FALSE(fast.ctx.stopped());
  ASSERT_FALSE(slow.ctx.stopped());
  Estimate3dResult a, b;
  fast.mesh.export_result(a, false);
  slow.mesh.export_result(b, false);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i].p.x, b.vertices[i].p.x) << i;
    EXPECT_EQ(a.vertices[i].p.y, b.vertices[i].p.y) << i;
    EXPECT_EQ(a.vertices[i].p.z, b.vertices[i].p.z) << i;
    EXPECT_EQ(a.vertices[i].kind, b.vertices[i].kind) << i;
    EXPECT_EQ(a.vertices[i].feature, b.vertices[i].feature) << i;
  }
  ASSERT_EQ(a.face_triangles.size(), b.face_triangles.size());
  for (std::size_t i = 0; i < a.face_triangles.size(); ++i) {
    EXPECT_EQ(a.face_triangles[i].v, b.face_triangles[i].v) << i;
  }
  EXPECT_EQ(fast.result.unsafe_triangles, slow.result.unsafe_triangles);
  refine3d::FaceMesh::WalkStats f, s;
  for (std::uint32_t g = 0; g < fast.mesh.face_count(); ++g) {
    const auto& x = fast.mesh.face_mesh(FaceId{g}).walk_stats();
    const auto& y = slow.mesh.face_mesh(FaceId{g}).walk_stats();
    f.walks += x.walks, f.reused += x.reused, f.excluded += x.excluded, f.steps += x.steps;
    s.walks += y.walks, s.reused += y.reused, s.excluded += y.excluded, s.steps += y.steps;
  }
  // Every question is walked, reused or excluded; without reuse every one is walked.
  EXPECT_EQ(f.walks + f.reused + f.excluded, s.walks);
  EXPECT_EQ(s.reused + s.excluded, 0u);
  EXPECT_GT(f.reused, 0u);
  EXPECT_GT(f.excluded, 0u);
  EXPECT_LT(f.walks, s.walks);
  // Short walks: about 1.2 triangles crossed per walk here (a walk crossing the face would
  // be hundreds).
  EXPECT_LE(f.steps, 4 * f.walks);
  std::printf("[ walks    ] anchor-sliver.off: %llu safety walks asked, %llu walked (%llu steps), "
              "%llu reused, %llu outside the slabs\n",
              static_cast<unsigned long long>(s.walks), static_cast<unsigned long long>(f.walks),
              static_cast<unsigned long long>(f.steps), static_cast<unsigned long long>(f.reused),
              static_cast<unsigned long long>(f.excluded));
  plc->source = "anchor-sliver.off";
  Worst3 worst;
  expect_theorems(*plc, run(*plc), worst);
  worst.print("anchor-sliver.off");
}

// The safety rule's witness (FaceTriangleInfo::unsafe_at): a dropped triangle tested again
// is first tested at the vertex that made it unsafe, and when that still holds it is
// dropped without a walk or a conflict-zone search. The same mesh as testing in full.
TEST(Step2b, SafetyWitnessGivesTheSameMesh) {
  std::optional<Plc3> wheel = paper_example("wheel");
  ASSERT_TRUE(wheel);
  std::vector<Plc3> plcs = {*wheel, testing::random_plc_3d(Family3d::kHoles, 3),
                            testing::random_plc_3d(Family3d::kDihedral, 4)};
  std::size_t hits = 0;
  for (std::size_t i = 0; i < plcs.size(); ++i) {
    Stepped fast(plcs[i]), slow(plcs[i]);
    slow.ctx.step2b.witness_reuse = false;
    fast.through("2b");
    slow.through("2b");
    ASSERT_FALSE(fast.ctx.stopped()) << i;
    Estimate3dResult a, b;
    fast.mesh.export_result(a, false);
    slow.mesh.export_result(b, false);
    ASSERT_EQ(a.vertices.size(), b.vertices.size()) << i;
    for (std::size_t v = 0; v < a.vertices.size(); ++v) {
      ASSERT_EQ(a.vertices[v].p.x, b.vertices[v].p.x) << i << " " << v;
      ASSERT_EQ(a.vertices[v].p.y, b.vertices[v].p.y) << i << " " << v;
      ASSERT_EQ(a.vertices[v].p.z, b.vertices[v].p.z) << i << " " << v;
    }
    ASSERT_EQ(a.face_triangles.size(), b.face_triangles.size()) << i;
    EXPECT_EQ(fast.result.unsafe_triangles, slow.result.unsafe_triangles) << i;
    EXPECT_EQ(slow.ctx.step2b.witness_hits, 0u);
    hits += fast.ctx.step2b.witness_hits;
  }
  std::printf("[ witness  ] %zu safety tests answered by the witness\n", hits);
  EXPECT_GT(hits, 1000u);
}

// Mesh3d::in_conflict_zone(q, p) is membership in future_neighbours(p), for every vertex
// q and points p all over the mesh (inside and outside its hull).
TEST(Mesh3d, InConflictZoneIsMembershipOfTheFutureNeighbours) {
  for (std::uint32_t seed : {1u, 2u}) {
    const Plc3 plc = testing::random_plc_3d(Family3d::kNonConvex, seed);  // outlives the mesh
    Stepped run(plc);
    run.through("2a");
    const refine3d::Mesh3d& mesh = run.mesh;
    CGAL::Bbox_3 box;
    for (VertexIndex v = 0; v < mesh.vertex_count(); ++v) box += mesh.point(v).bbox();
    std::uint64_t state = 12345 + seed;
    auto uniform = [&](double lo, double hi) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double u = static_cast<double>(state >> 11) / 9007199254740992.0;
      const double pad = 0.2 * (hi - lo);
      return lo - pad + u * (hi - lo + 2 * pad);
    };
    std::vector<VertexIndex> zone;
    refine3d::ConflictZone cells;
    std::size_t members = 0;
    for (int k = 0; k < 60; ++k) {
      const CPoint3 p(uniform(box.xmin(), box.xmax()), uniform(box.ymin(), box.ymax()),
                      uniform(box.zmin(), box.zmax()));
      const refine3d::Location3 where = mesh.locate(p, 0);
      ASSERT_NE(where.type, refine3d::Delaunay3::VERTEX);
      mesh.future_neighbours(p, where, zone, cells);
      std::vector<char> in(mesh.vertex_count(), 0);
      for (VertexIndex q : zone) in[q] = 1;
      for (VertexIndex q = 0; q < mesh.vertex_count(); ++q) {
        ASSERT_EQ(mesh.in_conflict_zone(q, p), in[q] != 0) << "seed " << seed << " point " << k << " vertex " << q;
      }
      members += zone.size();
    }
    EXPECT_GT(members, 60u * 4);
  }
}

TEST(Algorithm4, DeterministicAndBudgeted) {
  const Plc3 plc = testing::random_plc_3d(Family3d::kHoles, 2);
  const Estimate3dResult a = run(plc), b = run(plc);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    EXPECT_EQ(a.vertices[i].p.x, b.vertices[i].p.x);
    EXPECT_EQ(a.vertices[i].p.y, b.vertices[i].p.y);
    EXPECT_EQ(a.vertices[i].p.z, b.vertices[i].p.z);
  }
  Estimate3dOptions options;
  options.max_vertices = a.steps[2].vertices + 5;  // stops inside Step 2a
  Result<Estimate3dResult> r = estimate_3d(plc, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, RunStatus::kVertexBudget);
  EXPECT_EQ(r->stopped_in_step, "2a");
  EXPECT_EQ(r->vertices.size(), options.max_vertices);
  EXPECT_NE(r->stop_message.find("Step 2a"), std::string::npos);
}

// estimate_3d frees the mesh while it builds the result (Algorithm4::finish_and_release,
// Mesh3d::release_into); the result must be finish()'s, field for field, complete or
// stopped by a budget, with the tetrahedra too.
TEST(Algorithm4, FinishAndReleaseGivesFinishsResult) {
  std::vector<Plc3> plcs;
  plcs.push_back(*paper_example("wheel"));
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    plcs.push_back(testing::random_plc_3d(Family3d::kHoles, seed));
    plcs.push_back(testing::random_plc_3d(Family3d::kFreeSegments, seed));
  }
  std::size_t compared = 0;
  for (const Plc3& plc : plcs) {
    for (std::size_t budget : {std::size_t{0}, std::size_t{400}}) {
      Estimate3dOptions options;
      options.keep_tetrahedra = true;
      if (budget > 0) options.max_vertices = budget;
      auto kept = Algorithm4::start(plc, options), released = Algorithm4::start(plc, options);
      ASSERT_TRUE(kept.ok() && released.ok());
      const Result<Estimate3dResult> ra = kept->finish(), rb = released->finish_and_release();
      ASSERT_TRUE(ra.ok() && rb.ok());
      const Estimate3dResult &a = *ra, &b = *rb;
      SCOPED_TRACE(plc.source + " budget " + std::to_string(budget));
      testing::expect_same_result(a, b);
      EXPECT_GT(b.face_triangles.size(), 0u);
      ASSERT_EQ(a.face_triangles.size(), b.face_triangles.size());
      for (std::size_t i = 0; i < a.face_triangles.size(); ++i) {
        ASSERT_EQ(a.face_triangles[i].v, b.face_triangles[i].v);
        ASSERT_EQ(a.face_triangles[i].face, b.face_triangles[i].face);
      }
      EXPECT_EQ(a.tetrahedra, b.tetrahedra);
      EXPECT_FALSE(b.tetrahedra.empty());
      EXPECT_EQ(a.unsafe_triangles, b.unsafe_triangles);
      // Afterwards: finished, and the snapshot keeps the steps and the status only.
      EXPECT_TRUE(released->finished());
      EXPECT_FALSE(released->run_next_step());
      const Estimate3dResult after = released->snapshot(true);
      EXPECT_TRUE(after.vertices.empty());
      EXPECT_EQ(after.steps.size(), b.steps.size());
      EXPECT_EQ(after.status, b.status);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 14u);
}

// A cancel (Estimate3dOptions::cancel) set during the run, here from the progress callback,
// stops it at the next check with status kCancelled and the partial result a vertex
// budget at the same count gives; a flag set before the run stops it in Step 0, with no
// vertices (testing::cancel_runs).
TEST(Algorithm4, CancelStopsWithPartialResult) {
  const Plc3 plc = *paper_example("wheel");
  const auto runs = testing::cancel_runs<Estimate3dOptions>(
      plc, [](const Plc3& p, const Estimate3dOptions& o) { return estimate_3d(p, o); });
  const Estimate3dResult& r = runs.cancelled;
  EXPECT_NE(r.stopped_in_step, "0");
  EXPECT_NE(r.stop_message.find("cancelled in Step " + r.stopped_in_step), std::string::npos) << r.stop_message;
  EXPECT_GE(r.vertices.size(), plc.points.size() + 1024);
  EXPECT_GT(r.face_triangles.size(), 0u);
  ASSERT_EQ(r.face_triangles.size(), runs.budget.face_triangles.size());
  for (std::size_t i = 0; i < r.face_triangles.size(); ++i) {
    EXPECT_EQ(r.face_triangles[i].v, runs.budget.face_triangles[i].v);
  }
  EXPECT_TRUE(runs.before.face_triangles.empty());
}

// Step 0 stopped after the Delaunay mesh of the points, before the face meshes: that mesh
// without faces (N(q0) = lfs_0 as after a whole Step 0), as after a precision stop there.
TEST(Mesh3d, Step0StoppedBeforeTheFaceMeshesKeepsThePoints) {
  const Plc3 plc = *paper_example("three-squares");
  const refine3d::Mesh3d whole(plc);
  const refine3d::Mesh3d stopped(plc, [](std::size_t vertices) { return vertices == 0; });
  ASSERT_TRUE(stopped.has_all_points());
  EXPECT_EQ(whole.face_count(), plc.faces.size());
  EXPECT_EQ(stopped.face_count(), 0u);
  Estimate3dResult a, b;
  whole.export_result(a, true);
  stopped.export_result(b, true);
  testing::expect_same_result(a, b);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_GT(a.face_triangles.size(), 0u);
  EXPECT_TRUE(b.face_triangles.empty());
  const refine3d::Mesh3d none(plc, [](std::size_t) { return false; });
  EXPECT_FALSE(none.has_all_points());
}

// Faces whose rounded projection into their plane loses what is apart in space (an
// extent some 20 orders of magnitude above the smallest feature; found by the fuzzer):
// a precision stop naming what was lost, never a crash or a corrupt face mesh.
Result<Estimate3dResult> run_far_triangle(double far_x, double far_y, double near_length) {
  Plc3Builder b;
  const auto p0 = b.point(far_x, far_y, 0), p1 = b.point(1, 0, 0), p2 = b.point(1 + near_length, 0, 0);
  b.face({p0, p1, p2});
  const Plc3 plc = b.finish();
  EXPECT_FALSE(validate(plc));  // valid: exact predicates tell its points apart
  Estimate3dOptions options;
  options.max_vertices = 100'000;
  return estimate_3d(plc, options);
}

TEST(Algorithm4, PointsMergedByTheFacePlaneStopStep0) {
  const Result<Estimate3dResult> r = run_far_triangle(5.7e19, -3.3e22, 1.0);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, RunStatus::kPrecisionLimit);
  EXPECT_EQ(r->stopped_in_step, "0");
  EXPECT_NE(r->stop_message.find("points 1 and 2 of face 0 round onto one point in the face's plane"),
            std::string::npos) << r->stop_message;
  ASSERT_EQ(r->vertices.size(), 3u);
  EXPECT_TRUE(r->face_triangles.empty());
  EXPECT_EQ(r->nearest_distance[1], 1.0);  // N(q0) of the Delaunay mesh of the points
  EXPECT_EQ(r->nearest_distance[2], 1.0);
}

TEST(Algorithm4, SplitPointsMergedByTheFacePlaneAreAPrecisionStop) {
  // A square 1e17 across with a 100-long edge at one corner; the plane's origin is the
  // far corner (point 0), so the plane resolves about 16 near the short edge: its ends
  // are apart there, but the midpoints of its subsegments soon are not, although in
  // space (coordinates near 0) they are.
  Plc3Builder b;
  const auto p0 = b.point(1e17, 1e17, 0), p1 = b.point(0, 1e17, 0), p2 = b.point(0, 0, 0),
             p3 = b.point(100, 0, 0);
  b.face({p0, p1, p2, p3});
  const Plc3 plc = b.finish();
  ASSERT_FALSE(validate(plc));
  Estimate3dOptions options;
  options.max_vertices = 100'000;
  const Result<Estimate3dResult> r = estimate_3d(plc, options);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->status, RunStatus::kPrecisionLimit) << r->stop_message;
  EXPECT_NE(r->stopped_in_step, "0");
  EXPECT_NE(r->stop_message.find("rounds onto an existing vertex"), std::string::npos) << r->stop_message;
  std::printf("[ stop     ] %s (%zu vertices)\n", r->stop_message.c_str(), r->vertices.size());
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
