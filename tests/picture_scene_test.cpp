// SPDX-License-Identifier: GPL-3.0-or-later
// The scene of the thin-spot pictures and the viewer (picture.h): the domain's triangles,
// the estimated lfs at the vertices, the input on top and the report's spots, numbered as
// `delfs report` numbers them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/oracle.h"
#include "delfs/picture.h"
#include "delfs/report.h"
#include "delfs/sizing.h"
#include "delfs/validate.h"

using namespace delfs;

namespace {

/// A 10 x 2 plate with a closed slot 0.05 wide along x = 3..6 (a hole) and a lone point
/// at (8, 1).
const char* kSlotPlate =
    "9 2 0 0\n1 0 0\n2 10 0\n3 10 2\n4 0 2\n5 3 0.975\n6 6 0.975\n7 6 1.025\n8 3 1.025\n9 8 1\n"
    "8 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n1\n1 4.5 1\n";

double area_2d(const PictureScene& s) {
  double area = 0;
  for (const auto& t : s.triangles) {
    const Point3 &a = s.vertices[t[0]], &b = s.vertices[t[1]], &c = s.vertices[t[2]];
    area += ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) / 2;
  }
  return area;
}

bool inside_box(const Point3& p, const Point3& lo, const Point3& hi) {
  return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
}

}  // namespace

TEST(PictureScene, APlateWithASlotIsItsDomainColouredByTheEstimateWithTheSlotFirst) {
  Result<Plc2> plc = parse_triangle_poly(kSlotPlate, "slot.poly");
  ASSERT_TRUE(plc.ok());
  ASSERT_FALSE(validate(*plc).has_value());
  const Result<Estimate2dResult> r = estimate_2d(*plc);
  ASSERT_TRUE(r.ok());
  const std::vector<double> s = local_spacing_2d(*r);
  const PictureScene scene = build_picture_scene_2d(*plc, *r, s, "slot.poly");
  EXPECT_EQ(scene.dimension, 2);
  EXPECT_EQ(scene.title, "slot.poly");
  ASSERT_EQ(scene.vertices.size(), r->vertices.size());
  ASSERT_EQ(scene.values.size(), r->vertices.size());
  for (std::size_t i = 0; i < scene.values.size(); ++i) {
    EXPECT_EQ(scene.values[i], s[i]);
    EXPECT_TRUE(std::isfinite(scene.values[i]) && scene.values[i] > 0) << i;
  }
  // The plate less the slot, counter-clockwise triangles; fewer than all of Delaunay's
  // (the slot's are out).
  EXPECT_NEAR(area_2d(scene), 20 - 3 * 0.05, 1e-9);
  EXPECT_LT(scene.triangles.size(), r->triangles.size());
  EXPECT_EQ(scene.edges.size(), r->subsegments.size());
  ASSERT_EQ(scene.lone_points.size(), 1u);
  EXPECT_EQ(scene.vertices[scene.lone_points[0]].x, 8);
  // The spots are the report's, numbered from 1: the slot first, 0.05 wide, the global
  // minimum of lfs over the input points (brute force).
  const std::vector<ThinSpot> report = find_thin_spots_2d(*plc, r->nearest_distance, kPictureSpots);
  ASSERT_EQ(scene.spots.size(), report.size());
  ASSERT_FALSE(scene.spots.empty());
  const Oracle oracle(*plc);
  double smallest = INFINITY;
  for (std::uint32_t p = 0; p < plc->points.size(); ++p) {
    smallest = std::min(smallest, oracle.lfs_at_point(PointId{p}).value);
  }
  EXPECT_EQ(scene.spots[0].width, smallest);
  EXPECT_NEAR(scene.spots[0].width, 0.05, 1e-12);
  for (std::size_t k = 0; k < report.size(); ++k) {
    const PictureSpot& p = scene.spots[k];
    EXPECT_EQ(p.rank, static_cast<int>(k + 1));
    EXPECT_EQ(p.width, report[k].reason.value);
    EXPECT_EQ(p.sentence, thin_spot_sentence(report[k], 2, plc->first_id));
    EXPECT_TRUE(inside_box(p.location, p.extent_lo, p.extent_hi)) << p.sentence;
  }
  EXPECT_NEAR(scene.spots[0].extent_lo.x, 3, 1e-12);
  EXPECT_NEAR(scene.spots[0].extent_hi.x, 6, 1e-12);
}

TEST(PictureScene, AnInputWithNoRegionHasNoTrianglesButItsSpots) {
  // Two free segments: nothing is enclosed, so Triangle's -p domain is empty.
  Result<Plc2> plc = parse_triangle_poly("4 2 0 0\n1 0 0\n2 1 0\n3 0 0.1\n4 1 0.1\n2 0\n1 1 2\n2 3 4\n0\n",
                                         "two.poly");
  ASSERT_TRUE(plc.ok());
  const Result<Estimate2dResult> r = estimate_2d(*plc);
  ASSERT_TRUE(r.ok());
  const PictureScene scene = build_picture_scene_2d(*plc, *r, local_spacing_2d(*r), "two.poly");
  EXPECT_TRUE(scene.triangles.empty());
  EXPECT_EQ(scene.edges.size(), r->subsegments.size());
  ASSERT_FALSE(scene.spots.empty());
  EXPECT_NEAR(scene.spots[0].width, 0.1, 1e-12);
}

TEST(PictureScene, ThreeSquaresIsItsFaceMeshColouredByTheEstimate) {
  std::optional<Plc3> plc = paper_example("three-squares");
  ASSERT_TRUE(plc.has_value());
  build_topology(*plc);
  const Result<Estimate3dResult> r = estimate_3d(*plc);
  ASSERT_TRUE(r.ok());
  const std::vector<double> s = local_spacing_3d(*r);
  const PictureScene scene = build_picture_scene_3d(*plc, *r, s, "three-squares.poly");
  EXPECT_EQ(scene.dimension, 3);
  ASSERT_EQ(scene.values.size(), r->vertices.size());
  const double k = estimate_factor_3d(*r);
  for (std::size_t i = 0; i < scene.values.size(); ++i) EXPECT_EQ(scene.values[i], k * s[i]);
  ASSERT_EQ(scene.triangles.size(), r->face_triangles.size());
  ASSERT_EQ(scene.triangle_face.size(), r->face_triangles.size());
  for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
    EXPECT_EQ(scene.triangles[t], r->face_triangles[t].v);
    EXPECT_EQ(scene.triangle_face[t], r->face_triangles[t].face.value + plc->first_id);
  }
  EXPECT_EQ(scene.edges.size(), r->subsegments.size());
  const std::vector<ThinSpot> report = find_thin_spots_3d(*plc, thin_items_3d(*r), kPictureSpots);
  ASSERT_EQ(scene.spots.size(), report.size());
  ASSERT_FALSE(scene.spots.empty());
  for (std::size_t k2 = 0; k2 < report.size(); ++k2) {
    EXPECT_EQ(scene.spots[k2].width, report[k2].reason.value);
    EXPECT_TRUE(inside_box(scene.spots[k2].location, scene.spots[k2].extent_lo,
                           scene.spots[k2].extent_hi));
  }
  for (std::size_t k2 = 1; k2 < scene.spots.size(); ++k2) {
    EXPECT_LE(scene.spots[k2 - 1].width, scene.spots[k2].width);
  }
}
