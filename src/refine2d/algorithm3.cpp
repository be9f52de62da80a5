// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 3 of the paper (Section 4): lfs at input points for any input angles.
#include "refine2d/rules.h"

namespace delfs::refine2d {

bool is_1fs_witness(const Mesh2d& mesh, VertexIndex p, const Sub& s) {
  if (mesh.is_input_point(p)) return p != s.a && p != s.b;
  const SegmentId other{mesh.feature(p)};
  return segment_point_is_1fs_witness(other, mesh.plc().segments[other.value], s,
                                      mesh.input_point_count());
}

bool longer_than_twice_spindle_min(const Mesh2d& mesh, const Sub& s) {
  // Spind(s) = {s} for a non-end segment, for which |s| > 2|s| never holds.
  const CPoint2& a = mesh.point(s.a);
  const CPoint2& b = mesh.point(s.b);
  for (VertexIndex q0 : {s.a, s.b}) {
    if (!mesh.is_input_point(q0)) continue;
    for (SegmentId t : mesh.plc_segments_at(q0)) {
      const Sub e = mesh.end_sub_at(q0, t);
      if (compare_length_to_scaled(a, b, 2.0, mesh.point(e.a), mesh.point(e.b)) ==
          CGAL::POSITIVE) {
        return true;
      }
    }
  }
  return false;
}

// Unacceptability (Section 4): an end q of s has a Delaunay neighbour p strictly inside
// the diametral disk of s, and either p is a 1-fs witness for s or |s| is more than twice
// the shortest segment in Spind(s).
bool Algorithm3Rule::is_unacceptable(const Mesh2d& mesh, const Sub& s) const {
  const CPoint2& a = mesh.point(s.a);
  const CPoint2& b = mesh.point(s.b);
  bool inside_any = false;
  bool witness = false;
  for (VertexIndex q : {s.a, s.b}) {
    mesh.for_each_neighbour(q, [&](VertexIndex p) {
      if (witness || !in_diametral_disk(a, b, mesh.point(p))) return;
      inside_any = true;
      if (is_1fs_witness(mesh, p, s)) witness = true;
    });
    if (witness) return true;
  }
  return inside_any && longer_than_twice_spindle_min(mesh, s);
}

bool Algorithm3Rule::unacceptable_through(const Mesh2d& mesh, const Sub& s, VertexIndex m) const {
  if (!in_diametral_disk(mesh.point(s.a), mesh.point(s.b), mesh.point(m))) return false;
  return is_1fs_witness(mesh, m, s) || longer_than_twice_spindle_min(mesh, s);
}

void Algorithm3Rule::requeue(const Mesh2d& mesh, VertexIndex m, const Sub& split,
                             const std::function<void(const Sub&)>& offer,
                             const std::function<void(const Sub&)>& push) const {
  offer_near(*this, mesh, m, split, offer, push);
  // Splitting an end segment at q0 shortens Spind of every end segment at q0.
  for (VertexIndex q0 : {split.a, split.b}) {
    if (mesh.is_input_point(q0)) mesh.for_each_incident_sub(q0, offer);
  }
}

}  // namespace delfs::refine2d
