// SPDX-License-Identifier: GPL-3.0-or-later
/// \file mesh_2d.h
/// The labelled mesh the 2D algorithms refine: CGAL's Delaunay triangulation of all
/// current vertices, each vertex knowing where it lives (an input point, or the interior
/// of one input segment), and every input segment as a chain of subsegments.
/// Everything a refinement rule asks is answered locally: Delaunay neighbours of a
/// vertex, the subsegments at a vertex, whether a subsegment still exists, the end
/// subsegments at an input point (a spindle). No query scans the mesh.
#pragma once

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "core/predicates.h"
#include "core/segment_chains.h"
#include "delfs/estimate_2d.h"
#include "delfs/plc.h"

namespace delfs::refine2d {

using delfs::kNoVertex;
using delfs::Sub;
using delfs::VertexIndex;

using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using VertexHandle = Delaunay::Vertex_handle;

class Mesh2d {
 public:
  /// Step 0: the Delaunay triangulation of the input points (batch, spatially sorted);
  /// every segment is one subsegment. Precondition: plc valid. `keep_going()` is asked
  /// every 1024 points; false stops Step 0 and leaves the mesh unusable
  /// (has_all_points() false: only the destructor may follow).
  explicit Mesh2d(const Plc2& plc, const std::function<bool()>& keep_going = {});
  /// Every input point is in (Step 0 was not stopped).
  bool has_all_points() const { return has_all_points_; }

  const Plc2& plc() const { return plc_; }
  std::size_t vertex_count() const { return handles_.size(); }
  std::size_t input_point_count() const { return plc_.points.size(); }
  const CPoint2& point(VertexIndex v) const { return handles_[v]->point(); }
  /// Vertices are numbered input points first, so the number says the kind.
  VertexKind kind(VertexIndex v) const {
    return is_input_point(v) ? VertexKind::kInputPoint : VertexKind::kSegmentInterior;
  }
  /// PointId value of an input point, SegmentId value of a segment-interior vertex.
  std::uint32_t feature(VertexIndex v) const { return is_input_point(v) ? v : chains_->segment_of(v); }
  bool is_input_point(VertexIndex v) const { return v < plc_.points.size(); }

  /// Is `s` still a subsegment (its ends consecutive on its segment)?
  bool alive(const Sub& s) const { return chains_->alive(s); }

  /// Calls f(VertexIndex) for every finite Delaunay neighbour of v.
  template <class F>
  void for_each_neighbour(VertexIndex v, F&& f) const {
    auto c = dt_.incident_vertices(handles_[v]), done = c;
    if (c == nullptr) return;
    do {
      if (!dt_.is_infinite(c)) f(c->info());
    } while (++c != done);
  }

  /// Calls f(Sub) for every subsegment with v as an end (one per incident segment for an
  /// input point, two for a segment-interior vertex).
  template <class F>
  void for_each_incident_sub(VertexIndex v, F&& f) const {
    chains_->for_each_incident_sub(v, f);
  }

  /// The input segments at input point q0.
  const std::vector<SegmentId>& plc_segments_at(VertexIndex q0) const {
    return chains_->segments_at(q0);
  }

  /// The subsegment of segment `s` that has input point `q0` as an end.
  Sub end_sub_at(VertexIndex q0, SegmentId s) const { return chains_->end_sub_at(q0, s); }

  /// Inserts the midpoint of s (must be alive). Returns the new vertex, or kNoVertex when
  /// the rounded midpoint coincides with an existing vertex (precision exhausted).
  VertexIndex split(const Sub& s);

  /// The outputs of a run.
  void export_result(Estimate2dResult& out) const;
  /// The same outputs, freeing each part of the mesh as soon as they no longer need it:
  /// the subsegment chains and the vertex handles once the subsegments and the vertices
  /// are out, then the triangulation after its triangles. At the peak the result and the
  /// mesh are held together only in part. The mesh is empty afterwards: only the
  /// destructor may follow.
  void release_into(Estimate2dResult& out);

 private:
  const Plc2& plc_;
  Delaunay dt_;
  // Per vertex only its CGAL handle: the point lives in the triangulation's vertex, the
  // kind follows from the number and the segment is the chains' (8 bytes a vertex instead
  // of 32; docs/performance.md, "2D memory").
  std::vector<VertexHandle> handles_;
  std::optional<SegmentChains> chains_;  // always there until release_into
  bool has_all_points_ = false;
  void export_vertices(Estimate2dResult& out) const;
  void export_triangles(Estimate2dResult& out) const;
  void export_subsegments(Estimate2dResult& out) const;
  void export_nearest(Estimate2dResult& out) const;  // also input_points
};

}  // namespace delfs::refine2d
