// SPDX-License-Identifier: GPL-3.0-or-later
/// \file face_mesh.h
/// One face's 2D mesh for Algorithm 4: a constrained Delaunay triangulation of the mesh
/// vertices on the face, in an orthonormal frame of the face's plane (so that "Delaunay"
/// means what it means in the plane: empty circumcircles in the plane's own metric), with
/// the face's current subsegments as constraints (ALGORITHMS.md §5.1). Every triangle knows
/// whether it lies inside the face (non-convex outlines, holes); that status is set by a
/// flood fill at Step 0 and then kept locally at each insertion.
#pragma once

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_face_base_2.h>
#include <CGAL/Triangulation_data_structure_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <array>
#include <cstdint>
#include <vector>

#include "core/predicates.h"
#include "core/segment_chains.h"
#include "delfs/plc.h"

namespace delfs::refine3d {

struct FaceTriangleInfo {
  bool inside = false;  ///< the triangle lies inside the face
  bool known = false;   ///< scratch for the local update after an insertion
};

using FmVb = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, Kernel>;
using FmFb = CGAL::Constrained_triangulation_face_base_2<
    Kernel, CGAL::Triangulation_face_base_with_info_2<FaceTriangleInfo, Kernel>>;
using FmTds = CGAL::Triangulation_data_structure_2<FmVb, FmFb>;
using FaceCdt2 = CGAL::Constrained_Delaunay_triangulation_2<
    Kernel, FmTds, CGAL::No_constraint_intersection_requiring_constructions_tag>;

class FaceMesh {
 public:
  using VertexHandle = FaceCdt2::Vertex_handle;
  using FaceHandle = FaceCdt2::Face_handle;

  /// Step 0 for face f: its input points (mesh vertex index = PointId value) and its
  /// segments as constraints; the inside marked by flood fill from the unbounded region
  /// and from the face's hole points (TetGen's facet semantics). `handles` receives the
  /// handle of each of the face's points, in the order of Face3::points.
  FaceMesh(const Plc3& plc, FaceId f, std::vector<VertexHandle>& handles);

  FaceId id() const { return id_; }
  const FaceCdt2& cdt() const { return cdt_; }

  /// Plane coordinates of a 3D point: its orthogonal projection onto the face's plane,
  /// in the frame (origin, u, v). Rounded, like any construction.
  CPoint2 to_plane(const CPoint3& p) const;

  /// Inserts vertex m (at 3D point p) splitting the constrained edge between va and vb,
  /// as an edge split (p is within rounding of the segment; its label says it is on it).
  VertexHandle insert_on_constraint(VertexIndex m, const CPoint3& p, VertexHandle va,
                                    VertexHandle vb);

  /// Where a candidate point falls: inside `face`, or on its unconstrained edge `edge`.
  struct Spot {
    FaceHandle face;
    int edge = -1;  ///< 0..2 when the point is on that edge of `face`
    explicit operator bool() const { return face != FaceHandle(); }
  };

  /// Where a candidate point (a circumcentre) falls, walking straight from triangle
  /// `from`'s centroid: the triangle holding it (or the unconstrained edge it is on), or a
  /// null spot when the walk leaves the face, crosses or meets a constraint, or meets a
  /// vertex (ALGORITHMS.md §5.2). A constrained Delaunay triangle sees no vertex inside its
  /// circumcircle, so a walk to its circumcentre meets a vertex only behind a constraint.
  Spot locate_visible(const CPoint2& c, FaceHandle from) const;
  /// The triangles all locate_visible calls on this mesh have stepped through so far.
  std::uint64_t walk_steps() const { return walk_steps_; }

  /// Inserts vertex m at plane point c at `spot` (from locate_visible, inside the face);
  /// the new triangles inherit the status of the triangle(s) it falls in.
  VertexHandle insert_at(VertexIndex m, const CPoint2& c, const Spot& spot);

  /// Counts the changes to this mesh (every insertion, on a constraint or inside). Two
  /// calls that see the same revision see the same triangulation, so a walk
  /// (locate_visible) repeated at the same revision gives the same answer.
  std::uint64_t revision() const { return revision_; }

  /// Is this finite triangle inside the face?
  static bool inside(FaceHandle t) { return t->info().inside; }

  /// Calls f(FaceHandle) for every finite inside triangle incident to v.
  template <class F>
  void for_each_inside_triangle_at(VertexHandle v, F&& f) const {
    auto c = cdt_.incident_faces(v), done = c;
    if (c == nullptr) return;
    do {
      if (!cdt_.is_infinite(c) && c->info().inside) f(FaceHandle(c));
    } while (++c != done);
  }

  /// Is (a, b, c) still a triangle of this mesh, inside the face? Sets `t` if so.
  bool find_triangle(VertexHandle a, VertexHandle b, VertexHandle c, FaceHandle& t) const;

  /// All inside triangles as mesh vertex indices, counter-clockwise, each starting at its
  /// smallest index, sorted (deterministic).
  std::vector<std::array<VertexIndex, 3>> inside_triangles() const;

 private:
  struct Sides {
    CPoint2 from, to;          // the split constraint, as oriented in its left triangle
    bool left_inside = false, right_inside = false;
  };
  void mark_by_flood_fill();
  void update_status_around(VertexHandle m, const Sides& sides);

  FaceId id_;
  FaceCdt2 cdt_;
  CPoint3 origin_;
  std::array<double, 3> u_{}, v_{};
  std::vector<CPoint2> holes_;  // the face's hole points in plane coordinates
  std::uint64_t revision_ = 0;
  mutable std::uint64_t walk_steps_ = 0;
};

}  // namespace delfs::refine3d
