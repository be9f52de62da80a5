// SPDX-License-Identifier: GPL-3.0-or-later
/// \file refinement.h
/// The one refinement engine behind every step of every algorithm (docs/ALGORITHMS.md §4:
/// the paper's Algorithm 2), in the spirit of CGAL Mesh_2's mesher levels.
///
/// A *level* is one kind of simplex with one rule: Algorithm 1's or 3's subsegments in 2D;
/// Step 1a's split points, Step 1b's and Step 2a's subsegments, Step 2b's face triangles
/// and Step 2b's subsegments in 3D. A level owns its queue and states, in the paper's
/// words, what is unacceptable, where the refinement point is, whether it is safe to
/// insert (the veto), and what an insertion can have changed (the local re-queue).
/// `refine()` drives any number of levels, highest priority first, in one loop; `RunControl`
/// is the budgets, the time limit, progress, the cancel flag and the precision stop shared
/// by 2D and 3D.
///
/// The contract is the concept `Level` below. A level provides
///   using Element = ...;                   // what its queue holds
///   bool empty() const;                    // nothing queued
///   std::size_t queued() const;            // how many queued
///   std::size_t vertex_count() const;      // vertices in the mesh
///   Element pop();                         // the next element (priority order), taken off
///   std::string describe(const Element&) const;  // "the midpoint of ... of segment 7"
/// and either (every refinement point is safe)
///   VertexIndex insert(const Element&);    // insert it; kNoVertex if it rounds onto a vertex
/// or (a safety rule decides, CGAL's test_point_conflict)
///   using Candidate = ...;                 // the point and what the safety test found
///   std::optional<Candidate> veto(const Element&);  // nullopt: unsafe, leave it unrefined
///   VertexIndex insert(const Element&, Candidate&&);  // insert the candidate as found
/// The candidate goes from the test to the insertion as a value (as CGAL's levels pass a
/// point and its conflict zone), so nothing the test found is kept elsewhere. Where the
/// defaults do not fit, a level also provides
///   bool scan(RunControl&);                // queue the first elements (default: none);
///                                          // false when the run stopped meanwhile
///   bool is_unacceptable(const Element&);  // re-test when popped: gone or fixed since it
///                                          // was queued -> false (default: true)
///   void after_insertion(const Element&, VertexIndex m);  // after inserting its own
///                                          // element's point m (default: nothing)
///   void on_insert(VertexIndex m);         // after any level's insertion of m, the local
///                                          // re-queue of its own kind (default: nothing)
///   void dropped(const Element&);          // the veto said unsafe (default: nothing)
#pragma once

#include <atomic>
#include <concepts>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "core/clock.h"
#include "core/segment_chains.h"  // VertexIndex, kNoVertex
#include "delfs/run.h"

namespace delfs::refine {

/// Budgets (vertices, seconds), progress reports, the cancel flag and the precision stop of
/// one run, shared by every step. The time limit counts from start_time_limit() (the end of
/// Step 0), or from the object's construction until then. When a budget stops the run,
/// `status`, `stop_message` and `stopped_in_step` say why.
class RunControl {
 public:
  RunControl(std::size_t max_vertices, double time_limit_seconds,
             std::function<void(const Progress&)> progress, const std::atomic<bool>* cancel,
             RunStatus& status, std::string& stop_message, std::string& stopped_in_step)
      : max_vertices_(max_vertices),
        time_limit_(time_limit_seconds),
        progress_(std::move(progress)),
        cancel_(cancel),
        status_(status),
        stop_message_(stop_message),
        stopped_in_step_(stopped_in_step) {}

  /// A step starts: `name` is reported in progress ("1b", "refine"), `phrase` names it in
  /// messages ("Step 1b", "the refinement step").
  void begin(const char* name, std::string phrase) {
    name_ = name;
    phrase_ = std::move(phrase);
    start_ = Clock::now();
  }

  /// Before an insertion: false (and the reason recorded) when a budget says stop.
  bool may_insert(std::size_t vertices, std::size_t queued) {
    if (vertices >= max_vertices_) {
      stop(RunStatus::kVertexBudget, "vertex budget of " + std::to_string(max_vertices_) +
                                         " reached in " + phrase_ + " with " +
                                         std::to_string(queued) + " simplices still queued");
      return false;
    }
    return (insertions_ & 63) != 0 || !time_up(vertices);
  }

  /// On every simplex taken from a queue or tested in a first pass: false (and the reason
  /// recorded) once the time limit has passed. Long stretches without insertions (Step 2b
  /// dropping unsafe triangles) would otherwise never reach may_insert's check. Looks at
  /// the clock every 256 calls.
  bool poll(std::size_t vertices) {
    if (stopped()) return false;
    return (++polls_ & 255) != 0 || !time_up(vertices);
  }

  /// The time limit counts from now (the end of Step 0: the limit is on refinement).
  void start_time_limit() { run_start_ = Clock::now(); }

  /// In Step 0, before the time limit counts: false (and the reason recorded) once the
  /// cancel flag is set; `vertices` is what the result will hold if the run stops here.
  /// Looks at the flag on every call (one relaxed atomic load).
  bool poll_cancel(std::size_t vertices) {
    if (stopped()) return false;
    return !cancelled(vertices);
  }

  /// After an insertion that rounded onto an existing vertex.
  void precision_stop(const std::string& what) {
    stop(RunStatus::kPrecisionLimit, what + " rounds onto an existing vertex in " + phrase_ +
                                         ": the input's features are too close for double "
                                         "precision");
  }

  /// After a successful insertion.
  void inserted(std::size_t vertices, std::size_t queued) {
    ++insertions_;
    if (progress_ && (insertions_ & 1023) == 0) {
      progress_(Progress{name_, vertices, queued, seconds()});
    }
  }

  /// Stops the run in the current step with `status` and the message that says why.
  void stop(RunStatus status, std::string message) {
    status_ = status;
    stop_message_ = std::move(message);
    stopped_in_step_ = name_;
  }

  bool stopped() const { return status_ != RunStatus::kComplete; }
  /// Seconds since the current step began.
  double seconds() const { return seconds_since(start_); }
  /// Insertions since the run began.
  std::size_t insertions() const { return insertions_; }

 private:
  bool cancelled(std::size_t vertices) {
    if (cancel_ == nullptr || !cancel_->load(std::memory_order_relaxed)) return false;
    stop(RunStatus::kCancelled, "cancelled in " + phrase_ + " with " + std::to_string(vertices) + " vertices");
    return true;
  }
  bool time_up(std::size_t vertices) {
    if (cancelled(vertices)) return true;
    if (time_limit_ <= 0 || seconds_since(run_start_) <= time_limit_) return false;
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g s", time_limit_);  // as the user wrote it
    stop(RunStatus::kTimeBudget, "time limit of " + std::string(limit) + " reached in " + phrase_ +
                                     " with " + std::to_string(vertices) + " vertices");
    return true;
  }
  std::size_t max_vertices_;
  double time_limit_;
  std::function<void(const Progress&)> progress_;
  const std::atomic<bool>* cancel_;
  RunStatus& status_;
  std::string& stop_message_;
  std::string& stopped_in_step_;
  const char* name_ = "";
  std::string phrase_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point run_start_ = Clock::now();
  std::size_t insertions_ = 0;
  std::size_t polls_ = 0;
};

/// A level whose every refinement point is safe: insert(e) inserts it.
template <class L>
concept AlwaysSafeLevel = requires(L& level, const typename L::Element& e) {
  { level.insert(e) } -> std::same_as<VertexIndex>;
};

/// A level with a safety rule: veto(e) is the candidate to insert, or nullopt when unsafe.
template <class L>
concept VetoingLevel = requires(L& level, const typename L::Element& e, typename L::Candidate&& c) {
  { level.veto(e) } -> std::same_as<std::optional<typename L::Candidate>>;
  { level.insert(e, std::move(c)) } -> std::same_as<VertexIndex>;
};

/// The level contract (see the file comment); the optional members have defaults.
template <class L>
concept Level = requires(L& level, const L& seen, const typename L::Element& e) {
  { seen.empty() } -> std::convertible_to<bool>;
  { seen.queued() } -> std::convertible_to<std::size_t>;
  { seen.vertex_count() } -> std::convertible_to<std::size_t>;
  { level.pop() } -> std::convertible_to<typename L::Element>;
  { seen.describe(e) } -> std::convertible_to<std::string>;
} && (AlwaysSafeLevel<L> || VetoingLevel<L>);

namespace detail {

// The defaults of the optional members.
template <Level L>
bool scan(RunControl& run, L& level) {
  if constexpr (requires { level.scan(run); }) {
    return level.scan(run);
  } else {
    return true;
  }
}
template <Level L>
bool is_unacceptable(L& level, const typename L::Element& e) {
  if constexpr (requires { level.is_unacceptable(e); }) {
    return level.is_unacceptable(e);
  } else {
    return true;
  }
}
template <Level L>
void on_insert(L& level, VertexIndex m) {
  if constexpr (requires { level.on_insert(m); }) level.on_insert(m);
}

template <class Level, class... More>
std::size_t vertex_count(const Level& level, const More&...) {
  return level.vertex_count();
}

template <class Level>
std::size_t total_queued(const Level& level) {
  return level.queued();
}
template <class Level, class... More>
std::size_t total_queued(const Level& level, const More&... more) {
  return level.queued() + total_queued(more...);
}

/// Inserts e's refinement point unless the veto says unsafe: the new vertex, kNoVertex
/// when it rounds onto a vertex, or nothing (dropped, or a budget says stop: `stop`).
template <Level L>
std::optional<VertexIndex> insert(RunControl& run, L& level, const typename L::Element& e,
                                  std::size_t queued_elsewhere, bool& stop) {
  if constexpr (VetoingLevel<L>) {
    std::optional<typename L::Candidate> candidate = level.veto(e);
    if (!candidate) {
      if constexpr (requires { level.dropped(e); }) level.dropped(e);
      return std::nullopt;
    }
    if (!run.may_insert(level.vertex_count(), level.queued() + queued_elsewhere)) {
      stop = true;
      return std::nullopt;
    }
    return level.insert(e, std::move(*candidate));
  } else {
    if (!run.may_insert(level.vertex_count(), level.queued() + queued_elsewhere)) {
      stop = true;
      return std::nullopt;
    }
    return level.insert(e);
  }
}

/// One element of `level`: pop, re-test, veto, budget, insert, re-queue (its own
/// after_insertion, then every level's on_insert, in priority order). False when the run
/// must stop.
template <Level L, Level... All>
bool refine_one(RunControl& run, L& level, std::size_t queued_elsewhere, All&... all) {
  const typename L::Element e = level.pop();
  if (!detail::is_unacceptable(level, e)) return true;  // gone, or fixed since it was queued
  bool stop = false;
  const std::optional<VertexIndex> m = detail::insert(run, level, e, queued_elsewhere, stop);
  if (stop) return false;
  if (!m) return true;  // dropped
  if (*m == kNoVertex) {
    run.precision_stop(level.describe(e));
    return false;
  }
  run.inserted(level.vertex_count(), level.queued() + queued_elsewhere);
  if constexpr (requires { level.after_insertion(e, *m); }) level.after_insertion(e, *m);
  (detail::on_insert(all, *m), ...);
  return true;
}

/// The first level (in priority order) with something queued takes one element.
template <class Levels, class Level, class... Lower>
bool refine_first(RunControl& run, std::size_t queued_after, Levels& all, Level& level, Lower&... lower) {
  if (!level.empty()) {
    return std::apply([&](auto&... each) { return refine_one(run, level, queued_after - level.queued(), each...); },
                      all);
  }
  if constexpr (sizeof...(Lower) > 0) {
    return refine_first(run, queued_after, all, lower...);
  } else {
    return true;
  }
}

}  // namespace detail

/// The refinement loop of every step: each level scans (in order), then, while any level
/// has something queued, the highest priority level with a non-empty queue (the first
/// argument first) takes its next element. Stops when every queue is empty, or when `run`
/// says a budget is exhausted.
template <Level... Levels>
void refine(RunControl& run, Levels&... levels) {
  if (!(detail::scan(run, levels) && ...)) return;
  std::tuple<Levels&...> all(levels...);
  while ((!levels.empty() || ...)) {
    if (!run.poll(detail::vertex_count(levels...))) return;
    if (!detail::refine_first(run, detail::total_queued(levels...), all, levels...)) return;
  }
}

}  // namespace delfs::refine
