// SPDX-License-Identifier: GPL-3.0-or-later
#include "refine3d/face_mesh.h"

#include <CGAL/Exact_rational.h>
#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include "core/assert.h"
#include "core/face_cdt.h"
#include "core/face_geometry.h"
#include "core/vec3.h"

namespace delfs::refine3d {

namespace {

using vec3::cross;
using vec3::dot;
using vec3::normalized;
using vec3::scale;
using vec3::sub;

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

}  // namespace

FaceMesh::FaceMesh(const Plc3& plc, FaceId f, std::vector<VertexHandle>& handles) : id_(f) {
  const Face3& face = plc.faces[f.value];
  std::array<PointId, 3> corners;
  const bool planar_triple = face_plane_corners(plc, f, corners);
  DELFS_ASSERT(planar_triple);  // validation rejects faces without three non-collinear corners
  const CPoint3 a = to_cgal(plc.points[corners[0].value]);
  const CPoint3 b = to_cgal(plc.points[corners[1].value]);
  const CPoint3 c = to_cgal(plc.points[corners[2].value]);
  const FacePlane plane = face_plane(plc, f);
  exactly_planar_ = plane.exact;
  if (exactly_planar_) {
    origin_ = a;
    const Point3 ab = sub(from_cgal(b), from_cgal(a)), ac = sub(from_cgal(c), from_cgal(a));
    u_ = normalized(ab);
    const Point3 n = normalized(cross(ab, ac));
    v_ = normalized(cross(n, u_));
  } else {
    // The face's plane (docs/ALGORITHMS.md §7): u along ab projected into it.
    origin_ = to_cgal(plane.origin);
    const Point3 n = plane.normal;
    const Point3 ab = sub(from_cgal(b), from_cgal(a));
    u_ = normalized(sub(ab, scale(dot(ab, n), n)));
    v_ = normalized(cross(n, u_));
  }

  handles.clear();
  handles.reserve(face.points.size());
  // The projection is rounded: an input far larger than its smallest features can lose
  // them here even though they are apart in space. Each way that can happen is found
  // (not assumed away) and stops the run at Step 0 with what was lost (problem()).
  auto point_text = [&](PointId p) { return "point " + std::to_string(p.value + plc.first_id); };
  auto face_text = [&] {
    return "face " + std::to_string(f.value + plc.first_id) +
           (face.line > 0 ? " (line " + std::to_string(face.line) + ")" : "");
  };
  const bool finite_frame = std::isfinite(u_.x) && std::isfinite(u_.y) && std::isfinite(u_.z) &&
                            std::isfinite(v_.x) && std::isfinite(v_.y) && std::isfinite(v_.z);
  if (!finite_frame) {
    problem_ = "the plane of " + face_text() + " overflows double precision";
    return;
  }
  for (PointId p : face.points) {
    const std::size_t before = cdt_.number_of_vertices();
    const CPoint2 c = to_plane(to_cgal(plc.points[p.value]));
    if (!std::isfinite(c.x()) || !std::isfinite(c.y())) {
      problem_ = point_text(p) + " of " + face_text() + " overflows double precision in the face's plane";
      return;
    }
    VertexHandle h = cdt_.insert(c);
    if (cdt_.number_of_vertices() == before) {
      const std::uint32_t earlier = h->info();  // face.points is sorted: earlier < p
      problem_ = "points " + std::to_string(earlier + plc.first_id) + " and " +
                 std::to_string(p.value + plc.first_id) + " of " + face_text() +
                 " round onto one point in the face's plane";
      return;
    }
    h->info() = p.value;
    handles.push_back(h);
  }
  if (cdt_.dimension() < 2) {
    problem_ = "the points of " + face_text() + " round onto one line in the face's plane";
    return;
  }
  auto handle_of = [&](PointId p) {
    const auto it = std::lower_bound(face.points.begin(), face.points.end(), p);
    return handles[static_cast<std::size_t>(it - face.points.begin())];
  };
  for (SegmentId s : face.segments) {
    const Segment& seg = plc.segments[s.value];
    auto seg_text = [&] { return "segment " + std::to_string(s.value + plc.first_id); };
    try {
      cdt_.insert_constraint(handle_of(seg.a), handle_of(seg.b));
    } catch (const FaceCdt2::Intersection_of_constraints_exception&) {
      problem_ = seg_text() + " of " + face_text() + " crosses another of its segments in the face's plane";
      return;
    }
    FaceHandle t;
    int i = 0;
    if (cdt_.number_of_vertices() != face.points.size() ||
        !cdt_.is_edge(handle_of(seg.a), handle_of(seg.b), t, i)) {
      problem_ = "a point of " + face_text() + " rounds onto its " + seg_text() + " in the face's plane";
      return;
    }
  }
  if (face.segments.size() <= kMaxSegmentSlabs) {
    for (SegmentId s : face.segments) {
      const Segment& seg = plc.segments[s.value];
      slab_directions_.push_back({handle_of(seg.a)->point(), handle_of(seg.b)->point()});
    }
  }
  for (const Point3& hole : face.holes) holes_.push_back(to_plane(to_cgal(hole)));
  mark_by_flood_fill();
}

CPoint2 FaceMesh::to_plane(const CPoint3& p) const {
  const Point3 d = sub(from_cgal(p), from_cgal(origin_));
  return CPoint2(dot(d, u_), dot(d, v_));
}

CPoint3 FaceMesh::to_space(const CPoint2& c) const {
  return CPoint3(origin_.x() + c.x() * u_.x + c.y() * v_.x,
                 origin_.y() + c.x() * u_.y + c.y() * v_.y,
                 origin_.z() + c.x() * u_.z + c.y() * v_.z);
}

CPoint3 FaceMesh::circumcentre(FaceHandle t, const CPoint3& a, const CPoint3& b, const CPoint3& c) const {
  if (exactly_planar_) return CGAL::circumcenter(a, b, c);
  return to_space(CGAL::circumcenter(t->vertex(0)->point(), t->vertex(1)->point(), t->vertex(2)->point()));
}

void FaceMesh::mark_by_flood_fill() {
  // The one rule of what is inside a face (flood_outside, core/face_cdt.h).
  for (auto t = cdt_.all_faces_begin(); t != cdt_.all_faces_end(); ++t) {
    t->info().inside = true;
    t->info().known = false;
  }
  flood_outside(cdt_, holes_, [](FaceHandle t) {
    if (t->info().known) return false;
    t->info().known = true;
    t->info().inside = false;
    return true;
  });
  for (auto t = cdt_.all_faces_begin(); t != cdt_.all_faces_end(); ++t) t->info().known = false;
}

FaceMesh::VertexHandle FaceMesh::insert_on_constraint(VertexIndex m, const CPoint3& p,
                                                      VertexHandle va, VertexHandle vb) {
  FaceHandle t;
  int i = 0;
  const bool is_edge = cdt_.is_edge(va, vb, t, i);
  DELFS_ASSERT(is_edge && t->is_constrained(i));
  // The statuses on the two sides of the constraint, before the split: t lies to the left
  // of its edge from vertex ccw(i) to vertex cw(i).
  Sides sides;
  sides.from = t->vertex(FaceCdt2::ccw(i))->point();
  sides.to = t->vertex(FaceCdt2::cw(i))->point();
  sides.left_inside = !cdt_.is_infinite(t) && t->info().inside;
  const FaceHandle right = t->neighbor(i);
  sides.right_inside = !cdt_.is_infinite(right) && right->info().inside;
  // An edge split even though the rounded point may be a hair off the edge: CGAL's
  // triangulation takes the location as given (its exactness precondition is the one
  // inexact constructions are allowed to miss), and both halves stay constrained.
  const VertexHandle vm = cdt_.insert(to_plane(p), FaceCdt2::EDGE, t, i);
  vm->info() = m;
  update_status_around(vm, sides);
  changed(vm);
  return vm;
}

void FaceMesh::update_status_around(VertexHandle m, const Sides& sides) {
  // Every triangle an insertion creates has m as a corner. Each takes the status of the
  // old triangle across its edge opposite m, unless that edge is a constraint; then of a
  // neighbour around m across an unconstrained edge; then of the side of the split
  // constraint it lies on. Only a triangle none of these decide (never seen in practice)
  // makes the whole face be marked again.
  std::vector<FaceHandle> star;
  auto c = cdt_.incident_faces(m), done = c;
  do star.push_back(c); while (++c != done);
  for (FaceHandle t : star) t->info().known = false;
  for (FaceHandle t : star) {
    if (cdt_.is_infinite(t)) {
      t->info().inside = false;
      t->info().known = true;
      continue;
    }
    const int i = t->index(m);
    const FaceHandle across = t->neighbor(i);
    if (!t->is_constrained(i) && !across->has_vertex(m)) {
      t->info().inside = !cdt_.is_infinite(across) && across->info().inside;
      t->info().known = true;
    }
  }
  bool all_known = false;
  for (int pass = 0; pass < 2 && !all_known; ++pass) {
    for (bool changed = true; changed;) {
      changed = false;
      for (FaceHandle t : star) {
        if (t->info().known) continue;
        const int i = t->index(m);
        for (int j : {FaceCdt2::cw(i), FaceCdt2::ccw(i)}) {
          const FaceHandle n = t->neighbor(j);
          if (!t->is_constrained(j) && n->info().known) {
            t->info().inside = n->info().inside;
            t->info().known = true;
            changed = true;
            break;
          }
        }
      }
    }
    all_known = std::all_of(star.begin(), star.end(), [](FaceHandle t) { return t->info().known; });
    if (all_known || pass == 1) break;
    // The side of the split constraint, decided by a corner off its line.
    for (FaceHandle t : star) {
      if (t->info().known) continue;
      const int i = t->index(m);
      for (int j : {FaceCdt2::cw(i), FaceCdt2::ccw(i)}) {
        const CGAL::Orientation o = CGAL::orientation(sides.from, sides.to, t->vertex(j)->point());
        if (o == CGAL::COLLINEAR) continue;
        t->info().inside = o == CGAL::LEFT_TURN ? sides.left_inside : sides.right_inside;
        t->info().known = true;
        break;
      }
    }
  }
  for (FaceHandle t : star) t->info().known = false;
  if (!all_known) mark_by_flood_fill();
}

void FaceMesh::changed(VertexHandle m) {
  auto t = cdt_.incident_faces(m), done = t;
  do {
    t->info().queued = false;
    t->info().set_unsafe_at(kNoVertex);
  } while (++t != done);
  walk_memo_.clear();
  if (slabs_made_) add_to_slabs(m->point());
}

void FaceMesh::add_to_slabs(const CPoint2& p) const {
  for (Slab& s : slabs_) {
    if (side_of_parallel(s.a, s.b, s.hi, p) == CGAL::POSITIVE) s.hi = p;
    if (side_of_parallel(s.a, s.b, s.lo, p) == CGAL::NEGATIVE) s.lo = p;
  }
}

bool FaceMesh::outside_slabs(const CPoint2& c) const {
  if (!slabs_made_) {
    // The frame's two axes, and the face's segments when it has few (a triangle of an OFF
    // or STL surface): then the slabs hug a convex face up to rounding.
    slabs_made_ = true;
    const auto first = cdt_.finite_vertices_begin();
    if (first == cdt_.finite_vertices_end()) return false;
    const CPoint2 p0 = first->point();
    slabs_.push_back(Slab{CPoint2(0, 0), CPoint2(1, 0), p0, p0});
    slabs_.push_back(Slab{CPoint2(0, 0), CPoint2(0, 1), p0, p0});
    for (const auto& d : slab_directions_) slabs_.push_back(Slab{d[0], d[1], p0, p0});
    for (auto v = cdt_.finite_vertices_begin(); v != cdt_.finite_vertices_end(); ++v) add_to_slabs(v->point());
  }
  for (const Slab& s : slabs_) {
    if (side_of_parallel(s.a, s.b, s.hi, c) == CGAL::POSITIVE ||
        side_of_parallel(s.a, s.b, s.lo, c) == CGAL::NEGATIVE) {
      return true;
    }
  }
  return false;
}

FaceMesh::Spot FaceMesh::locate_visible(const CPoint2& c, FaceHandle from) const {
  // Step 2b queues an unsafe triangle again whenever one of its corners gets a close new
  // neighbour off its face, which near a sliver is most insertions, most of them not in
  // this face. The walk's answer depends on this mesh, `from` and c alone: while the mesh
  // is unchanged (the memo is cleared at every insertion) the same question has the same
  // answer. The walk succeeds only in a finite triangle holding c, which lies in the
  // convex hull of the vertices and so in every slab: c strictly outside one has the
  // answer null. (BENCHMARKS.md, "Step 2b safety test: before and after".)
  if (reuse_walks_) {
    const auto known = walk_memo_.find(&*from);
    if (known != walk_memo_.end() && known->second.c == c) {
      ++walk_stats_.reused;
      return known->second.spot;
    }
    if (outside_slabs(c)) {
      ++walk_stats_.excluded;
      walk_memo_.insert_or_assign(&*from, WalkAnswer{c, Spot{}});
      return {};
    }
  }
  ++walk_stats_.walks;
  const Spot spot = walk_visible(c, from);
  if (reuse_walks_) walk_memo_.insert_or_assign(&*from, WalkAnswer{c, spot});
  return spot;
}

FaceMesh::Spot FaceMesh::walk_visible(const CPoint2& c, FaceHandle from) const {
  if (cdt_.is_infinite(from)) return {};
  const CPoint2& p0 = from->vertex(0)->point();
  const CPoint2& p1 = from->vertex(1)->point();
  const CPoint2& p2 = from->vertex(2)->point();
  const CPoint2 g((p0.x() + p1.x() + p2.x()) / 3, (p0.y() + p1.y() + p2.y()) / 3);
  for (int i = 0; i < 3; ++i) {
    if (CGAL::orientation(from->vertex(FaceCdt2::ccw(i))->point(),
                          from->vertex(FaceCdt2::cw(i))->point(), g) != CGAL::LEFT_TURN) {
      return {};  // a sliver whose rounded centroid is not inside it
    }
  }
  // A straight walk crosses each triangle at most once (it moves on along the line from
  // g to c at every step), so it ends within the number of triangles; the bound only
  // guards against a corrupt mesh. It is the data structure's count, kept as it changes:
  // the triangulation's number_of_faces() (finite ones) walks around the convex hull,
  // which on a face meshed finely along its boundary is thousands of triangles, and asking
  // it at every step made each walk cost the size of the face's boundary (BENCHMARKS.md,
  // "Step 2b safety test: before and after").
  const std::size_t max_steps = cdt_.tds().number_of_faces();
  FaceHandle cur = from;
  for (std::size_t steps = 0; steps <= max_steps; ++steps) {
    int exit = -1, on_edge = -1, on_count = 0;
    for (int i = 0; i < 3; ++i) {
      const CPoint2& p = cur->vertex(FaceCdt2::ccw(i))->point();
      const CPoint2& q = cur->vertex(FaceCdt2::cw(i))->point();
      const CGAL::Orientation side = CGAL::orientation(p, q, c);
      if (side == CGAL::COLLINEAR) {
        on_edge = i;
        ++on_count;
      }
      if (side != CGAL::RIGHT_TURN) continue;
      const CGAL::Orientation op = CGAL::orientation(g, c, p), oq = CGAL::orientation(g, c, q);
      if (op == CGAL::COLLINEAR || oq == CGAL::COLLINEAR) return {};  // through a vertex
      if (op != oq) exit = i;
    }
    if (exit < 0) {
      // c is in the closed triangle: inside it, on one of its edges, or on a vertex.
      if (!cur->info().inside || on_count > 1) return {};
      if (on_count == 1) {
        if (cur->is_constrained(on_edge)) return {};  // on a constraint
        return {cur, on_edge};
      }
      return {cur, -1};
    }
    if (cur->is_constrained(exit)) return {};  // across a constraint: unsafe
    ++walk_stats_.steps;
    cur = cur->neighbor(exit);
    if (cdt_.is_infinite(cur)) return {};
  }
  return {};
}

FaceMesh::VertexHandle FaceMesh::insert_at(VertexIndex m, const CPoint2& c, const Spot& spot) {
  // c lies strictly inside a region bounded by constraints (in a triangle, or on an
  // unconstrained edge between two triangles of the same region): all its new triangles
  // are in that region.
  const bool inside = spot.face->info().inside;
  const VertexHandle vm = spot.edge < 0 ? cdt_.insert(c, FaceCdt2::FACE, spot.face, 0)
                                        : cdt_.insert(c, FaceCdt2::EDGE, spot.face, spot.edge);
  vm->info() = m;
  auto t = cdt_.incident_faces(vm), done = t;
  do t->info().inside = inside && !cdt_.is_infinite(t); while (++t != done);
  changed(vm);
  return vm;
}

bool FaceMesh::find_triangle(VertexHandle a, VertexHandle b, VertexHandle c, FaceHandle& t) const {
  return cdt_.is_face(a, b, c, t) && t->info().inside;
}

std::size_t FaceMesh::inside_triangle_count() const {
  std::size_t n = 0;
  for (auto t = cdt_.finite_faces_begin(); t != cdt_.finite_faces_end(); ++t) n += t->info().inside;
  return n;
}

std::vector<std::array<VertexIndex, 3>> FaceMesh::inside_triangles() const {
  std::vector<std::array<VertexIndex, 3>> out;
  for (auto t = cdt_.finite_faces_begin(); t != cdt_.finite_faces_end(); ++t) {
    if (!t->info().inside) continue;
    std::array<VertexIndex, 3> v = {t->vertex(0)->info(), t->vertex(1)->info(), t->vertex(2)->info()};
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    out.push_back(v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace delfs::refine3d
