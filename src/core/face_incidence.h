// SPDX-License-Identifier: GPL-3.0-or-later
/// \file face_incidence.h
/// Private: which input faces hold each input segment and each input point, by labels
/// (build_topology's Face3::segments and Face3::points, inverted). For the writers, the
/// domain count and the report; the refinement keeps its own (Mesh3d, typed ids).
#pragma once

#include <cstdint>
#include <vector>

#include "delfs/plc.h"

namespace delfs {

struct FaceIncidence {
  std::vector<std::vector<std::uint32_t>> of_segment;  ///< face ids per segment, increasing
  std::vector<std::vector<std::uint32_t>> of_point;    ///< face ids per point, increasing
};

/// Precondition: build_topology has been called.
inline FaceIncidence face_incidence(const Plc3& plc) {
  FaceIncidence f;
  f.of_segment.resize(plc.segments.size());
  f.of_point.resize(plc.points.size());
  for (std::uint32_t face = 0; face < plc.faces.size(); ++face) {
    for (const SegmentId s : plc.faces[face].segments) f.of_segment[s.value].push_back(face);
    for (const PointId p : plc.faces[face].points) f.of_point[p.value].push_back(face);
  }
  return f;
}

}  // namespace delfs
