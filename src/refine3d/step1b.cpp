// SPDX-License-Identifier: GPL-3.0-or-later
// Step 1b (Section 5): estimate fs_1 on all segments. Longest first; s is unacceptable
// when an end q of a segment in Spind(s) has a Delaunay neighbour p with |q - p| < |s|
// that is a 1-fs witness for s (the paper writes "witness for q"; it means s), or (ours)
// when s is an end segment at least 1.5 times as long as another end segment at its input
// point (longer_than_spindle: they start equal and the proofs need them equal). Split at
// the midpoint. Lemma 6: |s| >= fs_1(s)/4 throughout; Lemma 7: |s| <= sqrt(2) fs_1(s) after.
#include <queue>

#include "refine3d/steps.h"

namespace delfs::refine3d {

bool step1b_unacceptable(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch) {
  return longer_than_spindle(mesh, s) ||
         spindle_sees_witness(mesh, s, scratch, [&](VertexIndex p) { return is_1fs_witness(mesh, p, s); });
}

void step1b(StepContext& ctx) {
  Mesh3d& mesh = ctx.mesh;
  const SegmentChains& chains = mesh.chains();
  std::vector<VertexIndex> scratch, near;
  std::priority_queue<SubEntry, std::vector<SubEntry>, LongestFirst> queue;
  auto push = [&](const Sub& s) {
    queue.push(SubEntry{CGAL::squared_distance(mesh.point(s.a), mesh.point(s.b)), s});
  };
  auto offer_full = [&](const Sub& s) {
    if (chains.alive(s) && step1b_unacceptable(mesh, s, scratch)) push(s);
  };
  // After an insertion only three things change: the two new halves (tested in full),
  // the spindles of the end segments at an input point whose end segment was split
  // (tested in full), and the neighbours of the new vertex m, which gained m and nothing
  // else. For those, m is the only new candidate p, so the test is against m alone.
  auto offer_new_neighbour = [&](VertexIndex v, VertexIndex m) {
    const CPoint3& pv = mesh.point(v);
    const CPoint3& pm = mesh.point(m);
    for_each_spindle_reaching(mesh, v, [&](const Sub& s) {
      if (closer_than(pv, pm, mesh.point(s.a), mesh.point(s.b)) && is_1fs_witness(mesh, m, s)) push(s);
    });
  };
  for (std::uint32_t s = 0; s < mesh.plc().segments.size(); ++s) {
    chains.for_each_sub_of(SegmentId{s}, offer_full);
  }
  while (!queue.empty()) {
    if (!ctx.poll()) return;
    const SubEntry e = queue.top();
    queue.pop();
    if (!chains.alive(e.sub) || !step1b_unacceptable(mesh, e.sub, scratch)) continue;
    if (!ctx.may_insert(queue.size())) return;
    const VertexIndex m = mesh.insert_on_segment(e.sub, midpoint3(mesh.point(e.sub.a), mesh.point(e.sub.b)));
    if (m == kNoVertex) {
      ctx.precision_stop("the midpoint of a subsegment of segment " +
                         std::to_string(e.sub.segment.value + mesh.plc().first_id));
      return;
    }
    ctx.inserted(queue.size());
    offer_full(Sub{e.sub.a, m, e.sub.segment});
    offer_full(Sub{m, e.sub.b, e.sub.segment});
    for (VertexIndex q0 : {e.sub.a, e.sub.b}) {
      if (mesh.is_input_point(q0)) chains.for_each_incident_sub(q0, offer_full);
    }
    mesh.neighbours(m, near);
    for (VertexIndex v : near) offer_new_neighbour(v, m);
  }
}

}  // namespace delfs::refine3d
