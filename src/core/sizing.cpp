// SPDX-License-Identifier: GPL-3.0-or-later
// The sizing function of sizing.h: local spacing at every vertex, then the largest
// g-Lipschitz function below it along the mesh graph (multi-source Dijkstra: every vertex
// is a source at distance s(v), an edge of length L costs g L).
#include "delfs/sizing.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "core/assert.h"

namespace delfs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// An undirected graph in compressed rows: neighbours of v are adj[start[v] .. start[v+1]).
struct Graph {
  std::vector<std::size_t> start;
  std::vector<std::uint32_t> adj;
};

/// The graph of the edges that `for_each_edge(f)` passes to f(a, b), each once however
/// often it is passed (a tetrahedron's edge comes once per tetrahedron around it). It is
/// called twice. Edges are bucketed by their smaller end (counting, not a sort of all of
/// them), each small bucket sorted and made unique, then mirrored into compressed rows:
/// half the memory and a fraction of the time of sorting every (a, b) pair.
template <class ForEachEdge>
Graph build_graph(std::size_t n, ForEachEdge&& for_each_edge) {
  std::vector<std::size_t> first(n + 1, 0);
  for_each_edge([&](std::uint32_t a, std::uint32_t b) {
    if (a != b) ++first[std::min(a, b) + 1];
  });
  for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
  std::vector<std::uint32_t> upper(first[n]);
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for_each_edge([&](std::uint32_t a, std::uint32_t b) {
      if (a != b) upper[fill[std::min(a, b)]++] = std::max(a, b);
    });
  }
  // Each bucket sorted and unique, compacted to the front of `upper`; degrees counted.
  Graph g;
  g.start.assign(n + 1, 0);
  std::size_t kept = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const auto begin = upper.begin() + static_cast<std::ptrdiff_t>(first[v]);
    const auto end = upper.begin() + static_cast<std::ptrdiff_t>(first[v + 1]);
    std::sort(begin, end);
    const auto last = std::unique(begin, end);
    first[v] = kept;
    for (auto it = begin; it != last; ++it) {
      upper[kept++] = *it;
      ++g.start[v + 1];
      ++g.start[*it + 1];
    }
  }
  first[n] = kept;
  upper.resize(kept);
  upper.shrink_to_fit();
  for (std::size_t i = 0; i < n; ++i) g.start[i + 1] += g.start[i];
  g.adj.resize(g.start[n]);
  std::vector<std::size_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t v = 0; v < n; ++v) {
    for (std::size_t k = first[v]; k < first[v + 1]; ++k) {
      g.adj[fill[v]++] = upper[k];
      g.adj[fill[upper[k]]++] = static_cast<std::uint32_t>(v);
    }
  }
  return g;
}

double distance(const Point3& p, const Point3& q) {
  return std::sqrt((p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y) + (p.z - q.z) * (p.z - q.z));
}

std::vector<double> nearest_neighbour(const Graph& g, const std::vector<Point3>& p) {
  std::vector<double> s(p.size(), kInf);
  for (std::size_t v = 0; v < p.size(); ++v) {
    for (std::size_t k = g.start[v]; k < g.start[v + 1]; ++k) {
      s[v] = std::min(s[v], distance(p[v], p[g.adj[k]]));
    }
  }
  return s;
}

/// h(v) = min over u of s(u) + g d(u, v). A vertex without any edge keeps s(v); an
/// infinite s(v) (an isolated vertex) stays infinite only if no neighbour reaches it.
std::vector<double> lipschitz_below(const Graph& g, const std::vector<Point3>& p,
                                    std::vector<double> h, double gradation) {
  DELFS_ASSERT(gradation > 0);
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (std::uint32_t v = 0; v < h.size(); ++v) {
    if (std::isfinite(h[v])) queue.push({h[v], v});
  }
  while (!queue.empty()) {
    const auto [hv, v] = queue.top();
    queue.pop();
    if (hv > h[v]) continue;  // a stale entry: v was lowered after it was queued
    for (std::size_t k = g.start[v]; k < g.start[v + 1]; ++k) {
      const std::uint32_t w = g.adj[k];
      const double candidate = hv + gradation * distance(p[v], p[w]);
      if (candidate < h[w]) {
        h[w] = candidate;
        queue.push({candidate, w});
      }
    }
  }
  return h;
}

Point3 lift(const Point2& p) { return {p.x, p.y, 0}; }

struct Setup {
  std::vector<Point3> points;
  Graph graph;
};

Setup setup_2d(const Estimate2dResult& r) {
  Setup s;
  s.points.reserve(r.vertices.size());
  for (const MeshVertex2& v : r.vertices) s.points.push_back(lift(v.p));
  s.graph = build_graph(r.vertices.size(), [&](auto&& edge) {
    for (const auto& t : r.triangles) {
      for (int i = 0; i < 3; ++i) edge(t[i], t[(i + 1) % 3]);
    }
    for (const Subsegment2& e : r.subsegments) edge(e.a, e.b);
  });
  return s;
}

Setup setup_3d(const Estimate3dResult& r) {
  Setup s;
  s.points.reserve(r.vertices.size());
  for (const MeshVertex3& v : r.vertices) s.points.push_back(v.p);
  s.graph = build_graph(r.vertices.size(), [&](auto&& edge) {
    for (const auto& t : r.tetrahedra) {
      for (int i = 0; i < 4; ++i) {
        for (int j = i + 1; j < 4; ++j) edge(t[i], t[j]);
      }
    }
    for (const FaceTriangle& t : r.face_triangles) {
      for (int i = 0; i < 3; ++i) edge(t.v[i], t.v[(i + 1) % 3]);
    }
    for (const Subsegment3& e : r.subsegments) edge(e.a, e.b);
  });
  return s;
}

std::vector<double> spacing_3d(const Estimate3dResult& r, const Setup& s) {
  std::vector<double> spacing = nearest_neighbour(s.graph, s.points);
  // Vertices on segments: the shortest incident subsegment (Theorems 4-5 bound it; the
  // nearest neighbour may be a Step 2b face vertex, which no theorem bounds below).
  std::vector<double> on_segment(r.vertices.size(), kInf);
  for (const Subsegment3& e : r.subsegments) {
    const double len = distance(s.points[e.a], s.points[e.b]);
    on_segment[e.a] = std::min(on_segment[e.a], len);
    on_segment[e.b] = std::min(on_segment[e.b], len);
  }
  for (std::size_t v = 0; v < spacing.size(); ++v) {
    if (std::isfinite(on_segment[v])) spacing[v] = on_segment[v];
    // An isolated input point of a flat result without tetrahedra: N(q0) from the run.
    if (!std::isfinite(spacing[v]) && v < r.nearest_distance.size()) {
      spacing[v] = r.nearest_distance[v];
    }
  }
  return spacing;
}

std::vector<double> spacing_2d(const Estimate2dResult& r, const Setup& s) {
  std::vector<double> spacing = nearest_neighbour(s.graph, s.points);
  // N(q0) from the run is the same number for every input point (its nearest neighbour
  // is a Delaunay neighbour); taking it keeps the estimate bit for bit.
  for (std::size_t v = 0; v < r.nearest_distance.size() && v < spacing.size(); ++v) {
    spacing[v] = r.nearest_distance[v];
  }
  return spacing;
}

}  // namespace

std::vector<double> local_spacing_2d(const Estimate2dResult& r) {
  return spacing_2d(r, setup_2d(r));
}

std::vector<double> local_spacing_3d(const Estimate3dResult& r) {
  return spacing_3d(r, setup_3d(r));
}

std::vector<double> sizing_2d(const Estimate2dResult& r, double gradation) {
  const Setup s = setup_2d(r);
  return lipschitz_below(s.graph, s.points, spacing_2d(r, s), gradation);
}

std::vector<double> sizing_3d(const Estimate3dResult& r, double gradation) {
  const Setup s = setup_3d(r);
  return lipschitz_below(s.graph, s.points, spacing_3d(r, s), gradation);
}

double sizing_at(const std::vector<Point3>& vertices, const std::vector<double>& h,
                 double gradation, const Point3& x) {
  double best = kInf;
  for (std::size_t v = 0; v < vertices.size() && v < h.size(); ++v) {
    best = std::min(best, h[v] + gradation * distance(vertices[v], x));
  }
  return best;
}

}  // namespace delfs
