// SPDX-License-Identifier: GPL-3.0-or-later
// Finding the thin spots of a result: the smallest estimates, folded into distinct spots,
// each explained by the oracle's attaining pair of input features (report.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <unordered_map>
#include <tuple>
#include <utility>

#include "delfs/report.h"

#include "core/face_geometry.h"
#include "core/face_incidence.h"
#include "core/vec3.h"

namespace delfs {
namespace {

using vec3::distance;

/// An item waiting to be examined: where it is and its estimate.
struct Candidate {
  std::size_t item = 0;
  Point3 location;
  double estimate = 0;
  /// The summary (no oracle): items of one group (a 3D subsegment's input segment, + 1)
  /// fold into one spot; 0: no group.
  std::size_t group = 0;
};

/// The unordered pair of features, so that (A, B) and (B, A) fold together.
std::pair<FeatureRef, FeatureRef> unordered_pair(const OracleValue& v) {
  auto key = [](const FeatureRef& f) { return std::pair(static_cast<int>(f.kind), f.id); };
  if (key(v.second) < key(v.first)) return {v.second, v.first};
  return {v.first, v.second};
}

/// The common loop of both dimensions. `explain` fills a spot's measure and reason from the
/// oracle and returns true, or does nothing and returns false (the summary's smallest
/// estimates, found without the oracle: then only nearness folds). Candidates are examined smallest estimate first; one that lies closer to an
/// examined candidate than the larger of their estimates belongs to the same thin spot
/// (both estimates are within constant factors of lfs there, Theorems 1-5) and costs no
/// query; one whose explaining pair was already reported is folded into that spot.
template <class Explain>
std::vector<ThinSpot> fold_candidates(std::vector<Candidate> candidates, std::size_t top,
                                      Explain&& explain) {
  std::vector<ThinSpot> spots;
  if (top == 0) return spots;
  // Smallest first, sorted only as far as the loop reads: a few hundred candidates
  // usually, of up to millions (every input point or subsegment). Each step sorts the
  // next smallest ones of the rest, twice as many as the step before; the order is total
  // (ties by item), so it is the full sort's.
  const auto before = [](const Candidate& p, const Candidate& q) {
    return p.estimate < q.estimate || (p.estimate == q.estimate && p.item < q.item);
  };
  std::size_t sorted = 0;
  auto sorted_up_to = [&](std::size_t i) {
    if (i < sorted) return;
    const std::size_t upto = std::min(candidates.size(), std::max<std::size_t>(2 * sorted, 1024));
    std::partial_sort(candidates.begin() + static_cast<std::ptrdiff_t>(sorted),
                      candidates.begin() + static_cast<std::ptrdiff_t>(upto), candidates.end(),
                      before);
    sorted = upto;
  };
  struct Examined {
    Point3 location;
    double estimate;
    std::size_t group;
    std::size_t spot;  ///< index into spots
  };
  std::vector<Examined> examined;
  const std::size_t budget = thin_spot_query_budget(top);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (spots.size() >= top || examined.size() >= budget) break;
    sorted_up_to(i);
    const Candidate& c = candidates[i];
    bool folded = false;
    for (const Examined& e : examined) {
      if ((c.group != 0 && c.group == e.group) ||
          distance(e.location, c.location) < std::max(e.estimate, c.estimate)) {
        ++spots[e.spot].merged;
        folded = true;
        break;
      }
    }
    if (folded) continue;
    ThinSpot spot;
    spot.item = c.item;
    spot.location = c.location;
    spot.estimate = c.estimate;
    const bool explained = explain(spot);
    std::size_t index = spots.size();
    if (explained) {
      const auto pair = unordered_pair(spot.reason);
      for (std::size_t k = 0; k < spots.size(); ++k) {
        if (unordered_pair(spots[k].reason) == pair) {
          index = k;
          break;
        }
      }
    }
    if (index < spots.size()) {
      ++spots[index].merged;
    } else {
      spots.push_back(spot);
    }
    examined.push_back({c.location, c.estimate, c.group, index});
  }
  return spots;
}

}  // namespace

// Many items can tie at the smallest estimate (a refined gap's subsegments all have one
// length) and fold into a few pairs; the budget lets `top` distinct pairs surface among
// them while keeping a report to a few hundred queries (each a BVH walk, sub-millisecond
// on models of thousands of features).
std::size_t thin_spot_query_budget(std::size_t top) { return 32 * top + 64; }

namespace {

/// The input points with a finite estimate, as candidates.
std::vector<Candidate> point_candidates(const Plc2& plc, const std::vector<double>& estimates) {
  std::vector<Candidate> candidates;
  const std::size_t n = std::min(estimates.size(), plc.points.size());
  candidates.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(estimates[i])) continue;
    candidates.push_back({i, Point3{plc.points[i].x, plc.points[i].y, 0}, estimates[i]});
  }
  return candidates;
}

}  // namespace

std::vector<ThinSpot> smallest_estimates_2d(const Plc2& plc, const std::vector<double>& estimates,
                                            std::size_t top) {
  return fold_candidates(point_candidates(plc, estimates), top, [](ThinSpot&) { return false; });
}

std::vector<ThinSpot> smallest_estimates_3d(const Estimate3dResult& r, std::size_t top) {
  std::vector<Candidate> candidates;
  candidates.reserve(r.subsegments.size());
  for (std::size_t i = 0; i < r.subsegments.size(); ++i) {
    const Point3& a = r.vertices[r.subsegments[i].a].p;
    const Point3& b = r.vertices[r.subsegments[i].b].p;
    candidates.push_back({i, Point3{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0.5 * (a.z + b.z)},
                          distance(a, b), r.subsegments[i].segment.value + std::size_t{1}});
  }
  std::vector<ThinSpot> spots =
      fold_candidates(std::move(candidates), top, [](ThinSpot&) { return false; });
  for (ThinSpot& s : spots) {
    s.segment = r.subsegments[s.item].segment;
    s.end_segment = is_end_segment(r.subsegments[s.item].a, r.subsegments[s.item].b, r.input_points);
  }
  return spots;
}

namespace {

/// An item as the lfs ranking sees it: where it is, its estimate, and the lower bound on its
/// lfs that the theorems give (0 when none holds).
struct LfsCandidate {
  std::size_t item = 0;
  Point3 location;
  double estimate = 0;
  double lower_bound = 0;
};

using FeatureKey = std::pair<FeatureRef, FeatureRef>;

/// The lifted features of a feature (report.h): the faces containing it, else the segments
/// containing it, else itself.
class Lifting {
 public:
  explicit Lifting(const Plc2& plc) : point_segments_(segments_at_points(plc)) {
    segment_ends_ = segment_ends(plc);
    std::vector<Point3> points;
    points.reserve(plc.points.size());
    for (const Point2& p : plc.points) points.push_back({p.x, p.y, 0});
    segment_gentle_ = gentle_segments(points, plc.segments, point_segments_);
  }
  explicit Lifting(const Plc3& plc) : point_segments_(segments_at_points(plc)) {
    FaceIncidence faces = face_incidence(plc);
    point_faces_ = std::move(faces.of_point);
    segment_faces_ = std::move(faces.of_segment);
    segment_gentle_ = gentle_segments(plc.points, plc.segments, point_segments_);
    segment_ends_ = segment_ends(plc);
    face_points_.reserve(plc.faces.size());
    for (const Face3& face : plc.faces) {
      std::vector<std::uint32_t> p;
      p.reserve(face.points.size());
      for (const PointId id : face.points) p.push_back(id.value);
      face_points_.push_back(std::move(p));  // face.points is sorted
    }
    gentle_.resize(plc.faces.size());
    for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
      const std::vector<std::uint32_t>& at = segment_faces_[s];
      if (at.size() != 2) continue;
      const std::optional<Point3> d1 = inward(plc, at[0], plc.segments[s]);
      const std::optional<Point3> d2 = inward(plc, at[1], plc.segments[s]);
      if (d1 && d2 && gentle_angle(*d1, *d2)) {
        gentle_[at[0]].push_back(at[1]);
        gentle_[at[1]].push_back(at[0]);
      }
    }
    sort_gentle(gentle_);
  }

  /// The item whose lfs is `v` lies between facets of one smooth curve or surface: some
  /// reading of its pair of features, as segments (a point as any segment ending at it) or
  /// as the faces they lift to (3D), is two facets next to each other or with one between
  /// them, each joint gentle (kGentleDegrees), or one facet twice (the two ends of one
  /// edge of a polygon that draws a curve). There lfs is the facets' size, no wall or gap.
  bool facets(const OracleValue& v, const std::vector<FeatureKey>& lifted) const {
    const std::vector<std::uint32_t> a = as_segments(v.first), b = as_segments(v.second);
    for (const std::uint32_t x : a) {
      for (const std::uint32_t y : b) {
        if (near_on_one_curve(segment_gentle_, x, y)) return true;
      }
    }
    if (point_faces_.empty()) return false;  // 2D: the segments were the lifted features
    for (const FeatureKey& k : lifted) {
      using Kind = FeatureRef::Kind;
      if (k.first.kind == Kind::kFace && k.second.kind == Kind::kFace &&
          near_on_one_curve(gentle_, k.first.id, k.second.id)) {
        return true;
      }
    }
    return false;
  }

  /// Two distinct features that share an input point (a segment's end, a face's corner):
  /// neighbours, which bound no gap between them.
  bool touch(const FeatureRef& a, const FeatureRef& b) const {
    return !(a == b) && meet(points_of(a), points_of(b));
  }

  std::vector<FeatureRef> lift(const FeatureRef& f) const {
    using Kind = FeatureRef::Kind;
    auto as = [](Kind kind, const std::vector<std::uint32_t>& ids) {
      std::vector<FeatureRef> out;
      out.reserve(ids.size());
      for (const std::uint32_t id : ids) out.push_back({kind, id});
      return out;
    };
    if (f.kind == Kind::kFace) return {f};
    if (f.kind == Kind::kSegment) {
      if (f.id < segment_faces_.size() && !segment_faces_[f.id].empty()) {
        return as(Kind::kFace, segment_faces_[f.id]);
      }
      return {f};
    }
    if (f.id < point_faces_.size() && !point_faces_[f.id].empty()) return as(Kind::kFace, point_faces_[f.id]);
    if (f.id < point_segments_.size() && !point_segments_[f.id].empty()) {
      return as(Kind::kSegment, point_segments_[f.id]);
    }
    return {f};
  }

 private:
  /// The segments ending at each input point.
  template <class Plc>
  static std::vector<std::vector<std::uint32_t>> segments_at_points(const Plc& plc) {
    std::vector<std::vector<std::uint32_t>> out(plc.points.size());
    for (std::uint32_t s = 0; s < plc.segments.size(); ++s) {
      out[plc.segments[s].a.value].push_back(s);
      out[plc.segments[s].b.value].push_back(s);
    }
    return out;
  }

  /// Two directions from a joint at least 180 - kGentleDegrees degrees apart: the curve or
  /// surface turns by at most kGentleDegrees there.
  static bool gentle_angle(const Point3& u, const Point3& v) {
    const double nu = vec3::norm(u), nv = vec3::norm(v);
    if (!(nu > 0 && nv > 0)) return false;
    return vec3::dot(u, v) <= -std::cos(kGentleDegrees * std::numbers::pi / 180) * nu * nv;
  }

  /// The direction into face f from its segment, in the face's plane, when f is one
  /// polygon with that segment as an edge: the polygon's Newell normal (face_frame, which
  /// follows its winding) across the edge as the polygon runs, the face to its left;
  /// nullopt otherwise.
  static std::optional<Point3> inward(const Plc3& plc, std::uint32_t f, const Segment& seg) {
    const Face3& face = plc.faces[f];
    if (face.polygons.size() != 1) return std::nullopt;
    const std::vector<PointId>& c = face.polygons[0].corners;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const PointId a = c[i], b = c[(i + 1) % c.size()];
      if ((a == seg.a && b == seg.b) || (a == seg.b && b == seg.a)) {
        return vec3::cross(face_frame(plc, FaceId{f}).normal,
                           vec3::sub(plc.points[b.value], plc.points[a.value]));
      }
    }
    return std::nullopt;
  }

  static void sort_gentle(std::vector<std::vector<std::uint32_t>>& gentle) {
    for (std::vector<std::uint32_t>& g : gentle) {
      std::sort(g.begin(), g.end());
      g.erase(std::unique(g.begin(), g.end()), g.end());
    }
  }

  /// Per segment, the segments that share an end with it and turn by at most
  /// kGentleDegrees there.
  static std::vector<std::vector<std::uint32_t>> gentle_segments(
      const std::vector<Point3>& points, const std::vector<Segment>& segments,
      const std::vector<std::vector<std::uint32_t>>& at_points) {
    std::vector<std::vector<std::uint32_t>> gentle(segments.size());
    for (std::uint32_t p = 0; p < at_points.size(); ++p) {
      const std::vector<std::uint32_t>& at = at_points[p];
      auto away = [&](std::uint32_t s) {
        return vec3::sub(points[segments[s].a.value == p ? segments[s].b.value : segments[s].a.value],
                         points[p]);
      };
      for (std::size_t i = 0; i < at.size(); ++i) {
        for (std::size_t j = i + 1; j < at.size(); ++j) {
          if (gentle_angle(away(at[i]), away(at[j]))) {
            gentle[at[i]].push_back(at[j]);
            gentle[at[j]].push_back(at[i]);
          }
        }
      }
    }
    sort_gentle(gentle);
    return gentle;
  }

  template <class Plc>
  static std::vector<std::array<std::uint32_t, 2>> segment_ends(const Plc& plc) {
    std::vector<std::array<std::uint32_t, 2>> out;
    out.reserve(plc.segments.size());
    for (const Segment& s : plc.segments) {
      out.push_back({std::min(s.a.value, s.b.value), std::max(s.a.value, s.b.value)});
    }
    return out;
  }

  /// The input points of a feature, sorted (a view into `f` or the tables).
  std::span<const std::uint32_t> points_of(const FeatureRef& f) const {
    switch (f.kind) {
      case FeatureRef::Kind::kPoint: return {&f.id, 1};
      case FeatureRef::Kind::kSegment:
        if (f.id < segment_ends_.size()) return segment_ends_[f.id];
        return {};
      case FeatureRef::Kind::kFace:
        if (f.id < face_points_.size()) return face_points_[f.id];
        return {};
    }
    return {};
  }

  /// Two sorted lists hold a common value.
  static bool meet(std::span<const std::uint32_t> x, std::span<const std::uint32_t> y) {
    std::size_t i = 0, j = 0;
    while (i < x.size() && j < y.size()) {
      if (x[i] == y[j]) return true;
      if (x[i] < y[j]) ++i; else ++j;
    }
    return false;
  }

  /// The segments a feature reads as: a segment itself, a point any segment ending at it,
  /// a face none.
  std::vector<std::uint32_t> as_segments(const FeatureRef& f) const {
    if (f.kind == FeatureRef::Kind::kSegment) return {f.id};
    if (f.kind == FeatureRef::Kind::kPoint && f.id < point_segments_.size()) return point_segments_[f.id];
    return {};
  }

  /// x and y (one facet twice, with a gentle neighbour) are next to each other or have one
  /// facet between them, in the gentle adjacency `gentle`.
  static bool near_on_one_curve(const std::vector<std::vector<std::uint32_t>>& gentle,
                                std::uint32_t x, std::uint32_t y) {
    if (x >= gentle.size() || y >= gentle.size()) return false;
    const std::vector<std::uint32_t>&gx = gentle[x], &gy = gentle[y];
    if (x == y) return !gx.empty();
    return std::binary_search(gx.begin(), gx.end(), y) || meet(gx, gy);
  }

  std::vector<std::vector<std::uint32_t>> point_segments_;
  std::vector<std::vector<std::uint32_t>> point_faces_;
  std::vector<std::vector<std::uint32_t>> segment_faces_;
  std::vector<std::array<std::uint32_t, 2>> segment_ends_;  ///< per segment, its ends, sorted
  std::vector<std::vector<std::uint32_t>> face_points_;      ///< 3D: per face, its points, sorted
  /// Per segment, the segments it meets at a gentle joint (gentle_segments). Sorted.
  std::vector<std::vector<std::uint32_t>> segment_gentle_;
  /// 3D: per face, the faces it meets at a gentle fold (a segment of exactly two faces,
  /// both single polygons). Sorted.
  std::vector<std::vector<std::uint32_t>> gentle_;
};

std::uint64_t feature_code(const FeatureRef& f) {
  return (static_cast<std::uint64_t>(f.kind) << 32) | f.id;
}

/// The unordered lifted pairs of an item's explaining pair.
std::vector<FeatureKey> lifted_pairs(const Lifting& lifting, const OracleValue& v) {
  std::vector<FeatureKey> keys;
  for (const FeatureRef& a : lifting.lift(v.first)) {
    for (const FeatureRef& b : lifting.lift(v.second)) {
      keys.push_back(feature_code(b) < feature_code(a) ? FeatureKey{b, a} : FeatureKey{a, b});
    }
  }
  std::sort(keys.begin(), keys.end(), [](const FeatureKey& p, const FeatureKey& q) {
    return std::pair(feature_code(p.first), feature_code(p.second)) <
           std::pair(feature_code(q.first), feature_code(q.second));
  });
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  return keys;
}

struct KeyHash {
  std::size_t operator()(const FeatureKey& k) const {
    return std::hash<std::uint64_t>()(feature_code(k.first) * 0x9E3779B97F4A7C15ULL ^ feature_code(k.second));
  }
};

/// An item whose lfs the oracle gave, with its lifted pairs.
struct Queried {
  const LfsCandidate* candidate;
  OracleValue value;
  std::vector<FeatureKey> keys;
  bool facets = false;  ///< its pair reads as facets of one curve or surface (Lifting::facets)
};

/// One spot of the lfs ranking: its members (indices into the queried items) and the
/// smallest lfs among them.
struct LfsGroup {
  std::size_t best = 0;
  double lfs = 0;
  std::vector<std::size_t> members;
};

bool thinner(const Queried& p, const Queried& q) {
  return p.value.value < q.value.value ||
         (p.value.value == q.value.value && p.candidate->item < q.candidate->item);
}

/// The grouping (report.h), greedy in increasing lfs: each item joins the thinnest spot
/// that shares a lifted pair with it and whose lfs is at least 1/kThinGroupFactor of its
/// own, or starts a spot. Spots come out thinnest first. Deterministic, and an item can only
/// join spots thinner than it: items left unqueried (lfs above the search's threshold) could
/// not have joined or formed any of the top spots.
std::vector<LfsGroup> group_by_pairs(const std::vector<Queried>& queried) {
  std::vector<std::size_t> order(queried.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return thinner(queried[i], queried[j]); });
  std::vector<LfsGroup> groups;
  std::unordered_map<FeatureKey, std::vector<std::size_t>, KeyHash> groups_of_key;
  for (const std::size_t i : order) {
    const double v = queried[i].value.value;
    std::size_t chosen = groups.size();
    for (const FeatureKey& k : queried[i].keys) {
      const auto it = groups_of_key.find(k);
      if (it == groups_of_key.end()) continue;
      for (const std::size_t g : it->second) {
        if (v <= kThinGroupFactor * groups[g].lfs && g < chosen) chosen = g;
      }
    }
    if (chosen == groups.size()) groups.push_back({i, v, {}});
    groups[chosen].members.push_back(i);
    for (const FeatureKey& k : queried[i].keys) {
      std::vector<std::size_t>& list = groups_of_key[k];
      if (std::find(list.begin(), list.end(), chosen) == list.end()) list.push_back(chosen);
    }
  }
  return groups;
}

FeatureRef decode_feature(std::uint64_t code) {
  return FeatureRef{static_cast<FeatureRef::Kind>(code >> 32), static_cast<std::uint32_t>(code & 0xffffffffu)};
}

ThinSpot spot_of_group(const LfsGroup& g, const std::vector<Queried>& queried, const Lifting& lifting) {
  const Queried& q = queried[g.best];
  ThinSpot spot;
  spot.item = q.candidate->item;
  spot.location = q.candidate->location;
  spot.estimate = q.candidate->estimate;
  spot.measure = ThinMeasure::kLfs;
  spot.reason = q.value;
  spot.merged = g.members.size() - 1;
  spot.grouped = true;
  spot.facets = q.facets;
  // The lifted pair most of the members share. Two neighbours (features sharing a point)
  // bound no gap, so they name the spot only when no other pair is there; among pairs
  // shared as often, two features that do not touch come before one feature twice
  // ("within"), then the smallest codes.
  std::map<std::pair<std::uint64_t, std::uint64_t>, std::size_t> count;
  for (const std::size_t i : g.members) {
    for (const FeatureKey& k : queried[i].keys) ++count[{feature_code(k.first), feature_code(k.second)}];
  }
  std::pair<std::uint64_t, std::uint64_t> key{};
  std::tuple<int, std::size_t, int> best{-1, 0, 0};
  for (const auto& [k, n] : count) {
    const FeatureRef a = decode_feature(k.first), b = decode_feature(k.second);
    const int apart = lifting.touch(a, b) ? 0 : 1;
    const std::tuple<int, std::size_t, int> score{apart, n, a == b ? 0 : 1};
    if (score > best) {
      best = score;
      key = k;
    }
  }
  spot.between_first = decode_feature(key.first);
  spot.between_second = decode_feature(key.second);
  spot.extent_lo = spot.extent_hi = q.value.where;
  for (const std::size_t i : g.members) {
    const Point3& w = queried[i].value.where;
    spot.extent_lo = {std::min(spot.extent_lo.x, w.x), std::min(spot.extent_lo.y, w.y),
                      std::min(spot.extent_lo.z, w.z)};
    spot.extent_hi = {std::max(spot.extent_hi.x, w.x), std::max(spot.extent_hi.y, w.y),
                      std::max(spot.extent_hi.z, w.z)};
  }
  return spot;
}

/// The lfs ranking (report.h): query in increasing lower bound, stop when no unqueried item
/// can be in, or join, the top spots; then group.
template <class Query>
std::vector<ThinSpot> rank_by_lfs(std::vector<LfsCandidate> candidates, std::size_t top,
                                  const Lifting& lifting, Query&& query) {
  if (candidates.empty() || top == 0) return {};
  std::sort(candidates.begin(), candidates.end(), [](const LfsCandidate& p, const LfsCandidate& q) {
    return p.lower_bound < q.lower_bound || (p.lower_bound == q.lower_bound && p.item < q.item);
  });
  std::vector<Queried> queried;
  // The lfs of the top-th spot times the grouping factor (infinite while there are fewer
  // spots): an item whose lfs is above it can neither be one of the top spots nor join one.
  // An item added can lower it (a new spot) or raise it (it links two spots that were apart),
  // so the search stops only on a value computed from every item queried so far. Grouping
  // costs a sort of the queried items: while the value is infinite it is redone each time
  // the queried items have doubled.
  constexpr double kNone = std::numeric_limits<double>::infinity();
  double limit = kNone;
  std::size_t grouped_at = 0;
  // Walls and gaps come first and the facets of curves and curved surfaces after them, so
  // the limit is the top-th wall's: with `top` walls found, no facet spot is listed.
  auto top_walls_lfs = [&](const std::vector<LfsGroup>& groups) {
    std::size_t walls = 0;
    for (const LfsGroup& g : groups) {
      if (!queried[g.best].facets && ++walls == top) return g.lfs * kThinGroupFactor;
    }
    return kNone;
  };
  auto regroup = [&] {
    grouped_at = queried.size();
    limit = top_walls_lfs(group_by_pairs(queried));
  };
  for (const LfsCandidate& c : candidates) {
    if (limit == kNone && queried.size() >= std::max<std::size_t>(64, 2 * grouped_at)) regroup();
    if (c.lower_bound > limit) {
      if (queried.size() > grouped_at) regroup();
      if (c.lower_bound > limit) break;
    }
    Queried q{&c, query(c), {}};
    q.keys = lifted_pairs(lifting, q.value);
    q.facets = lifting.facets(q.value, q.keys);
    queried.push_back(std::move(q));
  }
  const std::vector<LfsGroup> groups = group_by_pairs(queried);
  std::vector<ThinSpot> spots;
  bool listed_facets = false;
  for (const bool facets : {false, true}) {
    for (const LfsGroup& g : groups) {
      if (spots.size() < top && queried[g.best].facets == facets) {
        spots.push_back(spot_of_group(g, queried, lifting));
        listed_facets = listed_facets || facets;
      }
    }
  }
  // The smallest lfs of all is always in the report: when it lies between facets and the
  // walls and gaps filled the list, it comes last, one beyond `top`.
  if (!groups.empty() && queried[groups.front().best].facets && !listed_facets) {
    spots.push_back(spot_of_group(groups.front(), queried, lifting));
  }
  return spots;
}

/// Thin walls and gaps first, then the spots that fs_1 explains, each in the order found.
void walls_before_angles(std::vector<ThinSpot>& spots) {
  std::stable_partition(spots.begin(), spots.end(),
                        [](const ThinSpot& s) { return s.measure == ThinMeasure::kLfs; });
}

// The bounds' factors, shrunk by a few ulps-worth so that rounding in the estimate or the
// oracle never prunes an item whose lfs equals the bound.
constexpr double kSlack = 1 - 1e-9;

}  // namespace

std::vector<ThinSpot> find_thin_spots_2d(const Plc2& plc, const std::vector<double>& estimates,
                                         std::size_t top, const ThinOptions& options) {
  std::vector<Candidate> candidates = point_candidates(plc, estimates);
  if (candidates.empty() || top == 0) return {};
  const Oracle oracle(plc);
  auto at_point = [&](std::size_t item) {
    // In 2D lfs = lfs_1 (no faces), so lfs at the point is the whole story (Theorems 1-3).
    return oracle.lfs_at_point(PointId{static_cast<std::uint32_t>(item)});
  };
  if (options.ranking == ThinRanking::kLfs) {
    std::vector<LfsCandidate> lfs_candidates;
    lfs_candidates.reserve(candidates.size());
    for (const Candidate& c : candidates) {
      // Theorem 3: N(q0) <= sqrt(2) lfs(q0).
      const double bound = options.complete ? c.estimate / std::numbers::sqrt2 * kSlack : 0.0;
      lfs_candidates.push_back({c.item, c.location, c.estimate, bound});
    }
    return rank_by_lfs(std::move(lfs_candidates), top, Lifting(plc),
                       [&](const LfsCandidate& c) { return at_point(c.item); });
  }
  return fold_candidates(std::move(candidates), top, [&](ThinSpot& spot) {
    spot.measure = ThinMeasure::kLfs;
    spot.reason = at_point(spot.item);
    return true;
  });
}

std::vector<ThinSpot> find_thin_spots_3d(const Plc3& plc, const std::vector<ThinItem3>& items,
                                         std::size_t top, const ThinOptions& options) {
  std::vector<Candidate> candidates;
  candidates.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const ThinItem3& s = items[i];
    const Point3 mid{0.5 * (s.a.x + s.b.x), 0.5 * (s.a.y + s.b.y), 0.5 * (s.a.z + s.b.z)};
    candidates.push_back({i, mid, distance(s.a, s.b)});
  }
  if (candidates.empty() || top == 0) return {};
  const Oracle oracle(plc);
  if (options.ranking == ThinRanking::kLfs) {
    std::vector<LfsCandidate> lfs_candidates;
    lfs_candidates.reserve(candidates.size());
    for (const Candidate& c : candidates) {
      // Theorem 5: |s| <= 5/3 lfs(s).
      const double bound = options.complete ? c.estimate * 0.6 * kSlack : 0.0;
      lfs_candidates.push_back({c.item, c.location, c.estimate, bound});
    }
    std::vector<ThinSpot> spots =
        rank_by_lfs(std::move(lfs_candidates), top, Lifting(plc), [&](const LfsCandidate& c) {
          return oracle.lfs(items[c.item].a, items[c.item].b);
        });
    for (ThinSpot& spot : spots) {
      spot.segment = items[spot.item].segment;
      spot.end_segment = items[spot.item].end_segment;
    }
    return spots;
  }
  std::vector<ThinSpot> spots = fold_candidates(std::move(candidates), top, [&](ThinSpot& spot) {
    const ThinItem3& s = items[spot.item];
    spot.segment = s.segment;
    spot.end_segment = s.end_segment;
    // lfs says where the model is thin (two disjoint features close together). Theorems 4
    // and 5 bound |s| by fs_1(s) as well, which can be far below lfs near input angles
    // (and, for a non-end subsegment, near the end of its own segment); when it is the
    // smaller one it is the reason the subsegment is short, and the spot says so.
    spot.reason = oracle.lfs(s.a, s.b);
    spot.fs_1 = oracle.fs_1(s.a, s.b, s.end_segment);
    spot.measure = spot.fs_1.value < spot.reason.value ? ThinMeasure::kFs1 : ThinMeasure::kLfs;
    return true;
  });
  walls_before_angles(spots);
  return spots;
}

std::vector<ThinItem3> thin_items_3d(const Estimate3dResult& r) {
  std::vector<ThinItem3> items;
  items.reserve(r.subsegments.size());
  for (const Subsegment3& s : r.subsegments) {
    items.push_back(
        {r.vertices[s.a].p, r.vertices[s.b].p, s.segment, is_end_segment(s.a, s.b, r.input_points)});
  }
  return items;
}

}  // namespace delfs
