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
#include <optional>
#include <queue>
#include <unordered_map>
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
  return step2b_triangle_safety(mesh, f, t, c, nullptr, where, plane, spot, scratch) == TriangleSafety::kSafe;
}

TriangleSafety step2b_triangle_safety(const Mesh3d& mesh, FaceId f, FaceMesh::FaceHandle t, const CPoint3& c,
                                      const FaceMesh::Spot* walked, Location3& where, CPoint2& plane,
                                      FaceMesh::Spot& spot, std::vector<VertexIndex>& scratch) {
  const FaceMesh& fm = mesh.face_mesh(f);
  plane = fm.to_plane(c);
  spot = walked ? *walked : fm.locate_visible(plane, t);
  if (!spot) return TriangleSafety::kWalk;  // outside f, across or on a constraint, or on a vertex
  where = mesh.locate(c, t->vertex(0)->info());
  if (where.type == Delaunay3::VERTEX) return TriangleSafety::kVertex;
  mesh.future_neighbours(c, where, scratch);
  for (VertexIndex q : scratch) {
    bool unsafe = false;
    mesh.chains().for_each_incident_sub(q, [&](const Sub& s) {
      if (unsafe) return;
      const auto& faces = mesh.faces_of_segment(s.segment);
      if (std::find(faces.begin(), faces.end(), f) == faces.end()) return;
      if (closer_than(c, mesh.point(q), mesh.point(s.a), mesh.point(s.b))) unsafe = true;
    });
    if (unsafe) return TriangleSafety::kNearEnd;
  }
  return TriangleSafety::kSafe;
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

/// The sign of det(b - a, c - p), exactly: which side of the line through p parallel to
/// ab the point c is on (interval filter, then exact rationals).
CGAL::Sign side_of_parallel(const CPoint2& a, const CPoint2& b, const CPoint2& p, const CPoint2& c) {
  {
    CGAL::Protect_FPU_rounding<true> guard;
    using I = CGAL::Interval_nt<false>;
    const I v = (I(b.x()) - I(a.x())) * (I(c.y()) - I(p.y())) - (I(b.y()) - I(a.y())) * (I(c.x()) - I(p.x()));
    if (v.inf() > 0) return CGAL::POSITIVE;
    if (v.sup() < 0) return CGAL::NEGATIVE;
  }
  using Q = CGAL::Exact_rational;
  return CGAL::sign((Q(b.x()) - Q(a.x())) * (Q(c.y()) - Q(p.y())) - (Q(b.y()) - Q(a.y())) * (Q(c.x()) - Q(p.x())));
}

/// Slabs holding every vertex of one face mesh, in its plane coordinates: for each
/// direction ab, the two vertices lo and hi extreme across it. Every finite triangle of
/// the mesh lies in the convex hull of its vertices, so in every slab; a point strictly
/// outside one slab is in no triangle, and the walk to it (FaceMesh::locate_visible,
/// which succeeds only in a finite triangle holding the point) fails: the slab test gives
/// the walk's answer without walking. The directions: the frame's two axes and, for a face
/// of at most kMaxSegmentSlabs segments (a triangle of an OFF or STL surface), each
/// segment's, which make the slabs hug a convex face up to rounding.
class FaceSlabs {
 public:
  static constexpr std::size_t kMaxSegmentSlabs = 8;

  void add_direction(const CPoint2& a, const CPoint2& b) { slabs_.push_back(Slab{a, b, a, a, false}); }
  void add_vertex(const CPoint2& p) {
    for (Slab& s : slabs_) {
      if (!s.any) {
        s.lo = s.hi = p;
        s.any = true;
        continue;
      }
      if (side_of_parallel(s.a, s.b, s.hi, p) == CGAL::POSITIVE) s.hi = p;
      if (side_of_parallel(s.a, s.b, s.lo, p) == CGAL::NEGATIVE) s.lo = p;
    }
  }
  /// c lies strictly outside some slab.
  bool excludes(const CPoint2& c) const {
    for (const Slab& s : slabs_) {
      if (s.any && (side_of_parallel(s.a, s.b, s.hi, c) == CGAL::POSITIVE ||
                    side_of_parallel(s.a, s.b, s.lo, c) == CGAL::NEGATIVE)) {
        return true;
      }
    }
    return false;
  }

 private:
  struct Slab {
    CPoint2 a, b;    // the direction
    CPoint2 lo, hi;  // every vertex p has det(b - a, p - lo) >= 0 >= det(b - a, p - hi)
    bool any;
  };
  std::vector<Slab> slabs_;
};

FaceSlabs slabs_of(const Mesh3d& mesh, FaceId f) {
  const FaceMesh& fm = mesh.face_mesh(f);
  FaceSlabs slabs;
  slabs.add_direction(CPoint2(0, 0), CPoint2(1, 0));
  slabs.add_direction(CPoint2(0, 0), CPoint2(0, 1));
  const Face3& face = mesh.plc().faces[f.value];
  if (face.segments.size() <= FaceSlabs::kMaxSegmentSlabs) {
    for (SegmentId s : face.segments) {
      const Segment& seg = mesh.plc().segments[s.value];
      const auto ha = handle_in(mesh, seg.a.value, f), hb = handle_in(mesh, seg.b.value, f);
      if (ha != FaceMesh::VertexHandle() && hb != FaceMesh::VertexHandle()) {
        slabs.add_direction(ha->point(), hb->point());
      }
    }
  }
  for (auto v = fm.cdt().finite_vertices_begin(); v != fm.cdt().finite_vertices_end(); ++v) {
    slabs.add_vertex(v->point());
  }
  return slabs;
}

}  // namespace

void step2b(StepContext& ctx) {
  Mesh3d& mesh = ctx.mesh;
  std::vector<VertexIndex> scratch, near;
  std::priority_queue<SubEntry, std::vector<SubEntry>, LongestFirst> segments;
  std::deque<TriangleKey> triangles;
  std::unordered_set<TriangleKey, TriangleKeyHash> queued;
  // The walk from an unsafe triangle to its circumcentre, at the revision of its face's
  // mesh it was made in. Such a triangle is queued again whenever one of its corners gets
  // a close new neighbour off its face (after_insert), which happens at most insertions
  // near a sliver; the answer of the walk is a function of the face's mesh alone, so while
  // that mesh is unchanged (same revision) it is reused, and only the 3D part of the rule
  // (which does change with every insertion) is decided again. Same decisions, same order.
  struct WalkMemo {
    std::uint64_t revision;
    FaceMesh::Spot spot;  // null: the walk failed (outside, across a constraint, on a vertex)
  };
  std::unordered_map<TriangleKey, WalkMemo, TriangleKeyHash> walks;
  // Per face, made when first needed and kept up to date at every insertion: a walk to a
  // point outside them fails, so it is not made (FaceSlabs).
  std::vector<std::optional<FaceSlabs>> slabs(mesh.face_count());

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
      if (slabs[f.value]) slabs[f.value]->add_vertex(h->point());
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
      const FaceMesh& fm = mesh.face_mesh(f);
      const auto memo = walks.find(k);
      if (!fm.find_triangle(ha, hb, hc, t)) {  // gone since queued
        if (memo != walks.end()) walks.erase(memo);
        continue;
      }
      if (!step2b_triangle_unacceptable(mesh, f, k.v, scratch)) continue;
      const CPoint3 c = CGAL::circumcenter(mesh.point(k.v[0]), mesh.point(k.v[1]), mesh.point(k.v[2]));
      Location3 where;
      CPoint2 plane;
      FaceMesh::Spot spot;
      const bool known = ctx.reuse_walks && memo != walks.end() && memo->second.revision == fm.revision();
      bool excluded = false;
      if (!known && ctx.reuse_walks) {
        if (!slabs[f.value]) slabs[f.value] = slabs_of(mesh, f);
        excluded = slabs[f.value]->excludes(fm.to_plane(c));
      }
      ++(known ? ctx.safety_walks_reused : excluded ? ctx.safety_walks_excluded : ctx.safety_walks);
      const FaceMesh::Spot no_spot;
      const TriangleSafety safety = step2b_triangle_safety(
          mesh, f, t, c, known ? &memo->second.spot : excluded ? &no_spot : nullptr, where, plane, spot, scratch);
      if (safety != TriangleSafety::kSafe) {
        ++ctx.result.unsafe_triangles;  // dropped, not split
        if (!known && ctx.reuse_walks) walks.insert_or_assign(k, WalkMemo{fm.revision(), spot});
        continue;
      }
      if (memo != walks.end()) walks.erase(memo);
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
