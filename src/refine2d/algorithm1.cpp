// SPDX-License-Identifier: GPL-3.0-or-later
// Algorithm 1 of the paper: Ruppert's algorithm without quality, conformity only.
#include "refine2d/rules.h"

namespace delfs::refine2d {

// Unacceptability (Section 3): s is encroached when its open diametral disk holds a
// vertex. By Proposition 1, if any vertex is inside, an end of s has a Delaunay
// neighbour inside, so the ends' neighbours are all we look at.
bool Algorithm1Rule::is_unacceptable(const Mesh2d& mesh, const Sub& s) const {
  const CPoint2& a = mesh.point(s.a);
  const CPoint2& b = mesh.point(s.b);
  bool encroached = false;
  for (VertexIndex q : {s.a, s.b}) {
    mesh.for_each_neighbour(q, [&](VertexIndex p) {
      if (!encroached && in_diametral_disk(a, b, mesh.point(p))) encroached = true;
    });
    if (encroached) return true;
  }
  return false;
}

void Algorithm1Rule::requeue(const Mesh2d& mesh, VertexIndex m, const Sub& split,
                             const std::function<void(const Sub&)>& offer) const {
  offer_near(mesh, m, split, offer);
}

void offer_near(const Mesh2d& mesh, VertexIndex m, const Sub& split,
                const std::function<void(const Sub&)>& offer) {
  offer(Sub{split.a, m, split.segment});
  offer(Sub{m, split.b, split.segment});
  // Only edges at m are new, so only subsegments with an end adjacent to m can have
  // gained an encroaching neighbour.
  mesh.for_each_neighbour(m, [&](VertexIndex v) { mesh.for_each_incident_sub(v, offer); });
}

}  // namespace delfs::refine2d
