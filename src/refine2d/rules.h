// SPDX-License-Identifier: GPL-3.0-or-later
/// \file rules.h
/// The two 2D refinement rules, in the shape of the paper's Algorithm 2: which
/// subsegments are unacceptable, and which ones an insertion can have made unacceptable
/// (the local re-queue). The action (insert the midpoint) and the driver are shared
/// (estimate_2d.cpp). Priority is the driver's: longest first, ties by (segment, ends).
#pragma once

#include <functional>

#include "refine2d/mesh_2d.h"

namespace delfs::refine2d {

class SegmentRule {
 public:
  virtual ~SegmentRule() = default;
  /// Is s (alive) unacceptable in the current mesh?
  virtual bool is_unacceptable(const Mesh2d& mesh, const Sub& s) const = 0;
  /// Would s, acceptable before m was inserted, be unacceptable now because of m alone?
  /// (m is a new Delaunay neighbour of an end of s, and the only one: insertion only
  /// removes the ends' other neighbours.)
  virtual bool unacceptable_through(const Mesh2d& mesh, const Sub& s, VertexIndex m) const = 0;
  /// After midpoint m split `split`, queue every subsegment whose acceptability may have
  /// changed. Only simplices with a vertex that is a Delaunay neighbour of m (or, for
  /// spindles, at an end of the split subsegment) can have changed: no rescan. `offer`
  /// tests a subsegment in full and queues it if unacceptable; `push` queues it as is.
  virtual void requeue(const Mesh2d& mesh, VertexIndex m, const Sub& split,
                       const std::function<void(const Sub&)>& offer,
                       const std::function<void(const Sub&)>& push) const = 0;
};

/// Algorithm 1 (Ruppert, conformity only).
class Algorithm1Rule final : public SegmentRule {
 public:
  bool is_unacceptable(const Mesh2d& mesh, const Sub& s) const override;
  bool unacceptable_through(const Mesh2d& mesh, const Sub& s, VertexIndex m) const override;
  void requeue(const Mesh2d& mesh, VertexIndex m, const Sub& split,
               const std::function<void(const Sub&)>& offer,
               const std::function<void(const Sub&)>& push) const override;
};

/// Algorithm 3 (Section 4).
class Algorithm3Rule final : public SegmentRule {
 public:
  bool is_unacceptable(const Mesh2d& mesh, const Sub& s) const override;
  bool unacceptable_through(const Mesh2d& mesh, const Sub& s, VertexIndex m) const override;
  void requeue(const Mesh2d& mesh, VertexIndex m, const Sub& split,
               const std::function<void(const Sub&)>& offer,
               const std::function<void(const Sub&)>& push) const override;
};

/// Is vertex p a 1-feature-size witness for subsegment s (docs/ALGORITHMS.md §3)? Decided from
/// labels only: an input point that is not an end of s, or a vertex inside another input
/// segment that contains no end of s.
bool is_1fs_witness(const Mesh2d& mesh, VertexIndex p, const Sub& s);

/// |s| > 2 |s'| for some s' in Spind(s) (Algorithm 3's second clause), exactly.
bool longer_than_twice_spindle_min(const Mesh2d& mesh, const Sub& s);

/// Offers the two halves of `split` (new: tested in full), and pushes every other
/// subsegment with an end adjacent to m that `rule` says m has made unacceptable.
void offer_near(const SegmentRule& rule, const Mesh2d& mesh, VertexIndex m, const Sub& split,
                const std::function<void(const Sub&)>& offer,
                const std::function<void(const Sub&)>& push);

}  // namespace delfs::refine2d
