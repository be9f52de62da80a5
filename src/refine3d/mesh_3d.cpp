// SPDX-License-Identifier: GPL-3.0-or-later
#include "refine3d/mesh_3d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include "core/assert.h"
#include "core/nearest.h"

namespace delfs::refine3d {

namespace {

/// Is c strictly between a and b along the coordinate in which they differ most (exact
/// comparisons)? A split point of edge ab that is not has rounded onto an end or past it.
bool strictly_between(const CPoint2& c, const CPoint2& a, const CPoint2& b) {
  const int axis = std::abs(b.x() - a.x()) >= std::abs(b.y() - a.y()) ? 0 : 1;
  const double ca = a[axis], cb = b[axis], cc = c[axis];
  return ca < cb ? (ca < cc && cc < cb) : (cb < cc && cc < ca);
}

/// Empties v and gives its memory back (clear() keeps the capacity).
template <class Vector>
void free_vector(Vector& v) {
  Vector().swap(v);
}

}  // namespace

void Mesh3d::neighbours(VertexIndex v, std::vector<VertexIndex>& out) const {
  CachedList& slot = cached_lists_[v % kCacheSlots];
  if (slot.v == v && slot.generation == cache_generation_) {
    out.assign(cached_vertices_.begin() + slot.first, cached_vertices_.begin() + slot.first + slot.count);
    if (!check_cache_) return;
    ++cache_hits_;
    const std::vector<VertexIndex> cached = out;
    walk_neighbours(records_[v].handle, out);
    if (out != cached) ++cache_mismatches_;
    return;
  }
  walk_neighbours(records_[v].handle, out);
  cache_list(v, out);
}

void Mesh3d::walk_neighbours(Delaunay3::Vertex_handle h, std::vector<VertexIndex>& out) const {
  out.clear();
  scratch_.clear();
  dt_.finite_adjacent_vertices(h, std::back_inserter(scratch_));
  for (const auto& v : scratch_) out.push_back(v->info());
}

void Mesh3d::cache_list(VertexIndex v, const std::vector<VertexIndex>& list) const {
  if (cached_vertices_.size() + list.size() > kCachedVerticesMax) clear_neighbour_cache();
  cached_lists_[v % kCacheSlots] = CachedList{v, cache_generation_, static_cast<std::uint32_t>(cached_vertices_.size()),
                                              static_cast<std::uint32_t>(list.size())};
  cached_vertices_.insert(cached_vertices_.end(), list.begin(), list.end());
}

void Mesh3d::clear_neighbour_cache() const {
  cached_vertices_.clear();
  if (++cache_generation_ == 0) {  // wrapped: an old slot could look current
    std::fill(cached_lists_.begin(), cached_lists_.end(), CachedList{});
    cache_generation_ = 1;
  }
}

Delaunay3::Vertex_handle Mesh3d::insert_3d(const CPoint3& p, const Location3& where, const ConflictZone* zone,
                                           VertexIndex m) {
  const bool was_3d = dt_.dimension() == 3;
  const Delaunay3::Vertex_handle h = insert_into_tetrahedralization(p, where, zone);
  h->info() = m;
  if (!was_3d) {  // a lower-dimensional mesh grew or changed shape: forget every list
    clear_neighbour_cache();
    return h;
  }
  // The insertion replaced the tetrahedra whose circumsphere holds p by tetrahedra at m,
  // and every vertex of the removed ones is a corner of those: the vertices whose
  // neighbours changed are exactly m's neighbours (docs/ALGORITHMS.md §8).
  std::vector<VertexIndex>& list = neighbour_scratch_;
  walk_neighbours(h, list);
  for (const VertexIndex q : list) {
    CachedList& slot = cached_lists_[q % kCacheSlots];
    if (slot.v == q) slot.v = kNoVertex;
  }
  cache_list(m, list);
  return h;
}

Delaunay3::Vertex_handle Mesh3d::insert_into_tetrahedralization(const CPoint3& p, const Location3& where,
                                                                const ConflictZone* zone) {
  if (zone != nullptr && !zone->facets.empty() && dt_.dimension() == 3) {
    // The conflict zone CGAL's insert would search for (the same test, the same walk, so
    // the same cells and boundary facets in the same order), filled as CGAL fills it: a
    // small hole facet by facet, a large one from its last boundary facet. The
    // tetrahedralization comes out exactly as dt_.insert would build it, cell for cell.
    if (dt_.tds().is_small_hole(zone->facets.size())) {
      return dt_._insert_in_small_hole(p, zone->cells, zone->facets);
    }
    return dt_.insert_in_hole(p, zone->cells.begin(), zone->cells.end(), zone->facets.back().first,
                              zone->facets.back().second);
  }
  return dt_.insert(p, where.type, where.cell, where.li, where.lj);
}

bool Mesh3d::face_has_point(FaceId f, VertexIndex q) const {
  const auto& pts = plc_.faces[f.value].points;
  return std::binary_search(pts.begin(), pts.end(), PointId{q});
}

bool Mesh3d::on_face(VertexIndex p, FaceId f) const {
  const Record& r = records_[p];
  switch (r.kind) {
    case VertexKind3::kInputPoint: return face_has_point(f, p);
    case VertexKind3::kSegmentInterior: {
      const auto& fs = segment_faces_[r.feature];
      return std::find(fs.begin(), fs.end(), f) != fs.end();
    }
    case VertexKind3::kFaceInterior: return r.feature == f.value;
  }
  return false;
}

Location3 Mesh3d::locate(const CPoint3& p, VertexIndex near) const {
  Location3 l;
  l.cell = dt_.locate(p, l.type, l.li, l.lj, records_[near].handle->cell());
  return l;
}

void Mesh3d::future_neighbours(const CPoint3& p, const Location3& where, std::vector<VertexIndex>& out,
                               ConflictZone& zone) const {
  out.clear();
  zone.cells.clear();
  zone.facets.clear();
  if (where.type == Delaunay3::VERTEX) return;
  if (dt_.dimension() < 3) {
    // Coplanar (or collinear) input points: a point off their plane sees every vertex.
    for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v) {
      out.push_back(v->info());
    }
    return;
  }
  dt_.find_conflicts(p, where.cell, std::back_inserter(zone.facets), std::back_inserter(zone.cells));
  if (stamp_.size() < records_.size()) stamp_.resize(records_.size() + records_.size() / 2 + 16, 0);
  if (++stamp_now_ == 0) {  // wrapped: every old stamp could collide
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_now_ = 1;
  }
  for (const auto& c : zone.cells) {
    for (int i = 0; i < 4; ++i) {
      const auto v = c->vertex(i);
      if (dt_.is_infinite(v)) continue;
      const VertexIndex q = v->info();
      if (stamp_[q] != stamp_now_) {
        stamp_[q] = stamp_now_;
        out.push_back(q);
      }
    }
  }
}

bool Mesh3d::in_conflict_zone(VertexIndex q, const CPoint3& p) const {
  if (dt_.dimension() < 3) return true;  // future_neighbours: every vertex
  star_cells_.clear();
  dt_.incident_cells(records_[q].handle, std::back_inserter(star_cells_));
  for (const auto& c : star_cells_) {
    if (dt_.side_of_sphere(c, p, true) == CGAL::ON_BOUNDED_SIDE) return true;
  }
  return false;
}

VertexIndex Mesh3d::insert_on_segment(const Sub& s, const CPoint3& p) {
  DELFS_ASSERT(chains_.alive(s));
  const Location3 where = locate(p, s.a);
  if (where.type == Delaunay3::VERTEX) return kNoVertex;
  // The subsegment is a constraint of every face containing its segment, split there
  // too: its ends in each face's mesh, and p must fall strictly between them in the
  // face's plane (rounded projections can merge what is apart in space).
  const std::vector<FaceId>& faces = segment_faces_[s.segment.value];
  std::array<std::pair<FaceMesh::VertexHandle, FaceMesh::VertexHandle>, 8> ends_few;
  std::vector<std::pair<FaceMesh::VertexHandle, FaceMesh::VertexHandle>> ends_many;
  auto* ends = ends_few.data();
  if (faces.size() > ends_few.size()) {
    ends_many.resize(faces.size());
    ends = ends_many.data();
  }
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const FaceId f = faces[k];
    FaceMesh::VertexHandle va, vb;
    for (const auto& [g, h] : face_handles(s.a)) if (g == f) va = h;
    for (const auto& [g, h] : face_handles(s.b)) if (g == f) vb = h;
    DELFS_ASSERT(va != FaceMesh::VertexHandle() && vb != FaceMesh::VertexHandle());
    if (!strictly_between(faces_[f.value]->to_plane(p), va->point(), vb->point())) return kNoVertex;
    ends[k] = {va, vb};
  }
  const VertexIndex m = static_cast<VertexIndex>(records_.size());
  Record r;
  r.kind = VertexKind3::kSegmentInterior;
  r.feature = s.segment.value;
  r.handle = insert_3d(p, where, nullptr, m);
  r.faces_first = static_cast<std::uint32_t>(face_handles_.size());
  r.faces_count = static_cast<std::uint32_t>(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    face_handles_.push_back(faces_[faces[k].value]->insert_on_constraint(m, p, ends[k].first, ends[k].second));
  }
  records_.push_back(r);
  chains_.split(s, m);
  return m;
}

VertexIndex Mesh3d::insert_in_face(FaceId f, const CPoint3& p, const Location3& where, const ConflictZone& zone,
                                   const CPoint2& c, const FaceMesh::Spot& spot) {
  DELFS_ASSERT(where.type != Delaunay3::VERTEX);
  const VertexIndex m = static_cast<VertexIndex>(records_.size());
  Record r;
  r.kind = VertexKind3::kFaceInterior;
  r.feature = f.value;
  r.handle = insert_3d(p, where, &zone, m);
  r.faces_first = static_cast<std::uint32_t>(face_handles_.size());
  r.faces_count = 1;
  face_handles_.push_back(faces_[f.value]->insert_at(m, c, spot));
  records_.push_back(r);
  chains_.add_off_segment_vertex();
  return m;
}

std::vector<Subsegment3> Mesh3d::subsegments() const {
  std::vector<Subsegment3> out;
  for (std::uint32_t s = 0; s < plc_.segments.size(); ++s) {
    chains_.for_each_sub_of(SegmentId{s}, [&](const Sub& sub) {
      out.push_back(Subsegment3{sub.a, sub.b, sub.segment});
    });
  }
  return out;
}

std::size_t Mesh3d::face_triangle_count() const {
  std::size_t count = 0;
  for (const auto& face : faces_) count += face->inside_triangle_count();
  return count;
}

void Mesh3d::append_face_triangles(FaceId f, std::vector<FaceTriangle>& out) const {
  for (const auto& t : faces_[f.value]->inside_triangles()) out.push_back(FaceTriangle{t, f});
}

std::vector<FaceTriangle> Mesh3d::face_triangles() const {
  std::vector<FaceTriangle> out;
  out.reserve(face_triangle_count());
  for (std::uint32_t f = 0; f < faces_.size(); ++f) append_face_triangles(FaceId{f}, out);
  return out;
}

void Mesh3d::export_vertices(Estimate3dResult& out) const {
  out.vertices.clear();
  out.vertices.reserve(records_.size());
  for (VertexIndex v = 0; v < records_.size(); ++v) {
    out.vertices.push_back(MeshVertex3{from_cgal(point(v)), records_[v].kind, records_[v].feature});
  }
}

void Mesh3d::export_nearest(Estimate3dResult& out) const {
  std::vector<VertexIndex> nb;
  delfs::export_nearest(*this, plc_.points.size(), out, [&](VertexIndex q, auto&& f) {
    neighbours(q, nb);
    for (VertexIndex p : nb) f(p);
  });
}

void Mesh3d::export_tetrahedra(Estimate3dResult& out, bool tetrahedra) const {
  out.tetrahedra.clear();
  if (!tetrahedra) return;
  out.tetrahedra.reserve(dt_.number_of_finite_cells());
  for (auto c = dt_.finite_cells_begin(); c != dt_.finite_cells_end(); ++c) {
    out.tetrahedra.push_back({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
                              c->vertex(3)->info()});
  }
}

void Mesh3d::export_result(Estimate3dResult& out, bool tetrahedra) const {
  export_vertices(out);
  out.subsegments = subsegments();
  out.face_triangles = face_triangles();
  export_nearest(out);
  export_tetrahedra(out, tetrahedra);
}

void Mesh3d::release_into(Estimate3dResult& out, bool tetrahedra) {
  // What needs the tetrahedralization first (the vertices too: CGAL's vertices hold the
  // points), then it goes, with everything that points into it; then the face meshes give
  // their triangles and go. The peak is the mesh and the vertex list: freeing the face
  // meshes first would not help, as their small blocks stay in the allocator's heap.
  export_nearest(out);
  export_tetrahedra(out, tetrahedra);
  export_vertices(out);
  release_scratch();
  free_vector(records_);
  dt_.clear();
  out.subsegments = subsegments();
  free_vector(face_handles_);
  free_vector(input_point_faces_);
  out.face_triangles.clear();
  out.face_triangles.reserve(face_triangle_count());
  for (std::uint32_t f = 0; f < faces_.size(); ++f) {
    append_face_triangles(FaceId{f}, out.face_triangles);
    faces_[f].reset();
  }
  free_vector(faces_);
}

void Mesh3d::release_scratch() {
  free_vector(scratch_);
  free_vector(neighbour_scratch_);
  free_vector(cached_lists_);
  free_vector(cached_vertices_);
  free_vector(star_cells_);
  free_vector(stamp_);
}

}  // namespace delfs::refine3d
