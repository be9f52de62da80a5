// SPDX-License-Identifier: GPL-3.0-or-later
// The step-by-step runs (Algorithm4, Refinement2d) used in every order: every public call,
// in every sequence of four calls, after any number of steps of a run that completes, of
// one a vertex budget stops, of a cancelled one and (3D) of one the precision limit stops
// at Step 0, gives a result or an error, never a crash. After finish_and_release() and on a moved-from object, finish()
// and finish_and_release() are the error kRunReleased, snapshot() holds only the steps and
// the status, and the queries answer "finished".
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "delfs/algorithm4.h"
#include "delfs/refinement_2d.h"
#include "delfs/validate.h"
#include "random_plc_3d.h"

namespace delfs {
namespace {

// One way to start a run: its input and options.
template <class Plc, class Options>
struct Start {
  std::string name;
  Plc plc;
  Options options;
};

const std::atomic<bool> kCancelled{true};

// A skinny triangle: its apex lies in the diametral disk of its base, so the refinement
// inserts a few vertices.
std::vector<Start<Plc2, Estimate2dOptions>> starts_2d() {
  Plc2 plc;
  plc.points = {{0, 0}, {1, 0}, {0.5, 0.1}};
  plc.segments = {{PointId{0}, PointId{1}}, {PointId{1}, PointId{2}}, {PointId{2}, PointId{0}}};
  std::vector<Start<Plc2, Estimate2dOptions>> out(3, {"", plc, {}});
  out[0].name = "complete";
  out[1].name = "vertex budget";
  out[1].options.max_vertices = 4;
  out[2].name = "cancelled";
  out[2].options.cancel = &kCancelled;
  return out;
}

std::vector<Start<Plc3, Estimate3dOptions>> starts_3d() {
  testing::Plc3Builder b;
  b.face({b.point(0, 0, 0), b.point(1, 0, 0), b.point(0.2, 0.7, 0)});
  const Plc3 triangle = b.finish();
  // Points 1 and 2 merge in the face's rounded plane: a precision stop in Step 0.
  testing::Plc3Builder far;
  far.face({far.point(5.7e19, -3.3e22, 0), far.point(1, 0, 0), far.point(2, 0, 0)});
  std::vector<Start<Plc3, Estimate3dOptions>> out(4, {"", triangle, {}});
  out[0].name = "complete";
  out[1].name = "vertex budget";
  out[1].options.max_vertices = 6;  // inside Step 1a
  out[2].name = "cancelled";
  out[2].options.cancel = &kCancelled;
  out[3].name = "precision limit";
  out[3].plc = far.finish();
  return out;
}

Estimate2dResult snapshot_of(const Refinement2d& run) { return run.snapshot(); }
Estimate3dResult snapshot_of(const Algorithm4& run) { return run.snapshot(true); }

// A run and what the test knows of it beside the object.
template <class Run, class Plc, class Options>
struct Driven {
  const Start<Plc, Options>& start;
  std::optional<Run> run;
  bool released = false;
  bool moved = false;
  std::size_t steps_run = 0;

  explicit Driven(const Start<Plc, Options>& s) : start(s) { restart(); }
  void restart() {
    auto started = Run::start(start.plc, start.options);
    ASSERT_TRUE(started.ok());
    if (run) {
      *run = std::move(*started);  // move assignment, onto whatever state the run is in
    } else {
      run.emplace(std::move(*started));
    }
    released = moved = false;
    steps_run = 0;
  }

  // What holds after every call.
  void expect_consistent(const std::string& trace) {
    SCOPED_TRACE(trace);
    const Run& r = *run;
    EXPECT_EQ(r.finished(), std::string(r.next_step()).empty());
    EXPECT_TRUE(r.finished() || (r.status() == RunStatus::kComplete && !released && !moved));
    if (moved) {
      EXPECT_STREQ(r.current_step(), "");
      EXPECT_EQ(r.status(), RunStatus::kComplete);
    }
    const auto snap = snapshot_of(r);
    EXPECT_EQ(snap.steps.size(), moved ? 0 : steps_run);
    EXPECT_EQ(snap.status, r.status());
    EXPECT_TRUE(!(moved || released || steps_run == 0) || snap.vertices.empty());
    if (!moved && steps_run > 0) {
      EXPECT_EQ(r.current_step(), snap.steps.back().step);
    } else {
      EXPECT_STREQ(r.current_step(), "");
    }
  }

  void expect_finish(bool release) {
    const bool was_gone = released || moved;
    const auto result = release ? run->finish_and_release() : run->finish();
    if (was_gone) {
      ASSERT_FALSE(result.ok());
      EXPECT_EQ(result.error().kind, PlcError::kRunReleased);
      EXPECT_FALSE(result.error().message.empty());
      return;
    }
    ASSERT_TRUE(result.ok());
    EXPECT_TRUE(run->finished());
    EXPECT_EQ(result->status, run->status());
    EXPECT_GE(result->steps.size(), steps_run);
    steps_run = result->steps.size();
    EXPECT_EQ(result->vertices.size(), result->steps.back().vertices);
    if (release) released = true;
  }
};

// The calls, each checked against what the test knows.
template <class D>
std::vector<std::pair<std::string, std::function<void(D&)>>> calls() {
  return {
      {"run_next_step",
       [](D& d) {
         const bool was = d.run->finished();
         const std::string next = d.run->next_step();
         const bool ran = d.run->run_next_step();
         EXPECT_EQ(ran, !was);
         if (ran) {
           EXPECT_EQ(d.run->current_step(), next);
           ++d.steps_run;
         }
       }},
      {"snapshot", [](D& d) { (void)snapshot_of(*d.run); }},
      {"finish", [](D& d) { d.expect_finish(false); }},
      {"finish_and_release", [](D& d) { d.expect_finish(true); }},
      {"move away",
       [](D& d) {
         const std::string next = d.run->next_step();
         const RunStatus status = d.run->status();
         auto taken = std::move(*d.run);
         EXPECT_EQ(taken.next_step(), next);
         EXPECT_EQ(taken.status(), status);
         d.moved = true;
       }},
      {"move a fresh run in", [](D& d) { d.restart(); }},
  };
}

template <class Run, class Plc, class Options>
void drive_every_order(const std::vector<Start<Plc, Options>>& starts, std::size_t steps) {
  using D = Driven<Run, Plc, Options>;
  const auto table = calls<D>();
  constexpr int kLength = 4;
  std::size_t count = 1;
  for (int i = 0; i < kLength; ++i) count *= table.size();
  std::size_t sequences = 0;
  for (const auto& start : starts) {
    ASSERT_FALSE(validate(start.plc)) << start.name;
    for (std::size_t before = 0; before <= steps; ++before) {
      for (std::size_t code = 0; code < count; ++code) {
        D d(start);
        std::string trace = start.name + ", " + std::to_string(before) + " steps run:";
        for (std::size_t k = 0; k < before; ++k) {
          if (d.run->run_next_step()) ++d.steps_run;
        }
        std::size_t rest = code;
        for (int i = 0; i < kLength; ++i) {
          const auto& [name, call] = table[rest % table.size()];
          rest /= table.size();
          trace += " " + name;
          call(d);
          d.expect_consistent(trace);
          if (::testing::Test::HasFailure()) return;
        }
        ++sequences;
      }
    }
  }
  EXPECT_EQ(sequences, starts.size() * (steps + 1) * count);
}

TEST(Refinement2d, EveryCallInEveryOrderIsAResultOrAnError) {
  drive_every_order<Refinement2d>(starts_2d(), 2);
}

TEST(Algorithm4, EveryCallInEveryOrderIsAResultOrAnError) {
  drive_every_order<Algorithm4>(starts_3d(), 5);
}

}  // namespace
}  // namespace delfs
