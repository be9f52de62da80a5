// SPDX-License-Identifier: GPL-3.0-or-later
// Step 2b (Section 5): estimate lfs on all segments. Face triangles first (any order; we
// take them first in, first out), then segments, longest first.
// - A segment s is unacceptable when an end q of a segment in Spind(s) has a Delaunay
//   neighbour p with |q - p| < |s| that is an lfs witness or a 1-fs witness for s (the
//   paper says an end of s; see steps.h for why the spindle), or when s is an end segment
//   at least 1.5 times as long as another end segment at its input point (ours: the end
//   segments at an input point keep one length; see longer_than_spindle); split at its
//   midpoint.
// - A triangle t of face f is unacceptable when a vertex q of t has a Delaunay neighbour p
//   not on f with |p - q| < 2 R_t; split at its circumcentre c unless that is unsafe: c
//   would have a Delaunay neighbour q that is an end of a subsegment s of f with
//   |c - q| < |s| (or c falls outside f or across a constraint). Unsafe triangles are
//   dropped from the queue, not split.
// Lemma 10: min(fs_1/16, lfs/4) <= |s| throughout; Lemmas 11, 12: the upper bounds after.
#include <deque>
#include <queue>
#include <unordered_set>

#include "core/assert.h"
#include "refine3d/steps.h"

namespace delfs::refine3d {

bool step2b_segment_unacceptable(const Mesh3d& mesh, const Sub& s, std::vector<VertexIndex>& scratch) {
  return longer_than_spindle(mesh, s) || spindle_sees_witness(mesh, s, scratch, [&](VertexIndex p) {
    return is_lfs_witness(mesh, p, s) || is_1fs_witness(mesh, p, s);
  });
}

bool step2b_triangle_unacceptable(const Mesh3d& mesh, FaceId f, const std::array<VertexIndex, 3>& t,
                                  std::vector<VertexIndex>& scratch) {
  const CPoint3& a = mesh.point(t[0]);
  const CPoint3& b = mesh.point(t[1]);
  const CPoint3& c = mesh.point(t[2]);
  for (VertexIndex q : t) {
    mesh.neighbours(q, scratch);
    for (VertexIndex p : scratch) {
      if (!mesh.on_face(p, f) && closer_than_circumdiameter(mesh.point(p), mesh.point(q), a, b, c)) {
        return true;
      }
    }
  }
  return false;
}

bool step2b_triangle_safe(const Mesh3d& mesh, FaceId f, FaceMesh::FaceHandle t, const CPoint3& c,
                          Location3& where, CPoint2& plane, FaceMesh::Spot& spot,
                          std::vector<VertexIndex>& scratch) {
  const FaceMesh& fm = mesh.face_mesh(f);
  plane = fm.to_plane(c);
  spot = fm.locate_visible(plane, t);
  if (!spot) return false;  // outside f, across or on a constraint, or on a vertex
  where = mesh.locate(c, t->vertex(0)->info());
  if (where.type == Delaunay3::VERTEX) return false;
  mesh.future_neighbours(c, where, scratch);
  for (VertexIndex q : scratch) {
    bool unsafe = false;
    mesh.chains().for_each_incident_sub(q, [&](const Sub& s) {
      if (unsafe) return;
      const auto& faces = mesh.faces_of_segment(s.segment);
      if (std::find(faces.begin(), faces.end(), f) == faces.end()) return;
      if (closer_than(c, mesh.point(q), mesh.point(s.a), mesh.point(s.b))) unsafe = true;
    });
    if (unsafe) return false;
  }
  return true;
}

namespace {

struct TriangleKey {
  std::uint32_t face;
  std::array<VertexIndex, 3> v;  // sorted
  bool operator==(const TriangleKey&) const = default;
};
struct TriangleKeyHash {
  std::size_t operator()(const TriangleKey& k) const {
    std::size_t h = k.face;
    for (VertexIndex v : k.v) h = h * 1000003u ^ v;
    return h;
  }
};

TriangleKey key_of(FaceId f, FaceMesh::FaceHandle t) {
  std::array<VertexIndex, 3> v = {t->vertex(0)->info(), t->vertex(1)->info(), t->vertex(2)->info()};
  std::sort(v.begin(), v.end());
  return TriangleKey{f.value, v};
}

FaceMesh::VertexHandle handle_in(const Mesh3d& mesh, VertexIndex v, FaceId f) {
  for (const auto& [g, h] : mesh.face_handles(v)) {
    if (g == f) return h;
  }
  return FaceMesh::VertexHandle();
}

}  // namespace

void step2b(StepContext& ctx) {
  Mesh3d& mesh = ctx.mesh;
  std::vector<VertexIndex> scratch, near;
  std::priority_queue<SubEntry, std::vector<SubEntry>, LongestFirst> segments;
  std::deque<TriangleKey> triangles;
  std::unordered_set<TriangleKey, TriangleKeyHash> queued;

  auto push_segment = [&](const Sub& s) {
    segments.push(SubEntry{CGAL::squared_distance(mesh.point(s.a), mesh.point(s.b)), s});
  };
  auto push_triangle = [&](const TriangleKey& k) {
    if (queued.insert(k).second) triangles.push_back(k);
  };
  auto offer_segment = [&](const Sub& s) {
    if (mesh.chains().alive(s) && step2b_segment_unacceptable(mesh, s, scratch)) push_segment(s);
  };
  auto offer_triangle = [&](FaceId f, FaceMesh::FaceHandle t) {
    const TriangleKey k = key_of(f, t);
    if (queued.count(k) == 0 && step2b_triangle_unacceptable(mesh, f, k.v, scratch)) push_triangle(k);
  };

  for (std::uint32_t s = 0; s < mesh.plc().segments.size(); ++s) {
    if (!ctx.poll()) return;
    mesh.chains().for_each_sub_of(SegmentId{s}, offer_segment);
  }
  for (std::uint32_t f = 0; f < mesh.face_count(); ++f) {
    const FaceCdt2& cdt = mesh.face_mesh(FaceId{f}).cdt();
    for (auto t = cdt.finite_faces_begin(); t != cdt.finite_faces_end(); ++t) {
      if (!ctx.poll()) return;
      if (FaceMesh::inside(t)) offer_triangle(FaceId{f}, t);
    }
  }

  // After inserting m: the new subsegments and the new face triangles (all have m as a
  // corner) are tested in full; every other simplex can only have become unacceptable
  // through its vertices' one new Delaunay neighbour, m, so it is tested against m alone.
  auto after_insert = [&](VertexIndex m) {
    ctx.inserted(segments.size() + triangles.size());
    mesh.chains().for_each_incident_sub(m, offer_segment);
    // A split end segment at q0 changes the spindle of every end segment at q0.
    mesh.chains().for_each_incident_sub(m, [&](const Sub& half) {
      for (VertexIndex q0 : {half.a, half.b}) {
        if (mesh.is_input_point(q0)) mesh.chains().for_each_incident_sub(q0, offer_segment);
      }
    });
    // Plain pairs, not structured bindings: clang 14 (the fuzz build) cannot capture those.
    for (const auto& fh : mesh.face_handles(m)) {
      const FaceId f = fh.first;
      const FaceMesh::VertexHandle h = fh.second;
      mesh.face_mesh(f).for_each_inside_triangle_at(h, [&](FaceMesh::FaceHandle t) { offer_triangle(f, t); });
    }
    const CPoint3& pm = mesh.point(m);
    mesh.neighbours(m, near);
    for (VertexIndex v : near) {
      const CPoint3& pv = mesh.point(v);
      for_each_spindle_reaching(mesh, v, [&](const Sub& s) {
        if (closer_than(pv, pm, mesh.point(s.a), mesh.point(s.b)) &&
            (is_lfs_witness(mesh, m, s) || is_1fs_witness(mesh, m, s))) {
          push_segment(s);
        }
      });
      for (const auto& fh : mesh.face_handles(v)) {
        const FaceId f = fh.first;
        const FaceMesh::VertexHandle h = fh.second;
        if (mesh.on_face(m, f)) continue;
        mesh.face_mesh(f).for_each_inside_triangle_at(h, [&](FaceMesh::FaceHandle t) {
          if (closer_than_circumdiameter(pm, pv, mesh.point(t->vertex(0)->info()),
                                         mesh.point(t->vertex(1)->info()),
                                         mesh.point(t->vertex(2)->info()))) {
            push_triangle(key_of(f, t));
          }
        });
      }
    }
  };

  while (!triangles.empty() || !segments.empty()) {
    if (!ctx.poll()) return;
    if (!triangles.empty()) {
      const TriangleKey k = triangles.front();
      triangles.pop_front();
      queued.erase(k);
      const FaceId f{k.face};
      FaceMesh::FaceHandle t;
      const auto ha = handle_in(mesh, k.v[0], f), hb = handle_in(mesh, k.v[1], f),
                 hc = handle_in(mesh, k.v[2], f);
      if (!mesh.face_mesh(f).find_triangle(ha, hb, hc, t)) continue;  // gone since queued
      if (!step2b_triangle_unacceptable(mesh, f, k.v, scratch)) continue;
      const CPoint3 c = CGAL::circumcenter(mesh.point(k.v[0]), mesh.point(k.v[1]), mesh.point(k.v[2]));
      Location3 where;
      CPoint2 plane;
      FaceMesh::Spot spot;
      if (!step2b_triangle_safe(mesh, f, t, c, where, plane, spot, scratch)) {
        ++ctx.result.unsafe_triangles;  // dropped, not split
        continue;
      }
      if (!ctx.may_insert(segments.size() + triangles.size())) return;
      after_insert(mesh.insert_in_face(f, c, where, plane, spot));
      continue;
    }
    const SubEntry e = segments.top();
    segments.pop();
    if (!mesh.chains().alive(e.sub) || !step2b_segment_unacceptable(mesh, e.sub, scratch)) continue;
    if (!ctx.may_insert(segments.size())) return;
    const VertexIndex m = mesh.insert_on_segment(e.sub, midpoint3(mesh.point(e.sub.a), mesh.point(e.sub.b)));
    if (m == kNoVertex) {
      ctx.precision_stop("the midpoint of a subsegment of segment " +
                         std::to_string(e.sub.segment.value + mesh.plc().first_id));
      return;
    }
    after_insert(m);
  }
}

}  // namespace delfs::refine3d
