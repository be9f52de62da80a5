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

bool Algorithm1Rule::unacceptable_through(const Mesh2d& mesh, const Sub& s, VertexIndex m) const {
  return in_diametral_disk(mesh.point(s.a), mesh.point(s.b), mesh.point(m));
}

void Algorithm1Rule::requeue(const Mesh2d& mesh, VertexIndex m, const Sub& split,
                             const std::function<void(const Sub&)>& offer,
                             const std::function<void(const Sub&)>& push) const {
  offer_near(*this, mesh, m, split, offer, push);
}

void offer_near(const SegmentRule& rule, const Mesh2d& mesh, VertexIndex m, const Sub& split,
                const std::function<void(const Sub&)>& offer,
                const std::function<void(const Sub&)>& push) {
  offer(Sub{split.a, m, split.segment});
  offer(Sub{m, split.b, split.segment});
  // Only edges at m are new, so only subsegments with an end adjacent to m can have
  // gained an encroaching neighbour, and m is the one they gained. (A subsegment at m
  // itself is one of the two halves.)
  mesh.for_each_neighbour(m, [&](VertexIndex v) {
    mesh.for_each_incident_sub(v, [&](const Sub& s) {
      if (s.a != m && s.b != m && rule.unacceptable_through(mesh, s, m)) push(s);
    });
  });
}

}  // namespace delfs::refine2d
