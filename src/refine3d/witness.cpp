// SPDX-License-Identifier: GPL-3.0-or-later
// The witness tests of docs/ALGORITHMS.md §3, decided from vertex labels: two features of a
// valid PLC are disjoint exactly when their point sets share no input point.
#include "refine3d/steps.h"

namespace delfs::refine3d {

bool is_1fs_witness(const Mesh3d& mesh, VertexIndex p, const Sub& s) {
  switch (mesh.kind(p)) {
    case VertexKind3::kInputPoint: return p != s.a && p != s.b;
    case VertexKind3::kFaceInterior: return false;  // faces have dimension 2
    case VertexKind3::kSegmentInterior: {
      const SegmentId other{mesh.feature(p)};
      return segment_point_is_1fs_witness(other, mesh.plc().segments[other.value], s,
                                          mesh.input_point_count());
    }
  }
  return false;
}

bool is_lfs_witness(const Mesh3d& mesh, VertexIndex p, const Sub& s) {
  // Disjoint from S, the smallest feature holding s: no endpoint of S is on p's feature.
  const Segment& own = mesh.plc().segments[s.segment.value];
  const VertexIndex a = own.a.value, b = own.b.value;
  switch (mesh.kind(p)) {
    case VertexKind3::kInputPoint: return p != a && p != b;
    case VertexKind3::kSegmentInterior: {
      const Segment& seg = mesh.plc().segments[mesh.feature(p)];
      return seg.a.value != a && seg.a.value != b && seg.b.value != a && seg.b.value != b;
    }
    case VertexKind3::kFaceInterior: {
      const FaceId f{mesh.feature(p)};
      return !mesh.face_has_point(f, a) && !mesh.face_has_point(f, b);
    }
  }
  return false;
}

bool longer_than_spindle(const Mesh3d& mesh, const Sub& s) {
  bool longer = false;
  for_each_in_spindle(mesh, s, [&](const Sub& member) {
    if (!longer && !(member == s) &&
        compare_length_to_scaled(mesh.point(s.a), mesh.point(s.b), 1.5, mesh.point(member.a),
                                 mesh.point(member.b)) == CGAL::POSITIVE) {
      longer = true;
    }
  });
  return longer;
}

}  // namespace delfs::refine3d
