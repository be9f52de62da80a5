// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D writers: TetGen-style .node/.edge/.face text, NAME.lfs.json and the SVG pictures,
// on a small hand-made result (so every line is known) and on a real Algorithm 4 run. And
// the streaming writers (output_stream.h): every one writes its string form's bytes, the
// streamed NAME.lfs.json is nlohmann's dump of itself, the binary NAME.vtu holds the ASCII
// one's arrays bit for bit.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/load.h"
#include "delfs/output_stream.h"
#include "delfs/plc.h"
#include "delfs/sizing.h"
#include "delfs/write.h"
#include "io/json_stream.h"
#include "io/text_stream.h"
#include "random_plc.h"
#include "random_plc_3d.h"

namespace delfs {
namespace {

// The hand-made input: a unit square at z = 0 (face 0: points 0-3, segments 0-3) and a
// triangle at z = 1 (face 1: points 4-6, segments 4-6).
Plc3 two_face_plc(int first_id) {
  Plc3 plc;
  plc.first_id = first_id;
  plc.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  Face3 square;
  square.polygons.push_back({{PointId{0}, PointId{1}, PointId{2}, PointId{3}}, 0});
  Face3 triangle;
  triangle.polygons.push_back({{PointId{4}, PointId{5}, PointId{6}}, 0});
  plc.faces = {square, triangle};
  build_topology(plc);
  return plc;
}

Subsegment3 sub(std::uint32_t a, std::uint32_t b, std::uint32_t segment) {
  return {a, b, SegmentId{segment}};
}
FaceTriangle tri(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t face) {
  return {{a, b, c}, FaceId{face}};
}

// A result as Algorithm 4 could leave it: Step 1a split segment 0 at 7 = (0.5, 0, 0) and
// 8 = (0.1, 0, 0); Step 2b put 9 = (0.5, 0.5, 0) inside the square. The triangle face is
// never refined.
Estimate3dResult two_face_result() {
  Estimate3dResult r;
  r.step2a = Step2aSplit::kHalves;
  const Plc3 plc = two_face_plc(0);
  for (std::uint32_t i = 0; i < plc.points.size(); ++i) {
    r.vertices.push_back({plc.points[i], VertexKind3::kInputPoint, i});
  }
  r.vertices.push_back({{0.5, 0, 0}, VertexKind3::kSegmentInterior, 0});
  r.vertices.push_back({{0.1, 0, 0}, VertexKind3::kSegmentInterior, 0});
  r.vertices.push_back({{0.5, 0.5, 0}, VertexKind3::kFaceInterior, 0});
  r.input_points = 7;
  const std::vector<Subsegment3> others = {sub(1, 2, 1), sub(2, 3, 2), sub(3, 0, 3),
                                           sub(4, 5, 4), sub(5, 6, 5), sub(6, 4, 6)};
  StepSnapshot step0;
  step0.step = "0";
  step0.vertices = 7;
  step0.seconds = 0.5;
  step0.subsegments = {sub(0, 1, 0)};
  step0.subsegments.insert(step0.subsegments.end(), others.begin(), others.end());
  step0.face_triangles = {tri(0, 1, 2, 0), tri(0, 2, 3, 0), tri(4, 5, 6, 1)};
  StepSnapshot step1a;
  step1a.step = "1a";
  step1a.vertices = 9;
  step1a.inserted = 2;
  step1a.subsegments = {sub(0, 8, 0), sub(8, 7, 0), sub(7, 1, 0)};
  step1a.subsegments.insert(step1a.subsegments.end(), others.begin(), others.end());
  step1a.face_triangles = {tri(0, 8, 3, 0), tri(8, 7, 3, 0), tri(7, 1, 2, 0), tri(7, 2, 3, 0),
                           tri(4, 5, 6, 1)};
  StepSnapshot step2b;
  step2b.step = "2b";
  step2b.vertices = 10;
  step2b.inserted = 1;
  step2b.subsegments = step1a.subsegments;
  step2b.face_triangles = {tri(0, 8, 9, 0), tri(8, 7, 9, 0), tri(7, 1, 9, 0), tri(1, 2, 9, 0),
                           tri(2, 3, 9, 0), tri(3, 0, 9, 0), tri(4, 5, 6, 1)};
  r.subsegments = step2b.subsegments;
  r.face_triangles = step2b.face_triangles;
  r.steps = {step0, step1a, step2b};
  r.nearest_distance = {0.1, 0.5, std::sqrt(0.5), std::sqrt(0.5), 1, 1, 1};
  return r;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Number of line pieces ("M" commands) in the first path after `marker`.
std::size_t lines_in_path_after(const std::string& svg, const std::string& marker) {
  const std::size_t group = svg.find(marker);
  if (group == std::string::npos) return 0;
  const std::size_t begin = svg.find("d=\"", group);
  const std::size_t end = svg.find('"', begin + 3);
  return count_of(svg.substr(begin + 3, end - begin - 3), "M");
}

struct Dot {
  double x, y;
  std::string fill;
};
std::vector<Dot> dots_of(const std::string& svg) {
  std::vector<Dot> dots;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos;
       at = svg.find("<circle", at + 1)) {
    const std::string element = svg.substr(at, svg.find("/>", at) - at);
    auto attribute = [&](const std::string& name) {
      const std::size_t begin = element.find(" " + name + "=\"") + name.size() + 3;
      return element.substr(begin, element.find('"', begin) - begin);
    };
    dots.push_back({std::stod(attribute("cx")), std::stod(attribute("cy")), attribute("fill")});
  }
  return dots;
}

std::size_t dots_filled(const std::string& svg, const std::string& fill) {
  std::size_t n = 0;
  for (const Dot& d : dots_of(svg)) n += d.fill == fill;
  return n;
}

void expect_svg_document(const std::string& svg) {
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_TRUE(svg.ends_with("</svg>\n"));
  EXPECT_EQ(count_of(svg, "<svg"), 1u);
  EXPECT_EQ(count_of(svg, "<g"), count_of(svg, "</g>"));
}

TEST(Write3d, TopologyOfTheHandMadeInput) {
  // The expectations below rely on segment 0 being (0, 1) and on the faces' segment lists.
  const Plc3 plc = two_face_plc(0);
  ASSERT_EQ(plc.segments.size(), 7u);
  EXPECT_EQ(plc.segments[0].a.value, 0u);
  EXPECT_EQ(plc.segments[0].b.value, 1u);
  EXPECT_EQ(plc.faces[0].segments.size(), 4u);
  EXPECT_EQ(plc.faces[1].segments.size(), 3u);
}

TEST(Write3d, NodeFileNumbersFromTheInputsBase) {
  const Estimate3dResult r = two_face_result();
  const auto zero = lines_of(node_file_3d(two_face_plc(0), r));
  ASSERT_EQ(zero.size(), 12u);
  EXPECT_EQ(zero[0], "# delfs: 10 vertices, input points first (7), then inserted");
  EXPECT_EQ(zero[1], "10 3 0 1");
  EXPECT_EQ(zero[2], "0 0 0 0 0");
  EXPECT_EQ(zero[8], "6 0 1 1 0");
  EXPECT_EQ(zero[9], "7 0.5 0 0 1");
  EXPECT_EQ(zero[10], "8 0.10000000000000001 0 0 1");  // 17 significant digits
  EXPECT_EQ(zero[11], "9 0.5 0.5 0 2");
  const auto one = lines_of(node_file_3d(two_face_plc(1), r));
  ASSERT_EQ(one.size(), 12u);
  EXPECT_EQ(one[2], "1 0 0 0 0");
  EXPECT_EQ(one[11], "10 0.5 0.5 0 2");
}

TEST(Write3d, NodeFileOfAStepHoldsTheVerticesThatExisted) {
  const Plc3 plc = two_face_plc(0);
  const Estimate3dResult r = two_face_result();
  const auto after_1a = lines_of(node_file_3d(plc, r, r.steps[1].vertices));
  ASSERT_EQ(after_1a.size(), 11u);
  EXPECT_EQ(after_1a[0], "# delfs: 9 vertices, input points first (7), then inserted");
  EXPECT_EQ(after_1a[1], "9 3 0 1");
  EXPECT_EQ(after_1a.back(), "8 0.10000000000000001 0 0 1");
  const auto after_0 = lines_of(node_file_3d(plc, r, r.steps[0].vertices));
  EXPECT_EQ(after_0.size(), 9u);
  EXPECT_EQ(after_0[1], "7 3 0 1");
}

TEST(Write3d, EdgeFileMarksTheInputSegment) {
  const Estimate3dResult r = two_face_result();
  const auto zero = lines_of(edge_file_3d(two_face_plc(0), r.subsegments));
  ASSERT_EQ(zero.size(), 10u);
  EXPECT_EQ(zero[0], "9 1");
  EXPECT_EQ(zero[1], "0 0 8 0");
  EXPECT_EQ(zero[2], "1 8 7 0");
  EXPECT_EQ(zero[9], "8 6 4 6");
  const auto one = lines_of(edge_file_3d(two_face_plc(1), r.subsegments));
  ASSERT_EQ(one.size(), 10u);
  EXPECT_EQ(one[1], "1 1 9 1");
  EXPECT_EQ(one[9], "9 7 5 7");
  const auto step0 = lines_of(edge_file_3d(two_face_plc(0), r.steps[0].subsegments));
  ASSERT_EQ(step0.size(), 8u);
  EXPECT_EQ(step0[0], "7 1");
  EXPECT_EQ(step0[1], "0 0 1 0");
}

TEST(Write3d, FaceFileMarksTheInputFace) {
  const Estimate3dResult r = two_face_result();
  const auto zero = lines_of(face_file_3d(two_face_plc(0), r.face_triangles));
  ASSERT_EQ(zero.size(), 8u);
  EXPECT_EQ(zero[0], "7 1");
  EXPECT_EQ(zero[1], "0 0 8 9 0");
  EXPECT_EQ(zero[7], "6 4 5 6 1");
  const auto one = lines_of(face_file_3d(two_face_plc(1), r.face_triangles));
  ASSERT_EQ(one.size(), 8u);
  EXPECT_EQ(one[1], "1 1 9 10 1");
  EXPECT_EQ(one[7], "7 5 6 7 2");
  EXPECT_EQ(face_file_3d(two_face_plc(0), {}), "0 1\n");
}

TEST(Write3d, JsonHasTheDocumentedKeysInOrder) {
  RunInfo info;
  info.input = "two.poly";
  info.command_line = "--step2a halves";
  info.seconds_read = 0.25;
  const std::string text = lfs_json_3d(two_face_plc(1), two_face_result(), info);
  const auto j = nlohmann::json::parse(text);
  const auto in_order = nlohmann::ordered_json::parse(text);
  std::vector<std::string> keys;
  for (const auto& item : in_order.items()) keys.push_back(item.key());
  const std::vector<std::string> expected = {
      "delfs",  "input",  "dimension", "algorithm", "status", "partial", "options", "read",
      "warnings", "estimate", "bounds", "planarity", "first_id", "counts", "seconds", "step2a",
      "steps", "points", "subsegments"};
  EXPECT_EQ(keys, expected);
  // Exactly planar faces: nothing off its plane (docs/formats.md, "Faces that are planar up to
  // rounding").
  EXPECT_EQ(j["planarity"]["tolerance"], 1e-8);
  EXPECT_EQ(j["planarity"]["faces_off_plane"], 0);
  EXPECT_EQ(j["planarity"]["worst_relative_deviation"], 0.0);
  EXPECT_TRUE(j["planarity"]["face"].is_null());
  EXPECT_EQ(j["input"], "two.poly");
  EXPECT_EQ(j["dimension"], 3);
  EXPECT_EQ(j["algorithm"], "4");
  EXPECT_EQ(j["partial"], false);
  EXPECT_EQ(j["options"], "--step2a halves");
  EXPECT_EQ(j["read"]["merge_coplanar"], false);
  EXPECT_EQ(j["read"]["weld_tolerance"], 0.0);
  EXPECT_EQ(j["first_id"], 1);
  EXPECT_EQ(j["step2a"], "halves");
  EXPECT_EQ(j["bounds"]["lower"], "min(fs_1(s)/16, lfs(s)/4) <= |s|");
  EXPECT_EQ(j["bounds"]["upper"], "|s| <= min(sqrt(2) fs_1(s), 5/3 lfs(s))");
  EXPECT_DOUBLE_EQ(j["seconds"]["read"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(j["seconds"]["refine"].get<double>(), 0.5);
  const auto& counts = j["counts"];
  EXPECT_EQ(counts["input_points"], 7);
  EXPECT_EQ(counts["input_segments"], 7);
  EXPECT_EQ(counts["input_faces"], 2);
  EXPECT_EQ(counts["vertices"], 10);
  EXPECT_EQ(counts["inserted"], 3);
  EXPECT_EQ(counts["subsegments"], 9);
  EXPECT_EQ(counts["face_triangles"], 7);
  EXPECT_EQ(counts["unsafe_triangles"], 0);
}

TEST(Write3d, JsonStepsAndPoints) {
  const auto j = nlohmann::json::parse(lfs_json_3d(two_face_plc(0), two_face_result(), {}));
  ASSERT_EQ(j["steps"].size(), 3u);
  EXPECT_EQ(j["steps"][0]["step"], "0");
  EXPECT_EQ(j["steps"][0]["vertices"], 7);
  EXPECT_DOUBLE_EQ(j["steps"][0]["seconds"].get<double>(), 0.5);
  EXPECT_EQ(j["steps"][1]["step"], "1a");
  EXPECT_EQ(j["steps"][1]["vertices"], 9);
  EXPECT_EQ(j["steps"][1]["inserted"], 2);
  EXPECT_EQ(j["steps"][2]["step"], "2b");
  EXPECT_EQ(j["steps"][2]["vertices"], 10);
  ASSERT_EQ(j["points"].size(), 7u);
  EXPECT_EQ(j["points"][0]["id"], 0);
  EXPECT_DOUBLE_EQ(j["points"][0]["estimate"].get<double>(), 0.1);
  EXPECT_EQ(j["points"][6]["id"], 6);
  EXPECT_DOUBLE_EQ(j["points"][6]["z"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["points"][2]["estimate"].get<double>(), std::sqrt(0.5));
}

TEST(Write3d, JsonSubsegmentsHaveLengthsAndEndFlags) {
  const auto j = nlohmann::json::parse(lfs_json_3d(two_face_plc(1), two_face_result(), {}));
  const auto& subs = j["subsegments"];
  ASSERT_EQ(subs.size(), 9u);
  // (0, 8), (8, 7), (7, 1) on segment 0: only the middle one has no input point as an end.
  EXPECT_EQ(subs[0]["segment"], 1);
  EXPECT_EQ(subs[0]["a"], 1);
  EXPECT_EQ(subs[0]["b"], 9);
  EXPECT_EQ(subs[0]["end_segment"], true);
  EXPECT_EQ(subs[1]["end_segment"], false);
  EXPECT_EQ(subs[2]["end_segment"], true);
  for (std::size_t i = 3; i < subs.size(); ++i) EXPECT_EQ(subs[i]["end_segment"], true) << i;
  EXPECT_DOUBLE_EQ(subs[0]["length"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(subs[1]["length"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(subs[2]["length"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(subs[8]["length"].get<double>(), 1.0);
  EXPECT_EQ(subs[8]["segment"], 7);
}

TEST(Write3d, JsonOfAPartialRunSaysWhereItStopped) {
  Estimate3dResult r = two_face_result();
  r.status = RunStatus::kVertexBudget;
  r.stop_message = "vertex budget of 10 reached in Step 2b";
  r.stopped_in_step = "2b";
  const auto j = nlohmann::json::parse(lfs_json_3d(two_face_plc(0), r, {}));
  EXPECT_EQ(j["partial"], true);
  EXPECT_EQ(j["status"], run_status_name(RunStatus::kVertexBudget));
  EXPECT_EQ(j["stop_message"], "vertex budget of 10 reached in Step 2b");
  EXPECT_EQ(j["stopped_in_step"], "2b");
  const auto complete = nlohmann::json::parse(lfs_json_3d(two_face_plc(0), two_face_result(), {}));
  EXPECT_FALSE(complete.contains("stop_message"));
  EXPECT_FALSE(complete.contains("stopped_in_step"));
}

TEST(Svg3d, FacePictureShowsTheVerticesOfEachStep) {
  const Plc3 plc = two_face_plc(0);
  const Estimate3dResult r = two_face_result();
  const std::size_t expected_white[] = {0, 2, 3};
  for (std::size_t s = 0; s < r.steps.size(); ++s) {
    const std::string svg = svg_face_3d(plc, r, r.steps[s], FaceId{0});
    expect_svg_document(svg);
    const auto dots = dots_of(svg);
    std::size_t white = 0;
    for (const Dot& d : dots) white += d.fill == "white";
    EXPECT_EQ(dots.size() - white, 4u) << r.steps[s].step;
    EXPECT_EQ(white, expected_white[s]) << r.steps[s].step;
    EXPECT_NE(svg.find(fmt::format("face 0, after step {}: {} vertices", r.steps[s].step,
                                   dots.size())),
              std::string::npos);
  }
  const std::string triangle = svg_face_3d(plc, r, r.steps[2], FaceId{1});
  EXPECT_EQ(dots_filled(triangle, "black"), 3u);
  EXPECT_EQ(dots_filled(triangle, "white"), 0u);
  EXPECT_NE(svg_face_3d(two_face_plc(1), r, r.steps[2], FaceId{1}).find("face 2, after step 2b"),
            std::string::npos);
}

TEST(Svg3d, FacePictureDrawsTheFacesEdgesAndSegments) {
  const std::string svg = svg_face_3d(two_face_plc(0), two_face_result(),
                                      two_face_result().steps[2], FaceId{0});
  // Six triangles around vertex 9: six spokes and six rim edges; the rim is the face's six
  // subsegments, drawn bold.
  EXPECT_EQ(lines_in_path_after(svg, "stroke=\"#888\""), 12u);
  EXPECT_EQ(lines_in_path_after(svg, "stroke-width=\"2\""), 6u);
}

TEST(Svg3d, FacePictureIsTheFaceInItsOwnPlane) {
  // The square is seen from its normal's side (+z), its first longest segment (0 -> 1,
  // along x) to the right: 400 px wide, the face filling the width less 10 px margins,
  // below a 20 px label.
  const Estimate3dResult r = two_face_result();
  const std::string svg = svg_face_3d(two_face_plc(0), r, r.steps[0], FaceId{0});
  EXPECT_NE(svg.find("width=\"400.0\" height=\"420.0\""), std::string::npos);
  const auto dots = dots_of(svg);
  ASSERT_EQ(dots.size(), 4u);  // vertices 0, 1, 2, 3 in that order
  EXPECT_NEAR(dots[0].x, 10, 0.01);
  EXPECT_NEAR(dots[0].y, 410, 0.01);
  EXPECT_NEAR(dots[1].x, 390, 0.01);
  EXPECT_NEAR(dots[1].y, 410, 0.01);
  EXPECT_NEAR(dots[2].x, 390, 0.01);
  EXPECT_NEAR(dots[2].y, 30, 0.01);
  EXPECT_NEAR(dots[3].x, 10, 0.01);
  EXPECT_NEAR(dots[3].y, 30, 0.01);
}

TEST(Svg3d, FacePictureLeavesOutVerticesThatDidNotExistYet) {
  const Estimate3dResult r = two_face_result();
  StepSnapshot early = r.steps[2];
  early.vertices = 9;  // vertex 9 not yet inserted: every triangle of the square uses it
  const std::string svg = svg_face_3d(two_face_plc(0), r, early, FaceId{0});
  EXPECT_EQ(count_of(svg, "<circle"), 6u);
  EXPECT_EQ(lines_in_path_after(svg, "stroke=\"#888\""), 0u);
  EXPECT_EQ(lines_in_path_after(svg, "stroke-width=\"2\""), 6u);
}

TEST(Svg3d, FacesPageHoldsEveryFace) {
  const Plc3 plc = two_face_plc(0);
  const Estimate3dResult r = two_face_result();
  const std::string page = svg_faces_page_3d(plc, r, r.steps[2]);
  expect_svg_document(page);
  EXPECT_EQ(count_of(page, "<circle"), 10u);
  EXPECT_EQ(dots_filled(page, "white"), 3u);
  EXPECT_NE(page.find("face 0, after step 2b: 7 vertices"), std::string::npos);
  EXPECT_NE(page.find("face 1, after step 2b: 3 vertices"), std::string::npos);
  EXPECT_NE(page.find("width=\"800.0\""), std::string::npos);  // two faces side by side
  EXPECT_EQ(count_of(svg_faces_page_3d(plc, r, r.steps[0]), "<circle"), 7u);
}

TEST(Svg3d, OverviewDrawsTrianglesSegmentsAndInputPoints) {
  const std::string svg = svg_overview_3d(two_face_plc(0), two_face_result());
  expect_svg_document(svg);
  EXPECT_EQ(count_of(svg, "<circle"), 7u);
  EXPECT_EQ(dots_filled(svg, "black"), 7u);
  EXPECT_EQ(count_of(svg, "Z\" fill=\"#"), 7u);
  EXPECT_EQ(count_of(svg, "stroke-width=\"1.5\""), 9u);  // one path per subsegment
  EXPECT_EQ(svg.find("only the subsegments"), std::string::npos);
}

TEST(Svg3d, OverviewOfAHugeMeshDrawsOnlySegmentsAndPoints) {
  Estimate3dResult r = two_face_result();
  r.face_triangles.assign(200'001, tri(0, 1, 2, 0));
  const std::string svg = svg_overview_3d(two_face_plc(0), r);
  expect_svg_document(svg);
  EXPECT_NE(svg.find("only the subsegments and input points are drawn"), std::string::npos);
  EXPECT_EQ(count_of(svg, "Z\" fill=\"#"), 0u);
  EXPECT_EQ(count_of(svg, "stroke-width=\"1.5\""), 9u);
  EXPECT_EQ(count_of(svg, "<circle"), 7u);
  EXPECT_LT(svg.size(), 10'000u);
}

TEST(Write3d, OutputIsDeterministic) {
  const Plc3 plc = two_face_plc(1);
  const Estimate3dResult r = two_face_result();
  RunInfo info;
  info.input = "in.poly";
  EXPECT_EQ(node_file_3d(plc, r), node_file_3d(plc, r));
  EXPECT_EQ(edge_file_3d(plc, r.subsegments), edge_file_3d(plc, r.subsegments));
  EXPECT_EQ(face_file_3d(plc, r.face_triangles), face_file_3d(plc, r.face_triangles));
  EXPECT_EQ(lfs_json_3d(plc, r, info), lfs_json_3d(plc, r, info));
  for (const StepSnapshot& step : r.steps) {
    EXPECT_EQ(svg_face_3d(plc, r, step, FaceId{0}), svg_face_3d(plc, r, step, FaceId{0}));
    EXPECT_EQ(svg_faces_page_3d(plc, r, step), svg_faces_page_3d(plc, r, step));
  }
  EXPECT_EQ(svg_overview_3d(plc, r), svg_overview_3d(plc, r));
}

// Two parallel unit squares 0.1 apart, run through Algorithm 4 and every writer: the
// files must agree with the result they were written from.
TEST(Write3d, EveryOutputOfARealRunAgreesWithTheResult) {
  Plc3 plc;
  plc.first_id = 1;
  plc.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                {0, 0, 0.1}, {1, 0, 0.1}, {1, 1, 0.1}, {0, 1, 0.1}};
  Face3 lower, upper;
  lower.polygons.push_back({{PointId{0}, PointId{1}, PointId{2}, PointId{3}}, 0});
  upper.polygons.push_back({{PointId{4}, PointId{5}, PointId{6}, PointId{7}}, 0});
  plc.faces = {lower, upper};
  build_topology(plc);
  Estimate3dOptions options;
  options.keep_snapshots = true;
  auto run = estimate_3d(plc, options);
  ASSERT_TRUE(run.ok());
  const Estimate3dResult& r = *run;
  ASSERT_EQ(r.status, RunStatus::kComplete);
  ASSERT_EQ(r.steps.size(), 5u);

  EXPECT_EQ(lines_of(node_file_3d(plc, r)).size(), r.vertices.size() + 2);
  EXPECT_EQ(lines_of(edge_file_3d(plc, r.subsegments)).size(), r.subsegments.size() + 1);
  EXPECT_EQ(lines_of(face_file_3d(plc, r.face_triangles)).size(), r.face_triangles.size() + 1);
  const auto j = nlohmann::json::parse(lfs_json_3d(plc, r, {}));
  EXPECT_EQ(j["counts"]["vertices"], r.vertices.size());
  EXPECT_EQ(j["counts"]["face_triangles"], r.face_triangles.size());
  ASSERT_EQ(j["subsegments"].size(), r.subsegments.size());
  ASSERT_EQ(j["points"].size(), 8u);
  ASSERT_EQ(j["steps"].size(), 5u);
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    EXPECT_GT(j["subsegments"][i]["length"].get<double>(), 0);
  }

  for (std::size_t s = 0; s < r.steps.size(); ++s) {
    const StepSnapshot& step = r.steps[s];
    EXPECT_EQ(j["steps"][s]["vertices"], step.vertices);
    EXPECT_EQ(lines_of(node_file_3d(plc, r, step.vertices)).size(), step.vertices + 2);
    EXPECT_EQ(lines_of(edge_file_3d(plc, step.subsegments)).size(), step.subsegments.size() + 1);
    std::size_t page_dots = 0;
    for (std::uint32_t f = 0; f < plc.faces.size(); ++f) {
      // The dots are the distinct vertices of the face's triangles at that step.
      std::set<std::uint32_t> on_face;
      for (const FaceTriangle& t : step.face_triangles) {
        if (t.face.value == f) on_face.insert(t.v.begin(), t.v.end());
      }
      const std::string svg = svg_face_3d(plc, r, step, FaceId{f});
      expect_svg_document(svg);
      EXPECT_EQ(count_of(svg, "<circle"), on_face.size()) << step.step << " face " << f;
      EXPECT_EQ(dots_filled(svg, "black"), 4u) << step.step << " face " << f;
      EXPECT_EQ(dots_filled(svg, "white"), on_face.size() - 4) << step.step << " face " << f;
      page_dots += on_face.size();
    }
    EXPECT_EQ(count_of(svg_faces_page_3d(plc, r, step), "<circle"), page_dots) << step.step;
  }
  EXPECT_EQ(r.steps.back().vertices, r.vertices.size());
  const std::string overview = svg_overview_3d(plc, r);
  expect_svg_document(overview);
  EXPECT_EQ(count_of(overview, "<circle"), 8u);
  EXPECT_EQ(count_of(overview, "Z\" fill=\"#"), r.face_triangles.size());
}

// --- streaming writers ---

const std::string kSource = DELFS_SOURCE_DIR;

/// A sink that keeps every piece it is handed, and can fail after `fail_after` bytes.
class RecordingStream final : public OutputStream {
 public:
  explicit RecordingStream(std::size_t fail_after = SIZE_MAX) : fail_after_(fail_after) {}
  std::string bytes;
  std::vector<std::size_t> pieces;

 protected:
  void consume(std::string_view piece) override {
    if (bytes.size() + piece.size() > fail_after_) {
      fail("No space left on device");
      return;
    }
    bytes.append(piece);
    pieces.push_back(piece.size());
  }

 private:
  std::size_t fail_after_;
};

std::string streamed(const std::function<void(OutputStream&)>& write) {
  RecordingStream out;
  write(out);
  out.flush();
  EXPECT_FALSE(out.failed());
  return out.bytes;
}

TEST(OutputStream, PassesLargePiecesOnWholeAndSmallOnesBuffered) {
  RecordingStream out;
  out.write("ab");
  out.write("cd");
  EXPECT_TRUE(out.pieces.empty());  // buffered
  const std::string big(1 << 20, 'x');
  out.write(big);
  ASSERT_EQ(out.pieces.size(), 2u);  // the buffer, then the big piece itself
  EXPECT_EQ(out.pieces[0], 4u);
  EXPECT_EQ(out.pieces[1], big.size());
  out.write("e");
  out.flush();
  EXPECT_EQ(out.bytes, "abcd" + big + "e");
}

TEST(OutputStream, AFailedSinkKeepsTheFirstReasonAndDropsLaterBytes) {
  RecordingStream out(10);
  out.write(std::string(1 << 17, 'x'));
  EXPECT_TRUE(out.failed());
  EXPECT_EQ(out.error(), "No space left on device");
  out.write("more");
  out.flush();
  EXPECT_TRUE(out.bytes.empty());
}

TEST(OutputStream, StringStreamHoldsEverythingWritten) {
  StringOutputStream out;
  out.write("one ");
  out.write(std::string(100000, 'y'));
  EXPECT_EQ(out.str().size(), 100004u);
  const std::string taken = out.take();
  EXPECT_EQ(taken.substr(0, 4), "one ");
  EXPECT_TRUE(out.str().empty());
}

template <class Plc, class Estimate>
struct Run {
  Plc plc;
  Estimate r;
};
using Run2d = Run<Plc2, Estimate2dResult>;
using Run3d = Run<Plc3, Estimate3dResult>;

Run2d comb_run() {
  Result<Plc2> plc = load_plc2(kSource + "/examples/2d/comb.poly");
  EXPECT_TRUE(plc.ok());
  Result<Estimate2dResult> r = estimate_2d(*plc);
  EXPECT_TRUE(r.ok());
  return {*plc, *r};
}

Run3d three_squares_run() {
  Result<Plc3> plc = load_plc3(kSource + "/examples/3d/three-squares.poly");
  EXPECT_TRUE(plc.ok());
  Estimate3dOptions options;
  options.keep_snapshots = true;
  options.keep_tetrahedra = true;
  Result<Estimate3dResult> r = estimate_3d(*plc, options);
  EXPECT_TRUE(r.ok());
  return {*plc, *r};
}

TEST(Stream, Every2dWriterStreamsItsStringFormsBytes) {
  const Run2d run = comb_run();
  const Plc2& plc = run.plc;
  const Estimate2dResult& r = run.r;
  const std::vector<double> h = vertex_sizing_2d(r).sizing;
  RunInfo info;
  info.input = "comb.poly";
  info.timings = false;
  const std::vector<std::pair<std::string, std::function<void(OutputStream&)>>> writers = {
      {node_file_2d(plc, r), [&](OutputStream& o) { write_node_file_2d(o, plc, r); }},
      {ele_file_2d(plc, r), [&](OutputStream& o) { write_ele_file_2d(o, plc, r); }},
      {edge_file_2d(plc, r), [&](OutputStream& o) { write_edge_file_2d(o, plc, r); }},
      {lfs_json_2d(plc, r, info), [&](OutputStream& o) { write_lfs_json_2d(o, plc, r, info); }},
      {svg_2d(plc, r), [&](OutputStream& o) { write_svg_2d(o, plc, r); }},
      {vtu_2d(plc, r, h), [&](OutputStream& o) { write_vtu_2d(o, plc, r, h, VtuFormat::kAscii); }},
      {vtu_2d(plc, r, h, VtuFormat::kBinary),
       [&](OutputStream& o) { write_vtu_2d(o, plc, r, h, VtuFormat::kBinary); }},
      {triangle_poly_2d(plc, r), [&](OutputStream& o) { write_triangle_poly_2d(o, plc, r); }},
      {tetgen_mtr_2d(r, h), [&](OutputStream& o) { write_tetgen_mtr_2d(o, r, h); }},
      {triangle_area_2d(plc, r, h), [&](OutputStream& o) { write_triangle_area_2d(o, plc, r, h); }},
      {gmsh_pos_2d(r, h), [&](OutputStream& o) { write_gmsh_pos_2d(o, r, h); }},
      {gmsh_geo_2d(plc, r, h, 0.5), [&](OutputStream& o) { write_gmsh_geo_2d(o, plc, r, h, 0.5); }},
  };
  for (std::size_t k = 0; k < writers.size(); ++k) {
    EXPECT_FALSE(writers[k].first.empty()) << k;
    EXPECT_EQ(streamed(writers[k].second), writers[k].first) << k;
  }
  // The .poly's vertex section is NAME.1.node's text.
  EXPECT_EQ(triangle_poly_2d(plc, r).find(node_file_2d(plc, r)), writers[7].first.find("\n") + 1);
}

TEST(Stream, Every3dWriterStreamsItsStringFormsBytes) {
  const Run3d run = three_squares_run();
  const Plc3& plc = run.plc;
  const Estimate3dResult& r = run.r;
  const Plc3 small_plc = two_face_plc(1);
  const Estimate3dResult small = two_face_result();  // no tetrahedra
  const std::vector<double> h = vertex_sizing_3d(r).sizing;
  const BackgroundMesh3 background = background_mesh_3d(plc, r, h, 0.5);
  RunInfo info;
  info.timings = false;
  ASSERT_FALSE(r.steps.empty());
  ASSERT_FALSE(r.tetrahedra.empty());
  const StepSnapshot& step = r.steps.front();
  const std::vector<std::pair<std::string, std::function<void(OutputStream&)>>> writers = {
      {node_file_3d(plc, r), [&](OutputStream& o) { write_node_file_3d(o, plc, r); }},
      {node_file_3d(plc, r, step.vertices),
       [&](OutputStream& o) { write_node_file_3d(o, plc, r, step.vertices); }},
      {edge_file_3d(plc, r.subsegments),
       [&](OutputStream& o) { write_edge_file_3d(o, plc, r.subsegments); }},
      {face_file_3d(plc, r.face_triangles),
       [&](OutputStream& o) { write_face_file_3d(o, plc, r.face_triangles); }},
      {lfs_json_3d(plc, r, info), [&](OutputStream& o) { write_lfs_json_3d(o, plc, r, info); }},
      {lfs_json_3d(small_plc, small, info),
       [&](OutputStream& o) { write_lfs_json_3d(o, small_plc, small, info); }},
      {svg_face_3d(plc, r, step, FaceId{1}),
       [&](OutputStream& o) { write_svg_face_3d(o, plc, r, step, FaceId{1}); }},
      {svg_faces_page_3d(plc, r, step),
       [&](OutputStream& o) { write_svg_faces_page_3d(o, plc, r, step); }},
      {svg_overview_3d(plc, r), [&](OutputStream& o) { write_svg_overview_3d(o, plc, r); }},
      {vtu_3d(plc, r, h),
       [&](OutputStream& o) { write_vtu_3d(o, plc, r, h, true, VtuFormat::kAscii); }},
      {vtu_3d(plc, r, h, false),
       [&](OutputStream& o) { write_vtu_3d(o, plc, r, h, false, VtuFormat::kAscii); }},
      {vtu_3d(plc, r, h, true, VtuFormat::kBinary),
       [&](OutputStream& o) { write_vtu_3d(o, plc, r, h, true, VtuFormat::kBinary); }},
      {vtu_3d(small_plc, small, {}, true, VtuFormat::kBinary),
       [&](OutputStream& o) { write_vtu_3d(o, small_plc, small, std::vector<double>{}, true,
                                                     VtuFormat::kBinary); }},
      {tetgen_sizing_poly_3d(plc), [&](OutputStream& o) { write_tetgen_sizing_poly_3d(o, plc); }},
      {tetgen_background_node_3d(background),
       [&](OutputStream& o) { write_tetgen_background_node_3d(o, background); }},
      {tetgen_background_ele_3d(background),
       [&](OutputStream& o) { write_tetgen_background_ele_3d(o, background); }},
      {tetgen_background_mtr_3d(background),
       [&](OutputStream& o) { write_tetgen_background_mtr_3d(o, background); }},
      {gmsh_pos_3d(r, h), [&](OutputStream& o) { write_gmsh_pos_3d(o, r, h); }},
      {gmsh_geo_3d(plc, r, h, 0.5), [&](OutputStream& o) { write_gmsh_geo_3d(o, plc, r, h, 0.5); }},
  };
  for (std::size_t k = 0; k < writers.size(); ++k) {
    EXPECT_FALSE(writers[k].first.empty()) << k;
    EXPECT_EQ(streamed(writers[k].second), writers[k].first) << k;
  }
}

// The streamed JSON is, byte for byte, what nlohmann's dump(1) makes of the whole document.
void expect_own_dump(const std::string& text) {
  const auto j = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(j.dump(1) + "\n", text);
}

TEST(Stream, LfsJsonIsNlohmannsDumpOfTheWholeDocument) {
  const Run2d run2 = comb_run();
  const Run3d run3 = three_squares_run();
  for (const bool timings : {false, true}) {
    RunInfo info;
    info.input = "in \"quoted\" \xc3\xa9.poly";
    info.command_line = "estimate x\ny";
    info.timings = timings;
    expect_own_dump(lfs_json_2d(run2.plc, run2.r, info));
    expect_own_dump(lfs_json_3d(run3.plc, run3.r, info));
    expect_own_dump(lfs_json_3d(two_face_plc(0), two_face_result(), info));
  }
  Estimate3dResult empty;
  expect_own_dump(lfs_json_3d(two_face_plc(0), empty, {}));  // empty arrays: []
}

TEST(Stream, LfsJsonHoldsThePlanRightAfterTheOptions) {
  const Run2d run = comb_run();
  RunInfo info;
  info.timings = false;
  const std::string without = lfs_json_2d(run.plc, run.r, info);
  EXPECT_EQ(nlohmann::ordered_json::parse(without).count("plan"), 0u);
  info.plan_json = R"({"input": "comb.poly", "read": {"strict": false}, "outputs": [1, 2.5]})";
  const std::string with = lfs_json_2d(run.plc, run.r, info);
  expect_own_dump(with);
  const auto j = nlohmann::ordered_json::parse(with);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  const auto options = std::find(keys.begin(), keys.end(), "options");
  ASSERT_NE(options, keys.end());
  EXPECT_EQ(*(options + 1), "plan");
  EXPECT_EQ(j["plan"], nlohmann::ordered_json::parse(info.plan_json));
  EXPECT_NE(
      with.find(
          "\n \"plan\": {\n  \"input\": \"comb.poly\",\n  \"read\": {\n   \"strict\": false\n  },"),
      std::string::npos);
  // Without the plan the file is the same but for it.
  auto less = j;
  less.erase("plan");
  EXPECT_EQ(less.dump(1) + "\n", without);
  const Run3d run3 = three_squares_run();
  const auto j3 = nlohmann::ordered_json::parse(lfs_json_3d(run3.plc, run3.r, info));
  EXPECT_EQ(j3["plan"]["outputs"][1], 2.5);
  info.plan_json = "not json";
  EXPECT_EQ(nlohmann::ordered_json::parse(lfs_json_2d(run.plc, run.r, info))["plan"], "not json");
}

/// The DataArrays of a .vtu, ASCII or binary (appended raw, UInt64 headers), in file order:
/// their attributes but the format and offset, and their values as bytes (each value in
/// the array's own type), so that two files compare bit for bit.
struct VtuArray {
  std::string attributes;
  std::string type;
  std::string bytes;
};

std::string attribute(const std::string& element, const std::string& name) {
  const std::size_t at = element.find(" " + name + "=\"");
  if (at == std::string::npos) return "";
  const std::size_t begin = at + name.size() + 3;
  return element.substr(begin, element.find('"', begin) - begin);
}

std::size_t type_size(const std::string& type) {
  return type == "UInt8" ? 1 : type == "Int32" ? 4 : 8;
}

template <class T>
void append_value(std::string& bytes, T x) {
  bytes.append(reinterpret_cast<const char*>(&x), sizeof(T));
}

std::vector<VtuArray> vtu_arrays(const std::string& file, std::string& xml_without_arrays) {
  std::vector<VtuArray> out;
  const std::size_t appended = file.find("<AppendedData encoding=\"raw\">");
  const std::size_t data = appended == std::string::npos ? 0 : file.find('_', appended) + 1;
  const std::string head = file.substr(0, appended);
  xml_without_arrays.clear();
  std::size_t from = 0;
  for (std::size_t at = head.find("<DataArray"); at != std::string::npos;
       at = head.find("<DataArray", at + 1)) {
    const std::size_t close = head.find('>', at);
    const std::string element = head.substr(at, close - at);
    VtuArray a;
    a.type = attribute(element, "type");
    a.attributes =
        a.type + "|" + attribute(element, "Name") + "|" + attribute(element, "NumberOfComponents");
    xml_without_arrays += head.substr(from, at - from) + "<DataArray " + a.attributes + ">";
    if (attribute(element, "format") == "appended") {
      EXPECT_NE(appended, std::string::npos);
      const std::size_t offset = data + std::stoull(attribute(element, "offset"));
      std::uint64_t size = 0;
      std::memcpy(&size, file.data() + offset, sizeof(size));
      EXPECT_EQ(size % type_size(a.type), 0u);
      a.bytes = file.substr(offset + sizeof(size), size);
      from = close + 1;
    } else {
      EXPECT_EQ(attribute(element, "format"), "ascii");
      const std::size_t end = head.find("</DataArray>", close);
      std::istringstream values(head.substr(close + 1, end - close - 1));
      for (std::string v; values >> v;) {
        if (a.type == "Float64") {
          append_value(a.bytes, std::strtod(v.c_str(), nullptr));
        } else if (a.type == "Int64") {
          append_value(a.bytes, static_cast<std::int64_t>(std::stoll(v)));
        } else if (a.type == "Int32") {
          append_value(a.bytes, static_cast<std::int32_t>(std::stol(v)));
        } else {
          append_value(a.bytes, static_cast<std::uint8_t>(std::stoul(v)));
        }
      }
      from = end + std::string("</DataArray>").size();
    }
    out.push_back(a);
  }
  // The XML after the last array: the binary file's appended data left out.
  std::string tail = head.substr(from);
  if (appended != std::string::npos) {
    while (tail.ends_with(' ')) tail.pop_back();
    tail += file.substr(file.rfind("</VTKFile>"));
  }
  xml_without_arrays += tail;
  return out;
}

void expect_same_arrays(const std::string& ascii, const std::string& binary) {
  std::string ascii_xml, binary_xml;
  const std::vector<VtuArray> a = vtu_arrays(ascii, ascii_xml);
  const std::vector<VtuArray> b = vtu_arrays(binary, binary_xml);
  EXPECT_EQ(ascii_xml, binary_xml);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].attributes, b[k].attributes);
    EXPECT_EQ(a[k].bytes.size(), b[k].bytes.size()) << a[k].attributes;
    EXPECT_TRUE(a[k].bytes == b[k].bytes) << a[k].attributes;
  }
  EXPECT_TRUE(binary.ends_with("\n  </AppendedData>\n</VTKFile>\n"));
}

TEST(Vtu, BinaryFileHoldsTheAsciiFilesArraysBitForBit) {
  const Run2d run2 = comb_run();
  const std::vector<double> h2 = vertex_sizing_2d(run2.r).sizing;
  expect_same_arrays(vtu_2d(run2.plc, run2.r, h2),
                     vtu_2d(run2.plc, run2.r, h2, VtuFormat::kBinary));
  const Run3d run3 = three_squares_run();
  const std::vector<double> h3 = vertex_sizing_3d(run3.r).sizing;
  for (const bool tets : {false, true}) {
    const std::string ascii = vtu_3d(run3.plc, run3.r, h3, tets);
    const std::string binary = vtu_3d(run3.plc, run3.r, h3, tets, VtuFormat::kBinary);
    expect_same_arrays(ascii, binary);
  }
  expect_same_arrays(vtu_3d(two_face_plc(0), two_face_result(), {}),
                     vtu_3d(two_face_plc(0), two_face_result(), {}, true, VtuFormat::kBinary));
}

TEST(Vtu, DataHoldsOneValuePerPointAndPerCell) {
  const Run3d run = three_squares_run();
  const Estimate3dResult& r = run.r;
  const VtuData d = vtu_data_3d(run.plc, r, vertex_sizing_3d(r).sizing, true);
  ASSERT_EQ(d.points.size(), r.vertices.size());
  EXPECT_EQ(d.estimate.size(), r.vertices.size());
  EXPECT_EQ(d.sizing.size(), r.vertices.size());
  EXPECT_EQ(d.feature_kind.size(), r.vertices.size());
  EXPECT_EQ(d.feature_id.size(), r.vertices.size());
  ASSERT_EQ(d.blocks.size(), 3u);
  EXPECT_EQ(d.blocks[0].type, VtkCellType::kTriangle);
  EXPECT_EQ(d.blocks[0].size(), r.face_triangles.size());
  EXPECT_EQ(d.blocks[1].type, VtkCellType::kLine);
  EXPECT_EQ(d.blocks[1].size(), r.subsegments.size());
  EXPECT_EQ(d.blocks[2].type, VtkCellType::kTetra);
  EXPECT_EQ(d.blocks[2].size(), r.tetrahedra.size());
  const std::size_t cells = r.face_triangles.size() + r.subsegments.size() + r.tetrahedra.size();
  EXPECT_EQ(d.cell_count(), cells);
  EXPECT_TRUE(d.has_face_id);
  EXPECT_EQ(d.subsegment_length.size(), cells);
  EXPECT_EQ(d.segment_id.size(), cells);
  EXPECT_EQ(d.face_id.size(), cells);
  // A subsegment's cell: its length and segment, no face; a triangle's: its face only.
  const std::size_t first_line = r.face_triangles.size();
  EXPECT_GT(d.subsegment_length[first_line], 0);
  EXPECT_EQ(d.segment_id[first_line], r.subsegments[0].segment.value + run.plc.first_id);
  EXPECT_EQ(d.face_id[first_line], -1);
  EXPECT_EQ(d.face_id[0], r.face_triangles[0].face.value + run.plc.first_id);
  EXPECT_EQ(d.segment_id[0], -1);
  EXPECT_EQ(d.segment_id.back(), -1);  // a tetrahedron
  const VtuData d2 = vtu_data_2d(comb_run().plc, comb_run().r, {});
  EXPECT_FALSE(d2.has_face_id);
  EXPECT_TRUE(d2.face_id.empty());
  EXPECT_EQ(d2.sizing, std::vector<double>(d2.points.size(), 0.0));  // missing sizes are 0
}

// --- The sizing field (sizing.h) against its definition ---

/// h by its definition, the slow way: h = t, then every edge relaxed both ways, with the
/// formula sizing.cpp rounds, until none lowers anything (Bellman-Ford).
std::vector<double> lipschitz_by_relaxation(const std::vector<Point3>& p,
                                            const std::vector<std::array<std::uint32_t, 2>>& edges,
                                            std::vector<double> h, double g) {
  auto dist = [&](std::uint32_t a, std::uint32_t b) {
    return std::sqrt((p[a].x - p[b].x) * (p[a].x - p[b].x) + (p[a].y - p[b].y) * (p[a].y - p[b].y) +
                     (p[a].z - p[b].z) * (p[a].z - p[b].z));
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [a, b] : edges) {
      for (const auto& [v, w] : {std::pair{a, b}, std::pair{b, a}}) {
        const double candidate = h[v] + g * dist(v, w);
        if (candidate < h[w]) {
          h[w] = candidate;
          changed = true;
        }
      }
    }
  }
  return h;
}

/// The targets t(v) = clamp(size_scale k s(v), hmin, hmax) (sizing.h, definition 3).
std::vector<double> targets(const std::vector<double>& s, const SizeOptions& o, double k) {
  std::vector<double> t;
  for (const double v : s) {
    t.push_back(std::clamp(o.size_scale * k * v, o.hmin,
                           o.hmax > 0 ? o.hmax : std::numeric_limits<double>::infinity()));
  }
  return t;
}

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(Sizing, FieldIsTheLargestLipschitzFunctionBelowTheTargets2d) {
  using testing::Family2d;
  std::size_t checked = 0;
  for (const Family2d family : {Family2d::kFan, Family2d::kNearlyTouching, Family2d::kFreePoints,
                                Family2d::kGrid, Family2d::kRandomSegments}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const Plc2 plc = testing::random_plc_2d(family, seed);
      const Result<Estimate2dResult> r = estimate_2d(plc);
      ASSERT_TRUE(r.ok()) << testing::family_name(family) << " " << seed;
      std::vector<Point3> p;
      for (const MeshVertex2& v : r->vertices) p.push_back({v.p.x, v.p.y, 0});
      std::vector<std::array<std::uint32_t, 2>> edges;
      for (const auto& t : r->triangles) {
        for (int i = 0; i < 3; ++i) edges.push_back({t[i], t[(i + 1) % 3]});
      }
      for (const Subsegment2& e : r->subsegments) edges.push_back({e.a, e.b});
      for (const double g : {0.5, 0.2, 2.0}) {
        // The knobs: the default, a larger scale with hmax, a smaller one with hmin.
        const double median = median_of(local_spacing_2d(*r));
        for (const SizeOptions o : {SizeOptions{kDefaultSizeScale, 0, 0, g},
                                    SizeOptions{2.0, 0, 3 * median, g},
                                    SizeOptions{0.25, median / 8, 0, g}}) {
          const VertexSizing f = vertex_sizing_2d(*r, o);
          EXPECT_EQ(f.spacing, local_spacing_2d(*r));
          // Exactly the relaxation's fixed point from the targets, bit for bit, whatever
          // the order.
          EXPECT_EQ(f.sizing, lipschitz_by_relaxation(p, edges, targets(f.spacing, o, 1.0), g))
              << testing::family_name(family) << " seed " << seed << " g " << g;
          for (const double h : f.sizing) {
            EXPECT_GE(h, o.hmin);
            if (o.hmax > 0) EXPECT_LE(h, o.hmax);
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 135u);
}

TEST(Sizing, FieldIsTheLargestLipschitzFunctionBelowTheTargets3d) {
  using testing::Family3d;
  for (const Family3d family : {Family3d::kDihedral, Family3d::kParallel, Family3d::kNonConvex,
                                Family3d::kHoles, Family3d::kFreeSegments}) {
    const Plc3 plc = testing::random_plc_3d(family, 1);
    Estimate3dOptions options;
    options.keep_tetrahedra = true;
    const Result<Estimate3dResult> r = estimate_3d(plc, options);
    ASSERT_TRUE(r.ok()) << testing::family_name(family);
    std::vector<Point3> p;
    for (const MeshVertex3& v : r->vertices) p.push_back(v.p);
    std::vector<std::array<std::uint32_t, 2>> edges;
    for (const auto& t : r->tetrahedra) {
      for (int i = 0; i < 4; ++i) {
        for (int j = i + 1; j < 4; ++j) edges.push_back({t[i], t[j]});
      }
    }
    for (const FaceTriangle& t : r->face_triangles) {
      for (int i = 0; i < 3; ++i) edges.push_back({t.v[i], t.v[(i + 1) % 3]});
    }
    for (const Subsegment3& e : r->subsegments) edges.push_back({e.a, e.b});
    for (const SizeOptions o : {SizeOptions{}, SizeOptions{0.25, 0, 0, 0.5},
                                SizeOptions{1.0, 0.01, 0.2, 0.3}}) {
      const VertexSizing f = vertex_sizing_3d(*r, o);
      EXPECT_EQ(f.spacing, local_spacing_3d(*r));
      EXPECT_EQ(f.sizing,
                lipschitz_by_relaxation(p, edges, targets(f.spacing, o, estimate_factor_3d(*r)),
                                        o.gradation))
          << testing::family_name(family);
    }
  }
}

// --- The fast number and record writers against what they replace ---

TEST(TextStream, WritesRealsAsFmtsSeventeenDigitsDo) {
  std::vector<double> values = {0.0, -0.0, 1.0, -1.0, 0.1, 1e-5, 1e-4, 1e16, 1e17, 1e-300,
                                123456789012345678.0, 0.30000000000000004, 5e-324,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::quiet_NaN()};
  std::mt19937_64 rng(20261221);
  for (int i = 0; i < 1'000'000; ++i) {
    double x;
    const std::uint64_t bits = rng();
    std::memcpy(&x, &bits, sizeof x);
    values.push_back(x);                                     // any bit pattern
    values.push_back(std::ldexp(static_cast<double>(rng() % 2000001) - 1e6, -int(rng() % 40)));
    values.push_back(std::round(static_cast<double>(rng() % 100000000)) / 1000.0);  // decimals
  }
  for (const double x : values) {
    char digits[32];
    const std::string ours(digits, write_real(digits, x));
    ASSERT_EQ(ours, fmt::format("{:.17g}", x)) << "bits of x differ in their text";
    ASSERT_EQ(fmt::format("{}", real(x)), ours);
  }
}

TEST(JsonStream, FlatRecordsAreTheBytesOfTheirJsonValues) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  const std::size_t n = 2000;
  std::vector<std::array<double, 2>> reals(n);
  std::vector<std::uint64_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) {
    reals[i] = {u(rng) * std::pow(10.0, static_cast<double>(rng() % 30) - 15), u(rng)};
    if (i % 97 == 0) reals[i][0] = std::numeric_limits<double>::infinity();  // null
    if (i % 89 == 0) reals[i][1] = -0.0;
    if (i % 83 == 0) reals[i][1] = 3.0;  // integral: "3.0"
    ids[i] = rng() >> (rng() % 64);
  }
  auto written = [&](bool flat) {
    return collect_text([&](OutputStream& stream) {
      TextStream out(stream);
      JsonObjectStream j(out);
      j.field("before", 1);
      j.array_field("empty", 0, [](std::size_t) { return nlohmann::ordered_json(); });
      if (flat) {
        j.flat_array_field("records", n, [&](std::size_t i, auto& rec) {
          rec.field("id", ids[i]);
          rec.field("x", reals[i][0]);
          rec.field("y", reals[i][1]);
          rec.field("odd", i % 2 == 1);
          if (i % 5 == 0) rec.field("none", nullptr);
        });
        j.flat_array_field("none", 0, [](std::size_t, auto&) {});
      } else {
        j.array_field("records", n, [&](std::size_t i) {
          nlohmann::ordered_json rec;
          rec["id"] = ids[i];
          rec["x"] = reals[i][0];
          rec["y"] = reals[i][1];
          rec["odd"] = i % 2 == 1;
          if (i % 5 == 0) rec["none"] = nullptr;
          return rec;
        });
        j.array_field("none", 0, [](std::size_t) { return nlohmann::ordered_json(); });
      }
      j.close();
    });
  };
  const std::string flat = written(true);
  EXPECT_EQ(flat, written(false));
  EXPECT_NE(flat.find("null"), std::string::npos);
  EXPECT_FALSE(nlohmann::json::parse(flat, nullptr, false).is_discarded());
}

}  // namespace
}  // namespace delfs
