// SPDX-License-Identifier: GPL-3.0-or-later
/// \file validate.h
/// Validation of a PLC before any refinement, with exact predicates (refinement of an
/// invalid PLC need not terminate). Returns the first problem found, as an Error whose
/// message is one sentence naming the ids in the file's own numbering (`id + first_id`)
/// and whose line is the line of the offending record. Runs in O(n log n + k) using
/// bounding-box intersection to find candidate pairs, never an all-pairs scan.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "delfs/error.h"
#include "delfs/plc.h"

namespace delfs {

/// 2D: no points (kNoPoints), non-finite coordinates, duplicate points, ids out of range,
/// zero-length segments, duplicate segments, segments that cross or overlap, an input
/// point inside a segment.
std::optional<Error> validate(const Plc2& plc);

/// The default planarity tolerance: TetGen's default for its coplanarity tolerance `-T`
/// (1e-8). Ours is a distance relative to the face's size (docs/formats.md, "Faces that are planar
/// up to rounding"; docs/ALGORITHMS.md §7).
inline constexpr double kDefaultPlanarityTolerance = 1e-8;

struct ValidateOptions {
  /// A face is accepted when every one of its points lies within `planarity_tolerance` x
  /// (the diagonal of the bounding box of its points) of its plane (`face_plane`: Newell
  /// normal through the centroid). 0: exactly coplanar only (exact predicates). When
  /// positive, the questions "does a point lie in a face", "does a segment meet a face",
  /// "do two faces overlap" are asked of the planar model: a point within that band of a
  /// face's plane counts as lying in the plane.
  double planarity_tolerance = kDefaultPlanarityTolerance;
};

/// 3D: the 2D kinds (in 3D), then: polygons with too few corners, non-planar faces beyond
/// the tolerance (the message reports the largest deviation), zero-area or
/// self-intersecting polygons, hole points outside their face, duplicate faces, a
/// segment crossing a face, an input point inside a face it is not part of, faces that
/// intersect other than along shared segments and points.
/// Precondition: `build_topology(plc)` has been called.
std::optional<Error> validate(const Plc3& plc, const ValidateOptions& options = {});

/// How far the faces of a PLC are from planar: the worst relative deviation (distance of a
/// point from its face's plane over the face's size, as `validate` measures it), the face
/// and point attaining it, and how many faces are not exactly planar. Faces that are
/// exactly planar count 0. Precondition: as for `validate`, on a PLC it accepted.
struct Planarity {
  double worst_deviation = 0;
  std::int64_t face = -1;   ///< user's numbering (id + first_id); -1 when all are exact
  std::int64_t point = -1;  ///< user's numbering; -1 when all are exact
  std::size_t faces_off_plane = 0;  ///< faces not exactly planar
};
Planarity planarity(const Plc3& plc);

/// Merge adjacent coplanar faces (sharing at least one segment, on opposite sides of it)
/// into one face; segments between merged faces that no other face or free segment uses
/// are removed. Coplanar means: with tolerance 0, exactly; otherwise each face within the
/// planarity tolerance of the other's plane, and a group is merged only when its merged
/// face is still within the tolerance of its own plane, so that validation with the same
/// options accepts what the merge built. Then the points that bound nothing any more are
/// dropped: those strictly inside a merged face that end no segment and lie on no other
/// face, and those on a merged face's boundary that end exactly two segments, collinear
/// with the point strictly between their other ends (exact predicates), the two segments
/// becoming one. One warning in `plc.warnings` gives their number and the first of each
/// kind, in the file's numbering; the points after them are renumbered to close the gaps
/// (the kept points stay in file order). Faces and segments are renumbered; rebuilds
/// topology. Used by `--merge-coplanar` for OFF and STL input.
void merge_coplanar_faces(Plc3& plc, const ValidateOptions& options = {});

}  // namespace delfs
