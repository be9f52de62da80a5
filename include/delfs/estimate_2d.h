// SPDX-License-Identifier: GPL-3.0-or-later
/// \file estimate_2d.h
/// Local feature size at the input points of a 2D PLC by Delaunay refinement
/// (Rand and Walkington, Sections 1 and 4):
/// - Algorithm 1 (Ruppert, conformity only): split every subsegment whose diametral disk
///   holds a vertex. Non-acute input only. Theorem 1: lfs/2 <= N(q0) <= sqrt(2) lfs.
/// - Algorithm 3 (any input angles): split s when an endpoint has a Delaunay neighbour p
///   strictly inside the diametral disk of s and either p is a 1-feature-size witness for
///   s or |s| > 2 min over Spind(s). Theorems 2 and 3: lfs/2 <= N(q0) <= sqrt(2) lfs.
/// N(q0) is the distance from input point q0 to its nearest neighbour in the final mesh.
#pragma once

#include <array>
#include <cstdint>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "delfs/error.h"
#include "delfs/plc.h"
#include "delfs/run.h"

namespace delfs {

enum class Algorithm2d { kLfs, kRuppert };

struct Estimate2dOptions {
  Algorithm2d algorithm = Algorithm2d::kLfs;
  /// Algorithm 1 on input with an angle under 90 degrees: refuse (false) or run anyway.
  bool force = false;
  std::size_t max_vertices = 20'000'000;  ///< total vertices, input points included
  /// Seconds of refinement (counted from the end of Step 0); 0: none.
  double time_limit_seconds = 0;
  std::function<void(const Progress&)> progress;  ///< called about every 1024 insertions
  /// When set and it becomes true (a Ctrl-C handler, another thread), the run stops at
  /// its next check, within a second, with status kCancelled and a partial result: the
  /// mesh so far, or, stopped in Step 0 before every input point is in, no vertices (as
  /// before Step 0). Step 0 looks at it every 1024 points, the refinement as it looks at
  /// the time limit. Not owned; must outlive the run.
  const std::atomic<bool>* cancel = nullptr;
};

enum class VertexKind : std::uint8_t { kInputPoint, kSegmentInterior };

/// A vertex of the final mesh and the label that says where it lives (docs/ALGORITHMS.md §2).
struct MeshVertex2 {
  Point2 p;
  VertexKind kind = VertexKind::kInputPoint;
  std::uint32_t feature = 0;  ///< PointId value for an input point, SegmentId value otherwise
};

/// A piece of an input segment between two consecutive mesh vertices on it.
struct Subsegment2 {
  std::uint32_t a = 0, b = 0;  ///< vertex indices; a is nearer the input segment's first end
  SegmentId segment;
};

/// The shape is Estimate3dResult's where the two mean the same thing: status and
/// stop_message, stopped_in_step, vertices, subsegments, input_points, nearest_distance,
/// nearest, steps.
struct Estimate2dResult {
  RunStatus status = RunStatus::kComplete;
  Algorithm2d algorithm = Algorithm2d::kLfs;
  /// Input points first (index = PointId value), then inserted vertices in insertion order.
  std::vector<MeshVertex2> vertices;
  /// Finite triangles of the Delaunay triangulation of all vertices, counter-clockwise.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// All subsegments, input segment by input segment, each from its first end to its last.
  std::vector<Subsegment2> subsegments;
  std::size_t input_points = 0;
  /// N(q0): distance from each input point to its nearest neighbour in the final mesh
  /// (not squared), and that neighbour's vertex index.
  std::vector<double> nearest_distance;
  std::vector<std::uint32_t> nearest;
  std::vector<StepRecord> steps;        ///< "0" then "refine", as far as the run got
  std::string stop_message;             ///< why a partial run stopped (empty when complete)
  std::string stopped_in_step;          ///< the step running when it stopped ("refine"), else empty
};

/// Runs Algorithm 1 or 3 on a valid PLC (validate() returned nothing).
/// Errors: kNoPoints (fewer than two points), kAcuteInputAngle (Algorithm 1 without force).
Result<Estimate2dResult> estimate_2d(const Plc2& plc, const Estimate2dOptions& options = {});

/// The smallest angle between two input segments sharing an end, in degrees, and where
/// (the shared point and the two segments); angle 180 when no two segments share an end.
struct SmallestAngle {
  double degrees = 180;
  PointId apex;
  SegmentId first, second;
};
SmallestAngle smallest_input_angle(const Plc2& plc);

}  // namespace delfs
