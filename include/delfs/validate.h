// SPDX-License-Identifier: GPL-3.0-or-later
/// \file validate.h
/// Validation of a PLC before any refinement, with exact predicates (refinement of an
/// invalid PLC need not terminate). Returns the first problem found, as an Error whose
/// message is one sentence naming the ids in the file's own numbering (`id + first_id`)
/// and whose line is the line of the offending record. Runs in O(n log n + k) using
/// bounding-box intersection to find candidate pairs, never an all-pairs scan.
#pragma once

#include <optional>

#include "delfs/error.h"
#include "delfs/plc.h"

namespace delfs {

/// 2D: no points (kNoPoints), non-finite coordinates, duplicate points, ids out of range,
/// zero-length segments, duplicate segments, segments that cross or overlap, an input
/// point inside a segment.
std::optional<Error> validate(const Plc2& plc);

/// 3D: the 2D kinds (in 3D), then: polygons with too few corners, non-planar faces (the
/// message reports the largest deviation from the best plane), zero-area or
/// self-intersecting polygons, hole points outside their face, duplicate faces, a
/// segment crossing a face, an input point inside a face it is not part of, faces that
/// intersect other than along shared segments and points.
/// Precondition: `build_topology(plc)` has been called.
std::optional<Error> validate(const Plc3& plc);

/// Merge adjacent coplanar faces (exactly coplanar, sharing at least one segment) into one
/// face; segments between merged faces that no other face or free segment uses are
/// removed. Ids of points are unchanged; faces and segments are renumbered; rebuilds
/// topology. Used by `--merge-coplanar` for OFF and STL input.
void merge_coplanar_faces(Plc3& plc);

}  // namespace delfs
