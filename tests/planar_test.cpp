// SPDX-License-Identifier: GPL-3.0-or-later
// Faces that are planar only up to rounding (issue 10; docs/ALGORITHMS.md §7; docs/formats.md,
// "Faces that are planar up to rounding"): the tolerance and its default, faces off their
// plane by 1e-12, 1e-9, just under and just over the tolerance, the planar model in
// validation (points, segments and faces in a face's band), merging near-coplanar faces,
// and Theorems 4 and 5 against the brute-force oracle on random families in general
// position and on rotated copies of the real 3D files, all written in decimal and read
// back as a user's file would be.
#include <gtest/gtest.h>

#include "test_data.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "core/face_geometry.h"
#include "delfs/check.h"
#include "delfs/estimate_3d.h"
#include "delfs/io.h"
#include "delfs/validate.h"
#include "random_plc_3d.h"

namespace delfs {
namespace {

namespace fs = std::filesystem;
using testing::Plc3Builder;
using testing::TiltedFamily;

constexpr double kTolerance = 1e-8;  // TetGen's -T default, ours by default
constexpr ValidateOptions kExact{0};

// A square of side 1 in z = 0 whose corners are lifted alternately by +h and -h (a saddle:
// its Newell plane is z = 0, each corner exactly h off it), then turned about (1, 2, 3).
Plc3 saddle(double h) {
  Plc3Builder b;
  b.face({b.point(0, 0, h), b.point(1, 0, -h), b.point(1, 1, h), b.point(0, 1, -h)});
  return testing::rotated(b.finish(), {1, 2, 3}, 0.7);
}

// The saddle whose worst relative deviation (as validation measures it) is `deviation`:
// the deviation is linear in h, so one measurement fixes h.
Plc3 saddle_with_deviation(double deviation) {
  const double h0 = 1e-6;
  const double measured = planarity(saddle(h0)).worst_deviation;
  return saddle(h0 * deviation / measured);
}

TEST(PlanarTolerance, DefaultIsTetgensMinusT) {
  EXPECT_EQ(ValidateOptions{}.planarity_tolerance, kTolerance);
  EXPECT_EQ(kDefaultPlanarityTolerance, 1e-8);
}

TEST(PlanarTolerance, SaddleDeviationIsWhatValidationMeasures) {
  const Plc3 plc = saddle(1e-9);
  const Planarity p = planarity(plc);
  EXPECT_EQ(p.faces_off_plane, 1u);
  EXPECT_EQ(p.face, 0);
  // Each corner is 1e-9 off; the face's size is the diagonal of its (turned) bounding box.
  const FacePlane plane = face_plane(plc, FaceId{0});
  EXPECT_GE(plane.size, std::sqrt(2.0));
  EXPECT_NEAR(p.worst_deviation * plane.size, 1e-9, 1e-15);
}

TEST(PlanarTolerance, OffByOneInATrillionIsAcceptedButNotExactly) {
  const Plc3 plc = saddle_with_deviation(1e-12);
  EXPECT_FALSE(validate(plc));
  const auto exact = validate(plc, kExact);
  ASSERT_TRUE(exact);
  EXPECT_EQ(exact->kind, PlcError::kFaceNotPlanar);
  EXPECT_NE(exact->message.find("the planarity tolerance is 0, exact; --planarity-tolerance T"),
            std::string::npos)
      << exact->message;
}

TEST(PlanarTolerance, OffByOneInABillionIsAccepted) {
  EXPECT_FALSE(validate(saddle_with_deviation(1e-9)));
}

TEST(PlanarTolerance, JustUnderTheToleranceIsAccepted) {
  const Plc3 plc = saddle_with_deviation(0.99 * kTolerance);
  EXPECT_LT(planarity(plc).worst_deviation, kTolerance);
  EXPECT_FALSE(validate(plc));
}

TEST(PlanarTolerance, JustOverTheToleranceIsRefusedWithTheOptionToUse) {
  const Plc3 plc = saddle_with_deviation(1.01 * kTolerance);
  EXPECT_GT(planarity(plc).worst_deviation, kTolerance);
  const auto error = validate(plc);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PlcError::kFaceNotPlanar);
  EXPECT_EQ(error->line, 0u);
  // Today's sentence, then the deviation the tolerance was compared with and the option.
  EXPECT_EQ(error->message.rfind("face 0 is not planar: point ", 0), 0u) << error->message;
  EXPECT_NE(error->message.find("is 1e-08 off the face's best plane (Newell normal through its "
                                "centroid), more than the planarity tolerance 1e-08 "
                                "(--planarity-tolerance T with a larger T accepts it)."),
            std::string::npos)
      << error->message;
  EXPECT_FALSE(validate(plc, ValidateOptions{2e-8}));
}

// The issue's first report: the unit cube turned by 30 and 20 degrees, 17 digits.
Plc3 tilted_cube(int digits) {
  Plc3Builder b;
  for (int i = 0; i < 8; ++i) b.point(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  b.face({0, 2, 3, 1});
  b.face({4, 5, 7, 6});
  b.face({0, 1, 5, 4});
  b.face({2, 6, 7, 3});
  b.face({0, 4, 6, 2});
  b.face({1, 3, 7, 5});
  Plc3 plc = testing::rotated(b.finish(), {0, 0, 1}, 30 * std::numbers::pi / 180);
  plc = testing::rotated(plc, {1, 0, 0}, 20 * std::numbers::pi / 180);
  return testing::decimal(plc, digits);
}

TEST(PlanarTolerance, TiltedCubeIsAcceptedAndItsDeviationReported) {
  for (int digits : {17, 12, 9}) {
    const Plc3 plc = tilted_cube(digits);
    EXPECT_FALSE(validate(plc)) << digits;
    const Planarity p = planarity(plc);
    EXPECT_GT(p.faces_off_plane, 0u) << digits;
    EXPECT_LT(p.worst_deviation, std::pow(10.0, 1 - digits)) << digits;
    ASSERT_TRUE(validate(plc, kExact)) << digits;
    EXPECT_EQ(validate(plc, kExact)->kind, PlcError::kFaceNotPlanar) << digits;
  }
}

// ---------------------------------------------------------------------------------------
// Validation asks the planar model.

// A tilted unit square (corners 0..3), off its plane by rounding, and what `extra` adds,
// in the square's own coordinates (z: height above it), turned like the cube.
struct LocalFrame {
  Plc3Builder b;
  std::uint32_t square() {
    const std::uint32_t first = b.point(0, 0, 0);
    b.point(1, 0, 0), b.point(1, 1, 0), b.point(0, 1, 0);
    b.face({first, first + 1, first + 2, first + 3});
    return first;
  }
  Plc3 finish() {
    Plc3 plc = testing::rotated(b.finish(), {1, 2, 3}, 0.7);
    return testing::decimal(plc, 17);
  }
};

TEST(PlanarModel, PointInTheBandAndInsideThePolygonLiesInTheFace) {
  LocalFrame l;
  l.square();
  l.b.point(0.4, 0.6, 1e-11);  // a free point a hair above the square
  const Plc3 plc = l.finish();
  const auto error = validate(plc);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PlcError::kPointInFace) << error->message;
  EXPECT_EQ(error->ids, (std::vector<std::int64_t>{4, 0}));
}

TEST(PlanarModel, PointAboveTheBandIsFree) {
  LocalFrame l;
  l.square();
  l.b.point(0.4, 0.6, 1e-6);  // 100 times the band
  EXPECT_FALSE(validate(l.finish()));
}

TEST(PlanarModel, PointInTheBandOutsideThePolygonIsFree) {
  LocalFrame l;
  l.square();
  l.b.point(1.2, 0.6, 1e-11);
  EXPECT_FALSE(validate(l.finish()));
}

TEST(PlanarModel, SegmentInTheBandAcrossTheFaceCrossesIt) {
  LocalFrame l;
  l.square();
  l.b.segment(l.b.point(-0.5, 0.5, 2e-11), l.b.point(1.5, 0.4, -1e-11));
  const auto error = validate(l.finish());
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PlcError::kSegmentCrossesFace) << error->message;
}

TEST(PlanarModel, SegmentInTheBandBesideTheFaceIsFree) {
  LocalFrame l;
  l.square();
  l.b.segment(l.b.point(1.1, -0.5, 1e-11), l.b.point(1.2, 1.5, -1e-11));
  EXPECT_FALSE(validate(l.finish()));
}

TEST(PlanarModel, SegmentThroughTheFaceCrossesIt) {
  LocalFrame l;
  l.square();
  l.b.segment(l.b.point(0.5, 0.5, -1), l.b.point(0.5, 0.5, 1));
  const auto error = validate(l.finish());
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PlcError::kSegmentCrossesFace) << error->message;
}

TEST(PlanarModel, SegmentFromACornerAcrossTheFaceInTheBandEntersIt) {
  LocalFrame l;
  const std::uint32_t c = l.square();
  l.b.segment(c, l.b.point(0.5, 1.5, 1e-11));  // its far end is outside the square
  const auto error = validate(l.finish());
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PlcError::kSegmentCrossesFace) << error->message;
  // Leaving the corner away from the square: free.
  LocalFrame m;
  const std::uint32_t d = m.square();
  m.b.segment(d, m.b.point(-0.5, 0.5, 1e-11));
  EXPECT_FALSE(validate(m.finish()));
}

TEST(PlanarModel, StackedFacesInOneBandOverlap) {
  LocalFrame l;
  l.square();
  const std::uint32_t a = l.b.point(0.2, 0.2, 3e-11), b = l.b.point(0.8, 0.3, 3e-11),
                      c = l.b.point(0.5, 0.9, 3e-11);
  l.b.face({a, b, c});
  const auto error = validate(l.finish());
  ASSERT_TRUE(error);
  // Its corners lie in the square (the point test comes first).
  EXPECT_EQ(error->kind, PlcError::kPointInFace) << error->message;
}

TEST(PlanarModel, CrossingFacesInOneBandIntersect) {
  // A thin triangle in the band across the square, its corners outside it and none of the
  // square's inside it: its edges cross the square in the model (reported as a segment
  // meeting the face, or as the faces intersecting).
  LocalFrame l;
  l.square();
  const std::uint32_t a = l.b.point(-0.5, 0.4, 3e-11), b = l.b.point(1.5, 0.5, -2e-11),
                      c = l.b.point(-0.5, 0.6, 1e-11);
  l.b.face({a, b, c});
  const Plc3 plc = l.finish();
  const auto error = validate(plc);
  ASSERT_TRUE(error);
  EXPECT_TRUE(error->kind == PlcError::kSegmentCrossesFace ||
              error->kind == PlcError::kFacesIntersect)
      << error->message;
}

TEST(PlanarModel, FacesFoldedOnTheSameSideOfTheirEdgeOverlap) {
  // Two faces on edge 0-1, both on its +y side, folded by 1e-11: one plane in the model.
  LocalFrame l;
  const std::uint32_t c = l.square();
  l.b.face({c, c + 1, l.b.point(0.5, 1.5, 1e-11)});
  const auto error = validate(l.finish());
  ASSERT_TRUE(error);
  EXPECT_TRUE(error->kind == PlcError::kFacesIntersect ||
              error->kind == PlcError::kSegmentCrossesFace)
      << error->message;
  // Folded on opposite sides: valid.
  LocalFrame m;
  const std::uint32_t d = m.square();
  m.b.face({d, d + 1, m.b.point(0.5, -0.5, 1e-11)});
  EXPECT_FALSE(validate(m.finish()));
}

TEST(PlanarModel, TiltedCubeOfTrianglesIsValid) {
  // Coplanar triangle pairs share diagonals: near-coplanar faces on opposite sides.
  Plc3Builder b;
  for (int i = 0; i < 8; ++i) b.point(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  for (auto [p, q, r] : std::vector<std::array<std::uint32_t, 3>>{
           {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
           {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}})
    b.face({p, q, r});
  const Plc3 plc = testing::decimal(testing::rotated(b.finish(), {3, -1, 2}, 1.1), 9);
  EXPECT_FALSE(validate(plc));
  EXPECT_FALSE(validate(plc, kExact));  // triangles: exactly planar; meeting only at edges
}

TEST(PlanarModel, HolePointOfATiltedFaceIsInIt) {
  Plc3 plc = testing::random_tilted_plc_3d(TiltedFamily::kHoled, 1);
  ASSERT_EQ(plc.faces[0].holes.size(), 1u);
  EXPECT_FALSE(validate(plc)) << format_error(*validate(plc));
  const FacePlane plane = face_plane(plc, FaceId{0});
  Point3& hole = plc.faces[0].holes[0];  // off the plane by 1e-3 of its normal
  hole = {hole.x + 1e-3 * plane.normal.x, hole.y + 1e-3 * plane.normal.y,
          hole.z + 1e-3 * plane.normal.z};
  const auto error = validate(plc);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, PlcError::kFaceHoleOutside) << error->message;
}

TEST(PlanarModel, EveryValidRealFileRotatedIsValid) {
  DELFS_NEEDS_REAL_FILES();
  // Validation only (cheap), so the costly files too; refinement of the cheap ones is
  // PlanarTheorems.RotatedRealFiles.
  for (const char* name : {"L.smesh", "anchor.off", "bar2.poly", "casting.off", "cube.off",
                           "cubes.off", "example.poly", "fandisk.off", "joint.off",
                           "schoenhardt.poly", "slit-1.smesh", "spike-1-10.smesh", "step.off",
                           "wedge-1.smesh"}) {
    Result<Plc3> plc = read_plc3(delfs_test::data_dir() + "/3d/" + name);
    ASSERT_TRUE(plc.ok()) << name;
    for (int digits : {17, 12}) {
      Plc3 turned = testing::decimal(testing::randomly_rotated(*plc, 104729), digits);
      const auto error = validate(turned);
      EXPECT_FALSE(error) << name << " (" << digits << " digits): " << format_error(*error);
      const bool surface = std::string(name).ends_with(".off");
      if (!surface || error) continue;
      // --merge-coplanar: the flat parts of the turned surface merge as before.
      Plc3 merged = turned, original = *plc;
      merge_coplanar_faces(merged);
      merge_coplanar_faces(original);
      EXPECT_EQ(merged.faces.size(), original.faces.size()) << name << " (" << digits << " digits)";
      const auto merged_error = validate(merged);
      EXPECT_FALSE(merged_error) << name << " merged: " << format_error(*merged_error);
    }
  }
}

// ---------------------------------------------------------------------------------------
// --merge-coplanar with the tolerance.

TEST(PlanarMerge, TiltedTriangleCubeBecomesSixNearPlanarSquares) {
  Plc3Builder b;
  for (int i = 0; i < 8; ++i) b.point(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  for (auto [p, q, r] : std::vector<std::array<std::uint32_t, 3>>{
           {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
           {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}})
    b.face({p, q, r});
  const Plc3 tilted = testing::decimal(testing::rotated(b.finish(), {3, -1, 2}, 1.1), 12);
  Plc3 merged = tilted;
  merge_coplanar_faces(merged);
  EXPECT_EQ(merged.faces.size(), 6u);
  EXPECT_EQ(merged.segments.size(), 12u);
  EXPECT_FALSE(validate(merged));
  EXPECT_GT(planarity(merged).faces_off_plane, 0u);
  // Exactly: rounding leaves only some pairs exactly coplanar.
  Plc3 exact = tilted;
  merge_coplanar_faces(exact, kExact);
  EXPECT_GT(exact.faces.size(), 6u);
  EXPECT_FALSE(validate(exact, kExact));
}

TEST(PlanarMerge, AStripThatBendsBeyondTheToleranceIsNotMerged) {
  // Triangles along a strip whose points rise as c x^2: each neighbour is within the
  // tolerance of the other's plane, the whole strip is not within it of one plane.
  const int n = 40;
  const double c = 0.25 * kTolerance;
  Plc3Builder b;
  for (int i = 0; i <= n; ++i) {
    b.point(i, 0, c * i * i);
    b.point(i, 1, c * i * i);
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    b.face({2 * i, 2 * i + 2, 2 * i + 3});
    b.face({2 * i, 2 * i + 3, 2 * i + 1});
  }
  Plc3 plc = b.finish();
  merge_coplanar_faces(plc);
  EXPECT_EQ(plc.faces.size(), static_cast<std::size_t>(2 * n));
  EXPECT_FALSE(validate(plc));
  // A short piece of the same strip is within the tolerance: merged into one face.
  Plc3Builder s;
  for (int i = 0; i <= 2; ++i) {
    s.point(i, 0, c * i * i);
    s.point(i, 1, c * i * i);
  }
  for (std::uint32_t i = 0; i < 2; ++i) {
    s.face({2 * i, 2 * i + 2, 2 * i + 3});
    s.face({2 * i, 2 * i + 3, 2 * i + 1});
  }
  Plc3 piece = s.finish();
  merge_coplanar_faces(piece);
  EXPECT_EQ(piece.faces.size(), 1u);
  const auto error = validate(piece);
  EXPECT_FALSE(error) << error->message;
}

// ---------------------------------------------------------------------------------------
// Theorems 4 and 5 on tilted input.

Estimate3dResult refine(const Plc3& plc) {
  Estimate3dOptions options;
  options.max_vertices = 2'000'000;
  Result<Estimate3dResult> r = estimate_3d(plc, options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : Estimate3dResult{};
}

struct Tally {
  std::size_t runs = 0, passed = 0, subsegments = 0, vertices = 0;
  double lower = std::numeric_limits<double>::infinity(), upper_fs1 = 0, upper_lfs = 0;
  double deviation = 0;
  std::string deviation_where;
  void print(const char* what) const {
    std::printf("[ worst    ] %s: %zu of %zu pass, %zu subsegments, %zu vertices; "
                "min |s|/min(fs1/16,lfs/4) = %.4f; max |s|/fs1 = %.4f [<= 1.4142]; "
                "max |s|/lfs = %.4f [<= 1.6667]; worst relative deviation %.2g (%s)\n",
                what, passed, runs, subsegments, vertices, lower, upper_fs1, upper_lfs,
                deviation, deviation_where.c_str());
  }
};

// Accepted, refined to completion, and every bound holds against the oracle.
void expect_theorems(const Plc3& plc, Tally& tally) {
  ++tally.runs;
  const auto error = validate(plc);
  ASSERT_FALSE(error) << plc.source << ": " << format_error(*error);
  const Planarity p = planarity(plc);
  if (p.worst_deviation > tally.deviation) {
    tally.deviation = p.worst_deviation;
    tally.deviation_where = plc.source + " face " + std::to_string(p.face);
  }
  const Estimate3dResult r = refine(plc);
  ASSERT_EQ(r.status, RunStatus::kComplete) << plc.source << ": " << r.stop_message;
  std::vector<Point3> vertices;
  vertices.reserve(r.vertices.size());
  for (const MeshVertex3& v : r.vertices) vertices.push_back(v.p);
  std::vector<CheckedSubsegment3> subsegments;
  for (const Subsegment3& s : r.subsegments) {
    CheckedSubsegment3 c;
    c.a = s.a;
    c.b = s.b;
    c.segment = s.segment;
    subsegments.push_back(c);
  }
  const CheckReport3d report = check_3d(plc, vertices, subsegments);
  EXPECT_TRUE(report.all_hold()) << plc.source << ": lower " << report.lower_worst_ratio
                                 << ", |s|/fs1 " << report.bounds[2].worst_ratio << ", |s|/lfs "
                                 << report.bounds[3].worst_ratio;
  // Every vertex inserted inside a face lies in the face's plane (within rounding).
  for (const MeshVertex3& v : r.vertices) {
    if (v.kind != VertexKind3::kFaceInterior) continue;
    const FacePlane plane = face_plane(plc, FaceId{v.feature});
    EXPECT_LE(plane_distance(plane, v.p), 1e-12 * plane.size + plane.deviation * plane.size)
        << plc.source << " face " << v.feature;
  }
  if (report.all_hold()) ++tally.passed;
  tally.lower = std::min(tally.lower, report.lower_worst_ratio);
  tally.upper_fs1 = std::max(tally.upper_fs1, report.bounds[2].worst_ratio);
  tally.upper_lfs = std::max(tally.upper_lfs, report.bounds[3].worst_ratio);
  tally.subsegments += r.subsegments.size();
  tally.vertices += r.vertices.size();
}

constexpr std::uint32_t kSeeds = 3;

TEST(PlanarTheorems, RandomTiltedFamilies) {
  Tally tally;
  for (TiltedFamily family : testing::kTiltedFamilies) {
    for (std::uint32_t seed = 1; seed <= kSeeds; ++seed) {
      expect_theorems(testing::random_tilted_plc_3d(family, seed), tally);
    }
  }
  tally.print("random tilted families");
  EXPECT_EQ(tally.passed, tally.runs);
}

TEST(PlanarTheorems, TiltedFamiliesWrittenToPolyFilesAndReadBack) {
  const fs::path dir = fs::temp_directory_path() / ("delfs-planar-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  Tally tally;
  for (TiltedFamily family : testing::kTiltedFamilies) {
    if (testing::has_free_segments(family)) continue;  // a .poly holds faces and points only
    const std::uint32_t seed = kSeeds + 1;
    const Plc3 plc = testing::random_tilted_plc_3d(family, seed);
    const fs::path path = dir / (std::string(testing::tilted_family_name(family)) + ".poly");
    std::ofstream(path) << testing::poly_text(plc, 17);
    Result<Plc3> read = read_plc3(path.string());
    ASSERT_TRUE(read.ok()) << path << ": " << format_error(read.error());
    for (std::size_t i = 0; i < plc.points.size(); ++i) {
      ASSERT_EQ(read->points[i].x, plc.points[i].x);  // 17 digits read back exactly
    }
    read->source = plc.source + " via .poly";
    expect_theorems(*read, tally);
  }
  fs::remove_all(dir);
  tally.print("tilted families via .poly files");
}

TEST(PlanarTheorems, RotatedRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  // The valid real files the suite refines (refine3d_test.cpp, Algorithm4.RealFiles), each
  // turned by two random rotations and written with 17 digits.
  Tally tally;
  for (const char* name : {"L.smesh", "bar2.poly", "cube.off", "cubes.off", "example.poly",
                           "schoenhardt.poly", "slit-1.smesh", "spike-1-10.smesh"}) {
    Result<Plc3> plc = read_plc3(delfs_test::data_dir() + "/3d/" + name);
    ASSERT_TRUE(plc.ok()) << name;
    for (std::uint32_t seed = 1; seed <= 2; ++seed) {
      Plc3 turned = testing::decimal(testing::randomly_rotated(*plc, 7919 * seed), 17);
      turned.source = std::string(name) + " rotated #" + std::to_string(seed);
      expect_theorems(turned, tally);
    }
  }
  tally.print("rotated real files");
  EXPECT_EQ(tally.passed, tally.runs);
}

// ---------------------------------------------------------------------------------------
// The command line: --planarity-tolerance, the summary and NAME.lfs.json.

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run_delfs(const std::string& args, const fs::path& dir) {
  const std::string out = (dir / "stdout.txt").string(), err = (dir / "stderr.txt").string();
  const std::string cmd = std::string(DELFS_BINARY) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream o(out), e(err);
  std::stringstream so, se;
  so << o.rdbuf();
  se << e.rdbuf();
  r.out = so.str();
  r.err = se.str();
  return r;
}

TEST(PlanarCli, ToleranceFlagSummaryAndJson) {
  const fs::path dir = fs::temp_directory_path() / ("delfs-planar-cli-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Plc3 cube = tilted_cube(17);
  const fs::path input = dir / "cube.poly";
  std::ofstream(input) << testing::poly_text(cube, 17);
  const std::string out = " -o " + (dir / "out").string() + " --no-svg --no-vtu";

  const CliRun exact = run_delfs("estimate " + input.string() + out + " --planarity-tolerance 0", dir);
  EXPECT_EQ(exact.code, 2);
  EXPECT_NE(exact.err.find("is not planar"), std::string::npos) << exact.err;
  EXPECT_NE(exact.err.find("--planarity-tolerance T"), std::string::npos) << exact.err;

  const CliRun run = run_delfs("estimate " + input.string() + out, dir);
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("planar only up to rounding (tolerance 1e-08): worst relative deviation"),
            std::string::npos)
      << run.out;
  std::ifstream in(dir / "out" / "cube.lfs.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["planarity"]["tolerance"], 1e-8);
  const Planarity p = planarity(cube);
  EXPECT_EQ(j["planarity"]["worst_relative_deviation"], p.worst_deviation);
  EXPECT_EQ(j["planarity"]["face"], p.face);
  EXPECT_EQ(j["planarity"]["faces_off_plane"], p.faces_off_plane);

  const std::string node = (dir / "out" / "cube.1.node").string();
  EXPECT_EQ(run_delfs("check -q " + input.string() + " " + node, dir).code, 0);
  EXPECT_EQ(run_delfs("check -q " + input.string() + " " + node + " --planarity-tolerance 0", dir).code, 2);
  EXPECT_EQ(run_delfs("report -q " + (dir / "out" / "cube.lfs.json").string(), dir).code, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace delfs
