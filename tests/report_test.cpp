// SPDX-License-Identifier: GPL-3.0-or-later
// The thin-feature report (`delfs report` and the summary after `estimate`), the ratio plot
// of `delfs check --plot`, and the progress lines of long runs.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_files.h"
#include "test_data.h"
#include "random_plc.h"
#include "random_plc_3d.h"
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include "delfs/check.h"
#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/oracle.h"
#include "delfs/io.h"
#include "delfs/report.h"
#include "delfs/validate.h"
#include "delfs/write.h"

namespace fs = std::filesystem;
using namespace delfs;
using nlohmann::json;

namespace {

const std::string kData = delfs_test::data_dir();

struct CliRun {
  int code = -1;
  std::string out, err;
};

using delfs_test::slurp;

/// A fresh folder per test and process (the tests run as parallel processes).
fs::path fresh_dir(const std::string& name) {
  return delfs_test::fresh_dir("delfs_report_test", name);
}

CliRun run_delfs(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(DELFS_BINARY) + " " + args + " >" + out.string() + " 2>" +
                          err.string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string fmt_double(double x) { return fmt::format("{:.17g}", x); }

/// Rays 1 degree apart from the origin (length 1, at 10..14 degrees) inside a box 10
/// across: the 1-degree fan of the issue. Points 2..6 are the rays' far ends, segments 1..5
/// the rays (segment k ends at point k + 1), 1-based.
std::string fan_poly() {
  std::string s = "# five rays 1 degree apart inside a box\n10 2 0 0\n1 0 0\n";
  for (int k = 0; k < 5; ++k) {
    const double a = (10.0 + k) * std::numbers::pi / 180;
    s += std::to_string(k + 2) + " " + fmt_double(std::cos(a)) + " " + fmt_double(std::sin(a)) + "\n";
  }
  s += "7 -5 -5\n8 5 -5\n9 5 5\n10 -5 5\n9 0\n";
  for (int k = 0; k < 5; ++k) s += std::to_string(k + 1) + " 1 " + std::to_string(k + 2) + "\n";
  s += "6 7 8\n7 8 9\n8 9 10\n9 10 7\n0\n";
  return s;
}

/// A box [0, 10]^3 of six faces holding two parallel 0.05 x 0.05 squares 1e-3 apart
/// (faces 7 and 8, points 9-12 and 13-16, 1-based).
std::string gap_poly() {
  return "# two squares 1e-3 apart inside a box 10 across\n16 3 0 0\n"
         "1 0 0 0\n2 10 0 0\n3 10 10 0\n4 0 10 0\n5 0 0 10\n6 10 0 10\n7 10 10 10\n8 0 10 10\n"
         "9 5 5 5\n10 5.05 5 5\n11 5.05 5.05 5\n12 5 5.05 5\n"
         "13 5 5 5.001\n14 5.05 5 5.001\n15 5.05 5.05 5.001\n16 5 5.05 5.001\n"
         "8 0\n1\n4 1 2 3 4\n1\n4 5 6 7 8\n1\n4 1 2 6 5\n1\n4 2 3 7 6\n1\n4 3 4 8 7\n1\n4 4 1 5 8\n"
         "1\n4 9 10 11 12\n1\n4 13 14 15 16\n0\n0\n";
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

/// True when `feature` (kind and 1-based id from the report JSON) is face `face` of `plc`
/// or one of its segments or points.
bool is_part_of_face(const json& feature, const Plc3& plc, std::uint32_t face) {
  const std::string kind = feature.at("kind");
  const std::int64_t id = feature.at("id").get<std::int64_t>() - plc.first_id;
  const Face3& f = plc.faces[face];
  if (kind == "face") return id == face;
  if (kind == "segment") {
    for (const SegmentId s : f.segments) {
      if (s.value == id) return true;
    }
    return false;
  }
  for (const PointId p : f.points) {
    if (p.value == id) return true;
  }
  return false;
}

/// xml.etree parses the file: the SVG is well-formed XML.
bool well_formed_xml(const fs::path& p) {
  const std::string cmd = "python3 -c \"import sys, xml.etree.ElementTree as E; "
                          "r = E.parse(sys.argv[1]).getroot(); "
                          "sys.exit(0 if r.tag.endswith('svg') else 1)\" " + p.string();
  return std::system(cmd.c_str()) == 0;
}

}  // namespace

TEST(Report, NamesTheTwoSquaresOfAThinGap) {
  const fs::path d = fresh_dir("gap");
  write(d / "gap.poly", gap_poly());
  const CliRun est = run_delfs("estimate " + (d / "gap.poly").string() + " --no-svg", d);
  ASSERT_EQ(est.code, 0) << est.err;
  // The summary after estimate: the thin spots NAME.png numbers, the report's (by lfs), the
  // gap first.
  EXPECT_NE(est.out.find("thinnest spots (numbered as in " + (d / "gap").string() + ".png"),
            std::string::npos) << est.out;
  EXPECT_NE(est.out.find("     1  between face 7 and face 8, width 0.001 near"), std::string::npos) << est.out;
  const CliRun r = run_delfs("report " + (d / "gap.lfs.json").string() + " --by estimate --top 3 --json " +
                                 (d / "r.json").string(), d);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(slurp(d / "r.json"));
  Result<Plc3> plc = read_plc3((d / "gap.poly").string());
  ASSERT_TRUE(plc.ok());
  EXPECT_EQ(j.at("dimension"), 3);
  ASSERT_EQ(j.at("spots").size(), 3u);
  for (const json& s : j.at("spots")) {
    // lfs there is the gap: the pair is the two squares (each feature a square or one of
    // its segments or points), 1e-3 apart, and the place is between them.
    const bool lower_upper = is_part_of_face(s.at("first"), *plc, 6) &&
                             is_part_of_face(s.at("second"), *plc, 7);
    const bool upper_lower = is_part_of_face(s.at("first"), *plc, 7) &&
                             is_part_of_face(s.at("second"), *plc, 6);
    EXPECT_TRUE(lower_upper || upper_lower) << s.dump();
    EXPECT_NEAR(s.at("lfs").get<double>(), 1e-3, 1e-9) << s.dump();
    const json& w = s.at("where");
    EXPECT_GE(w[0].get<double>(), 5 - 1e-12);
    EXPECT_LE(w[0].get<double>(), 5.05 + 1e-12);
    EXPECT_GE(w[1].get<double>(), 5 - 1e-12);
    EXPECT_LE(w[1].get<double>(), 5.05 + 1e-12);
    EXPECT_GE(w[2].get<double>(), 5 - 1e-12);
    EXPECT_LE(w[2].get<double>(), 5.001 + 1e-12);
    EXPECT_LE(s.at("estimate").get<double>(), 5.0 / 3 * s.at("lfs").get<double>() * (1 + 1e-9));
    EXPECT_NE(s.at("sentence").get<std::string>().find("lfs 0.001 near"), std::string::npos);
  }
  // The table names the same first spot.
  EXPECT_NE(r.out.find(j.at("spots")[0].at("sentence").get<std::string>().substr(0, 20)),
            std::string::npos)
      << r.out;
}

TEST(Report, NamesAFanEndAndItsNeighbouringRay) {
  const fs::path d = fresh_dir("fan");
  write(d / "fan.poly", fan_poly());
  ASSERT_EQ(run_delfs("estimate " + (d / "fan.poly").string() + " --no-svg -q", d).code, 0);
  const CliRun r = run_delfs("report " + (d / "fan.lfs.json").string() + " --by estimate", d);
  ASSERT_EQ(r.code, 0) << r.err;
  // Default JSON: NAME.report.json beside the result.
  const json j = json::parse(slurp(d / "fan.report.json"));
  EXPECT_EQ(j.at("dimension"), 2);
  ASSERT_FALSE(j.at("spots").empty());
  // The far ends of the rays are the thin spots: lfs there is the distance sin(1 deg) to the
  // neighbouring ray (disjoint from the end point; the end's own ray is not, and the
  // neighbouring end point is a little farther, 2 sin(0.5 deg)). The apex and the box
  // corners are far from everything disjoint from them.
  const double expected = std::sin(std::numbers::pi / 180);
  for (const json& s : j.at("spots")) {
    if (s.at("lfs").get<double>() > 0.1) continue;
    const std::int64_t p = s.at("point");
    ASSERT_GE(p, 2) << s.dump();
    ASSERT_LE(p, 6) << s.dump();
    EXPECT_EQ(s.at("first").at("kind"), "point");
    EXPECT_EQ(s.at("first").at("id"), p);
    EXPECT_EQ(s.at("second").at("kind"), "segment");
    const std::int64_t ray = s.at("second").at("id");
    EXPECT_TRUE(ray == p - 2 || ray == p) << s.dump();
    EXPECT_NEAR(s.at("lfs").get<double>(), expected, 1e-12);
  }
  const std::int64_t first_point = j.at("spots")[0].at("point");
  EXPECT_GE(first_point, 2);
  EXPECT_LE(first_point, 6);
  EXPECT_NE(r.out.find("point " + std::to_string(first_point) + " and segment"), std::string::npos)
      << r.out;
}

TEST(Report, TopIsHonouredAndDefaultsToTen) {
  const fs::path d = fresh_dir("top");
  ASSERT_EQ(run_delfs("example three-squares -q -o " + d.string(), d).code, 0);
  ASSERT_EQ(run_delfs("estimate " + (d / "three-squares.poly").string() + " --no-svg -q", d).code, 0);
  const std::string result = (d / "three-squares.lfs.json").string();
  ASSERT_EQ(run_delfs("report " + result + " --top 3 --json " + (d / "3.json").string(), d).code, 0);
  EXPECT_EQ(json::parse(slurp(d / "3.json")).at("spots").size(), 3u);
  ASSERT_EQ(run_delfs("report " + result + " -q --json " + (d / "10.json").string(), d).code, 0);
  const json ten = json::parse(slurp(d / "10.json"));
  EXPECT_EQ(ten.at("ranked_by"), "lfs");
  // The three squares have fewer than ten walls and gaps: at most ten spots.
  EXPECT_LE(ten.at("spots").size(), 10u);
  EXPECT_GE(ten.at("spots").size(), 3u);
  // Ranked by lfs, thinnest first.
  for (std::size_t k = 1; k < ten.at("spots").size(); ++k) {
    EXPECT_LE(ten.at("spots")[k - 1].at("width").get<double>(),
              ten.at("spots")[k].at("width").get<double>());
  }
  ASSERT_EQ(run_delfs("report " + result + " -q --by estimate --json " + (d / "e.json").string(), d).code, 0);
  const json by_estimate = json::parse(slurp(d / "e.json"));
  EXPECT_EQ(by_estimate.at("ranked_by"), "estimate");
  // Ranked by estimate, smallest first, the spots that fs_1 explains after the others.
  const json& e = by_estimate.at("spots");
  EXPECT_EQ(e.size(), 10u);
  for (std::size_t k = 1; k < e.size(); ++k) {
    if (e[k - 1].at("measure") == e[k].at("measure")) {
      EXPECT_LE(e[k - 1].at("estimate").get<double>(), e[k].at("estimate").get<double>());
    } else {
      EXPECT_EQ(e[k - 1].at("measure"), "lfs");
    }
  }
  EXPECT_EQ(run_delfs("report " + result + " --by size", d).code, 2);
  EXPECT_EQ(run_delfs("report " + result + " --top 0", d).code, 2);
}

TEST(Report, RejectsAFileThatIsNotAResult) {
  const fs::path d = fresh_dir("bad");
  write(d / "x.lfs.json", "{\"not\": \"a result\"}");
  const CliRun r = run_delfs("report " + (d / "x.lfs.json").string(), d);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("x.lfs.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "x.report.json"));
}

TEST(Report, FoldsItemsCloserThanTheirEstimate) {
  Result<Plc2> plc = parse_triangle_poly(fan_poly(), "fan.poly");
  ASSERT_TRUE(plc.ok());
  ASSERT_FALSE(validate(*plc).has_value());
  // The five ray ends lie within 0.07 of each other: with estimate 0.5 they are one spot;
  // the apex (1 away, estimate 0.6) and the four corners are spots of their own.
  std::vector<double> estimates(10, 0.6);
  for (int k = 1; k <= 5; ++k) estimates[k] = 0.5;
  const ThinOptions by_estimate{ThinRanking::kEstimate, true};
  const std::vector<ThinSpot> spots = find_thin_spots_2d(*plc, estimates, 10, by_estimate);
  ASSERT_EQ(spots.size(), 6u);
  EXPECT_EQ(spots[0].item, 1u);
  EXPECT_EQ(spots[0].merged, 4u);
  EXPECT_EQ(spots[1].item, 0u);
  EXPECT_EQ(find_thin_spots_2d(*plc, estimates, 2, by_estimate).size(), 2u);
}

TEST(Report, EstimateSummaryListsTheSmallestEstimatesWithoutTheOracleAndQuietNone) {
  // Without the picture and the viewer (which find the report's spots), the summary lists
  // the smallest estimates, found without the oracle.
  const fs::path d = fresh_dir("summary");
  write(d / "fan.poly", fan_poly());
  const CliRun r = run_delfs("estimate " + (d / "fan.poly").string() + " --no-svg --no-png --no-html", d);
  ASSERT_EQ(r.code, 0);
  const std::size_t at = r.out.find("smallest estimates");
  ASSERT_NE(at, std::string::npos) << r.out;
  // A heading row, then one row per spot: the spots smallest_estimates_2d folds from the
  // estimates of the JSON, in its order, each naming its input point.
  const std::string table = r.out.substr(at);
  Result<Plc2> plc = read_plc2((d / "fan.poly").string());
  ASSERT_TRUE(plc.ok());
  const json j = json::parse(slurp(d / "fan.lfs.json"));
  std::vector<double> estimates(plc->points.size(), INFINITY);
  for (const json& p : j.at("points")) {
    estimates[p.at("id").get<std::size_t>() - plc->first_id] = p.at("estimate").get<double>();
  }
  const std::vector<ThinSpot> spots = smallest_estimates_2d(*plc, estimates, 5);
  ASSERT_GE(spots.size(), 1u);
  ASSERT_LE(spots.size(), 5u);
  EXPECT_EQ(count(table, "(at point "), spots.size()) << table;
  for (std::size_t k = 0; k < spots.size(); ++k) {
    EXPECT_NE(table.find("(at point " + std::to_string(spots[k].item + plc->first_id)), std::string::npos)
        << table;
    EXPECT_TRUE(k == 0 || spots[k - 1].estimate <= spots[k].estimate);
  }
  // Folding by nearness only: the explained report has no more spots than these rows.
  EXPECT_LE(find_thin_spots_2d(*plc, estimates, 5).size(), 5u);
  const CliRun q = run_delfs("estimate " + (d / "fan.poly").string() + " --no-svg -q", d);
  EXPECT_EQ(q.code, 0);
  EXPECT_TRUE(q.out.empty()) << q.out;
  // With them (the default), the spots they number, as the report ranks them.
  const CliRun p = run_delfs("estimate " + (d / "fan.poly").string() + " --no-svg", d);
  ASSERT_EQ(p.code, 0);
  const std::vector<ThinSpot> by_lfs = find_thin_spots_2d(*plc, estimates, 10);
  ASSERT_FALSE(by_lfs.empty());
  for (std::size_t k = 0; k < by_lfs.size() && k < 5; ++k) {
    EXPECT_NE(p.out.find(fmt::format("  {:4}  {}\n", k + 1, thin_spot_sentence(by_lfs[k], 2, plc->first_id))),
              std::string::npos) << p.out;
  }
}

namespace {

/// The brute-force minimum of lfs over a 2D PLC's input points (where, in 2D, the minimum
/// over the segments is attained too).
double smallest_lfs_at_points(const Plc2& plc) {
  const Oracle oracle(plc);
  double smallest = INFINITY;
  for (std::uint32_t p = 0; p < plc.points.size(); ++p) {
    smallest = std::min(smallest, oracle.lfs_at_point(PointId{p}).value);
  }
  return smallest;
}

/// A 10 x 2 plate with a closed slot 0.05 wide from x = 3 to x = 6 (a hole): points 1-4 the
/// plate, 5-8 the slot; segments 5 (bottom side, 5-6), 6 (closed end at x = 6), 7 (top side)
/// and 8 (end at x = 3), 1-based.
std::string slot_plate_poly() {
  return "# a 10 x 2 plate with a slot 0.05 wide along x = 3..6\n8 2 0 0\n"
         "1 0 0\n2 10 0\n3 10 2\n4 0 2\n5 3 0.975\n6 6 0.975\n7 6 1.025\n8 3 1.025\n"
         "8 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n6 6 7\n7 7 8\n8 8 5\n1\n1 4.5 1\n";
}

}  // namespace

TEST(Report, ASlotIsOneSpotWithItsWidthAndExtent) {
  const fs::path d = fresh_dir("slot");
  write(d / "slot.poly", slot_plate_poly());
  ASSERT_EQ(run_delfs("estimate " + (d / "slot.poly").string() + " --no-svg --no-vtu -q", d).code, 0);
  const CliRun r = run_delfs("report " + (d / "slot.lfs.json").string() + " --top 3", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(slurp(d / "slot.report.json"));
  ASSERT_GE(j.at("spots").size(), 2u);
  const json& top = j.at("spots")[0];
  // The slot's four corners are one spot, between its two long sides, 0.05 wide, over
  // x = 3..6: the global minimum of lfs, brute force over the input points (in 2D the
  // minimum over the segments is attained at an input point).
  Result<Plc2> plc = read_plc2((d / "slot.poly").string());
  ASSERT_TRUE(plc.ok());
  const double smallest = smallest_lfs_at_points(*plc);
  EXPECT_EQ(top.at("width").get<double>(), smallest);
  EXPECT_NEAR(smallest, 0.05, 1e-12);
  EXPECT_EQ(top.at("merged"), 3) << top.dump();
  const json& between = top.at("between");
  EXPECT_EQ(between[0].at("kind"), "segment");
  EXPECT_EQ(between[1].at("kind"), "segment");
  EXPECT_EQ(std::min(between[0].at("id").get<int>(), between[1].at("id").get<int>()), 5);
  EXPECT_EQ(std::max(between[0].at("id").get<int>(), between[1].at("id").get<int>()), 7);
  EXPECT_NEAR(top.at("extent").at("from")[0].get<double>(), 3, 1e-12);
  EXPECT_NEAR(top.at("extent").at("to")[0].get<double>(), 6, 1e-12);
  const std::string sentence = top.at("sentence");
  EXPECT_NE(sentence.find("between segment"), std::string::npos) << sentence;
  EXPECT_NE(sentence.find("width 0.05"), std::string::npos) << sentence;
  EXPECT_NE(sentence.find("over 3 along x"), std::string::npos) << sentence;
  // The next spot is the plate around the slot, far wider.
  EXPECT_GT(j.at("spots")[1].at("width").get<double>(), 0.5);
  EXPECT_NE(r.out.find("over 3 along x"), std::string::npos) << r.out;
}

TEST(Report, AShortSegmentIsASpotWithinIt) {
  // A free segment 0.01 long inside a unit square: its two ends are the closest disjoint
  // features, and both lift to the segment itself.
  Result<Plc2> plc = parse_triangle_poly(
      "6 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 0.5 0.5\n6 0.51 0.5\n"
      "5 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n5 5 6\n0\n", "short.poly");
  ASSERT_TRUE(plc.ok());
  ASSERT_FALSE(validate(*plc).has_value());
  const Result<Estimate2dResult> r = estimate_2d(*plc);
  ASSERT_TRUE(r.ok());
  const std::vector<ThinSpot> spots = find_thin_spots_2d(*plc, r->nearest_distance, 3);
  ASSERT_FALSE(spots.empty());
  EXPECT_NEAR(spots[0].reason.value, 0.01, 1e-12);
  EXPECT_EQ(spots[0].between_first, (FeatureRef{FeatureRef::Kind::kSegment, 4}));
  EXPECT_EQ(spots[0].between_second, spots[0].between_first);
  const std::string sentence = thin_spot_sentence(spots[0], 2, plc->first_id);
  EXPECT_EQ(sentence.rfind("within segment 5, width 0.01 near", 0), 0u) << sentence;
}

namespace {

/// A prism over a regular n-gon of radius 1, `height` tall: n strips (the facets of a
/// cylinder, joined at gentle folds of 360/n degrees) and two n-gon caps.
/// With `square`, also a square 1 across, 0.01 below the bottom cap.
std::string prism_poly(int n, double height, bool square = false) {
  std::string t = fmt::format("{} 3 0 0\n", 2 * n + (square ? 4 : 0));
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * i / n;
      t += fmt::format("{} {:.17g} {:.17g} {:.17g}\n", k * n + i + 1, std::cos(a), std::sin(a), k * height);
    }
  }
  if (square) {
    t += fmt::format("{} -0.5 -0.5 -0.01\n{} 0.5 -0.5 -0.01\n{} 0.5 0.5 -0.01\n{} -0.5 0.5 -0.01\n",
                     2 * n + 1, 2 * n + 2, 2 * n + 3, 2 * n + 4);
  }
  t += fmt::format("{} 0\n", n + 2 + (square ? 1 : 0));
  if (square) t += fmt::format("1\n4 {} {} {} {}\n", 2 * n + 1, 2 * n + 2, 2 * n + 3, 2 * n + 4);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    t += fmt::format("1\n4 {} {} {} {}\n", i + 1, j + 1, n + j + 1, n + i + 1);
  }
  for (int k = 0; k < 2; ++k) {
    t += fmt::format("1\n{}", n);
    for (int i = 0; i < n; ++i) t += fmt::format(" {}", k * n + i + 1);
    t += "\n";
  }
  return t + "0\n0\n";
}

}  // namespace

TEST(Report, TheFacetsOfACurveComeAfterTheWallsAndGaps2d) {
  // The slot plate of examples/2d: a slot 0.05 wide and a round hole drawn as a 24-gon
  // whose vertices are 0.0313 from their neighbours. The polygon's edges are lfs there, but
  // the slot is what a person calls thin: it is spot 1, and the hole's facets come after
  // every wall and gap, marked.
  Result<Plc2> plc = read_plc2(std::string(DELFS_SOURCE_DIR) + "/examples/2d/slot-plate.poly");
  ASSERT_TRUE(plc.ok());
  const Result<Estimate2dResult> r = estimate_2d(*plc);
  ASSERT_TRUE(r.ok());
  const std::vector<ThinSpot> spots = find_thin_spots_2d(*plc, r->nearest_distance, 10);
  ASSERT_EQ(spots.size(), 10u);
  EXPECT_NEAR(spots[0].reason.value, 0.05, 1e-12);
  EXPECT_FALSE(spots[0].facets);
  const std::string sentence = thin_spot_sentence(spots[0], 2, plc->first_id);
  EXPECT_NE(sentence.find("over 0.6 along x"), std::string::npos) << sentence;
  bool seen_facets = false;
  for (const ThinSpot& s : spots) {
    if (s.facets) {
      seen_facets = true;
      // A hole's edge: both lifted features are among the hole's segments (9-32, 1-based).
      EXPECT_GE(s.between_first.id + 1, 9u);
      EXPECT_GE(s.between_second.id + 1, 9u);
      EXPECT_NEAR(s.reason.value, 0.0313263, 1e-6);
      EXPECT_NE(thin_spot_sentence(s, 2, 1).find("facets of one curve"), std::string::npos);
    } else {
      EXPECT_FALSE(seen_facets) << "a wall after a facet spot";
    }
  }
  EXPECT_TRUE(seen_facets);
  // A corner's spot is named by the wall it faces, not by the corner's own two segments
  // (neighbours bound no gap): the corner (1, 0) is 0.475 from the slot, between the
  // plate's bottom edge (segment 1) and the slot's lower side (segment 3).
  bool corner = false;
  for (const ThinSpot& s : spots) {
    if (s.reason.where.x == 1 && s.reason.where.y == 0) {
      corner = true;
      EXPECT_NEAR(s.reason.value, 0.475, 1e-12);
      EXPECT_EQ(thin_spot_sentence(s, 2, plc->first_id).rfind("between segment 1 and segment 3, width 0.475", 0), 0u)
          << thin_spot_sentence(s, 2, plc->first_id);
    }
  }
  EXPECT_TRUE(corner);
  // Pruned as the complete result allows, or every item queried: the same spots.
  ThinOptions every;
  every.complete = false;
  const std::vector<ThinSpot> all = find_thin_spots_2d(*plc, r->nearest_distance, 10, every);
  ASSERT_EQ(all.size(), spots.size());
  for (std::size_t k = 0; k < spots.size(); ++k) {
    EXPECT_EQ(all[k].item, spots[k].item) << k;
    EXPECT_EQ(all[k].facets, spots[k].facets) << k;
  }
}

TEST(Report, TheStripsOfACylinderAreFacetsNotWalls3d) {
  // A 24-gon prism, 2 across and 6 tall: lfs everywhere on it is about a strip's width or
  // a cap edge's length (0.13 to 0.26), the facets of a cylinder and of its two circles,
  // never its thickness. Every such spot is marked as facets, and the pruned search finds
  // what querying every item finds.
  Result<Plc3> plc = parse_tetgen_poly(prism_poly(24, 6), "prism.poly");
  ASSERT_TRUE(plc.ok()) << plc.error().message;
  ASSERT_FALSE(validate(*plc).has_value());
  build_topology(*plc);
  const Result<Estimate3dResult> r = estimate_3d(*plc);
  ASSERT_TRUE(r.ok());
  const std::vector<ThinItem3> items = thin_items_3d(*r);
  const std::vector<ThinSpot> spots = find_thin_spots_3d(*plc, items, 30);
  ASSERT_GE(spots.size(), 10u);
  for (const ThinSpot& s : spots) {
    EXPECT_LT(s.reason.value, 0.3);
    EXPECT_TRUE(s.facets) << thin_spot_sentence(s, 3, 1);
    EXPECT_NE(thin_spot_sentence(s, 3, 1).find("facets of one curved surface"), std::string::npos);
  }
  // The same prism with a square 0.01 below its bottom cap: a gap, listed first, not facets.
  Result<Plc3> with_gap = parse_tetgen_poly(prism_poly(24, 6, true), "gap.poly");
  ASSERT_TRUE(with_gap.ok()) << with_gap.error().message;
  ASSERT_FALSE(validate(*with_gap).has_value());
  build_topology(*with_gap);
  const Result<Estimate3dResult> g = estimate_3d(*with_gap);
  ASSERT_TRUE(g.ok());
  const std::vector<ThinSpot> gap_spots = find_thin_spots_3d(*with_gap, thin_items_3d(*g), 5);
  ASSERT_FALSE(gap_spots.empty());
  EXPECT_NEAR(gap_spots[0].reason.value, 0.01, 1e-9);
  EXPECT_FALSE(gap_spots[0].facets);
  ThinOptions every;
  every.complete = false;
  const std::vector<ThinSpot> all = find_thin_spots_3d(*plc, items, 30, every);
  ASSERT_EQ(all.size(), spots.size());
  for (std::size_t k = 0; k < spots.size(); ++k) {
    EXPECT_EQ(all[k].reason.value, spots[k].reason.value) << k;
    EXPECT_EQ(all[k].facets, spots[k].facets) << k;
  }
}

TEST(Report, AThinGapIn3dIsOneSpotBetweenItsTwoFaces) {
  const fs::path d = fresh_dir("gap-lfs");
  write(d / "gap.poly", gap_poly());
  ASSERT_EQ(run_delfs("estimate " + (d / "gap.poly").string() + " --no-svg --no-vtu -q", d).code, 0);
  ASSERT_EQ(run_delfs("report " + (d / "gap.lfs.json").string() + " -q --top 3", d).code, 0);
  const json j = json::parse(slurp(d / "gap.report.json"));
  ASSERT_FALSE(j.at("spots").empty());
  const json& top = j.at("spots")[0];
  EXPECT_NEAR(top.at("width").get<double>(), 1e-3, 1e-12);
  const json& between = top.at("between");
  EXPECT_EQ(between[0], (json{{"kind", "face"}, {"id", 7}})) << top.dump();
  EXPECT_EQ(between[1], (json{{"kind", "face"}, {"id", 8}})) << top.dump();
  EXPECT_GT(top.at("merged").get<int>(), 0);
  for (int c = 0; c < 2; ++c) {
    EXPECT_GE(top.at("extent").at("from")[c].get<double>(), 5 - 1e-12);
    EXPECT_LE(top.at("extent").at("to")[c].get<double>(), 5.05 + 1e-12);
  }
  // No other spot is the same gap.
  for (std::size_t k = 1; k < j.at("spots").size(); ++k) {
    EXPECT_NE(j.at("spots")[k].at("between"), between);
    EXPECT_GT(j.at("spots")[k].at("width").get<double>(), 1e-2);
  }
}

namespace {

/// The lfs ranking's top spots against the same ranking with no pruning (every item
/// queried) and against the brute-force minimum of lfs over all items.
void expect_exact_ranking(const std::vector<ThinSpot>& pruned, const std::vector<ThinSpot>& all,
                          double brute_minimum, const std::string& what) {
  ASSERT_FALSE(pruned.empty()) << what;
  // The smallest lfs of all is listed: spot 1, or (between facets of a curve or curved
  // surface) after the walls and gaps.
  double smallest = INFINITY;
  for (const ThinSpot& s : pruned) smallest = std::min(smallest, s.reason.value);
  EXPECT_EQ(smallest, brute_minimum) << what;
  if (!pruned[0].facets && pruned[0].reason.value != brute_minimum) {
    EXPECT_TRUE(pruned.back().facets && pruned.back().reason.value == brute_minimum) << what;
  }
  ASSERT_EQ(pruned.size(), all.size()) << what;
  for (std::size_t k = 0; k < pruned.size(); ++k) {
    EXPECT_EQ(pruned[k].item, all[k].item) << what << " spot " << k;
    EXPECT_EQ(pruned[k].reason.value, all[k].reason.value) << what << " spot " << k;
    EXPECT_EQ(pruned[k].merged, all[k].merged) << what << " spot " << k;
    EXPECT_EQ(pruned[k].between_first, all[k].between_first) << what << " spot " << k;
    EXPECT_EQ(pruned[k].between_second, all[k].between_second) << what << " spot " << k;
    EXPECT_EQ(pruned[k].facets, all[k].facets) << what << " spot " << k;
    // Walls and gaps thinnest first, then the facets, thinnest first.
    if (k > 0 && pruned[k - 1].facets == pruned[k].facets) {
      EXPECT_LE(pruned[k - 1].reason.value, pruned[k].reason.value) << what;
    }
    if (k > 0) EXPECT_FALSE(pruned[k - 1].facets && !pruned[k].facets) << what;
  }
}

}  // namespace

TEST(Report, RankingByLfsIsExactOnSeededRandomInputs2d) {
  using namespace delfs::testing;
  for (const Family2d family : {Family2d::kFan, Family2d::kNearlyTouching, Family2d::kFreePoints,
                                Family2d::kGrid, Family2d::kRandomSegments, Family2d::kRectilinear}) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const Plc2 plc = random_plc_2d(family, seed);
      const Result<Estimate2dResult> r = estimate_2d(plc);
      ASSERT_TRUE(r.ok());
      const std::string what = fmt::format("{} seed {}", family_name(family), seed);
      const double smallest = smallest_lfs_at_points(plc);
      expect_exact_ranking(find_thin_spots_2d(plc, r->nearest_distance, 5),
                           find_thin_spots_2d(plc, r->nearest_distance, 5, {ThinRanking::kLfs, false}),
                           smallest, what);
    }
  }
}

TEST(Report, RankingByLfsIsExactOnSeededRandomInputs3d) {
  using namespace delfs::testing;
  for (const Family3d family : {Family3d::kDihedral, Family3d::kParallel, Family3d::kNonConvex,
                                Family3d::kHoles, Family3d::kFreeSegments}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      Plc3 plc = random_plc_3d(family, seed);
      build_topology(plc);
      const Result<Estimate3dResult> r = estimate_3d(plc);
      ASSERT_TRUE(r.ok());
      const std::string what = fmt::format("{} seed {}", family_name(family), seed);
      const std::vector<ThinItem3> items = thin_items_3d(*r);
      const Oracle oracle(plc);
      double smallest = INFINITY;
      for (const ThinItem3& s : items) smallest = std::min(smallest, oracle.lfs(s.a, s.b).value);
      expect_exact_ranking(find_thin_spots_3d(plc, items, 5),
                           find_thin_spots_3d(plc, items, 5, {ThinRanking::kLfs, false}), smallest, what);
    }
  }
}

/// The top spot of every real 2D file and of the small real 3D files is the brute-force
/// global minimum of lfs (3D: over the subsegments; 2D: over the input points, where the
/// minimum over the segments is attained).
TEST(ReportRealFiles, TheGlobalMinimumOfLfsIsListedAndWallsComeFirst) {
  // Spot 1 is the thinnest wall or gap; the smallest lfs of all is spot 1 too, unless it
  // lies between facets of a curve, when it is the last spot (report.h).
  auto listed = [](const std::vector<ThinSpot>& spots, double smallest) {
    double least = INFINITY;
    for (const ThinSpot& s : spots) least = std::min(least, s.reason.value);
    return least == smallest &&
           (spots[0].reason.value == smallest || (spots.back().facets && spots.back().reason.value == smallest));
  };
  DELFS_NEEDS_REAL_FILES();
  for (const char* name : {"A.poly", "box.poly", "double_hex.poly", "double_hex3.poly", "face.poly",
                           "fish-and-rectangle.poly", "la.poly", "spiral.node", "square_circle_hole.poly"}) {
    Result<Plc2> plc = read_plc2(kData + "/2d/" + name);
    ASSERT_TRUE(plc.ok()) << name;
    const Result<Estimate2dResult> r = estimate_2d(*plc);
    ASSERT_TRUE(r.ok()) << name;
    const double smallest = smallest_lfs_at_points(*plc);
    const std::vector<ThinSpot> spots = find_thin_spots_2d(*plc, r->nearest_distance, 5);
    ASSERT_FALSE(spots.empty()) << name;
    EXPECT_TRUE(listed(spots, smallest)) << name << ": smallest lfs " << smallest;
  }
  // (Not step.off: its near-duplicate vertices take Algorithm 4 to millions of vertices.)
  for (const char* name : {"cube.off", "cubes.off", "L.smesh", "bar2.poly", "schoenhardt.poly",
                           "example.poly"}) {
    Result<Plc3> plc = read_plc3(kData + "/3d/" + name);
    ASSERT_TRUE(plc.ok()) << name;
    build_topology(*plc);
    const Result<Estimate3dResult> r = estimate_3d(*plc);
    ASSERT_TRUE(r.ok()) << name;
    const std::vector<ThinItem3> items = thin_items_3d(*r);
    const Oracle oracle(*plc);
    double smallest = INFINITY;
    for (const ThinItem3& s : items) smallest = std::min(smallest, oracle.lfs(s.a, s.b).value);
    const std::vector<ThinSpot> spots = find_thin_spots_3d(*plc, items, 5);
    ASSERT_FALSE(spots.empty()) << name;
    EXPECT_TRUE(listed(spots, smallest)) << name << ": smallest lfs " << smallest;
  }
}

TEST(Plot, TwoDimensionalPlotHasAMarkerPerPointAndBothBounds) {
  const fs::path d = fresh_dir("plot2d");
  write(d / "fan.poly", fan_poly());
  ASSERT_EQ(run_delfs("estimate " + (d / "fan.poly").string() + " --no-svg -q", d).code, 0);
  const CliRun r = run_delfs("check " + (d / "fan.poly").string() + " " +
                                 (d / "fan.1.node").string() + " --plot " + (d / "p.svg").string(), d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + (d / "p.svg").string()), std::string::npos);
  const std::string svg = slurp(d / "p.svg");
  EXPECT_TRUE(well_formed_xml(d / "p.svg"));
  EXPECT_EQ(count(svg, "<circle class=\"item"), 10u);
  EXPECT_EQ(count(svg, "class=\"item fail\""), 0u);
  EXPECT_EQ(count(svg, "<line class=\"bound\""), 2u);
  EXPECT_NE(svg.find(">1/2<"), std::string::npos);
  EXPECT_NE(svg.find(">sqrt(2)<"), std::string::npos);
}

TEST(Plot, ThreeDimensionalPlotHasTwoPanelsOfSubsegments) {
  const fs::path d = fresh_dir("plot3d");
  ASSERT_EQ(run_delfs("example three-squares -q -o " + d.string(), d).code, 0);
  ASSERT_EQ(run_delfs("estimate " + (d / "three-squares.poly").string() + " --no-svg -q", d).code, 0);
  const CliRun r = run_delfs("check " + (d / "three-squares.poly").string() + " " +
                                 (d / "three-squares.1.node").string() + " --plot " +
                                 (d / "p.svg").string(), d);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::size_t subsegments =
      json::parse(slurp(d / "three-squares.lfs.json")).at("subsegments").size();
  const std::string svg = slurp(d / "p.svg");
  EXPECT_TRUE(well_formed_xml(d / "p.svg"));
  EXPECT_EQ(count(svg, "<g class=\"panel\""), 2u);
  EXPECT_EQ(count(svg, "<circle class=\"item"), 2 * subsegments);
  EXPECT_EQ(count(svg, "class=\"item fail\""), 0u);
  EXPECT_EQ(count(svg, "<line class=\"bound\""), 4u);
  for (const char* label : {">1/16<", ">sqrt(2)<", ">1/4<", ">5/3<"}) {
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  }
}

TEST(Plot, FailingPointsAreRed) {
  Result<Plc2> plc = parse_triangle_poly(fan_poly(), "fan.poly");
  ASSERT_TRUE(plc.ok());
  // A vertex 1e-6 from the apex makes N(apex) far below lfs(apex)/2: that point fails.
  std::vector<Point2> vertices = plc->points;
  vertices.push_back({1e-6, 0});
  const CheckReport2d report = check_2d(*plc, vertices);
  ASSERT_FALSE(report.all_hold());
  std::size_t failing = 0;
  for (std::size_t i = 0; i < report.estimates.size(); ++i) {
    const double ratio = report.estimates[i] / report.lfs[i];
    if (ratio < 0.5 * (1 - kCheckSlack) || ratio > std::sqrt(2.0) * (1 + kCheckSlack)) ++failing;
  }
  ASSERT_GE(failing, 1u);
  const std::string svg = ratio_plot_svg_2d(report);
  EXPECT_EQ(count(svg, "<circle class=\"item"), plc->points.size());
  EXPECT_EQ(count(svg, "class=\"item fail\""), failing);
  EXPECT_EQ(count(svg, "fill=\"red\""), failing);
}

TEST(Progress, PlainLinesInALogAndNothingWhenQuietOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path d = fresh_dir("progress");
  // wedge-1 takes about a minute; the time limit stops it after a few seconds (exit 3),
  // long enough for the first progress line (after about a second).
  const std::string input = kData + "/3d/wedge-1.smesh";
  const CliRun r = run_delfs("estimate " + input + " -o " + d.string() + " --no-svg --time-limit 4", d);
  EXPECT_EQ(r.code, 3) << r.err;
  const std::regex line(R"(delfs: (0|1a|1b|2a|2b): [0-9]+ vertices, [0-9]+ queued, [0-9]+ vertices/s, [0-9.]+ s\n)");
  EXPECT_TRUE(std::regex_search(r.err, line)) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  const CliRun q =
      run_delfs("estimate " + input + " -o " + d.string() + " --no-svg --time-limit 2 -q", d);
  EXPECT_EQ(q.code, 3);
  EXPECT_TRUE(q.out.empty()) << q.out;
  // Only the budget's one-sentence stop notice, no progress line.
  EXPECT_FALSE(std::regex_search(q.err, line)) << q.err;
  EXPECT_EQ(q.err.find("queued"), std::string::npos) << q.err;
}

TEST(Progress, OneUpdatingLineOnATerminalOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  ASSERT_TRUE(fs::exists("/usr/bin/script")) << "util-linux's script is needed for a pseudo-terminal";
  const fs::path d = fresh_dir("tty");
  const std::string inner = std::string(DELFS_BINARY) + " estimate " + kData +
                            "/3d/wedge-1.smesh -o " + d.string() + " --no-svg --time-limit 3";
  const std::string cmd = "script -qfec '" + inner + "' /dev/null >" + (d / "tty.txt").string() +
                          " 2>&1 </dev/null";
  std::system(cmd.c_str());
  const std::string text = slurp(d / "tty.txt");
  // The line is rewritten in place: carriage return, the line, clear to its end.
  const std::regex updating("\r" R"(delfs: (0|1a|1b|2a|2b): [0-9]+ vertices)");
  EXPECT_TRUE(std::regex_search(text, updating)) << text;
  EXPECT_NE(text.find("\033[K"), std::string::npos);
}
