// SPDX-License-Identifier: GPL-3.0-or-later
// The brute-force oracle (oracle.h): feature sizes computed from their definitions
// (paper, Definitions 2 and 3; docs/ALGORITHMS.md §3), with an AABB tree over the convex pieces
// of the features (points, segments, face triangles) visited nearest first.
//
// Distances here are measurements, not decisions: they are computed in double and never
// branch a geometric decision. Which features are disjoint is decided combinatorially from
// their point sets.

#include "delfs/oracle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/face_geometry.h"
#include "core/vec3.h"

namespace delfs {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

using vec3::along;
using vec3::cross;
using vec3::distance;
using vec3::dot;
using vec3::sub;

double clamp01(double t) { return t < 0 ? 0 : (t > 1 ? 1 : t); }

// --- distances from a point ---

double point_segment_distance(const Point3& x, const Point3& a, const Point3& b) {
  const Point3 d = sub(b, a);
  const double dd = dot(d, d);
  const double t = dd > 0 ? clamp01(dot(sub(x, a), d) / dd) : 0.0;
  return distance(x, along(a, d, t));
}

/// True when the projection of x along n falls in triangle abc (n = (b-a) x (c-a) != 0):
/// x is on the inner side of the plane through each edge and n.
bool projects_into_triangle(const Point3& x, const Point3& a, const Point3& b, const Point3& c,
                            const Point3& n) {
  return dot(cross(sub(b, a), sub(x, a)), n) >= 0 && dot(cross(sub(c, b), sub(x, b)), n) >= 0 &&
         dot(cross(sub(a, c), sub(x, c)), n) >= 0;
}

double point_triangle_distance(const Point3& x, const Point3& a, const Point3& b,
                               const Point3& c) {
  const Point3 n = cross(sub(b, a), sub(c, a));
  const double nn = dot(n, n);
  // Inside the prism over the triangle the nearest point is the foot of the
  // perpendicular; outside it lies on an edge. A degenerate triangle is its edges.
  if (nn > 0 && projects_into_triangle(x, a, b, c, n)) {
    return std::abs(dot(sub(x, a), n)) / std::sqrt(nn);
  }
  return std::min({point_segment_distance(x, a, b), point_segment_distance(x, b, c),
                   point_segment_distance(x, c, a)});
}

// --- distances from a query segment a + t d, t in [0, 1], with a nearest parameter ---

struct Nearest {
  double distance = kInfinity;
  double t = 0;  ///< parameter on the query segment of a nearest point
};

void keep_nearer(Nearest& best, const Nearest& candidate) {
  if (candidate.distance < best.distance) best = candidate;
}

Nearest segment_point_nearest(const Point3& a, const Point3& d, const Point3& p) {
  const double dd = dot(d, d);
  const double t = dd > 0 ? clamp01(dot(sub(p, a), d) / dd) : 0.0;
  return {distance(along(a, d, t), p), t};
}

Nearest segment_segment_nearest(const Point3& a, const Point3& b, const Point3& d,
                                const Point3& c, const Point3& e) {
  // The nearest pair of two segments involves an endpoint of one of them, or is an
  // interior critical point of the squared distance. Taking the minimum over these
  // candidates is robust for (nearly) parallel segments, where the critical point is
  // ill-conditioned: every candidate is the distance of an actual pair of points.
  Nearest best{point_segment_distance(a, c, e), 0.0};
  keep_nearer(best, {point_segment_distance(b, c, e), 1.0});
  keep_nearer(best, segment_point_nearest(a, d, c));
  keep_nearer(best, segment_point_nearest(a, d, e));
  const Point3 d2 = sub(e, c);
  const Point3 r = sub(a, c);
  const double aa = dot(d, d), ee = dot(d2, d2), bb = dot(d, d2);
  const double cc = dot(d, r), ff = dot(d2, r);
  const double denom = aa * ee - bb * bb;
  if (denom > 0) {
    const double s = (bb * ff - cc * ee) / denom;
    const double u = (aa * ff - bb * cc) / denom;
    if (s > 0 && s < 1 && u > 0 && u < 1) {
      keep_nearer(best, {distance(along(a, d, s), along(c, d2, u)), s});
    }
  }
  return best;
}

Nearest segment_triangle_nearest(const Point3& a, const Point3& b, const Point3& d,
                                 const std::array<Point3, 3>& v) {
  // Two disjoint convex sets are nearest at a boundary feature of one of them: an end of
  // the segment against the triangle, or the segment against an edge. Otherwise the
  // segment pierces the triangle and the distance is zero there.
  Nearest best{point_triangle_distance(a, v[0], v[1], v[2]), 0.0};
  keep_nearer(best, {point_triangle_distance(b, v[0], v[1], v[2]), 1.0});
  for (int i = 0; i < 3 && best.distance > 0; ++i) {
    keep_nearer(best, segment_segment_nearest(a, b, d, v[i], v[(i + 1) % 3]));
  }
  if (best.distance == 0) return best;
  const Point3 n = cross(sub(v[1], v[0]), sub(v[2], v[0]));
  if (dot(n, n) > 0) {
    const double da = dot(sub(a, v[0]), n), db = dot(sub(b, v[0]), n);
    if (((da <= 0 && db >= 0) || (da >= 0 && db <= 0)) && da != db) {
      const double t = clamp01(da / (da - db));
      const Point3 x = along(a, d, t);
      if (projects_into_triangle(x, v[0], v[1], v[2], n)) {
        keep_nearer(best, {point_triangle_distance(x, v[0], v[1], v[2]), t});
      }
    }
  }
  return best;
}

// --- pieces and their tree ---

enum class PieceKind : std::uint8_t { kPoint, kSegment, kTriangle };

/// A convex piece of a feature: the feature itself for points and segments, one triangle
/// of a face's triangulation for faces.
struct Piece {
  std::array<Point3, 3> v;
  PieceKind kind = PieceKind::kPoint;
  std::uint32_t feature = 0;
};

double point_piece_distance(const Point3& x, const Piece& p) {
  switch (p.kind) {
    case PieceKind::kPoint: return distance(x, p.v[0]);
    case PieceKind::kSegment: return point_segment_distance(x, p.v[0], p.v[1]);
    case PieceKind::kTriangle: return point_triangle_distance(x, p.v[0], p.v[1], p.v[2]);
  }
  return kInfinity;
}

Nearest segment_piece_nearest(const Point3& a, const Point3& b, const Point3& d,
                              const Piece& p) {
  switch (p.kind) {
    case PieceKind::kPoint: return segment_point_nearest(a, d, p.v[0]);
    case PieceKind::kSegment: return segment_segment_nearest(a, b, d, p.v[0], p.v[1]);
    case PieceKind::kTriangle: return segment_triangle_nearest(a, b, d, p.v);
  }
  return {};
}

struct Box {
  std::array<double, 3> lo{kInfinity, kInfinity, kInfinity};
  std::array<double, 3> hi{-kInfinity, -kInfinity, -kInfinity};
  void add(const Point3& p) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], vec3::coordinate(p, i));
      hi[i] = std::max(hi[i], vec3::coordinate(p, i));
    }
  }
  void add(const Box& b) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], b.lo[i]);
      hi[i] = std::max(hi[i], b.hi[i]);
    }
  }
};

Box piece_box(const Piece& p) {
  Box box;
  const int n = p.kind == PieceKind::kPoint ? 1 : p.kind == PieceKind::kSegment ? 2 : 3;
  for (int i = 0; i < n; ++i) box.add(p.v[i]);
  return box;
}

double point_box_distance(const Point3& x, const Box& box) {
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double c = vec3::coordinate(x, i);
    const double excess = std::max({0.0, box.lo[i] - c, c - box.hi[i]});
    sum += excess * excess;
  }
  return std::sqrt(sum);
}

/// Distance from the segment a + t d (t in [0, 1]) to a box, exactly up to rounding:
/// the squared distance is a sum of per-axis squared excesses, a quadratic in t between
/// the parameters where the segment crosses a slab face, so it is minimised interval by
/// interval in closed form.
double segment_box_distance(const Point3& a, const Point3& d, const Box& box) {
  std::array<double, 8> breaks{};
  int count = 0;
  breaks[count++] = 0;
  breaks[count++] = 1;
  for (int i = 0; i < 3; ++i) {
    const double di = vec3::coordinate(d, i);
    if (di == 0) continue;
    for (double bound : {box.lo[i], box.hi[i]}) {
      const double t = (bound - vec3::coordinate(a, i)) / di;
      if (t > 0 && t < 1) breaks[count++] = t;
    }
  }
  // Insertion sort: at most eight values.
  for (int i = 1; i < count; ++i) {
    const double key = breaks[i];
    int j = i - 1;
    for (; j >= 0 && breaks[j] > key; --j) breaks[j + 1] = breaks[j];
    breaks[j + 1] = key;
  }
  double best = kInfinity;
  for (int k = 0; k + 1 < count; ++k) {
    const double t0 = breaks[k], t1 = breaks[k + 1];
    const double mid = 0.5 * (t0 + t1);
    // On this interval each axis is below, inside or above its slab; the excess on an
    // axis outside is (a_i - bound) + t d_i up to sign.
    std::array<double, 3> offset{};
    std::array<bool, 3> active{};
    double qa = 0, qb = 0;
    for (int i = 0; i < 3; ++i) {
      const double ai = vec3::coordinate(a, i), di = vec3::coordinate(d, i);
      const double x = ai + mid * di;
      if (x < box.lo[i]) {
        offset[i] = ai - box.lo[i];
      } else if (x > box.hi[i]) {
        offset[i] = ai - box.hi[i];
      } else {
        continue;
      }
      active[i] = true;
      qa += di * di;
      qb += offset[i] * di;
    }
    const double t = qa > 0 ? std::clamp(-qb / qa, t0, t1) : t0;
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
      if (!active[i]) continue;
      const double e = offset[i] + t * vec3::coordinate(d, i);
      sum += e * e;
    }
    best = std::min(best, sum);
    if (best == 0) break;
  }
  return std::sqrt(best);
}

/// A bounding-volume hierarchy over pieces: median split on the longest axis of the
/// piece centres, built once.
class Bvh {
 public:
  struct Node {
    Box box;
    std::uint32_t first = 0;  ///< leaf: first piece; inner: unused (left child is next)
    std::uint32_t count = 0;  ///< leaf: number of pieces; 0 for an inner node
    std::uint32_t right = 0;  ///< inner: index of the right child
  };

  /// `leaf_size` pieces at most per leaf; SIZE_MAX makes one leaf of everything, so that
  /// every query measures its distance to every piece (the unindexed brute force).
  Bvh(std::vector<Piece> pieces, std::size_t leaf_size)
      : pieces_(std::move(pieces)), leaf_size_(leaf_size) {
    if (pieces_.empty()) return;
    std::vector<Item> items(pieces_.size());
    for (std::size_t i = 0; i < pieces_.size(); ++i) {
      items[i].box = piece_box(pieces_[i]);
      for (int k = 0; k < 3; ++k) items[i].centre[k] = 0.5 * (items[i].box.lo[k] + items[i].box.hi[k]);
      items[i].piece = static_cast<std::uint32_t>(i);
    }
    nodes_.reserve(2 * pieces_.size() / std::min(leaf_size_, pieces_.size()) + 2);
    build(items, 0, items.size());
    std::vector<Piece> ordered;
    ordered.reserve(pieces_.size());
    for (const Item& item : items) ordered.push_back(pieces_[item.piece]);
    pieces_ = std::move(ordered);
  }

  const std::vector<Piece>& pieces() const { return pieces_; }
  const std::vector<Node>& nodes() const { return nodes_; }

 private:
  struct Item {
    Box box;
    std::array<double, 3> centre{};
    std::uint32_t piece = 0;
  };

  std::uint32_t build(std::vector<Item>& items, std::size_t begin, std::size_t end) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    Box box, centres;
    for (std::size_t i = begin; i < end; ++i) {
      box.add(items[i].box);
      centres.add(Point3{items[i].centre[0], items[i].centre[1], items[i].centre[2]});
    }
    nodes_[index].box = box;
    if (end - begin <= leaf_size_) {
      nodes_[index].first = static_cast<std::uint32_t>(begin);
      nodes_[index].count = static_cast<std::uint32_t>(end - begin);
      return index;
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k) {
      if (centres.hi[k] - centres.lo[k] > centres.hi[axis] - centres.lo[axis]) axis = k;
    }
    const std::size_t mid = begin + (end - begin) / 2;
    std::nth_element(items.begin() + static_cast<std::ptrdiff_t>(begin),
                     items.begin() + static_cast<std::ptrdiff_t>(mid),
                     items.begin() + static_cast<std::ptrdiff_t>(end),
                     [axis](const Item& p, const Item& q) { return p.centre[axis] < q.centre[axis]; });
    build(items, begin, mid);
    const std::uint32_t right = build(items, mid, end);
    nodes_[index].right = right;
    return index;
  }

  std::vector<Piece> pieces_;
  std::size_t leaf_size_;
  std::vector<Node> nodes_;
};

/// A point query: distances from x; the parameter is always 0.
struct PointQuery {
  Point3 x;
  double box_distance(const Box& box) const { return point_box_distance(x, box); }
  Nearest nearest(const Piece& p) const { return {point_piece_distance(x, p), 0.0}; }
};

/// A segment query a + t d, t in [0, 1].
struct SegmentQuery {
  Point3 a, b, d;
  double box_distance(const Box& box) const { return segment_box_distance(a, d, box); }
  Nearest nearest(const Piece& p) const { return segment_piece_nearest(a, b, d, p); }
};

/// A piece reported by the nearest-first iterator.
struct Found {
  std::uint32_t piece = 0;
  Nearest nearest;
};

/// Incremental nearest-neighbour iteration over a Bvh (best-first on box distance):
/// pieces come out in increasing distance from the query, each once.
template <class Query>
class NearestPieces {
 public:
  NearestPieces(const Bvh& bvh, const Query& query) : bvh_(bvh), query_(query) {
    if (!bvh.nodes().empty()) push({query.box_distance(bvh.nodes()[0].box), 0, 0, false});
  }

  /// The next nearest piece, or nothing if no piece is nearer than `limit`.
  std::optional<Found> next(double limit) {
    while (!heap_.empty() && heap_.front().key < limit) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      const Entry top = heap_.back();
      heap_.pop_back();
      if (top.is_piece) return Found{top.index, {top.key, top.t}};
      const Bvh::Node& node = bvh_.nodes()[top.index];
      if (node.count > 0) {
        for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
          const Nearest n = query_.nearest(bvh_.pieces()[i]);
          if (n.distance < limit) push({n.distance, n.t, i, true});
        }
      } else {
        for (std::uint32_t child : {top.index + 1, node.right}) {
          const double key = query_.box_distance(bvh_.nodes()[child].box);
          if (key < limit) push({key, 0, child, false});
        }
      }
    }
    return std::nullopt;
  }

 private:
  struct Entry {
    double key;
    double t;
    std::uint32_t index;
    bool is_piece;
  };
  struct Later {
    bool operator()(const Entry& p, const Entry& q) const { return p.key > q.key; }
  };
  void push(const Entry& e) {
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }

  const Bvh& bvh_;
  const Query& query_;
  std::vector<Entry> heap_;
};

struct PairMinimum {
  double value;
  double t;
};

/// min over t in [0, 1] of g(t) = max(f_p(t), f_r(t)), f_x(t) = dist(a + t d, x), for two
/// convex pieces p and r whose distances to the segment are dp <= dr, attained at tp and
/// tr. g >= dr everywhere. If g(tr) = dr or g(tp) = dp the minimum is found. Otherwise
/// the minimiser lies between tp and tr (outside that interval both functions only
/// grow), where f_p is nondecreasing and f_r nonincreasing going from tp to tr, so
/// h = f_p - f_r is monotone with opposite signs at the ends and g is least where h = 0.
/// Regula falsi (Illinois variant, bisection when it stalls) finds that root; the error
/// of g at any evaluated t is at most |h(t)|, which is the stopping rule.
PairMinimum minimise_pair(const SegmentQuery& q, const Piece& p, const Nearest& np,
                          const Piece& r, const Nearest& nr) {
  const auto f = [&q](const Piece& piece, double t) {
    return point_piece_distance(along(q.a, q.d, t), piece);
  };
  const double fp_at_r = f(p, nr.t);
  if (fp_at_r <= nr.distance) return {nr.distance, nr.t};
  const double fr_at_p = f(r, np.t);
  if (fr_at_p <= np.distance) return {np.distance, np.t};
  PairMinimum best{fr_at_p, np.t};
  if (fp_at_r < best.value) best = {fp_at_r, nr.t};
  // h < 0 at `lo` (near p), h > 0 at `hi` (near r); lo > hi is allowed.
  double lo = np.t, h_lo = np.distance - fr_at_p;
  double hi = nr.t, h_hi = fp_at_r - nr.distance;
  bool moved_lo_last = false, moved_hi_last = false;
  double width_mark = std::abs(hi - lo);
  int slow_steps = 0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    // False position, or bisection when it has not halved the bracket in three steps.
    double t = slow_steps >= 3 ? 0.5 * (lo + hi) : (lo * h_hi - hi * h_lo) / (h_hi - h_lo);
    if (!(t > std::min(lo, hi) && t < std::max(lo, hi))) t = 0.5 * (lo + hi);
    if (t == lo || t == hi) break;
    const double fp = f(p, t), fr = f(r, t);
    const double g = std::max(fp, fr);
    if (g < best.value) best = {g, t};
    const double h = fp - fr;
    if (std::abs(h) <= 1e-15 * g) break;
    if (h < 0) {
      lo = t;
      h_lo = h;
      if (moved_lo_last) h_hi *= 0.5;  // Illinois: the kept end's value is halved
      moved_lo_last = true;
      moved_hi_last = false;
    } else {
      hi = t;
      h_hi = h;
      if (moved_hi_last) h_lo *= 0.5;
      moved_hi_last = true;
      moved_lo_last = false;
    }
    const double width = std::abs(hi - lo);
    if (width <= 1e-15) break;
    if (width <= 0.5 * width_mark) {
      width_mark = width;
      slow_steps = 0;
    } else {
      ++slow_steps;
    }
  }
  return best;
}

enum class Relation { kDisjoint, kDistinct };

}  // namespace

struct Oracle::Impl {
  std::size_t point_count = 0, segment_count = 0, face_count = 0;
  std::vector<Point3> points;
  /// Point set of feature k: feature_points[offsets[k] .. offsets[k + 1]), sorted.
  std::vector<std::uint32_t> feature_points;
  std::vector<std::uint32_t> offsets;
  std::optional<Bvh> all;       ///< every piece
  std::optional<Bvh> low;       ///< pieces of points and segments (3D only)

  const Bvh& low_dimensional() const { return low ? *low : *all; }

  FeatureRef ref(std::uint32_t feature) const {
    if (feature < point_count) return {FeatureRef::Kind::kPoint, feature};
    feature -= static_cast<std::uint32_t>(point_count);
    if (feature < segment_count) return {FeatureRef::Kind::kSegment, feature};
    feature -= static_cast<std::uint32_t>(segment_count);
    return {FeatureRef::Kind::kFace, feature};
  }

  bool disjoint(std::uint32_t f, std::uint32_t g) const {
    const std::uint32_t* p = feature_points.data() + offsets[f];
    const std::uint32_t* p_end = feature_points.data() + offsets[f + 1];
    const std::uint32_t* q = feature_points.data() + offsets[g];
    const std::uint32_t* q_end = feature_points.data() + offsets[g + 1];
    if (p_end - p > q_end - q) {
      std::swap(p, q);
      std::swap(p_end, q_end);
    }
    // Look the smaller set up in the larger: a point or segment against a big face is
    // a couple of binary searches.
    for (; p != p_end; ++p) {
      if (std::binary_search(q, q_end, *p)) return false;
    }
    return true;
  }

  bool related(Relation relation, std::uint32_t f, std::uint32_t g) const {
    return relation == Relation::kDistinct ? f != g : disjoint(f, g);
  }

  void add_feature(std::vector<std::uint32_t> ids) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    feature_points.insert(feature_points.end(), ids.begin(), ids.end());
    offsets.push_back(static_cast<std::uint32_t>(feature_points.size()));
  }

  /// Points and segments as features and pieces; returns the pieces.
  std::vector<Piece> add_points_and_segments(const std::vector<Segment>& segments) {
    offsets.assign(1, 0);
    std::vector<Piece> pieces;
    point_count = points.size();
    segment_count = segments.size();
    for (std::size_t i = 0; i < points.size(); ++i) {
      add_feature({static_cast<std::uint32_t>(i)});
      Piece piece;
      piece.v = {points[i], points[i], points[i]};
      piece.kind = PieceKind::kPoint;
      piece.feature = static_cast<std::uint32_t>(i);
      pieces.push_back(piece);
    }
    for (std::size_t j = 0; j < segments.size(); ++j) {
      const Segment& s = segments[j];
      add_feature({s.a.value, s.b.value});
      Piece piece;
      piece.v = {points[s.a.value], points[s.b.value], points[s.b.value]};
      piece.kind = PieceKind::kSegment;
      piece.feature = static_cast<std::uint32_t>(point_count + j);
      pieces.push_back(piece);
    }
    return pieces;
  }

  /// No two related features exist (a PLC of one point, say): the ball never closes, so
  /// the value is +infinity.
  OracleValue no_pair(const Point3& x) const {
    OracleValue v;
    v.value = kInfinity;
    v.where = x;
    return v;
  }

  /// At a point every pair is worth max(d_F, d_G), so the answer is the distance of the
  /// first feature met (in increasing distance) that is related to an earlier one.
  /// Later pieces of a face already met are skipped: their feature was seen nearer.
  OracleValue at_point(const Bvh& bvh, const Point3& x, Relation relation) const {
    const PointQuery query{x};
    NearestPieces<PointQuery> walk(bvh, query);
    std::vector<std::uint32_t> seen;  // features, in the order met
    while (const std::optional<Found> found = walk.next(kInfinity)) {
      const std::uint32_t g = bvh.pieces()[found->piece].feature;
      if (std::find(seen.begin(), seen.end(), g) != seen.end()) continue;
      for (std::uint32_t f : seen) {
        if (related(relation, f, g)) {
          OracleValue v;
          v.value = found->nearest.distance;
          v.first = ref(f);
          v.second = ref(g);
          v.where = x;
          return v;
        }
      }
      seen.push_back(g);
    }
    return no_pair(x);
  }

  /// On a segment the pair value min_x max(dist(x, F), dist(x, G)) is convex per pair of
  /// convex pieces but not for a face made of several triangles, so pairs are formed
  /// piece by piece: the value of two features is the least over their pieces' pairs.
  /// A pair is worth at least the distance of its farther piece, so the walk stops once
  /// the next piece is no nearer than the best value found.
  OracleValue on_segment(const Bvh& bvh, const Point3& a, const Point3& b,
                         Relation relation) const {
    if (a.x == b.x && a.y == b.y && a.z == b.z) return at_point(bvh, a, relation);
    const SegmentQuery query{a, b, sub(b, a)};
    NearestPieces<SegmentQuery> walk(bvh, query);
    struct Popped {
      std::uint32_t piece;
      std::uint32_t slot;  ///< index of its feature in `features`
      Nearest nearest;
    };
    std::vector<Popped> popped;
    std::vector<std::uint32_t> features;  // distinct features met, in order
    std::vector<char> is_related;
    double best = kInfinity;
    double best_t = 0;
    std::uint32_t best_p_piece = 0, best_r_piece = 0;
    while (const std::optional<Found> found = walk.next(best)) {
      const Piece& r = bvh.pieces()[found->piece];
      const std::uint32_t g = r.feature;
      auto slot_it = std::find(features.begin(), features.end(), g);
      const auto slot = static_cast<std::uint32_t>(slot_it - features.begin());
      if (slot_it == features.end()) features.push_back(g);
      is_related.assign(features.size(), 0);
      for (std::size_t k = 0; k < features.size(); ++k) {
        is_related[k] = k != slot && related(relation, features[k], g);
      }
      for (const Popped& p : popped) {
        if (!is_related[p.slot]) continue;
        const PairMinimum m = minimise_pair(query, bvh.pieces()[p.piece], p.nearest, r,
                                            found->nearest);
        if (m.value < best) {
          best = m.value;
          best_t = m.t;
          best_p_piece = p.piece;
          best_r_piece = found->piece;
        }
      }
      popped.push_back({found->piece, slot, found->nearest});
    }
    if (best == kInfinity) return no_pair(a);
    OracleValue v;
    v.value = best;
    v.where = along(a, query.d, best_t);
    const Piece& p = bvh.pieces()[best_p_piece];
    const Piece& r = bvh.pieces()[best_r_piece];
    v.first = ref(p.feature);
    v.second = ref(r.feature);
    if (point_piece_distance(v.where, r) < point_piece_distance(v.where, p)) {
      std::swap(v.first, v.second);
    }
    return v;
  }
};

namespace {
std::size_t leaf_size(OracleIndex index) {
  return index == OracleIndex::kNone ? std::numeric_limits<std::size_t>::max() : 4;
}
}  // namespace

Oracle::Oracle(const Plc2& plc, OracleIndex index) : impl_(std::make_unique<Impl>()) {
  impl_->points.reserve(plc.points.size());
  for (const Point2& p : plc.points) impl_->points.push_back({p.x, p.y, 0.0});
  impl_->all.emplace(impl_->add_points_and_segments(plc.segments), leaf_size(index));
}

Oracle::Oracle(const Plc3& plc, OracleIndex index) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.points = plc.points;
  std::vector<Piece> low_pieces = m.add_points_and_segments(plc.segments);
  std::vector<Piece> pieces = low_pieces;
  m.face_count = plc.faces.size();
  for (std::size_t k = 0; k < plc.faces.size(); ++k) {
    std::vector<std::uint32_t> ids;
    for (PointId p : plc.faces[k].points) ids.push_back(p.value);
    m.add_feature(std::move(ids));
    const auto feature = static_cast<std::uint32_t>(m.point_count + m.segment_count + k);
    for (const std::array<PointId, 3>& t :
         triangulate_face(plc, FaceId{static_cast<std::uint32_t>(k)})) {
      Piece piece;
      piece.v = {m.points[t[0].value], m.points[t[1].value], m.points[t[2].value]};
      piece.kind = PieceKind::kTriangle;
      piece.feature = feature;
      pieces.push_back(piece);
    }
  }
  m.all.emplace(std::move(pieces), leaf_size(index));
  m.low.emplace(std::move(low_pieces), leaf_size(index));
}

Oracle::~Oracle() = default;
Oracle::Oracle(Oracle&&) noexcept = default;
Oracle& Oracle::operator=(Oracle&&) noexcept = default;

OracleValue Oracle::lfs(const Point3& x) const {
  return impl_->at_point(*impl_->all, x, Relation::kDisjoint);
}
OracleValue Oracle::lfs_1(const Point3& x) const {
  return impl_->at_point(impl_->low_dimensional(), x, Relation::kDisjoint);
}
OracleValue Oracle::mfs_1(const Point3& x) const {
  return impl_->at_point(impl_->low_dimensional(), x, Relation::kDistinct);
}

OracleValue Oracle::lfs(const Point3& a, const Point3& b) const {
  return impl_->on_segment(*impl_->all, a, b, Relation::kDisjoint);
}
OracleValue Oracle::lfs_1(const Point3& a, const Point3& b) const {
  return impl_->on_segment(impl_->low_dimensional(), a, b, Relation::kDisjoint);
}
OracleValue Oracle::mfs_1(const Point3& a, const Point3& b) const {
  return impl_->on_segment(impl_->low_dimensional(), a, b, Relation::kDistinct);
}
OracleValue Oracle::fs_1(const Point3& a, const Point3& b, bool end_segment) const {
  return end_segment ? lfs_1(a, b) : mfs_1(a, b);
}

OracleValue Oracle::lfs_at_point(PointId p) const { return lfs(impl_->points[p.value]); }

std::size_t Oracle::feature_count() const {
  return impl_->point_count + impl_->segment_count + impl_->face_count;
}

}  // namespace delfs
