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
#include <utility>
#include <vector>

#include "core/assert.h"
#include "delfs/sizing.h"

namespace delfs {

namespace {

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
    // About 4 vertices a cell, at most 2^21 cells.
    const double cells = std::clamp(static_cast<double>(p.size()) / 4.0, 1.0, 2097152.0);
    const double ex = hi_.x - lo_.x, ey = hi_.y - lo_.y, ez = dimension == 3 ? hi_.z - lo_.z : 0;
    const double extent = std::max({ex, ey, ez, 1e-300});
    const double volume = std::max(ex, extent * 1e-6) * std::max(ey, extent * 1e-6) *
                          (dimension == 3 ? std::max(ez, extent * 1e-6) : 1.0);
    const double side = std::pow(volume / cells, 1.0 / dimension);
    auto count = [&](double e) { return static_cast<int>(std::clamp(std::ceil(e / side), 1.0, 4096.0)); };
    n_ = {count(ex), count(ey), dimension == 3 ? count(ez) : 1};
    cell_ = {ex / n_[0], ey / n_[1], dimension == 3 ? ez / n_[2] : 1.0};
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
  const std::vector<double>& h_;
  double g_;
  std::vector<K::Point_3> points_;
  std::unique_ptr<Tree> tree_;
  double h_min_ = 0;
};

/// Barycentric weights of x in the simplex of `corners` (2 to 4 of them, in the simplex's
/// own dimension), clamped at 0 and normalised: x is inside up to rounding.
template <int N>
std::array<double, N> weights(const std::array<Point3, N>& c, const Point3& x) {
  std::array<double, N> w{};
  if constexpr (N == 3) {
    auto area = [](const Point3& a, const Point3& b, const Point3& q) {
      return (b.x - a.x) * (q.y - a.y) - (b.y - a.y) * (q.x - a.x);
    };
    w = {area(c[1], c[2], x), area(c[2], c[0], x), area(c[0], c[1], x)};
  } else {
    auto volume = [](const Point3& a, const Point3& b, const Point3& d, const Point3& q) {
      const double ax = b.x - a.x, ay = b.y - a.y, az = b.z - a.z;
      const double bx = d.x - a.x, by = d.y - a.y, bz = d.z - a.z;
      const double cx = q.x - a.x, cy = q.y - a.y, cz = q.z - a.z;
      return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    };
    w = {volume(c[1], c[2], c[3], x), volume(c[0], c[3], c[2], x), volume(c[0], c[1], c[3], x),
         volume(c[0], c[2], c[1], x)};
  }
  double sum = 0;
  for (double& v : w) {
    v = std::max(v, 0.0);
    sum += v;
  }
  if (!(sum > 0)) {
    for (double& v : w) v = 1.0 / N;
  } else {
    for (double& v : w) v /= sum;
  }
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

  double at(const Point3& x) const {
    std::call_once(built, [this] { build(); });
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || (dimension == 3 && !std::isfinite(x.z))) {
      return std::numeric_limits<double>::quiet_NaN();
    }
    const std::uint32_t near = grid->near(x);
    if (dimension == 2) {
      if (dt2->dimension() < 2) return outside->at(x);
      // A duplicate point (a vertex CGAL merged with an earlier one) has no handle of its own.
      Dt2::Vertex_handle start = handle2[near];
      Dt2::Locate_type lt;
      int li = 0;
      const Dt2::Face_handle f =
          dt2->locate(K::Point_2(x.x, x.y), lt, li, start == Dt2::Vertex_handle() ? Dt2::Face_handle() : start->face());
      if (lt == Dt2::VERTEX) return sizing[f->vertex(li)->info()];
      if (lt == Dt2::OUTSIDE_CONVEX_HULL || lt == Dt2::OUTSIDE_AFFINE_HULL || dt2->is_infinite(f)) {
        return outside->at(x);
      }
      std::array<Point3, 3> c;
      std::array<std::uint32_t, 3> id;
      for (int i = 0; i < 3; ++i) {
        id[i] = f->vertex(i)->info();
        c[i] = {vertices[id[i]].x, vertices[id[i]].y, 0};
      }
      const auto w = weights<3>(c, {x.x, x.y, 0});
      return w[0] * sizing[id[0]] + w[1] * sizing[id[1]] + w[2] * sizing[id[2]];
    }
    if (dt3->dimension() < 3) return outside->at(x);
    Dt3::Vertex_handle start = handle3[near];
    Dt3::Locate_type lt;
    int li = 0, lj = 0;
    const Dt3::Cell_handle c = dt3->locate(K::Point_3(x.x, x.y, x.z), lt, li, lj,
                                           start == Dt3::Vertex_handle() ? Dt3::Cell_handle() : start->cell());
    if (lt == Dt3::VERTEX) return sizing[c->vertex(li)->info()];
    if (lt == Dt3::OUTSIDE_CONVEX_HULL || lt == Dt3::OUTSIDE_AFFINE_HULL || dt3->is_infinite(c)) {
      return outside->at(x);
    }
    std::array<Point3, 4> p;
    std::array<std::uint32_t, 4> id;
    for (int i = 0; i < 4; ++i) {
      id[i] = c->vertex(i)->info();
      p[i] = vertices[id[i]];
    }
    const auto w = weights<4>(p, x);
    return w[0] * sizing[id[0]] + w[1] * sizing[id[1]] + w[2] * sizing[id[2]] + w[3] * sizing[id[3]];
  }
};

SizingField::SizingField(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SizingField::SizingField(SizingField&&) noexcept = default;
SizingField& SizingField::operator=(SizingField&&) noexcept = default;
SizingField::~SizingField() = default;

SizingField SizingField::from_vertices(int dimension, std::vector<Point3> vertices,
                                       std::vector<double> sizing, double gradation) {
  DELFS_ASSERT(dimension == 2 || dimension == 3);
  DELFS_ASSERT(!vertices.empty() && vertices.size() == sizing.size());
  DELFS_ASSERT(gradation > 0);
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

SizingField SizingField::from_2d(const Estimate2dResult& r, const SizeOptions& o) {
  std::vector<Point3> p;
  p.reserve(r.vertices.size());
  for (const MeshVertex2& v : r.vertices) p.push_back({v.p.x, v.p.y, 0});
  return from_vertices(2, std::move(p), vertex_sizing_2d(r, o).sizing, o.gradation);
}

SizingField SizingField::from_3d(const Estimate3dResult& r, const SizeOptions& o) {
  std::vector<Point3> p;
  p.reserve(r.vertices.size());
  for (const MeshVertex3& v : r.vertices) p.push_back(v.p);
  return from_vertices(3, std::move(p), vertex_sizing_3d(r, o).sizing, o.gradation);
}

int SizingField::dimension() const { return impl_->dimension; }
double SizingField::gradation() const { return impl_->gradation; }
const std::vector<Point3>& SizingField::vertices() const { return impl_->vertices; }
const std::vector<double>& SizingField::vertex_sizing() const { return impl_->sizing; }

double SizingField::h(double x, double y, double z) const { return impl_->at({x, y, z}); }

void SizingField::h(std::span<const double> xyz, std::span<double> out) const {
  const std::size_t d = static_cast<std::size_t>(impl_->dimension);
  DELFS_ASSERT(xyz.size() == out.size() * d);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = impl_->at({xyz[i * d], xyz[i * d + 1], d == 3 ? xyz[i * d + 2] : 0.0});
  }
}

}  // namespace delfs
