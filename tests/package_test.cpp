// SPDX-License-Identifier: GPL-3.0-or-later
// The library's front door and package surface: the version header, load_plc2/3 (read,
// merge, validate), the set of output files of a run as a library call (outputs.h), and the
// "read" record of NAME.lfs.json that `delfs report` reads (with old files, which lack it,
// still read from their saved command line).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "test_files.h"
#include "delfs/delfs.h"
#include "delfs/run_plan.h"

namespace fs = std::filesystem;
using namespace delfs;
using nlohmann::json;

namespace {

const std::string kSource = DELFS_SOURCE_DIR;

using delfs_test::slurp;

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// A fresh folder per test and process (the tests run as parallel processes).
fs::path fresh_dir(const std::string& name) {
  return delfs_test::fresh_dir("delfs_package_test", name);
}

struct CliRun {
  int code = -1;
  std::string out, err;
};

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

/// A unit square in the plane z = 0 as two OFF triangles: without --merge-coplanar it has 5
/// segments (the diagonal is one), merged it is one face with 4.
constexpr const char* kSquareOff =
    "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";

std::vector<std::string> suffixes(const std::vector<OutputFile>& files) {
  std::vector<std::string> out;
  for (const OutputFile& f : files) out.push_back(f.suffix);
  return out;
}

}  // namespace

TEST(Version, HeaderMacrosAgreeWithTheString) {
  EXPECT_EQ(std::string(DELFS_VERSION_STRING),
            std::to_string(DELFS_VERSION_MAJOR) + "." + std::to_string(DELFS_VERSION_MINOR) + "." +
                std::to_string(DELFS_VERSION_PATCH));
  EXPECT_STREQ(kVersionString, DELFS_VERSION_STRING);
}

TEST(Version, CommandLineAndJsonReportTheHeadersVersion) {
  const fs::path d = fresh_dir("version");
  const CliRun v = run_delfs("--version", d);
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out, std::string("delfs ") + DELFS_VERSION_STRING + "\n");
  ASSERT_EQ(run_delfs("estimate " + kSource + "/examples/2d/comb.poly -o " + d.string() +
                          " --no-svg --no-vtu -q",
                      d).code,
            0);
  const json j = json::parse(slurp(d / "comb.lfs.json"));
  EXPECT_EQ(j.at("delfs"), DELFS_VERSION_STRING);
  ASSERT_EQ(run_delfs("report " + (d / "comb.lfs.json").string() + " -q", d).code, 0);
  EXPECT_EQ(json::parse(slurp(d / "comb.report.json")).at("delfs"), DELFS_VERSION_STRING);
}

TEST(Load, ReadsAndValidatesA2dFile) {
  LoadTimes times;
  const Result<Plc2> plc = load_plc2(kSource + "/examples/2d/comb.poly", {}, &times);
  ASSERT_TRUE(plc.ok()) << format_error(plc.error());
  EXPECT_GT(plc->segments.size(), 0u);
  EXPECT_GE(times.seconds_read, 0);
}

TEST(Load, ReturnsTheReadersErrorForAMissingFile) {
  const Result<Plc3> plc = load_plc3("/nonexistent/x.off");
  ASSERT_FALSE(plc.ok());
  EXPECT_EQ(plc.error().kind, PlcError::kCannotOpen);
}

TEST(Load, ReturnsTheValidationErrorForAnInvalidPlc) {
  const fs::path d = fresh_dir("invalid");
  // Two segments crossing at (0.5, 0.5).
  spit(d / "cross.poly", "4 2 0 0\n1 0 0\n2 1 1\n3 1 0\n4 0 1\n2 0\n1 1 2\n2 3 4\n0\n");
  const Result<Plc2> plc = load_plc2((d / "cross.poly").string());
  ASSERT_FALSE(plc.ok());
  EXPECT_EQ(plc.error().kind, PlcError::kSegmentsCross) << format_error(plc.error());
}

TEST(Load, MergesCoplanarFacesWhenAsked) {
  const fs::path d = fresh_dir("merge");
  spit(d / "square.off", kSquareOff);
  const Result<Plc3> plain = load_plc3((d / "square.off").string());
  ASSERT_TRUE(plain.ok()) << format_error(plain.error());
  EXPECT_EQ(plain->faces.size(), 2u);
  EXPECT_EQ(plain->segments.size(), 5u);
  ReadOptions merge;
  merge.merge_coplanar = true;
  const Result<Plc3> merged = load_plc3((d / "square.off").string(), merge);
  ASSERT_TRUE(merged.ok()) << format_error(merged.error());
  EXPECT_EQ(merged->faces.size(), 1u);
  EXPECT_EQ(merged->segments.size(), 4u);
  // Topology is built: the face knows its segments.
  EXPECT_EQ(merged->faces[0].segments.size(), 4u);
}

TEST(Load, DispatchesOnTheDimension) {
  const Result<AnyPlc> two = load_plc(kSource + "/examples/2d/comb.poly");
  ASSERT_TRUE(two.ok());
  EXPECT_TRUE(std::holds_alternative<Plc2>(*two));
  const Result<AnyPlc> three = load_plc(kSource + "/examples/3d/pyramid.poly");
  ASSERT_TRUE(three.ok());
  EXPECT_TRUE(std::holds_alternative<Plc3>(*three));
  EXPECT_FALSE(load_plc("/nonexistent/x.poly").ok());
}

TEST(Outputs, DefaultSetOfA2dRun) {
  const Result<Plc2> plc = load_plc2(kSource + "/examples/2d/comb.poly");
  ASSERT_TRUE(plc.ok());
  const Result<Estimate2dResult> r = estimate_2d(*plc);
  ASSERT_TRUE(r.ok());
  RunInfo info;
  info.timings = false;
  EXPECT_EQ(suffixes(run_outputs_2d(*plc, *r, {}, info)),
            (std::vector<std::string>{".1.node", ".1.ele", ".1.edge", ".svg", ".png", ".html", ".vtu",
                                      ".lfs.json"}));
  // The viewer only up to viewer_triangles triangles (comb's Delaunay mesh has more than 10).
  OutputOptions few;
  few.viewer_triangles = 10;
  EXPECT_EQ(suffixes(run_outputs_2d(*plc, *r, few, info)),
            (std::vector<std::string>{".1.node", ".1.ele", ".1.edge", ".svg", ".png", ".vtu", ".lfs.json"}));
  OutputOptions tetgen;
  tetgen.svg = false;
  tetgen.vtu = false;
  tetgen.png = false;
  tetgen.html = false;
  tetgen.sizing = "tetgen";
  EXPECT_EQ(suffixes(run_outputs_2d(*plc, *r, tetgen, info)),
            (std::vector<std::string>{".1.node", ".1.ele", ".1.edge", ".1.poly", ".1.mtr", ".1.area",
                                      ".lfs.json"}));
}

TEST(Outputs, ThreeDimensionalPicturesNeedSnapshotsAndFewFaces) {
  const Result<Plc3> plc = load_plc3(kSource + "/examples/3d/pyramid.poly");
  ASSERT_TRUE(plc.ok());
  OutputOptions outputs;
  Estimate3dOptions options;
  request_output_data(*plc, outputs, options);
  EXPECT_TRUE(writes_face_pictures(*plc, outputs));
  EXPECT_TRUE(options.keep_snapshots);
  EXPECT_TRUE(options.keep_tetrahedra);  // NAME.vtu's sizing uses the tetrahedra
  outputs.picture_faces = plc->faces.size() - 1;
  outputs.vtu = false;
  request_output_data(*plc, outputs, options);
  EXPECT_FALSE(writes_face_pictures(*plc, outputs));
  EXPECT_FALSE(options.keep_snapshots);
  EXPECT_FALSE(options.keep_tetrahedra);
  const Result<Estimate3dResult> r = estimate_3d(*plc, options);
  ASSERT_TRUE(r.ok());
  const std::vector<std::string> s = suffixes(run_outputs_3d(*plc, *r, outputs, RunInfo{}));
  EXPECT_EQ(s, (std::vector<std::string>{".1.node", ".1.edge", ".1.face", ".overview.svg", ".png",
                                         ".html", ".lfs.json"}));
}

// The library call writes what the command line writes, byte for byte.
TEST(Outputs, LibraryCallWritesTheCommandLinesFiles) {
  const fs::path d = fresh_dir("same");
  const std::string input = kSource + "/examples/3d/three-squares.poly";
  const std::string args = "estimate " + input + " -o " + (d / "cli").string() +
                           " --snapshots --sizing gmsh -q";
  ASSERT_EQ(run_delfs(args, d).code, 0);

  const Result<Plc3> plc = load_plc3(input);
  ASSERT_TRUE(plc.ok());
  OutputOptions outputs;
  outputs.snapshots = true;
  outputs.sizing = "gmsh";
  Estimate3dOptions options;
  request_output_data(*plc, outputs, options);
  const Result<Estimate3dResult> r = estimate_3d(*plc, options);
  ASSERT_TRUE(r.ok());
  RunInfo info;
  info.input = input;
  info.command_line = args;
  info.timings = false;
  // The run plan's record (run_plan.h) of the same options, as the command line writes it.
  RunPlan plan;
  plan.input = input;
  plan.outputs = outputs;
  info.plan_json = plan_json(plan);
  const std::vector<OutputFile> files = run_outputs_3d(*plc, *r, outputs, info);
  const WrittenFiles written =
      write_output_files(output_base(input, (d / "lib").string()), files);
  ASSERT_TRUE(written.error.empty()) << written.error;
  ASSERT_EQ(written.paths.size(), files.size());
  std::size_t compared = 0;
  for (const OutputFile& f : files) {
    const fs::path cli = d / "cli" / ("three-squares" + f.suffix);
    ASSERT_TRUE(fs::exists(cli)) << cli;
    EXPECT_EQ(slurp(cli), slurp(d / "lib" / ("three-squares" + f.suffix))) << f.suffix;
    ++compared;
  }
  EXPECT_GT(compared, 20u);  // mesh, overview, sizing, per-step and per-face files
}

TEST(Outputs, UnwritableFolderIsOneSentence) {
  const WrittenFiles w =
      write_output_files("/dev/null/sub/name",
                         {{".txt", OutputKind::kMesh, [](OutputStream& out) { out.write("x"); }}});
  EXPECT_TRUE(w.paths.empty());
  EXPECT_NE(w.error.find("cannot create output folder /dev/null/sub"), std::string::npos)
      << w.error;
}

TEST(ReadRecord, EstimateRecordsHowItReadTheInput) {
  const fs::path d = fresh_dir("record");
  spit(d / "square.off", kSquareOff);
  ASSERT_EQ(run_delfs("estimate " + (d / "square.off").string() +
                          " --merge-coplanar --weld-tolerance 0.25 --no-svg --no-vtu -q",
                      d).code,
            0);
  const json j = json::parse(slurp(d / "square.lfs.json"));
  ASSERT_TRUE(j.contains("read"));
  EXPECT_EQ(j["read"]["merge_coplanar"], true);
  EXPECT_EQ(j["read"]["weld_tolerance"], 0.25);
  EXPECT_EQ(j["read"]["strict"], false);
  EXPECT_EQ(j["read"]["planarity_tolerance"], 1e-8);
  EXPECT_EQ(j.at("counts").at("input_segments"), 4);
}

// `report` follows the "read" record, not the saved command line: a result of the unmerged
// square (5 segments) read back merged (4 segments) names a segment that does not exist.
TEST(ReadRecord, ReportReadsTheInputAsTheRecordSays) {
  const fs::path d = fresh_dir("report-record");
  spit(d / "square.off", kSquareOff);
  ASSERT_EQ(run_delfs("estimate " + (d / "square.off").string() + " --no-svg --no-vtu -q", d).code,
            0);
  const fs::path result = d / "square.lfs.json";
  json j = json::parse(slurp(result));
  ASSERT_EQ(j.at("read").at("merge_coplanar"), false);
  ASSERT_EQ(run_delfs("report " + result.string() + " -q", d).code, 0);

  j["read"]["merge_coplanar"] = true;  // the command line still has no --merge-coplanar
  spit(result, j.dump(1));
  const CliRun merged = run_delfs("report " + result.string() + " -q", d);
  EXPECT_EQ(merged.code, 2);
  EXPECT_NE(merged.err.find("does not name a segment"), std::string::npos) << merged.err;

  j["read"]["merge_coplanar"] = "yes";
  spit(result, j.dump(1));
  const CliRun bad = run_delfs("report " + result.string() + " -q", d);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("\"read\" record"), std::string::npos) << bad.err;
}

// Files written before the "read" record keep working: the options come from the saved
// command line, as before.
TEST(ReadRecord, OldResultsAreReadFromTheirCommandLine) {
  const fs::path d = fresh_dir("report-old");
  spit(d / "square.off", kSquareOff);
  ASSERT_EQ(run_delfs("estimate " + (d / "square.off").string() + " --no-svg --no-vtu -q", d).code,
            0);
  const fs::path result = d / "square.lfs.json";
  json j = json::parse(slurp(result));
  j.erase("read");  // as written before the "read" and "plan" records
  j.erase("plan");
  spit(result, j.dump(1));
  ASSERT_EQ(run_delfs("report " + result.string() + " -q", d).code, 0);

  j["options"] = j["options"].get<std::string>() + " --merge-coplanar";
  spit(result, j.dump(1));
  const CliRun merged = run_delfs("report " + result.string() + " -q", d);
  EXPECT_EQ(merged.code, 2);
  EXPECT_NE(merged.err.find("does not name a segment"), std::string::npos) << merged.err;
}

// A merged result reported with the record alone (no options on the command line) gives the
// same spots as with both.
TEST(ReadRecord, MergedResultReportsTheSameWithoutItsCommandLine) {
  const fs::path d = fresh_dir("report-merged");
  spit(d / "square.off", kSquareOff);
  ASSERT_EQ(run_delfs("estimate " + (d / "square.off").string() +
                          " --merge-coplanar --no-svg --no-vtu -q",
                      d).code,
            0);
  const fs::path result = d / "square.lfs.json";
  ASSERT_EQ(run_delfs("report " + result.string() + " -q --json " + (d / "a.json").string(), d).code,
            0);
  json j = json::parse(slurp(result));
  j["options"] = "";
  spit(result, j.dump(1));
  ASSERT_EQ(run_delfs("report " + result.string() + " -q --json " + (d / "b.json").string(), d).code,
            0);
  const json a = json::parse(slurp(d / "a.json")), b = json::parse(slurp(d / "b.json"));
  EXPECT_EQ(a.at("spots"), b.at("spots"));
  EXPECT_FALSE(a.at("spots").empty());
}
