// SPDX-License-Identifier: GPL-3.0-or-later
// Hostile and broken input, near-degenerate input, budgets and determinism (issue 6), through
// the real command line: every catalogue entry (tests/data/bad/CATALOGUE.tsv) must give exit
// code 2, exactly one line on stderr naming file, line and what is wrong, and write nothing.
#include <gtest/gtest.h>

#include "test_files.h"
#include "test_data.h"
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/clock.h"
#include "delfs/error.h"
#include "delfs/estimate_2d.h"
#include "delfs/io.h"
#include "delfs/load.h"
#include "delfs/validate.h"

namespace fs = std::filesystem;
using namespace delfs;

namespace {

const std::string kData = delfs_test::data_dir();
const fs::path kBad = fs::path(DELFS_SOURCE_DIR) / "tests" / "data" / "bad";
const fs::path kQuirks = fs::path(DELFS_SOURCE_DIR) / "tests" / "data" / "quirks";

using delfs_test::slurp;

struct CliRun {
  int code = -1;
  std::string out, err;
  double seconds = 0;
};

/// A scratch folder of this test process.
fs::path scratch(const std::string& name) {
  return delfs_test::fresh_dir("delfs_robustness_test", name);
}

CliRun run_delfs(const std::string& args) {
  const fs::path dir = scratch("capture");
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const std::string cmd = std::string(DELFS_BINARY) + " " + args + " >" + out + " 2>" + err;
  const auto start = delfs::Clock::now();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.seconds = delfs::seconds_since(start);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// --- the catalogue ---

struct Entry {
  std::string file, options;
  int exit_code = 0;
  std::string kind;
  std::size_t line = 0;
  std::string words;
};

void PrintTo(const Entry& e, std::ostream* os) { *os << e.file; }

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t tab = line.find('\t', start);
    fields.push_back(line.substr(start, tab - start));
    if (tab == std::string::npos) return fields;
    start = tab + 1;
  }
}

std::vector<Entry> catalogue() {
  std::vector<Entry> entries;
  std::ifstream in(kBad / "CATALOGUE.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split_tabs(line);
    if (f.size() != 6) continue;  // CatalogueIsComplete counts the rows and catches this
    entries.push_back({f[0], f[1], std::stoi(f[2]), f[3], std::stoul(f[4]), f[5]});
  }
  return entries;
}

std::string test_name(const testing::TestParamInfo<Entry>& info) {
  std::string name = info.param.file;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

/// The error the library gives for the entry (read, validate, and for Algorithm 1 the
/// angle check), to compare its kind with the catalogue's.
std::optional<Error> library_error(const Entry& e, const fs::path& folder = kBad) {
  const std::string path = (folder / e.file).string();
  const bool strict = e.options.find("--strict") != std::string::npos;
  Result<InputDimension> dim = detect_dimension(path);
  if (!dim) return dim.error();
  if (*dim == InputDimension::k3) {
    Read3Options read;
    read.strict = strict;
    Result<Plc3> plc = read_plc3(path, read);
    if (!plc) return plc.error();
    if (auto v = validate(*plc)) return v;
    // --strict's refusal of sizing files for an open surface belongs to the run (load.h).
    if (strict && e.options.find("--sizing") != std::string::npos) return open_surface_error(*plc);
    return std::nullopt;
  }
  Read2Options read;
  read.strict = strict;
  Result<Plc2> plc = read_plc2(path, read);
  if (!plc) return plc.error();
  if (auto v = validate(*plc)) return v;
  // Some checks (too few points, Algorithm 1's angles) belong to the estimate itself.
  Estimate2dOptions options;
  if (e.options.find("ruppert") != std::string::npos) options.algorithm = Algorithm2d::kRuppert;
  options.max_vertices = 10'000;
  Result<Estimate2dResult> r = estimate_2d(*plc, options);
  if (!r) return r.error();
  return std::nullopt;
}

class Catalogue : public testing::TestWithParam<Entry> {};

TEST_P(Catalogue, GivesOneSentenceExitCodeTwoAndWritesNothing) {
  const Entry& e = GetParam();
  const fs::path input = kBad / e.file;
  const fs::path out = scratch("out");
  const CliRun r = run_delfs("estimate " + quoted(input) + " -o " + quoted(out) + " " + e.options);
  EXPECT_EQ(r.code, e.exit_code) << r.err;
  // Exactly one line, starting with the file (and line) prefix of format_error.
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.back(), '\n');
  const std::string prefix = "delfs: error: " + input.string() +
                             (e.line > 0 ? ":" + std::to_string(e.line) : std::string()) + ": ";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err << "expected prefix: " << prefix;
  EXPECT_NE(r.err.find(e.words), std::string::npos) << r.err << "expected words: " << e.words;
  // One sentence: it ends with a full stop, and holds nothing unprintable.
  EXPECT_EQ(r.err.substr(r.err.size() - 2), ".\n") << r.err;
  EXPECT_TRUE(std::all_of(r.err.begin(), r.err.end() - 1, [](char c) {
    return c >= 0x20 && c < 0x7f;
  })) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(fs::is_empty(out)) << "something was written into " << out;
  // The library gives the same kind (and no giant allocation or long wait on the way).
  EXPECT_LT(r.seconds, 30.0);
  const std::optional<Error> error = library_error(e);
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error_kind_name(error->kind), e.kind) << error->message;
  EXPECT_EQ(error->line, e.line) << error->message;
}

INSTANTIATE_TEST_SUITE_P(BadInput, Catalogue, testing::ValuesIn(catalogue()), test_name);

TEST(CatalogueFile, ListsEveryFileAndAtLeastThirtyKinds) {
  const std::vector<Entry> entries = catalogue();
  std::size_t rows = 0;
  std::ifstream in(kBad / "CATALOGUE.tsv");
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') ++rows;
  }
  EXPECT_EQ(entries.size(), rows) << "a row without six tab-separated fields";
  EXPECT_GE(entries.size(), 30u);
  for (const auto& f : fs::directory_iterator(kBad)) {
    const std::string name = f.path().filename().string();
    if (name == "CATALOGUE.tsv") continue;
    EXPECT_TRUE(std::any_of(entries.begin(), entries.end(),
                            [&](const Entry& e) { return e.file == name; }))
        << name << " is not in the catalogue";
  }
}

// --- the catalogue of accepted quirks (issue 10): Triangle's and TetGen's reading habits ---

struct Quirk {
  std::string file, options;
  int exit_code = 0;
  std::size_t line = 0;
  std::string words;
};

void PrintTo(const Quirk& q, std::ostream* os) { *os << q.file << " " << q.options; }

std::vector<Quirk> quirks() {
  std::vector<Quirk> rows;
  std::ifstream in(kQuirks / "CATALOGUE.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split_tabs(line);
    if (f.size() != 5) continue;  // QuirkCatalogueFile counts the rows and catches this
    rows.push_back({f[0], f[1], std::stoi(f[2]), std::stoul(f[3]), f[4]});
  }
  return rows;
}

std::string quirk_name(const testing::TestParamInfo<Quirk>& info) {
  std::string name = info.param.file + (info.param.options.empty() ? "" : "_strict");
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

class QuirkCatalogue : public testing::TestWithParam<Quirk> {};

TEST_P(QuirkCatalogue, IsReadWithOneWarningOrRefusedWithStrict) {
  const Quirk& q = GetParam();
  const fs::path input = kQuirks / q.file;
  const fs::path out = scratch("quirk");
  const CliRun r =
      run_delfs("estimate " + quoted(input) + " -q --no-svg --no-vtu -o " + quoted(out) + " " +
                q.options);
  ASSERT_EQ(r.code, q.exit_code) << r.err;
  const std::string where =
      input.string() + (q.line > 0 ? ":" + std::to_string(q.line) : std::string()) + ": ";
  if (q.exit_code != 0) {
    // --strict: today's refusal, one sentence, nothing written.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("delfs: error: " + where, 0), 0u) << r.err << "expected: " << where;
    EXPECT_NE(r.err.find(q.words), std::string::npos) << r.err << "expected words: " << q.words;
    EXPECT_TRUE(fs::is_empty(out));
    // check --strict reads the input the same way, so it refuses it too.
    const CliRun c = run_delfs("check " + quoted(input) + " " + quoted(out / "none.node") + " " +
                               q.options);
    EXPECT_EQ(c.code, 2) << c.err;
    EXPECT_NE(c.err.find(q.words), std::string::npos) << c.err;
    const std::optional<Error> error = library_error({q.file, q.options, 2, "", 0, ""}, kQuirks);
    ASSERT_TRUE(error.has_value());
    EXPECT_EQ(error->line, q.line) << error->message;
    return;
  }
  const fs::path json_path = out / (input.stem().string() + ".lfs.json");
  ASSERT_TRUE(fs::exists(json_path));
  const nlohmann::json warnings = nlohmann::json::parse(slurp(json_path)).at("warnings");
  if (q.words.empty()) {
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_TRUE(warnings.empty()) << warnings.dump();
    return;
  }
  // Exactly one warning line: file, line, the sentence; and the same warning in lfs.json.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("delfs: warning: " + where, 0), 0u) << r.err << "expected: " << where;
  EXPECT_NE(r.err.find(q.words), std::string::npos) << r.err << "expected words: " << q.words;
  EXPECT_EQ(r.err.substr(r.err.size() - 2), ".\n") << r.err;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].at("file"), input.string());
  EXPECT_EQ(warnings[0].at("line"), q.line);
  EXPECT_EQ("delfs: warning: " + where + warnings[0].at("message").get<std::string>() + "\n", r.err);
  // The result is sound: check re-reads the input the same way and the bounds hold.
  const fs::path node = out / (input.stem().string() + ".1.node");
  const CliRun c = run_delfs("check " + quoted(input) + " " + quoted(node) + " -q");
  EXPECT_EQ(c.code, 0) << c.out << c.err;
  EXPECT_TRUE(c.err.empty()) << "check -q prints nothing: " << c.err;
}

INSTANTIATE_TEST_SUITE_P(AcceptedQuirks, QuirkCatalogue, testing::ValuesIn(quirks()), quirk_name);

TEST(QuirkCatalogueFile, ListsEveryFileWithAndWithoutStrict) {
  const std::vector<Quirk> rows = quirks();
  std::size_t lines = 0;
  std::ifstream in(kQuirks / "CATALOGUE.tsv");
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line[0] != '#') ++lines;
  }
  EXPECT_EQ(rows.size(), lines) << "a row without five tab-separated fields";
  for (const auto& f : fs::directory_iterator(kQuirks)) {
    const fs::path p = f.path();
    const std::string name = p.filename().string();
    if (name == "CATALOGUE.tsv") continue;
    // A .node beside a .poly of the same name holds that file's points.
    if (p.extension() == ".node" && fs::exists(fs::path(p).replace_extension(".poly"))) continue;
    EXPECT_TRUE(std::any_of(rows.begin(), rows.end(), [&](const Quirk& q) {
      return q.file == name && q.options.empty();
    })) << name << " has no row without options";
    // Every quirk that warns is refused by --strict.
    const bool warns = std::any_of(rows.begin(), rows.end(), [&](const Quirk& q) {
      return q.file == name && q.options.empty() && !q.words.empty();
    });
    const bool strict = std::any_of(rows.begin(), rows.end(), [&](const Quirk& q) {
      return q.file == name && q.options == "--strict" && q.exit_code == 2;
    });
    EXPECT_EQ(warns, strict) << name;
  }
}

TEST(HugeCount, IsRejectedFastWithoutAGiantAllocation) {
  // Headers claiming 10^12 records: the child's peak memory stays small.
  for (const char* file : {"huge-count.poly", "huge-count.smesh", "huge-count.off",
                           "huge-count-binary.stl"}) {
    const fs::path out = scratch("huge");
    const CliRun r = run_delfs("estimate " + quoted(kBad / file) + " -o " + quoted(out));
    EXPECT_EQ(r.code, 2) << file << ": " << r.err;
    EXPECT_LT(r.seconds, 10.0) << file;
  }
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 512L * 1024) << "peak resident kB of a child";
}

// --- near-degenerate but valid input: the bounds hold, or a budget stops the run ---

/// Runs estimate with a budget; a complete run must pass `delfs check`, a stopped one must
/// say so (exit 3, "stopped", partial in the JSON). Returns the exit code.
int estimate_and_check(const fs::path& input, const std::string& budget) {
  const fs::path out = scratch("near");
  const CliRun r = run_delfs("estimate " + quoted(input) + " -q --no-svg -o " + quoted(out) +
                             " " + budget);
  EXPECT_TRUE(r.code == 0 || r.code == 3) << input << ": exit " << r.code << ": " << r.err;
  const fs::path json = out / (input.stem().string() + ".lfs.json");
  if (r.code == 3) {
    EXPECT_NE(r.err.find("delfs: stopped: "), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(nlohmann::json::parse(slurp(json))["partial"], true);
  }
  if (r.code == 0) {
    EXPECT_EQ(nlohmann::json::parse(slurp(json))["partial"], false);
    const fs::path node = out / (input.stem().string() + ".1.node");
    const CliRun c = run_delfs("check " + quoted(input) + " " + quoted(node));
    EXPECT_EQ(c.code, 0) << input << ":\n" << c.out << c.err;
  }
  return r.code;
}

fs::path write_input(const std::string& name, const std::string& text) {
  const fs::path p = scratch("inputs-" + name) / name;
  std::ofstream(p) << text;
  return p;
}

const std::string kBudget = "--max-vertices 200000 --time-limit 20";

TEST(NearDegenerate2d, PointsOneBillionthApartFinishWithTheBounds) {
  const fs::path p = write_input("close.poly",
                                 "4 2 0 0\n1 0 0\n2 1 0\n3 0.5 0.5\n4 0.5 0.500000001\n"
                                 "1 0\n1 1 2\n0\n");
  EXPECT_EQ(estimate_and_check(p, kBudget), 0);
}

TEST(NearDegenerate2d, AHundredthOfADegreeFinishesOrStopsAtTheBudget) {
  // A 0.01-degree fan needs about 1/angle vertices (docs/algorithm.md, "Cost on small dihedral angles").
  const fs::path p = write_input("sliver.poly",
                                 "3 2 0 0\n1 0 0\n2 1 0\n3 0.99999998476912904 "
                                 "0.00017453292431333681\n2 0\n1 1 2\n2 1 3\n0\n");
  estimate_and_check(p, kBudget);
}

TEST(NearDegenerate2d, CoordinatesNear1e15FinishOrStopCleanly) {
  const fs::path p = write_input("far.poly",
                                 "4 2 0 0\n1 1e15 1e15\n2 1.000000000001e15 1e15\n"
                                 "3 1.000000000001e15 1.0000000000005e15\n"
                                 "4 1e15 1.000000000001e15\n"
                                 "3 0\n1 1 2\n2 2 3\n3 3 4\n0\n");
  estimate_and_check(p, kBudget);
}

TEST(NearDegenerate2d, CoordinatesNear1eMinus15FinishWithTheBounds) {
  const fs::path p = write_input("tiny.poly",
                                 "5 2 0 0\n1 0 0\n2 3e-15 0\n3 3e-15 2e-15\n4 0 2e-15\n"
                                 "5 1.5e-15 1e-15\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n");
  EXPECT_EQ(estimate_and_check(p, kBudget), 0);
}

const std::string kSquare = "1\n4 1 2 3 4\n";

TEST(NearDegenerate3d, FacesATenMillionthApartStopAtTheBudget) {
  // Step 2b refines both faces down to their 1e-7 distance: far over the budget.
  const fs::path p = write_input("parallel.poly",
                                 "8 3 0 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n"
                                 "5 0.4 0.4 1e-7\n6 0.6 0.4 1e-7\n7 0.6 0.6 1e-7\n8 0.4 0.6 1e-7\n"
                                 "2 0\n" + kSquare + "1\n4 5 6 7 8\n0\n0\n");
  EXPECT_EQ(estimate_and_check(p, "--max-vertices 20000 --time-limit 20"), 3);
}

TEST(NearDegenerate3d, AHundredthOfADegreeDihedralFinishesOrStopsAtTheBudget) {
  const fs::path p = write_input("dihedral.poly",
                                 "6 3 0 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n"
                                 "5 1 1 0.00017453292431333681\n6 0 1 0.00017453292431333681\n"
                                 "2 0\n" + kSquare + "1\n4 1 2 5 6\n0\n0\n");
  estimate_and_check(p, "--max-vertices 20000 --time-limit 20");
}

TEST(NearDegenerate3d, CoordinatesNear1eMinus15FinishWithTheBounds) {
  const fs::path p = write_input("tiny.poly",
                                 "5 3 0 0\n1 0 0 0\n2 1e-15 0 0\n3 1e-15 1e-15 0\n4 0 1e-15 0\n"
                                 "5 0.5e-15 0.5e-15 0.7e-15\n5 0\n" + kSquare +
                                 "1\n3 1 2 5\n1\n3 2 3 5\n1\n3 3 4 5\n1\n3 4 1 5\n0\n0\n");
  EXPECT_EQ(estimate_and_check(p, kBudget), 0);
}

TEST(NearDegenerate3d, CoordinatesNear1e15FinishOrStopCleanly) {
  const fs::path p = write_input("far.poly",
                                 "5 3 0 0\n1 1e15 1e15 1e15\n2 1.000000000001e15 1e15 1e15\n"
                                 "3 1.000000000001e15 1.000000000001e15 1e15\n"
                                 "4 1e15 1.000000000001e15 1e15\n"
                                 "5 1.0000000000005e15 1.0000000000005e15 1.0000000000007e15\n"
                                 "5 0\n" + kSquare +
                                 "1\n3 1 2 5\n1\n3 2 3 5\n1\n3 3 4 5\n1\n3 4 1 5\n0\n0\n");
  estimate_and_check(p, kBudget);
}

TEST(NearDegenerate3d, APointATenMillionthFromAFaceFinishesWithTheBounds) {
  // The pyramid's apex and a small triangle 1e-7 above it. (At 1e-9 the run finishes too,
  // but `delfs check` cannot tell which segment a vertex lies on: its tolerance is 1e-9.)
  const fs::path p = write_input("apex.poly",
                                 "8 3 0 0\n1 0 0 0\n2 1 0 0\n3 1 1 0\n4 0 1 0\n5 0.5 0.5 0.7\n"
                                 "6 0.4 0.4 0.7000001\n7 0.6 0.4 0.7000001\n"
                                 "8 0.5 0.6 0.7000001\n6 0\n" + kSquare +
                                 "1\n3 1 2 5\n1\n3 2 3 5\n1\n3 3 4 5\n1\n3 4 1 5\n1\n3 6 7 8\n"
                                 "0\n0\n");
  EXPECT_EQ(estimate_and_check(p, "--max-vertices 20000 --time-limit 20"), 0);
}

// --- budgets ---

TEST(Budget, TimeLimitStopsA2dRunWithThePartialResultOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  // la.poly needs more than 256 splits (the clock is read every 256): a microsecond's limit
  // stops it at the first reading.
  const fs::path p = fs::path(kData) / "2d" / "la.poly";
  const fs::path out = scratch("time2d");
  const CliRun r = run_delfs("estimate " + quoted(p) + " -q --no-svg --time-limit 0.000001 -o " +
                             quoted(out));
  ASSERT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("time limit of"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reached in the refinement step with"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "la.lfs.json"));
  EXPECT_EQ(j["partial"], true);
  EXPECT_TRUE(fs::exists(out / "la.1.node"));
}

TEST(Budget, TimeLimitStopsA3dRunWithThePartialResultOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path out = scratch("time3d");
  const CliRun r = run_delfs("estimate " + quoted(fs::path(kData) / "3d" / "wedge-1.smesh") +
                             " -q --no-svg --time-limit 0.05 -o " + quoted(out));
  ASSERT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("time limit of"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reached in Step"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "wedge-1.lfs.json"));
  EXPECT_EQ(j["partial"], true);
  EXPECT_TRUE(fs::exists(out / "wedge-1.1.node"));
}

// The two valid real files whose refinement no run can afford (docs/testing.md, "The real test
// files"): anchor.off (0.017-degree triangles) and step.off (1.7e-5-degree needles) stop at
// the vertex budget, say where, and write the partial result.
TEST(Budget, TheTwoUnaffordableRealFilesStopAtTheVertexBudget) {
  DELFS_NEEDS_REAL_FILES();
  for (const char* name : {"anchor.off", "step.off"}) {
    const fs::path out = scratch(std::string("budget-") + name);
    const CliRun r = run_delfs("estimate " + quoted(fs::path(kData) / "3d" / name) +
                               " -q --no-svg --no-vtu --max-vertices 20000 -o " + quoted(out));
    ASSERT_EQ(r.code, 3) << name << ": " << r.err;
    EXPECT_NE(r.err.find("vertex budget of 20000 reached in Step"), std::string::npos) << r.err;
    const std::string stem = fs::path(name).stem().string();
    EXPECT_EQ(nlohmann::json::parse(slurp(out / (stem + ".lfs.json")))["partial"], true);
    EXPECT_TRUE(fs::exists(out / (stem + ".1.node")));
  }
}

// --- determinism: same input and options, byte-identical outputs ---

/// Runs estimate twice into the same folder (the command line is part of the JSON) and
/// compares every file byte for byte.
void expect_deterministic(const fs::path& input, const std::string& options) {
  const fs::path out = scratch("det") / "out";
  const fs::path first = out.parent_path() / "first";
  const std::string cmd = "estimate " + quoted(input) + " -q -o " + quoted(out) + " " + options;
  const CliRun a = run_delfs(cmd);
  ASSERT_TRUE(a.code == 0 || a.code == 3) << input << ": " << a.err;
  fs::rename(out, first);
  const CliRun b = run_delfs(cmd);
  ASSERT_EQ(b.code, a.code) << input << ": " << b.err;
  std::size_t files = 0;
  for (const auto& f : fs::directory_iterator(first)) {
    ++files;
    const fs::path other = out / f.path().filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_TRUE(slurp(f.path()) == slurp(other)) << input << ": " << f.path().filename()
                                                 << " differs between two runs";
  }
  EXPECT_EQ(files, static_cast<std::size_t>(std::distance(fs::directory_iterator(out),
                                                          fs::directory_iterator{})));
  EXPECT_GT(files, 0u);
}

TEST(Determinism, EveryExampleTwiceGivesByteIdenticalOutputs) {
  const fs::path examples = scratch("examples");
  ASSERT_EQ(run_delfs("example all -q -o " + quoted(examples)).code, 0);
  for (const auto& f : fs::directory_iterator(examples)) {
    expect_deterministic(f.path(), "--snapshots");
  }
  expect_deterministic(fs::path(DELFS_SOURCE_DIR) / "examples" / "2d" / "comb.poly", "");
}

TEST(Determinism, Every2dRealFileTwiceGivesByteIdenticalOutputs) {
  DELFS_NEEDS_REAL_FILES();
  for (const auto& f : fs::directory_iterator(fs::path(kData) / "2d")) {
    expect_deterministic(f.path(), "");
  }
}

TEST(Determinism, Every3dRealFileTwiceGivesByteIdenticalOutputs) {
  DELFS_NEEDS_REAL_FILES();
  // The small valid 3D files: those that refine in seconds, and under a budget (whose stop
  // must be deterministic too) those that refine for minutes. The large CAD meshes (anchor,
  // casting, fandisk) are left out to keep the suite fast.
  for (const char* name : {"L.smesh", "bar2.poly", "cube.off", "cubes.off", "example.poly",
                           "schoenhardt.poly", "slit-1.smesh", "spike-1-10.smesh"}) {
    expect_deterministic(fs::path(kData) / "3d" / name, "");
  }
  for (const char* name : {"step.off", "joint.off", "wedge-1.smesh"}) {
    expect_deterministic(fs::path(kData) / "3d" / name, "--max-vertices 2000");
  }
}

TEST(Determinism, TimingsAreWrittenOnlyWhenAskedOnRealFiles) {
  DELFS_NEEDS_REAL_FILES();
  const fs::path out = scratch("timings");
  const fs::path input = fs::path(kData) / "2d" / "A.poly";
  ASSERT_EQ(run_delfs("estimate " + quoted(input) + " -q -o " + quoted(out)).code, 0);
  EXPECT_FALSE(nlohmann::json::parse(slurp(out / "A.lfs.json")).contains("seconds"));
  ASSERT_EQ(run_delfs("estimate " + quoted(input) + " -q --timings -o " + quoted(out)).code, 0);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "A.lfs.json"));
  ASSERT_TRUE(j.contains("seconds"));
  EXPECT_TRUE(j["seconds"].contains("refine"));
}

}  // namespace
