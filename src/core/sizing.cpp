// SPDX-License-Identifier: GPL-3.0-or-later
// The sizing function of sizing.h: local spacing at every vertex, the target from it and
// the knobs, then the largest g-Lipschitz function below the target along the mesh graph
// (every vertex a source at t(v), an edge of length L costing g L), by rounds of
// relaxations (lipschitz_field).
#include "delfs/sizing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <utility>

#include "core/assert.h"

namespace delfs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// An undirected graph in compressed rows: neighbours of v are adj[start[v] .. start[v+1])
/// (once each from build_graph; build_graph_2d may list one twice).
struct Graph {
  std::vector<std::size_t> start;
  std::vector<std::uint32_t> adj;
};

template <class T>
void free_memory(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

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

/// The local spacing s and h(v) = min over u of t(u) + g d(u, v), with
/// s(v) = spacing_of(v, nearest) for `nearest` v's nearest-neighbour distance in g
/// (infinite without an edge) and t(v) = target_of(s(v)). A vertex without any edge keeps
/// t(v); an infinite t(v) stays infinite only if no neighbour reaches it.
///
/// Any order of the relaxations (h(w) = min(h(w), h(v) + g |vw|), rounded) that ends with
/// none lowering anything, from values at least h and at most s, gives the same values bit
/// for bit: the largest function below s that satisfies them all (rounding is monotone),
/// which every relaxation keeps above and no relaxation can lower. So the order is free
/// for speed. Rounds first. The first visits every vertex in index order: its neighbours'
/// distances give s(v), its value becomes min(s(v), what its neighbours lowered it to),
/// and it relaxes its edges, marking the neighbours already visited that it lowers. Each
/// later round relaxes the edges of the vertices marked in the round before, in index
/// order. A vertex's edges are read in one sweep and its neighbours' values are
/// independent loads, which the processor overlaps, where a heap's pops wait for each
/// other. Most lowerings reach a few edges (2 to 7 rounds on the inputs measured); after
/// kRounds rounds the vertices still marked go on in Dijkstra's order, which bounds the
/// work whatever the mesh.
template <class SpacingOf, class TargetOf>
VertexSizing lipschitz_field(const Graph& g, const std::vector<Point3>& p, SpacingOf spacing_of,
                             TargetOf target_of, double gradation) {
  DELFS_ASSERT(gradation > 0);
  constexpr int kRounds = 32;
  const std::size_t n = p.size();
  // A vertex's position and value side by side: one cache line per neighbour looked at.
  struct alignas(32) Node {
    double x, y, z, h;
  };
  std::vector<Node> node(n);
  for (std::size_t v = 0; v < n; ++v) node[v] = {p[v].x, p[v].y, p[v].z, kInf};
  auto length = [&node](std::uint32_t v, std::uint32_t w) {
    const Node &nv = node[v], &nw = node[w];
    // distance(p[v], p[w]), term for term.
    return std::sqrt((nv.x - nw.x) * (nv.x - nw.x) + (nv.y - nw.y) * (nv.y - nw.y) +
                     (nv.z - nw.z) * (nv.z - nw.z));
  };
  // Relaxes v's edges; lowered(w, value) for each neighbour it lowers.
  auto relax = [&](std::uint32_t v, auto&& lowered) {
    const double hv = node[v].h;
    for (std::size_t k = g.start[v]; k < g.start[v + 1]; ++k) {
      const std::uint32_t w = g.adj[k];
      const double candidate = hv + gradation * length(v, w);
      if (candidate < node[w].h) {
        node[w].h = candidate;
        lowered(w, candidate);
      }
    }
  };
  VertexSizing f;
  f.spacing.resize(n);
  // The next round's vertices are marked, then collected in index order by one scan.
  std::vector<char> marked(n, 0);
  bool any = false;
  for (std::uint32_t v = 0; v < n; ++v) {
    double nearest = kInf;
    for (std::size_t k = g.start[v]; k < g.start[v + 1]; ++k) {
      nearest = std::min(nearest, length(v, g.adj[k]));
    }
    f.spacing[v] = spacing_of(v, nearest);
    node[v].h = std::min(node[v].h, target_of(f.spacing[v]));
    relax(v, [&](std::uint32_t w, double) {
      if (w < v) {
        marked[w] = 1;
        any = true;
      }
    });
  }
  std::vector<std::uint32_t> frontier;
  for (int round = 1; any; ++round) {
    frontier.clear();
    for (std::uint32_t v = 0; v < n; ++v) {
      if (marked[v]) {
        frontier.push_back(v);
        marked[v] = 0;
      }
    }
    if (round == kRounds) break;
    any = false;
    for (const std::uint32_t v : frontier) {
      relax(v, [&](std::uint32_t w, double) {
        marked[w] = 1;
        any = true;
      });
    }
    if (!any) frontier.clear();
  }
  if (!frontier.empty()) {
    // Dijkstra from the vertices whose edges are still to be relaxed; every other value
    // already satisfies its edges.
    using Entry = std::pair<double, std::uint32_t>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    for (const std::uint32_t v : frontier) queue.push({node[v].h, v});
    while (!queue.empty()) {
      const auto [hv, v] = queue.top();
      queue.pop();
      if (hv > node[v].h) continue;  // a stale entry: v was lowered after it was queued
      relax(v, [&](std::uint32_t w, double candidate) { queue.push({candidate, w}); });
    }
  }
  f.sizing.resize(n);
  for (std::size_t v = 0; v < n; ++v) f.sizing[v] = node[v].h;
  return f;
}

Point3 lift(const Point2& p) { return {p.x, p.y, 0}; }

struct Setup {
  std::vector<Point3> points;
  Graph graph;
};

/// A bijection of 64-bit integers that scatters their bits (splitmix64's finalizer).
std::uint64_t mixed(std::uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// The 2D graph without bucketing every edge. Around a vertex v inside a triangulation
/// whose triangles all turn the same way, the vertices that follow v in its triangles are
/// its neighbours, each once: v's row is its successors, one pass to count and one to
/// fill. Where the triangles around v do not close (the hull), the successors miss a
/// neighbour, and the row also takes the predecessors. Such an open vertex is found by the
/// counting pass: the sums of a bijection of v's successors and of its predecessors are
/// equal where the two are the same set, and differ on the hull, where they differ by one
/// neighbour each. The subsegments' ends are added both ways. A row may list a neighbour
/// twice (an open vertex, a subsegment); the spacing (a minimum) and the sizing (a fixed
/// point of the relaxations) read the same values either way.
Graph build_graph_2d(const Estimate2dResult& r) {
  const std::size_t n = r.vertices.size();
  struct Count {
    std::uint64_t difference = 0;  // sum of mixed(successor) - mixed(predecessor)
    std::uint32_t corners = 0;
  };
  std::vector<Count> count(n);
  for (const auto& t : r.triangles) {
    for (int i = 0; i < 3; ++i) {
      Count& c = count[t[i]];
      c.difference += mixed(t[(i + 1) % 3]) - mixed(t[(i + 2) % 3]);
      ++c.corners;
    }
  }
  std::vector<char> open(n);
  Graph g;
  g.start.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) {
    open[v] = count[v].difference != 0;
    g.start[v + 1] = count[v].corners * (open[v] ? 2 : 1);
  }
  free_memory(count);
  for (const Subsegment2& e : r.subsegments) {
    ++g.start[e.a + 1];
    ++g.start[e.b + 1];
  }
  for (std::size_t v = 0; v < n; ++v) g.start[v + 1] += g.start[v];
  g.adj.resize(g.start[n]);
  std::vector<std::size_t> fill(g.start.begin(), g.start.end() - 1);
  for (const auto& t : r.triangles) {
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t v = t[i];
      g.adj[fill[v]++] = t[(i + 1) % 3];
      if (open[v]) g.adj[fill[v]++] = t[(i + 2) % 3];
    }
  }
  for (const Subsegment2& e : r.subsegments) {
    g.adj[fill[e.a]++] = e.b;
    g.adj[fill[e.b]++] = e.a;
  }
  return g;
}

Setup setup_2d(const Estimate2dResult& r) {
  Setup s;
  s.points.reserve(r.vertices.size());
  for (const MeshVertex2& v : r.vertices) s.points.push_back(lift(v.p));
  s.graph = build_graph_2d(r);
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

/// 3D: s(v) from v's nearest-neighbour distance. A vertex on a segment: its shortest
/// incident subsegment (Theorems 4-5 bound it; the nearest neighbour may be a Step 2b face
/// vertex, which no theorem bounds below); an isolated input point of a flat result without
/// tetrahedra: N(q0) from the run.
auto spacing_rule_3d(const Estimate3dResult& r, const Setup& s) {
  std::vector<double> on_segment(r.vertices.size(), kInf);
  for (const Subsegment3& e : r.subsegments) {
    const double len = distance(s.points[e.a], s.points[e.b]);
    on_segment[e.a] = std::min(on_segment[e.a], len);
    on_segment[e.b] = std::min(on_segment[e.b], len);
  }
  return [&r, on_segment = std::move(on_segment)](std::uint32_t v, double nearest) {
    if (std::isfinite(on_segment[v])) return on_segment[v];
    if (!std::isfinite(nearest) && v < r.nearest_distance.size()) return r.nearest_distance[v];
    return nearest;
  };
}

/// 2D: N(q0) from the run is the same number for every input point (its nearest neighbour
/// is a Delaunay neighbour); taking it keeps the estimate bit for bit.
auto spacing_rule_2d(const Estimate2dResult& r) {
  return [&r](std::uint32_t v, double nearest) {
    return v < r.nearest_distance.size() ? r.nearest_distance[v] : nearest;
  };
}

template <class SpacingOf>
std::vector<double> spacing_by(const Setup& s, SpacingOf spacing_of) {
  std::vector<double> spacing = nearest_neighbour(s.graph, s.points);
  for (std::uint32_t v = 0; v < spacing.size(); ++v) spacing[v] = spacing_of(v, spacing[v]);
  return spacing;
}

/// t(v) = clamp(size_scale k s(v), hmin, hmax) (sizing.h, definition 3); an infinite s
/// (a vertex without neighbours) gives hmax, or infinity without one.
auto target_rule(const SizeOptions& o, double k) {
  const double scale = o.size_scale * k;
  const double hi = o.hmax > 0 ? o.hmax : kInf;
  const double lo = o.hmin;
  return [scale, lo, hi](double s) { return std::clamp(scale * s, lo, hi); };
}

}  // namespace

std::vector<double> local_spacing_2d(const Estimate2dResult& r) {
  return spacing_by(setup_2d(r), spacing_rule_2d(r));
}

std::vector<double> local_spacing_3d(const Estimate3dResult& r) {
  const Setup s = setup_3d(r);
  return spacing_by(s, spacing_rule_3d(r, s));
}

std::string size_options_error(const SizeOptions& o) {
  std::ostringstream m;
  if (!(o.size_scale > 0) || !std::isfinite(o.size_scale)) {
    m << "the size scale must be a positive number, not " << o.size_scale << ".";
  } else if (!(o.gradation > 0) || !std::isfinite(o.gradation)) {
    m << "the gradation must be a positive number, not " << o.gradation << ".";
  } else if (!(o.hmin >= 0) || !std::isfinite(o.hmin)) {
    m << "hmin must be a number at least 0, not " << o.hmin << ".";
  } else if (!(o.hmax >= 0) || !std::isfinite(o.hmax)) {
    m << "hmax must be a number at least 0 (0: no bound), not " << o.hmax << ".";
  } else if (o.hmax > 0 && o.hmax < o.hmin) {
    m << "hmax (" << o.hmax << ") is below hmin (" << o.hmin << ").";
  }
  return m.str();
}

double estimate_factor_3d(const Estimate3dResult& r) {
  return r.step2a == Step2aSplit::kHalves ? 2.0 : 4.0;
}

VertexSizing vertex_sizing_2d(const Estimate2dResult& r, const SizeOptions& o) {
  DELFS_ASSERT(size_options_error(o).empty());
  const Setup s = setup_2d(r);
  return lipschitz_field(s.graph, s.points, spacing_rule_2d(r), target_rule(o, 1.0), o.gradation);
}

VertexSizing vertex_sizing_3d(const Estimate3dResult& r, const SizeOptions& o) {
  DELFS_ASSERT(size_options_error(o).empty());
  const Setup s = setup_3d(r);
  return lipschitz_field(s.graph, s.points, spacing_rule_3d(r, s),
                         target_rule(o, estimate_factor_3d(r)), o.gradation);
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
