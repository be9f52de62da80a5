// SPDX-License-Identifier: GPL-3.0-or-later
// Readers (Triangle, TetGen, OFF, STL), the shared text scanner and build_topology.
#include "delfs/io.h"

#include <gtest/gtest.h>

#include "test_data.h"
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "delfs/estimate_3d.h"
#include "delfs/load.h"
#include "delfs/oracle.h"
#include "delfs/plc.h"
#include "delfs/report.h"
#include "delfs/validate.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

namespace fs = std::filesystem;

std::string data_2d(const std::string& name) { return delfs_test::data_dir() + "/2d/" + name; }
std::string data_3d(const std::string& name) { return delfs_test::data_dir() + "/3d/" + name; }
std::string own_data(const std::string& name) {
  return std::string(DELFS_SOURCE_DIR) + "/tests/data/io/" + name;
}

// A scratch directory for files the tests write, removed when the run ends.
const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path p = fs::temp_directory_path() / ("delfs_io_test_" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return dir;
}
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch(), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

std::string write_scratch(const std::string& name, const std::string& bytes) {
  const fs::path path = scratch() / name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

std::string slurp(const std::string& path) {
  auto text = read_file(path);
  EXPECT_TRUE(text.ok()) << path;
  return text.ok() ? *text : std::string();
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Checks an Error's kind and line, and that its message mentions every fragment.
void expect_error(const Error& error, PlcError kind, std::size_t line,
                  const std::vector<std::string>& fragments) {
  EXPECT_EQ(error.kind, kind) << error.message << " (" << error_kind_name(error.kind) << ")";
  EXPECT_EQ(error.line, line) << error.message;
  for (const std::string& fragment : fragments) {
    EXPECT_TRUE(contains(error.message, fragment))
        << "message '" << error.message << "' lacks '" << fragment << "'";
  }
}

std::size_t polygon_count(const Plc3& plc) {
  std::size_t n = 0;
  for (const Face3& face : plc.faces) n += face.polygons.size();
  return n;
}

// ---------------------------------------------------------------------------
// The text scanner.

TEST(TextScanner, CountsLinesAcrossLineEndingsAndComments) {
  const std::string text = "# comment\r\n\r\n1 2 # tail\r3\n\n  4\t5  ";
  io_detail::TextScanner in(text, "t", ReadLimits{});
  ASSERT_TRUE(in.next());
  EXPECT_EQ(in.line(), 3u);
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in.field(1), "2");
  ASSERT_TRUE(in.next());
  EXPECT_EQ(in.line(), 4u);  // a lone CR ends a line too
  EXPECT_EQ(in.field(0), "3");
  ASSERT_TRUE(in.next());
  EXPECT_EQ(in.line(), 6u);  // no final newline
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in.field(1), "5");
  EXPECT_FALSE(in.next());
  EXPECT_EQ(in.lines_read(), 6u);
}

TEST(TextScanner, ParsesNumbersLikeFromChars) {
  EXPECT_EQ(io_detail::parse_real("-.195199E+01"), -1.95199);
  EXPECT_EQ(io_detail::parse_real("+2.5"), 2.5);
  EXPECT_TRUE(std::isnan(*io_detail::parse_real("nan")));
  EXPECT_TRUE(std::isinf(*io_detail::parse_real("-inf")));
  EXPECT_FALSE(io_detail::parse_real("1.5x").has_value());
  EXPECT_FALSE(io_detail::parse_real("abc").has_value());
  EXPECT_EQ(io_detail::parse_integer("+17"), 17);
  EXPECT_FALSE(io_detail::parse_integer("8.0").has_value());
  EXPECT_FALSE(io_detail::parse_integer("99999999999999999999").has_value());
}

TEST(TextScanner, SkipsByteOrderMark) {
  const std::string text =
      "\xEF\xBB\xBF"
      "3 2 0 0\n";
  io_detail::TextScanner in(text, "t", ReadLimits{});
  ASSERT_TRUE(in.next());
  EXPECT_EQ(in.field(0), "3");
}

// ---------------------------------------------------------------------------
// Triangle .poly / .node.

struct Expected2 {
  const char* file;
  std::size_t points, segments, holes, regions;
};

TEST(TriangleReader, LoadsEveryFileWithItsCountsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const Expected2 files[] = {
      {"A.poly", 29, 29, 1, 0},
      {"box.poly", 8, 5, 1, 0},
      {"face.poly", 26, 22, 3, 0},
      {"la.poly", 141, 148, 0, 6},
      {"double_hex.poly", 96, 96, 2, 0},
      {"double_hex3.poly", 16, 16, 2, 0},
      {"square_circle_hole.poly", 826, 135, 1, 0},
      {"fish-and-rectangle.poly", 31, 44, 3, 0},
      {"spiral.node", 15, 0, 0, 0},
  };
  std::size_t seen = 0;
  for (const Expected2& e : files) {
    SCOPED_TRACE(e.file);
    auto plc = read_plc2(data_2d(e.file));
    ASSERT_TRUE(plc.ok()) << format_error(plc.error());
    EXPECT_EQ(plc->points.size(), e.points);
    EXPECT_EQ(plc->point_lines.size(), e.points);
    EXPECT_EQ(plc->segments.size(), e.segments);
    EXPECT_EQ(plc->holes.size(), e.holes);
    EXPECT_EQ(plc->regions.size(), e.regions);
    EXPECT_EQ(plc->first_id, 1);
    EXPECT_EQ(plc->source, data_2d(e.file));
    ++seen;
  }
  // Every 2D data file is in the table above.
  std::size_t on_disk = 0;
  for (const auto& entry : fs::directory_iterator(delfs_test::data_dir() + "/2d")) {
    on_disk += entry.is_regular_file();
  }
  EXPECT_EQ(seen, on_disk);
}

TEST(TriangleReader, ReadsAttributesAndLinesOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_triangle_poly(data_2d("A.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->point_attributes.size(), 29u);
  ASSERT_EQ(plc->point_attributes[0].size(), 1u);
  EXPECT_DOUBLE_EQ(plc->point_attributes[0][0], -0.57);
  EXPECT_DOUBLE_EQ(plc->points[0].x, 0.2);
  EXPECT_DOUBLE_EQ(plc->points[0].y, -0.7764);
  EXPECT_TRUE(plc->point_markers.empty());
  EXPECT_EQ(plc->point_lines[0], 2u);
  EXPECT_EQ(plc->segment_section_line, 31u);
  EXPECT_EQ(plc->segments[0].line, 32u);
  EXPECT_EQ(plc->segments[0].a.value, 28u);  // "1 29 1" in 1-based ids
  EXPECT_EQ(plc->segments[0].b.value, 0u);
}

TEST(TriangleReader, ReadsBoundaryMarkersOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_triangle_poly(data_2d("box.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->point_markers.size(), 8u);
  EXPECT_EQ(plc->point_markers[3], 33);  // vertex 4
  EXPECT_EQ(plc->point_markers[0], 0);
  EXPECT_EQ(plc->segments[0].marker, 5);
  EXPECT_EQ(plc->segments[3].marker, 10);
  ASSERT_EQ(plc->holes.size(), 1u);
  EXPECT_DOUBLE_EQ(plc->holes[0].x, 1.5);
}

TEST(TriangleReader, ReadsRegionsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_triangle_poly(data_2d("la.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->regions.size(), 6u);
  // "6  5  -10  3": id, x, y, regional attribute; no area limit.
  EXPECT_DOUBLE_EQ(plc->regions[5].p.x, 5);
  EXPECT_DOUBLE_EQ(plc->regions[5].p.y, -10);
  EXPECT_DOUBLE_EQ(plc->regions[5].attribute, 3);
  EXPECT_DOUBLE_EQ(plc->regions[5].max_area, -1);
  EXPECT_DOUBLE_EQ(plc->points[138].x, 41.8893);  // "-.195199E+01" style fields
  EXPECT_DOUBLE_EQ(plc->points[138].y, -1.95199);
}

TEST(TriangleReader, ReadsNodeFileAsPointsOnlyOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_triangle_node(data_2d("spiral.node"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 15u);
  EXPECT_TRUE(plc->segments.empty());
  EXPECT_EQ(plc->segment_section_line, 0u);
  EXPECT_DOUBLE_EQ(plc->points[14].y, 3.49);
}

TEST(TriangleReader, ReadsZeroBasedCrlfTextWithoutFinalNewline) {
  const std::string text =
      "3 2 0 1\r\n0 0 0 4\r\n1 1 0\r\n2 0 1 6\r\n# segments\r\n3 1\r\n0 0 1 2\r\n1 1 2\r\n"
      "2 2 0 3\r\n0";
  auto plc = parse_triangle_poly(text, "mem.poly");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->first_id, 0);
  EXPECT_EQ(plc->points.size(), 3u);
  EXPECT_EQ(plc->point_markers, (std::vector<int>{4, 0, 6}));  // a missing marker is 0
  ASSERT_EQ(plc->segments.size(), 3u);
  EXPECT_EQ(plc->segments[2].a.value, 2u);
  EXPECT_EQ(plc->segments[2].b.value, 0u);
  EXPECT_EQ(plc->segments[2].marker, 3);
  EXPECT_EQ(plc->segments[1].marker, 0);
  EXPECT_EQ(plc->segments[2].line, 9u);
  EXPECT_EQ(plc->segment_section_line, 6u);
}

TEST(TriangleReader, TakesPointsFromNodeBesideWhenPolyDeclaresNone) {
  auto plc = read_plc2(own_data("zero_points.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 4u);
  EXPECT_EQ(plc->first_id, 0);
  EXPECT_EQ(plc->point_markers, (std::vector<int>{1, 1, 2, 2}));
  EXPECT_EQ(plc->point_lines[0], 3u);  // line in the .node
  ASSERT_EQ(plc->segments.size(), 4u);
  EXPECT_EQ(plc->segments[3].b.value, 0u);
  EXPECT_EQ(plc->segments[3].marker, 7);
}

TEST(TriangleReader, KeepsNonFiniteCoordinatesForValidation) {
  auto plc = parse_triangle_node("2 2 0 0\n1 nan 0\n2 0 inf\n", "mem.node");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_TRUE(std::isnan(plc->points[0].x));
  EXPECT_TRUE(std::isinf(plc->points[1].y));
}

TEST(TriangleReader, IgnoresFieldsAfterTheLastUsedOne) {
  auto plc = parse_triangle_poly("2 2 0 0\n1 0 0 9 9\n2 1 0\n1 0\n1 1 2 5\n0\n", "mem.poly");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->segments[0].marker, 0);  // the segment header declares no markers
}

// ---------------------------------------------------------------------------
// TetGen .poly / .smesh.

struct Expected3 {
  const char* file;
  std::size_t points, faces, polygons, segments;
  int first_id;
};

TEST(TetGenReader, LoadsEveryFileWithItsCountsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const Expected3 files[] = {
      {"example.poly", 28, 23, 24, 44, 1},     {"bar2.poly", 12, 7, 11, 20, 1},
      {"schoenhardt.poly", 6, 8, 8, 12, 1},    {"L.smesh", 12, 8, 8, 18, 1},
      {"spike-1-10.smesh", 11, 11, 11, 20, 0}, {"wedge-1.smesh", 6, 5, 5, 9, 0},
      {"slit-1.smesh", 14, 13, 13, 25, 0},
  };
  for (const Expected3& e : files) {
    SCOPED_TRACE(e.file);
    auto plc = read_plc3(data_3d(e.file));
    ASSERT_TRUE(plc.ok()) << format_error(plc.error());
    EXPECT_EQ(plc->points.size(), e.points);
    EXPECT_EQ(plc->point_lines.size(), e.points);
    EXPECT_EQ(plc->faces.size(), e.faces);
    EXPECT_EQ(polygon_count(*plc), e.polygons);
    EXPECT_EQ(plc->segments.size(), e.segments);
    EXPECT_EQ(plc->first_id, e.first_id);
  }
}

TEST(TetGenReader, ReadsFacetHolesVolumeHolesAndRegionsWithCrlfOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_tetgen_poly(data_3d("example.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  const Face3& facet3 = plc->faces[2];
  ASSERT_EQ(facet3.polygons.size(), 2u);
  EXPECT_EQ(facet3.marker, 3);
  ASSERT_EQ(facet3.holes.size(), 1u);
  EXPECT_DOUBLE_EQ(facet3.holes[0].x, 1);
  EXPECT_DOUBLE_EQ(facet3.holes[0].z, 2.25);
  EXPECT_EQ(facet3.polygons[1].corners[0].value, 20u);  // node 21
  EXPECT_EQ(facet3.points.size(), 8u);
  EXPECT_EQ(facet3.segments.size(), 8u);
  EXPECT_EQ(plc->faces[1].marker, 9);
  EXPECT_EQ(plc->volume_holes.size(), 2u);
  EXPECT_EQ(plc->regions.size(), 2u);
  EXPECT_EQ(plc->point_lines[0], 2u);
  EXPECT_EQ(plc->faces[0].line, 31u);
  EXPECT_EQ(plc->faces[0].polygons[0].line, 32u);
}

TEST(TetGenReader, KeepsTwoCornerPolygonsAsSegmentsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_tetgen_poly(data_3d("bar2.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->faces[0].marker, -1);
  EXPECT_EQ(plc->faces[1].marker, -2);
  EXPECT_EQ(plc->faces[2].marker, 0);  // facet line "2" has no marker
  const Face3& bottom = plc->faces[2];
  ASSERT_EQ(bottom.polygons.size(), 2u);
  ASSERT_EQ(bottom.polygons[1].corners.size(), 2u);
  EXPECT_EQ(bottom.segments.size(), 7u);  // six hexagon edges and the free segment
  EXPECT_EQ(bottom.points.size(), 6u);
  EXPECT_EQ(plc->regions.size(), 2u);
  EXPECT_DOUBLE_EQ(plc->regions[1].y, 5.0);
}

TEST(TetGenReader, NumbersNodesByPositionOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_tetgen_smesh(data_3d("L.smesh"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_DOUBLE_EQ(plc->points[6].z, 2);  // the second "1  0 0 2" is point 7
  EXPECT_EQ(plc->faces[1].polygons[0].corners.back().value, 11u);
  EXPECT_EQ(plc->faces[0].marker, 0);
}

TEST(TetGenReader, ReadsZeroBasedSmeshWithMarkersOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_tetgen_smesh(data_3d("spike-1-10.smesh"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->faces[0].polygons[0].corners.size(), 10u);
  EXPECT_EQ(plc->faces[0].marker, 1);
  EXPECT_EQ(plc->faces[10].marker, 11);
  EXPECT_EQ(plc->faces[10].polygons[0].corners[0].value, 9u);
}

TEST(TetGenReader, TakesPointsFromNodeBesideWhenPolyDeclaresNone) {
  auto plc = read_plc3(own_data("zero_points3.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 4u);
  EXPECT_EQ(plc->faces.size(), 4u);
  EXPECT_EQ(plc->segments.size(), 6u);
  auto nodes = read_plc3(own_data("zero_points3.node"));
  ASSERT_TRUE(nodes.ok()) << format_error(nodes.error());
  EXPECT_EQ(nodes->points.size(), 4u);
  EXPECT_TRUE(nodes->faces.empty());
}

TEST(TetGenReader, AcceptsMissingHoleAndRegionParts) {
  auto plc = parse_tetgen_smesh("3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n1 0\n3 1 2 3\n", "m.smesh");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->faces.size(), 1u);
  EXPECT_EQ(plc->segments.size(), 3u);
}

// ---------------------------------------------------------------------------
// OFF.

TEST(OffReader, LoadsEveryFileWithItsCountsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  struct Expected {
    const char* file;
    std::size_t points, faces, segments;
  };
  // Segments: 3F/2 for closed triangle meshes; V+F-2+2g in general (Euler).
  const Expected files[] = {
      {"fandisk.off", 6475, 12946, 19419},
      {"joint.off", 221, 446, 669},
      {"anchor.off", 519, 1050, 1575},
      {"casting.off", 5096, 10224, 15336},
      {"cubes.off", 14, 24, 35},
      {"step.off", 10, 16, 24},
      {"mpi.off", 90, 52, 142},
      {"degtri_four.off", 5, 4, 8},
      {"cube.off", 8, 6, 12},
  };
  for (const Expected& e : files) {
    SCOPED_TRACE(e.file);
    auto plc = read_plc3(data_3d(e.file));
    ASSERT_TRUE(plc.ok()) << format_error(plc.error());
    EXPECT_EQ(plc->points.size(), e.points);
    EXPECT_EQ(plc->faces.size(), e.faces);
    EXPECT_EQ(polygon_count(*plc), e.faces);
    EXPECT_EQ(plc->segments.size(), e.segments);
    EXPECT_EQ(plc->first_id, 0);
  }
}

TEST(OffReader, KeepsQuadsAndCountsOnTheHeaderLineOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto cube = read_off(data_3d("cube.off"));
  ASSERT_TRUE(cube.ok()) << format_error(cube.error());
  EXPECT_EQ(cube->faces[0].polygons[0].corners.size(), 4u);

  auto plc =
      parse_off("COFF 3 1 0\n0 0 0 255 0 0\n1 0 0 255 0 0\n0 1 0 1 1 1\n3 0 1 2 9 9 9\n", "m.off");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 3u);
  EXPECT_EQ(plc->faces[0].line, 5u);
  EXPECT_EQ(plc->point_lines[2], 4u);
}

TEST(OffReader, SkipsBlankLineAfterCountsOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_off(data_3d("casting.off"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_GT(plc->point_lines[0], 2u);
}

// ---------------------------------------------------------------------------
// STL.

std::string ascii_stl(const std::vector<std::array<double, 9>>& triangles) {
  std::string text = "solid test\n";
  for (const auto& t : triangles) {
    text += "  facet normal 0 0 1\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      text += "      vertex " + std::to_string(t[3 * k]) + " " + std::to_string(t[3 * k + 1]) +
              " " + std::to_string(t[3 * k + 2]) + "\n";
    }
    text += "    endloop\n  endfacet\n";
  }
  return text + "endsolid test\n";
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}
void put_float(std::string& out, float f) {
  std::uint32_t v = 0;
  std::memcpy(&v, &f, 4);
  put_u32(out, v);
}

std::string binary_stl(const std::string& header, const std::vector<std::array<float, 9>>& tris) {
  std::string out = header;
  out.resize(80, ' ');
  put_u32(out, static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) put_float(out, 0.0f);
    for (float c : t) put_float(out, c);
    out.push_back('\0');
    out.push_back('\0');
  }
  return out;
}

// A tetrahedron as four triangles with their own corner copies.
const std::vector<std::array<double, 9>> kTetra = {{0, 0, 0, 1, 0, 0, 0, 1, 0},
                                                   {0, 0, 0, 1, 0, 0, 0, 0, 1},
                                                   {0, 0, 0, 0, 1, 0, 0, 0, 1},
                                                   {1, 0, 0, 0, 1, 0, 0, 0, 1}};

TEST(StlReader, ReadsAsciiAndWeldsEqualCorners) {
  const std::string path = write_scratch("tetra_ascii.stl", ascii_stl(kTetra));
  auto plc = read_plc3(path);
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 4u);
  EXPECT_EQ(plc->faces.size(), 4u);
  EXPECT_EQ(plc->segments.size(), 6u);
  EXPECT_EQ(plc->first_id, 0);
  EXPECT_EQ(plc->point_lines[0], 4u);  // first "vertex" line
  EXPECT_EQ(plc->faces[1].line, 9u);   // each facet takes 7 lines
}

TEST(StlReader, ReadsBinaryWhoseHeaderStartsWithSolid) {
  std::vector<std::array<float, 9>> tris;
  for (const auto& t : kTetra) {
    std::array<float, 9> f;
    for (int k = 0; k < 9; ++k) f[k] = static_cast<float>(t[k]);
    tris.push_back(f);
  }
  const std::string bytes = binary_stl("solid pretending to be text", tris);
  ASSERT_EQ(bytes.size(), 84u + 50u * 4u);
  const std::string path = write_scratch("tetra_binary.STL", bytes);
  auto plc = read_plc3(path);
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 4u);
  EXPECT_EQ(plc->faces.size(), 4u);
  EXPECT_EQ(plc->segments.size(), 6u);
  EXPECT_EQ(plc->point_lines, (std::vector<std::size_t>{0, 0, 0, 0}));

  auto truncated = parse_stl(bytes.substr(0, bytes.size() - 10), "cut.stl");
  ASSERT_FALSE(truncated.ok());
  expect_error(truncated.error(), PlcError::kTruncated, 0, {"4 triangles", "284 bytes"});
}

TEST(StlReader, WeldsWithinToleranceEarliestFirst) {
  // Corners 1e-4 off the tetrahedron's corners; weld at 1e-3 merges them.
  std::vector<std::array<double, 9>> tris = kTetra;
  tris[3] = {1.0001, 0, 0, 0, 1.0001, 0, 0, 0.0001, 1};
  const std::string text = ascii_stl(tris);
  auto exact = parse_stl(text, "near.stl");
  ASSERT_TRUE(exact.ok()) << format_error(exact.error());
  EXPECT_EQ(exact->points.size(), 7u);

  Read3Options options;
  options.stl_weld_tolerance = 1e-3;
  auto welded = parse_stl(text, "near.stl", options);
  ASSERT_TRUE(welded.ok()) << format_error(welded.error());
  EXPECT_EQ(welded->points.size(), 4u);
  EXPECT_DOUBLE_EQ(welded->points[1].x, 1.0);  // the first occurrence is kept
  EXPECT_EQ(welded->segments.size(), 6u);

  // (0.0015,0,0) is not within 0.001 of (0,0,0) and starts point 6; (0.0008,0,0) is
  // within 0.001 of both, and the earlier point wins.
  const std::vector<std::array<double, 9>> chain = {{0, 0, 0, 1, 0, 0, 0, 1, 0},
                                                    {0.0015, 0, 5, 1, 0, 5, 0, 1, 5},
                                                    {0.0015, 0, 0, 1, 1, 1, 2, 2, 3},
                                                    {0.0008, 0, 0, 7, 7, 7, 8, 8, 9}};
  options.stl_weld_tolerance = 0.001;
  auto chained = parse_stl(ascii_stl(chain), "chain.stl", options);
  ASSERT_TRUE(chained.ok()) << format_error(chained.error());
  EXPECT_EQ(chained->faces[3].polygons[0].corners[0].value, 0u);
  EXPECT_EQ(chained->faces[2].polygons[0].corners[0].value, 6u);
}

TEST(StlReader, ReportsTriangleCollapsedByWelding) {
  std::vector<std::array<double, 9>> tris = kTetra;
  tris[2] = {0, 0, 0, 0.0001, 0, 0, 0, 0, 1};
  Read3Options options;
  options.stl_weld_tolerance = 1e-3;
  auto plc = parse_stl(ascii_stl(tris), "collapse.stl", options);
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kFaceZeroArea, 16, {"triangle 2", "2 distinct corners"});

  std::vector<std::array<float, 9>> binary = {{0, 0, 0, 1, 0, 0, 0, 1, 0},
                                              {0, 0, 0, 0, 0, 0, 1, 1, 1}};
  auto flat = parse_stl(binary_stl("bin", binary), "collapse.stl");
  ASSERT_FALSE(flat.ok());
  expect_error(flat.error(), PlcError::kFaceZeroArea, 0, {"triangle 1"});
}

TEST(StlReader, RejectsMalformedAscii) {
  std::string text = ascii_stl(kTetra);
  text.replace(text.find("outer loop"), 10, "outer lop");
  auto plc = parse_stl(text, "bad.stl");
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kSyntax, 3, {"'loop'", "triangle 0", "'lop'"});

  auto no_end = parse_stl("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "cut.stl");
  ASSERT_FALSE(no_end.ok());
  expect_error(no_end.error(), PlcError::kTruncated, 4, {"triangle 0"});

  auto empty = parse_stl("solid x\nendsolid x\n", "empty.stl");
  ASSERT_FALSE(empty.ok());
  EXPECT_EQ(empty.error().kind, PlcError::kEmptyFile);

  auto neither = parse_stl("hello", "what.stl");
  ASSERT_FALSE(neither.ok());
  EXPECT_EQ(neither.error().kind, PlcError::kUnsupportedFormat);
}

// ---------------------------------------------------------------------------
// Dispatch.

TEST(ReadDispatch, DetectsDimensionOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto two = detect_dimension(data_2d("A.poly"));
  ASSERT_TRUE(two.ok()) << format_error(two.error());
  EXPECT_EQ(*two, InputDimension::k2);
  auto three = detect_dimension(data_3d("example.poly"));
  ASSERT_TRUE(three.ok()) << format_error(three.error());
  EXPECT_EQ(*three, InputDimension::k3);
  EXPECT_EQ(*detect_dimension(data_3d("cube.off")), InputDimension::k3);
  EXPECT_EQ(*detect_dimension(data_3d("L.smesh")), InputDimension::k3);
  EXPECT_EQ(*detect_dimension(data_2d("spiral.node")), InputDimension::k2);

  const std::string odd = write_scratch("four.poly", "3 4 0 0\n");
  auto four = detect_dimension(odd);
  ASSERT_FALSE(four.ok());
  expect_error(four.error(), PlcError::kBadDimension, 1, {"dimension 4"});
}

TEST(ReadDispatch, ChoosesReaderByExtensionIgnoringCaseOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const std::string path = write_scratch("BOX.POLY", slurp(data_2d("box.poly")));
  auto plc = read_plc2(path);
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 8u);
  const std::string off = write_scratch("CUBE.Off", slurp(data_3d("cube.off")));
  auto cube = read_plc3(off);
  ASSERT_TRUE(cube.ok()) << format_error(cube.error());
  EXPECT_EQ(cube->faces.size(), 6u);
}

// ---------------------------------------------------------------------------
// One test per reader error kind.

TEST(ReaderErrors, Syntax) {
  auto plc = parse_triangle_node("3 2 0 0\n1 0 0\n2 1 0\n3 abc 1\n", "s.node");
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kSyntax, 4,
               {"expected a number for the x coordinate of point 3", "'abc'"});
  EXPECT_EQ(plc.error().file, "s.node");

  auto huge = parse_triangle_node("1 2 0 0\n1 1e999 0\n", "h.node");
  ASSERT_FALSE(huge.ok());
  expect_error(huge.error(), PlcError::kSyntax, 2,
               {"the x coordinate of point 1", "'1e999'", "out of range"});

  auto one_field = parse_triangle_poly("2 2 0 0\n1 0 0\n2 1 0\n1 0\n1 2\n0\n", "e.poly");
  ASSERT_FALSE(one_field.ok());
  expect_error(one_field.error(), PlcError::kSyntax, 5, {"segment 1 has 1 endpoint, expected 2"});

  auto short_point = parse_tetgen_smesh("2 3 0 0\n1 0 0 0\n2 1 0\n", "s.smesh");
  ASSERT_FALSE(short_point.ok());
  expect_error(short_point.error(), PlcError::kSyntax, 3,
               {"point 2 has 2 coordinates, expected 3"});

  auto gap = parse_triangle_node("3 2 0 0\n1 0 0\n2 1 0\n4 0 1\n", "gap.node");
  ASSERT_FALSE(gap.ok());
  expect_error(gap.error(), PlcError::kSyntax, 4, {"after point 2", "numbered 4"});

  auto first = parse_triangle_node("1 2 0 0\n5 0 0\n", "first.node");
  ASSERT_FALSE(first.ok());
  expect_error(first.error(), PlcError::kSyntax, 2, {"numbered 5", "0 or 1"});

  auto corners =
      parse_tetgen_smesh("3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n1 0\n4 1 2 3\n", "c.smesh");
  ASSERT_FALSE(corners.ok());
  expect_error(corners.error(), PlcError::kSyntax, 6, {"facet 1", "declares 4 corners", "3"});
}

TEST(ReaderErrors, TruncatedOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const std::string a = slurp(data_2d("A.poly"));
  std::size_t cut = 0;
  for (int line = 0; line < 6; ++line) cut = a.find('\n', cut) + 1;
  auto plc = parse_triangle_poly(a.substr(0, cut), "cut.poly");
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kTruncated, 6,
               {"file ends after 5 of 29 points declared on line 1"});

  auto no_segments = parse_triangle_poly("1 2 0 0\n1 0 0\n", "n.poly");
  ASSERT_FALSE(no_segments.ok());
  expect_error(no_segments.error(), PlcError::kTruncated, 2, {"segment section"});

  auto facet = parse_tetgen_poly("3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n1 0\n2\n3 1 2 3\n", "f.poly");
  ASSERT_FALSE(facet.ok());
  expect_error(facet.error(), PlcError::kTruncated, 7, {"1 of 2 polygons of facet 1", "line 6"});
}

TEST(ReaderErrors, BadCount) {
  std::string huge = "1000000000000 2 0 0\n";
  while (huge.size() < 1000) huge += "# padding to make the file about one kilobyte long\n";
  auto plc = parse_triangle_node(huge, "huge.node");
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kBadCount, 1, {"points", "1000000000000"});

  auto negative = parse_off("OFF\n-3 1 0\n", "neg.off");
  ASSERT_FALSE(negative.ok());
  expect_error(negative.error(), PlcError::kBadCount, 2, {"vertices", "-3", "negative"});

  ReadLimits small;
  small.max_records = 2;
  auto over = parse_triangle_node("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n", "over.node", small);
  ASSERT_FALSE(over.ok());
  expect_error(over.error(), PlcError::kBadCount, 1, {"3", "limit of 2"});

  auto overflow = parse_triangle_node("99999999999999999999999 2 0 0\n", "o.node");
  ASSERT_FALSE(overflow.ok());
  expect_error(overflow.error(), PlcError::kBadCount, 1, {"points"});
}

TEST(ReaderErrors, EmptyFile) {
  auto empty = parse_off("", "e.off");
  ASSERT_FALSE(empty.ok());
  expect_error(empty.error(), PlcError::kEmptyFile, 0, {"empty"});
  auto comments = parse_triangle_poly("# nothing\n\n   \n# here\n", "c.poly");
  ASSERT_FALSE(comments.ok());
  expect_error(comments.error(), PlcError::kEmptyFile, 0, {"no records"});
  const std::string path = write_scratch("empty.smesh", "");
  auto smesh = read_plc3(path);
  ASSERT_FALSE(smesh.ok());
  EXPECT_EQ(smesh.error().kind, PlcError::kEmptyFile);
  EXPECT_EQ(smesh.error().file, path);
}

TEST(ReaderErrors, BadDimensionOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  auto plc = read_triangle_poly(data_3d("example.poly"));
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kBadDimension, 1, {"dimension 3", "2D"});
  auto tet = parse_tetgen_poly("3 2 0 0\n", "t.poly");
  ASSERT_FALSE(tet.ok());
  expect_error(tet.error(), PlcError::kBadDimension, 1, {"dimension 2", "3D"});
  const std::string path = write_scratch("nodim.node", "3\n1 0 0\n");
  auto unknown = detect_dimension(path);
  ASSERT_FALSE(unknown.ok());
  expect_error(unknown.error(), PlcError::kBadDimension, 1, {"no dimension"});
}

TEST(ReaderErrors, IndexOutOfRangeOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  std::string a = slurp(data_2d("A.poly"));
  const std::size_t at = a.find("\n4 3 4\n");
  ASSERT_NE(at, std::string::npos);
  a.replace(at, 7, "\n4 3 31\n");
  auto plc = parse_triangle_poly(a, "a.poly");
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kIndexOutOfRange, 35,
               {"segment 4 refers to point 31, but points are numbered 1 to 29"});
  EXPECT_EQ(plc.error().ids, (std::vector<std::int64_t>{4, 31}));

  auto off = parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "o.off");
  ASSERT_FALSE(off.ok());
  expect_error(off.error(), PlcError::kIndexOutOfRange, 6,
               {"face 0 refers to vertex 3, but vertices are numbered 0 to 2"});

  auto tet = parse_tetgen_poly("3 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n1 0\n1\n3 0 1 3\n", "t.poly");
  ASSERT_FALSE(tet.ok());
  expect_error(tet.error(), PlcError::kIndexOutOfRange, 7,
               {"polygon 1 of facet 0 refers to point 3, but points are numbered 0 to 2"});
}

TEST(ReaderErrors, RepeatedId) {
  auto plc = parse_triangle_node("3 2 0 0\n1 0 0\n2 1 0\n2 0 1\n", "r.node");
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kRepeatedId, 4, {"point 2", "line 3"});
}

TEST(ReaderErrors, FaceTooFewCorners) {
  auto off = parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "o.off");
  ASSERT_FALSE(off.ok());
  expect_error(off.error(), PlcError::kFaceTooFewCorners, 6, {"face 0 has 2 corners"});

  auto tet = parse_tetgen_poly(
      "3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n2 0\n1\n3 1 2 3\n2\n3 1 2 3\n0\n", "t.poly");
  ASSERT_FALSE(tet.ok());
  expect_error(tet.error(), PlcError::kFaceTooFewCorners, 10,
               {"polygon 2 of facet 2 has no corners"});

  auto none = parse_tetgen_poly("3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n1 0\n0\n", "n.poly");
  ASSERT_FALSE(none.ok());
  expect_error(none.error(), PlcError::kFaceTooFewCorners, 6, {"facet 1 has no polygons"});
}

TEST(ReaderErrors, UnsupportedFormat) {
  auto obj = read_plc3("model.obj");
  ASSERT_FALSE(obj.ok());
  expect_error(obj.error(), PlcError::kUnsupportedFormat, 0, {"'.obj'"});
  auto two = read_plc2("model.off");
  ASSERT_FALSE(two.ok());
  EXPECT_EQ(two.error().kind, PlcError::kUnsupportedFormat);
  auto ply = parse_off("ply\nformat ascii 1.0\n", "p.off");
  ASSERT_FALSE(ply.ok());
  expect_error(ply.error(), PlcError::kUnsupportedFormat, 1, {"'ply'"});
}

TEST(ReaderErrors, CannotOpen) {
  const std::string missing = (scratch() / "missing.poly").string();
  auto plc = read_plc2(missing);
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kCannotOpen, 0, {"cannot open"});
  EXPECT_EQ(plc.error().file, missing);

  // A .poly declaring no points needs its .node.
  const std::string lonely = write_scratch("lonely.poly", "0 2 0 0\n0 0\n0\n");
  auto orphan = read_triangle_poly(lonely);
  ASSERT_FALSE(orphan.ok());
  expect_error(orphan.error(), PlcError::kCannotOpen, 0, {"lonely.poly declares no points"});
  EXPECT_EQ(orphan.error().file, (scratch() / "lonely.node").string());

  auto dir = read_file(scratch().string());
  ASSERT_FALSE(dir.ok());
  EXPECT_EQ(dir.error().kind, PlcError::kCannotOpen);
}

TEST(ReaderErrors, TrailingData) {
  auto plc = parse_triangle_poly("1 2 0 0\n1 0 0\n0 0\n0\n0\n7 7\n", "t.poly");
  ASSERT_FALSE(plc.ok());
  expect_error(plc.error(), PlcError::kTrailingData, 6, {"region section"});
  auto off = parse_off("OFF\n1 0 0\n0 0 0\n1 1 1\n", "t.off");
  ASSERT_FALSE(off.ok());
  expect_error(off.error(), PlcError::kTrailingData, 4, {"faces"});
}

// ---------------------------------------------------------------------------
// build_topology.

Polygon3 polygon(std::initializer_list<std::uint32_t> corners, std::size_t line) {
  Polygon3 p;
  for (std::uint32_t c : corners) p.corners.push_back(PointId{c});
  p.line = line;
  return p;
}

Plc3 square_pair() {
  // Two triangles sharing the diagonal 0-2 of a unit square.
  Plc3 plc;
  plc.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  Face3 a;
  a.polygons.push_back(polygon({0, 1, 2}, 10));
  Face3 b;
  b.polygons.push_back(polygon({2, 3, 0}, 11));
  plc.faces = {a, b};
  return plc;
}

TEST(BuildTopology, DeduplicatesSharedEdgesInOrderOfFirstAppearance) {
  Plc3 plc = square_pair();
  build_topology(plc);
  ASSERT_EQ(plc.segments.size(), 5u);
  EXPECT_EQ(plc.segments[2].a.value, 2u);  // 2-0, closing the first triangle
  EXPECT_EQ(plc.segments[2].b.value, 0u);
  EXPECT_EQ(plc.segments[2].line, 10u);
  EXPECT_EQ(plc.segments[3].line, 11u);
  std::vector<std::uint32_t> b_segments;
  for (SegmentId s : plc.faces[1].segments) b_segments.push_back(s.value);
  EXPECT_EQ(b_segments, (std::vector<std::uint32_t>{3, 4, 2}));
  std::vector<std::uint32_t> b_points;
  for (PointId p : plc.faces[1].points) b_points.push_back(p.value);
  EXPECT_EQ(b_points, (std::vector<std::uint32_t>{0, 2, 3}));
}

TEST(BuildTopology, TwoCornerPolygonsBecomeSegmentsAndOneCornerOnesPoints) {
  Plc3 plc;
  plc.points = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {1, 1, 0}, {2, 2, 0}, {3, 1, 0}};
  Face3 face;
  face.polygons.push_back(polygon({0, 1, 2, 3}, 1));
  face.polygons.push_back(polygon({4, 5}, 2));
  face.polygons.push_back(polygon({6}, 3));
  face.polygons.push_back(polygon({5, 4}, 4));  // the same free segment again
  plc.faces = {face};
  build_topology(plc);
  ASSERT_EQ(plc.segments.size(), 5u);
  EXPECT_EQ(plc.segments[4].a.value, 4u);
  EXPECT_EQ(plc.segments[4].b.value, 5u);
  EXPECT_EQ(plc.segments[4].line, 2u);
  EXPECT_EQ(plc.faces[0].segments.size(), 5u);
  EXPECT_EQ(plc.faces[0].points.size(), 7u);
}

TEST(BuildTopology, KeepsFreeSegmentsFirstAndIsIdempotent) {
  Plc3 plc = square_pair();
  Segment free_edge;
  free_edge.a = PointId{1};
  free_edge.b = PointId{0};  // reused by the first triangle's edge 0-1
  free_edge.marker = 8;
  free_edge.line = 99;
  plc.segments.push_back(free_edge);
  Face3 degenerate;
  degenerate.polygons.push_back(polygon({3, 3, 1}, 12));
  plc.faces.push_back(degenerate);
  build_topology(plc);
  ASSERT_EQ(plc.segments.size(), 7u);  // 5 edges + 3-3 + 3-1
  EXPECT_EQ(plc.segments[0].marker, 8);
  EXPECT_EQ(plc.segments[0].line, 99u);
  EXPECT_EQ(plc.faces[0].segments[0].value, 0u);
  EXPECT_EQ(plc.segments[5].a, plc.segments[5].b);  // kept for validation to report

  const auto segments = plc.segments.size();
  const auto face_segments = plc.faces[1].segments;
  build_topology(plc);
  EXPECT_EQ(plc.segments.size(), segments);
  EXPECT_EQ(plc.faces[1].segments, face_segments);
}

// ---------------------------------------------------------------------------
// Triangle's and TetGen's reading habits (issue 10): accepted with one warning each,
// refused with `strict`. The CLI side is tests/data/quirks/CATALOGUE.tsv.

std::string quirk(const std::string& name) {
  return std::string(DELFS_SOURCE_DIR) + "/tests/data/quirks/" + name;
}

Read2Options strict2() {
  Read2Options o;
  o.strict = true;
  return o;
}
Read3Options strict3() {
  Read3Options o;
  o.strict = true;
  return o;
}

const char* const kSquareFlag2 =
    "4 2 0 2\n1 0 0 3\n2 1 0 3\n3 1 1 4\n4 0 1 4\n4 2\n1 1 2 5\n2 2 3 5\n3 3 4 6\n4 4 1 6\n0\n";

TEST(ReadingHabits, AnyNonZeroMarkerFlagMeansMarkersPresent) {
  auto plc = parse_triangle_poly(kSquareFlag2, "flag.poly");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->point_markers, (std::vector<int>{3, 3, 4, 4}));
  EXPECT_EQ(plc->segments[2].marker, 6);
  ASSERT_EQ(plc->warnings.size(), 2u);  // the point flag, then the segment flag
  EXPECT_EQ(plc->warnings[0].line, 1u);
  EXPECT_TRUE(contains(plc->warnings[0].message, "the point boundary marker flag is 2"));
  EXPECT_EQ(plc->warnings[1].line, 6u);
  EXPECT_EQ(format_warning(plc->warnings[1], plc->source),
            "flag.poly:6: the segment boundary marker flag is 2, expected 0 or 1; it was read as "
            "1 (markers present), as Triangle and TetGen read any non-zero flag.");
  auto strict = parse_triangle_poly(kSquareFlag2, "flag.poly", {}, {}, strict2());
  ASSERT_FALSE(strict.ok());
  expect_error(strict.error(), PlcError::kSyntax, 1, {"the point boundary marker flag is 2"});
  // TetGen's facet flag alike.
  auto tet = parse_tetgen_poly("4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n1 -1\n1 0 7\n3 1 2 3\n",
                               "flag3.poly");
  ASSERT_TRUE(tet.ok()) << format_error(tet.error());
  EXPECT_EQ(tet->faces[0].marker, 7);
  ASSERT_EQ(tet->warnings.size(), 1u);
  EXPECT_TRUE(contains(tet->warnings[0].message, "the facet boundary marker flag is -1"));
}

TEST(ReadingHabits, ExactDuplicatePointsMergeIntoTheFirstCopy) {
  auto plc = read_plc2(quirk("outline-closed-by-copy.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->points.size(), 6u);
  EXPECT_EQ(plc->point_lines.size(), 6u);
  EXPECT_EQ(plc->point_markers.size(), 6u);
  EXPECT_EQ(plc->segments[5].a.value, 5u);
  EXPECT_EQ(plc->segments[5].b.value, 0u);  // point 7 became point 1
  ASSERT_EQ(plc->warnings.size(), 1u);
  EXPECT_EQ(plc->warnings[0].line, 10u);
  EXPECT_EQ(plc->warnings[0].file, plc->source);
  EXPECT_TRUE(contains(plc->warnings[0].message, "point 7 (line 10) is at the same place as point 1"));
  auto strict = read_plc2(quirk("outline-closed-by-copy.poly"), strict2());
  ASSERT_TRUE(strict.ok());
  EXPECT_EQ(strict->points.size(), 7u);
  EXPECT_TRUE(strict->warnings.empty());
}

TEST(ReadingHabits, MergingIsByExactEqualityOnly) {
  // 0.1 + 0.2 is not 0.3 in binary; -0 is 0; NaN is never merged (validation reports it);
  // a later point moves down one number per merged point before it.
  auto plc = parse_triangle_node(
      "6 2 0 0\n1 0.3 0\n2 0.30000000000000004 0\n3 -0 1\n4 0 1\n5 nan 0\n6 nan 0\n", "eq.node");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->points.size(), 5u);
  EXPECT_EQ(plc->point_lines, (std::vector<std::size_t>{2, 3, 4, 6, 7}));
  ASSERT_EQ(plc->warnings.size(), 1u);
  EXPECT_TRUE(contains(plc->warnings[0].message, "point 4 (line 5) is at the same place as point 3"));
}

TEST(ReadingHabits, ManyMergesAreSummedUpInOneWarning) {
  std::string text = "10 2 0 0\n";
  for (int i = 1; i <= 10; ++i) text += std::to_string(i) + " " + std::to_string(i % 2) + " 0\n";
  auto plc = parse_triangle_node(text, "many.node");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 2u);
  ASSERT_EQ(plc->warnings.size(), 1u);
  EXPECT_EQ(plc->warnings[0].line, 4u);  // point 3, the first later copy
  EXPECT_TRUE(contains(plc->warnings[0].message,
                       "8 points are at the same place as earlier points, so each was merged into "
                       "its first copy: 3 into 1, 4 into 2, 5 into 1, 6 into 2, 7 into 1 and 3 "
                       "more"));
}

TEST(ReadingHabits, OffFaceClosedByACopyLosesTheRepeatedCorner) {
  auto plc = parse_off("OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 0 0\n4 0 1 2 4\n3 0 1 3\n",
                       "copy.off");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 4u);
  EXPECT_EQ(plc->faces[0].polygons[0].corners.size(), 3u);
  EXPECT_EQ(plc->segments.size(), 5u);
  ASSERT_EQ(plc->warnings.size(), 1u);
  EXPECT_TRUE(contains(plc->warnings[0].message, "(1 polygon corner that repeated the corner "
                                                 "before it was dropped)"));
  auto strict = parse_off("OFF\n5 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 0 0\n3 0 1 4\n", "s.off",
                          strict3());
  ASSERT_TRUE(strict.ok());
  EXPECT_EQ(strict->points.size(), 5u);
}

TEST(ReadingHabits, BarePolyZeroTakesItsDimensionFromTheNodeBeside) {
  auto dim = detect_dimension(quirk("node-beside.poly"));
  ASSERT_TRUE(dim.ok()) << format_error(dim.error());
  EXPECT_EQ(*dim, InputDimension::k3);
  auto plc = read_plc3(quirk("node-beside.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->points.size(), 8u);
  EXPECT_EQ(plc->faces.size(), 6u);
  EXPECT_TRUE(plc->warnings.empty());
  // A 2D pair alike, and a .node without a dimension is refused naming both files.
  const std::string poly = write_scratch("bare2.poly", "0\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n");
  write_scratch("bare2.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  auto dim2 = detect_dimension(poly);
  ASSERT_TRUE(dim2.ok()) << format_error(dim2.error());
  EXPECT_EQ(*dim2, InputDimension::k2);
  auto plc2 = read_plc2(poly);
  ASSERT_TRUE(plc2.ok()) << format_error(plc2.error());
  EXPECT_EQ(plc2->segments.size(), 3u);
  const std::string lost = write_scratch("lost.poly", "0\n0 0\n");
  write_scratch("lost.node", "3\n1 0 0\n");
  auto unknown = detect_dimension(lost);
  ASSERT_FALSE(unknown.ok());
  expect_error(unknown.error(), PlcError::kBadDimension, 1, {"lost.poly", "2D (Triangle) or 3D"});
  EXPECT_TRUE(contains(unknown.error().file, "lost.node"));
  const std::string alone = write_scratch("alone.poly", "0\n0 0\n");
  auto missing = detect_dimension(alone);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().kind, PlcError::kCannotOpen);
}

const char* const kWrappedTetrahedron =
    "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n4 0\n"
    "1\n3 1 2\n 3\n1\n3\n1\n2\n4\n1\n3 1 3 4\n1\n3 2 3 4\n";

TEST(ReadingHabits, CornerListsMayRunOverSeveralLines) {
  auto plc = parse_tetgen_poly(kWrappedTetrahedron, "wrap.poly");
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->faces.size(), 4u);
  EXPECT_EQ(plc->faces[0].polygons[0].corners.size(), 3u);
  EXPECT_EQ(plc->faces[0].polygons[0].line, 8u);
  EXPECT_EQ(plc->faces[1].polygons[0].corners[2].value, 3u);
  EXPECT_EQ(plc->faces[2].line, 15u);
  ASSERT_EQ(plc->warnings.size(), 1u);  // one warning for the habit, naming both lists
  EXPECT_EQ(plc->warnings[0].line, 8u);
  EXPECT_EQ(plc->warnings[0].message,
            "2 corner lists run over several lines: polygon 1 of facet 1 (lines 8 to 9), "
            "polygon 1 of facet 2 (lines 11 to 14); each was read as one list, as TetGen reads "
            "corner lists that continue on the next lines.");
  auto one = parse_tetgen_poly("4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n1 0\n1\n3 1\n2 3\n",
                               "one.poly");
  ASSERT_TRUE(one.ok()) << format_error(one.error());
  ASSERT_EQ(one->warnings.size(), 1u);
  EXPECT_TRUE(contains(one->warnings[0].message,
                       "polygon 1 of facet 1 declares 3 corners but lists only 1 on line 8; the "
                       "rest were read from the lines after it, up to line 9"));
  auto strict = parse_tetgen_poly(kWrappedTetrahedron, "wrap.poly", {}, {}, strict3());
  ASSERT_FALSE(strict.ok());
  expect_error(strict.error(), PlcError::kSyntax, 8,
               {"polygon 1 of facet 1 declares 3 corners but lists only 2"});
  // A short list at the end of the file is short; one the file ends inside, truncated.
  auto cut = parse_tetgen_poly("4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n1 0\n1\n3 1 2\n",
                               "cut.poly");
  ASSERT_FALSE(cut.ok());
  expect_error(cut.error(), PlcError::kSyntax, 8, {"polygon 1 of facet 1 declares 3 corners but lists only 2"});
  auto inside = parse_tetgen_poly(
      "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n1 0\n1\n4 1\n2\n", "inside.poly");
  ASSERT_FALSE(inside.ok());
  expect_error(inside.error(), PlcError::kTruncated, 9, {"file ends after 2 of the 4 corners of polygon 1 of facet 1 declared on line 8"});
  // .smesh facets alike; the marker is read after the last corner.
  auto smesh = parse_tetgen_smesh("4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n1 1\n3 1\n2 3 9\n",
                                  "wrap.smesh");
  ASSERT_TRUE(smesh.ok()) << format_error(smesh.error());
  EXPECT_EQ(smesh->faces[0].marker, 9);
}

TEST(ReadingHabits, FacetsOfOnlyShortPolygonsGiveFreeSegmentsAndPoints) {
  auto plc = read_plc3(quirk("free-segment-facet.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->faces.size(), 6u);
  EXPECT_EQ(plc->points.size(), 11u);  // point 11, the free point, stays
  // The free segment comes first (build_topology keeps file segments first) and is on no face.
  EXPECT_EQ(plc->segments[0].a.value, 8u);
  EXPECT_EQ(plc->segments[0].b.value, 9u);
  EXPECT_EQ(plc->segments[0].line, 29u);
  EXPECT_EQ(plc->segments.size(), 13u);
  for (const Face3& face : plc->faces) {
    EXPECT_EQ(std::count(face.segments.begin(), face.segments.end(), SegmentId{0}), 0);
  }
  ASSERT_EQ(plc->warnings.size(), 1u);
  EXPECT_EQ(plc->warnings[0].line, 28u);
  EXPECT_FALSE(contains(plc->warnings[0].message, "renumbered"));  // they were the last facets
  auto strict = read_plc3(quirk("free-segment-facet.poly"), strict3());
  ASSERT_TRUE(strict.ok());
  EXPECT_EQ(strict->faces.size(), 8u);  // validation refuses them, as before
  // In the middle of the list, later facets move down and the warning says so.
  auto smesh = read_plc3(quirk("free-segment-facet.smesh"));
  ASSERT_TRUE(smesh.ok()) << format_error(smesh.error());
  EXPECT_EQ(smesh->faces.size(), 6u);
  EXPECT_EQ(smesh->segments[0].marker, 7);
  ASSERT_EQ(smesh->warnings.size(), 1u);
  EXPECT_TRUE(contains(smesh->warnings[0].message, "later facets are renumbered"));
}

TEST(ReadingHabits, RecordsAfterTheDeclaredRegionsAreIgnored) {
  auto plc = read_plc3(quirk("region-count-short.poly"));
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_EQ(plc->regions.size(), 1u);
  ASSERT_EQ(plc->warnings.size(), 1u);
  EXPECT_EQ(plc->warnings[0].line, 28u);
  auto more = parse_tetgen_poly(
      "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n1 0\n1\n3 1 2 3\n0\n0\n7 7\nx y\n",
      "more.poly");
  ASSERT_TRUE(more.ok()) << format_error(more.error());
  ASSERT_EQ(more->warnings.size(), 1u);
  EXPECT_EQ(more->warnings[0].message,
            "2 records follow the 0 regions declared on line 10 (lines 11 to 12); they were "
            "ignored, as TetGen reads only the regions its count declares.");
  auto strict = read_plc3(quirk("region-count-short.poly"), strict3());
  ASSERT_FALSE(strict.ok());
  expect_error(strict.error(), PlcError::kTrailingData, 28, {"region section"});
}

TEST(ReadingHabits, FormatWarningNamesTheFileAndLine) {
  EXPECT_EQ(format_warning({"it was so.", 3, ""}, "a.poly"), "a.poly:3: it was so.");
  EXPECT_EQ(format_warning({"it was so.", 0, "a.node"}, "a.poly"), "a.node: it was so.");
  EXPECT_EQ(format_warning({"it was so.", 0, ""}, ""), "it was so.");
}

// ---------------------------------------------------------------------------
// A surface (OFF, STL) that does not close a volume: one warning after validation, and
// --strict's refusal of sizing files for it (load.h). The CLI side is the catalogue's
// open-box.off row and cli_test.

/// An ASCII STL of the unit cube, two triangles a square, the top square left out when
/// `open`.
std::string cube_stl(bool open) {
  const int corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                             {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int squares[6][4] = {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5},
                             {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
  std::string text = "solid cube\n";
  auto vertex = [&](int v) {
    text += "vertex " + std::to_string(corners[v][0]) + " " + std::to_string(corners[v][1]) + " " +
            std::to_string(corners[v][2]) + "\n";
  };
  for (int f = 0; f < (open ? 5 : 6); ++f) {
    for (const auto& t : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      text += "facet normal 0 0 0\nouter loop\n";
      for (int k : t) vertex(squares[f][k]);
      text += "endloop\nendfacet\n";
    }
  }
  return text + "endsolid cube\n";
}

TEST(OpenSurfaces, AnOpenOffIsReadWithOneWarningNamingItsFirstOpenEdge) {
  const std::string path = std::string(DELFS_SOURCE_DIR) + "/tests/data/bad/open-box.off";
  Result<Plc3> plc = load_plc3(path);
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->warnings.size(), 1u);
  EXPECT_EQ(format_warning(plc->warnings[0], plc->source),
            path + ": the surface does not close a volume: 4 of its 12 edges lie on one face "
                   "only, the first from (1, 0, 1) to (0, 0, 1); a volume mesher given its sizing "
                   "files (--sizing) meshes the box around it as well, and --strict refuses to "
                   "write them.");
  EXPECT_EQ(open_surface_edges(*plc).size(), 4u);
  const std::optional<Error> e = open_surface_error(*plc);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->kind, PlcError::kOpenSurface);
  EXPECT_EQ(e->file, path);
  EXPECT_EQ(e->line, 0u);
  EXPECT_EQ(e->ids, (std::vector<std::int64_t>{5, 4}));
  EXPECT_TRUE(contains(format_error(*e), "; --strict refuses to write sizing files for a volume "
                                         "mesher of it."));
}

TEST(OpenSurfaces, AnOpenStlWarnsAndAClosedOneMergedOrNotDoesNot) {
  const std::string open = write_scratch("open-cube.stl", cube_stl(true));
  Result<Plc3> plc = load_plc3(open);
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  ASSERT_EQ(plc->warnings.size(), 1u);
  // 10 triangles: 12 cube edges and 5 diagonals; the top's 4 edges are open.
  EXPECT_TRUE(contains(plc->warnings[0].message, "4 of its 17 edges lie on one face only"))
      << plc->warnings[0].message;
  ReadOptions merge;
  merge.merge_coplanar = true;
  Result<Plc3> merged = load_plc3(open, merge);
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  ASSERT_EQ(merged->faces.size(), 5u);
  ASSERT_EQ(merged->warnings.size(), 1u);
  EXPECT_TRUE(contains(merged->warnings[0].message, "4 of its 12 edges lie on one face only"))
      << merged->warnings[0].message;

  const std::string closed = write_scratch("closed-cube.stl", cube_stl(false));
  for (const ReadOptions& options : {ReadOptions{}, merge}) {
    Result<Plc3> cube = load_plc3(closed, options);
    ASSERT_TRUE(cube.ok()) << format_error(cube.error());
    EXPECT_TRUE(cube->warnings.empty()) << cube->warnings[0].message;
    EXPECT_TRUE(open_surface_edges(*cube).empty());
    EXPECT_FALSE(open_surface_error(*cube).has_value());
  }
  Result<Plc3> quads = load_plc3(own_data("quads.off"));
  ASSERT_TRUE(quads.ok()) << format_error(quads.error());
  EXPECT_TRUE(quads->warnings.empty());
}

TEST(OpenSurfaces, ATetgenPlcNeedNotCloseAVolume) {
  // The paper's wheel bounds no volume; a .poly is a PLC, not a surface: no warning.
  Result<Plc3> wheel = load_plc3(std::string(DELFS_SOURCE_DIR) + "/examples/3d/wheel.poly");
  ASSERT_TRUE(wheel.ok()) << format_error(wheel.error());
  EXPECT_TRUE(wheel->warnings.empty());
  EXPECT_TRUE(open_surface_edges(*wheel).empty());
  EXPECT_FALSE(open_surface_error(*wheel).has_value());
}

// ---------------------------------------------------------------------------------------
// --merge-coplanar drops the points it leaves bounding nothing: inside a merged face on no
// segment, or between two collinear segments of a merged face's boundary.

/// The surface of the box [0, size[0]] x [0, size[1]] x [0, size[2]] with each of its six
/// rectangles cut into triangles, oriented outward: kFan, four around the rectangle's centre
/// (which the merge leaves on no segment); kGrid, a grid of rectangles of side `cell`, two
/// triangles each (the merged boundary then passes through the grid's points on the box's
/// edges, each between two collinear segments). Points are numbered in order of first use,
/// so a face's centre comes before later corners.
enum class BoxCut { kFan, kGrid };
struct TriangleSurface {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};
TriangleSurface cut_box(BoxCut cut, std::array<double, 3> size = {1, 1, 1}, double cell = 0.5) {
  double corners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (auto& corner : corners) {
    for (int k = 0; k < 3; ++k) corner[k] *= size[static_cast<std::size_t>(k)];
  }
  const int squares[6][4] = {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5},
                             {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};  // outward
  TriangleSurface out;
  auto id = [&](std::array<double, 3> p) {
    const auto it = std::find(out.points.begin(), out.points.end(), p);
    if (it != out.points.end()) return static_cast<int>(it - out.points.begin());
    out.points.push_back(p);
    return static_cast<int>(out.points.size() - 1);
  };
  // The point at (u, v) in [0, 1]^2 of rectangle f, from its first corner along its sides.
  auto at = [&](int f, double u, double v) {
    const double* o = corners[squares[f][0]];
    const double* a = corners[squares[f][1]];
    const double* b = corners[squares[f][3]];
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k) p[k] = o[k] + u * (a[k] - o[k]) + v * (b[k] - o[k]);
    return id(p);
  };
  // How many cells of the grid along rectangle f's side from its first corner to `to`.
  auto cells = [&](int f, int to) {
    const double* o = corners[squares[f][0]];
    const double* a = corners[squares[f][to]];
    double length = 0;
    for (int k = 0; k < 3; ++k) length += std::abs(a[k] - o[k]);
    return static_cast<int>(std::lround(length / cell));
  };
  for (int f = 0; f < 6; ++f) {
    if (cut == BoxCut::kFan) {
      const double uv[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
      for (int k = 0; k < 4; ++k) {
        out.triangles.push_back({at(f, uv[k][0], uv[k][1]), at(f, uv[k + 1][0], uv[k + 1][1]),
                                 at(f, 0.5, 0.5)});
      }
    } else {
      const int nu = cells(f, 1), nv = cells(f, 3);
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          const double u0 = double(i) / nu, u1 = double(i + 1) / nu;
          const double v0 = double(j) / nv, v1 = double(j + 1) / nv;
          const int p00 = at(f, u0, v0), p10 = at(f, u1, v0), p11 = at(f, u1, v1),
                    p01 = at(f, u0, v1);
          out.triangles.push_back({p00, p10, p11});
          out.triangles.push_back({p00, p11, p01});
        }
      }
    }
  }
  return out;
}

// Shortest text that reads back as the same double ("0", "0.5").
std::string coordinate_text(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string off_text(const TriangleSurface& s) {
  std::string text = "OFF\n" + std::to_string(s.points.size()) + " " +
                     std::to_string(s.triangles.size()) + " 0\n";
  for (const auto& p : s.points) {
    text += coordinate_text(p[0]) + " " + coordinate_text(p[1]) + " " + coordinate_text(p[2]) + "\n";
  }
  for (const auto& t : s.triangles) {
    text += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) +
            "\n";
  }
  return text;
}

std::string stl_text(const TriangleSurface& s) {
  std::string text = "solid box\n";
  for (const auto& t : s.triangles) {
    text += "facet normal 0 0 0\nouter loop\n";
    for (int k : t) {
      const auto& p = s.points[static_cast<std::size_t>(k)];
      text += "vertex " + coordinate_text(p[0]) + " " + coordinate_text(p[1]) + " " + coordinate_text(p[2]) + "\n";
    }
    text += "endloop\nendfacet\n";
  }
  return text + "endsolid box\n";
}

ReadOptions merging() {
  ReadOptions options;
  options.merge_coplanar = true;
  return options;
}

// How many of a point's coordinates are 0.5: 2 for a face's centre, 1 for an edge's
// midpoint, 0 for a corner of the box.
int halves(const Point3& p) { return (p.x == 0.5) + (p.y == 0.5) + (p.z == 0.5); }

/// What --merge-coplanar must make of any cut box: its 8 corners, 12 edges and 6
/// rectangles (one polygon of 4 corners each, nothing inside), valid, with one warning.
void expect_bare_box(const Plc3& merged, std::array<double, 3> size = {1, 1, 1}) {
  EXPECT_EQ(merged.points.size(), 8u);
  for (const Point3& p : merged.points) {
    const double c[3] = {p.x, p.y, p.z};
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_TRUE(c[k] == 0 || c[k] == size[k]) << "(" << p.x << ", " << p.y << ", " << p.z << ")";
    }
  }
  EXPECT_EQ(merged.segments.size(), 12u);
  EXPECT_EQ(merged.faces.size(), 6u);
  for (const Face3& face : merged.faces) {
    ASSERT_EQ(face.polygons.size(), 1u);
    EXPECT_EQ(face.polygons[0].corners.size(), 4u);
    EXPECT_EQ(face.points.size(), 4u);
  }
  EXPECT_EQ(merged.warnings.size(), 1u);  // and no open-surface warning: the box is closed
  EXPECT_FALSE(validate(merged).has_value());
}

TEST(MergeCoplanarPoints, AFannedBoxFromOffDropsItsSixFaceCentres) {
  const TriangleSurface box = cut_box(BoxCut::kFan);
  ASSERT_EQ(box.points.size(), 14u);
  const std::string path = write_scratch("fanned-box.off", off_text(box));
  Result<Plc3> plain = load_plc3(path);
  ASSERT_TRUE(plain.ok()) << format_error(plain.error());
  EXPECT_EQ(plain->points.size(), 14u);
  EXPECT_EQ(plain->faces.size(), 24u);
  EXPECT_EQ(plain->segments.size(), 36u);  // 12 edges, 24 spokes
  EXPECT_TRUE(plain->warnings.empty());

  Result<Plc3> merged = load_plc3(path, merging());
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  expect_bare_box(*merged);
  ASSERT_EQ(merged->warnings.size(), 1u);
  // Point 2 (line 5) is the bottom's centre, first used by the bottom's first triangle.
  EXPECT_EQ(format_warning(merged->warnings[0], merged->source),
            path + ":5: --merge-coplanar dropped 6 points that lay inside merged faces and ended "
                   "no segment, the first point 2 (line 5) at (0.5, 0.5, 0): they were corners of "
                   "the surface's triangles, not features of the part; later points are "
                   "renumbered to close the gaps in messages and outputs.");
  // The corners, renumbered in file order, each with its own line.
  std::vector<std::size_t> lines;
  for (std::size_t i = 0; i < plain->points.size(); ++i) {
    if (halves(plain->points[i]) == 0) lines.push_back(plain->point_lines[i]);
  }
  EXPECT_EQ(merged->point_lines, lines);
  std::size_t k = 0;
  for (std::size_t i = 0; i < plain->points.size(); ++i) {
    if (halves(plain->points[i]) != 0) continue;
    EXPECT_EQ(merged->points[k].x, plain->points[i].x);
    EXPECT_EQ(merged->points[k].y, plain->points[i].y);
    EXPECT_EQ(merged->points[k].z, plain->points[i].z);
    ++k;
  }
}

TEST(MergeCoplanarPoints, AGridBoxDropsItsFaceCentresAndEdgeMidpoints) {
  // 8 corners, 12 edge midpoints (each between two collinear segments of the merged
  // boundary, ending no other) and 6 face centres (on no segment once merged).
  const std::string path = write_scratch("grid-box.off", off_text(cut_box(BoxCut::kGrid)));
  Result<Plc3> plain = load_plc3(path);
  ASSERT_TRUE(plain.ok()) << format_error(plain.error());
  EXPECT_EQ(plain->points.size(), 26u);
  EXPECT_EQ(plain->faces.size(), 48u);
  Result<Plc3> merged = load_plc3(path, merging());
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  expect_bare_box(*merged);
  ASSERT_EQ(merged->warnings.size(), 1u);
  EXPECT_TRUE(contains(merged->warnings[0].message,
                       "--merge-coplanar dropped 6 points that lay inside merged faces and ended "
                       "no segment, the first point "))
      << merged->warnings[0].message;
  EXPECT_TRUE(contains(merged->warnings[0].message,
                       ", and 12 points that lay between two collinear segments on a merged "
                       "face's boundary and ended no other, joining each two into one segment, "
                       "the first point 1 (line 4) at (0, 0.5, 0): they were corners of the "
                       "surface's triangles, not features of the part; later points are "
                       "renumbered to close the gaps in messages and outputs."))
      << merged->warnings[0].message;
}

// The 128 x 32 x 16 box of issue 20 as an STL cut into 8 x 8 squares: merged, the cut's
// points stayed, lfs was 8 at each of them and 4 halfway between two, and the thin spots
// were pairs of them. Now the box has its 8 corners and 12 edges only: lfs is 16 at every
// point and 8 at the least, halfway up a 16-long edge (its two ends, or the top and the
// bottom), and so is every thin spot's.
TEST(MergeCoplanarPoints, AGriddedBoxStlIsThinOnlyWhereTheBoxIs) {
  const TriangleSurface box = cut_box(BoxCut::kGrid, {128, 32, 16}, 8);
  ASSERT_EQ(box.points.size(), 210u);
  ASSERT_EQ(box.triangles.size(), 416u);
  const std::string path = write_scratch("gridded-box.stl", stl_text(box));
  Result<Plc3> merged = load_plc3(path, merging());
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  expect_bare_box(*merged, {128, 32, 16});
  ASSERT_EQ(merged->warnings.size(), 1u);
  // 15 x 3 inside each 128 x 32 face, 15 inside each 128 x 16, 3 inside each 32 x 16; 15 on
  // each long edge, 3 on each 32-long one, 1 on each 16-long one.
  EXPECT_TRUE(contains(merged->warnings[0].message,
                       "--merge-coplanar dropped 126 points that lay inside merged faces and "
                       "ended no segment, the first point "))
      << merged->warnings[0].message;
  EXPECT_TRUE(contains(merged->warnings[0].message, ", and 76 points that lay between two "))
      << merged->warnings[0].message;

  const Oracle oracle(*merged);
  for (std::uint32_t p = 0; p < 8; ++p) {
    EXPECT_NEAR(oracle.lfs_at_point(PointId{p}).value, 16, 1e-9) << "point " << p;
  }
  double least = std::numeric_limits<double>::infinity();
  for (const Segment& s : merged->segments) {
    least = std::min(least, oracle.lfs(merged->points[s.a.value], merged->points[s.b.value]).value);
  }
  EXPECT_NEAR(least, 8, 1e-9);

  const Result<Estimate3dResult> r = estimate_3d(*merged);
  ASSERT_TRUE(r.ok()) << format_error(r.error());
  const std::vector<ThinSpot> spots = find_thin_spots_3d(*merged, thin_items_3d(*r), 5);
  ASSERT_FALSE(spots.empty());
  for (const ThinSpot& spot : spots) {
    EXPECT_GE(spot.reason.value, 8 - 1e-9) << thin_spot_sentence(spot, 3, 0);
  }
}

TEST(MergeCoplanarPoints, APointThatANonCoplanarFaceStillUsesIsKept) {
  // A square fanned around its centre 4, and a fin standing on 4 (a triangle in the plane
  // x = 0.5 that meets the square at 4 only): 4 ends the fin's two edges.
  const std::string path = write_scratch("fin.off",
                                         "OFF\n7 5 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 0\n"
                                         "0.5 0.25 1\n0.5 0.75 1\n"
                                         "3 0 1 4\n3 1 2 4\n3 2 3 4\n3 3 0 4\n3 4 5 6\n");
  Result<Plc3> merged = load_plc3(path, merging());
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  EXPECT_EQ(merged->points.size(), 7u);
  ASSERT_EQ(merged->faces.size(), 2u);
  EXPECT_EQ(merged->segments.size(), 7u);  // the square's 4 sides and the fin's 3
  EXPECT_EQ(merged->faces[0].points.size(), 5u);  // the centre stays, a 1-corner polygon
  for (const InputWarning& w : merged->warnings) {
    EXPECT_FALSE(contains(w.message, "--merge-coplanar")) << w.message;  // only open-surface
  }
}

TEST(MergeCoplanarPoints, AFannedBoxFromStlDropsItsFaceCentresToo) {
  const std::string path = write_scratch("fanned-box.stl", stl_text(cut_box(BoxCut::kFan)));
  Result<Plc3> merged = load_plc3(path, merging());
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  expect_bare_box(*merged);
  ASSERT_EQ(merged->warnings.size(), 1u);
  EXPECT_TRUE(contains(merged->warnings[0].message,
                       "--merge-coplanar dropped 6 points that lay inside merged faces and "
                       "ended no segment, the first point 2 ("))
      << merged->warnings[0].message;
}

TEST(MergeCoplanarPoints, StrictDropsThemWithTheSameWarning) {
  // --merge-coplanar asks for the merge, drop included; --strict refuses only the readers'
  // habits (docs/formats.md, "What delfs accepts that Triangle and TetGen accept").
  const std::string path = write_scratch("fanned-box-strict.off", off_text(cut_box(BoxCut::kFan)));
  ReadOptions strict = merging();
  strict.strict = true;
  Result<Plc3> merged = load_plc3(path, strict);
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  EXPECT_EQ(merged->points.size(), 8u);
  ASSERT_EQ(merged->warnings.size(), 1u);
  EXPECT_TRUE(contains(merged->warnings[0].message, "dropped 6 points that lay inside merged"));
}

}  // namespace
}  // namespace delfs
