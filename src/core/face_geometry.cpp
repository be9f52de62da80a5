// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/face_geometry.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "core/assert.h"
#include "core/face_cdt.h"
#include "core/predicates.h"
#include "core/vec3.h"

namespace delfs {

namespace {

const Polygon3* first_proper_polygon(const Face3& face) {
  for (const Polygon3& polygon : face.polygons) {
    if (polygon.corners.size() >= 3) return &polygon;
  }
  return nullptr;
}

using vec3::coordinate;

// Newell's normal, with coordinates taken relative to the first corner: the formula is
// translation invariant, and subtracting first keeps the products small for models far
// from the origin.
Point3 newell_normal(const Plc3& plc, const Polygon3& polygon) {
  const Point3& o = plc.points[polygon.corners.front().value];
  Point3 n;
  const std::size_t k = polygon.corners.size();
  for (std::size_t i = 0; i < k; ++i) {
    const Point3& pc = plc.points[polygon.corners[i].value];
    const Point3& pn = plc.points[polygon.corners[(i + 1) % k].value];
    const double cx = pc.x - o.x, cy = pc.y - o.y, cz = pc.z - o.z;
    const double nx = pn.x - o.x, ny = pn.y - o.y, nz = pn.z - o.z;
    n.x += (cy - ny) * (cz + nz);
    n.y += (cz - nz) * (cx + nx);
    n.z += (cx - nx) * (cy + ny);
  }
  return n;
}

CPoint2 project_cgal(const FaceFrame& frame, const Point3& p) {
  return to_cgal(project(frame, p));
}

// Signed area of the projection of the Newell polygon onto the kept axes, up to a
// positive factor: the Newell component along the dropped axis, with the sign flipped for
// axis 1 because (x, z) is the reverse of the cyclic order (z, x).
double projected_area_sign_hint(const Point3& n, int drop_axis) {
  const double c = coordinate(n, drop_axis);
  return drop_axis == 1 ? -c : c;
}

}  // namespace

FaceFrame face_frame(const Plc3& plc, FaceId f) {
  FaceFrame frame;
  const Polygon3* polygon = first_proper_polygon(plc.faces[f.value]);
  if (polygon == nullptr) return frame;
  frame.normal = newell_normal(plc, *polygon);
  const double ax = std::abs(frame.normal.x), ay = std::abs(frame.normal.y),
               az = std::abs(frame.normal.z);
  frame.drop_axis = (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);

  // The Newell normal is rounded; for a needle-thin polygon its largest component could
  // in principle belong to an axis along which the exact projection is degenerate (every
  // projected corner on one line). Guard with exact 2D tests on the projected corners. (A
  // test on one triple of corners non-collinear in 3D is not enough for a face planar only
  // up to rounding: three corners on one edge, collinear up to rounding, are exactly
  // non-collinear in 3D yet may project onto one line.)
  const auto& corners = polygon->corners;
  auto degenerate = [&](int axis) {
    FaceFrame probe;
    probe.drop_axis = axis;
    const CPoint2 a = project_cgal(probe, plc.points[corners[0].value]);
    std::size_t ib = corners.size();
    for (std::size_t i = 1; i < corners.size(); ++i) {
      if (project_cgal(probe, plc.points[corners[i].value]) != a) {
        ib = i;
        break;
      }
    }
    if (ib == corners.size()) return true;
    const CPoint2 b = project_cgal(probe, plc.points[corners[ib].value]);
    for (std::size_t i = ib + 1; i < corners.size(); ++i) {
      if (CGAL::orientation(a, b, project_cgal(probe, plc.points[corners[i].value])) !=
          CGAL::COLLINEAR)
        return false;
    }
    return true;
  };
  if (degenerate(frame.drop_axis)) {
    int best = -1;
    for (int axis = 0; axis < 3; ++axis) {
      if (axis == frame.drop_axis || degenerate(axis)) continue;
      if (best < 0 ||
          std::abs(coordinate(frame.normal, axis)) > std::abs(coordinate(frame.normal, best)))
        best = axis;
    }
    // All three projections degenerate: the corners are collinear (zero area, which
    // validation reports); keep the Newell choice.
    if (best >= 0) frame.drop_axis = best;
  }

  // Orientation of the projected polygon, exactly: at its lexicographically smallest
  // corner a simple polygon turns the way it is oriented. The rounded Newell sign is only
  // the fallback for degenerate polygons.
  std::size_t low = 0;
  std::vector<CPoint2> projected;
  projected.reserve(corners.size());
  for (PointId id : corners) projected.push_back(project_cgal(frame, plc.points[id.value]));
  for (std::size_t i = 1; i < projected.size(); ++i) {
    if (CGAL::compare_xy(projected[i], projected[low]) == CGAL::SMALLER) low = i;
  }
  const std::size_t k = projected.size();
  std::size_t prev = (low + k - 1) % k, next = (low + 1) % k;
  while (prev != low && projected[prev] == projected[low]) prev = (prev + k - 1) % k;
  while (next != low && projected[next] == projected[low]) next = (next + 1) % k;
  const CGAL::Orientation turn = (prev == low || next == low)
                                     ? CGAL::COLLINEAR
                                     : CGAL::orientation(projected[prev], projected[low],
                                                         projected[next]);
  if (turn == CGAL::COLLINEAR) {
    frame.flipped = projected_area_sign_hint(frame.normal, frame.drop_axis) < 0;
  } else {
    frame.flipped = turn == CGAL::RIGHT_TURN;
  }
  return frame;
}

Point2 project(const FaceFrame& frame, const Point3& p) {
  switch (frame.drop_axis) {
    case 0: return {p.y, p.z};
    case 1: return {p.x, p.z};
    default: return {p.x, p.y};
  }
}

FaceCdt::FaceCdt(const Plc3& plc, const FaceFrame& frame, const std::vector<PointId>& points,
                 const std::vector<std::pair<PointId, PointId>>& constraints)
    : frame_(frame) {
  std::vector<std::pair<CPoint2, PointId>> input;
  input.reserve(points.size());
  for (PointId id : points) input.emplace_back(project_cgal(frame, plc.points[id.value]), id);
  cdt_.insert(input.begin(), input.end());
  for (auto v = cdt_.finite_vertices_begin(); v != cdt_.finite_vertices_end(); ++v) {
    vertices_.emplace_back(v->info(), v);
  }
  std::sort(vertices_.begin(), vertices_.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  // Two ids at one projected place merge into one vertex: the face is not valid.
  if (vertices_.size() != points.size()) valid_ = false;
  for (const auto& [a, b] : constraints) {
    const VertexHandle va = vertex(a), vb = vertex(b);
    if (va == VertexHandle() || vb == VertexHandle() || va == vb) {
      valid_ = false;
      continue;
    }
    try {
      cdt_.insert_constraint(va, vb);
    } catch (const Cdt::Intersection_of_constraints_exception&) {
      valid_ = false;
      break;
    }
  }
  label_regions();
}

FaceCdt::VertexHandle FaceCdt::vertex(PointId id) const {
  auto it = std::lower_bound(vertices_.begin(), vertices_.end(), id,
                             [](const auto& x, PointId y) { return x.first < y; });
  if (it == vertices_.end() || it->first != id) return VertexHandle();
  return it->second;
}

// Breadth-first flood fill (no recursion: faces can have millions of triangles), never
// crossing a constrained edge. The unbounded region is labelled first so that it is 0.
void FaceCdt::label_regions() {
  region_count_ = 0;
  if (cdt_.dimension() < 2) return;
  std::deque<FaceHandle> queue;
  auto flood = [&](FaceHandle seed, int region) {
    seed->info().region = region;
    queue.push_back(seed);
    while (!queue.empty()) {
      FaceHandle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        if (f->is_constrained(i)) continue;
        FaceHandle g = f->neighbor(i);
        if (g->info().region >= 0) continue;
        g->info().region = region;
        queue.push_back(g);
      }
    }
  };
  flood(cdt_.infinite_face(), kUnbounded);
  region_count_ = 1;
  for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f) {
    if (f->info().region >= 0) continue;
    flood(f, region_count_++);
  }
}

FaceCdt::Location FaceCdt::locate(const CPoint2& p) const {
  Location out;
  if (cdt_.dimension() < 2) return out;
  Cdt::Locate_type type;
  int li = 0;
  out.face = cdt_.locate(p, type, li);
  out.region = out.face->info().region;
  if (type == Cdt::VERTEX) {
    out.place = Place::kOnVertex;
  } else if (type == Cdt::EDGE && out.face->is_constrained(li)) {
    out.place = Place::kOnConstraint;
  }
  return out;
}

std::array<PointId, 3> FaceCdt::canonical_triangle(PointId a, PointId b, PointId c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

void FaceCdt::sort_triangles(std::vector<std::array<PointId, 3>>& triangles) {
  std::sort(triangles.begin(), triangles.end());
}

bool face_plane_corners(const Plc3& plc, FaceId f, std::array<PointId, 3>& corners) {
  return face_plane_corners(plc, plc.faces[f.value], corners);
}

bool face_plane_corners(const Plc3& plc, const Face3& face, std::array<PointId, 3>& corners) {
  std::vector<PointId> ids;
  for (const Polygon3& polygon : face.polygons) {
    ids.insert(ids.end(), polygon.corners.begin(), polygon.corners.end());
  }
  if (ids.size() < 3) return false;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  // A well-spread triple, chosen in floating point (only the message's distances depend
  // on this choice; every decision made with the triple is exact): a, the point farthest
  // from a, and the point making the largest triangle with them.
  auto at = [&](PointId id) { return plc.points[id.value]; };
  const Point3 pa = at(ids[0]);
  std::size_t ib = 0;
  double best = -1;
  for (std::size_t i = 1; i < ids.size(); ++i) {
    const Point3 p = at(ids[i]);
    const double d = (p.x - pa.x) * (p.x - pa.x) + (p.y - pa.y) * (p.y - pa.y) +
                     (p.z - pa.z) * (p.z - pa.z);
    if (d > best) {
      best = d;
      ib = i;
    }
  }
  const Point3 pb = at(ids[ib]);
  std::size_t ic = 0;
  best = -1;
  for (std::size_t i = 1; i < ids.size(); ++i) {
    if (i == ib) continue;
    const Point3 p = at(ids[i]);
    const double ux = pb.x - pa.x, uy = pb.y - pa.y, uz = pb.z - pa.z;
    const double vx = p.x - pa.x, vy = p.y - pa.y, vz = p.z - pa.z;
    const double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
    const double area = cx * cx + cy * cy + cz * cz;
    if (area > best) {
      best = area;
      ic = i;
    }
  }
  const CPoint3 a = to_cgal(pa), b = to_cgal(pb);
  if (a == b) return false;
  if (ic != 0 && !CGAL::collinear(a, b, to_cgal(at(ids[ic])))) {
    corners = {ids[0], ids[ib], ids[ic]};
    return true;
  }
  // Rounding hid the best triangle; fall back to any exactly non-collinear point.
  for (std::size_t i = 1; i < ids.size(); ++i) {
    if (i != ib && !CGAL::collinear(a, b, to_cgal(at(ids[i])))) {
      corners = {ids[0], ids[ib], ids[i]};
      return true;
    }
  }
  return false;
}

FacePlane face_plane(const Plc3& plc, FaceId f) { return face_plane(plc, plc.faces[f.value]); }

FacePlane face_plane(const Plc3& plc, const Face3& face) {
  FacePlane out;
  std::array<PointId, 3> corners;
  if (face.points.empty() || !face_plane_corners(plc, face, corners)) return out;
  out.has_plane = true;

  // Centroid and size, relative to the first point (models far from the origin).
  const Point3& first = plc.points[face.points.front().value];
  double sx = 0, sy = 0, sz = 0;
  double lo[3] = {first.x, first.y, first.z}, hi[3] = {first.x, first.y, first.z};
  for (PointId id : face.points) {
    const Point3& p = plc.points[id.value];
    sx += p.x - first.x;
    sy += p.y - first.y;
    sz += p.z - first.z;
    const double c[3] = {p.x, p.y, p.z};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], c[i]);
      hi[i] = std::max(hi[i], c[i]);
    }
  }
  const double n = static_cast<double>(face.points.size());
  out.origin = {first.x + sx / n, first.y + sy / n, first.z + sz / n};
  out.size = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                       (hi[2] - lo[2]) * (hi[2] - lo[2]));

  // Newell's normal of the polygon that spans the most area (the outer boundary, for a
  // face with holes): for a planar polygon it is the plane's normal, and for a polygon
  // off its plane by rounding it averages the corners' tilt, unlike any three corners.
  Point3 normal;
  double best = -1;
  for (const Polygon3& polygon : face.polygons) {
    if (polygon.corners.size() < 3) continue;
    const Point3 v = newell_normal(plc, polygon);
    const double squared = vec3::squared_norm(v);
    if (squared > best) {
      best = squared;
      normal = v;
    }
  }
  if (!(best > 0)) {
    // A polygon whose Newell vector cancels (only in invalid faces): three corners.
    const Point3& a = plc.points[corners[0].value];
    const Point3& b = plc.points[corners[1].value];
    const Point3& c = plc.points[corners[2].value];
    normal = vec3::cross(vec3::sub(b, a), vec3::sub(c, a));
    best = vec3::squared_norm(normal);
  }
  const double norm = std::sqrt(best);
  out.normal = {normal.x / norm, normal.y / norm, normal.z / norm};

  // Exactly coplanar? (Exact predicate; the three corners themselves are skipped, so a
  // triangle costs nothing: an exact zero is the slow case of a filtered predicate.)
  const CPoint3 ca = to_cgal(plc.points[corners[0].value]);
  const CPoint3 cb = to_cgal(plc.points[corners[1].value]);
  const CPoint3 cc = to_cgal(plc.points[corners[2].value]);
  for (PointId id : face.points) {
    if (id == corners[0] || id == corners[1] || id == corners[2]) continue;
    if (CGAL::orientation(ca, cb, cc, to_cgal(plc.points[id.value])) != CGAL::COPLANAR) {
      out.exact = false;
      break;
    }
  }
  if (out.exact) return out;
  double worst = -1;
  for (PointId id : face.points) {
    const double d = plane_distance(out, plc.points[id.value]);
    if (d > worst) {
      worst = d;
      out.worst = id;
    }
  }
  out.deviation = out.size > 0 ? worst / out.size : 0;
  return out;
}

double plane_distance(const FacePlane& plane, const Point3& q) {
  return std::abs(plane.normal.x * (q.x - plane.origin.x) + plane.normal.y * (q.y - plane.origin.y) +
                  plane.normal.z * (q.z - plane.origin.z));
}

std::vector<std::array<PointId, 3>> triangulate_face(const Plc3& plc, FaceId f) {
  const Face3& face = plc.faces[f.value];
  const FaceFrame frame = face_frame(plc, f);

  // Most faces of surface meshes are single triangles: no triangulation needed.
  if (face.holes.empty() && face.points.size() == 3 && face.segments.size() == 3) {
    const PointId a = face.points[0], b = face.points[1], c = face.points[2];
    const CGAL::Orientation turn =
        CGAL::orientation(project_cgal(frame, plc.points[a.value]),
                          project_cgal(frame, plc.points[b.value]),
                          project_cgal(frame, plc.points[c.value]));
    if (turn == CGAL::COLLINEAR) return {};
    if (turn == CGAL::LEFT_TURN) return {FaceCdt::canonical_triangle(a, b, c)};
    return {FaceCdt::canonical_triangle(a, c, b)};
  }

  std::vector<std::pair<PointId, PointId>> constraints;
  constraints.reserve(face.segments.size());
  for (SegmentId s : face.segments) {
    constraints.emplace_back(plc.segments[s.value].a, plc.segments[s.value].b);
  }
  const FaceCdt cdt(plc, frame, face.points, constraints);
  DELFS_ASSERT(cdt.valid());

  std::vector<CPoint2> holes;
  for (const Point3& hole : face.holes) holes.push_back(to_cgal(project(frame, hole)));
  return cdt.inside_triangles(holes);
}

}  // namespace delfs
