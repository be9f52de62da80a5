// SPDX-License-Identifier: GPL-3.0-or-later
// Merging adjacent coplanar faces (for OFF and STL input, where a flat part of the model
// arrives cut into triangles whose edges would otherwise be input segments and shrink
// the local feature size for no reason of the model's own).
//
// Two faces are merged across a shared segment when they lie in one plane and on
// opposite sides of that segment (on the same side they overlap, which validation must
// still see). "In one plane" is the planar model of validation (docs/ALGORITHMS.md §7):
// exactly, with planarity tolerance 0; otherwise each face's points within tolerance x
// size of the other's plane (`face_plane`), and a group is merged only when the merged
// face is itself within the tolerance of its plane, so that a chain of faces each nearly
// coplanar with the next cannot bend into a merged face that validation would refuse.
// The merged face is described the way TetGen describes a facet: its boundary loops, the
// segments inside it that other features still need (as 2-corner polygons), the points
// inside it that no longer lie on any of its segments (as 1-corner polygons), and a hole
// point in each bounded region of the plane that its segments cut out but that none of
// the merged faces covered. Last, the points that the merge left bounding nothing are
// dropped, with a warning, and the points after them renumbered: those inside a merged face
// that no feature uses any more (no segment ends at them, no other face has them), and
// those on a straight stretch of a merged face's boundary that end just the two collinear
// segments there, which become one. They were corners of the surface's triangles, and as
// input points they would set lfs a triangle's size apart on a flat part of the model.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/face_cdt.h"
#include "core/face_geometry.h"
#include "core/predicates.h"
#include "core/validate_common.h"
#include "delfs/validate.h"

namespace delfs {

namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // The smaller id becomes the root, so a group is named by its first face.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (b < a) std::swap(a, b);
    parent_[b] = a;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

CPoint2 projected(const Plc3& plc, const FaceFrame& frame, PointId id) {
  return to_cgal(project(frame, plc.points[id.value]));
}

// Orientation of a simple polygon in a frame, exactly: the turn at its lexicographically
// smallest corner. COLLINEAR for degenerate polygons.
CGAL::Orientation polygon_turn(const Plc3& plc, const FaceFrame& frame,
                               const std::vector<PointId>& corners) {
  const std::size_t k = corners.size();
  std::size_t low = 0;
  for (std::size_t i = 1; i < k; ++i) {
    if (CGAL::compare_xy(projected(plc, frame, corners[i]), projected(plc, frame, corners[low])) ==
        CGAL::SMALLER)
      low = i;
  }
  return CGAL::orientation(projected(plc, frame, corners[(low + k - 1) % k]),
                           projected(plc, frame, corners[low]),
                           projected(plc, frame, corners[(low + 1) % k]));
}

// +1 when the polygon lies to the left of p -> q near that edge, -1 to the right, 0 when
// pq is not one of its edges or it is degenerate.
int side_of_edge(const Plc3& plc, const FaceFrame& frame, const std::vector<PointId>& corners,
                 PointId p, PointId q) {
  const std::size_t k = corners.size();
  const CGAL::Orientation orientation = polygon_turn(plc, frame, corners);
  const int turn = orientation == CGAL::LEFT_TURN ? 1 : orientation == CGAL::RIGHT_TURN ? -1 : 0;
  for (std::size_t i = 0; i < k; ++i) {
    const PointId a = corners[i], b = corners[(i + 1) % k];
    if (a == p && b == q) return turn;
    if (a == q && b == p) return -turn;
  }
  return 0;
}

// A face that may take part in merging: one simple-looking polygon with finite, in-range,
// distinct corners, exactly planar, no hole points.
struct Candidate {
  bool ok = false;
  std::array<PointId, 3> plane{};
  FacePlane model;  ///< with a positive tolerance only
  FaceFrame frame;
};

Candidate make_candidate(const Plc3& plc, FaceId f, double tolerance) {
  Candidate out;
  const Face3& face = plc.faces[f.value];
  if (face.polygons.size() != 1 || !face.holes.empty()) return out;
  const auto& corners = face.polygons[0].corners;
  if (corners.size() < 3) return out;
  for (PointId c : corners) {
    if (c.value >= plc.points.size()) return out;
    const Point3& p = plc.points[c.value];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return out;
  }
  std::vector<PointId> sorted = corners;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return out;
  if (!face_plane_corners(plc, f, out.plane)) return out;
  const CPoint3 a = to_cgal(plc.points[out.plane[0].value]);
  const CPoint3 b = to_cgal(plc.points[out.plane[1].value]);
  const CPoint3 c = to_cgal(plc.points[out.plane[2].value]);
  if (tolerance > 0) {
    out.model = face_plane(plc, f);
    if (!out.model.exact && !(out.model.deviation <= tolerance)) return out;
  } else {
    for (PointId p : corners) {
      if (CGAL::orientation(a, b, c, to_cgal(plc.points[p.value])) != CGAL::COPLANAR) return out;
    }
  }
  out.frame = face_frame(plc, f);
  out.ok = polygon_turn(plc, out.frame, corners) != CGAL::COLLINEAR;
  return out;
}

// With a positive tolerance: every corner within `band` of f's plane.
bool near_plane_of(const Plc3& plc, const Candidate& f, const std::vector<PointId>& corners,
                   double band) {
  return std::all_of(corners.begin(), corners.end(), [&](PointId p) {
    return plane_distance(f.model, plc.points[p.value]) <= band;
  });
}

bool coplanar_with(const Plc3& plc, const Candidate& f, const std::vector<PointId>& corners) {
  const CPoint3 a = to_cgal(plc.points[f.plane[0].value]);
  const CPoint3 b = to_cgal(plc.points[f.plane[1].value]);
  const CPoint3 c = to_cgal(plc.points[f.plane[2].value]);
  return std::all_of(corners.begin(), corners.end(), [&](PointId p) {
    return CGAL::orientation(a, b, c, to_cgal(plc.points[p.value])) == CGAL::COPLANAR;
  });
}

std::pair<PointId, PointId> ordered(PointId a, PointId b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

// Splits an edge set in which every point has even degree into loops that pass through
// each point at most once: walk from the smallest unused edge, always taking the
// smallest unused edge on; when the walk comes back to a point already on it, the part
// since then is a loop. Edges left on open walks (odd degrees, only in broken input)
// come back in `leftover`.
std::vector<std::vector<PointId>> simple_loops(const std::vector<std::pair<PointId, PointId>>& edges,
                                               std::vector<std::pair<PointId, PointId>>& leftover) {
  std::vector<std::pair<PointId, PointId>> directed;  // both directions, sorted: adjacency
  for (const auto& [a, b] : edges) {
    directed.emplace_back(a, b);
    directed.emplace_back(b, a);
  }
  std::sort(directed.begin(), directed.end());
  std::vector<char> used(edges.size(), 0);
  std::vector<std::pair<PointId, PointId>> sorted_edges = edges;
  std::sort(sorted_edges.begin(), sorted_edges.end());
  auto edge_index = [&](PointId a, PointId b) {
    const auto key = ordered(a, b);
    return static_cast<std::size_t>(
        std::lower_bound(sorted_edges.begin(), sorted_edges.end(), key) - sorted_edges.begin());
  };
  auto next_unused = [&](PointId from) -> std::optional<PointId> {
    auto it = std::lower_bound(directed.begin(), directed.end(), std::make_pair(from, PointId{0}));
    for (; it != directed.end() && it->first == from; ++it) {
      if (!used[edge_index(from, it->second)]) return it->second;
    }
    return std::nullopt;
  };

  std::vector<std::vector<PointId>> loops;
  for (std::size_t e = 0; e < sorted_edges.size(); ++e) {
    if (used[e]) continue;
    used[e] = 1;
    std::vector<PointId> path{sorted_edges[e].first, sorted_edges[e].second};
    while (path.size() > 1) {
      const std::optional<PointId> w = next_unused(path.back());
      if (!w) {
        for (std::size_t i = 0; i + 1 < path.size(); ++i) leftover.emplace_back(path[i], path[i + 1]);
        break;
      }
      used[edge_index(path.back(), *w)] = 1;
      auto seen = std::find(path.begin(), path.end(), *w);
      if (seen == path.end()) {
        path.push_back(*w);
        continue;
      }
      loops.emplace_back(seen, path.end());
      path.erase(seen + 1, path.end());
    }
  }
  return loops;
}

// A point strictly inside the bounded region `region` of the CDT, in 3D on the face's
// plane up to rounding: the centroid of the region's largest triangle (checked exactly,
// after projection, to be strictly inside that triangle).
std::optional<Point3> point_in_region(const Plc3& plc, const FaceCdt& cdt, int region) {
  std::vector<std::pair<double, FaceCdt::FaceHandle>> triangles;
  for (auto f = cdt.cdt().finite_faces_begin(); f != cdt.cdt().finite_faces_end(); ++f) {
    if (f->info().region != region) continue;
    const CPoint2& a = f->vertex(0)->point();
    const CPoint2& b = f->vertex(1)->point();
    const CPoint2& c = f->vertex(2)->point();
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    triangles.emplace_back(-area, f);
  }
  std::stable_sort(triangles.begin(), triangles.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [area, f] : triangles) {
    Point3 centroid;
    for (int i = 0; i < 3; ++i) {
      const Point3& p = plc.points[f->vertex(i)->info().value];
      centroid.x += p.x / 3;
      centroid.y += p.y / 3;
      centroid.z += p.z / 3;
    }
    const CPoint2 q = to_cgal(project(cdt.frame(), centroid));
    bool inside = true;
    for (int i = 0; i < 3; ++i) {
      inside = inside && CGAL::orientation(f->vertex(i)->point(), f->vertex((i + 1) % 3)->point(),
                                           q) == CGAL::LEFT_TURN;
    }
    if (inside) return centroid;
  }
  return std::nullopt;
}

struct GroupResult {
  bool ok = false;
  Face3 face;
  std::vector<std::uint32_t> dropped_segments;
};

// Builds the merged face of `members` (sorted, at least two).
GroupResult merge_group(const Plc3& plc, const std::vector<std::uint32_t>& members,
                        const std::vector<std::vector<std::uint32_t>>& faces_of_segment,
                        const std::vector<char>& union_edge, const std::vector<std::uint32_t>& group_of,
                        const FaceFrame& frame) {
  GroupResult out;
  const std::uint32_t group = group_of[members.front()];
  std::vector<std::pair<PointId, PointId>> boundary, inner;
  std::vector<PointId> points;
  std::vector<std::uint32_t> seen_segments;
  for (std::uint32_t f : members) {
    for (SegmentId s : plc.faces[f].segments) seen_segments.push_back(s.value);
    for (PointId p : plc.faces[f].points) points.push_back(p);
  }
  std::sort(seen_segments.begin(), seen_segments.end());
  seen_segments.erase(std::unique(seen_segments.begin(), seen_segments.end()), seen_segments.end());
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());

  for (std::uint32_t s : seen_segments) {
    const auto& users = faces_of_segment[s];
    const auto inside = static_cast<std::size_t>(std::count_if(
        users.begin(), users.end(), [&](std::uint32_t f) { return group_of[f] == group; }));
    const Segment& seg = plc.segments[s];
    if (inside == 1) {
      boundary.push_back(ordered(seg.a, seg.b));
    } else if (inside == 2 && union_edge[s]) {
      if (users.size() == 2) {
        out.dropped_segments.push_back(s);
      } else {
        inner.push_back(ordered(seg.a, seg.b));  // another face still meets the merged one here
      }
    } else {
      inner.push_back(ordered(seg.a, seg.b));
    }
  }

  std::vector<std::pair<PointId, PointId>> leftover;
  std::vector<std::vector<PointId>> loops = simple_loops(boundary, leftover);
  inner.insert(inner.end(), leftover.begin(), leftover.end());
  std::sort(inner.begin(), inner.end());

  // Orient each loop as the face that owns its first edge runs along it, so that a
  // consistently oriented surface stays consistently oriented.
  for (auto& loop : loops) {
    const PointId a = loop[0], b = loop[1];
    for (std::uint32_t f : members) {
      const auto& corners = plc.faces[f].polygons[0].corners;
      const std::size_t k = corners.size();
      bool forward = false, backward = false;
      for (std::size_t i = 0; i < k; ++i) {
        forward = forward || (corners[i] == a && corners[(i + 1) % k] == b);
        backward = backward || (corners[i] == b && corners[(i + 1) % k] == a);
      }
      if (backward) std::reverse(loop.begin() + 1, loop.end());
      if (forward || backward) break;
    }
  }

  std::vector<std::pair<PointId, PointId>> constraints = inner;
  std::vector<PointId> on_segments;
  for (const auto& loop : loops) {
    for (std::size_t i = 0; i < loop.size(); ++i) {
      constraints.emplace_back(loop[i], loop[(i + 1) % loop.size()]);
      on_segments.push_back(loop[i]);
    }
  }
  for (const auto& [a, b] : inner) {
    on_segments.push_back(a);
    on_segments.push_back(b);
  }
  std::sort(on_segments.begin(), on_segments.end());

  const FaceCdt cdt(plc, frame, points, constraints);
  if (!cdt.valid() || cdt.region_count() == 0) return out;

  // Which regions the merged faces cover: every covered region is bounded by kept
  // segments, and next to each of them lies the face that had it as an edge.
  std::vector<char> covered(static_cast<std::size_t>(cdt.region_count()), 0);
  for (std::uint32_t f : members) {
    const auto& corners = plc.faces[f].polygons[0].corners;
    const std::size_t k = corners.size();
    for (std::size_t i = 0; i < k; ++i) {
      const PointId p = corners[i], q = corners[(i + 1) % k];
      const auto vp = cdt.vertex(p), vq = cdt.vertex(q);
      FaceCdt::FaceHandle fh;
      int index = 0;
      if (!cdt.cdt().is_edge(vp, vq, fh, index)) continue;
      const int side = side_of_edge(plc, frame, corners, p, q);
      for (FaceCdt::FaceHandle g : {fh, fh->neighbor(index)}) {
        if (cdt.cdt().is_infinite(g)) continue;
        const int opposite = g == fh ? index : g->index(fh);
        const CGAL::Orientation turn =
            CGAL::orientation(vp->point(), vq->point(), g->vertex(opposite)->point());
        if ((turn == CGAL::LEFT_TURN ? 1 : -1) == side) {
          covered[static_cast<std::size_t>(g->info().region)] = 1;
        }
      }
    }
  }

  Face3& merged = out.face;
  const Face3& first = plc.faces[members.front()];
  merged.marker = first.marker;
  merged.line = first.line;
  const std::size_t line = first.polygons[0].line;
  for (auto& loop : loops) merged.polygons.push_back(Polygon3{std::move(loop), line});
  for (const auto& [a, b] : inner) merged.polygons.push_back(Polygon3{{a, b}, line});
  for (PointId p : points) {
    if (!std::binary_search(on_segments.begin(), on_segments.end(), p)) {
      merged.polygons.push_back(Polygon3{{p}, line});
    }
  }
  for (int region = 1; region < cdt.region_count(); ++region) {
    if (covered[static_cast<std::size_t>(region)]) continue;
    const std::optional<Point3> hole = point_in_region(plc, cdt, region);
    if (!hole) return out;
    merged.holes.push_back(*hole);
  }
  std::sort(out.dropped_segments.begin(), out.dropped_segments.end());
  out.ok = true;
  return out;
}

// Would validation, with this tolerance, find the merged face planar?
bool within_tolerance(const Plc3& plc, const Face3& merged, double tolerance) {
  Face3 face;
  face.polygons = merged.polygons;
  for (const Polygon3& polygon : face.polygons) {
    face.points.insert(face.points.end(), polygon.corners.begin(), polygon.corners.end());
  }
  std::sort(face.points.begin(), face.points.end());
  face.points.erase(std::unique(face.points.begin(), face.points.end()), face.points.end());
  const FacePlane plane = face_plane(plc, face);
  return plane.exact || plane.deviation <= tolerance;
}

// The points that the merge left strictly inside a merged face, on none of its segments
// (its 1-corner polygons), that no other feature uses: no segment ends at them and no other
// face has them. They were corners of the triangles the merge removed, artefacts of how
// the surface was triangulated rather than features of the part, and as input points they
// would set lfs (two of them, or one and a segment, a triangle's size apart). Sorted;
// empty when some id is out of range (broken input keeps its ids for validation to name).
std::vector<std::uint32_t> points_inside_merged_faces(const Plc3& plc,
                                                      const std::vector<char>& is_merged) {
  const std::size_t n = plc.points.size();
  std::vector<char> used(n, 0);  // ends a segment, or lies on two faces or more
  std::vector<char> on_a_face(n, 0);
  for (const Segment& s : plc.segments) {
    if (s.a.value >= n || s.b.value >= n) return {};
    used[s.a.value] = 1;
    used[s.b.value] = 1;
  }
  for (const Face3& face : plc.faces) {
    for (PointId p : face.points) {
      if (p.value >= n) return {};
      if (on_a_face[p.value]) used[p.value] = 1;
      on_a_face[p.value] = 1;
    }
  }
  std::vector<std::uint32_t> inside;
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    if (!is_merged[f]) continue;
    for (const Polygon3& polygon : plc.faces[f].polygons) {
      if (polygon.corners.size() == 1 && !used[polygon.corners[0].value]) {
        inside.push_back(polygon.corners[0].value);
      }
    }
  }
  std::sort(inside.begin(), inside.end());
  return inside;
}

// At each point that the merge left on a straight stretch of a merged face's boundary,
// takes the point out of its polygons and joins its two segments into one. Such a point
// ends exactly two segments, a-p and p-c, with p strictly between a and c on one line
// (exact predicates), lies on a merged face, and every polygon that has it as a corner
// (four corners or more) runs a, p, c there, either way. It was a corner of the surface's
// triangles where they met a straight edge of the part (a T-vertex, or one of the points
// that cut an edge finely): it bounds nothing of the part, yet it splits the edge into
// segments a cut's length apart, and lfs would be that length. The joined PLC covers the
// same point set, so it describes the same part. A point with a third segment (a curved
// surface's triangles meeting the edge there) stays. Returns the points taken out, sorted;
// their segments are gone from plc.segments, the joined one in the place of the earlier of
// the two; the points themselves keep their ids until drop_points. Empty, changing nothing,
// when some id is out of range.
std::vector<std::uint32_t> join_at_straight_boundary_points(Plc3& plc,
                                                            const std::vector<char>& is_merged) {
  const std::size_t n = plc.points.size();
  for (const Segment& s : plc.segments) {
    if (s.a.value >= n || s.b.value >= n) return {};
  }
  for (const Face3& face : plc.faces) {
    for (const Polygon3& polygon : face.polygons) {
      for (PointId c : polygon.corners) {
        if (c.value >= n) return {};
      }
    }
  }
  std::vector<std::vector<std::uint32_t>> ends_of(n);  // the segments that end at a point
  std::vector<char> may_join(n, 1);  // 0: ends a degenerate segment, or a short polygon has it
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    const Segment& seg = plc.segments[s];
    if (seg.a == seg.b) {
      may_join[seg.a.value] = 0;
      continue;
    }
    ends_of[seg.a.value].push_back(s);
    ends_of[seg.b.value].push_back(s);
  }
  // Each polygon of three corners or more as a ring from which corners are unlinked, so
  // that a corner's neighbours are found again after its old neighbours were taken out.
  struct Ring {
    const std::vector<PointId>* corners;
    std::vector<std::uint32_t> prev, next;
    std::size_t live;
  };
  struct Corner {
    std::uint32_t ring, position;
  };
  std::vector<Ring> rings;
  std::vector<std::vector<Corner>> corners_of(n);
  std::vector<char> on_merged(n, 0);
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    for (const Polygon3& polygon : plc.faces[f].polygons) {
      const auto k = static_cast<std::uint32_t>(polygon.corners.size());
      if (k < 3) {
        for (PointId c : polygon.corners) may_join[c.value] = 0;
        continue;
      }
      Ring ring{&polygon.corners, std::vector<std::uint32_t>(k), std::vector<std::uint32_t>(k), k};
      for (std::uint32_t j = 0; j < k; ++j) {
        ring.prev[j] = (j + k - 1) % k;
        ring.next[j] = (j + 1) % k;
        const std::uint32_t c = polygon.corners[j].value;
        corners_of[c].push_back({static_cast<std::uint32_t>(rings.size()), j});
        if (is_merged[f]) on_merged[c] = 1;
      }
      rings.push_back(std::move(ring));
    }
  }

  std::vector<char> gone(n, 0);
  std::vector<char> segment_gone(plc.segments.size(), 0);
  const auto other_end = [&](std::uint32_t s, std::uint32_t p) {
    const Segment& seg = plc.segments[s];
    return seg.a.value == p ? seg.b.value : seg.a.value;
  };
  const auto joinable = [&](std::uint32_t p) {
    if (gone[p] || !may_join[p] || !on_merged[p] || ends_of[p].size() != 2) return false;
    const std::uint32_t a = other_end(ends_of[p][0], p), c = other_end(ends_of[p][1], p);
    if (a == c) return false;
    for (std::size_t i = 0; i < corners_of[p].size(); ++i) {
      const Corner corner = corners_of[p][i];
      const Ring& ring = rings[corner.ring];
      if (ring.live < 4) return false;
      if (i > 0 && corners_of[p][i - 1].ring == corner.ring) return false;  // twice in one polygon
      const std::uint32_t before = (*ring.corners)[ring.prev[corner.position]].value;
      const std::uint32_t after = (*ring.corners)[ring.next[corner.position]].value;
      if (!((before == a && after == c) || (before == c && after == a))) return false;
    }
    for (std::uint32_t s : ends_of[a]) {
      if (other_end(s, a) == c) return false;  // a-c is a segment already: broken input
    }
    const CPoint3 pa = to_cgal(plc.points[a]), pp = to_cgal(plc.points[p]),
                  pc = to_cgal(plc.points[c]);
    return CGAL::collinear(pa, pp, pc) && CGAL::collinear_are_strictly_ordered_along_line(pa, pp, pc);
  };
  const auto join = [&](std::uint32_t p) {
    const std::uint32_t kept = std::min(ends_of[p][0], ends_of[p][1]);
    const std::uint32_t joined = std::max(ends_of[p][0], ends_of[p][1]);
    const std::uint32_t a = other_end(kept, p), c = other_end(joined, p);
    Segment& seg = plc.segments[kept];
    (seg.a.value == p ? seg.a : seg.b) = PointId{c};
    segment_gone[joined] = 1;
    std::replace(ends_of[c].begin(), ends_of[c].end(), joined, kept);
    for (const Corner corner : corners_of[p]) {
      Ring& ring = rings[corner.ring];
      const std::uint32_t before = ring.prev[corner.position], after = ring.next[corner.position];
      ring.next[before] = after;
      ring.prev[after] = before;
      --ring.live;
    }
    gone[p] = 1;
    return std::array<std::uint32_t, 2>{a, c};
  };

  // Joining at p can make its neighbours joinable (a-p-q-c along one edge), so they are
  // looked at again; which points go does not depend on the order.
  std::vector<std::uint32_t> taken, pending;
  for (std::uint32_t p = 0; p < n; ++p) {
    pending.push_back(p);
    while (!pending.empty()) {
      const std::uint32_t q = pending.back();
      pending.pop_back();
      if (!joinable(q)) continue;
      taken.push_back(q);
      for (std::uint32_t neighbour : join(q)) pending.push_back(neighbour);
    }
  }
  if (taken.empty()) return taken;
  std::sort(taken.begin(), taken.end());
  for (Face3& face : plc.faces) {
    for (Polygon3& polygon : face.polygons) {
      std::erase_if(polygon.corners, [&](PointId c) { return gone[c.value] != 0; });
    }
  }
  std::vector<Segment> segments;
  segments.reserve(plc.segments.size());
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    if (!segment_gone[s]) segments.push_back(plc.segments[s]);
  }
  plc.segments = std::move(segments);
  return taken;
}

// "point 2 (line 5) at (0.5, 0.5, 0)", in the file's numbering.
std::string point_in_file(const Plc3& plc, std::uint32_t p) {
  const std::string line = p < plc.point_lines.size() && plc.point_lines[p] > 0
                               ? " (line " + std::to_string(plc.point_lines[p]) + ")"
                               : std::string();
  return "point " + std::to_string(static_cast<std::int64_t>(p) + plc.first_id) + line + " at " +
         validate_detail::point_text(plc.points[p]);
}

// "--merge-coplanar dropped 6 points that lay inside merged faces and ended no segment, the
// first point 2 (line 5) at (0.5, 0.5, 0), and ...", in the file's numbering, with the
// renumbering said as the readers' merge of duplicate points says it (docs/formats.md, "What delfs
// accepts that Triangle and TetGen accept").
std::string dropped_points_sentence(const Plc3& plc, const std::vector<std::uint32_t>& inside,
                                    const std::vector<std::uint32_t>& straight,
                                    std::uint32_t first, std::size_t total) {
  std::string text = "--merge-coplanar dropped ";
  if (!inside.empty()) {
    text += inside.size() == 1
                ? "1 point that lay inside a merged face and ended no segment, "
                : std::to_string(inside.size()) +
                      " points that lay inside merged faces and ended no segment, the first ";
    text += point_in_file(plc, inside.front());
  }
  if (!straight.empty()) {
    if (!inside.empty()) text += ", and ";
    text += straight.size() == 1
                ? "1 point that lay between two collinear segments on a merged face's boundary "
                  "and ended no other, joining the two into one segment, "
                : std::to_string(straight.size()) +
                      " points that lay between two collinear segments on a merged face's "
                      "boundary and ended no other, joining each two into one segment, the first ";
    text += point_in_file(plc, straight.front());
  }
  text += total == 1 ? ": it was a corner of the surface's triangles, not a feature of the part"
                     : ": they were corners of the surface's triangles, not features of the part";
  // Renumbered unless the dropped points were the file's last ones.
  if (first + total < plc.points.size()) {
    text += total == 1 ? "; the points after point " +
                             std::to_string(static_cast<std::int64_t>(first) + plc.first_id) +
                             " are numbered one lower in messages and outputs"
                       : "; later points are renumbered to close the gaps in messages and outputs";
  }
  return text + ".";
}

// Removes `dropped` (sorted) from the points and their 1-corner polygons from the faces,
// and renumbers every point id after them: segments, polygons and the faces' point lists.
// No segment and no polygon of two corners or more may have a dropped point.
void drop_points(Plc3& plc, const std::vector<std::uint32_t>& dropped) {
  constexpr std::uint32_t kGone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(plc.points.size());
  std::size_t next_dropped = 0;
  std::uint32_t kept = 0;
  for (std::uint32_t p = 0; p < plc.points.size(); ++p) {
    if (next_dropped < dropped.size() && dropped[next_dropped] == p) {
      remap[p] = kGone;
      ++next_dropped;
      continue;
    }
    remap[p] = kept;
    plc.points[kept] = plc.points[p];
    if (p < plc.point_lines.size()) plc.point_lines[kept] = plc.point_lines[p];
    ++kept;
  }
  plc.points.resize(kept);
  if (plc.point_lines.size() > kept) plc.point_lines.resize(kept);
  for (Segment& s : plc.segments) {
    s.a = PointId{remap[s.a.value]};
    s.b = PointId{remap[s.b.value]};
  }
  const auto gone = [&](PointId p) { return remap[p.value] == kGone; };
  for (Face3& face : plc.faces) {
    std::erase_if(face.polygons, [&](const Polygon3& polygon) {
      return polygon.corners.size() == 1 && gone(polygon.corners[0]);
    });
    for (Polygon3& polygon : face.polygons) {
      for (PointId& c : polygon.corners) c = PointId{remap[c.value]};
    }
  }
}

// The points that the merge left bounding nothing (inside a merged face, or on a straight
// stretch of its boundary) are dropped, with one warning (docs/formats.md, "Merging coplanar faces"), and
// the topology is rebuilt.
void drop_points_that_bound_nothing(Plc3& plc, const std::vector<char>& is_merged) {
  const std::vector<std::uint32_t> inside = points_inside_merged_faces(plc, is_merged);
  const std::vector<std::uint32_t> straight = join_at_straight_boundary_points(plc, is_merged);
  if (inside.empty() && straight.empty()) return;
  std::vector<std::uint32_t> dropped;
  std::merge(inside.begin(), inside.end(), straight.begin(), straight.end(),
             std::back_inserter(dropped));
  const std::uint32_t first = dropped.front();
  InputWarning warning{dropped_points_sentence(plc, inside, straight, first, dropped.size()),
                       first < plc.point_lines.size() ? plc.point_lines[first] : 0, {}};
  drop_points(plc, dropped);
  for (Face3& face : plc.faces) {
    face.segments.clear();
    face.points.clear();
  }
  build_topology(plc);
  plc.warnings.push_back(std::move(warning));
}

}  // namespace

void merge_coplanar_faces(Plc3& plc, const ValidateOptions& options) {
  const double tolerance = options.planarity_tolerance > 0 ? options.planarity_tolerance : 0;
  build_topology(plc);
  const auto face_count = static_cast<std::uint32_t>(plc.faces.size());
  std::vector<Candidate> candidates(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f) {
    candidates[f] = make_candidate(plc, FaceId{f}, tolerance);
  }

  std::vector<std::vector<std::uint32_t>> faces_of_segment(plc.segments.size());
  for (std::uint32_t f = 0; f < face_count; ++f) {
    for (SegmentId s : plc.faces[f].segments) faces_of_segment[s.value].push_back(f);
  }

  UnionFind groups(face_count);
  std::vector<char> union_edge(plc.segments.size(), 0);
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    const auto& users = faces_of_segment[s];
    const Segment& seg = plc.segments[s];
    for (std::size_t i = 0; i < users.size(); ++i) {
      for (std::size_t j = i + 1; j < users.size(); ++j) {
        const Candidate& f = candidates[users[i]];
        const Candidate& g = candidates[users[j]];
        if (!f.ok || !g.ok) continue;
        const auto& fc = plc.faces[users[i]].polygons[0].corners;
        const auto& gc = plc.faces[users[j]].polygons[0].corners;
        if (tolerance > 0) {
          const double band = tolerance * std::max(f.model.size, g.model.size);
          if (!near_plane_of(plc, f, gc, band) || !near_plane_of(plc, g, fc, band)) continue;
        } else if (!coplanar_with(plc, f, gc)) {
          continue;
        }
        // Both sides measured in f's frame, which is exact on the common plane.
        const int fs = side_of_edge(plc, f.frame, fc, seg.a, seg.b);
        const int gs = side_of_edge(plc, f.frame, gc, seg.a, seg.b);
        if (fs == 0 || fs != -gs) continue;
        groups.unite(users[i], users[j]);
        union_edge[s] = 1;
      }
    }
  }

  std::vector<std::uint32_t> group_of(face_count);
  std::vector<std::vector<std::uint32_t>> members(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f) {
    group_of[f] = groups.find(f);
    members[group_of[f]].push_back(f);
  }

  // Broken input the merge cannot describe (constraints that cross, say) keeps its faces
  // as they are, for validation to report.
  std::vector<char> drop(plc.segments.size(), 0);
  std::unordered_map<std::uint32_t, Face3> merged;
  for (std::uint32_t f = 0; f < face_count; ++f) {
    if (group_of[f] != f || members[f].size() == 1) continue;
    GroupResult result = merge_group(plc, members[f], faces_of_segment, union_edge, group_of,
                                     candidates[f].frame);
    if (!result.ok) continue;
    if (tolerance > 0 && !within_tolerance(plc, result.face, tolerance)) continue;
    for (std::uint32_t s : result.dropped_segments) drop[s] = 1;
    merged.emplace(f, std::move(result.face));
  }
  std::vector<Face3> faces;
  std::vector<char> is_merged;  // per face of `faces`: built by merge_group
  for (std::uint32_t f = 0; f < face_count; ++f) {
    const auto it = merged.find(group_of[f]);
    if (it == merged.end()) {
      faces.push_back(std::move(plc.faces[f]));
      is_merged.push_back(0);
    } else if (group_of[f] == f) {
      faces.push_back(std::move(it->second));  // a merged face takes its first face's place
      is_merged.push_back(1);
    }
  }

  std::vector<Segment> segments;
  segments.reserve(plc.segments.size());
  for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
    if (!drop[s]) segments.push_back(plc.segments[s]);
  }
  plc.segments = std::move(segments);
  plc.faces = std::move(faces);
  for (Face3& face : plc.faces) {
    face.segments.clear();
    face.points.clear();
  }
  build_topology(plc);
  drop_points_that_bound_nothing(plc, is_merged);
}

}  // namespace delfs
