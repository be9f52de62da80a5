// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "test_data.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <limits>
#include <utility>
#include <vector>

#include "core/face_geometry.h"
#include "core/predicates.h"
#include "delfs/io.h"
#include "delfs/plc.h"
#include "delfs/validate.h"

namespace delfs {
namespace {

using Corners = std::vector<std::uint32_t>;

Face3 make_face(const std::vector<Corners>& polygons, std::size_t line = 0) {
  Face3 face;
  face.line = line;
  for (const Corners& corners : polygons) {
    Polygon3 polygon;
    polygon.line = line;
    for (std::uint32_t c : corners) polygon.corners.push_back(PointId{c});
    face.polygons.push_back(polygon);
  }
  return face;
}

// A PLC as a file would give it: point i on line 10 + i, face f on line 100 + f, free
// segment i (listed before the faces' edges) on line 200 + i.
Plc3 make_plc3(std::vector<Point3> points, const std::vector<std::vector<Corners>>& faces,
               const std::vector<std::pair<std::uint32_t, std::uint32_t>>& free_segments = {}) {
  Plc3 plc;
  plc.source = "test.poly";
  plc.points = std::move(points);
  for (std::size_t i = 0; i < plc.points.size(); ++i) plc.point_lines.push_back(10 + i);
  for (std::size_t f = 0; f < faces.size(); ++f) plc.faces.push_back(make_face(faces[f], 100 + f));
  for (std::size_t i = 0; i < free_segments.size(); ++i) {
    plc.segments.push_back(
        Segment{PointId{free_segments[i].first}, PointId{free_segments[i].second}, 0, 200 + i});
  }
  build_topology(plc);
  return plc;
}

// Twice the signed area of triangle t in face f's frame.
double twice_area(const Plc3& plc, FaceId f, const std::array<PointId, 3>& t) {
  const FaceFrame frame = face_frame(plc, f);
  const Point2 a = project(frame, plc.points[t[0].value]);
  const Point2 b = project(frame, plc.points[t[1].value]);
  const Point2 c = project(frame, plc.points[t[2].value]);
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

double total_area(const Plc3& plc, FaceId f, const std::vector<std::array<PointId, 3>>& ts) {
  double sum = 0;
  for (const auto& t : ts) sum += twice_area(plc, f, t) / 2;
  return sum;
}

// ---------------------------------------------------------------------------------------
// Face frames and triangulation.

TEST(FaceFrame, DropsTheAxisOfTheLargestNormalComponent) {
  // A square in the plane x = 3, listed counter-clockwise seen from +x.
  Plc3 plc = make_plc3({{3, 0, 0}, {3, 1, 0}, {3, 1, 1}, {3, 0, 1}}, {{{0, 1, 2, 3}}});
  FaceFrame frame = face_frame(plc, FaceId{0});
  EXPECT_EQ(frame.drop_axis, 0);
  EXPECT_FALSE(frame.flipped);  // (y, z) keeps the orientation seen from +x
  EXPECT_GT(frame.normal.x, 0);
  const Point2 p = project(frame, {3, 0.25, 0.75});
  EXPECT_EQ(p.x, 0.25);
  EXPECT_EQ(p.y, 0.75);

  // In the plane y = 2 listed counter-clockwise seen from +y: (x, z) reverses it.
  Plc3 side = make_plc3({{0, 2, 0}, {0, 2, 1}, {1, 2, 1}, {1, 2, 0}}, {{{0, 1, 2, 3}}});
  frame = face_frame(side, FaceId{0});
  EXPECT_EQ(frame.drop_axis, 1);
  EXPECT_GT(frame.normal.y, 0);
  EXPECT_TRUE(frame.flipped);

  // Clockwise seen from +z.
  Plc3 cw = make_plc3({{0, 0, 5}, {0, 1, 5}, {1, 1, 5}, {1, 0, 5}}, {{{0, 1, 2, 3}}});
  frame = face_frame(cw, FaceId{0});
  EXPECT_EQ(frame.drop_axis, 2);
  EXPECT_TRUE(frame.flipped);
}

TEST(TriangulateFace, NonConvexLShapeCoversItsAreaExactly) {
  // L-shaped hexagon of area 3 (seen from +z) in the tilted plane z = x/2 + y/4, whose
  // frame keeps (x, y).
  std::vector<Point3> points;
  for (auto [x, y] : std::vector<std::pair<double, double>>{
           {0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}) {
    points.push_back({x, y, x / 2 + y / 4});
  }
  Plc3 plc = make_plc3(points, {{{0, 1, 2, 3, 4, 5}}});
  const auto triangles = triangulate_face(plc, FaceId{0});
  ASSERT_EQ(triangles.size(), 4u);
  EXPECT_DOUBLE_EQ(total_area(plc, FaceId{0}, triangles), 3.0);
  for (const auto& t : triangles) {
    EXPECT_GT(twice_area(plc, FaceId{0}, t), 0);  // counter-clockwise in the frame
    EXPECT_LT(t[0], t[1]);                        // starts at its smallest id
    EXPECT_LT(t[0], t[2]);
  }
  EXPECT_TRUE(std::is_sorted(triangles.begin(), triangles.end()));
  // The notch corner (1, 1) is reflex: no triangle may be the convex-hull triangle
  // (2, 1), (1, 2), (1, 1) mirrored outside, i.e. none uses both 2 and 4.
  for (const auto& t : triangles) {
    const bool has2 = std::count(t.begin(), t.end(), PointId{2}) > 0;
    const bool has4 = std::count(t.begin(), t.end(), PointId{4}) > 0;
    EXPECT_FALSE(has2 && has4);
  }
}

Plc3 square_in_square(bool with_hole_point) {
  Plc3 plc = make_plc3({{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {0, 3, 0},
                        {1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}},
                       {{{0, 1, 2, 3}, {4, 5, 6, 7}}});
  if (with_hole_point) plc.faces[0].holes.push_back({1.5, 1.5, 0});
  return plc;
}

TEST(TriangulateFace, HolePointRemovesTheInnerSquare) {
  const Plc3 plc = square_in_square(true);
  const auto triangles = triangulate_face(plc, FaceId{0});
  EXPECT_EQ(triangles.size(), 8u);
  EXPECT_DOUBLE_EQ(total_area(plc, FaceId{0}, triangles), 8.0);
}

TEST(TriangulateFace, NestedSquareWithoutHolePointIsPartOfTheFace) {
  const Plc3 plc = square_in_square(false);
  const auto triangles = triangulate_face(plc, FaceId{0});
  EXPECT_EQ(triangles.size(), 10u);
  EXPECT_DOUBLE_EQ(total_area(plc, FaceId{0}, triangles), 9.0);
}

TEST(TriangulateFace, FreeSegmentAndPointInsideDoNotCutTheFace) {
  Plc3 plc = make_plc3({{0, 0, 1}, {4, 0, 1}, {4, 4, 1}, {0, 4, 1}, {1, 1, 1}, {2, 1, 1},
                        {3, 3, 1}},
                       {{{0, 1, 2, 3}, {4, 5}, {6}}});
  const auto triangles = triangulate_face(plc, FaceId{0});
  EXPECT_DOUBLE_EQ(total_area(plc, FaceId{0}, triangles), 16.0);
  // 7 points, 4 on the hull: 2 * 7 - 2 - 4 = 8 triangles.
  EXPECT_EQ(triangles.size(), 8u);
}

TEST(TriangulateFace, SingleTriangleIsCounterClockwiseInFrame) {
  // Clockwise seen from +z; the fast path must still return it counter-clockwise.
  Plc3 plc = make_plc3({{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{{0, 1, 2}}});
  const auto triangles = triangulate_face(plc, FaceId{0});
  ASSERT_EQ(triangles.size(), 1u);
  EXPECT_GT(twice_area(plc, FaceId{0}, triangles[0]), 0);
  EXPECT_EQ(triangles[0][0], PointId{0});
}

TEST(TriangulateFace, IsDeterministic) {
  const Plc3 plc = square_in_square(true);
  EXPECT_EQ(triangulate_face(plc, FaceId{0}), triangulate_face(plc, FaceId{0}));
}

// ---------------------------------------------------------------------------------------
// 2D validation.

// A PLC as a 1-based file would give it: point i on line 10 + i, segment i on line 50 + i.
Plc2 make_plc2(std::vector<Point2> points,
               const std::vector<std::pair<std::uint32_t, std::uint32_t>>& segments) {
  Plc2 plc;
  plc.source = "test.poly";
  plc.first_id = 1;
  plc.points = std::move(points);
  for (std::size_t i = 0; i < plc.points.size(); ++i) plc.point_lines.push_back(10 + i);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    plc.segments.push_back(
        Segment{PointId{segments[i].first}, PointId{segments[i].second}, 0, 50 + i});
  }
  return plc;
}

void expect_error(const std::optional<Error>& error, PlcError kind, std::size_t line,
                  const std::vector<std::int64_t>& ids) {
  ASSERT_TRUE(error.has_value()) << "expected " << error_kind_name(kind);
  EXPECT_EQ(error->kind, kind) << error->message;
  EXPECT_EQ(error->line, line) << error->message;
  EXPECT_EQ(error->ids, ids) << error->message;
  EXPECT_FALSE(error->message.empty());
  EXPECT_EQ(error->message.back(), '.');
}

TEST(Validate2d, NoPoints) {
  Plc2 plc;
  expect_error(validate(plc), PlcError::kNoPoints, 0, {});
}

TEST(Validate2d, NonFiniteCoordinate) {
  const Plc2 plc = make_plc2({{0, 0}, {1, std::numeric_limits<double>::quiet_NaN()}}, {});
  expect_error(validate(plc), PlcError::kNonFiniteCoordinate, 11, {2});
}

TEST(Validate2d, CoordinateTooLarge) {
  // A square of side 1e300: its squared lengths overflow to infinity.
  const Plc2 plc = make_plc2({{0, 0}, {1e300, 0}, {1e300, 1e300}, {0, 1e300}}, {{0, 1}, {1, 2}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kCoordinateOutOfRange, 11, {2});
  EXPECT_EQ(error->message,
            "point 2 (1e+300, 0) has a coordinate 1e+300, too large for double precision "
            "arithmetic (non-zero coordinates must have magnitudes from 1e-50 to 1e50; scale "
            "the input).");
}

TEST(Validate2d, CoordinateTooSmall) {
  // Two points 1e-300 apart: their squared distance underflows to zero.
  const Plc2 plc = make_plc2({{1, 0}, {0, 0}, {0, -1e-300}}, {});
  const auto error = validate(plc);
  expect_error(error, PlcError::kCoordinateOutOfRange, 12, {3});
  EXPECT_NE(error->message.find("too small"), std::string::npos) << error->message;
}

TEST(Validate2dValid, CoordinatesAtTheEndsOfTheRangeAndZero) {
  EXPECT_FALSE(validate(make_plc2({{0, 0}, {1e50, -1e50}, {1e-50, 0}}, {{0, 1}})).has_value());
  EXPECT_FALSE(validate(make_plc2({{-0.0, 0}, {1e-50, 1e-50}}, {})).has_value());
}

TEST(Validate2d, IndexOutOfRange) {
  const Plc2 plc = make_plc2({{0, 0}, {1, 0}}, {{0, 1}, {1, 7}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kIndexOutOfRange, 51, {2, 8});
  EXPECT_NE(error->message.find("numbered 1 to 2"), std::string::npos) << error->message;
}

TEST(Validate2d, ZeroLengthSegment) {
  const Plc2 plc = make_plc2({{0, 0}, {1, 0}}, {{0, 1}, {1, 1}});
  expect_error(validate(plc), PlcError::kZeroLengthSegment, 51, {2, 2});
}

TEST(Validate2d, DuplicatePointNamesBothIdsAndThePlace) {
  const Plc2 plc = make_plc2({{0, 0}, {0.5, 0.25}, {1, 0}, {0.5, 0.25}}, {});
  const auto error = validate(plc);
  expect_error(error, PlcError::kDuplicatePoint, 13, {2, 4});
  EXPECT_EQ(error->message, "points 2 and 4 are at the same place (0.5, 0.25).");
}

TEST(Validate2d, DuplicateSegment) {
  const Plc2 plc = make_plc2({{0, 0}, {1, 0}, {0, 1}}, {{0, 1}, {1, 2}, {1, 0}});
  expect_error(validate(plc), PlcError::kDuplicateSegment, 52, {1, 3});
}

TEST(Validate2d, PointOnSegment) {
  const Plc2 plc = make_plc2({{0, 0}, {3, 0}, {1, 0}, {1, 1}}, {{0, 1}, {2, 3}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kPointOnSegment, 50, {3, 1});
  EXPECT_EQ(error->message, "point 3 lies inside segment 1, which joins points 1 and 2.");
}

TEST(Validate2d, SegmentsOverlap) {
  const Plc2 plc = make_plc2({{0, 0}, {2, 0}, {1, 0}, {3, 0}}, {{0, 1}, {2, 3}});
  expect_error(validate(plc), PlcError::kSegmentsOverlap, 51, {1, 2});
}

TEST(Validate2d, SegmentsOverlapSharingAnEnd) {
  const Plc2 plc = make_plc2({{0, 0}, {2, 0}, {3, 0}, {5, 5}}, {{0, 3}, {0, 1}, {0, 2}});
  expect_error(validate(plc), PlcError::kSegmentsOverlap, 52, {2, 3});
}

TEST(Validate2d, SegmentsCross) {
  const Plc2 plc = make_plc2({{0, 0}, {2, 2}, {5, 5}, {0, 2}, {2, 0}},
                             {{0, 1}, {1, 2}, {3, 4}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kSegmentsCross, 52, {1, 3});
  EXPECT_EQ(error->message,
            "segments 1 and 3 cross (segment 1 joins points 1 and 2, segment 3 joins points 4 "
            "and 5).");
}

TEST(Validate2d, FirstCrossingInReadingOrderIsReported) {
  // Segment 4 crosses segment 1 and segment 3 crosses segment 2: 3 is read first.
  const Plc2 plc = make_plc2({{0, 0}, {4, 0}, {0, 10}, {4, 10}, {1, -1}, {1, 1}, {2, 9}, {2, 11}},
                             {{0, 1}, {2, 3}, {6, 7}, {4, 5}});
  expect_error(validate(plc), PlcError::kSegmentsCross, 52, {2, 3});
}

TEST(Validate2d, SegmentsAtOneDegreeSharingAnEndAreValid) {
  const double pi = std::acos(-1.0);
  std::vector<Point2> points{{0, 0}};
  std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
  for (std::uint32_t i = 0; i < 10; ++i) {
    const double angle = i * pi / 180;
    points.push_back({std::cos(angle), std::sin(angle)});
    segments.emplace_back(0, i + 1);
  }
  EXPECT_FALSE(validate(make_plc2(points, segments)).has_value());
}

TEST(Validate2d, NearDegenerateButValidInputPasses) {
  // Points 1e-9 apart, and a point 1e-12 off a segment: both exactly valid.
  const Plc2 plc = make_plc2({{0, 0}, {1, 0}, {0.5, 1e-12}, {0.5, 1}, {1e-9, 0.5},
                              {2e-9, 0.5}},
                             {{0, 1}, {2, 3}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate2d, PointOffByOneUlpIsNotOnTheSegment) {
  // (0.1, 0.3) is not exactly on the line through (0, 0) and (1, 3): 0.1 and 0.3 round
  // differently. An inexact test would call it on the segment.
  const Plc2 plc = make_plc2({{0, 0}, {1, 3}, {0.1, 0.3}}, {{0, 1}});
  EXPECT_FALSE(validate(plc).has_value());
  // Exactly on it: (0.5, 1.5).
  const Plc2 on = make_plc2({{0, 0}, {1, 3}, {0.5, 1.5}}, {{0, 1}});
  expect_error(validate(on), PlcError::kPointOnSegment, 50, {3, 1});
}

// ---------------------------------------------------------------------------------------
// 3D validation: one test per error kind.

// The unit square in z = 0, as points 0..3.
std::vector<Point3> unit_square() { return {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}; }

std::vector<Point3> with(std::vector<Point3> points, const std::vector<Point3>& more) {
  points.insert(points.end(), more.begin(), more.end());
  return points;
}

TEST(Validate3d, NoPoints) {
  Plc3 plc;
  expect_error(validate(plc), PlcError::kNoPoints, 0, {});
}

TEST(Validate3d, NonFiniteCoordinate) {
  const Plc3 plc =
      make_plc3(with(unit_square(), {{0, std::numeric_limits<double>::infinity(), 0}}),
                {{{0, 1, 2, 3}}});
  expect_error(validate(plc), PlcError::kNonFiniteCoordinate, 14, {4});
}

TEST(Validate3d, NonFiniteHolePoint) {
  Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}});
  plc.faces[0].holes.push_back({std::nan(""), 0, 0});
  expect_error(validate(plc), PlcError::kNonFiniteCoordinate, 100, {0, 0});
}

TEST(Validate3d, CoordinateTooSmall) {
  const Plc3 plc = make_plc3(with(unit_square(), {{0.5, 0.5, 1e-60}}), {{{0, 1, 2, 3}}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kCoordinateOutOfRange, 14, {4});
  EXPECT_EQ(error->message,
            "point 4 (0.5, 0.5, 1e-60) has a coordinate 1e-60, too small for double precision "
            "arithmetic (non-zero coordinates must have magnitudes from 1e-50 to 1e50; scale "
            "the input).");
}

TEST(Validate3d, CoordinateTooLarge) {
  const Plc3 plc = make_plc3(with(unit_square(), {{0, 0, -2e50}}), {{{0, 1, 2, 3}}});
  expect_error(validate(plc), PlcError::kCoordinateOutOfRange, 14, {4});
}

TEST(Validate3d, HolePointOutOfRange) {
  Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}});
  plc.faces[0].holes.push_back({0.5, 1e-51, 0});
  const auto error = validate(plc);
  expect_error(error, PlcError::kCoordinateOutOfRange, 100, {0, 0});
  EXPECT_EQ(error->message.rfind("hole 0 of face 0 (line 100) (0.5, 1e-51, 0) has a coordinate", 0),
            0u)
      << error->message;
}

TEST(Validate3d, IndexOutOfRange) {
  const Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}, {{0, 1, 9}}});
  expect_error(validate(plc), PlcError::kIndexOutOfRange, 101, {1, 9});
}

TEST(Validate3d, DuplicatePoint) {
  const Plc3 plc = make_plc3(with(unit_square(), {{1, 1, 0}}), {{{0, 1, 2, 3}}});
  expect_error(validate(plc), PlcError::kDuplicatePoint, 14, {2, 4});
}

TEST(Validate3d, ZeroLengthSegment) {
  // Edges in order: 0-1, 1-2, 2-2, 2-3, 3-0.
  const Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 2, 3}}});
  expect_error(validate(plc), PlcError::kZeroLengthSegment, 100, {2, 2});
}

TEST(Validate3d, FaceTooFewCorners) {
  const Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}, {{0, 2}, {1}}});
  expect_error(validate(plc), PlcError::kFaceTooFewCorners, 101, {1});
}

TEST(Validate3d, FaceNotPlanarReportsTheWorstPoint) {
  // A pentagon in z = 0 but for corner 3, lifted by 4e-6.
  const Plc3 plc = make_plc3({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 2.5, 4e-6}, {0, 2, 0}},
                             {{{0, 1, 2, 3, 4}}});
  const auto error = validate(plc);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind, PlcError::kFaceNotPlanar);
  EXPECT_EQ(error->line, 100u);
  ASSERT_EQ(error->ids.size(), 5u);
  EXPECT_EQ(error->ids[0], 0);
  EXPECT_EQ(error->ids[1], 3);
  EXPECT_NE(error->message.find("is not planar"), std::string::npos) << error->message;
  EXPECT_NE(error->message.find("e-06"), std::string::npos) << error->message;
}

TEST(Validate3d, FaceNotPlanarByOneUlp) {
  // The fourth corner is off the plane z = 1 by the smallest step a double can take there.
  const double z = std::nextafter(1.0, 2.0);
  const Plc3 plc = make_plc3({{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, z}}, {{{0, 1, 2, 3}}});
  // Exact validation (tolerance 0) sees it; the default tolerance (1e-8) accepts it
  // (tests/planar_test.cpp).
  const auto error = validate(plc, ValidateOptions{0});
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind, PlcError::kFaceNotPlanar);
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3d, FaceZeroArea) {
  const Plc3 plc = make_plc3({{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                             {{{0, 1, 3}}, {{0, 1, 2}}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kFaceZeroArea, 101, {1});
  EXPECT_EQ(error->message,
            "face 1 (line 101) has zero area: the corners 0, 1, 2 of its polygon are collinear.");
}

TEST(Validate3d, FaceSelfIntersectingBowTie) {
  const Plc3 plc = make_plc3({{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, {{{0, 1, 2, 3}}});
  // Segments 0 (0-1) and 2 (2-3) cross.
  expect_error(validate(plc), PlcError::kFaceSelfIntersecting, 100, {0, 0, 2});
}

TEST(Validate3d, FaceSelfIntersectingRepeatedCorner) {
  // Two triangles joined at corner 0, as one polygon passing through it twice.
  const Plc3 plc = make_plc3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}},
                             {{{0, 1, 2, 0, 3, 4}}});
  expect_error(validate(plc), PlcError::kFaceSelfIntersecting, 100, {0, 0});
}

TEST(Validate3d, FaceSelfIntersectingInnerPolygonTouchesOuter) {
  // The inner triangle's corner 4 is on the outer square's edge 1-2: a T-junction.
  const Plc3 plc = make_plc3(with(unit_square(), {{1, 0.5, 0}, {0.5, 0.25, 0}, {0.5, 0.75, 0}}),
                             {{{0, 1, 2, 3}, {4, 5, 6}}});
  const auto error = validate(plc);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind, PlcError::kFaceSelfIntersecting) << error->message;
}

TEST(Validate3d, FaceHoleOutside) {
  Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}});
  plc.faces[0].holes.push_back({2, 0.5, 0});
  const auto error = validate(plc);
  expect_error(error, PlcError::kFaceHoleOutside, 100, {0, 0});
  EXPECT_NE(error->message.find("outside the face"), std::string::npos) << error->message;
}

TEST(Validate3d, FaceHoleOffThePlane) {
  Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}});
  plc.faces[0].holes.push_back({0.5, 0.5, 1e-3});
  const auto error = validate(plc);
  expect_error(error, PlcError::kFaceHoleOutside, 100, {0, 0});
  EXPECT_NE(error->message.find("off the face's plane"), std::string::npos) << error->message;
}

TEST(Validate3d, FaceHoleOnASegment) {
  Plc3 plc = make_plc3(with(unit_square(), {{0.25, 0.25, 0}, {0.75, 0.25, 0}, {0.5, 0.75, 0}}),
                       {{{0, 1, 2, 3}, {4, 5, 6}}});
  plc.faces[0].holes.push_back({0.5, 0.25, 0});
  const auto error = validate(plc);
  expect_error(error, PlcError::kFaceHoleOutside, 100, {0, 0});
  EXPECT_NE(error->message.find("segments"), std::string::npos) << error->message;
}

TEST(Validate3d, HolesRemovingTheWholeFaceLeaveZeroArea) {
  Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}});
  plc.faces[0].holes.push_back({0.5, 0.5, 0});
  expect_error(validate(plc), PlcError::kFaceZeroArea, 100, {0});
}

TEST(Validate3d, DuplicateFace) {
  const Plc3 plc = make_plc3(with(unit_square(), {{0, 0, 1}}),
                             {{{0, 1, 2, 3}}, {{0, 1, 4}}, {{3, 2, 1, 0}}});
  expect_error(validate(plc), PlcError::kDuplicateFace, 102, {0, 2});
}

TEST(Validate3d, DuplicateSegment) {
  const Plc3 plc = make_plc3(with(unit_square(), {{5, 5, 5}, {6, 5, 5}}), {{{0, 1, 2, 3}}},
                             {{4, 5}, {5, 4}});
  expect_error(validate(plc), PlcError::kDuplicateSegment, 201, {0, 1});
}

TEST(Validate3d, PointOnSegment) {
  // Point 4 is exactly in the middle of the square's edge 0-1 (segment 0).
  const Plc3 plc = make_plc3(with(unit_square(), {{0.5, 0, 0}}), {{{0, 1, 2, 3}}});
  expect_error(validate(plc), PlcError::kPointOnSegment, 100, {4, 0});
}

TEST(Validate3d, SegmentsOverlap) {
  // A free segment along the square's edge 0-1, sharing point 0.
  const Plc3 plc = make_plc3(with(unit_square(), {{2, 0, 0}}), {{{0, 1, 2, 3}}}, {{0, 4}});
  expect_error(validate(plc), PlcError::kSegmentsOverlap, 200, {0, 1});
}

TEST(Validate3d, SegmentsCross) {
  // A vertical free segment through the middle of the square's edge 1-2 (it touches the
  // face only on that edge, so the crossing is the first problem).
  const Plc3 plc = make_plc3(with(unit_square(), {{1, 0.5, -1}, {1, 0.5, 1}}),
                             {{{0, 1, 2, 3}}}, {{4, 5}});
  // Free segment 0 (4-5), then the square's edges 1 (0-1), 2 (1-2), 3, 4.
  expect_error(validate(plc), PlcError::kSegmentsCross, 200, {0, 2});
}

TEST(Validate3d, PointInFace) {
  const Plc3 plc = make_plc3(with(unit_square(), {{0.25, 0.5, 0}}), {{{0, 1, 2, 3}}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kPointInFace, 100, {4, 0});
  EXPECT_EQ(error->message, "point 4 lies in face 0 (line 100) but is not one of its points.");
}

TEST(Validate3d, SegmentCrossesFace) {
  const Plc3 plc = make_plc3(with(unit_square(), {{0.5, 0.5, -1}, {0.5, 0.5, 1}}),
                             {{{0, 1, 2, 3}}}, {{4, 5}});
  expect_error(validate(plc), PlcError::kSegmentCrossesFace, 200, {0, 0});
}

// In the face's plane a segment that is not the face's can only run through the face
// without first being caught as crossing its boundary or ending inside it when both its
// ends are corners of the face.
TEST(Validate3d, DiagonalOfAFaceThatIsNotItsSegmentCrossesIt) {
  const Plc3 plc = make_plc3(unit_square(), {{{0, 1, 2, 3}}}, {{0, 2}});
  expect_error(validate(plc), PlcError::kSegmentCrossesFace, 200, {0, 0});
}

TEST(Validate3d, CrossingFacesAreCaughtByTheirEdges) {
  // A vertical square through the middle of the horizontal one, no shared points: the
  // edges of one pass through the other, which the segment-against-face check finds.
  const Plc3 plc = make_plc3(with(unit_square(), {{0.5, -1, -1}, {0.5, 2, -1}, {0.5, 2, 1},
                                                  {0.5, -1, 1}}),
                             {{{0, 1, 2, 3}}, {{4, 5, 6, 7}}});
  const auto error = validate(plc);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind, PlcError::kSegmentCrossesFace) << error->message;
}

TEST(Validate3d, FacesFoldedOntoEachOtherAreCaughtByTheirEdges) {
  // Two triangles on the same side of their shared edge 0-1, in one plane: edge 0-3
  // crosses edge 1-2.
  const Plc3 plc = make_plc3({{0, 0, 0}, {4, 0, 0}, {1, 2, 0}, {3, 2, 0}},
                             {{{0, 1, 2}}, {{0, 1, 3}}});
  const auto error = validate(plc);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind, PlcError::kSegmentsCross) << error->message;
}

TEST(Validate3d, FacesIntersect) {
  // Two diamonds, in z = 0 and in y = 0, both with diagonal 0-1 (points 0 and 1 are
  // shared corners): they meet along that diagonal, which is a segment of neither. No
  // edge of one touches the other except at 0 and 1, so only the face-pair test sees it.
  const Plc3 plc = make_plc3({{0, 0, 0}, {2, 0, 0}, {1, -2, 0}, {1, 2, 0}, {1, 0, -2},
                              {1, 0, 2}},
                             {{{0, 2, 1, 3}}, {{0, 4, 1, 5}}});
  const auto error = validate(plc);
  expect_error(error, PlcError::kFacesIntersect, 101, {0, 1});
  EXPECT_EQ(error->message,
            "face 0 (line 100) and face 1 (line 101) intersect other than along shared "
            "segments and points.");
}

// ---------------------------------------------------------------------------------------
// 3D validation: valid configurations, including near-degenerate ones.

TEST(Validate3dValid, FaceWithAHoleAndAHolePoint) {
  Plc3 plc = make_plc3(with(unit_square(), {{0.25, 0.25, 0}, {0.75, 0.25, 0}, {0.75, 0.75, 0},
                                            {0.25, 0.75, 0}}),
                       {{{0, 1, 2, 3}, {4, 5, 6, 7}}});
  plc.faces[0].holes.push_back({0.5, 0.5, 0});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3dValid, FacetWithFreeSegmentAndFreePointInside) {
  const Plc3 plc = make_plc3(with(unit_square(), {{0.2, 0.2, 0}, {0.4, 0.3, 0}, {0.7, 0.7, 0}}),
                             {{{0, 1, 2, 3}, {4, 5}, {6}}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3dValid, FacesSharingAnEdgeAtOneDegree) {
  const double pi = std::acos(-1.0);
  const double angle = pi / 180;
  const Plc3 plc = make_plc3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                              {1, std::cos(angle), std::sin(angle)},
                              {0, std::cos(angle), std::sin(angle)}},
                             {{{0, 1, 2, 3}}, {{0, 1, 4, 5}}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3dValid, CoplanarFacesOnOppositeSidesOfTheirSharedEdge) {
  const Plc3 plc = make_plc3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, -1, 0}},
                             {{{0, 1, 2}}, {{0, 3, 1}}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3dValid, SegmentTouchingAFaceAtItsCorner) {
  // Off the plane, and in the plane but leaving the face.
  const Plc3 plc = make_plc3(with(unit_square(), {{1, 1, 1}, {2, 1.5, 0}}), {{{0, 1, 2, 3}}},
                             {{2, 4}, {2, 5}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3dValid, SegmentAcrossTheNotchOfAnLShapedFace) {
  // Both ends are corners of the face, but the segment runs outside it.
  const Plc3 plc = make_plc3({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}},
                             {{{0, 1, 2, 3, 4, 5}}}, {{2, 4}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3dValid, FacesSharingOnlyACorner) {
  const Plc3 plc = make_plc3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0},
                              {0, 0, 1}, {1, 1, 1}},
                             {{{0, 1, 2}}, {{0, 3, 4}}, {{0, 5, 6}}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3dValid, NearDegenerateInputIsDecidedExactly) {
  // Points 1e-9 apart; a free point 1e-12 above the face; a free segment whose end is
  // 1e-12 beside an edge of the face; a point 1e-12 off a segment. Exact validation
  // (planarity tolerance 0): with the default tolerance the free points 1e-12 above the
  // face are in its band, so in the face (tests/planar_test.cpp).
  const Plc3 plc = make_plc3(with(unit_square(), {{0.5, 0.5, 1e-12}, {0.5, 0.5 + 1e-9, 1e-12},
                                                  {1 + 1e-12, 0.5, 0}, {3, 0.5, 0},
                                                  {2, 0.5 + 1e-12, 0}}),
                             {{{0, 1, 2, 3}}}, {{6, 7}});
  const auto error = validate(plc, ValidateOptions{0});
  EXPECT_FALSE(error.has_value()) << error->message;
  const auto banded = validate(plc);
  ASSERT_TRUE(banded.has_value());
  EXPECT_EQ(banded->kind, PlcError::kPointInFace) << banded->message;
}

TEST(Validate3dValid, SegmentsMissingByOneUlpDoNotCross) {
  // Two free segments in parallel planes z = 1 and z = 1 + 2.2e-16 (the next double)
  // whose projections cross.
  const double z = std::nextafter(1.0, 2.0);
  const Plc3 plc = make_plc3(with(unit_square(), {{5, 5, 1}, {6, 6, 1}, {5, 6, z}, {6, 5, z}}),
                             {{{0, 1, 2, 3}}}, {{4, 5}, {6, 7}});
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(Validate3d, IdsAreInTheFilesNumbering) {
  Plc3 plc = make_plc3(with(unit_square(), {{0.25, 0.5, 0}}), {{{0, 1, 2, 3}}});
  plc.first_id = 1;
  const auto error = validate(plc);
  expect_error(error, PlcError::kPointInFace, 100, {5, 1});
  EXPECT_EQ(error->message, "point 5 lies in face 1 (line 100) but is not one of its points.");
  EXPECT_EQ(error->file, "test.poly");
}

TEST(Validate3dValid, CubeOfTwelveTriangles) {
  const Plc3 plc = make_plc3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                             {{{0, 2, 1}}, {{0, 3, 2}}, {{4, 5, 6}}, {{4, 6, 7}},
                              {{0, 1, 5}}, {{0, 5, 4}}, {{1, 2, 6}}, {{1, 6, 5}},
                              {{2, 3, 7}}, {{2, 7, 6}}, {{3, 0, 4}}, {{3, 4, 7}}});
  EXPECT_FALSE(validate(plc).has_value());
}

// ---------------------------------------------------------------------------------------
// Merging coplanar faces.

Plc3 triangle_cube() {
  return make_plc3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                    {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                   {{{0, 2, 1}}, {{0, 3, 2}}, {{4, 5, 6}}, {{4, 6, 7}},
                    {{0, 1, 5}}, {{0, 5, 4}}, {{1, 2, 6}}, {{1, 6, 5}},
                    {{2, 3, 7}}, {{2, 7, 6}}, {{3, 0, 4}}, {{3, 4, 7}}});
}

TEST(MergeCoplanar, CubeOfTrianglesBecomesSixSquares) {
  Plc3 plc = triangle_cube();
  ASSERT_EQ(plc.segments.size(), 18u);
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 6u);
  EXPECT_EQ(plc.segments.size(), 12u);
  for (std::uint32_t f = 0; f < 6; ++f) {
    const Face3& face = plc.faces[f];
    ASSERT_EQ(face.polygons.size(), 1u);
    EXPECT_EQ(face.polygons[0].corners.size(), 4u);
    EXPECT_EQ(face.points.size(), 4u);
    EXPECT_EQ(face.segments.size(), 4u);
    EXPECT_TRUE(face.holes.empty());
    EXPECT_DOUBLE_EQ(std::abs(total_area(plc, FaceId{f}, triangulate_face(plc, FaceId{f}))), 1.0);
  }
  EXPECT_EQ(plc.faces[0].line, 100u);  // the merged face keeps its first face's record
  EXPECT_EQ(plc.faces[1].line, 102u);
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(MergeCoplanar, KeepsTheOrientationOfTheTriangles) {
  Plc3 plc = triangle_cube();
  merge_coplanar_faces(plc);
  // Bottom triangles are clockwise seen from +z (outward normal -z); so is the square.
  EXPECT_LT(face_frame(plc, FaceId{0}).normal.z, 0);
}

TEST(MergeCoplanar, FlatAnnulusGetsAHolePoint) {
  // A 3x3 square with a 1x1 square hole, cut into 8 triangles.
  Plc3 plc = make_plc3({{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {0, 3, 0},
                        {1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}},
                       {{{0, 1, 5}}, {{0, 5, 4}}, {{1, 2, 6}}, {{1, 6, 5}},
                        {{2, 3, 7}}, {{2, 7, 6}}, {{3, 0, 4}}, {{3, 4, 7}}});
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 1u);
  const Face3& face = plc.faces[0];
  EXPECT_EQ(face.polygons.size(), 2u);
  ASSERT_EQ(face.holes.size(), 1u);
  EXPECT_EQ(plc.segments.size(), 8u);
  EXPECT_DOUBLE_EQ(std::abs(total_area(plc, FaceId{0}, triangulate_face(plc, FaceId{0}))), 8.0);
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(MergeCoplanar, InteriorPointThatEndsNoSegmentIsDropped) {
  // A square fanned around its centre 4, which the merge leaves on no segment.
  Plc3 plc = make_plc3(with(unit_square(), {{0.5, 0.5, 0}}),
                       {{{0, 1, 4}}, {{1, 2, 4}}, {{2, 3, 4}}, {{3, 0, 4}}});
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 1u);
  EXPECT_EQ(plc.points.size(), 4u);
  EXPECT_EQ(plc.point_lines, (std::vector<std::size_t>{10, 11, 12, 13}));
  EXPECT_EQ(plc.segments.size(), 4u);
  ASSERT_EQ(plc.faces[0].polygons.size(), 1u);
  EXPECT_EQ(plc.faces[0].points.size(), 4u);
  EXPECT_TRUE(plc.faces[0].holes.empty());
  ASSERT_EQ(plc.warnings.size(), 1u);
  EXPECT_EQ(plc.warnings[0].message,
            "--merge-coplanar dropped 1 point that lay inside a merged face and ended no "
            "segment, point 4 (line 14) at (0.5, 0.5, 0): it was a corner of the surface's "
            "triangles, not a feature of the part.");
  EXPECT_EQ(plc.warnings[0].line, 14u);
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(MergeCoplanar, DroppingAPointRenumbersTheLaterOnes) {
  // The same fan with its centre first: the corners move down by one everywhere.
  Plc3 plc = make_plc3({{0.5, 0.5, 0}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                       {{{1, 2, 0}}, {{2, 3, 0}}, {{3, 4, 0}}, {{4, 1, 0}}});
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.points.size(), 4u);
  EXPECT_EQ(plc.points[0].x, 0);
  EXPECT_EQ(plc.points[2].y, 1);
  EXPECT_EQ(plc.point_lines, (std::vector<std::size_t>{11, 12, 13, 14}));
  for (const Segment& s : plc.segments) {
    EXPECT_LT(s.a.value, 4u);
    EXPECT_LT(s.b.value, 4u);
  }
  ASSERT_EQ(plc.faces.size(), 1u);
  EXPECT_EQ(plc.faces[0].polygons[0].corners,
            (std::vector<PointId>{PointId{0}, PointId{1}, PointId{2}, PointId{3}}));
  ASSERT_EQ(plc.warnings.size(), 1u);
  EXPECT_EQ(plc.warnings[0].message,
            "--merge-coplanar dropped 1 point that lay inside a merged face and ended no "
            "segment, point 0 (line 10) at (0.5, 0.5, 0): it was a corner of the surface's "
            "triangles, not a feature of the part; the points after point 0 are numbered one "
            "lower in messages and outputs.");
  EXPECT_FALSE(validate(plc).has_value());
}

// A 2 x 1 rectangle in z = 0 whose top side has extra points at `top_x` (decreasing,
// strictly between 2 and 0), fanned from its corner 0: points 0 (0, 0), 1 (2, 0), 2 (2, 1),
// then the top points, then (0, 1).
Plc3 rectangle_with_top_points(const std::vector<double>& top_x, double top_y = 1) {
  std::vector<Point3> points{{0, 0, 0}, {2, 0, 0}, {2, 1, 0}};
  for (double x : top_x) points.push_back({x, top_y, 0});
  points.push_back({0, 1, 0});
  std::vector<std::vector<Corners>> faces;
  for (std::uint32_t i = 1; i + 1 < points.size(); ++i) faces.push_back({{0, i, i + 1}});
  return make_plc3(std::move(points), faces);
}

bool has_segment(const Plc3& plc, std::uint32_t a, std::uint32_t b) {
  return std::any_of(plc.segments.begin(), plc.segments.end(), [&](const Segment& s) {
    return (s.a.value == a && s.b.value == b) || (s.a.value == b && s.b.value == a);
  });
}

TEST(MergeCoplanar, APointBetweenTwoCollinearBoundarySegmentsIsDroppedAndTheyJoin) {
  // (1, 1) splits the top side into two segments; it bounds nothing of the rectangle.
  Plc3 plc = rectangle_with_top_points({1});
  ASSERT_EQ(plc.segments.size(), 7u);
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 1u);
  EXPECT_EQ(plc.points.size(), 4u);
  EXPECT_EQ(plc.point_lines, (std::vector<std::size_t>{10, 11, 12, 14}));
  EXPECT_EQ(plc.segments.size(), 4u);
  EXPECT_TRUE(has_segment(plc, 2, 3));  // (2, 1)-(0, 1), in one piece
  ASSERT_EQ(plc.faces[0].polygons.size(), 1u);
  EXPECT_EQ(plc.faces[0].polygons[0].corners,
            (std::vector<PointId>{PointId{0}, PointId{1}, PointId{2}, PointId{3}}));
  ASSERT_EQ(plc.warnings.size(), 1u);
  EXPECT_EQ(plc.warnings[0].message,
            "--merge-coplanar dropped 1 point that lay between two collinear segments on a "
            "merged face's boundary and ended no other, joining the two into one segment, "
            "point 3 (line 13) at (1, 1, 0): it was a corner of the surface's triangles, not a "
            "feature of the part; the points after point 3 are numbered one lower in messages "
            "and outputs.");
  EXPECT_EQ(plc.warnings[0].line, 13u);
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(MergeCoplanar, AChainOfCollinearBoundaryPointsGoesWhole) {
  Plc3 plc = rectangle_with_top_points({1.5, 1, 0.5});
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 1u);
  EXPECT_EQ(plc.points.size(), 4u);
  EXPECT_EQ(plc.segments.size(), 4u);
  EXPECT_TRUE(has_segment(plc, 2, 3));
  EXPECT_EQ(plc.faces[0].polygons[0].corners.size(), 4u);
  ASSERT_EQ(plc.warnings.size(), 1u);
  EXPECT_NE(plc.warnings[0].message.find("dropped 3 points that lay between two collinear "
                                         "segments on a merged face's boundary and ended no "
                                         "other, joining each two into one segment, the first "
                                         "point 3 (line 13) at (1.5, 1, 0): they were"),
            std::string::npos)
      << plc.warnings[0].message;
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(MergeCoplanar, ABoundaryPointOffTheLineByOneUlpIsKept) {
  // The top side bends at (1, 1 + 2^-52): a corner of the part, decided exactly.
  Plc3 plc = rectangle_with_top_points({1}, 1 + 0x1p-52);
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 1u);
  EXPECT_EQ(plc.points.size(), 5u);
  EXPECT_EQ(plc.segments.size(), 5u);
  EXPECT_EQ(plc.faces[0].polygons[0].corners.size(), 5u);
  EXPECT_TRUE(plc.warnings.empty());
}

TEST(MergeCoplanar, ACollinearBoundaryPointThatEndsAThirdSegmentIsKept) {
  Plc3 plc = rectangle_with_top_points({1});
  plc.points.push_back({1, 1, 1});
  plc.point_lines.push_back(15);
  plc.segments.push_back(Segment{PointId{3}, PointId{5}, 0, 200});
  for (Face3& face : plc.faces) {
    face.segments.clear();
    face.points.clear();
  }
  build_topology(plc);
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 1u);
  EXPECT_EQ(plc.points.size(), 6u);
  EXPECT_EQ(plc.segments.size(), 6u);  // the five sides and the free segment
  EXPECT_TRUE(plc.warnings.empty());
}

TEST(MergeCoplanar, ACollinearCornerOfAFaceThatWasNotMergedIsKept) {
  // One pentagon, nothing to merge: --merge-coplanar only cleans up what it merged.
  Plc3 plc = make_plc3({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {0, 1, 0}}, {{{0, 1, 2, 3, 4}}});
  merge_coplanar_faces(plc);
  EXPECT_EQ(plc.points.size(), 5u);
  EXPECT_EQ(plc.segments.size(), 5u);
  EXPECT_TRUE(plc.warnings.empty());
}

TEST(MergeCoplanar, InteriorPointThatAFreeSegmentEndsIsKept) {
  // The fanned square, and a free segment standing on its centre.
  Plc3 plc = make_plc3(with(unit_square(), {{0.5, 0.5, 0}, {0.5, 0.5, 1}}),
                       {{{0, 1, 4}}, {{1, 2, 4}}, {{2, 3, 4}}, {{3, 0, 4}}}, {{4, 5}});
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 1u);
  EXPECT_EQ(plc.points.size(), 6u);
  EXPECT_EQ(plc.segments.size(), 5u);
  EXPECT_EQ(plc.faces[0].points.size(), 5u);  // the centre, as a 1-corner polygon
  EXPECT_TRUE(plc.warnings.empty());
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(MergeCoplanar, SegmentStillUsedByAnotherFaceStaysInTheMergedFace) {
  // Two triangles of the square share diagonal 0-2, and a vertical fin stands on it.
  Plc3 plc = make_plc3(with(unit_square(), {{0.5, 0.5, 1}}),
                       {{{0, 1, 2}}, {{0, 2, 3}}, {{0, 2, 4}}});
  merge_coplanar_faces(plc);
  ASSERT_EQ(plc.faces.size(), 2u);
  EXPECT_EQ(plc.segments.size(), 7u);  // 4 sides, the diagonal, the fin's two edges
  const auto& polygons = plc.faces[0].polygons;
  EXPECT_TRUE(std::any_of(polygons.begin(), polygons.end(),
                          [](const Polygon3& p) { return p.corners.size() == 2; }));
  EXPECT_FALSE(validate(plc).has_value());
}

TEST(MergeCoplanar, OverlappingCoplanarFacesAreNotMerged) {
  // Same side of the shared edge 0-1: merging would hide the overlap.
  Plc3 plc = make_plc3({{0, 0, 0}, {4, 0, 0}, {1, 2, 0}, {3, 2, 0}}, {{{0, 1, 2}}, {{0, 1, 3}}});
  merge_coplanar_faces(plc);
  EXPECT_EQ(plc.faces.size(), 2u);
  EXPECT_TRUE(validate(plc).has_value());
}

TEST(MergeCoplanar, FacesAtOneDegreeAreNotMerged) {
  const double angle = std::acos(-1.0) / 180;
  Plc3 plc = make_plc3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, -1, std::sin(angle)}},
                       {{{0, 1, 2}}, {{0, 3, 1}}});
  merge_coplanar_faces(plc);
  EXPECT_EQ(plc.faces.size(), 2u);
  EXPECT_EQ(plc.segments.size(), 5u);
}

// ---------------------------------------------------------------------------------------
// Real files.

std::string data_path(const std::string& name) { return delfs_test::data_dir() + "/" + name; }

TEST(ValidateRealFiles, Every2dFileIsValid) {
  DELFS_NEEDS_REAL_FILES();
  for (const char* name : {"A.poly", "box.poly", "double_hex.poly", "double_hex3.poly",
                           "face.poly", "fish-and-rectangle.poly", "la.poly", "spiral.node",
                           "square_circle_hole.poly"}) {
    const auto plc = read_plc2(data_path(std::string("2d/") + name));
    ASSERT_TRUE(plc.ok()) << name << ": " << format_error(plc.error());
    const auto error = validate(*plc);
    EXPECT_FALSE(error.has_value()) << name << ": " << format_error(*error);
  }
}

TEST(ValidateRealFiles, Valid3dFilesPass) {
  DELFS_NEEDS_REAL_FILES();
  for (const char* name : {"L.smesh", "anchor.off", "bar2.poly", "casting.off", "cube.off",
                           "cubes.off", "example.poly", "fandisk.off", "joint.off",
                           "schoenhardt.poly", "slit-1.smesh", "spike-1-10.smesh", "step.off",
                           "wedge-1.smesh"}) {
    const auto plc = read_plc3(data_path(std::string("3d/") + name));
    ASSERT_TRUE(plc.ok()) << name << ": " << format_error(plc.error());
    const auto error = validate(*plc);
    EXPECT_FALSE(error.has_value()) << name << ": " << format_error(*error);
  }
}

TEST(ValidateRealFiles, MergedSurfacesStayValid) {
  DELFS_NEEDS_REAL_FILES();
  for (const char* name : {"anchor.off", "casting.off", "cube.off", "cubes.off", "fandisk.off",
                           "joint.off", "step.off"}) {
    auto plc = read_plc3(data_path(std::string("3d/") + name));
    ASSERT_TRUE(plc.ok()) << name << ": " << format_error(plc.error());
    const std::size_t faces = plc->faces.size(), segments = plc->segments.size();
    merge_coplanar_faces(*plc);
    EXPECT_LE(plc->faces.size(), faces) << name;
    EXPECT_LE(plc->segments.size(), segments) << name;
    const auto error = validate(*plc);
    EXPECT_FALSE(error.has_value()) << name << ": " << format_error(*error);
  }
}

TEST(ValidateRealFiles, MergingInvalidSurfacesKeepsThemInvalid) {
  DELFS_NEEDS_REAL_FILES();
  for (const auto& [name, kind] : {std::make_pair("degtri_four.off", PlcError::kFaceZeroArea),
                                   std::make_pair("mpi.off", PlcError::kFaceNotPlanar)}) {
    auto plc = read_plc3(data_path(std::string("3d/") + name));
    ASSERT_TRUE(plc.ok()) << name << ": " << format_error(plc.error());
    merge_coplanar_faces(*plc);
    const auto error = validate(*plc);
    ASSERT_TRUE(error.has_value()) << name;
    EXPECT_EQ(error->kind, kind) << name << ": " << format_error(*error);
  }
}

TEST(ValidateRealFiles, DegenerateTriangleIsRejected) {
  DELFS_NEEDS_REAL_FILES();
  const auto plc = read_plc3(data_path("3d/degtri_four.off"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  const auto error = validate(*plc);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind, PlcError::kFaceZeroArea) << format_error(*error);
  EXPECT_EQ(error->ids, (std::vector<std::int64_t>{0}));
  EXPECT_EQ(error->line, 8u);
  EXPECT_EQ(error->message,
            "face 0 (line 8) has zero area: the corners 0, 1, 2 of its polygon are collinear.");
}

TEST(ValidateRealFiles, SlightlyNonPlanarPolygonsAreRejected) {
  DELFS_NEEDS_REAL_FILES();
  const auto plc = read_plc3(data_path("3d/mpi.off"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  const auto error = validate(*plc);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->kind, PlcError::kFaceNotPlanar) << format_error(*error);
  EXPECT_EQ(error->line, 94u);
  EXPECT_EQ(error->message,
            "face 0 (line 94) is not planar: point 35 is 1.5e-06 (relative to the face's size) "
            "off the plane of points 0, 1, 19, and point 35 is 1.3e-06 off the face's best "
            "plane (Newell normal through its centroid), more than the planarity tolerance "
            "1e-08 (--planarity-tolerance T with a larger T accepts it).");
  // Its worst face is 3.4e-6 off its plane: accepted with a tolerance above that.
  EXPECT_TRUE(validate(*plc, ValidateOptions{2e-6}).has_value());
  EXPECT_FALSE(validate(*plc, ValidateOptions{1e-5}).has_value());
}

}  // namespace
}  // namespace delfs
