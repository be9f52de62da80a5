// SPDX-License-Identifier: GPL-3.0-or-later
// The command-line tool end to end: outputs, exit codes, messages, nothing written on error.
#include <gtest/gtest.h>

#include "test_files.h"
#include "test_data.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun run_delfs(const std::string& args) {
  // Tests run in parallel processes: each gets its own capture files.
  const fs::path dir = fs::temp_directory_path() / "delfs_cli_test" / std::to_string(getpid());
  fs::create_directories(dir);
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const std::string cmd = std::string(DELFS_BINARY) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

fs::path fresh_dir(const std::string& name) {
  return delfs_test::fresh_dir("delfs_cli_test", name);
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

const std::string kData = delfs_test::data_dir();

TEST(Cli, EstimateWritesAllOutputsAndCheckPassesOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path d = fresh_dir("estimate");
  CliRun r = run_delfs("estimate " + kData + "/2d/A.poly -o " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* suffix : {".1.node", ".1.ele", ".1.edge", ".lfs.json", ".svg"}) {
    EXPECT_TRUE(fs::exists(d / (std::string("A") + suffix))) << suffix;
  }
  EXPECT_NE(r.out.find("wrote"), std::string::npos);
  std::ifstream in(d / "A.lfs.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "complete");
  EXPECT_EQ(j["points"].size(), 29u);
  EXPECT_EQ(j["points"][0]["id"], 1);  // A.poly numbers from 1
  EXPECT_GT(j["points"][0]["estimate"].get<double>(), 0);
  EXPECT_EQ(j["counts"]["input_points"], 29);

  CliRun c = run_delfs("check " + kData + "/2d/A.poly " + (d / "A.1.node").string());
  EXPECT_EQ(c.code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("holds"), std::string::npos) << c.out;
}

TEST(Cli, CheckFailsOnAnUnrefinedResult) {
  // Two nearly touching segments: the input points alone are no estimate (N >> lfs).
  const fs::path d = fresh_dir("check_fail");
  write(d / "t.poly", "4 2 0 0\n1 0 0\n2 1 0\n3 0.5 0.001\n4 0.5 1\n2 0\n1 1 2\n2 3 4\n0\n");
  write(d / "t.1.node", "4 2 0 0\n1 0 0\n2 1 0\n3 0.5 0.001\n4 0.5 1\n");
  CliRun c = run_delfs("check " + (d / "t.poly").string() + " " + (d / "t.1.node").string());
  EXPECT_EQ(c.code, 1) << c.out << c.err;
  EXPECT_NE(c.out.find("FAILS"), std::string::npos) << c.out;
  // Our own result for the same input passes.
  CliRun e = run_delfs("estimate -q " + (d / "t.poly").string());
  ASSERT_EQ(e.code, 0) << e.err;
  CliRun c2 = run_delfs("check " + (d / "t.poly").string() + " " + (d / "t.1.node").string());
  EXPECT_EQ(c2.code, 0) << c2.out;
}

TEST(Cli, BadInputIsOneSentenceExitTwoNothingWritten) {
  const fs::path d = fresh_dir("bad");
  write(d / "cross.poly", "4 2 0 0\n1 0 0\n2 1 1\n3 0 1\n4 1 0\n2 0\n1 1 2\n2 3 4\n0\n");
  CliRun r = run_delfs("estimate " + (d / "cross.poly").string() + " -o " + (d / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cross.poly:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cross"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_FALSE(fs::exists(d / "cross.1.node"));
}

TEST(Cli, MissingFileAndBadUsageExitTwo) {
  EXPECT_EQ(run_delfs("estimate /nonexistent/x.poly").code, 2);
  EXPECT_EQ(run_delfs("estimate").code, 2);
  EXPECT_EQ(run_delfs("frobnicate").code, 2);
  EXPECT_EQ(run_delfs("estimate " + kData + "/2d/A.poly --algorithm fast").code, 2);
}

TEST(Cli, BadSizeKnobsAreOneSentenceExitTwo) {
  const fs::path d = fresh_dir("knobs");
  const std::string comb = std::string(DELFS_SOURCE_DIR) + "/examples/2d/comb.poly -q -o " + d.string();
  // A number below its range: the run plan's wording, not a range up to the largest double.
  const CliRun negative = run_delfs("estimate " + comb + " --hmin -1");
  EXPECT_EQ(negative.code, 2);
  EXPECT_NE(negative.err.find("--hmin: must be 0 or more, not '-1'"), std::string::npos) << negative.err;
  EXPECT_EQ(negative.err.find("179769"), std::string::npos) << negative.err;
  const CliRun zero = run_delfs("estimate " + comb + " --size-scale 0");
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("--size-scale: must be positive, not '0'"), std::string::npos) << zero.err;
  // Each knob fine on its own, wrong together: error bad-option, naming both.
  const CliRun crossed = run_delfs("estimate " + comb + " --hmin 0.2 --hmax 0.1");
  EXPECT_EQ(crossed.code, 2);
  EXPECT_NE(crossed.err.find("hmax (0.1) is below hmin (0.2)"), std::string::npos) << crossed.err;
  EXPECT_FALSE(fs::exists(d / "comb.lfs.json"));
}

TEST(Cli, RuppertRefusesAcuteInputWithClearMessageOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path d = fresh_dir("ruppert");
  CliRun r = run_delfs("estimate --algorithm ruppert " + kData + "/2d/la.poly -o " + d.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("degrees"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::is_empty(d));
  CliRun forced = run_delfs("estimate --algorithm ruppert --force " + kData +
                         "/2d/double_hex3.poly -o " + d.string());
  EXPECT_EQ(forced.code, 0) << forced.err;
}

TEST(Cli, VertexBudgetExitsThreeWithPartialResultOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path d = fresh_dir("budget");
  CliRun r = run_delfs("estimate --max-vertices 40 " + kData + "/2d/la.poly -o " + d.string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("vertex budget of 40"), std::string::npos) << r.err;
  std::ifstream in(d / "la.lfs.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["partial"], true);
  EXPECT_EQ(j["status"], "vertex-budget");
}

TEST(Cli, DefaultOutputGoesBesideTheInputOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path d = fresh_dir("beside");
  fs::copy_file(kData + "/2d/box.poly", d / "box.poly");
  CliRun r = run_delfs("estimate -q " + (d / "box.poly").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "box.1.node"));
  EXPECT_TRUE(r.out.empty()) << r.out;  // --quiet
}

TEST(Cli, OutputIsDeterministicOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b");
  ASSERT_EQ(run_delfs("estimate -q " + kData + "/2d/face.poly -o " + a.string()).code, 0);
  ASSERT_EQ(run_delfs("estimate -q " + kData + "/2d/face.poly -o " + b.string()).code, 0);
  for (const char* f : {"face.1.node", "face.1.ele", "face.1.edge", "face.svg"}) {
    std::ifstream x(a / f), y(b / f);
    std::stringstream sx, sy;
    sx << x.rdbuf();
    sy << y.rdbuf();
    EXPECT_EQ(sx.str(), sy.str()) << f;
  }
}

TEST(Cli, ExampleThenEstimate3dThenCheck) {
  const fs::path d = fresh_dir("three_squares");
  CliRun e = run_delfs("example three-squares -o " + d.string());
  ASSERT_EQ(e.code, 0) << e.err;
  ASSERT_TRUE(fs::exists(d / "three-squares.poly"));
  CliRun r = run_delfs("estimate " + (d / "three-squares.poly").string() + " --snapshots");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("vertices after each step: 0: 12 1a: 36"), std::string::npos) << r.out;
  for (const char* suffix : {".1.node", ".1.edge", ".1.face", ".lfs.json", ".overview.svg",
                             ".step-0.svg", ".step-2b.svg", ".face-1.step-0.svg", ".face-3.step-2b.svg",
                             ".step-1b.node", ".step-1b.edge", ".step-1b.face"}) {
    EXPECT_TRUE(fs::exists(d / (std::string("three-squares") + suffix))) << suffix;
  }
  std::ifstream in(d / "three-squares.lfs.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["dimension"], 3);
  EXPECT_EQ(j["steps"].size(), 5u);
  EXPECT_EQ(j["steps"][0]["vertices"], 12);
  EXPECT_EQ(j["status"], "complete");
  CliRun c = run_delfs("check " + (d / "three-squares.poly").string() + " " +
                       (d / "three-squares.1.node").string());
  EXPECT_EQ(c.code, 0) << c.out << c.err;
  EXPECT_NE(c.out.find("|s| <= 5/3 lfs"), std::string::npos) << c.out;
  // The Step 0 snapshot (the input points alone) is no estimate: the check fails.
  CliRun c0 = run_delfs("check " + (d / "three-squares.poly").string() + " " +
                        (d / "three-squares.step-0.node").string());
  EXPECT_EQ(c0.code, 1) << c0.out << c0.err;
}

TEST(Cli, Estimate3dStepTwoAHalvesIsSmaller) {
  const fs::path d = fresh_dir("halves");
  ASSERT_EQ(run_delfs("example pyramid -q -o " + d.string()).code, 0);
  ASSERT_EQ(run_delfs("estimate -q --no-svg " + (d / "pyramid.poly").string()).code, 0);
  std::ifstream a(d / "pyramid.lfs.json");
  const std::size_t fourths = nlohmann::json::parse(a)["counts"]["vertices"];
  ASSERT_EQ(run_delfs("estimate -q --no-svg --step2a halves " + (d / "pyramid.poly").string()).code, 0);
  std::ifstream b(d / "pyramid.lfs.json");
  const std::size_t halves = nlohmann::json::parse(b)["counts"]["vertices"];
  EXPECT_LT(halves, fourths);
  EXPECT_EQ(run_delfs("check -q " + (d / "pyramid.poly").string() + " " + (d / "pyramid.1.node").string()).code, 0);
}

TEST(Cli, RealOffFileAndRejectedOnesOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path d = fresh_dir("off");
  CliRun r = run_delfs("estimate -q " + kData + "/3d/cube.off -o " + d.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(run_delfs("check -q " + kData + "/3d/cube.off " + (d / "cube.1.node").string()).code, 0);
  CliRun bad = run_delfs("estimate " + kData + "/3d/degtri_four.off -o " + d.string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("zero area"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(d / "degtri_four.1.node"));
  CliRun mpi = run_delfs("estimate " + kData + "/3d/mpi.off -o " + d.string());
  EXPECT_EQ(mpi.code, 2);
  EXPECT_NE(mpi.err.find("not planar"), std::string::npos) << mpi.err;
}

TEST(Cli, Budget3dNamesTheStep) {
  const fs::path d = fresh_dir("budget3d");
  ASSERT_EQ(run_delfs("example wheel -q -o " + d.string()).code, 0);
  CliRun r = run_delfs("estimate --max-vertices 300 " + (d / "wheel.poly").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("Step 1b"), std::string::npos) << r.err;
  std::ifstream in(d / "wheel.lfs.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["partial"], true);
  EXPECT_EQ(j["stopped_in_step"], "1b");
}

// A binary STL triangle 3.3e22 long with a 1-long edge (the fuzzer's find): the face's
// rounded plane merges two of its points, a precision stop in Step 0 with exit code 3 and
// the Delaunay estimate N(q0) written, marked partial.
TEST(Cli, PrecisionStopInStep0ExitsThree) {
  const fs::path d = fresh_dir("precision3d");
  CliRun r = run_delfs("estimate " + std::string(DELFS_SOURCE_DIR) + "/tests/data/regress/far-triangle.stl -o " + d.string());
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("points 1 and 2 of face 0 round onto one point in the face's plane in Step 0"),
            std::string::npos) << r.err;
  std::ifstream in(d / "far-triangle.lfs.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["partial"], true);
  EXPECT_EQ(j["status"], "precision-limit");
  EXPECT_EQ(j["stopped_in_step"], "0");
}

TEST(Cli, UnknownExampleIsRefused) {
  CliRun r = run_delfs("example teapot");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("three-squares"), std::string::npos) << r.err;
}

}  // namespace
