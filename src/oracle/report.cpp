// SPDX-License-Identifier: GPL-3.0-or-later
// Finding the thin spots of a result: the smallest estimates, folded into distinct spots,
// each explained by the oracle's attaining pair of input features (report.h).
#include <algorithm>
#include <cmath>
#include <utility>

#include "delfs/report.h"

namespace delfs {
namespace {

double distance(const Point3& p, const Point3& q) {
  const double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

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

std::vector<ThinSpot> find_thin_spots_2d(const Plc2& plc, const std::vector<double>& estimates,
                                         std::size_t top) {
  std::vector<Candidate> candidates = point_candidates(plc, estimates);
  if (candidates.empty() || top == 0) return {};
  const Oracle oracle(plc);
  return fold_candidates(std::move(candidates), top, [&](ThinSpot& spot) {
    // In 2D lfs = lfs_1 (no faces), so lfs at the point is the whole story (Theorems 1-3).
    spot.measure = ThinMeasure::kLfs;
    spot.reason = oracle.lfs_at_point(PointId{static_cast<std::uint32_t>(spot.item)});
    return true;
  });
}

std::vector<ThinSpot> find_thin_spots_3d(const Plc3& plc, const std::vector<ThinItem3>& items,
                                         std::size_t top) {
  std::vector<Candidate> candidates;
  candidates.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const ThinItem3& s = items[i];
    const Point3 mid{0.5 * (s.a.x + s.b.x), 0.5 * (s.a.y + s.b.y), 0.5 * (s.a.z + s.b.z)};
    candidates.push_back({i, mid, distance(s.a, s.b)});
  }
  if (candidates.empty() || top == 0) return {};
  const Oracle oracle(plc);
  return fold_candidates(std::move(candidates), top, [&](ThinSpot& spot) {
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
