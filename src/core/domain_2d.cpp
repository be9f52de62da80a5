// SPDX-License-Identifier: GPL-3.0-or-later
// The domain of a 2D PLC as Triangle's -p defines it (domain_2d.h), traced as the faces
// of the plane graph of the input segments.
//
// Each segment gives two half-edges, each with its face on the left. Around every point
// the outgoing half-edges are sorted counter-clockwise; the half-edge after u->v along
// its face leaves v as the first one clockwise from v->u. The cycles of this "next" are
// the boundary walks of the faces of each connected component alone: one per face of the
// component, and exactly one of them (the walk around the component's outside) bounds no
// bounded face of it. That one is found without any area: at the component's
// lexicographically smallest point every segment leaves to the right (or straight up),
// so the wedge facing -x, left of the half-edge with the largest angle in (-90, 90]
// degrees, is outside.
//
// Components nest without touching (the PLC is valid), so a bounded face of the whole
// input is a bounded face of one component minus the components inside it whose
// innermost enclosing walk it is. Containment is the crossing parity of a ray to +x
// against a walk (a segment walked twice, a dangling one, cancels), with exact
// orientations; the point tested never lies on the walk.
#include "core/domain_2d.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

#include "core/assert.h"
#include "core/predicates.h"

namespace delfs {

namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

class FaceTracer {
 public:
  explicit FaceTracer(const Plc2& plc) : plc_(plc), half_edges_(2 * plc.segments.size()) {
    sort_around_points();
    trace_cycles();
    find_components();
  }

  Domain2d domain() {
    // Faces removed by a hole point (Triangle eats the face holding it).
    std::vector<bool> removed(cycles_.size(), false);
    Domain2d d;
    for (const Point2& hole : plc_.holes) {
      // On a segment or at a point, the face Triangle would eat depends on its point
      // location; none is removed here.
      if (on_input(hole)) continue;
      const std::uint32_t c = innermost_cycle(hole, kNone);
      if (c != kNone) removed[c] = true;
    }
    std::vector<std::uint32_t> face_of_cycle(cycles_.size(), kNone);
    for (std::uint32_t c = 0; c < cycles_.size(); ++c) {
      if (!is_outer_[c] && !removed[c]) {
        face_of_cycle[c] = static_cast<std::uint32_t>(d.faces.size());
        d.faces.emplace_back();
      }
    }
    // The boundary half-edges of each face: its own walk, and the outside walks of the
    // components directly inside it.
    std::vector<std::uint32_t> face_of_half(half_edges_, kNone);
    for (std::uint32_t c = 0; c < cycles_.size(); ++c) {
      if (face_of_cycle[c] != kNone) {
        for (std::uint32_t h : cycles_[c]) face_of_half[h] = face_of_cycle[c];
      }
    }
    for (std::uint32_t k = 0; k < outer_cycle_.size(); ++k) {
      const std::uint32_t c = innermost_cycle(plc_.points[lowest_[k]], k);
      if (c == kNone || face_of_cycle[c] == kNone) continue;
      for (std::uint32_t h : cycles_[outer_cycle_[k]]) face_of_half[h] = face_of_cycle[c];
    }
    for (std::uint32_t v = 0; v < plc_.points.size(); ++v) {
      if (!out_[v].empty()) continue;
      const std::uint32_t c = innermost_cycle(plc_.points[v], kNone);
      if (c != kNone && face_of_cycle[c] != kNone) d.faces[face_of_cycle[c]].points.push_back(PointId{v});
    }
    // A segment with the face on both sides is embedded in it, not a boundary.
    std::vector<bool> embedded(plc_.segments.size(), false);
    for (std::uint32_t s = 0; s < plc_.segments.size(); ++s) {
      const std::uint32_t f = face_of_half[2 * s];
      if (f != kNone && f == face_of_half[2 * s + 1]) {
        embedded[s] = true;
        d.faces[f].embedded.push_back(SegmentId{s});
      }
    }
    std::vector<bool> visited(half_edges_, false);
    for (std::uint32_t h = 0; h < half_edges_; ++h) {
      const std::uint32_t f = face_of_half[h];
      if (f == kNone || embedded[h / 2] || visited[h]) continue;
      std::vector<std::uint32_t> walk;
      std::uint32_t g = h;
      do {
        visited[g] = true;
        walk.push_back(g);
        g = next_skipping(g, embedded);
        DELFS_ASSERT(face_of_half[g] == f);
      } while (g != h);
      for (DomainLoop2d& loop : simple_loops(walk)) {
        if (counter_clockwise(loop)) {
          DELFS_ASSERT(d.faces[f].outer.corners.empty());
          d.faces[f].outer = std::move(loop);
        } else {
          d.faces[f].holes.push_back(std::move(loop));
        }
      }
    }
    for (const DomainFace2d& face : d.faces) DELFS_ASSERT(!face.outer.corners.empty());
    return d;
  }

 private:
  std::uint32_t tail(std::uint32_t h) const {
    const Segment& s = plc_.segments[h / 2];
    return (h % 2 == 0 ? s.a : s.b).value;
  }
  std::uint32_t head(std::uint32_t h) const { return tail(h ^ 1); }
  CPoint2 at(std::uint32_t v) const { return to_cgal(plc_.points[v]); }

  void sort_around_points() {
    out_.assign(plc_.points.size(), {});
    for (std::uint32_t h = 0; h < half_edges_; ++h) out_[tail(h)].push_back(h);
    position_.assign(half_edges_, 0);
    for (std::uint32_t v = 0; v < out_.size(); ++v) {
      const Point2& o = plc_.points[v];
      // Counter-clockwise from direction +x: the upper half-plane [0, 180) degrees first,
      // then by orientation within a half-plane (coordinates compared, never computed).
      auto upper = [&](std::uint32_t h) {
        const Point2& w = plc_.points[head(h)];
        return w.y > o.y || (w.y == o.y && w.x > o.x);
      };
      std::sort(out_[v].begin(), out_[v].end(), [&](std::uint32_t g, std::uint32_t h) {
        const bool ug = upper(g), uh = upper(h);
        if (ug != uh) return ug;
        return CGAL::orientation(at(v), at(head(g)), at(head(h))) == CGAL::LEFT_TURN;
      });
      for (std::uint32_t i = 0; i < out_[v].size(); ++i) position_[out_[v][i]] = i;
    }
  }

  /// The half-edge after h along its face: leaving head(h), the first clockwise from the
  /// reverse of h, passing over the segments marked in `skip`.
  std::uint32_t next_skipping(std::uint32_t h, const std::vector<bool>& skip) const {
    const std::vector<std::uint32_t>& around = out_[head(h)];
    const std::size_t n = around.size();
    std::size_t i = position_[h ^ 1];
    for (std::size_t k = 0; k < n; ++k) {
      i = (i + n - 1) % n;
      if (skip.empty() || !skip[around[i] / 2]) return around[i];
    }
    DELFS_ASSERT(false);
    return h ^ 1;
  }

  void trace_cycles() {
    cycle_of_.assign(half_edges_, kNone);
    const std::vector<bool> none;
    for (std::uint32_t h = 0; h < half_edges_; ++h) {
      if (cycle_of_[h] != kNone) continue;
      const auto c = static_cast<std::uint32_t>(cycles_.size());
      cycles_.emplace_back();
      std::uint32_t g = h;
      do {
        cycle_of_[g] = c;
        cycles_.back().push_back(g);
        g = next_skipping(g, none);
      } while (g != h);
    }
    box_.resize(cycles_.size());
    for (std::uint32_t c = 0; c < cycles_.size(); ++c) {
      Point2 lo = plc_.points[tail(cycles_[c][0])], hi = lo;
      for (std::uint32_t h : cycles_[c]) {
        const Point2& p = plc_.points[tail(h)];
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
      }
      box_[c] = {lo, hi};
    }
  }

  static bool lexicographically_less(const Point2& p, const Point2& q) {
    return p.x < q.x || (p.x == q.x && p.y < q.y);
  }

  void find_components() {
    component_of_cycle_.assign(cycles_.size(), kNone);
    is_outer_.assign(cycles_.size(), false);
    std::vector<std::uint32_t> component(plc_.points.size(), kNone);
    for (std::uint32_t start = 0; start < plc_.points.size(); ++start) {
      if (out_[start].empty() || component[start] != kNone) continue;
      const auto k = static_cast<std::uint32_t>(lowest_.size());
      std::uint32_t lowest = start;
      std::vector<std::uint32_t> stack{start};
      component[start] = k;
      while (!stack.empty()) {
        const std::uint32_t v = stack.back();
        stack.pop_back();
        if (lexicographically_less(plc_.points[v], plc_.points[lowest])) lowest = v;
        for (std::uint32_t h : out_[v]) {
          component_of_cycle_[cycle_of_[h]] = k;
          if (component[head(h)] == kNone) {
            component[head(h)] = k;
            stack.push_back(head(h));
          }
        }
      }
      // The outside walk: at the lowest point, the half-edge of largest angle in
      // (-90, 90] degrees, which is the last of the upper half-plane if there is one.
      const std::vector<std::uint32_t>& around = out_[lowest];
      std::uint32_t outside = around.back();
      for (std::uint32_t h : around) {
        const Point2 &o = plc_.points[lowest], &w = plc_.points[head(h)];
        if (w.y > o.y || (w.y == o.y && w.x > o.x)) outside = h;
      }
      lowest_.push_back(lowest);
      outer_cycle_.push_back(cycle_of_[outside]);
      is_outer_[cycle_of_[outside]] = true;
    }
  }

  /// Crossing parity of the ray from p to +x against the walk `c`; p is on no segment.
  bool inside(const Point2& p, std::uint32_t c) const {
    const auto& [lo, hi] = box_[c];
    if (p.x > hi.x || p.y < lo.y || p.y > hi.y) return false;
    const CPoint2 q = to_cgal(p);
    bool odd = false;
    for (std::uint32_t h : cycles_[c]) {
      const Point2 &a = plc_.points[tail(h)], &b = plc_.points[head(h)];
      if ((a.y > p.y) == (b.y > p.y)) continue;
      const CGAL::Orientation o = CGAL::orientation(to_cgal(a), to_cgal(b), q);
      if (o == (b.y > a.y ? CGAL::LEFT_TURN : CGAL::RIGHT_TURN)) odd = !odd;
    }
    return odd;
  }

  /// The bounded walk innermost around p among the components other than `own`, or kNone
  /// (p is in the unbounded face). Walks around p nest, one per component at most.
  std::uint32_t innermost_cycle(const Point2& p, std::uint32_t own) const {
    std::uint32_t best = kNone;
    for (std::uint32_t c = 0; c < cycles_.size(); ++c) {
      if (is_outer_[c] || component_of_cycle_[c] == own || !inside(p, c)) continue;
      if (best == kNone || inside(plc_.points[lowest_[component_of_cycle_[c]]], best)) best = c;
    }
    return best;
  }

  /// True when p is an input point or lies on an input segment.
  bool on_input(const Point2& p) const {
    for (const Point2& q : plc_.points) {
      if (q.x == p.x && q.y == p.y) return true;
    }
    const CPoint2 q = to_cgal(p);
    for (const Segment& s : plc_.segments) {
      const CPoint2 a = at(s.a.value), b = at(s.b.value);
      if (CGAL::orientation(a, b, q) == CGAL::COLLINEAR &&
          CGAL::collinear_are_ordered_along_line(a, q, b)) {
        return true;
      }
    }
    return false;
  }

  /// A closed walk cut into simple loops where it passes a point twice (a face touching
  /// itself at a point): each loop is closed off when the walk comes back to its start.
  std::vector<DomainLoop2d> simple_loops(const std::vector<std::uint32_t>& walk) const {
    std::vector<DomainLoop2d> loops;
    std::vector<std::uint32_t> stack;
    std::unordered_map<std::uint32_t, std::size_t> position_of_tail;
    auto close = [&](std::size_t from) {
      DomainLoop2d loop;
      for (std::size_t i = from; i < stack.size(); ++i) {
        loop.corners.push_back(PointId{tail(stack[i])});
        loop.segments.push_back(SegmentId{stack[i] / 2});
        position_of_tail.erase(tail(stack[i]));
      }
      stack.resize(from);
      loops.push_back(std::move(loop));
    };
    for (std::uint32_t h : walk) {
      if (auto it = position_of_tail.find(tail(h)); it != position_of_tail.end()) close(it->second);
      position_of_tail[tail(h)] = stack.size();
      stack.push_back(h);
    }
    if (!stack.empty()) close(0);
    return loops;
  }

  /// A simple loop's orientation, at its lexicographically smallest corner (a strictly
  /// convex corner: segments do not overlap).
  bool counter_clockwise(const DomainLoop2d& loop) const {
    const std::size_t n = loop.corners.size();
    std::size_t k = 0;
    for (std::size_t i = 1; i < n; ++i) {
      if (lexicographically_less(plc_.points[loop.corners[i].value], plc_.points[loop.corners[k].value])) k = i;
    }
    return CGAL::orientation(at(loop.corners[(k + n - 1) % n].value), at(loop.corners[k].value),
                             at(loop.corners[(k + 1) % n].value)) == CGAL::LEFT_TURN;
  }

  const Plc2& plc_;
  std::uint32_t half_edges_;
  std::vector<std::vector<std::uint32_t>> out_;  // outgoing half-edges, counter-clockwise
  std::vector<std::uint32_t> position_;          // of each half-edge in out_ of its tail
  std::vector<std::uint32_t> cycle_of_;
  std::vector<std::vector<std::uint32_t>> cycles_;
  std::vector<std::pair<Point2, Point2>> box_;    // of each cycle's points
  std::vector<std::uint32_t> component_of_cycle_;
  std::vector<bool> is_outer_;                   // the walk around its component's outside
  std::vector<std::uint32_t> lowest_;            // each component's smallest point
  std::vector<std::uint32_t> outer_cycle_;       // each component's outside walk
};

}  // namespace

Domain2d domain_2d(const Plc2& plc) { return FaceTracer(plc).domain(); }

}  // namespace delfs
