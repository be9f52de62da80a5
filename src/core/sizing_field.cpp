// SPDX-License-Identifier: GPL-3.0-or-later
// SizingField (sizing.h): h at any point. The vertices' h is the one the files hold
// (sizing.cpp); between them h is interpolated linearly in the Delaunay simplex holding the
// point, and outside the mesh it is the gradation rule's min over u of h(u) + g |u - x|.
//
// Point location is CGAL's Delaunay triangulation of the final vertices, which is the
// result's own mesh (the final mesh is the Delaunay triangulation of all its vertices; on
// co-circular or co-spherical vertices the two may pick other simplices, between which the
// interpolated values differ only inside the degenerate cell). It is built on the first
// query, not by the files' writers, which need h at the vertices only. Walks start from a
// vertex near the query, taken from a uniform grid; CGAL's locate is const and keeps its
// random state on the stack, so concurrent queries share nothing mutable.
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/Orthogonal_incremental_neighbor_search.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/assert.h"
#include "core/vec3.h"
#include "delfs/sizing.h"

namespace delfs {

namespace {

using vec3::cross;
using vec3::dot;
using vec3::squared_distance;
using vec3::squared_norm;
using vec3::sub;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vb2>;
using Dt2 = CGAL::Delaunay_triangulation_2<K, Tds2>;
using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vb3>;
using Dt3 = CGAL::Delaunay_triangulation_3<K, Tds3>;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A uniform grid over the vertices' bounding box, each cell holding one vertex index: one
/// inside it, or (for an empty cell) one of the nearest non-empty cell's, filled in by a
/// breadth-first pass. It gives each walk a start near its point.
class HintGrid {
 public:
  HintGrid(const std::vector<Point3>& p, int dimension) : dimension_(dimension) {
    lo_ = hi_ = p.empty() ? Point3{} : p[0];
    for (const Point3& q : p) {
      lo_ = {std::min(lo_.x, q.x), std::min(lo_.y, q.y), std::min(lo_.z, q.z)};
      hi_ = {std::max(hi_.x, q.x), std::max(hi_.y, q.y), std::max(hi_.z, q.z)};
    }
    // About 4 vertices a cell, at most 2^21 cells. An axis along which the vertices extend
    // less than a cell's side (all of it for one vertex, z for a flat set) gets one cell
    // and no say in the side, so that a flat or collinear set does not get a cell count
    // set by an arbitrary thickness; an extent that overflows, or none, gives one cell.
    const double cells = std::clamp(static_cast<double>(p.size()) / 4.0, 1.0, 2097152.0);
    const std::array<double, 3> extent = {hi_.x - lo_.x, hi_.y - lo_.y, dimension == 3 ? hi_.z - lo_.z : 0.0};
    std::array<bool, 3> spread{};
    for (int i = 0; i < 3; ++i) spread[i] = extent[i] > 0 && std::isfinite(extent[i]);
    double side = kInf;
    for (bool dropped = true; dropped;) {
      double volume = 1;
      int axes = 0;
      for (int i = 0; i < 3; ++i) {
        if (spread[i]) {
          volume *= extent[i];
          ++axes;
        }
      }
      side = axes == 0 ? kInf : std::pow(volume / cells, 1.0 / axes);
      if (!(side > 0) || !std::isfinite(side)) {
        side = kInf;
        break;
      }
      dropped = false;
      for (int i = 0; i < 3; ++i) {
        if (spread[i] && extent[i] < side) {
          spread[i] = false;
          dropped = true;
        }
      }
    }
    for (int i = 0; i < 3; ++i) {
      n_[i] = spread[i] ? static_cast<int>(std::clamp(std::ceil(extent[i] / side), 1.0, 4096.0)) : 1;
      cell_[i] = spread[i] ? extent[i] / n_[i] : 0.0;
    }
    const std::size_t total = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
    hint_.assign(total, kNone);
    std::deque<std::size_t> queue;
    for (std::uint32_t v = 0; v < p.size(); ++v) {
      const std::size_t c = index_of(p[v]);
      if (hint_[c] == kNone) {
        hint_[c] = v;
        queue.push_back(c);
      }
    }
    while (!queue.empty()) {
      const std::size_t c = queue.front();
      queue.pop_front();
      const int i = static_cast<int>(c % n_[0]);
      const int j = static_cast<int>((c / n_[0]) % n_[1]);
      const int k = static_cast<int>(c / (static_cast<std::size_t>(n_[0]) * n_[1]));
      const int step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      for (const auto& d : step) {
        const int a = i + d[0], b = j + d[1], e = k + d[2];
        if (a < 0 || b < 0 || e < 0 || a >= n_[0] || b >= n_[1] || e >= n_[2]) continue;
        const std::size_t w = a + static_cast<std::size_t>(n_[0]) * (b + static_cast<std::size_t>(n_[1]) * e);
        if (hint_[w] == kNone) {
          hint_[w] = hint_[c];
          queue.push_back(w);
        }
      }
    }
  }
  /// A vertex near x (x may be outside the box: the nearest cell's).
  std::uint32_t near(const Point3& x) const { return hint_[index_of(x)]; }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  int axis(double v, double lo, double cell, int n) const {
    if (!(cell > 0)) return 0;
    const double t = (v - lo) / cell;
    if (!(t > 0)) return 0;  // also NaN
    return static_cast<int>(std::min<double>(t, n - 1));
  }
  std::size_t index_of(const Point3& x) const {
    const int i = axis(x.x, lo_.x, cell_[0], n_[0]);
    const int j = axis(x.y, lo_.y, cell_[1], n_[1]);
    const int k = dimension_ == 3 ? axis(x.z, lo_.z, cell_[2], n_[2]) : 0;
    return i + static_cast<std::size_t>(n_[0]) * (j + static_cast<std::size_t>(n_[1]) * k);
  }
  int dimension_;
  Point3 lo_, hi_;
  std::array<int, 3> n_{};
  std::array<double, 3> cell_{};
  std::vector<std::uint32_t> hint_;
};

/// The gradation rule outside the mesh: min over u of h(u) + g |u - x|, exactly, by
/// visiting vertices nearest first (a k-d tree) and stopping once min h + g d can no
/// longer beat the best found.
class OutsideRule {
 public:
  OutsideRule(const std::vector<Point3>& p, const std::vector<double>& h, double g)
      : h_(h), g_(g) {
    std::vector<std::uint32_t> ids(p.size());
    for (std::uint32_t v = 0; v < p.size(); ++v) ids[v] = v;
    points_.reserve(p.size());
    for (const Point3& q : p) points_.emplace_back(q.x, q.y, q.z);
    tree_ = std::make_unique<Tree>(ids.begin(), ids.end(), Splitter(), Traits(map()));
    tree_->build();  // built now: concurrent searches must not build it
    h_min_ = h.empty() ? 0 : *std::min_element(h.begin(), h.end());
  }
  double at(const Point3& x) const {
    double best = kInf;
    Search search(*tree_, K::Point_3(x.x, x.y, x.z), 0.0, true, Distance(map()));
    for (auto it = search.begin(); it != search.end(); ++it) {
      const double d = std::sqrt(it->second);
      if (h_min_ + g_ * d >= best) break;
      best = std::min(best, h_[it->first] + g_ * d);
    }
    if (best < kInf) return best;
    // Every squared distance overflowed (x farther than about 1e154 from every vertex):
    // the distances again, scaled, over all vertices.
    for (std::size_t v = 0; v < points_.size(); ++v) best = std::min(best, h_[v] + g_ * far_distance(points_[v], x));
    return best;
  }

 private:
  using Base = CGAL::Search_traits_3<K>;
  using Map = CGAL::Pointer_property_map<K::Point_3>::const_type;
  using Traits = CGAL::Search_traits_adapter<std::uint32_t, Map, Base>;
  using Search = CGAL::Orthogonal_incremental_neighbor_search<Traits>;
  using Tree = Search::Tree;
  using Splitter = Search::Splitter;
  using Distance = Search::Distance;
  Map map() const { return CGAL::make_property_map(std::as_const(points_)); }
  static double far_distance(const K::Point_3& p, const Point3& x) {
    const double dx = std::abs(p.x() - x.x), dy = std::abs(p.y() - x.y), dz = std::abs(p.z() - x.z);
    const double m = std::max({dx, dy, dz});
    if (!(m > 0) || !std::isfinite(m)) return m;
    return m * std::sqrt((dx / m) * (dx / m) + (dy / m) * (dy / m) + (dz / m) * (dz / m));
  }
  const std::vector<double>& h_;
  double g_;
  std::vector<K::Point_3> points_;
  std::unique_ptr<Tree> tree_;
  double h_min_ = 0;
};

/// Barycentric weights of x in the simplex of `c`: a triangle in the plane z = 0 (N = 3),
/// or in space when `in_space` (a triangle of coplanar vertices; x is taken into its
/// plane), or a tetrahedron (N = 4). Each is the signed area (volume) with x in the
/// corner's place over the whole one (so either orientation will do), clamped at 0 and
/// normalised: x is inside up to rounding. None when the whole area (volume) rounds to 0
/// or the weights are not finite: the simplex is flat in doubles.
template <int N>
std::optional<std::array<double, N>> weights(const std::array<Point3, N>& c, const Point3& x,
                                             bool in_space = false) {
  std::array<double, N> w{};
  if constexpr (N == 3) {
    if (!in_space) {
      auto area = [](const Point3& a, const Point3& b, const Point3& q) {
        return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
      };
      const double whole = area(c[0], c[1], c[2]);
      w = {area(c[1], c[2], x) / whole, area(c[2], c[0], x) / whole, area(c[0], c[1], x) / whole};
    } else {
      // Twice the signed areas as the cross products' components along the normal n.
      const Point3 n = cross(sub(c[1], c[0]), sub(c[2], c[0]));
      auto along_normal = [&n](const Point3& a, const Point3& b, const Point3& q) {
        return dot(n, cross(sub(b, a), sub(q, a)));
      };
      const double whole = squared_norm(n);
      w = {along_normal(c[1], c[2], x) / whole, along_normal(c[2], c[0], x) / whole,
           along_normal(c[0], c[1], x) / whole};
    }
  } else {
    // Six times the signed volume of (a, b, c, d): positive when d is on the side of the
    // plane abc that (b - a) x (c - a) points to, as CGAL's orientation.
    auto volume = [](const Point3& a, const Point3& b, const Point3& c, const Point3& d) {
      return dot(sub(b, a), cross(sub(c, a), sub(d, a)));
    };
    const double whole = volume(c[0], c[1], c[2], c[3]);
    w = {volume(x, c[1], c[2], c[3]) / whole, volume(c[0], x, c[2], c[3]) / whole,
         volume(c[0], c[1], x, c[3]) / whole, volume(c[0], c[1], c[2], x) / whole};
  }
  double sum = 0;
  for (double& v : w) {
    if (!std::isfinite(v)) return std::nullopt;
    v = std::max(v, 0.0);
    sum += v;
  }
  if (!(sum > 0)) return std::nullopt;
  for (double& v : w) v /= sum;
  return w;
}

}  // namespace

struct SizingField::Impl {
  int dimension = 3;
  double gradation = kDefaultGradation;
  std::vector<Point3> vertices;
  std::vector<double> sizing;

  mutable std::once_flag built;
  mutable std::unique_ptr<Dt2> dt2;
  mutable std::unique_ptr<Dt3> dt3;
  mutable std::vector<Dt2::Vertex_handle> handle2;
  mutable std::vector<Dt3::Vertex_handle> handle3;
  mutable std::unique_ptr<HintGrid> grid;
  mutable std::unique_ptr<OutsideRule> outside;

  void build() const {
    grid = std::make_unique<HintGrid>(vertices, dimension);
    outside = std::make_unique<OutsideRule>(vertices, sizing, gradation);
    if (dimension == 2) {
      std::vector<std::pair<K::Point_2, std::uint32_t>> pts;
      pts.reserve(vertices.size());
      for (std::uint32_t v = 0; v < vertices.size(); ++v) pts.push_back({{vertices[v].x, vertices[v].y}, v});
      dt2 = std::make_unique<Dt2>(pts.begin(), pts.end());
      handle2.assign(vertices.size(), Dt2::Vertex_handle());
      for (auto v = dt2->finite_vertices_begin(); v != dt2->finite_vertices_end(); ++v) handle2[v->info()] = v;
    } else {
      std::vector<std::pair<K::Point_3, std::uint32_t>> pts;
      pts.reserve(vertices.size());
      for (std::uint32_t v = 0; v < vertices.size(); ++v) {
        pts.push_back({{vertices[v].x, vertices[v].y, vertices[v].z}, v});
      }
      dt3 = std::make_unique<Dt3>(pts.begin(), pts.end());
      handle3.assign(vertices.size(), Dt3::Vertex_handle());
      for (auto v = dt3->finite_vertices_begin(); v != dt3->finite_vertices_end(); ++v) handle3[v->info()] = v;
    }
  }

  /// h linear along the segment from vertex a to vertex b, at x's projection on it.
  double along(std::uint32_t a, std::uint32_t b, const Point3& x) const {
    const Point3& p = vertices[a];
    const Point3 e = sub(vertices[b], p);
    const double squared_length = squared_norm(e);
    const double t = squared_length > 0 ? std::clamp(dot(sub(x, p), e) / squared_length, 0.0, 1.0) : 0.0;
    return (1 - t) * sizing[a] + t * sizing[b];
  }

  /// h interpolated linearly in the simplex of vertices `id` (a triangle in the plane in
  /// 2D, in space for coplanar 3D vertices, or a tetrahedron). A simplex that is flat in
  /// doubles (its exact orientation is not, or Delaunay would not have it) has no
  /// weights: its largest facet, or its longest edge, holds x up to rounding instead.
  template <int N>
  double interpolate(const std::array<std::uint32_t, N>& id, const Point3& x) const {
    std::array<Point3, N> c;
    for (int i = 0; i < N; ++i) c[i] = vertices[id[i]];
    if (const auto w = weights<N>(c, x, N == 3 && dimension == 3)) {
      double value = 0;
      for (int i = 0; i < N; ++i) value += (*w)[i] * sizing[id[i]];
      return value;
    }
    if constexpr (N == 4) {
      int best = 0;
      double best_area = -1;
      for (int skip = 0; skip < 4; ++skip) {
        const Point3& a = c[(skip + 1) % 4];
        const double area = squared_norm(cross(sub(c[(skip + 2) % 4], a), sub(c[(skip + 3) % 4], a)));
        if (area > best_area) {
          best = skip;
          best_area = area;
        }
      }
      return interpolate<3>({id[(best + 1) % 4], id[(best + 2) % 4], id[(best + 3) % 4]}, x);
    }
    int a = 0, b = 1;
    for (int i = 0; i < N; ++i) {
      for (int j = i + 1; j < N; ++j) {
        if (squared_distance(c[i], c[j]) > squared_distance(c[a], c[b])) {
          a = i;
          b = j;
        }
      }
    }
    return along(id[a], id[b], x);
  }

  double at(Point3 x) const {
    std::call_once(built, [this] { build(); });
    if (dimension == 2) x.z = 0;  // z is ignored, in the gradation rule too
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    const std::uint32_t near = grid->near(x);
    return dimension == 2 ? at_2d(x, near) : at_3d(x, near);
  }

  // Located in the Delaunay mesh. A point on the hull's boundary may be named with an
  // infinite face or cell beside it: it is in the mesh all the same, and h there is
  // linear along the hull edge (or in the hull facet) whichever is named. When the
  // vertices are collinear (or, in 3D, coplanar), the mesh is their lower-dimensional
  // Delaunay mesh: points on its edges (triangles) are interpolated, all others are
  // outside it.
  double at_2d(const Point3& x, std::uint32_t near) const {
    // A duplicate point (a vertex CGAL merged with an earlier one) has no handle of its own.
    if (dt2->dimension() == 0) {  // one point (CGAL's locate names no face then)
      const std::uint32_t v = dt2->finite_vertices_begin()->info();
      return x.x == vertices[v].x && x.y == vertices[v].y ? sizing[v] : outside->at(x);
    }
    const Dt2::Vertex_handle start = handle2[near];
    Dt2::Locate_type lt;
    int li = 0;
    const Dt2::Face_handle f =
        dt2->locate(K::Point_2(x.x, x.y), lt, li, start == Dt2::Vertex_handle() ? Dt2::Face_handle() : start->face());
    if (lt == Dt2::VERTEX) return sizing[f->vertex(li)->info()];
    if (lt == Dt2::OUTSIDE_CONVEX_HULL || lt == Dt2::OUTSIDE_AFFINE_HULL) return outside->at(x);
    if (lt == Dt2::EDGE && (dt2->dimension() == 1 || dt2->is_infinite(f))) {
      return along(f->vertex(Dt2::ccw(li))->info(), f->vertex(Dt2::cw(li))->info(), x);
    }
    return interpolate<3>({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()}, x);
  }

  double at_3d(const Point3& x, std::uint32_t near) const {
    const Dt3::Vertex_handle start = handle3[near];
    Dt3::Locate_type lt;
    int li = 0, lj = 0;
    Dt3::Cell_handle c = dt3->locate(K::Point_3(x.x, x.y, x.z), lt, li, lj,
                                     start == Dt3::Vertex_handle() ? Dt3::Cell_handle() : start->cell());
    if (lt == Dt3::VERTEX) return sizing[c->vertex(li)->info()];
    if (lt == Dt3::OUTSIDE_CONVEX_HULL || lt == Dt3::OUTSIDE_AFFINE_HULL) return outside->at(x);
    if (lt == Dt3::EDGE && (dt3->dimension() < 3 || dt3->is_infinite(c))) {
      return along(c->vertex(li)->info(), c->vertex(lj)->info(), x);
    }
    if (dt3->dimension() == 2) {
      // A point in a triangle of coplanar vertices (a 2D cell: vertices 0, 1, 2).
      DELFS_ASSERT(lt == Dt3::FACET && !dt3->is_infinite(c));
      return interpolate<3>({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info()}, x);
    }
    if (dt3->is_infinite(c)) {
      DELFS_ASSERT(lt == Dt3::FACET);
      c = c->neighbor(li);  // the hull facet's finite cell
    }
    return interpolate<4>({c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(), c->vertex(3)->info()}, x);
  }
};

SizingField::SizingField(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SizingField::SizingField(SizingField&&) noexcept = default;
SizingField& SizingField::operator=(SizingField&&) noexcept = default;
SizingField::~SizingField() = default;

namespace {

// The moved-from state is an error of the caller's, not a crash (every public call in any
// order gives a result or an error).
// (A template so that the private Impl need not be named.)
template <class Impl>
const Impl& checked(const std::unique_ptr<Impl>& impl) {
  if (!impl) throw std::logic_error("delfs::SizingField: this field was moved from; build a new one.");
  return *impl;
}

}  // namespace

SizingField SizingField::from_vertices(int dimension, std::vector<Point3> vertices,
                                       std::vector<double> sizing, double gradation) {
  if (dimension != 2 && dimension != 3) {
    throw std::invalid_argument("delfs::SizingField: the dimension must be 2 or 3, not " +
                                std::to_string(dimension) + ".");
  }
  if (vertices.empty()) throw std::invalid_argument("delfs::SizingField: there are no vertices.");
  if (vertices.size() != sizing.size()) {
    throw std::invalid_argument("delfs::SizingField: " + std::to_string(vertices.size()) + " vertices but " +
                                std::to_string(sizing.size()) + " sizes.");
  }
  if (!(gradation > 0) || !std::isfinite(gradation)) {
    throw std::invalid_argument("delfs::SizingField: " + size_options_error({.gradation = gradation}));
  }
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const Point3& p = vertices[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || (dimension == 3 && !std::isfinite(p.z))) {
      throw std::invalid_argument("delfs::SizingField: vertex " + std::to_string(v) +
                                  " has a coordinate that is not a finite number.");
    }
    if (!(sizing[v] >= 0) || !std::isfinite(sizing[v])) {
      throw std::invalid_argument("delfs::SizingField: the size at vertex " + std::to_string(v) +
                                  " is not a finite number at least 0.");
    }
  }
  auto impl = std::make_unique<Impl>();
  impl->dimension = dimension;
  impl->gradation = gradation;
  impl->vertices = std::move(vertices);
  if (dimension == 2) {
    for (Point3& p : impl->vertices) p.z = 0;
  }
  impl->sizing = std::move(sizing);
  return SizingField(std::move(impl));
}

namespace {

void check_options(const SizeOptions& o, std::size_t vertices) {
  const std::string e = size_options_error(o);
  if (!e.empty()) throw std::invalid_argument("delfs::SizingField: " + e);
  if (vertices == 0) throw std::invalid_argument("delfs::SizingField: the result has no vertices.");
}

}  // namespace

SizingField SizingField::from_2d(const Estimate2dResult& r, const SizeOptions& o) {
  check_options(o, r.vertices.size());
  std::vector<Point3> p;
  p.reserve(r.vertices.size());
  for (const MeshVertex2& v : r.vertices) p.push_back({v.p.x, v.p.y, 0});
  return from_vertices(2, std::move(p), vertex_sizing_2d(r, o).sizing, o.gradation);
}

SizingField SizingField::from_3d(const Estimate3dResult& r, const SizeOptions& o) {
  check_options(o, r.vertices.size());
  std::vector<Point3> p;
  p.reserve(r.vertices.size());
  for (const MeshVertex3& v : r.vertices) p.push_back(v.p);
  return from_vertices(3, std::move(p), vertex_sizing_3d(r, o).sizing, o.gradation);
}

int SizingField::dimension() const { return checked(impl_).dimension; }
double SizingField::gradation() const { return checked(impl_).gradation; }
const std::vector<Point3>& SizingField::vertices() const { return checked(impl_).vertices; }
const std::vector<double>& SizingField::vertex_sizing() const { return checked(impl_).sizing; }

double SizingField::h(double x, double y, double z) const { return checked(impl_).at({x, y, z}); }

void SizingField::h(std::span<const double> xyz, std::span<double> out) const {
  const Impl& impl = checked(impl_);
  const std::size_t d = static_cast<std::size_t>(impl.dimension);
  if (xyz.size() != out.size() * d) {
    throw std::invalid_argument("delfs::SizingField: " + std::to_string(xyz.size()) + " coordinates for " +
                                std::to_string(out.size()) + " points in " + std::to_string(d) + "D.");
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = impl.at({xyz[i * d], xyz[i * d + 1], d == 3 ? xyz[i * d + 2] : 0.0});
  }
}

}  // namespace delfs
