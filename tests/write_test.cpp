// SPDX-License-Identifier: GPL-3.0-or-later
// The 3D writers: TetGen-style .node/.edge/.face text, NAME.lfs.json and the SVG pictures,
// on a small hand-made result (so every line is known) and on a real Algorithm 4 run.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "delfs/estimate_3d.h"
#include "delfs/plc.h"
#include "delfs/write.h"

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
  // Exactly planar faces: nothing off its plane (README, "Faces that are planar up to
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
  const RunInfo info{"in.poly", "", 0, 0, 0};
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

}  // namespace
}  // namespace delfs
