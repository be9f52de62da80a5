// SPDX-License-Identifier: GPL-3.0-or-later
// Step 0 (Section 5): the Delaunay tetrahedralization of the input points, and for every
// face the constrained Delaunay triangulation of its points with its segments as
// constraints (the mesh each later step refines). After it, for every input point,
// lfs_2(q0) <= lfs_1(q0) <= lfs_0(q0) = N(q0). A face whose rounded projection loses part
// of it (FaceMesh::problem) ends the run here instead (Mesh3d::precision_problem). A
// cancel is looked at every 1024 points and before every face mesh.
#include <CGAL/Spatial_sort_traits_adapter_3.h>

#include <functional>
#include <memory>
#include <vector>

#include "core/sorted_insertion.h"
#include "refine3d/mesh_3d.h"
#include "refine3d/steps.h"

namespace delfs::refine3d {

void step0(StepContext& ctx) {
  refine::RunControl& run = ctx.run;
  ctx.mesh = std::make_unique<Mesh3d>(ctx.plc, [&run](std::size_t vertices) { return run.poll_cancel(vertices); });
  if (!ctx.mesh->has_all_points()) {
    ctx.mesh.reset();  // cancelled before every input point was in: no mesh to give
  } else if (!ctx.mesh->precision_problem().empty()) {
    run.stop(RunStatus::kPrecisionLimit, ctx.mesh->precision_problem() +
                                             " in Step 0: the input's features are too close "
                                             "for double precision beside its extent");
  }
  run.start_time_limit();
}

Mesh3d::Mesh3d(const Plc3& plc, const std::function<bool(std::size_t)>& keep_going)
    : plc_(plc), chains_(plc.segments, plc.points.size()), segment_faces_(plc.segments.size()) {
  auto go = [&](std::size_t vertices) { return !keep_going || keep_going(vertices); };
  records_.reserve(plc.points.size() * 4);
  std::vector<CPoint3> points;
  points.reserve(plc.points.size());
  for (std::uint32_t i = 0; i < plc.points.size(); ++i) {
    Record r;
    r.kind = VertexKind3::kInputPoint;
    r.feature = i;
    records_.push_back(r);
    points.push_back(to_cgal(plc.points[i]));
  }
  // Step 0: insertion with spatial sorting, as dt_.insert(range) does it (its vertices,
  // cells and their order are those), asking `go` between points. A stop here leaves no
  // usable mesh (the caller drops it).
  Delaunay3::Vertex_handle hint;
  const bool all = insert_sorted<CGAL::Spatial_sort_traits_adapter_3<Kernel, CGAL::Pointer_property_map<CPoint3>::type>,
                                 Kernel>(
      points,
      [&](const CPoint3& p, std::size_t i) {
        hint = dt_.insert(p, hint);
        if (hint != Delaunay3::Vertex_handle()) hint->info() = static_cast<VertexIndex>(i);
      },
      [&] { return go(0); });
  if (!all) return;
  has_all_points_ = true;
  for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v) {
    records_[v->info()].handle = v;
  }
  // Each input point's face handles are contiguous: counted first, then filled in face
  // order.
  std::uint32_t total = 0;
  for (const Face3& face : plc.faces) {
    for (PointId q : face.points) ++records_[q.value].faces_count;
  }
  for (Record& r : records_) {
    r.faces_first = total;
    total += r.faces_count;
  }
  face_handles_.resize(total);
  input_point_faces_.resize(total);
  std::vector<std::uint32_t> filled(plc.points.size(), 0);
  faces_.reserve(plc.faces.size());
  std::vector<FaceMesh::VertexHandle> handles;
  for (std::uint32_t f = 0; f < plc.faces.size(); ++f) {
    if (!go(records_.size())) {
      // Stopped: the Delaunay mesh of the input points without its face meshes.
      drop_face_meshes();
      return;
    }
    faces_.push_back(std::make_unique<FaceMesh>(plc, FaceId{f}, handles));
    if (!faces_.back()->problem().empty()) {
      // A face lost in its rounded projection (FaceMesh::problem): no face mesh is kept,
      // and the run stops here with the Delaunay mesh of the input points.
      precision_problem_ = faces_.back()->problem();
      drop_face_meshes();
      return;
    }
    const Face3& face = plc.faces[f];
    for (std::size_t k = 0; k < face.points.size(); ++k) {
      const VertexIndex q = face.points[k].value;
      const std::uint32_t at = records_[q].faces_first + filled[q]++;
      face_handles_[at] = handles[k];
      input_point_faces_[at] = FaceId{f};
    }
    for (SegmentId s : face.segments) segment_faces_[s.value].push_back(FaceId{f});
  }
}

void Mesh3d::drop_face_meshes() {
  faces_.clear();
  for (Record& r : records_) r.faces_first = r.faces_count = 0;
  face_handles_.clear();
  input_point_faces_.clear();
  for (auto& list : segment_faces_) list.clear();
}

}  // namespace delfs::refine3d
