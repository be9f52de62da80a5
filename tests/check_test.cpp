// SPDX-License-Identifier: GPL-3.0-or-later
// `check_3d` on hand-made PLCs whose bounds are known to hold or fail, the geometric
// recovery of subsegments, and the paper's examples (validity, .poly round trip, the
// committed files under examples/3d, and Algorithm 4's result on the three squares).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "delfs/check.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/validate.h"
#include "delfs/write.h"

namespace delfs {
namespace {

// The order of CheckReport3d::bounds.
constexpr std::size_t kLowerFs1 = 0, kLowerLfs = 1, kUpperFs1 = 2, kUpperLfs = 3;

Face3 one_polygon(std::initializer_list<std::uint32_t> corners) {
  Face3 face;
  Polygon3 polygon;
  for (std::uint32_t c : corners) polygon.corners.push_back(PointId{c});
  face.polygons.push_back(polygon);
  return face;
}

// Unit squares at z = 0 and z = 0.1; segments 0-3 are the lower square's edges, in order
// from (0, 0, 0) counter-clockwise, 4-7 the upper's.
Plc3 parallel_squares() {
  Plc3 plc;
  for (double z : {0.0, 0.1}) {
    plc.points.push_back({0, 0, z});
    plc.points.push_back({1, 0, z});
    plc.points.push_back({1, 1, z});
    plc.points.push_back({0, 1, z});
  }
  plc.faces.push_back(one_polygon({0, 1, 2, 3}));
  plc.faces.push_back(one_polygon({4, 5, 6, 7}));
  build_topology(plc);
  return plc;
}

// The unit square at z = 0 and a free segment 0.05 above it, from (0.3, 0.5) to
// (0.7, 0.5); the free segment is segment 0.
Plc3 segment_above_face() {
  Plc3 plc;
  plc.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.3, 0.5, 0.05}, {0.7, 0.5, 0.05}};
  Segment free;
  free.a = PointId{4};
  free.b = PointId{5};
  plc.segments.push_back(free);
  plc.faces.push_back(one_polygon({0, 1, 2, 3}));
  build_topology(plc);
  return plc;
}

Point3 lerp(const Point3& a, const Point3& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.z + t * (b.z - a.z)};
}

// Input points first, then `pieces - 1` points inside every segment, and the
// subsegments they make, segment by segment from each segment's first end.
struct Refined {
  std::vector<Point3> vertices;
  std::vector<CheckedSubsegment3> subsegments;
};
Refined split_evenly(const Plc3& plc, int pieces) {
  Refined r;
  r.vertices = plc.points;
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    const Point3& a = plc.points[plc.segments[s].a.value];
    const Point3& b = plc.points[plc.segments[s].b.value];
    std::uint32_t previous = plc.segments[s].a.value;
    for (int k = 1; k < pieces; ++k) {
      r.vertices.push_back(lerp(a, b, static_cast<double>(k) / pieces));
      const auto v = static_cast<std::uint32_t>(r.vertices.size() - 1);
      r.subsegments.push_back({previous, v, SegmentId{s}});
      previous = v;
    }
    r.subsegments.push_back({previous, plc.segments[s].b.value, SegmentId{s}});
  }
  return r;
}

TEST(Check3d, PlcsAreValid) {
  EXPECT_FALSE(validate(parallel_squares()).has_value());
  EXPECT_FALSE(validate(segment_above_face()).has_value());
}

TEST(Check3d, UnrefinedParallelSquaresFailTheUpperBounds) {
  // Every input segment is one subsegment of length 1, but the other square is 0.1 away:
  // lfs = fs_1 = 0.1 on each, so |s|/lfs = |s|/fs_1 = 10.
  const Plc3 plc = parallel_squares();
  const Refined r = split_evenly(plc, 1);
  const CheckReport3d report = check_3d(plc, r.vertices, r.subsegments);
  ASSERT_EQ(report.subsegments.size(), 8u);
  ASSERT_EQ(report.bounds.size(), 4u);
  for (const CheckedSubsegment3& s : report.subsegments) {
    EXPECT_TRUE(s.end_segment);
    EXPECT_DOUBLE_EQ(s.length, 1.0);
    EXPECT_NEAR(s.lfs, 0.1, 1e-12);
    EXPECT_NEAR(s.fs_1, 0.1, 1e-12);
  }
  EXPECT_EQ(report.bounds[kUpperFs1].name, "|s| <= sqrt(2) fs_1");
  EXPECT_FALSE(report.bounds[kUpperFs1].holds);
  EXPECT_NEAR(report.bounds[kUpperFs1].worst_ratio, 10, 1e-9);
  EXPECT_EQ(report.bounds[kUpperLfs].name, "|s| <= 5/3 lfs");
  EXPECT_FALSE(report.bounds[kUpperLfs].holds);
  EXPECT_NEAR(report.bounds[kUpperLfs].worst_ratio, 10, 1e-9);
  EXPECT_GE(report.bounds[kUpperLfs].worst_item, 0);
  EXPECT_LT(report.bounds[kUpperLfs].worst_item, 8);
  // Long subsegments are far above the lower bounds: 1 / min(0.1/16, 0.1/4) = 160.
  EXPECT_TRUE(report.lower_holds);
  EXPECT_NEAR(report.lower_worst_ratio, 160, 1e-6);
  EXPECT_TRUE(report.bounds[kLowerFs1].holds);
  EXPECT_TRUE(report.bounds[kLowerLfs].holds);
  EXPECT_FALSE(report.all_hold());
}

TEST(Check3d, EvenTenthsOfParallelSquaresHoldEveryBound) {
  // Pieces of 0.1, the distance between the squares: |s|/lfs and |s|/fs_1 are at most 1.
  const Plc3 plc = parallel_squares();
  const Refined r = split_evenly(plc, 10);
  const CheckReport3d report = check_3d(plc, r.vertices, r.subsegments);
  ASSERT_EQ(report.subsegments.size(), 80u);
  for (const BoundCheck& b : report.bounds) EXPECT_TRUE(b.holds) << b.name << " " << b.worst_ratio;
  EXPECT_TRUE(report.lower_holds);
  EXPECT_TRUE(report.all_hold());
  EXPECT_LE(report.bounds[kUpperLfs].worst_ratio, 1 + 1e-9);
  EXPECT_NEAR(report.bounds[kUpperLfs].worst_ratio, 1, 1e-9);
  EXPECT_GE(report.lower_worst_ratio, 16 * (1 - 1e-9));
  // Subsegments touching a corner are end segments, the others are not.
  std::size_t ends = 0;
  for (const CheckedSubsegment3& s : report.subsegments) ends += s.end_segment ? 1 : 0;
  EXPECT_EQ(ends, 16u);
}

TEST(Check3d, TinySubsegmentFailsTheLowerBound) {
  // Tenths everywhere, but segment 0's middle piece [0.5, 0.6] is cut at 0.5 + 1e-5: a
  // subsegment of 1e-5 against min(fs_1/16, lfs/4), with lfs = 0.1 and fs_1 (mfs_1 of a
  // non-end subsegment) = 0.1, the distance to the other square.
  const Plc3 plc = parallel_squares();
  Refined r = split_evenly(plc, 10);
  // Segment 0's subsegments are 0..9; subsegment 5 runs from 0.5 to 0.6.
  const CheckedSubsegment3 middle = r.subsegments[5];
  ASSERT_EQ(middle.segment.value, 0u);
  r.vertices.push_back({0.5 + 1e-5, 0, 0});
  const auto cut = static_cast<std::uint32_t>(r.vertices.size() - 1);
  r.subsegments[5] = {middle.a, cut, SegmentId{0}};
  r.subsegments.insert(r.subsegments.begin() + 6, CheckedSubsegment3{cut, middle.b, SegmentId{0}});
  const CheckReport3d report = check_3d(plc, r.vertices, r.subsegments);
  ASSERT_EQ(report.subsegments.size(), 81u);
  EXPECT_FALSE(report.lower_holds);
  EXPECT_EQ(report.lower_worst_item, 5);
  EXPECT_NEAR(report.lower_worst_ratio, 1e-5 / (0.1 / 16), 1e-6);
  EXPECT_FALSE(report.bounds[kLowerFs1].holds);
  EXPECT_EQ(report.bounds[kLowerFs1].worst_item, 5);
  EXPECT_NEAR(report.bounds[kLowerFs1].worst_ratio, 1e-4, 1e-9);
  EXPECT_FALSE(report.bounds[kLowerLfs].holds);
  EXPECT_NEAR(report.bounds[kLowerLfs].worst_estimate, 1e-5, 1e-12);
  EXPECT_NEAR(report.bounds[kLowerLfs].worst_reference, 0.1, 1e-12);
  EXPECT_TRUE(report.bounds[kUpperFs1].holds);
  EXPECT_TRUE(report.bounds[kUpperLfs].holds);
  EXPECT_FALSE(report.all_hold());
}

TEST(Check3d, SegmentAboveFaceFailsOnlyTheLfsUpperBound) {
  // The free segment in quarters of 0.1: its 1-features (its own ends, the square's edges)
  // are far enough for fs_1, but the face 0.05 below makes lfs = 0.05 and |s|/lfs = 2.
  const Plc3 plc = segment_above_face();
  const Refined r = split_evenly(plc, 1);
  Refined quarters = r;
  quarters.subsegments.clear();
  std::uint32_t previous = 4;
  for (int k = 1; k < 4; ++k) {
    quarters.vertices.push_back(lerp(plc.points[4], plc.points[5], k / 4.0));
    const auto v = static_cast<std::uint32_t>(quarters.vertices.size() - 1);
    quarters.subsegments.push_back({previous, v, SegmentId{0}});
    previous = v;
  }
  quarters.subsegments.push_back({previous, 5, SegmentId{0}});
  // The square's edges stay whole: only the free segment's subsegments are checked.
  const CheckReport3d report = check_3d(plc, quarters.vertices, quarters.subsegments);
  ASSERT_EQ(report.subsegments.size(), 4u);
  for (const CheckedSubsegment3& s : report.subsegments) EXPECT_NEAR(s.lfs, 0.05, 1e-12);
  EXPECT_TRUE(report.subsegments.front().end_segment);
  EXPECT_FALSE(report.subsegments[1].end_segment);
  // Middle pieces: mfs_1 = 0.1, the distance to the segment's end; end pieces: lfs_1 =
  // 0.3, a ball about (0.4, 0.5, 0.05) meeting both ends of the segment.
  EXPECT_NEAR(report.subsegments[1].fs_1, 0.1, 1e-12);
  EXPECT_NEAR(report.subsegments[0].fs_1, 0.3, 1e-12);
  EXPECT_FALSE(report.bounds[kUpperLfs].holds);
  EXPECT_NEAR(report.bounds[kUpperLfs].worst_ratio, 2, 1e-9);
  EXPECT_TRUE(report.bounds[kUpperFs1].holds);
  EXPECT_NEAR(report.bounds[kUpperFs1].worst_ratio, 1, 1e-9);
  EXPECT_TRUE(report.lower_holds);
  EXPECT_FALSE(report.all_hold());
}

TEST(Check3d, GeometricSubsegmentsMatchTheKnownOnes) {
  const Plc3 plc = parallel_squares();
  const Refined r = split_evenly(plc, 7);
  // Shuffle the inserted vertices (input points stay first), nudge them by a rounding
  // error, and add vertices inside the faces, which lie on no segment.
  const std::size_t n = plc.points.size();
  std::vector<std::uint32_t> order(r.vertices.size() - n);
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(n + i);
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 5, order.end());
  std::vector<std::uint32_t> new_index(r.vertices.size());
  std::vector<Point3> vertices(plc.points);
  for (std::uint32_t i = 0; i < n; ++i) new_index[i] = i;
  for (std::uint32_t old : order) {
    new_index[old] = static_cast<std::uint32_t>(vertices.size());
    Point3 p = r.vertices[old];
    p.z += 1e-13;
    vertices.push_back(p);
  }
  vertices.push_back({0.5, 0.5, 0});
  vertices.push_back({0.25, 0.5, 0.1});
  vertices.push_back({0.5, 0.5, 0.05});

  std::string problem;
  const CheckReport3d found = check_3d(plc, vertices, problem);
  EXPECT_EQ(problem, "");
  ASSERT_EQ(found.subsegments.size(), r.subsegments.size());
  const CheckReport3d known = check_3d(plc, r.vertices, r.subsegments);
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    EXPECT_EQ(found.subsegments[i].a, new_index[r.subsegments[i].a]) << i;
    EXPECT_EQ(found.subsegments[i].b, new_index[r.subsegments[i].b]) << i;
    EXPECT_EQ(found.subsegments[i].segment, r.subsegments[i].segment) << i;
    EXPECT_EQ(found.subsegments[i].end_segment, known.subsegments[i].end_segment) << i;
    EXPECT_NEAR(found.subsegments[i].lfs, known.subsegments[i].lfs, 1e-9) << i;
  }
  EXPECT_EQ(found.all_hold(), known.all_hold());
  EXPECT_NEAR(found.bounds[kUpperLfs].worst_ratio, known.bounds[kUpperLfs].worst_ratio, 1e-9);
}

TEST(Check3d, VertexOffEverySegmentIsNotASubsegmentEnd) {
  // 1e-6 off a segment of length 1 is beyond the 1e-9 tolerance: no split there.
  const Plc3 plc = parallel_squares();
  std::vector<Point3> vertices = plc.points;
  vertices.push_back({0.5, 1e-6, 0});
  std::string problem;
  const CheckReport3d report = check_3d(plc, vertices, problem);
  EXPECT_EQ(problem, "");
  EXPECT_EQ(report.subsegments.size(), 8u);
}

TEST(Check3d, VertexOnTwoSegmentsIsReported) {
  // A rounding error away from the corner (1, 0, 0), where segments 0 and 1 meet.
  const Plc3 plc = parallel_squares();
  std::vector<Point3> vertices = plc.points;
  vertices.push_back({0.5, 0, 0});
  vertices.push_back({1 - 1e-12, 1e-12, 0});
  std::string problem;
  const CheckReport3d report = check_3d(plc, vertices, problem);
  EXPECT_EQ(problem,
            "vertex 9 lies on input segments 0 and 1 (within 1e-9 of their lengths), so its "
            "subsegments are ambiguous.");
  EXPECT_TRUE(report.subsegments.empty());
}

TEST(Check3d, TooFewVerticesIsReported) {
  const Plc3 plc = parallel_squares();
  std::vector<Point3> vertices(plc.points.begin(), plc.points.begin() + 5);
  std::string problem;
  check_3d(plc, vertices, problem);
  EXPECT_EQ(problem,
            "the checked result has 5 vertices, fewer than the 8 input points it must start "
            "with.");
}

// --- The paper's examples ---

struct ExampleShape {
  const char* name;
  std::size_t points, segments, faces;
};
constexpr ExampleShape kShapes[] = {
    {"three-squares", 12, 12, 3},
    {"pyramid", 5, 8, 5},
    {"wheel", 46, 65, 21},
    {"nonconvex", 16, 16, 2}};

TEST(Examples, NamesAreTheFourExamples) {
  std::vector<std::string> names;
  for (const ExampleShape& s : kShapes) names.emplace_back(s.name);
  EXPECT_EQ(paper_example_names(), names);
  EXPECT_FALSE(paper_example("tetrahedron").has_value());
}

TEST(Examples, AreValidWithTheDescribedCounts) {
  for (const ExampleShape& shape : kShapes) {
    const std::optional<Plc3> plc = paper_example(shape.name);
    ASSERT_TRUE(plc.has_value()) << shape.name;
    EXPECT_EQ(plc->points.size(), shape.points) << shape.name;
    EXPECT_EQ(plc->segments.size(), shape.segments) << shape.name;
    EXPECT_EQ(plc->faces.size(), shape.faces) << shape.name;
    const std::optional<Error> error = validate(*plc);
    EXPECT_FALSE(error.has_value()) << shape.name << ": " << (error ? error->message : "");
  }
}

TEST(Examples, WheelLiesSlightlyAboveItsSquare) {
  const Plc3 wheel = *paper_example("wheel");
  double lowest = 1e300, highest = -1e300;
  for (std::size_t i = 4; i < wheel.points.size(); ++i) {
    lowest = std::min(lowest, wheel.points[i].z);
    highest = std::max(highest, wheel.points[i].z);
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(wheel.points[i].z, 0.0);
  // The square is 2 wide: a gap of 2-5% of it.
  EXPECT_GE(lowest, 0.04);
  EXPECT_LE(lowest, 0.1);
  EXPECT_GT(highest, lowest);
  // All 20 spokes share the axis segment: 20 faces on one segment.
  std::vector<int> faces_on(wheel.segments.size(), 0);
  for (const Face3& f : wheel.faces) {
    for (SegmentId s : f.segments) ++faces_on[s.value];
  }
  EXPECT_EQ(*std::max_element(faces_on.begin(), faces_on.end()), 20);
}

std::string example_title(const std::string& name) {
  const char* what = "";
  if (name == "three-squares") {
    what = "the descriptive example of Section 5 (Figures 4-15): a large square slightly below\n"
           "two coplanar, disjoint squares";
  } else if (name == "pyramid") {
    what = "Example 1 of Section 6 (Figures 22-24): a square pyramid";
  } else if (name == "wheel") {
    what = "Example 2 of Section 6 (Figures 25-27): a wheel of 20 rectangular spokes sharing\n"
           "its axis, slightly above a disjoint square";
  } else if (name == "nonconvex") {
    what = "Example 3 of Section 6 (Figures 28-29): two interlocking non-convex faces";
  }
  return name + ".poly: " + what +
         ", from Rand and Walkington,\n"
         "\"Delaunay Refinement Algorithms for Estimating Local Feature Size in 2D and 3D\".\n"
         "The paper gives no coordinates; these are delfs's, explained in src/core/examples.cpp.\n"
         "Generated by delfs::tetgen_poly_text from delfs::paper_example(\"" + name + "\");\n"
         "regenerate with DELFS_WRITE_EXAMPLES=1 check_test --gtest_filter=Examples.*\n"
         "TetGen .poly format, 1-based. Part of delfs (GPL-3.0-or-later).";
}

TEST(Examples, PolyTextReadsBackAsTheSamePlc) {
  for (const std::string& name : paper_example_names()) {
    const Plc3 plc = *paper_example(name);
    const std::string text = tetgen_poly_text(plc, example_title(name));
    EXPECT_EQ(text.rfind("# " + name + ".poly: ", 0), 0u) << name;
    const Result<Plc3> back = parse_tetgen_poly(text, name + ".poly");
    ASSERT_TRUE(back.ok()) << name << ": " << back.error().message;
    EXPECT_EQ(back->first_id, 1);
    ASSERT_EQ(back->points.size(), plc.points.size()) << name;
    for (std::size_t i = 0; i < plc.points.size(); ++i) {
      EXPECT_EQ(back->points[i].x, plc.points[i].x) << name << " point " << i;
      EXPECT_EQ(back->points[i].y, plc.points[i].y) << name << " point " << i;
      EXPECT_EQ(back->points[i].z, plc.points[i].z) << name << " point " << i;
    }
    ASSERT_EQ(back->segments.size(), plc.segments.size()) << name;
    for (std::size_t s = 0; s < plc.segments.size(); ++s) {
      EXPECT_EQ(back->segments[s].a, plc.segments[s].a) << name << " segment " << s;
      EXPECT_EQ(back->segments[s].b, plc.segments[s].b) << name << " segment " << s;
    }
    ASSERT_EQ(back->faces.size(), plc.faces.size()) << name;
    for (std::size_t f = 0; f < plc.faces.size(); ++f) {
      ASSERT_EQ(back->faces[f].polygons.size(), plc.faces[f].polygons.size());
      for (std::size_t p = 0; p < plc.faces[f].polygons.size(); ++p) {
        EXPECT_EQ(back->faces[f].polygons[p].corners, plc.faces[f].polygons[p].corners)
            << name << " face " << f;
      }
      EXPECT_EQ(back->faces[f].segments, plc.faces[f].segments) << name << " face " << f;
    }
  }
}

TEST(Examples, PolyTextKeepsHolesMarkersAndRegions) {
  // A square face with a square hole (a second polygon and a hole point), a marker, a
  // volume hole and a region: the facet header then has all three fields.
  Plc3 plc;
  plc.points = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0},
                {1, 1, 0}, {3, 1, 0}, {3, 3, 0}, {1, 3, 0}};
  Face3 face = one_polygon({0, 1, 2, 3});
  face.polygons.push_back(one_polygon({4, 5, 6, 7}).polygons.front());
  face.holes.push_back({2, 2, 0});
  face.marker = 7;
  plc.faces.push_back(face);
  plc.volume_holes.push_back({0.5, 0.5, 1});
  plc.regions.push_back({0.25, 0.125, 3});
  build_topology(plc);
  const std::string text = tetgen_poly_text(plc, "holes");
  EXPECT_NE(text.find("\n1 1\n2 1 7\n4 1 2 3 4\n4 5 6 7 8\n1 2 2 0\n"), std::string::npos) << text;
  const Result<Plc3> back = parse_tetgen_poly(text, "holes.poly");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->faces.size(), 1u);
  EXPECT_EQ(back->faces[0].marker, 7);
  ASSERT_EQ(back->faces[0].polygons.size(), 2u);
  ASSERT_EQ(back->faces[0].holes.size(), 1u);
  EXPECT_EQ(back->faces[0].holes[0].x, 2.0);
  ASSERT_EQ(back->volume_holes.size(), 1u);
  EXPECT_EQ(back->volume_holes[0].z, 1.0);
  ASSERT_EQ(back->regions.size(), 1u);
  EXPECT_EQ(back->regions[0].y, 0.125);
}

TEST(Examples, PolyTextWritesAFreeSegmentAsTetGenDoes) {
  // As a facet of one two-corner polygon after the faces, which reads back as the same
  // free segment (with the reader's warning), the faces keeping their numbers.
  const Plc3 plc = segment_above_face();
  const std::string text = tetgen_poly_text(plc, "free segment");
  EXPECT_NE(text.find("\n2 0\n1\n4 1 2 3 4\n1\n2 5 6\n"), std::string::npos) << text;
  const Result<Plc3> back = parse_tetgen_poly(text, "free.poly");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->points.size(), 6u);
  EXPECT_EQ(back->faces.size(), 1u);
  ASSERT_EQ(back->segments.size(), 5u);
  ASSERT_EQ(back->warnings.size(), 1u);
  EXPECT_NE(back->warnings[0].message.find("read as 1 free segment"), std::string::npos)
      << back->warnings[0].message;
  // 0-based on request, for a PLC numbered from 0.
  const std::string zero = tetgen_poly_text(plc, "free segment", 0);
  EXPECT_NE(zero.find("\n1\n2 4 5\n"), std::string::npos) << zero;
  const Result<Plc3> back0 = parse_tetgen_poly(zero, "free0.poly");
  ASSERT_TRUE(back0.ok()) << back0.error().message;
  EXPECT_EQ(back0->first_id, 0);
  EXPECT_EQ(back0->segments.size(), 5u);
}

TEST(Examples, TrianglePolyTextReadsBackAsThePlc) {
  Result<Plc2> plc = parse_triangle_poly(
      "5 2 1 1\n1 0 0 0.5 1\n2 1 0 0.25 0\n3 1 1 0 2\n4 0 1 0 0\n5 0.1 0.30000000000000004 0 0\n"
      "4 1\n1 1 2 5\n2 2 3 0\n3 3 4 0\n4 4 1 0\n1\n1 0.5 0.5\n1\n1 0.2 0.2 3 0.01\n", "in.poly");
  ASSERT_TRUE(plc.ok()) << plc.error().message;
  const std::string text = triangle_poly_text(*plc, "round trip");
  const Result<Plc2> back = parse_triangle_poly(text, "back.poly");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->first_id, 1);
  ASSERT_EQ(back->points.size(), 5u);
  EXPECT_EQ(back->points[4].y, 0.30000000000000004);  // 17 digits: exact
  EXPECT_EQ(back->point_markers, plc->point_markers);
  EXPECT_EQ(back->point_attributes, plc->point_attributes);
  ASSERT_EQ(back->segments.size(), 4u);
  EXPECT_EQ(back->segments[0].marker, 5);
  EXPECT_EQ(back->segments[2].a.value, 2u);
  ASSERT_EQ(back->holes.size(), 1u);
  ASSERT_EQ(back->regions.size(), 1u);
  EXPECT_EQ(back->regions[0].max_area, 0.01);
  EXPECT_EQ(triangle_poly_text(*back, "round trip"), text);
}

TEST(Examples, CommittedPolyFilesAreCurrent) {
  // The files under examples/3d are this text; DELFS_WRITE_EXAMPLES=1 rewrites them.
  const bool write = std::getenv("DELFS_WRITE_EXAMPLES") != nullptr;
  for (const std::string& name : paper_example_names()) {
    const std::string text = tetgen_poly_text(*paper_example(name), example_title(name));
    const std::string path = std::string(DELFS_SOURCE_DIR) + "/examples/3d/" + name + ".poly";
    if (write) {
      std::ofstream out(path, std::ios::binary);
      out << text;
      ASSERT_TRUE(out.good()) << path;
    }
    const Result<std::string> committed = read_file(path);
    ASSERT_TRUE(committed.ok()) << committed.error().message;
    EXPECT_EQ(*committed, text) << path << " is stale; rerun with DELFS_WRITE_EXAMPLES=1";
    const Result<Plc3> read = read_tetgen_poly(path);
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_FALSE(validate(*read).has_value()) << path;
  }
}

// Table 1 of the paper: Step 1a adds 202 - 72 = 130 vertices, two on each of 65 segments;
// our wheel has those 65 segments (its 46 points are Table 1's 72 minus 26 that lie on no
// segment; see examples.cpp). A vertex budget of 176 lets Step 1a finish and stops 1b.
TEST(Examples, WheelStep1aAddsTable1sCount) {
  const Plc3 plc = *paper_example("wheel");
  Estimate3dOptions options;
  options.max_vertices = 176;
  const Result<Estimate3dResult> result = estimate_3d(plc, options);
  ASSERT_TRUE(result.ok()) << result.error().message;
  ASSERT_GE(result->steps.size(), 2u);
  EXPECT_EQ(result->steps[0].step, "0");
  EXPECT_EQ(result->steps[0].vertices, 72u - 26u);
  EXPECT_EQ(result->steps[1].step, "1a");
  EXPECT_EQ(result->steps[1].vertices - result->steps[0].vertices, 202u - 72u);
}

// Theorems 4 and 5 on Algorithm 4's own output for the descriptive example, through both
// overloads: the result's subsegments, and subsegments recovered from bare vertices.
TEST(Examples, ThreeSquaresEstimateSatisfiesTheorems4And5) {
  const Plc3 plc = *paper_example("three-squares");
  const Result<Estimate3dResult> result = estimate_3d(plc);
  ASSERT_TRUE(result.ok()) << result.error().message;
  ASSERT_EQ(result->status, RunStatus::kComplete) << result->stop_message;
  std::vector<Point3> vertices;
  for (const MeshVertex3& v : result->vertices) vertices.push_back(v.p);
  std::vector<CheckedSubsegment3> subsegments;
  for (const Subsegment3& s : result->subsegments) subsegments.push_back({s.a, s.b, s.segment});
  const CheckReport3d report = check_3d(plc, vertices, subsegments);
  ASSERT_EQ(report.bounds.size(), 4u);
  for (std::size_t i = 0; i < report.bounds.size(); ++i) {
    // Each lower bound alone is informative: Theorem 4 needs the smaller of the two.
    const BoundCheck& b = report.bounds[i];
    const bool informative = i == kLowerFs1 || i == kLowerLfs;
    std::printf("[ bound    ] %s: worst ratio %.4f at subsegment %lld (%s%s)\n", b.name.c_str(),
                b.worst_ratio, static_cast<long long>(b.worst_item), b.holds ? "holds" : "fails",
                informative ? ", informative" : "");
  }
  std::printf("[ bound    ] min(fs_1/16, lfs/4) <= |s|: worst ratio %.4f at subsegment %lld\n",
              report.lower_worst_ratio, static_cast<long long>(report.lower_worst_item));
  EXPECT_TRUE(report.all_hold());
  EXPECT_TRUE(report.lower_holds) << report.lower_worst_ratio;
  EXPECT_TRUE(report.bounds[kUpperFs1].holds) << report.bounds[kUpperFs1].worst_ratio;
  EXPECT_TRUE(report.bounds[kUpperLfs].holds) << report.bounds[kUpperLfs].worst_ratio;
  // Refinement happened (the input segments alone fail the upper bounds).
  EXPECT_GT(report.subsegments.size(), plc.segments.size());

  std::string problem;
  const CheckReport3d recovered = check_3d(plc, vertices, problem);
  EXPECT_EQ(problem, "");
  ASSERT_EQ(recovered.subsegments.size(), report.subsegments.size());
  for (std::size_t i = 0; i < report.subsegments.size(); ++i) {
    const CheckedSubsegment3& x = report.subsegments[i];
    const CheckedSubsegment3& y = recovered.subsegments[i];
    // Both go segment by segment; within a segment the result runs from its first end.
    EXPECT_EQ(x.segment, y.segment) << i;
    EXPECT_TRUE((x.a == y.a && x.b == y.b) || (x.a == y.b && x.b == y.a)) << i;
  }
  EXPECT_EQ(recovered.all_hold(), report.all_hold());
}

}  // namespace
}  // namespace delfs
