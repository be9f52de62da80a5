// SPDX-License-Identifier: GPL-3.0-or-later
/// \file estimate_3d.h
/// Local feature size on the segments of a 3D PLC: Algorithm 4 of Rand and Walkington
/// (Section 5), Steps 0, 1a, 1b, 2a, 2b, on one Delaunay tetrahedralization of all vertices
/// and one constrained Delaunay triangulation per face in the face's own orthonormal
/// plane coordinates. Theorems 4 and 5: after Step 2b every subsegment s satisfies
///   min(fs_1(s)/16, lfs(s)/4) <= |s| <= min(sqrt(2) fs_1(s), 5/3 lfs(s)).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "delfs/error.h"
#include "delfs/plc.h"
#include "delfs/run.h"

namespace delfs {

/// Step 2a splits every subsegment into fourths (the paper's proof) or halves (the
/// variant the paper reports to terminate in practice, with about half the output).
enum class Step2aSplit { kFourths, kHalves };

struct Estimate3dOptions {
  Step2aSplit step2a = Step2aSplit::kFourths;
  std::size_t max_vertices = 20'000'000;
  /// Seconds of refinement (counted from the end of Step 0); 0: none.
  double time_limit_seconds = 0;
  /// Keep the face triangulations and subsegments after every step (for the per-step
  /// pictures and --snapshots).
  bool keep_snapshots = false;
  /// Also export the final Delaunay tetrahedra.
  bool keep_tetrahedra = false;
  std::function<void(const Progress&)> progress;
  /// As Estimate2dOptions::cancel: set to true, the run stops within a second (kCancelled)
  /// with a partial result; in Step 0, before every input point is in, one with no
  /// vertices, and after that the Delaunay mesh of the input points without face
  /// triangles (Step 0 looks at it every 1024 points and before every face mesh).
  const std::atomic<bool>* cancel = nullptr;
};

enum class VertexKind3 : std::uint8_t { kInputPoint, kSegmentInterior, kFaceInterior };

/// A final vertex and its label (docs/ALGORITHMS.md §2).
struct MeshVertex3 {
  Point3 p;
  VertexKind3 kind = VertexKind3::kInputPoint;
  std::uint32_t feature = 0;  ///< PointId, SegmentId or FaceId value, by kind
};

struct Subsegment3 {
  std::uint32_t a = 0, b = 0;  ///< vertex indices; a nearer the input segment's first end
  SegmentId segment;
};

/// Is the subsegment with ends a and b (vertex indices) an end segment, one with an input
/// point as an end (docs/ALGORITHMS.md §3)? The input points are the vertices
/// [0, input_points).
constexpr bool is_end_segment(std::uint32_t a, std::uint32_t b, std::size_t input_points) {
  return a < input_points || b < input_points;
}

/// A triangle of a face's final triangulation (inside the face), counter-clockwise
/// around the face's frame normal.
struct FaceTriangle {
  std::array<std::uint32_t, 3> v{};
  FaceId face;
};

/// The state after one step: its record, and with keep_snapshots the subsegments and face
/// triangulations as they were then.
struct StepSnapshot : StepRecord {
  std::vector<Subsegment3> subsegments;      ///< only with keep_snapshots
  std::vector<FaceTriangle> face_triangles;  ///< only with keep_snapshots
};

/// The shape is Estimate2dResult's where the two mean the same thing (see there).
struct Estimate3dResult {
  RunStatus status = RunStatus::kComplete;
  std::string stop_message;            ///< why a partial run stopped
  std::string stopped_in_step;         ///< the step that was running when it stopped
  Step2aSplit step2a = Step2aSplit::kFourths;
  /// Input points first (index = PointId value), then inserted vertices in order.
  std::vector<MeshVertex3> vertices;
  std::vector<Subsegment3> subsegments;       ///< segment by segment, along each
  std::vector<FaceTriangle> face_triangles;   ///< face by face
  std::vector<std::array<std::uint32_t, 4>> tetrahedra;  ///< only with keep_tetrahedra
  std::size_t input_points = 0;
  /// N(q0): distance from each input point to its nearest neighbour in the final mesh
  /// (not squared), and that neighbour's vertex index.
  std::vector<double> nearest_distance;
  std::vector<std::uint32_t> nearest;
  std::vector<StepSnapshot> steps;            ///< one per step run, in order
  std::size_t unsafe_triangles = 0;           ///< Step 2b triangles dropped by the safety rule
};

/// Runs Algorithm 4 on a valid 3D PLC (validate() returned nothing, topology built).
/// Errors: kNoPoints (fewer than two input points).
Result<Estimate3dResult> estimate_3d(const Plc3& plc, const Estimate3dOptions& options = {});

}  // namespace delfs
