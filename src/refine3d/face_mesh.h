// SPDX-License-Identifier: GPL-3.0-or-later
/// \file face_mesh.h
/// One face's 2D mesh for Algorithm 4: a constrained Delaunay triangulation of the mesh
/// vertices on the face, in an orthonormal frame of the face's plane (so that "Delaunay"
/// means what it means in the plane: empty circumcircles in the plane's own metric), with
/// the face's current subsegments as constraints (docs/ALGORITHMS.md §5.1). Every triangle knows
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
#include <string>
#include <unordered_map>
#include <vector>

#include "core/predicates.h"
#include "core/segment_chains.h"
#include "delfs/plc.h"

namespace delfs::refine3d {

struct FaceTriangleInfo {
  // Four bytes, packed: a face mesh holds about two triangles per vertex, and these flags
  // are a third of each CGAL triangle record's payload beside its six handles.
  std::uint32_t inside : 1 = 0;  ///< the triangle lies inside the face
  std::uint32_t known : 1 = 0;   ///< scratch for the local update after an insertion
  /// Step 2b: this triangle is in its queue. Every triangle an insertion makes or changes
  /// (CGAL reuses a flipped triangle's record) has the new vertex as a corner, and the
  /// insertion clears their flags (FaceMesh::changed), so a flag always speaks of the
  /// triangle the record holds now.
  std::uint32_t queued : 1 = 0;

  /// Step 2b: the vertex q whose subsegment made this triangle's circumcentre unsafe when
  /// the safety rule last dropped it (step2b_triangle_safe's `witness`), or kNoVertex.
  /// While q is still in the circumcentre's conflict zone with such a subsegment, the
  /// rule's answer is still "unsafe", found without walking or searching the zone again.
  /// Cleared with `queued`, for the same reason. It is only a shortcut: a vertex index of
  /// 2^29 - 1 or more is not kept (the next test is then a full one).
  VertexIndex unsafe_at() const { return witness_ == kNoWitness ? kNoVertex : witness_; }
  void set_unsafe_at(VertexIndex q) { witness_ = q < kNoWitness ? q : kNoWitness; }

 private:
  static constexpr std::uint32_t kNoWitness = (1u << 29) - 1;
  std::uint32_t witness_ : 29 = kNoWitness;
};
static_assert(sizeof(FaceTriangleInfo) == 4);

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
  /// Empty, or why this mesh could not be made: the rounded projection into the face's
  /// plane lost part of the face (two points onto one, all onto a line, a point onto a
  /// segment, segments crossing, or an overflow), which only inputs whose extent dwarfs
  /// their smallest features by about 16 orders of magnitude can do. The mesh is then
  /// unusable, and Step 0 stops the run (a precision stop).
  const std::string& problem() const { return problem_; }
  const FaceCdt2& cdt() const { return cdt_; }

  /// Plane coordinates of a 3D point: its orthogonal projection onto the face's plane,
  /// in the frame (origin, u, v). Rounded, like any construction. The plane is the face's
  /// `face_plane` (docs/ALGORITHMS.md §7): for an exactly planar face the plane of three of
  /// its corners (origin at one of them), for a face planar only up to rounding the plane
  /// through its centroid with its Newell normal. Input points keep their 3D place; their
  /// projections are this mesh's vertices.
  CPoint2 to_plane(const CPoint3& p) const;
  /// The 3D point of plane point c: origin + c.x u + c.y v (rounded).
  CPoint3 to_space(const CPoint2& c) const;
  /// Is the face exactly planar (so that its plane holds its 3D corners exactly)?
  bool exactly_planar() const { return exactly_planar_; }

  /// Where Step 2b inserts the circumcentre of inside triangle t, whose corners are at the
  /// 3D points a, b, c: for an exactly planar face, their 3D circumcentre (in the plane);
  /// for a face planar only up to rounding, the circumcentre of t in the face's plane,
  /// lifted into that plane, so that every vertex inserted inside the face lies in the
  /// face's plane (a 3D circumcentre of corners off the plane could lie farther off).
  CPoint3 circumcentre(FaceHandle t, const CPoint3& a, const CPoint3& b, const CPoint3& c) const;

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
  /// vertex (docs/ALGORITHMS.md §5.2). A constrained Delaunay triangle sees no vertex inside its
  /// circumcircle, so a walk to its circumcentre meets a vertex only behind a constraint.
  /// Its answers are remembered until this mesh next changes and given again for the same
  /// `from` and c; and a point strictly outside slabs that hold every vertex of the mesh is
  /// answered null without walking. Both give the walk's own answer (face_mesh.cpp).
  Spot locate_visible(const CPoint2& c, FaceHandle from) const;

  /// What locate_visible did: walks made, answers remembered, answers from the slabs,
  /// triangles stepped through by the walks. For tests and profiles.
  struct WalkStats {
    std::uint64_t walks = 0, reused = 0, excluded = 0, steps = 0;
  };
  const WalkStats& walk_stats() const { return walk_stats_; }
  /// false: locate_visible walks every time (for tests: the answers must be the same).
  void set_walk_reuse(bool on) {
    reuse_walks_ = on;
    walk_memo_.clear();
  }

  /// Inserts vertex m at plane point c at `spot` (from locate_visible, inside the face);
  /// the new triangles inherit the status of the triangle(s) it falls in.
  VertexHandle insert_at(VertexIndex m, const CPoint2& c, const Spot& spot);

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
  /// How many triangles inside_triangles() would list.
  std::size_t inside_triangle_count() const;

 private:
  struct Sides {
    CPoint2 from, to;          // the split constraint, as oriented in its left triangle
    bool left_inside = false, right_inside = false;
  };
  void mark_by_flood_fill();
  void update_status_around(VertexHandle m, const Sides& sides);
  /// The straight walk itself (locate_visible without its shortcuts).
  Spot walk_visible(const CPoint2& c, FaceHandle from) const;
  /// After every insertion: forget the walks' answers, widen the slabs.
  void changed(VertexHandle m);
  bool outside_slabs(const CPoint2& c) const;
  void add_to_slabs(const CPoint2& p) const;

  FaceId id_;
  std::string problem_;
  FaceCdt2 cdt_;
  CPoint3 origin_;
  Point3 u_, v_;  ///< orthonormal axes of the plane, in space
  bool exactly_planar_ = true;
  std::vector<CPoint2> holes_;  // the face's hole points in plane coordinates

  // locate_visible's answers since the last change, by `from` triangle (handles are
  // stable while the mesh does not change).
  struct WalkAnswer {
    CPoint2 c;
    Spot spot;
  };
  mutable std::unordered_map<const void*, WalkAnswer> walk_memo_;
  // Slabs holding every vertex: for each direction ab, the vertices lo and hi extreme
  // across it (every vertex p has det(b - a, p - lo) >= 0 >= det(b - a, p - hi)). Made at
  // the first walk, then widened at every insertion.
  struct Slab {
    CPoint2 a, b, lo, hi;
  };
  static constexpr std::size_t kMaxSegmentSlabs = 8;
  std::vector<std::array<CPoint2, 2>> slab_directions_;  // the face's segments, if few
  mutable std::vector<Slab> slabs_;
  mutable bool slabs_made_ = false;
  bool reuse_walks_ = true;
  mutable WalkStats walk_stats_;
};

}  // namespace delfs::refine3d
