// SPDX-License-Identifier: GPL-3.0-or-later
/// \file mesh_3d.h
/// The labelled mesh Algorithm 4 refines: one Delaunay tetrahedralization (CGAL) of all
/// current vertices, one FaceMesh per input face, and every input segment as a chain of
/// subsegments. Each vertex carries its label (input point, inside a segment, inside a
/// face: docs/ALGORITHMS.md §2), from which "is p on face f", the witness tests and "which
/// face meshes hold this vertex" are answered without any coordinate. All queries are
/// local: Delaunay neighbours, subsegments at a vertex, triangles at a vertex.
#pragma once

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "core/predicates.h"
#include "core/segment_chains.h"
#include "delfs/estimate_3d.h"
#include "delfs/plc.h"
#include "refine3d/face_mesh.h"

namespace delfs::refine3d {

using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<VertexIndex, Kernel>;
using Cb3 = CGAL::Delaunay_triangulation_cell_base_3<Kernel>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vb3, Cb3>;
using Delaunay3 = CGAL::Delaunay_triangulation_3<Kernel, Tds3>;

/// Where a candidate point would go in the 3D mesh (a location to reuse for insertion).
struct Location3 {
  Delaunay3::Cell_handle cell;
  Delaunay3::Locate_type type = Delaunay3::OUTSIDE_AFFINE_HULL;
  int li = 0, lj = 0;
};

/// The conflict zone of a candidate point p, as CGAL's insertion would find it: the
/// tetrahedra whose circumsphere holds p, and the facets of their boundary (in the order
/// of CGAL's search). Its vertices are the Delaunay neighbours p would have. Found by
/// Mesh3d::future_neighbours and handed to Mesh3d::insert_in_face, so that the insertion
/// does not search it again; valid only while the mesh does not change.
struct ConflictZone {
  std::vector<Delaunay3::Cell_handle> cells;
  std::vector<Delaunay3::Facet> facets;
};

/// The face meshes a vertex is in, with its handle in each, as (FaceId, handle) pairs:
/// the handles are the mesh's, the faces those of the vertex's point or segment (in the
/// same order), or the one face it lies inside.
class FaceHandles {
 public:
  FaceHandles(const FaceId* faces, FaceId face, const FaceMesh::VertexHandle* first, std::uint32_t count)
      : faces_(faces), face_(face), first_(first), count_(count) {}
  class Iterator {
   public:
    Iterator(const FaceId* face, FaceId single, const FaceMesh::VertexHandle* handle)
        : face_(face), single_(single), handle_(handle) {}
    std::pair<FaceId, FaceMesh::VertexHandle> operator*() const {
      return {face_ != nullptr ? *face_ : single_, *handle_};
    }
    Iterator& operator++() {
      if (face_ != nullptr) ++face_;
      ++handle_;
      return *this;
    }
    bool operator!=(const Iterator& other) const { return handle_ != other.handle_; }

   private:
    const FaceId* face_;
    FaceId single_;
    const FaceMesh::VertexHandle* handle_;
  };
  Iterator begin() const { return {faces_, face_, first_}; }
  Iterator end() const { return {nullptr, face_, first_ + count_}; }

 private:
  const FaceId* faces_;  // one per handle, or null: every handle's face is face_
  FaceId face_;
  const FaceMesh::VertexHandle* first_;
  std::uint32_t count_;
};

class Mesh3d {
 public:
  /// Step 0: the Delaunay tetrahedralization of the input points and, for every face, the
  /// constrained Delaunay triangulation of its points with its segments as constraints.
  /// `keep_going(vertices)` is asked every 1024 points and before every face mesh
  /// (`vertices`: those the mesh would give if it stopped there); false stops Step 0:
  /// before every point is in, the mesh is unusable (has_all_points() false: only the
  /// destructor may follow); later, it is the Delaunay mesh of the input points without
  /// face meshes, as after a precision_problem().
  explicit Mesh3d(const Plc3& plc, const std::function<bool(std::size_t)>& keep_going = {});
  /// Every input point is in the Delaunay mesh (Step 0 was not stopped before that).
  bool has_all_points() const { return has_all_points_; }

  const Plc3& plc() const { return plc_; }
  const SegmentChains& chains() const { return chains_; }
  std::size_t vertex_count() const { return records_.size(); }
  std::size_t input_point_count() const { return plc_.points.size(); }
  /// v's point, as CGAL's vertex holds it (the records keep no copy).
  const CPoint3& point(VertexIndex v) const { return records_[v].handle->point(); }
  VertexKind3 kind(VertexIndex v) const { return records_[v].kind; }
  std::uint32_t feature(VertexIndex v) const { return records_[v].feature; }
  bool is_input_point(VertexIndex v) const { return records_[v].kind == VertexKind3::kInputPoint; }

  /// The finite Delaunay neighbours of v (3D), into `out` (cleared first). The lists of
  /// the vertices asked for are kept (a few thousand) across insertions: an insertion
  /// forgets only the lists of the new vertex's neighbours, the one vertices whose
  /// neighbours it changes (docs/ALGORITHMS.md §8), and keeps the new vertex's own. The
  /// steps ask for the same corners' neighbours again and again (the profile in
  /// BENCHMARKS.md), and CGAL's walk around a vertex is the costly part.
  void neighbours(VertexIndex v, std::vector<VertexIndex>& out) const;
  /// For tests: every list served from the cache is compared with CGAL's walk (order
  /// included); neighbour_cache_hits() counts the lists served, neighbour_cache_mismatches()
  /// the ones that differ (always 0 unless the cache is broken).
  void set_neighbour_cache_check(bool on) { check_cache_ = on; }
  std::size_t neighbour_cache_hits() const { return cache_hits_; }
  std::size_t neighbour_cache_mismatches() const { return cache_mismatches_; }

  /// Is vertex p on face f (from its label)?
  bool on_face(VertexIndex p, FaceId f) const;
  /// Is input point q one of face f's points?
  bool face_has_point(FaceId f, VertexIndex q) const;
  /// Faces containing segment s.
  const std::vector<FaceId>& faces_of_segment(SegmentId s) const { return segment_faces_[s.value]; }
  /// The face meshes vertex v is in, with its handle in each.
  FaceHandles face_handles(VertexIndex v) const {
    const Record& r = records_[v];
    const FaceMesh::VertexHandle* first = face_handles_.data() + r.faces_first;
    switch (r.kind) {
      case VertexKind3::kInputPoint:
        return {input_point_faces_.data() + r.faces_first, FaceId{}, first, r.faces_count};
      case VertexKind3::kSegmentInterior:
        return {segment_faces_[r.feature].data(), FaceId{}, first, r.faces_count};
      case VertexKind3::kFaceInterior: break;
    }
    return {nullptr, FaceId{r.feature}, first, 1};
  }
  const FaceMesh& face_mesh(FaceId f) const { return *faces_[f.value]; }
  std::size_t face_count() const { return faces_.size(); }
  /// Empty, or the FaceMesh::problem of the face that stopped Step 0 (then the mesh holds
  /// no face meshes, only the Delaunay mesh of the input points, and no step may follow).
  const std::string& precision_problem() const { return precision_problem_; }
  /// FaceMesh::set_walk_reuse on every face mesh (for tests).
  void set_walk_reuse(bool on) {
    for (auto& f : faces_) f->set_walk_reuse(on);
  }

  /// Inserts a new vertex at p on alive subsegment s (into the 3D mesh and the mesh of
  /// every face containing s's segment). Returns kNoVertex when p coincides with an
  /// existing vertex (precision exhausted).
  VertexIndex insert_on_segment(const Sub& s, const CPoint3& p);

  /// Locates p in the 3D mesh starting near vertex `near`.
  Location3 locate(const CPoint3& p, VertexIndex near) const;
  /// The vertices that would be p's Delaunay neighbours if it were inserted (the
  /// vertices of its conflict zone, in no particular order), without inserting it
  /// (docs/ALGORITHMS.md §5.3), into `out`; the conflict zone itself into `zone` (empty
  /// when the mesh is not yet three-dimensional), for insert_in_face.
  void future_neighbours(const CPoint3& p, const Location3& where, std::vector<VertexIndex>& out,
                         ConflictZone& zone) const;
  /// Is vertex q one of future_neighbours(p), for p not a vertex? Decided from q's own
  /// tetrahedra with the test CGAL's conflict search uses (a cell is in conflict when p is
  /// inside its circumsphere, perturbed); p's conflict zone is connected, so q is in it
  /// exactly when one of its cells is.
  bool in_conflict_zone(VertexIndex q, const CPoint3& p) const;
  /// Inserts a new vertex at p inside face f: in the 3D mesh at `where`, into p's conflict
  /// zone `zone` as future_neighbours found it (when not empty: the mesh unchanged since),
  /// and in f's mesh at plane point c, at `spot`.
  VertexIndex insert_in_face(FaceId f, const CPoint3& p, const Location3& where, const ConflictZone& zone,
                             const CPoint2& c, const FaceMesh::Spot& spot);

  /// N(q0) for every input point, and the final lists.
  void export_result(Estimate3dResult& out, bool tetrahedra) const;
  /// The same result, freeing each part of the mesh as soon as the result no longer needs
  /// it (the tetrahedralization after N(q0) and the tetrahedra, the records after the
  /// vertices, each face mesh after its triangles), so that only the vertex list is ever
  /// held beside the whole mesh. The mesh is empty afterwards: only the destructor may
  /// follow.
  void release_into(Estimate3dResult& out, bool tetrahedra);
  std::vector<Subsegment3> subsegments() const;
  std::vector<FaceTriangle> face_triangles() const;

 private:
  void export_vertices(Estimate3dResult& out) const;
  void export_nearest(Estimate3dResult& out) const;  // also input_points
  void export_tetrahedra(Estimate3dResult& out, bool tetrahedra) const;
  void release_scratch();
  std::size_t face_triangle_count() const;
  void append_face_triangles(FaceId f, std::vector<FaceTriangle>& out) const;
  // 24 bytes a vertex: its point is CGAL's vertex's, and its handles in the face meshes
  // are face_handles_[faces_first, faces_first + faces_count), contiguous because each
  // vertex's are appended at once: one per face of its segment (in segment_faces_'s
  // order), the one of the face it is inside, or, for an input point, one per face at the
  // point (whose ids are input_point_faces_ at the same positions).
  struct Record {
    Delaunay3::Vertex_handle handle;
    std::uint32_t feature = 0;
    std::uint32_t faces_first = 0;
    std::uint32_t faces_count = 0;
    VertexKind3 kind = VertexKind3::kInputPoint;
  };

  const Plc3& plc_;
  Delaunay3 dt_;
  std::vector<Record> records_;
  std::vector<FaceMesh::VertexHandle> face_handles_;
  std::vector<FaceId> input_point_faces_;
  SegmentChains chains_;
  std::vector<std::unique_ptr<FaceMesh>> faces_;  // stable addresses: handles point in
  std::vector<std::vector<FaceId>> segment_faces_;
  std::string precision_problem_;
  bool has_all_points_ = false;
  void drop_face_meshes();
  /// Inserts p into the 3D mesh as vertex m: into its conflict zone `zone` when given and
  /// not empty, else at `where`.
  Delaunay3::Vertex_handle insert_3d(const CPoint3& p, const Location3& where, const ConflictZone* zone,
                                     VertexIndex m);
  Delaunay3::Vertex_handle insert_into_tetrahedralization(const CPoint3& p, const Location3& where,
                                                          const ConflictZone* zone);

  mutable std::vector<Delaunay3::Vertex_handle> scratch_;
  std::vector<VertexIndex> neighbour_scratch_;
  // The neighbour lists of recently asked vertices: a direct-mapped table (slot
  // v % kCacheSlots) of (vertex, first, count) into cached_vertices_, whose entries are
  // current when their generation is; an insertion empties the slots of the vertices it
  // changes, and a full cached_vertices_ starts a new generation. Step 2b asks for the
  // corners of many triangles between two insertions when it drops unsafe ones
  // (thousands on anchor.off), more than a short list can hold.
  static constexpr std::size_t kCacheSlots = 4096;
  static constexpr std::size_t kCachedVerticesMax = 1 << 18;
  struct CachedList {
    VertexIndex v = kNoVertex;
    std::uint32_t generation = 0;
    std::uint32_t first = 0, count = 0;
  };
  mutable std::vector<CachedList> cached_lists_ = std::vector<CachedList>(kCacheSlots);
  mutable std::uint32_t cache_generation_ = 1;
  mutable std::vector<VertexIndex> cached_vertices_;
  void clear_neighbour_cache() const;
  void cache_list(VertexIndex v, const std::vector<VertexIndex>& list) const;
  /// CGAL's walk around h: its finite neighbours' indices, into `out` (cleared first).
  void walk_neighbours(Delaunay3::Vertex_handle h, std::vector<VertexIndex>& out) const;
  bool check_cache_ = false;
  mutable std::size_t cache_hits_ = 0, cache_mismatches_ = 0;
  mutable std::vector<Delaunay3::Cell_handle> star_cells_;  // in_conflict_zone's scratch
  // future_neighbours' duplicate filter: stamp_[v] == stamp_now_ once v is listed.
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t stamp_now_ = 0;
};

}  // namespace delfs::refine3d
