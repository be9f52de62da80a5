// SPDX-License-Identifier: GPL-3.0-or-later
/// \file longest_first.h
/// The one longest-first queue of subsegments, shared by every subsegment level: 2D
/// (Algorithms 1 and 3) and Steps 1b and 2b in 3D. The priority is the squared length;
/// ties are broken by segment id, then by the ends' vertex indices (docs/ALGORITHMS.md
/// §5.5), so the order of a run never depends on the order of the pushes.
#pragma once

#include <cstddef>
#include <queue>
#include <vector>

#include "core/predicates.h"
#include "core/segment_chains.h"

namespace delfs {

/// A subsegment in a refinement queue, with its squared length as priority.
struct SubEntry {
  double squared_length;
  Sub sub;
};

/// Longest first (docs/ALGORITHMS.md §5.5: ties by segment id, then by end indices, so runs are
/// deterministic). A max-heap comparator for std::priority_queue. The length orders the
/// queue; it never decides anything.
struct LongestFirst {
  bool operator()(const SubEntry& x, const SubEntry& y) const {
    if (x.squared_length != y.squared_length) return x.squared_length < y.squared_length;
    if (x.sub.segment != y.sub.segment) return y.sub.segment < x.sub.segment;
    if (x.sub.a != y.sub.a) return y.sub.a < x.sub.a;
    return y.sub.b < x.sub.b;
  }
};

/// Subsegments of one mesh (2D or 3D: `mesh.point(v)` is a CGAL point), longest first.
/// A subsegment pushed twice is popped twice; the level's re-test drops what is no longer
/// there or no longer unacceptable.
template <class Mesh>
class LongestFirstQueue {
 public:
  explicit LongestFirstQueue(const Mesh& mesh) : mesh_(mesh) {}

  void push(const Sub& s) {
    heap_.push(SubEntry{CGAL::squared_distance(mesh_.point(s.a), mesh_.point(s.b)), s});
  }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  /// The longest queued subsegment, taken off.
  SubEntry pop() {
    const SubEntry e = heap_.top();
    heap_.pop();
    return e;
  }

 private:
  const Mesh& mesh_;
  std::priority_queue<SubEntry, std::vector<SubEntry>, LongestFirst> heap_;
};

/// The queue half of a longest-first subsegment level (core/refinement.h): its Element
/// and the contract's empty, queued, vertex_count and pop, over a LongestFirstQueue. A
/// level derives from it and adds its rule (scan, is_unacceptable, insert, describe, the
/// re-queue), pushing into `queue_`.
template <class Mesh>
class LongestFirstLevel {
 public:
  using Element = SubEntry;

  explicit LongestFirstLevel(Mesh& mesh) : mesh_(mesh), queue_(mesh) {}

  bool empty() const { return queue_.empty(); }
  std::size_t queued() const { return queue_.size(); }
  std::size_t vertex_count() const { return mesh_.vertex_count(); }
  Element pop() { return queue_.pop(); }

 protected:
  Mesh& mesh_;
  LongestFirstQueue<Mesh> queue_;
};

}  // namespace delfs
