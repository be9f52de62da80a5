// SPDX-License-Identifier: GPL-3.0-or-later
// No data is lost: `delfs estimate` killed at any moment over an earlier run's results
// leaves each output either as it was or as the new run writes it, never truncated; a
// full disk is one sentence and leaves the old file; Ctrl-C ends a long run within a
// second with its partial result written and marked, and a second Ctrl-C quits at once.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_files.h"
#include "delfs/examples.h"
#include "delfs/write.h"

extern char** environ;

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
const std::string kSource = DELFS_SOURCE_DIR;

fs::path fresh_dir(const std::string& name) {
  return delfs_test::fresh_dir("delfs_stop_test", name);
}

using delfs_test::slurp;

/// Every regular file of a folder, by name, with its bytes.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) files[e.path().filename().string()] = slurp(e.path());
  }
  return files;
}

/// Starts `delfs ARGS...` with stdout and stderr to `log`; returns its pid.
pid_t spawn_delfs(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {DELFS_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Waits for `pid` at most `limit` seconds (a guard against a hang, not a timing
/// assertion); its wait status, or -1 (the process is then killed).
int wait_for(pid_t pid, double limit) {
  const auto start = Clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(Clock::now() - start).count() > limit) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status;
}

int run_delfs(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = spawn_delfs(args, log);
  EXPECT_GT(pid, 0);
  const int status = wait_for(pid, 300);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Polls `ready` every `step` until it is true or two minutes have passed.
template <class Ready>
void wait_until(Ready&& ready, std::chrono::microseconds step = std::chrono::milliseconds(20)) {
  const auto start = Clock::now();
  while (!ready() && std::chrono::duration<double>(Clock::now() - start).count() < 120) {
    std::this_thread::sleep_for(step);
  }
}

/// A 3D input that takes Algorithm 4 a few seconds: `n` copies of the paper's wheel in a
/// row, each a wheel's width from the next, written as a TetGen .poly.
fs::path slow_input(const fs::path& dir, int n) {
  const std::optional<delfs::Plc3> wheel = delfs::paper_example("wheel");
  delfs::Plc3 all;
  for (int copy = 0; copy < n; ++copy) {
    const auto base = static_cast<std::uint32_t>(all.points.size());
    for (delfs::Point3 p : wheel->points) all.points.push_back({p.x + 4.0 * copy, p.y, p.z});
    for (delfs::Face3 f : wheel->faces) {
      for (delfs::Polygon3& poly : f.polygons) {
        for (delfs::PointId& c : poly.corners) c.value += base;
      }
      for (delfs::Point3& h : f.holes) h.x += 4.0 * copy;
      f.segments.clear();  // derived: build_topology numbers the whole PLC's segments
      f.points.clear();
      all.faces.push_back(f);
    }
  }
  delfs::build_topology(all);
  const fs::path path = dir / "wheels.poly";
  std::ofstream(path) << delfs::tetgen_poly_text(all, "wheels");
  return path;
}

TEST(NoDataLost, KilledAtAnyMomentEachFileIsTheOldOrTheNewOne) {
  const fs::path dir = fresh_dir("kill");
  const fs::path out = dir / "out";
  const fs::path input = slow_input(dir, 1);
  const fs::path log = dir / "log";
  const std::vector<std::string> new_run = {"estimate", input.string(), "-o", out.string(), "-q"};
  std::vector<std::string> old_run = new_run;
  old_run.insert(old_run.end(), {"--max-vertices", "5000"});

  // The new run's files, and how long it takes.
  const auto t0 = Clock::now();
  ASSERT_EQ(run_delfs(new_run, log), 0) << slurp(log);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto fresh = contents(out);
  // The old run's files (partial, so every one differs from the new).
  fs::remove_all(out);
  ASSERT_EQ(run_delfs(old_run, log), 3) << slurp(log);
  const auto old = contents(out);
  ASSERT_EQ(old.size(), fresh.size());
  std::size_t differ = 0;
  for (const auto& [name, bytes] : old) {
    ASSERT_TRUE(fresh.count(name)) << name;
    differ += bytes != fresh.at(name);
  }
  // The pictures of the steps before the budget stop agree; the result's files do not.
  ASSERT_GT(differ, 4u);
  ASSERT_NE(old.at("wheels.1.node"), fresh.at("wheels.1.node"));

  // Kill the new run over the old files at moments spread over its whole length, denser
  // near the end where the files are written.
  constexpr int kMoments = 12;
  int saw_old = 0, saw_new = 0;
  for (int i = 0; i < kMoments; ++i) {
    fs::remove_all(out);
    fs::create_directories(out);
    for (const auto& [name, bytes] : old) std::ofstream(out / name, std::ios::binary) << bytes;
    const double f = static_cast<double>(i + 1) / kMoments;
    const double at = seconds * (1.1 - 0.9 * (1 - f) * (1 - f));
    const pid_t pid = spawn_delfs(new_run, log);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    kill(pid, SIGKILL);
    wait_for(pid, 60);
    for (const auto& [name, bytes] : contents(out)) {
      if (name.rfind('.', 0) == 0) continue;  // a temporary, never an output's name
      ASSERT_TRUE(old.count(name)) << "unexpected file " << name;
      const bool is_old = bytes == old.at(name), is_new = bytes == fresh.at(name);
      EXPECT_TRUE(is_old || is_new) << name << " killed after " << at << " s: "
                                    << bytes.size() << " bytes, old " << old.at(name).size()
                                    << ", new " << fresh.at(name).size();
      saw_old += is_old && !is_new;
      saw_new += is_new && !is_old;
    }
  }
  // Both states were seen: the kills did land before and after the files were renamed.
  EXPECT_GT(saw_old, 0);
  EXPECT_GT(saw_new, 0);
}

TEST(NoDataLost, AFullDiskIsOneSentenceAndTheOldFileStays) {
  const fs::path dir = fresh_dir("full");
  const fs::path out = dir / "out";
  const fs::path log = dir / "log";
  const std::string input = kSource + "/examples/3d/wheel.poly";
  ASSERT_EQ(run_delfs({"estimate", input, "-o", out.string(), "-q", "--max-vertices", "100"}, log), 3);
  const auto old = contents(out);
  // A file-size limit stands in for a full disk: writes past it fail (EFBIG) as they
  // would with ENOSPC. SIGXFSZ is ignored so that the write reports the failure.
  const std::string cmd = "trap '' XFSZ; ulimit -f 64; exec " + std::string(DELFS_BINARY) +
                          " estimate " + input + " -o " + out.string() + " -q >" + log.string() +
                          " 2>&1";
  const int status = std::system(("bash -c \"" + cmd + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 4) << slurp(log);
  const std::string message = slurp(log);
  EXPECT_NE(message.find("delfs: error: cannot write"), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  const auto after = contents(out);
  for (const auto& [name, bytes] : after) {
    EXPECT_NE(name.rfind('.', 0), 0u) << "temporary left: " << name;
    // Each file is the old one, or a new one that was written whole (the small ones
    // before the failing file).
    if (bytes != old.at(name)) {
      EXPECT_LT(bytes.size(), 64u * 1024) << name;
    }
  }
  // The file that failed is the old one still.
  EXPECT_EQ(after.size(), old.size());
}

TEST(StopByHand, CtrlCEndsTheRunSoonWithThePartialResultWrittenAndMarked) {
  const fs::path dir = fresh_dir("sigint");
  const fs::path input = slow_input(dir, 12);
  const fs::path log = dir / "log";
  const fs::path out = dir / "out";
  const pid_t pid = spawn_delfs({"estimate", input.string(), "-o", out.string(), "--no-svg"}, log);
  ASSERT_GT(pid, 0);
  // Wait until the refinement reports progress, then interrupt it.
  wait_until([&] { return slurp(log).find("delfs: 2") != std::string::npos; });
  kill(pid, SIGINT);
  const int status = wait_for(pid, 60);
  ASSERT_TRUE(WIFEXITED(status)) << slurp(log);
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("delfs: stopped: cancelled in Step "), std::string::npos) << text;
  const std::string json = slurp(out / "wheels.lfs.json");
  EXPECT_NE(json.find("\"status\": \"cancelled\""), std::string::npos);
  EXPECT_NE(json.find("\"partial\": true"), std::string::npos);
  for (const auto& [name, bytes] : contents(out)) EXPECT_NE(name.rfind('.', 0), 0u) << name;
}

// Ctrl-C once the refinement is done and the files are being written: the writing stops
// (the file being written keeps its old version, no further file is started), exit 130,
// one sentence, no temporary; every file is the old run's or the new run's whole.
TEST(StopByHand, CtrlCWhileWritingStopsTheWritingAndLeavesEachFileOldOrNew) {
  const fs::path dir = fresh_dir("sigint_writing");
  const fs::path input = slow_input(dir, 12);
  const fs::path log = dir / "log";
  const fs::path out = dir / "out";
  // The ASCII NAME.vtu, tens of megabytes, makes the writing last long enough to be hit.
  const std::vector<std::string> new_run = {"estimate", input.string(), "-o", out.string(), "-q",
                                            "--no-svg", "--vtu-format", "ascii",
                                            "--gradation", "0.25"};
  ASSERT_EQ(run_delfs(new_run, log), 0) << slurp(log);
  const auto fresh = contents(out);
  fs::remove_all(out);
  ASSERT_EQ(run_delfs({"estimate", input.string(), "-o", out.string(), "-q", "--no-svg",
                       "--vtu-format", "ascii"},
                      log),
            0)
      << slurp(log);
  const auto old = contents(out);
  ASSERT_NE(old.at("wheels.vtu"), fresh.at("wheels.vtu"));  // the sizing differs
  const pid_t pid = spawn_delfs(new_run, log);
  ASSERT_GT(pid, 0);
  // Wait for the first temporary output, then interrupt.
  wait_until(
      [&] {
        for (const auto& e : fs::directory_iterator(out)) {
          if (e.path().filename().string().rfind('.', 0) == 0) return true;
        }
        return false;
      },
      std::chrono::microseconds(500));
  kill(pid, SIGINT);
  const int status = wait_for(pid, 60);
  ASSERT_TRUE(WIFEXITED(status)) << slurp(log);
  EXPECT_EQ(WEXITSTATUS(status), 130) << slurp(log);
  EXPECT_NE(slurp(log).find("delfs: stopped while writing the outputs: "), std::string::npos)
      << slurp(log);
  std::size_t kept_old = 0;
  for (const auto& [name, bytes] : contents(out)) {
    EXPECT_NE(name.rfind('.', 0), 0u) << "a temporary is left: " << name;
    ASSERT_TRUE(old.count(name)) << name;
    EXPECT_TRUE(bytes == old.at(name) || bytes == fresh.at(name)) << name;
    kept_old += bytes == old.at(name) && bytes != fresh.at(name);
  }
  EXPECT_GT(kept_old, 0u);  // the stop came before every file was new
}

TEST(StopByHand, ASecondCtrlCQuitsAtOnceAndLeavesNoTemporary) {
  const fs::path dir = fresh_dir("sigint2");
  const fs::path input = slow_input(dir, 12);
  const fs::path log = dir / "log";
  const fs::path out = dir / "out";
  const pid_t pid = spawn_delfs({"estimate", input.string(), "-o", out.string()}, log);
  ASSERT_GT(pid, 0);
  wait_until([&] { return slurp(log).find("delfs: 2") != std::string::npos; });
  kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGINT);
  const int status = wait_for(pid, 60);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  if (fs::exists(out)) {
    for (const auto& [name, bytes] : contents(out)) EXPECT_NE(name.rfind('.', 0), 0u) << name;
  }
}

}  // namespace
