// SPDX-License-Identifier: GPL-3.0-or-later
// Validation of a 3D PLC (docs/ALGORITHMS.md §1): features may meet only in shared
// lower-dimensional features. Record-level checks come first, then each face on its own
// (planar, not degenerate, not crossing itself, hole points inside), then pairs of
// features, found as candidates by bounding-box intersection and decided by exact
// predicates. A face is represented by the triangles of `triangulate_face`, which cover
// exactly its region and have exactly its points as corners; that is what lets pairwise
// tests reason about shared corners combinatorially.
//
// Faces planar only up to rounding (docs/ALGORITHMS.md §7; docs/formats.md, "Faces that are planar
// up to rounding"): with a positive planarity tolerance, each face has a plane
// (`face_plane`) and a band of half-width tolerance x size around it. The questions
// "is this point in that face", "does this segment meet it", "do these two faces overlap"
// are then asked of the planar model: a point in a face's band counts as lying in its
// plane, and the question is decided by exact 2D predicates on the points projected in
// the face's frame. Features not in the band are tested in 3D with exact predicates on
// the stored coordinates, as for exactly planar input.
#include <CGAL/Intersections_2/Segment_2_Triangle_2.h>
#include <CGAL/Intersections_2/Triangle_2_Triangle_2.h>
#include <CGAL/Intersections_3/Segment_3_Triangle_3.h>
#include <CGAL/Intersections_3/Triangle_3_Triangle_3.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "core/assert.h"
#include "core/face_cdt.h"
#include "core/face_geometry.h"
#include "core/predicates.h"
#include "core/validate_common.h"
#include "delfs/validate.h"

namespace delfs {

namespace {

using namespace validate_detail;  // NOLINT: the private helpers of this translation unit

/// A hole point farther than this from its face's plane, relative to the face's size, is
/// not in the face. Hole points are decimal input, so exact coplanarity cannot be asked.
constexpr double kHolePlaneTolerance = 1e-9;

std::string id_text(const Plc3& plc, std::uint32_t i) { return std::to_string(user_id(plc, i)); }

std::string face_text(const Plc3& plc, std::uint32_t f) {
  std::string out = "face " + id_text(plc, f);
  if (plc.faces[f].line > 0) out += " (line " + std::to_string(plc.faces[f].line) + ")";
  return out;
}

std::string id_list(const Plc3& plc, const std::vector<PointId>& ids) {
  constexpr std::size_t kShown = 8;
  std::string out;
  for (std::size_t i = 0; i < ids.size() && i < kShown; ++i) {
    if (i > 0) out += ", ";
    out += id_text(plc, ids[i].value);
  }
  if (ids.size() > kShown) out += ", ...";
  return out;
}

CPoint3 at3(const Plc3& plc, PointId id) { return to_cgal(plc.points[id.value]); }

// What a face's checks learn, reused by the later ones.
struct FaceData {
  std::array<PointId, 3> plane{};  ///< three non-collinear corners
  FacePlane model;                 ///< the face's plane (only with a positive tolerance)
  double band = 0;                 ///< tolerance x size: half-width of the plane's band
  FaceFrame frame;
  double size = 0;                 ///< diagonal of the bounding box of its points
  std::vector<SegmentId> segments; ///< sorted
};

// Distance of q from the plane through a, b, c, in floating point (for messages and the
// hole tolerance only).
double plane_distance(const Point3& a, const Point3& b, const Point3& c, const Point3& q) {
  const double ux = b.x - a.x, uy = b.y - a.y, uz = b.z - a.z;
  const double vx = c.x - a.x, vy = c.y - a.y, vz = c.z - a.z;
  const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
  const double norm = std::sqrt(nx * nx + ny * ny + nz * nz);
  return std::abs(nx * (q.x - a.x) + ny * (q.y - a.y) + nz * (q.z - a.z)) / norm;
}

CGAL::Bbox_3 inflated(const CGAL::Bbox_3& box, double by) {
  return CGAL::Bbox_3(box.xmin() - by, box.ymin() - by, box.zmin() - by, box.xmax() + by,
                      box.ymax() + by, box.zmax() + by);
}

double face_size(const Plc3& plc, const Face3& face) {
  CGAL::Bbox_3 box;
  for (PointId p : face.points) box += bbox_of(plc.points[p.value]);
  const double dx = box.xmax() - box.xmin(), dy = box.ymax() - box.ymin(),
               dz = box.zmax() - box.zmin();
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

class Validator3 {
 public:
  Validator3(const Plc3& plc, const ValidateOptions& options)
      : plc_(plc), tolerance_(options.planarity_tolerance > 0 ? options.planarity_tolerance : 0) {}

  std::optional<Error> run() {
    if (plc_.points.empty()) {
      return make_error(plc_, PlcError::kNoPoints, 0, {}, "the PLC has no points.");
    }
    for (auto check : {&Validator3::check_finite, &Validator3::check_indices}) {
      if (auto error = (this->*check)()) return error;
    }
    if (auto error = check_duplicate_points(plc_)) return error;
    for (auto check : {&Validator3::check_zero_length, &Validator3::check_too_few_corners,
                       &Validator3::check_planar, &Validator3::check_zero_area,
                       &Validator3::check_self_intersection, &Validator3::check_holes,
                       &Validator3::check_duplicate_faces}) {
      if (auto error = (this->*check)()) return error;
    }
    if (auto error = check_segments(plc_)) return error;
    triangulate_all();
    for (auto check : {&Validator3::check_points_in_faces,
                       &Validator3::check_segments_against_faces,
                       &Validator3::check_face_pairs}) {
      if (auto error = (this->*check)()) return error;
    }
    return std::nullopt;
  }

 private:
  struct Triangle {
    std::array<PointId, 3> corners;
    std::uint32_t face;
  };

  CPoint2 at2(std::uint32_t f, PointId id) const {
    return to_cgal(project(faces_[f].frame, plc_.points[id.value]));
  }
  bool face_has_point(std::uint32_t f, PointId p) const {
    const auto& points = plc_.faces[f].points;
    return std::binary_search(points.begin(), points.end(), p);
  }
  bool face_has_segment(std::uint32_t f, SegmentId s) const {
    const auto& segments = faces_[f].segments;
    return std::binary_search(segments.begin(), segments.end(), s);
  }
  Kernel::Triangle_3 triangle3(const Triangle& t) const {
    return {at3(plc_, t.corners[0]), at3(plc_, t.corners[1]), at3(plc_, t.corners[2])};
  }
  Kernel::Triangle_2 triangle2(std::uint32_t f, const Triangle& t) const {
    return {at2(f, t.corners[0]), at2(f, t.corners[1]), at2(f, t.corners[2])};
  }

  // Is point q in face f's plane, for the planar model? Exactly (on the plane of three of
  // its corners), or, with a positive tolerance, within the face's band.
  bool in_plane(std::uint32_t f, PointId q) const {
    const FaceData& data = faces_[f];
    if (tolerance_ > 0 && plane_distance(data.model, plc_.points[q.value]) <= data.band) return true;
    return CGAL::orientation(at3(plc_, data.plane[0]), at3(plc_, data.plane[1]),
                             at3(plc_, data.plane[2]), at3(plc_, q)) == CGAL::COPLANAR;
  }
  // q against triangle t, for `enters_at_corner` and the point test: exactly coplanar
  // with t, or (positive tolerance) in the band of t's face.
  bool in_plane_of(const Triangle& t, PointId q) const {
    if (tolerance_ > 0) return in_plane(t.face, q);
    const auto& c = t.corners;
    return CGAL::orientation(at3(plc_, c[0]), at3(plc_, c[1]), at3(plc_, c[2]), at3(plc_, q)) ==
           CGAL::COPLANAR;
  }

  std::optional<Error> check_finite() {
    for (std::uint32_t p = 0; p < plc_.points.size(); ++p) {
      const Point3& q = plc_.points[p];
      if (std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) continue;
      return make_error(plc_, PlcError::kNonFiniteCoordinate, line_at(plc_.point_lines, p),
                        {user_id(plc_, p)},
                        "point " + id_text(plc_, p) + " has a non-finite coordinate " +
                            point_text(q) + ".");
    }
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      const auto& holes = plc_.faces[f].holes;
      for (std::uint32_t h = 0; h < holes.size(); ++h) {
        if (std::isfinite(holes[h].x) && std::isfinite(holes[h].y) && std::isfinite(holes[h].z))
          continue;
        return make_error(plc_, PlcError::kNonFiniteCoordinate, plc_.faces[f].line,
                          {user_id(plc_, f), user_id(plc_, h)},
                          "hole " + id_text(plc_, h) + " of " + face_text(plc_, f) +
                              " has a non-finite coordinate " + point_text(holes[h]) + ".");
      }
    }
    return check_range();
  }

  // Every coordinate zero or of a magnitude the arithmetic carries (validate_common.h).
  std::optional<Error> check_range() {
    using validate_detail::coordinate_in_range;
    using validate_detail::out_of_range_text;
    for (std::uint32_t p = 0; p < plc_.points.size(); ++p) {
      const Point3& q = plc_.points[p];
      for (double v : {q.x, q.y, q.z}) {
        if (coordinate_in_range(v)) continue;
        return make_error(plc_, PlcError::kCoordinateOutOfRange, line_at(plc_.point_lines, p),
                          {user_id(plc_, p)},
                          "point " + id_text(plc_, p) + " " + point_text(q) + " has a" +
                              out_of_range_text(v));
      }
    }
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      const auto& holes = plc_.faces[f].holes;
      for (std::uint32_t h = 0; h < holes.size(); ++h) {
        for (double v : {holes[h].x, holes[h].y, holes[h].z}) {
          if (coordinate_in_range(v)) continue;
          return make_error(plc_, PlcError::kCoordinateOutOfRange, plc_.faces[f].line,
                            {user_id(plc_, f), user_id(plc_, h)},
                            "hole " + id_text(plc_, h) + " of " + face_text(plc_, f) + " " +
                                point_text(holes[h]) + " has a" + out_of_range_text(v));
        }
      }
    }
    return std::nullopt;
  }

  std::string range_text() const {
    return "(the points are numbered " + std::to_string(plc_.first_id) + " to " +
           id_text(plc_, static_cast<std::uint32_t>(plc_.points.size() - 1)) + ")";
  }

  std::optional<Error> check_indices() {
    const std::size_t n = plc_.points.size();
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      for (const Polygon3& polygon : plc_.faces[f].polygons) {
        for (PointId c : polygon.corners) {
          if (c.value < n) continue;
          return make_error(plc_, PlcError::kIndexOutOfRange,
                            polygon.line > 0 ? polygon.line : plc_.faces[f].line,
                            {user_id(plc_, f), user_id(plc_, c.value)},
                            face_text(plc_, f) + " refers to point " + id_text(plc_, c.value) +
                                ", which does not exist " + range_text() + ".");
        }
      }
    }
    for (std::uint32_t s = 0; s < plc_.segments.size(); ++s) {
      for (PointId end : {plc_.segments[s].a, plc_.segments[s].b}) {
        if (end.value < n) continue;
        return make_error(plc_, PlcError::kIndexOutOfRange, plc_.segments[s].line,
                          {user_id(plc_, s), user_id(plc_, end.value)},
                          "segment " + id_text(plc_, s) + " refers to point " +
                              id_text(plc_, end.value) + ", which does not exist " +
                              range_text() + ".");
      }
    }
    return std::nullopt;
  }

  std::optional<Error> check_zero_length() {
    for (std::uint32_t s = 0; s < plc_.segments.size(); ++s) {
      const Segment& seg = plc_.segments[s];
      if (seg.a != seg.b) continue;
      return make_error(plc_, PlcError::kZeroLengthSegment, seg.line,
                        {user_id(plc_, s), user_id(plc_, seg.a.value)},
                        "segment " + id_text(plc_, s) + " joins point " +
                            id_text(plc_, seg.a.value) + " to itself.");
    }
    return std::nullopt;
  }

  std::optional<Error> check_too_few_corners() {
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      const auto& polygons = plc_.faces[f].polygons;
      if (std::any_of(polygons.begin(), polygons.end(),
                      [](const Polygon3& p) { return p.corners.size() >= 3; }))
        continue;
      return make_error(plc_, PlcError::kFaceTooFewCorners, plc_.faces[f].line,
                        {user_id(plc_, f)},
                        face_text(plc_, f) + " has no polygon with three or more corners.");
    }
    return std::nullopt;
  }

  // Exactly coplanar, tested against three non-collinear corners, or (positive tolerance)
  // every point within tolerance x size of the face's plane. The message measures the
  // worst offender against the three corners (as with tolerance 0) and, with a positive
  // tolerance, the deviation from the face's plane that the tolerance was compared with.
  std::optional<Error> check_planar() {
    faces_.assign(plc_.faces.size(), FaceData{});
    has_plane_.assign(plc_.faces.size(), 0);
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      const Face3& face = plc_.faces[f];
      FaceData& data = faces_[f];
      data.size = face_size(plc_, face);
      if (!face_plane_corners(plc_, FaceId{f}, data.plane)) continue;  // collinear: next check
      has_plane_[f] = 1;
      if (tolerance_ > 0) {
        data.model = face_plane(plc_, FaceId{f});
        data.band = tolerance_ * data.model.size;
        if (data.model.exact || data.model.deviation <= tolerance_) continue;
      }
      const auto [a, b, c] = data.plane;
      const CPoint3 ca = at3(plc_, a), cb = at3(plc_, b), cc = at3(plc_, c);
      std::optional<PointId> worst;
      double worst_distance = -1;
      for (PointId p : face.points) {
        if (CGAL::orientation(ca, cb, cc, at3(plc_, p)) == CGAL::COPLANAR) continue;
        const double d = plane_distance(plc_.points[a.value], plc_.points[b.value],
                                        plc_.points[c.value], plc_.points[p.value]);
        if (d > worst_distance) {
          worst_distance = d;
          worst = p;
        }
      }
      if (!worst) continue;
      return make_error(plc_, PlcError::kFaceNotPlanar, face.line,
                        {user_id(plc_, f), user_id(plc_, worst->value), user_id(plc_, a.value),
                         user_id(plc_, b.value), user_id(plc_, c.value)},
                        face_text(plc_, f) + " is not planar: point " +
                            id_text(plc_, worst->value) + " is " +
                            rough_text(worst_distance / data.size) +
                            " (relative to the face's size) off the plane of points " +
                            id_text(plc_, a.value) + ", " + id_text(plc_, b.value) + ", " +
                            id_text(plc_, c.value) + tolerance_text(data) + ".");
    }
    return std::nullopt;
  }

  // What the planarity tolerance made of a face it refused, and the option to use.
  std::string tolerance_text(const FaceData& data) const {
    if (tolerance_ == 0) {
      return " (the planarity tolerance is 0, exact; --planarity-tolerance T accepts faces "
             "whose points are within T of their plane, relative to the face's size)";
    }
    return ", and point " + id_text(plc_, data.model.worst.value) + " is " +
           rough_text(data.model.deviation) +
           " off the face's best plane (Newell normal through its centroid), more than the "
           "planarity tolerance " + rough_text(tolerance_) +
           " (--planarity-tolerance T with a larger T accepts it)";
  }

  std::optional<Error> check_zero_area() {
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      for (const Polygon3& polygon : plc_.faces[f].polygons) {
        const auto& corners = polygon.corners;
        if (corners.size() < 3) continue;
        const CPoint3 a = at3(plc_, corners[0]);
        auto other = std::find_if(corners.begin(), corners.end(),
                                  [&](PointId c) { return c != corners[0]; });
        bool flat = true;
        if (other != corners.end()) {
          const CPoint3 b = at3(plc_, *other);
          flat = std::all_of(corners.begin(), corners.end(),
                             [&](PointId c) { return CGAL::collinear(a, b, at3(plc_, c)); });
        }
        if (!flat) continue;
        return make_error(plc_, PlcError::kFaceZeroArea,
                          polygon.line > 0 ? polygon.line : plc_.faces[f].line,
                          {user_id(plc_, f)},
                          face_text(plc_, f) + " has zero area: the corners " +
                              id_list(plc_, corners) + " of its polygon are collinear.");
      }
    }
    return std::nullopt;
  }

  // Within one face, in its frame (exact: the face is planar and the frame's projection
  // is not degenerate on its plane).
  std::optional<Error> check_self_intersection() {
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      const Face3& face = plc_.faces[f];
      FaceData& data = faces_[f];
      DELFS_ASSERT(has_plane_[f]);  // a face without a plane has a zero-area polygon
      data.frame = face_frame(plc_, FaceId{f});
      data.segments = face.segments;
      std::sort(data.segments.begin(), data.segments.end());

      for (const Polygon3& polygon : face.polygons) {
        if (polygon.corners.size() < 3) continue;
        std::vector<PointId> sorted = polygon.corners;
        std::sort(sorted.begin(), sorted.end());
        auto repeat = std::adjacent_find(sorted.begin(), sorted.end());
        if (repeat == sorted.end()) continue;
        return make_error(plc_, PlcError::kFaceSelfIntersecting,
                          polygon.line > 0 ? polygon.line : face.line,
                          {user_id(plc_, f), user_id(plc_, repeat->value)},
                          face_text(plc_, f) + " intersects itself: a polygon passes through point " +
                              id_text(plc_, repeat->value) + " twice.");
      }

      auto at = [&](PointId id) { return at2(f, id); };
      FirstPair overlap, cross;
      auto test = [&](std::uint32_t i, std::uint32_t j) {
        const std::uint32_t s = data.segments[i].value, t = data.segments[j].value;
        switch (segment_meeting(plc_.segments[s], plc_.segments[t], at)) {
          case Meeting::kOverlap: overlap.offer_unordered(s, t); break;
          case Meeting::kCross: cross.offer_unordered(s, t); break;
          case Meeting::kNone: break;
        }
      };
      const auto count = static_cast<std::uint32_t>(data.segments.size());
      constexpr std::uint32_t kAllPairsUpTo = 16;  // a bounded amount of work per face
      if (count <= kAllPairsUpTo) {
        for (std::uint32_t i = 0; i < count; ++i) {
          for (std::uint32_t j = i + 1; j < count; ++j) test(i, j);
        }
      } else {
        std::vector<Box2> boxes;
        boxes.reserve(count);
        for (std::uint32_t i = 0; i < count; ++i) {
          const Segment& seg = plc_.segments[data.segments[i].value];
          boxes.emplace_back(bbox_of(project(data.frame, plc_.points[seg.a.value])) +
                                 bbox_of(project(data.frame, plc_.points[seg.b.value])),
                             i);
        }
        box_self_pairs(boxes, test);
      }
      for (auto [pair, verb] : {std::make_pair(&overlap, "overlap"), std::make_pair(&cross, "cross")}) {
        if (!pair->found()) continue;
        const Segment& u = plc_.segments[pair->earlier()];
        const Segment& v = plc_.segments[pair->later()];
        return make_error(plc_, PlcError::kFaceSelfIntersecting, std::max(u.line, v.line),
                          {user_id(plc_, f), user_id(plc_, pair->earlier()),
                           user_id(plc_, pair->later())},
                          face_text(plc_, f) + " intersects itself: its segments " +
                              id_text(plc_, pair->earlier()) + " (points " +
                              id_text(plc_, u.a.value) + " and " + id_text(plc_, u.b.value) +
                              ") and " + id_text(plc_, pair->later()) + " (points " +
                              id_text(plc_, v.a.value) + " and " + id_text(plc_, v.b.value) +
                              ") " + verb + ".");
      }
    }
    return std::nullopt;
  }

  // TetGen's reading of a hole point: it removes the region of the plane (cut out by
  // the face's segments) that holds it. It must hold a region of the face, not the
  // unbounded one, and must not sit on a segment or point where no region is meant.
  std::optional<Error> check_holes() {
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      const Face3& face = plc_.faces[f];
      if (face.holes.empty()) continue;
      const FaceData& data = faces_[f];
      auto hole_error = [&](std::uint32_t h, const std::string& what) {
        return make_error(plc_, PlcError::kFaceHoleOutside, face.line,
                          {user_id(plc_, f), user_id(plc_, h)},
                          "hole " + id_text(plc_, h) + " of " + face_text(plc_, f) + " at " +
                              point_text(face.holes[h]) + " " + what + ".");
      };
      const auto [a, b, c] = data.plane;
      // A face planar only up to rounding measures its hole points against its own plane,
      // with the larger of the two tolerances.
      const bool model = tolerance_ > 0 && !data.model.exact;
      const double allowed = model ? std::max(kHolePlaneTolerance, tolerance_) : kHolePlaneTolerance;
      for (std::uint32_t h = 0; h < face.holes.size(); ++h) {
        const double off = model ? plane_distance(data.model, face.holes[h]) / data.size
                                 : plane_distance(plc_.points[a.value], plc_.points[b.value],
                                                  plc_.points[c.value], face.holes[h]) /
                                       data.size;
        if (off > allowed) {
          return hole_error(h, "is " + rough_text(off) +
                                   " (relative to the face's size) off the face's plane");
        }
      }
      std::vector<std::pair<PointId, PointId>> constraints;
      for (SegmentId s : face.segments) {
        constraints.emplace_back(plc_.segments[s.value].a, plc_.segments[s.value].b);
      }
      const FaceCdt cdt(plc_, data.frame, face.points, constraints);
      DELFS_ASSERT(cdt.valid());  // guaranteed by the self-intersection check
      std::vector<CPoint2> holes;
      for (std::uint32_t h = 0; h < face.holes.size(); ++h) {
        holes.push_back(to_cgal(project(data.frame, face.holes[h])));
        const FaceCdt::Location where = cdt.locate(holes.back());
        if (where.place == FaceCdt::Place::kOnVertex) {
          return hole_error(h, "lies on one of the face's points, so it marks no region");
        }
        if (where.place == FaceCdt::Place::kOnConstraint) {
          return hole_error(h, "lies on one of the face's segments, so it marks no region");
        }
        if (where.region == FaceCdt::kUnbounded) return hole_error(h, "is outside the face");
      }
      if (cdt.inside_triangles(holes).empty()) {
        return make_error(plc_, PlcError::kFaceZeroArea, face.line, {user_id(plc_, f)},
                          face_text(plc_, f) +
                              " has zero area: its hole points remove all of it.");
      }
    }
    return std::nullopt;
  }

  std::optional<Error> check_duplicate_faces() {
    std::vector<std::uint32_t> order(plc_.faces.size());
    for (std::uint32_t f = 0; f < order.size(); ++f) order[f] = f;
    auto points = [&](std::uint32_t f) -> const std::vector<PointId>& {
      return plc_.faces[f].points;
    };
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
      return points(x) != points(y) ? points(x) < points(y) : x < y;
    });
    FirstPair first;
    for (std::size_t i = 1, run = 0; i < order.size(); ++i) {
      if (points(order[i]) == points(order[run])) {
        first.offer(order[i], order[run]);
      } else {
        run = i;
      }
    }
    if (!first.found()) return std::nullopt;
    const std::uint32_t f = first.earlier(), g = first.later();
    return make_error(plc_, PlcError::kDuplicateFace,
                      std::max(plc_.faces[f].line, plc_.faces[g].line),
                      {user_id(plc_, f), user_id(plc_, g)},
                      "faces " + id_text(plc_, f) + " and " + id_text(plc_, g) +
                          " have the same points (" + id_list(plc_, points(f)) + ").");
  }

  void triangulate_all() {
    for (std::uint32_t f = 0; f < plc_.faces.size(); ++f) {
      for (const auto& corners : triangulate_face(plc_, FaceId{f})) {
        triangles_.push_back(Triangle{corners, f});
      }
    }
    triangle_boxes_.reserve(triangles_.size());
    for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
      const auto& c = triangles_[t].corners;
      CGAL::Bbox_3 box = bbox_of(plc_.points[c[0].value]) + bbox_of(plc_.points[c[1].value]) +
                         bbox_of(plc_.points[c[2].value]);
      // With a tolerance, features in the face's band must become candidates too.
      if (tolerance_ > 0) box = inflated(box, faces_[triangles_[t].face].band);
      triangle_boxes_.emplace_back(box, t);
    }
  }

  // q (coplanar with t or not) against triangle t of face f at its corner p: true when
  // segment pq has points of t other than p, i.e. q is in t's plane and in the closed
  // angle of t at p.
  bool enters_at_corner(const Triangle& t, PointId p, PointId q) const {
    const auto& c = t.corners;
    if (!in_plane_of(t, q)) return false;
    const int i = c[0] == p ? 0 : c[1] == p ? 1 : 2;
    const CPoint2 cp = at2(t.face, p), cu = at2(t.face, c[(i + 1) % 3]),
                  cv = at2(t.face, c[(i + 2) % 3]), cq = at2(t.face, q);
    // t is counter-clockwise in its face's frame, so its angle at p runs from pu to pv.
    return CGAL::orientation(cp, cu, cq) != CGAL::RIGHT_TURN &&
           CGAL::orientation(cp, cv, cq) != CGAL::LEFT_TURN;
  }

  // A point lying in the closed region of a face it is not part of.
  std::optional<Error> check_points_in_faces() {
    std::vector<Box3> point_boxes;
    point_boxes.reserve(plc_.points.size());
    for (std::uint32_t p = 0; p < plc_.points.size(); ++p) {
      point_boxes.push_back(point_box(plc_.points[p], p));
    }
    FirstPair first;  // (face, point)
    box_pairs(point_boxes, triangle_boxes_, [&](std::uint32_t p, std::uint32_t i) {
      const Triangle& t = triangles_[i];
      if (face_has_point(t.face, PointId{p})) return;
      const auto& c = t.corners;
      if (!in_plane_of(t, PointId{p})) return;
      const CPoint2 q = at2(t.face, PointId{p});
      for (int k = 0; k < 3; ++k) {
        if (CGAL::orientation(at2(t.face, c[k]), at2(t.face, c[(k + 1) % 3]), q) ==
            CGAL::RIGHT_TURN)
          return;
      }
      first.offer(t.face, p);
    });
    if (!first.found()) return std::nullopt;
    const std::uint32_t f = first.later(), p = first.earlier();
    return make_error(plc_, PlcError::kPointInFace,
                      std::max(plc_.faces[f].line, line_at(plc_.point_lines, p)),
                      {user_id(plc_, p), user_id(plc_, f)},
                      "point " + id_text(plc_, p) + " lies in " + face_text(plc_, f) +
                          " but is not one of its points.");
  }

  // A segment that is not one of a face's segments may touch the face only at the
  // face's points that are its ends. Triangles of the face that have no end of the
  // segment as a corner do not contain those ends at all, so any contact with them is
  // wrong; at a shared corner the segment must leave the triangle's angle.
  std::optional<Error> check_segments_against_faces() {
    std::vector<Box3> segment_boxes;
    segment_boxes.reserve(plc_.segments.size());
    for (std::uint32_t s = 0; s < plc_.segments.size(); ++s) {
      segment_boxes.emplace_back(bbox_of(plc_.points[plc_.segments[s].a.value]) +
                                     bbox_of(plc_.points[plc_.segments[s].b.value]),
                                 s);
    }
    FirstPair first;  // (face, segment)
    box_pairs(segment_boxes, triangle_boxes_, [&](std::uint32_t s, std::uint32_t i) {
      const Triangle& t = triangles_[i];
      if (face_has_segment(t.face, SegmentId{s})) return;
      const Segment& seg = plc_.segments[s];
      const auto& c = t.corners;
      const bool has_a = std::find(c.begin(), c.end(), seg.a) != c.end();
      const bool has_b = std::find(c.begin(), c.end(), seg.b) != c.end();
      bool bad = false;
      if (has_a && has_b) {
        bad = true;  // an edge of the face's triangulation, inside the face
      } else if (has_a || has_b) {
        bad = has_a ? enters_at_corner(t, seg.a, seg.b) : enters_at_corner(t, seg.b, seg.a);
      } else if (tolerance_ > 0 && in_plane(t.face, seg.a) && in_plane(t.face, seg.b)) {
        // In the face's plane (planar model): decided in its frame.
        bad = CGAL::do_intersect(Kernel::Segment_2(at2(t.face, seg.a), at2(t.face, seg.b)),
                                 triangle2(t.face, t));
      } else {
        bad = CGAL::do_intersect(Kernel::Segment_3(at3(plc_, seg.a), at3(plc_, seg.b)),
                                 triangle3(t));
      }
      if (bad) first.offer(t.face, s);
    });
    if (!first.found()) return std::nullopt;
    const std::uint32_t f = first.later(), s = first.earlier();
    const Segment& seg = plc_.segments[s];
    return make_error(plc_, PlcError::kSegmentCrossesFace,
                      std::max(plc_.faces[f].line, seg.line),
                      {user_id(plc_, s), user_id(plc_, f)},
                      "segment " + id_text(plc_, s) + ", which joins points " +
                          id_text(plc_, seg.a.value) + " and " + id_text(plc_, seg.b.value) +
                          ", meets " + face_text(plc_, f) +
                          " but is not one of its segments.");
  }

  // With a positive tolerance: are t and u, of different faces, both in the plane of the
  // other's face (each corner in the other face's band)? Then they are one plane in the
  // planar model, and their clash is decided in t's face's frame.
  bool near_coplanar(const Triangle& t, const Triangle& u) const {
    if (tolerance_ == 0) return false;
    for (PointId p : u.corners) {
      if (!in_plane(t.face, p)) return false;
    }
    for (PointId p : t.corners) {
      if (!in_plane(u.face, p)) return false;
    }
    return true;
  }

  // In the frame of face f: is q in the closed angle at p of triangle (p, a, b)?
  bool in_angle_2d(std::uint32_t f, PointId p, PointId a, PointId b, PointId q) const {
    const CPoint2 cp = at2(f, p), cq = at2(f, q);
    CPoint2 ca = at2(f, a), cb = at2(f, b);
    if (CGAL::orientation(cp, ca, cb) == CGAL::RIGHT_TURN) std::swap(ca, cb);
    return CGAL::orientation(cp, ca, cq) != CGAL::RIGHT_TURN &&
           CGAL::orientation(cp, cb, cq) != CGAL::LEFT_TURN;
  }

  // The clash test of `triangles_clash` for two triangles in one plane (planar model), in
  // the frame of t's face, with the same case analysis on shared corners. `others(x)` are
  // x's corners that are not shared.
  template <class Others>
  bool triangles_clash_2d(const Triangle& t, const Triangle& u, const std::array<PointId, 3>& shared,
                          int count, Others others) const {
    const std::uint32_t f = t.face;
    auto segment = [&](PointId a, PointId b) { return Kernel::Segment_2(at2(f, a), at2(f, b)); };
    switch (count) {
      case 0: return CGAL::do_intersect(triangle2(f, t), triangle2(f, u));
      case 1: {
        const PointId p = shared[0];
        const auto to = others(t), uo = others(u);
        return in_angle_2d(f, p, uo[0], uo[1], to[0]) || in_angle_2d(f, p, uo[0], uo[1], to[1]) ||
               in_angle_2d(f, p, to[0], to[1], uo[0]) || in_angle_2d(f, p, to[0], to[1], uo[1]) ||
               CGAL::do_intersect(segment(to[0], to[1]), triangle2(f, u)) ||
               CGAL::do_intersect(segment(uo[0], uo[1]), triangle2(f, t));
      }
      case 2: {
        // Sharing a segment of both faces (checked by the caller): opposite sides of it.
        const PointId p = shared[0], q = shared[1];
        const CGAL::Orientation side_r = CGAL::orientation(at2(f, p), at2(f, q), at2(f, others(t)[0]));
        const CGAL::Orientation side_w = CGAL::orientation(at2(f, p), at2(f, q), at2(f, others(u)[0]));
        return side_r == CGAL::COLLINEAR || side_r == side_w;
      }
      default: return true;
    }
  }

  // A triangle degenerate in face f's frame (a projection to a segment): the 2D test does
  // not apply to it.
  bool flat_in_frame(std::uint32_t f, const Triangle& x) const {
    return CGAL::orientation(at2(f, x.corners[0]), at2(f, x.corners[1]), at2(f, x.corners[2])) ==
           CGAL::COLLINEAR;
  }

  // Two triangles of different faces may share corners (shared points of the faces) and
  // an edge (a shared segment), nothing else.
  bool triangles_clash(const Triangle& t, const Triangle& u) const {
    std::array<PointId, 3> shared{};
    int count = 0;
    for (PointId p : t.corners) {
      if (std::find(u.corners.begin(), u.corners.end(), p) != u.corners.end()) shared[count++] = p;
    }
    auto other_corners = [&](const Triangle& x) {
      std::vector<PointId> out;
      for (PointId p : x.corners) {
        if (std::find(shared.begin(), shared.begin() + count, p) == shared.begin() + count)
          out.push_back(p);
      }
      return out;
    };
    if (count == 2) {
      const auto it = edges_.find(edge_key(shared[0], shared[1]));
      if (it == edges_.end() || !face_has_segment(t.face, SegmentId{it->second}) ||
          !face_has_segment(u.face, SegmentId{it->second}))
        return true;  // they meet along pq, which is not a segment of both
    }
    if (count < 3 && near_coplanar(t, u) && !flat_in_frame(t.face, t) && !flat_in_frame(t.face, u)) {
      return triangles_clash_2d(t, u, shared, count, other_corners);
    }
    switch (count) {
      case 0: return CGAL::do_intersect(triangle3(t), triangle3(u));
      case 1: {
        // Their intersection is convex and holds p; if it holds more, one of its other
        // points is on an edge of t or u, so some edge reaches into the other triangle.
        const PointId p = shared[0];
        const auto to = other_corners(t), uo = other_corners(u);
        return enters_at_corner(u, p, to[0]) || enters_at_corner(u, p, to[1]) ||
               enters_at_corner(t, p, uo[0]) || enters_at_corner(t, p, uo[1]) ||
               CGAL::do_intersect(Kernel::Segment_3(at3(plc_, to[0]), at3(plc_, to[1])),
                                  triangle3(u)) ||
               CGAL::do_intersect(Kernel::Segment_3(at3(plc_, uo[0]), at3(plc_, uo[1])),
                                  triangle3(t));
      }
      case 2: {
        const PointId p = shared[0], q = shared[1];
        const auto it = edges_.find(edge_key(p, q));
        if (it == edges_.end() || !face_has_segment(t.face, SegmentId{it->second}) ||
            !face_has_segment(u.face, SegmentId{it->second}))
          return true;  // they meet along pq, which is not a segment of both
        const PointId r = other_corners(t)[0], w = other_corners(u)[0];
        // In different planes they meet exactly in pq; in one plane they must lie on
        // opposite sides of it.
        const CPoint3 cp = at3(plc_, p), cq = at3(plc_, q), cr = at3(plc_, r), cw = at3(plc_, w);
        return CGAL::orientation(cp, cq, cr, cw) == CGAL::COPLANAR &&
               CGAL::coplanar_orientation(cp, cq, cr, cw) == CGAL::POSITIVE;
      }
      default: return true;  // the same triangle in two faces
    }
  }

  static std::uint64_t edge_key(PointId a, PointId b) {
    return (static_cast<std::uint64_t>(std::max(a.value, b.value)) << 32) |
           std::min(a.value, b.value);
  }

  std::optional<Error> check_face_pairs() {
    edges_.reserve(plc_.segments.size());
    for (std::uint32_t s = 0; s < plc_.segments.size(); ++s) {
      edges_.emplace(edge_key(plc_.segments[s].a, plc_.segments[s].b), s);
    }
    FirstPair first;
    box_self_pairs(triangle_boxes_, [&](std::uint32_t i, std::uint32_t j) {
      const Triangle& t = triangles_[i];
      const Triangle& u = triangles_[j];
      if (t.face == u.face) return;
      if (triangles_clash(t, u)) first.offer_unordered(t.face, u.face);
    });
    if (!first.found()) return std::nullopt;
    const std::uint32_t f = first.earlier(), g = first.later();
    return make_error(plc_, PlcError::kFacesIntersect,
                      std::max(plc_.faces[f].line, plc_.faces[g].line),
                      {user_id(plc_, f), user_id(plc_, g)},
                      face_text(plc_, f) + " and " + face_text(plc_, g) +
                          " intersect other than along shared segments and points.");
  }

  const Plc3& plc_;
  const double tolerance_;  ///< planarity tolerance, relative; 0 for exact
  std::vector<FaceData> faces_;
  std::vector<char> has_plane_;
  std::vector<Triangle> triangles_;
  std::vector<Box3> triangle_boxes_;
  std::unordered_map<std::uint64_t, std::uint32_t> edges_;
};

}  // namespace

std::optional<Error> validate(const Plc3& plc, const ValidateOptions& options) {
  return Validator3(plc, options).run();
}

Planarity planarity(const Plc3& plc) {
  Planarity out;
  for (std::uint32_t f = 0; f < plc.faces.size(); ++f) {
    const FacePlane plane = face_plane(plc, FaceId{f});
    if (!plane.has_plane || plane.exact) continue;
    ++out.faces_off_plane;
    if (out.face < 0 || plane.deviation > out.worst_deviation) {
      out.worst_deviation = plane.deviation;
      out.face = user_id(plc, f);
      out.point = user_id(plc, plane.worst.value);
    }
  }
  return out;
}

}  // namespace delfs
