// SPDX-License-Identifier: GPL-3.0-or-later
// Step 1b (Section 5): estimate fs_1 on all segments. Longest first; s is unacceptable
// when an end q of a segment in Spind(s) has a Delaunay neighbour p with |q - p| < |s|
// that is a 1-fs witness for s (the paper writes "witness for q"; it means s). Split at
// the midpoint. Lemma 6: |s| >= fs_1(s)/4 throughout; Lemma 7: |s| <= sqrt(2) fs_1(s) after.
#include <queue>

#include "refine3d/steps.h"

namespace delfs::refine3d {

bool step1b_unacceptable(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch) {
  const CPoint3& a = mesh.point(s.a);
  const CPoint3& b = mesh.point(s.b);
  bool found = false;
  for_each_in_spindle(mesh, s, [&](const Sub& member) {
    for (VertexIndex q : {member.a, member.b}) {
      if (found) return;
      mesh.neighbours(q, scratch);
      for (VertexIndex p : scratch) {
        if (closer_than(mesh.point(q), mesh.point(p), a, b) && is_1fs_witness(mesh, p, s)) {
          found = true;
          return;
        }
      }
    }
  });
  return found;
}

void step1b(StepContext& ctx) {
  Mesh3d& mesh = ctx.mesh;
  std::vector<VertexIndex> scratch, near;
  std::priority_queue<SubEntry, std::vector<SubEntry>, LongestFirst> queue;
  auto offer = [&](const Sub& s) {
    if (mesh.chains().alive(s) && step1b_unacceptable(mesh, s, scratch)) {
      queue.push(SubEntry{CGAL::squared_distance(mesh.point(s.a), mesh.point(s.b)), s});
    }
  };
  // A change at vertex v can make unacceptable any subsegment at v and, when that
  // subsegment is an end segment at q0, every end segment at q0 (their spindles share v).
  auto offer_around = [&](VertexIndex v) {
    mesh.chains().for_each_incident_sub(v, [&](const Sub& s) {
      offer(s);
      for (VertexIndex q0 : {s.a, s.b}) {
        if (mesh.is_input_point(q0)) mesh.chains().for_each_incident_sub(q0, offer);
      }
    });
  };
  for (std::uint32_t s = 0; s < mesh.plc().segments.size(); ++s) {
    mesh.chains().for_each_sub_of(SegmentId{s}, offer);
  }
  while (!queue.empty()) {
    const SubEntry e = queue.top();
    queue.pop();
    if (!mesh.chains().alive(e.sub) || !step1b_unacceptable(mesh, e.sub, scratch)) continue;
    if (!ctx.may_insert(queue.size())) return;
    const VertexIndex m = mesh.insert_on_segment(e.sub, midpoint3(mesh.point(e.sub.a), mesh.point(e.sub.b)));
    if (m == kNoVertex) {
      ctx.precision_stop("the midpoint of a subsegment of segment " +
                         std::to_string(e.sub.segment.value + mesh.plc().first_id));
      return;
    }
    ctx.inserted(queue.size());
    offer_around(m);
    mesh.neighbours(m, near);
    for (VertexIndex v : near) offer_around(v);
  }
}

}  // namespace delfs::refine3d
