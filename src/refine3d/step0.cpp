// SPDX-License-Identifier: GPL-3.0-or-later
// Step 0 (Section 5): the Delaunay tetrahedralization of the input points, and for every
// face the constrained Delaunay triangulation of its points with its segments as
// constraints (the mesh each later step refines). After it, for every input point,
// lfs_2(q0) <= lfs_1(q0) <= lfs_0(q0) = N(q0). A face whose rounded projection loses part
// of it (FaceMesh::problem) ends the run here instead (Mesh3d::precision_problem).
#include <memory>
#include <utility>
#include <vector>

#include "refine3d/mesh_3d.h"
#include "refine3d/steps.h"

namespace delfs::refine3d {

void step0(StepContext& ctx) {
  ctx.mesh = std::make_unique<Mesh3d>(ctx.plc);
  if (!ctx.mesh->precision_problem().empty()) {
    ctx.run.stop(RunStatus::kPrecisionLimit, ctx.mesh->precision_problem() +
                                                 " in Step 0: the input's features are too close "
                                                 "for double precision beside its extent");
  }
  ctx.run.start_time_limit();
}

Mesh3d::Mesh3d(const Plc3& plc)
    : plc_(plc), chains_(plc.segments, plc.points.size()), segment_faces_(plc.segments.size()) {
  records_.reserve(plc.points.size() * 4);
  std::vector<std::pair<CPoint3, VertexIndex>> batch;
  batch.reserve(plc.points.size());
  for (std::uint32_t i = 0; i < plc.points.size(); ++i) {
    Record r;
    r.kind = VertexKind3::kInputPoint;
    r.feature = i;
    records_.push_back(r);
    batch.emplace_back(to_cgal(plc.points[i]), i);
  }
  // Step 0: batch insertion with spatial sorting.
  dt_.insert(batch.begin(), batch.end());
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
    faces_.push_back(std::make_unique<FaceMesh>(plc, FaceId{f}, handles));
    if (!faces_.back()->problem().empty()) {
      // A face lost in its rounded projection (FaceMesh::problem): no face mesh is kept,
      // and the run stops here with the Delaunay mesh of the input points.
      precision_problem_ = faces_.back()->problem();
      faces_.clear();
      for (Record& r : records_) r.faces_first = r.faces_count = 0;
      face_handles_.clear();
      input_point_faces_.clear();
      for (auto& list : segment_faces_) list.clear();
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

}  // namespace delfs::refine3d
