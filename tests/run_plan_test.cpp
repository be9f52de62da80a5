// SPDX-License-Identifier: GPL-3.0-or-later
// The run plan (run_plan.h): its options table, its JSON record read back exactly, and
// execute() as every front runs it: the same files as the outputs of the result it returns,
// what it keeps, a cancel, a write failure.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "test_files.h"
#include "delfs/examples.h"
#include "delfs/load.h"
#include "delfs/run_plan.h"

namespace fs = std::filesystem;
using namespace delfs;

namespace {

const std::string kSource = DELFS_SOURCE_DIR;

fs::path fresh_dir(const std::string& name) {
  return delfs_test::fresh_dir("delfs_run_plan_test", name);
}

using delfs_test::slurp;

TEST(PlanOptions, NamesAreUniqueAndEveryOneRoundTripsThroughTheRecord) {
  std::set<std::string> names;
  for (const PlanOption& o : plan_options()) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name;
    EXPECT_EQ(find_plan_option(o.name), &o);
    EXPECT_NE(std::string(o.help), "") << o.name;
  }
  EXPECT_EQ(find_plan_option("no_such_option"), nullptr);

  // Every field away from its default, then through plan_json and back.
  RunPlan plan;
  ASSERT_EQ(set_plan_option(plan, "algorithm", "ruppert"), "");
  ASSERT_EQ(set_plan_option(plan, "force", "true"), "");
  ASSERT_EQ(set_plan_option(plan, "step2a", "halves"), "");
  ASSERT_EQ(set_plan_option(plan, "max_vertices", "1234"), "");
  ASSERT_EQ(set_plan_option(plan, "time_limit", "2.5"), "");
  ASSERT_EQ(set_plan_option(plan, "merge_coplanar", ""), "");
  ASSERT_EQ(set_plan_option(plan, "planarity_tolerance", "0"), "");
  ASSERT_EQ(set_plan_option(plan, "weld_tolerance", "0.125"), "");
  ASSERT_EQ(set_plan_option(plan, "strict", "true"), "");
  ASSERT_EQ(set_plan_option(plan, "max_records", "99"), "");
  ASSERT_EQ(set_plan_option(plan, "svg", "false"), "");
  ASSERT_EQ(set_plan_option(plan, "vtu", "false"), "");
  ASSERT_EQ(set_plan_option(plan, "tets", "true"), "");
  ASSERT_EQ(set_plan_option(plan, "vtu_format", "ascii"), "");
  ASSERT_EQ(set_plan_option(plan, "sizing", "gmsh"), "");
  ASSERT_EQ(set_plan_option(plan, "gradation", "0.75"), "");
  ASSERT_EQ(set_plan_option(plan, "snapshots", "true"), "");
  ASSERT_EQ(set_plan_option(plan, "picture_faces", "3"), "");
  ASSERT_EQ(set_plan_option(plan, "timings", "true"), "");
  const std::string text = plan_json(plan);
  EXPECT_NE(text, plan_json(RunPlan{}));
  Result<RunPlan> back = plan_from_json(text, "x.lfs.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(plan_json(*back), text);
  EXPECT_EQ(back->algorithm, Algorithm2d::kRuppert);
  EXPECT_EQ(back->step2a, Step2aSplit::kHalves);
  EXPECT_EQ(back->max_vertices, 1234u);
  EXPECT_EQ(back->read.stl_weld_tolerance, 0.125);
  EXPECT_TRUE(back->read.merge_coplanar);
  EXPECT_EQ(back->outputs.sizing, "gmsh");
  EXPECT_FALSE(back->outputs.svg);
  EXPECT_EQ(back->outputs.vtu_format, VtuFormat::kAscii);
}

TEST(PlanOptions, BadValuesAreOneSentenceAndChangeNothing) {
  RunPlan plan;
  const std::string before = plan_json(plan);
  EXPECT_EQ(set_plan_option(plan, "algorithm", "delaunay"),
            "algorithm must be one of lfs, ruppert, not 'delaunay'.");
  EXPECT_EQ(set_plan_option(plan, "max_vertices", "0"), "max_vertices must be positive, not '0'.");
  EXPECT_EQ(set_plan_option(plan, "max_vertices", "many"), "max_vertices takes a number, not 'many'.");
  EXPECT_EQ(set_plan_option(plan, "gradation", "-1"), "gradation must be positive, not '-1'.");
  EXPECT_EQ(set_plan_option(plan, "time_limit", "-1"), "time_limit must be 0 or more, not '-1'.");
  EXPECT_EQ(set_plan_option(plan, "force", "maybe"), "force is a flag: true or false, not 'maybe'.");
  EXPECT_EQ(set_plan_option(plan, "colour", "red"), "there is no option colour.");
  EXPECT_EQ(plan_json(plan), before);
  EXPECT_FALSE(plan_from_json("[1, 2]", "x.lfs.json"));
  EXPECT_FALSE(plan_from_json("{\"max_vertices\": -3}", "x.lfs.json"));
  // An option this delfs does not know (a newer one's) keeps the default.
  Result<RunPlan> newer = plan_from_json("{\"future_option\": 1, \"step2a\": \"halves\"}", "x");
  ASSERT_TRUE(newer);
  EXPECT_EQ(newer->step2a, Step2aSplit::kHalves);
}

TEST(PlanOptions, TheCommandLineOfAPlanNamesWhatDiffersFromTheDefaultsQuoted) {
  RunPlan plan;
  plan.input = "my part.off";
  plan.out_dir = "out";
  EXPECT_EQ(plan_command_line(plan), "estimate 'my part.off' -o out");
  plan.read.merge_coplanar = true;
  plan.outputs.svg = false;
  plan.step2a = Step2aSplit::kHalves;
  plan.max_vertices = 1000;
  EXPECT_EQ(plan_command_line(plan),
            "estimate 'my part.off' -o out --step2a halves --max-vertices 1000 --merge-coplanar "
            "--no-svg");
}

TEST(Execute, FileInputWritesTheFilesOfItsOwnResultInOrderJsonLast) {
  const fs::path dir = fresh_dir("file");
  RunPlan plan;
  plan.input = kSource + "/examples/3d/wheel.poly";
  plan.out_dir = dir.string();
  plan.keep_result = true;
  Result<RunManifest> m = execute(plan);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->dimension, 3);
  EXPECT_EQ(m->status, RunStatus::kComplete);
  EXPECT_EQ(m->base, (dir / "wheel").string());
  ASSERT_TRUE(m->result_3d && m->plc3);
  EXPECT_EQ(m->vertices, m->result_3d->vertices.size());
  EXPECT_EQ(m->subsegments, m->result_3d->subsegments.size());
  EXPECT_EQ(m->input_points, m->plc3->points.size());
  EXPECT_EQ(m->steps.size(), 5u);
  ASSERT_FALSE(m->files.empty());
  EXPECT_EQ(m->files.back().kind, OutputKind::kJson);
  EXPECT_EQ(m->files.back().path, m->base + ".lfs.json");
  EXPECT_GT(m->count(OutputKind::kFacePicture), 0u);  // the wheel has few faces
  EXPECT_EQ(m->count(OutputKind::kVtu), 1u);
  EXPECT_EQ(m->thin_spots.size(), 5u);
  for (const WrittenOutput& f : m->files) EXPECT_TRUE(fs::exists(f.path)) << f.path;
  // No temporary file is left beside them.
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().rfind('.', 0), std::string::npos) << e.path();
  }
  // The JSON records the plan; read back, it is the plan that ran.
  const std::string json = slurp(m->base + ".lfs.json");
  EXPECT_NE(json.find("\"plan\""), std::string::npos);

  // Writing the kept result again gives the same bytes (Python's Result.write path).
  const fs::path again = fresh_dir("file-again");
  RunPlan write_plan = plan;
  write_plan.out_dir = again.string();
  RunManifest second = *m;
  second.base.clear();
  write_outputs(write_plan, *m->plc3, *m->result_3d, second);
  ASSERT_EQ(second.write_error, "");
  ASSERT_EQ(second.files.size(), m->files.size());
  for (std::size_t i = 0; i < m->files.size(); ++i) {
    EXPECT_EQ(slurp(second.files[i].path), slurp(m->files[i].path)) << m->files[i].path;
  }
}

TEST(Execute, PlcInMemoryIsNamedByThePlanAndNotCopiedUnlessKept) {
  std::optional<Plc3> wheel = paper_example("wheel");
  ASSERT_TRUE(wheel);
  const fs::path dir = fresh_dir("memory");
  RunPlan plan;
  plan.plc3 = &*wheel;
  plan.name = "mywheel";
  plan.out_dir = dir.string();
  plan.outputs.svg = false;
  Result<RunManifest> m = execute(plan);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->base, (dir / "mywheel").string());
  EXPECT_FALSE(m->plc3);
  EXPECT_FALSE(m->result_3d);
  EXPECT_EQ(m->count(OutputKind::kPicture), 0u);
  EXPECT_TRUE(fs::exists(dir / "mywheel.1.node"));

  RunPlan both = plan;
  Plc2 square;
  both.plc2 = &square;
  EXPECT_FALSE(execute(both));
}

TEST(Execute, EstimateOnlyWritesNothing) {
  const fs::path dir = fresh_dir("nothing");
  RunPlan plan;
  plan.input = kSource + "/examples/2d/comb.poly";
  plan.out_dir = dir.string();
  plan.write = false;
  Result<RunManifest> m = execute(plan);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->dimension, 2);
  EXPECT_TRUE(m->files.empty());
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_GT(m->vertices, m->input_points);
  EXPECT_GT(m->smallest_estimate, 0);
  EXPECT_LE(m->smallest_estimate, m->largest_estimate);
}

TEST(Execute, ABadInputIsTheReadersError) {
  RunPlan plan;
  plan.input = kSource + "/no/such/file.poly";
  Result<RunManifest> m = execute(plan);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().kind, PlcError::kCannotOpen);
}

TEST(Execute, StrictRefusesSizingFilesForAnOpenSurfaceBeforeItsWarningIsTold) {
  const fs::path dir = fresh_dir("open-surface");
  RunPlan plan;
  plan.input = kSource + "/tests/data/bad/open-box.off";
  plan.out_dir = dir.string();
  plan.outputs.sizing = "tetgen";
  plan.read.strict = true;
  std::size_t told = 0;
  RunHooks hooks;
  hooks.warnings = [&](const std::vector<InputWarning>& w, const std::string&) { told += w.size(); };
  Result<RunManifest> refused = execute(plan, hooks);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, PlcError::kOpenSurface);
  EXPECT_EQ(told, 0u);
  EXPECT_TRUE(fs::is_empty(dir));
  // Without sizing files, or without --strict, the run goes on with the warning.
  for (const bool strict : {true, false}) {
    plan.read.strict = strict;
    plan.outputs.sizing = strict ? "" : "gmsh";
    told = 0;
    Result<RunManifest> m = execute(plan, hooks);
    ASSERT_TRUE(m) << m.error().message;
    EXPECT_EQ(told, 1u);
    ASSERT_EQ(m->warnings.size(), 1u);
    EXPECT_NE(m->warnings[0].message.find("the surface does not close a volume"), std::string::npos);
  }
}

TEST(Execute, ACancelStopsTheRunAndItsPartialResultIsWrittenMarked) {
  const fs::path dir = fresh_dir("cancel");
  RunPlan plan;
  plan.input = kSource + "/examples/3d/wheel.poly";
  plan.out_dir = dir.string();
  std::atomic<bool> cancel{true};  // set before the run: it stops at the first check
  RunHooks hooks;
  hooks.cancel = &cancel;
  Result<RunManifest> m = execute(plan, hooks);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->status, RunStatus::kCancelled);
  EXPECT_NE(m->stop_message.find("cancelled"), std::string::npos);
  const std::string json = slurp(m->base + ".lfs.json");
  EXPECT_NE(json.find("\"status\": \"cancelled\""), std::string::npos);
  EXPECT_NE(json.find("\"partial\": true"), std::string::npos);
}

TEST(Execute, AnUnwritableFolderIsOneSentenceAndNoFile) {
  const fs::path dir = fresh_dir("unwritable");
  std::ofstream(dir / "blocker") << "a file where the output folder should be";
  RunPlan plan;
  plan.input = kSource + "/examples/2d/comb.poly";
  plan.out_dir = (dir / "blocker").string();
  Result<RunManifest> m = execute(plan);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_NE(m->write_error, "");
  EXPECT_NE(m->write_error.find("blocker"), std::string::npos) << m->write_error;
  EXPECT_TRUE(m->files.empty());
}

}  // namespace
