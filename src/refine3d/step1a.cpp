// SPDX-License-Identifier: GPL-3.0-or-later
// Step 1a (Section 5): split every segment at each input point q0 at distance N(q0)/3
// from q0, with every N(q0) taken from the Step 0 mesh before anything is inserted. After
// it, N(q0) = lfs_0(q0)/3, adjacent segments cannot encroach each other, and end segments
// of different input points are at least as far apart as they are long.
#include <algorithm>
#include <cmath>
#include <limits>

#include "refine3d/steps.h"

namespace delfs::refine3d {

CPoint3 step1a_point(const CPoint3& q0, const CPoint3& far, double n_q0) {
  const double dx = far.x() - q0.x(), dy = far.y() - q0.y(), dz = far.z() - q0.z();
  const double t = (n_q0 / 3) / std::sqrt(dx * dx + dy * dy + dz * dz);
  return CPoint3(q0.x() + t * dx, q0.y() + t * dy, q0.z() + t * dz);
}

void step1a(StepContext& ctx) {
  Mesh3d& mesh = ctx.mesh;
  const Plc3& plc = mesh.plc();
  std::vector<double> n(plc.points.size());
  std::vector<VertexIndex> nb;
  for (VertexIndex q = 0; q < plc.points.size(); ++q) {
    mesh.neighbours(q, nb);
    double best = std::numeric_limits<double>::infinity();
    for (VertexIndex p : nb) best = std::min(best, CGAL::squared_distance(mesh.point(q), mesh.point(p)));
    n[q] = std::sqrt(best);
  }
  for (VertexIndex q = 0; q < plc.points.size(); ++q) {
    for (SegmentId s : mesh.chains().segments_at(q)) {
      const Segment& seg = plc.segments[s.value];
      const VertexIndex far = seg.a.value == q ? seg.b.value : seg.a.value;
      if (!ctx.may_insert(0)) return;
      const Sub e = mesh.chains().end_sub_at(q, s);
      const CPoint3 p = step1a_point(mesh.point(q), mesh.point(far), n[q]);
      if (mesh.insert_on_segment(e, p) == kNoVertex) {
        ctx.precision_stop("a Step 1a split point of segment " + std::to_string(s.value + plc.first_id));
        return;
      }
      ctx.inserted(0);
    }
  }
}

}  // namespace delfs::refine3d
