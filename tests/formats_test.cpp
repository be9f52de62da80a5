// SPDX-License-Identifier: GPL-3.0-or-later
// The readers on small files of our own (tests/data/io/), one per format, each holding the
// features users' files have: so that every format is tested in a clone without the real
// input files (the tests on those are labelled needs-data: tests/test_data.h).
#include <gtest/gtest.h>

#include <string>

#include "delfs/io.h"
#include "delfs/validate.h"

namespace delfs {
namespace {

std::string own(const std::string& name) {
  return std::string(DELFS_SOURCE_DIR) + "/tests/data/io/" + name;
}

std::size_t polygon_count(const Plc3& plc) {
  std::size_t n = 0;
  for (const Face3& face : plc.faces) n += face.polygons.size();
  return n;
}

TEST(Formats, TrianglePolyWithAttributesMarkersHolesAndRegions) {
  auto plc = read_plc2(own("features.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->first_id, 1);
  ASSERT_EQ(plc->points.size(), 6u);
  EXPECT_EQ(plc->point_lines[0], 5u);
  EXPECT_EQ(plc->point_lines[4], 10u);  // after the blank line
  ASSERT_EQ(plc->point_attributes.size(), 6u);
  EXPECT_DOUBLE_EQ(plc->point_attributes[0][0], -0.57);
  EXPECT_DOUBLE_EQ(plc->point_attributes[3][0], -1.95199);  // "-.195199E+01"
  EXPECT_DOUBLE_EQ(plc->points[5].x, 2.5);                  // "2.5E+00"
  EXPECT_EQ(plc->point_markers, (std::vector<int>{3, 3, 33, 0, 0, 0}));
  ASSERT_EQ(plc->segments.size(), 5u);
  EXPECT_EQ(plc->segment_section_line, 13u);
  EXPECT_EQ(plc->segments[0].line, 14u);
  EXPECT_EQ(plc->segments[3].a.value, 3u);  // "4  4 1" in 1-based ids
  EXPECT_EQ(plc->segments[3].b.value, 0u);
  EXPECT_EQ(plc->segments[2].marker, 10);
  ASSERT_EQ(plc->holes.size(), 1u);
  EXPECT_DOUBLE_EQ(plc->holes[0].y, 2.5);
  ASSERT_EQ(plc->regions.size(), 2u);
  EXPECT_DOUBLE_EQ(plc->regions[0].attribute, 7);
  EXPECT_DOUBLE_EQ(plc->regions[0].max_area, 0.25);
  EXPECT_DOUBLE_EQ(plc->regions[1].max_area, -1);  // no area limit given
  EXPECT_FALSE(validate(*plc).has_value());
}

TEST(Formats, TriangleNodeIsPointsOnly) {
  auto plc = read_plc2(own("points.node"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->first_id, 0);
  ASSERT_EQ(plc->points.size(), 4u);
  EXPECT_TRUE(plc->segments.empty());
  EXPECT_EQ(plc->segment_section_line, 0u);
  EXPECT_DOUBLE_EQ(plc->points[3].y, 1.25);
  EXPECT_FALSE(validate(*plc).has_value());
}

TEST(Formats, TetGenPolyWithCrlfFacetHolesFreeSegmentVolumeHolesAndRegions) {
  auto dim = detect_dimension(own("facets.poly"));
  ASSERT_TRUE(dim.ok()) << format_error(dim.error());
  EXPECT_EQ(*dim, InputDimension::k3);
  auto plc = read_plc3(own("facets.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->first_id, 1);
  EXPECT_EQ(plc->points.size(), 14u);
  ASSERT_EQ(plc->faces.size(), 6u);
  EXPECT_EQ(polygon_count(*plc), 8u);
  const Face3& top = plc->faces[5];
  EXPECT_EQ(top.marker, 6);
  EXPECT_EQ(top.line, 31u);
  ASSERT_EQ(top.polygons.size(), 3u);
  EXPECT_EQ(top.polygons[1].corners[0].value, 8u);  // node 9
  EXPECT_EQ(top.polygons[2].corners.size(), 2u);    // the free segment
  ASSERT_EQ(top.holes.size(), 1u);
  EXPECT_DOUBLE_EQ(top.holes[0].z, 4);
  EXPECT_EQ(top.segments.size(), 9u);  // 4 outer, 4 hole edges, the free segment
  EXPECT_EQ(top.points.size(), 10u);
  // 12 cube edges, 4 hole edges, 1 free segment.
  EXPECT_EQ(plc->segments.size(), 17u);
  EXPECT_EQ(plc->volume_holes.size(), 2u);
  EXPECT_EQ(plc->regions.size(), 2u);
  EXPECT_FALSE(validate(*plc).has_value());
}

TEST(Formats, TetGenSmeshNumberedFromZeroWithFacetMarkers) {
  auto plc = read_plc3(own("zero-based.smesh"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->first_id, 0);
  ASSERT_EQ(plc->faces.size(), 4u);
  EXPECT_EQ(plc->faces[0].marker, 11);
  EXPECT_EQ(plc->faces[3].marker, 14);
  EXPECT_EQ(plc->faces[3].polygons[0].corners[0].value, 1u);
  EXPECT_EQ(plc->segments.size(), 6u);
  EXPECT_FALSE(validate(*plc).has_value());
}

TEST(Formats, OffQuadsWithABlankLineAfterTheCounts) {
  auto plc = read_plc3(own("quads.off"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->first_id, 0);
  ASSERT_EQ(plc->points.size(), 8u);
  EXPECT_EQ(plc->point_lines[0], 4u);
  ASSERT_EQ(plc->faces.size(), 6u);
  EXPECT_EQ(plc->faces[0].polygons[0].corners.size(), 4u);
  EXPECT_EQ(plc->segments.size(), 12u);
  EXPECT_FALSE(validate(*plc).has_value());
}

}  // namespace
}  // namespace delfs
