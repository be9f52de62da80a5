// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/face_geometry.h"
#include "core/predicates.h"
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

Plc3 make_plc3(std::vector<Point3> points, const std::vector<std::vector<Corners>>& faces) {
  Plc3 plc;
  plc.points = std::move(points);
  for (std::size_t f = 0; f < faces.size(); ++f) plc.faces.push_back(make_face(faces[f], f + 1));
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

}  // namespace
}  // namespace delfs
