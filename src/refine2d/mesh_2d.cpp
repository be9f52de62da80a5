// SPDX-License-Identifier: GPL-3.0-or-later
#include "refine2d/mesh_2d.h"

#include <cmath>
#include <limits>
#include <utility>

#include <CGAL/Spatial_sort_traits_adapter_2.h>

#include "core/assert.h"
#include "core/sorted_insertion.h"
#include "core/nearest.h"

namespace delfs::refine2d {

Mesh2d::Mesh2d(const Plc2& plc, const std::function<bool()>& keep_going)
    : plc_(plc), chains_(std::in_place, plc.segments, plc.points.size()) {
  handles_.reserve(plc.points.size() + 2 * plc.segments.size());
  handles_.resize(plc.points.size());
  std::vector<CPoint2> points;
  points.reserve(plc.points.size());
  for (const Point2& p : plc.points) points.push_back(to_cgal(p));
  // Step 0: insertion with spatial sorting, much faster than one by one, as
  // dt_.insert(range) does it (its vertices and triangles and their order are those),
  // asking keep_going between points.
  Delaunay::Face_handle hint;
  const bool all = insert_sorted<CGAL::Spatial_sort_traits_adapter_2<Kernel, CGAL::Pointer_property_map<CPoint2>::type>,
                                 Kernel>(
      points,
      [&](const CPoint2& p, std::size_t i) {
        const VertexHandle v = dt_.insert(p, hint);
        if (v != VertexHandle()) {
          v->info() = static_cast<VertexIndex>(i);
          hint = v->face();
        }
      },
      [&] { return !keep_going || keep_going(); });
  if (!all) return;
  has_all_points_ = true;
  DELFS_ASSERT(dt_.number_of_vertices() == plc.points.size());  // valid: no duplicate point
  for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v) {
    handles_[v->info()] = v;
  }
}

VertexIndex Mesh2d::split(const Sub& s) {
  DELFS_ASSERT(alive(s));
  const CPoint2& pa = point(s.a);
  const CPoint2& pb = point(s.b);
  // The midpoint, rounded: its label (not its coordinates) says it is on the segment.
  const CPoint2 m((pa.x() + pb.x()) / 2, (pa.y() + pb.y()) / 2);
  const auto hint = handles_[s.a]->face();
  Delaunay::Locate_type lt;
  int li;
  const auto face = dt_.locate(m, lt, li, hint);
  if (lt == Delaunay::VERTEX) return kNoVertex;
  const VertexIndex index = static_cast<VertexIndex>(handles_.size());
  const VertexHandle h = dt_.insert(m, lt, face, li);
  h->info() = index;
  handles_.push_back(h);
  chains_->split(s, index);
  return index;
}

void Mesh2d::export_vertices(Estimate2dResult& out) const {
  out.vertices.clear();
  out.vertices.reserve(handles_.size());
  for (VertexIndex v = 0; v < handles_.size(); ++v) {
    const CPoint2& p = point(v);
    out.vertices.push_back(MeshVertex2{Point2{p.x(), p.y()}, kind(v), feature(v)});
  }
}

void Mesh2d::export_triangles(Estimate2dResult& out) const {
  out.triangles.clear();
  out.triangles.reserve(dt_.number_of_faces());
  for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f) {
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
}

void Mesh2d::export_subsegments(Estimate2dResult& out) const {
  out.subsegments.clear();
  // One subsegment per segment, and one more per vertex inside a segment.
  out.subsegments.reserve(plc_.segments.size() + handles_.size() - plc_.points.size());
  for (std::uint32_t s = 0; s < plc_.segments.size(); ++s) {
    chains_->for_each_sub_of(SegmentId{s}, [&](const Sub& sub) {
      out.subsegments.push_back(Subsegment2{sub.a, sub.b, sub.segment});
    });
  }
}

void Mesh2d::export_nearest(Estimate2dResult& out) const {
  delfs::export_nearest(*this, plc_.points.size(), out,
                        [&](VertexIndex q, auto&& f) { for_each_neighbour(q, f); });
}

void Mesh2d::export_result(Estimate2dResult& out) const {
  export_vertices(out);
  export_triangles(out);
  export_subsegments(out);
  export_nearest(out);
}

void Mesh2d::release_into(Estimate2dResult& out) {
  // The chains (12 bytes a vertex and a list per input point) and the handles (8) go
  // before the triangles (24 bytes a vertex) are made: the peak is the mesh with the
  // vertices and subsegments, or the triangulation with the whole result, not the mesh
  // with the whole result.
  export_nearest(out);
  export_subsegments(out);
  export_vertices(out);
  chains_.reset();
  std::vector<VertexHandle>().swap(handles_);
  export_triangles(out);
  dt_.clear();
}

}  // namespace delfs::refine2d
