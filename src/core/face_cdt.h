// SPDX-License-Identifier: GPL-3.0-or-later
/// \file face_cdt.h
/// Private: the constrained Delaunay triangulation of a face's points in its frame, with
/// the regions of the plane that the constraints cut out labelled. Shared by
/// `triangulate_face`, face validation (hole points) and coplanar-face merging, so that
/// all three agree on what "inside the face" means.
#pragma once

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Handle_hash_function.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <array>
#include <deque>
#include <unordered_set>
#include <utility>
#include <vector>

#include "core/face_geometry.h"
#include "core/predicates.h"
#include "delfs/plc.h"

namespace delfs {

/// The rule for which triangles of a face's constrained triangulation lie inside the face
/// (TetGen's facet semantics, docs/ALGORITHMS.md §1): a triangle is outside when the
/// unbounded region or one of the face's hole points (`holes`, already in the CDT's plane)
/// reaches it without crossing a constraint; every other triangle is inside. Calls
/// `mark_outside(t)` on every outside triangle, infinite ones included; it marks t and
/// returns true, or returns false when t was already marked. The one statement of the rule:
/// FaceCdt (validation, `triangulate_face`) and the refinement's face meshes
/// (refine3d::FaceMesh) both call it.
template <class Cdt, class Holes, class MarkOutside>
void flood_outside(const Cdt& cdt, const Holes& holes, MarkOutside mark_outside) {
  if (cdt.dimension() < 2) return;
  // Breadth first, no recursion: faces can have millions of triangles.
  std::deque<typename Cdt::Face_handle> queue;
  auto seed = [&](typename Cdt::Face_handle t) {
    if (mark_outside(t)) queue.push_back(t);
  };
  auto around = cdt.incident_faces(cdt.infinite_vertex()), done = around;
  do seed(around); while (++around != done);
  for (const auto& hole : holes) seed(cdt.locate(hole));
  while (!queue.empty()) {
    const typename Cdt::Face_handle t = queue.front();
    queue.pop_front();
    for (int i = 0; i < 3; ++i) {
      if (!t->is_constrained(i)) seed(t->neighbor(i));
    }
  }
}

/// Per-triangle data: the region (connected set of triangles not separated by a
/// constraint) it belongs to.
struct FaceCdtFaceInfo {
  int region = -1;
};

using FaceCdtVertexBase = CGAL::Triangulation_vertex_base_with_info_2<PointId, Kernel>;
using FaceCdtFaceBase = CGAL::Constrained_triangulation_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<FaceCdtFaceInfo, Kernel>>;
using FaceCdtTds = CGAL::Triangulation_data_structure_2<FaceCdtVertexBase, FaceCdtFaceBase>;
/// Intersecting constraints throw instead of creating intersection vertices: a face
/// triangulation never invents points.
using FaceCdtBase = CGAL::Constrained_Delaunay_triangulation_2<Kernel, FaceCdtTds,
                                                               CGAL::No_constraint_intersection_tag>;

/// A CDT of some of a PLC's points (projected by a face frame) with constraints between
/// them, its triangles grouped into regions. Region 0 is the unbounded one (it holds the
/// infinite triangles); the others are bounded regions of the plane cut out by the
/// constraints.
class FaceCdt {
 public:
  using Cdt = FaceCdtBase;
  using FaceHandle = Cdt::Face_handle;
  using VertexHandle = Cdt::Vertex_handle;
  static constexpr int kUnbounded = 0;

  /// Triangulates `points` (distinct ids) with `constraints` (pairs of ids among
  /// `points`). `valid()` is false when two points project to the same place or two
  /// constraints intersect other than at shared points.
  FaceCdt(const Plc3& plc, const FaceFrame& frame, const std::vector<PointId>& points,
          const std::vector<std::pair<PointId, PointId>>& constraints);

  bool valid() const { return valid_; }
  const Cdt& cdt() const { return cdt_; }
  const FaceFrame& frame() const { return frame_; }
  /// Number of regions, the unbounded one included (0 when the points are collinear).
  int region_count() const { return region_count_; }

  /// Where a point of the plane (already projected) lies.
  enum class Place { kInRegion, kOnVertex, kOnConstraint };
  struct Location {
    Place place = Place::kInRegion;
    int region = kUnbounded;
    FaceHandle face;
  };
  Location locate(const CPoint2& p) const;

  /// The vertex of input point `id`, or a null handle if `id` was not inserted.
  VertexHandle vertex(PointId id) const;

  /// The finite triangles inside the face whose hole points are `holes` (projected by the
  /// frame), by the rule of `flood_outside`: as input point ids, counter-clockwise in the
  /// frame, each rotated to start at its smallest id, and sorted (a deterministic list).
  template <class Holes>
  std::vector<std::array<PointId, 3>> inside_triangles(const Holes& holes) const {
    std::unordered_set<FaceHandle, CGAL::Handle_hash_function> outside;
    flood_outside(cdt_, holes, [&](FaceHandle t) { return outside.insert(t).second; });
    std::vector<std::array<PointId, 3>> out;
    if (cdt_.dimension() < 2) return out;
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
      if (outside.count(f) != 0) continue;
      out.push_back(canonical_triangle(f->vertex(0)->info(), f->vertex(1)->info(),
                                       f->vertex(2)->info()));
    }
    sort_triangles(out);
    return out;
  }

  /// (a, b, c) rotated so that the smallest id comes first (orientation kept).
  static std::array<PointId, 3> canonical_triangle(PointId a, PointId b, PointId c);
  static void sort_triangles(std::vector<std::array<PointId, 3>>& triangles);

 private:
  void label_regions();

  Cdt cdt_;
  FaceFrame frame_;
  bool valid_ = true;
  int region_count_ = 0;
  std::vector<std::pair<PointId, VertexHandle>> vertices_;  ///< sorted by id
};

/// Three corners of face f that are not collinear (exact), chosen to span the face well
/// (far apart, large triangle) so that distances to their plane mean something. Returns
/// false when all the face's points are collinear (or there are fewer than three).
bool face_plane_corners(const Plc3& plc, FaceId f, std::array<PointId, 3>& corners);
/// The same for a face given by its polygons (not necessarily in `plc.faces`).
bool face_plane_corners(const Plc3& plc, const Face3& face, std::array<PointId, 3>& corners);

}  // namespace delfs
