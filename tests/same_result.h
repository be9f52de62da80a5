// SPDX-License-Identifier: GPL-3.0-or-later
/// \file same_result.h
/// Field-by-field comparison of two results of one run (2D or 3D): the same vertices
/// (points and labels), subsegments and N(q0), bit for bit. For tests that produce one
/// result two ways (finish() and finish_and_release(); a cancel and a vertex budget).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <type_traits>

#include "delfs/run.h"

namespace delfs::testing {

template <class Result>
void expect_same_result(const Result& a, const Result& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    ASSERT_EQ(a.vertices[i].p.x, b.vertices[i].p.x) << "vertex " << i;
    ASSERT_EQ(a.vertices[i].p.y, b.vertices[i].p.y) << "vertex " << i;
    if constexpr (requires { a.vertices[i].p.z; }) {
      ASSERT_EQ(a.vertices[i].p.z, b.vertices[i].p.z) << "vertex " << i;
    }
    ASSERT_EQ(a.vertices[i].kind, b.vertices[i].kind) << "vertex " << i;
    ASSERT_EQ(a.vertices[i].feature, b.vertices[i].feature) << "vertex " << i;
  }
  ASSERT_EQ(a.subsegments.size(), b.subsegments.size());
  for (std::size_t i = 0; i < a.subsegments.size(); ++i) {
    ASSERT_EQ(a.subsegments[i].a, b.subsegments[i].a) << "subsegment " << i;
    ASSERT_EQ(a.subsegments[i].b, b.subsegments[i].b) << "subsegment " << i;
    ASSERT_EQ(a.subsegments[i].segment, b.subsegments[i].segment) << "subsegment " << i;
  }
  EXPECT_EQ(a.input_points, b.input_points);
  EXPECT_EQ(a.nearest_distance, b.nearest_distance);
  EXPECT_EQ(a.nearest, b.nearest);
  EXPECT_EQ(a.steps.size(), b.steps.size());
}

/// A partial result is whole as far as it goes: the last step's record counts its
/// vertices, every input point has N(q0) and a nearest vertex, every subsegment's ends exist.
template <class Result>
void expect_consistent_partial_result(const Result& r, std::size_t input_points) {
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps.back().step, r.stopped_in_step);
  EXPECT_EQ(r.steps.back().vertices, r.vertices.size());
  ASSERT_EQ(r.nearest_distance.size(), input_points);
  for (std::size_t q = 0; q < input_points; ++q) {
    EXPECT_GT(r.nearest_distance[q], 0);
    EXPECT_LT(r.nearest[q], r.vertices.size());
  }
  for (const auto& s : r.subsegments) EXPECT_LT(std::max(s.a, s.b), r.vertices.size());
}

/// A run cancelled part way gives the mesh a vertex budget at its vertex count gives.
template <class Result>
void expect_budget_result(const Result& cancelled, const Result& budget) {
  EXPECT_EQ(cancelled.status, RunStatus::kCancelled);
  EXPECT_EQ(budget.status, RunStatus::kVertexBudget);
  Result same = budget;
  same.status = cancelled.status;
  expect_same_result(cancelled, same);
}

/// A run cancelled before Step 0 had every input point in: Step 0 recorded with no
/// vertices, and no mesh.
template <class Result>
void expect_cancelled_in_step0(const Result& r) {
  EXPECT_EQ(r.status, RunStatus::kCancelled);
  EXPECT_EQ(r.stopped_in_step, "0");
  EXPECT_EQ(r.stop_message, "cancelled in Step 0 with 0 vertices");
  ASSERT_EQ(r.steps.size(), 1u);
  EXPECT_EQ(r.steps[0].vertices, 0u);
  EXPECT_TRUE(r.vertices.empty());
  EXPECT_TRUE(r.subsegments.empty());
  EXPECT_EQ(r.input_points, 0u);
}

/// The three runs of a cancel test (cancel_runs).
template <class Result>
struct CancelRuns {
  Result cancelled;  ///< cancelled from the progress callback's first report
  Result budget;     ///< stopped by a vertex budget at the cancelled run's vertex count
  Result before;     ///< cancelled before it started
};

/// A cancel on `plc` (estimate(plc, options) runs it): set from the progress callback at
/// its first report (after 1024 insertions), the run stops at the next check with status
/// kCancelled, a consistent partial result and the mesh a vertex budget at the same count
/// gives; set before the run, it stops it in Step 0 with no mesh. The runs, for the
/// checks of one dimension.
template <class Options, class Plc, class Estimate>
auto cancel_runs(const Plc& plc, Estimate&& estimate) {
  using Result = std::decay_t<decltype(estimate(plc, Options{}).value())>;
  CancelRuns<Result> runs;
  std::atomic<bool> cancel{false};
  std::size_t reports = 0;
  Options options;
  options.cancel = &cancel;
  options.progress = [&](const Progress&) {
    ++reports;
    cancel = true;
  };
  const auto cancelled = estimate(plc, options);
  EXPECT_TRUE(cancelled.ok());
  if (!cancelled.ok()) return runs;
  EXPECT_EQ(reports, 1u);
  runs.cancelled = *cancelled;
  expect_consistent_partial_result(runs.cancelled, plc.points.size());
  Options budget;
  budget.max_vertices = runs.cancelled.vertices.size();
  const auto budgeted = estimate(plc, budget);
  EXPECT_TRUE(budgeted.ok());
  if (!budgeted.ok()) return runs;
  runs.budget = *budgeted;
  expect_budget_result(runs.cancelled, runs.budget);
  const std::atomic<bool> already{true};
  Options before;
  before.cancel = &already;
  const auto none = estimate(plc, before);
  EXPECT_TRUE(none.ok());
  if (!none.ok()) return runs;
  runs.before = *none;
  expect_cancelled_in_step0(runs.before);
  return runs;
}

}  // namespace delfs::testing
