// SPDX-License-Identifier: GPL-3.0-or-later
// delfs::SizingField (sizing.h): h at any point. Checked against computations of its own
// written here: at the final vertices the files' h exactly; inside the result's own
// triangles and tetrahedra (found by brute force with exact predicates) the barycentric
// interpolation; outside them the gradation rule min over u of h(u) + g |u - x| over every
// vertex. Then the batch call, threads racing the lazy build, from_vertices, degenerate
// vertex sets, non-finite queries, bad arguments and the moved-from field.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <latch>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/examples.h"
#include "delfs/io.h"
#include "delfs/sizing.h"
#include "random_plc.h"
#include "random_plc_3d.h"

namespace delfs {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using testing::Family2d;
using testing::Family3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

Estimate2dResult run_2d(const Plc2& plc) {
  Result<Estimate2dResult> r = estimate_2d(plc);
  EXPECT_TRUE(r.ok()) << plc.source;
  return std::move(*r);
}

Estimate3dResult run_3d(const Plc3& plc) {
  Estimate3dOptions options;
  options.keep_tetrahedra = true;
  Result<Estimate3dResult> r = estimate_3d(plc, options);
  EXPECT_TRUE(r.ok()) << plc.source;
  return std::move(*r);
}

std::vector<Estimate2dResult> results_2d() {
  std::vector<Estimate2dResult> out;
  for (Family2d f : {Family2d::kFan, Family2d::kNearlyTouching, Family2d::kFreePoints, Family2d::kGrid,
                     Family2d::kRandomSegments}) {
    for (std::uint32_t seed = 1; seed <= 2; ++seed) out.push_back(run_2d(testing::random_plc_2d(f, seed)));
  }
  Result<Plc2> comb = read_plc2(std::string(DELFS_SOURCE_DIR) + "/examples/2d/comb.poly");
  EXPECT_TRUE(comb.ok());
  out.push_back(run_2d(*comb));
  return out;
}

std::vector<Estimate3dResult> results_3d() {
  std::vector<Estimate3dResult> out;
  // Seeds that give a few hundred to a few thousand vertices (the brute-force location
  // below is linear in the tetrahedra).
  for (const auto& [f, seed] : std::vector<std::pair<Family3d, std::uint32_t>>{{Family3d::kDihedral, 3},
                                                                               {Family3d::kParallel, 1},
                                                                               {Family3d::kNonConvex, 1},
                                                                               {Family3d::kHoles, 1},
                                                                               {Family3d::kFreeSegments, 1}}) {
    out.push_back(run_3d(testing::random_plc_3d(f, seed)));
  }
  for (const char* name : {"pyramid", "nonconvex"}) out.push_back(run_3d(*paper_example(name)));
  return out;
}

const std::vector<Estimate2dResult>& all_2d() {
  static const std::vector<Estimate2dResult> r = results_2d();
  return r;
}
const std::vector<Estimate3dResult>& all_3d() {
  static const std::vector<Estimate3dResult> r = results_3d();
  return r;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

/// Knob sets: the defaults, other scales and gradations, and hmin/hmax that bind (taken
/// from the default sizes' median so that both clamp some vertices).
std::vector<SizeOptions> knob_sets(const std::vector<double>& default_sizing) {
  const double m = median(default_sizing);
  return {SizeOptions{},
          SizeOptions{.size_scale = 1.0, .gradation = 0.2},
          SizeOptions{.size_scale = 0.25, .hmin = 0.5 * m, .hmax = 2 * m, .gradation = 1.0},
          SizeOptions{.size_scale = 2.0, .hmin = m, .hmax = m, .gradation = 3.0}};
}

Point3 point_of(const MeshVertex2& v) { return {v.p.x, v.p.y, 0}; }
Point3 point_of(const MeshVertex3& v) { return v.p; }
K::Point_2 p2(const Point3& p) { return {p.x, p.y}; }
K::Point_3 p3(const Point3& p) { return {p.x, p.y, p.z}; }

template <class Result>
std::vector<Point3> points_of(const Result& r) {
  std::vector<Point3> p;
  for (const auto& v : r.vertices) p.push_back(point_of(v));
  return p;
}

/// The gradation rule by brute force.
double rule(const std::vector<Point3>& p, const std::vector<double>& h, double g, const Point3& x) {
  double best = kInf;
  for (std::size_t v = 0; v < p.size(); ++v) {
    const double dx = p[v].x - x.x, dy = p[v].y - x.y, dz = p[v].z - x.z;
    best = std::min(best, h[v] + g * std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return best;
}

/// Random points in the vertices' bounding box grown by `grow` of its size on every side.
std::vector<Point3> random_points(const std::vector<Point3>& p, int dimension, std::size_t count, double grow,
                                  std::uint32_t seed) {
  Point3 lo = p[0], hi = p[0];
  for (const Point3& q : p) {
    lo = {std::min(lo.x, q.x), std::min(lo.y, q.y), std::min(lo.z, q.z)};
    hi = {std::max(hi.x, q.x), std::max(hi.y, q.y), std::max(hi.z, q.z)};
  }
  const double size = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  auto coordinate = [&](double a, double b) { return a - grow * size + u(rng) * (b - a + 2 * grow * size); };
  std::vector<Point3> out;
  for (std::size_t i = 0; i < count; ++i) {
    out.push_back({coordinate(lo.x, hi.x), coordinate(lo.y, hi.y), dimension == 3 ? coordinate(lo.z, hi.z) : 0});
  }
  return out;
}

/// Random points inside random cells of a mesh (random barycentric weights).
template <std::size_t N>
std::vector<Point3> points_in_cells(const std::vector<Point3>& p, const std::vector<std::array<std::uint32_t, N>>& cells,
                                    std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
  std::exponential_distribution<double> e(1.0);  // normalised: uniform on the simplex
  std::vector<Point3> out;
  for (std::size_t i = 0; i < count; ++i) {
    const auto& c = cells[pick(rng)];
    std::array<double, N> w;
    double sum = 0;
    for (double& v : w) sum += v = e(rng);
    Point3 x;
    for (std::size_t k = 0; k < N; ++k) {
      x.x += w[k] / sum * p[c[k]].x;
      x.y += w[k] / sum * p[c[k]].y;
      x.z += w[k] / sum * p[c[k]].z;
    }
    out.push_back(x);
  }
  return out;
}

/// Where a point is in the result's own mesh: the simplices holding it (exact
/// predicates; several when it is on a shared edge or facet), or none.
struct Found {
  bool inside = false;
  std::vector<std::size_t> cells;
};

Found find_triangle(const Estimate2dResult& r, const Point3& x) {
  Found found;
  for (std::size_t t = 0; t < r.triangles.size(); ++t) {
    const auto& c = r.triangles[t];
    const K::Point_2 a = p2(point_of(r.vertices[c[0]])), b = p2(point_of(r.vertices[c[1]]));
    const K::Point_2 d = p2(point_of(r.vertices[c[2]])), q = p2(x);
    if (CGAL::orientation(a, b, q) != CGAL::RIGHT_TURN && CGAL::orientation(b, d, q) != CGAL::RIGHT_TURN &&
        CGAL::orientation(d, a, q) != CGAL::RIGHT_TURN) {
      found.inside = true;
      found.cells.push_back(t);
    }
  }
  return found;
}

Found find_tetrahedron(const Estimate3dResult& r, const Point3& x) {
  Found found;
  for (std::size_t t = 0; t < r.tetrahedra.size(); ++t) {
    std::array<K::Point_3, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = p3(r.vertices[r.tetrahedra[t][i]].p);
    const CGAL::Orientation o = CGAL::orientation(c[0], c[1], c[2], c[3]);
    bool inside = true;
    for (int i = 0; i < 4 && inside; ++i) {
      std::array<K::Point_3, 4> d = c;
      d[i] = p3(x);
      const CGAL::Orientation oi = CGAL::orientation(d[0], d[1], d[2], d[3]);
      inside = oi == o || oi == CGAL::COPLANAR;
    }
    if (inside) {
      found.inside = true;
      found.cells.push_back(t);
    }
  }
  return found;
}

double det3(double a, double b, double c, double d, double e, double f, double g, double h, double i) {
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

/// The barycentric interpolation in triangle t (Cramer's rule), with a bound on its
/// rounding: the weights' error grows with the coordinates' size times the triangle's
/// size over its area.
std::pair<double, double> interpolated_2d(const Estimate2dResult& r, const std::vector<double>& h, std::size_t t,
                                          const Point3& x) {
  const auto& c = r.triangles[t];
  const Point3 a = point_of(r.vertices[c[0]]), b = point_of(r.vertices[c[1]]), d = point_of(r.vertices[c[2]]);
  const double area2 = (b.x - a.x) * (d.y - a.y) - (d.x - a.x) * (b.y - a.y);
  const double wb = ((x.x - a.x) * (d.y - a.y) - (d.x - a.x) * (x.y - a.y)) / area2;
  const double wd = ((b.x - a.x) * (x.y - a.y) - (x.x - a.x) * (b.y - a.y)) / area2;
  const double wa = 1 - wb - wd;
  const double m = std::max({std::abs(a.x), std::abs(a.y), std::abs(b.x), std::abs(b.y), std::abs(d.x),
                             std::abs(d.y), std::abs(x.x), std::abs(x.y)});
  const double l = std::max({std::hypot(b.x - a.x, b.y - a.y), std::hypot(d.x - a.x, d.y - a.y),
                             std::hypot(d.x - b.x, d.y - b.y)});
  const double hmax = std::max({h[c[0]], h[c[1]], h[c[2]]});
  return {wa * h[c[0]] + wb * h[c[1]] + wd * h[c[2]], 64 * kEps * hmax * (1 + m * l / std::abs(area2))};
}

std::pair<double, double> interpolated_3d(const Estimate3dResult& r, const std::vector<double>& h, std::size_t t,
                                          const Point3& x) {
  const auto& c = r.tetrahedra[t];
  std::array<Point3, 4> p;
  for (int i = 0; i < 4; ++i) p[i] = r.vertices[c[i]].p;
  // det of the 3x3 matrix of rows q - p[0], r - p[0], s - p[0].
  auto volume = [&](const Point3& q, const Point3& rr, const Point3& s) {
    const Point3& o = p[0];
    return det3(q.x - o.x, q.y - o.y, q.z - o.z, rr.x - o.x, rr.y - o.y, rr.z - o.z, s.x - o.x, s.y - o.y,
                s.z - o.z);
  };
  const double v = volume(p[1], p[2], p[3]);
  const std::array<double, 3> w = {volume(x, p[2], p[3]) / v, volume(p[1], x, p[3]) / v, volume(p[1], p[2], x) / v};
  double m = 0, l = 0, hmax = 0;
  for (int i = 0; i < 4; ++i) {
    m = std::max({m, std::abs(p[i].x), std::abs(p[i].y), std::abs(p[i].z)});
    hmax = std::max(hmax, h[c[i]]);
    for (int j = 0; j < i; ++j) {
      l = std::max(l, std::hypot(p[i].x - p[j].x, p[i].y - p[j].y, p[i].z - p[j].z));
    }
  }
  m = std::max({m, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
  const double value = (1 - w[0] - w[1] - w[2]) * h[c[0]] + w[0] * h[c[1]] + w[1] * h[c[2]] + w[2] * h[c[3]];
  return {value, 64 * kEps * hmax * (1 + m * l * l / std::abs(v))};
}

/// The vertices of the cells around cell t that share a facet with it and whose opposite
/// vertex lies on t's circumcircle (2D) or circumsphere (3D): there the Delaunay mesh is
/// not unique, and SizingField's own Delaunay mesh may have split the cavity otherwise.
template <std::size_t N, class OnBoundary>
std::vector<std::uint32_t> cocircular_cavity(const std::vector<std::array<std::uint32_t, N>>& cells, std::size_t t,
                                             OnBoundary on_boundary) {
  std::vector<std::uint32_t> out(cells[t].begin(), cells[t].end());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k == t) continue;
    std::size_t shared = 0;
    std::uint32_t other = 0;
    for (std::uint32_t v : cells[k]) {
      if (std::find(cells[t].begin(), cells[t].end(), v) != cells[t].end()) {
        ++shared;
      } else {
        other = v;
      }
    }
    if (shared == N - 1 && on_boundary(cells[t], other)) out.push_back(other);
  }
  return out;
}

/// Counts of where the sampled points fell.
struct Sampled {
  std::size_t inside = 0, cocircular = 0, outside = 0, flat = 0;
};

// The per-dimension pieces of check_points.
SizingField field_of(const Estimate2dResult& r, const SizeOptions& o) { return SizingField::from_2d(r, o); }
SizingField field_of(const Estimate3dResult& r, const SizeOptions& o) { return SizingField::from_3d(r, o); }
std::vector<double> sizing_of(const Estimate2dResult& r, const SizeOptions& o) { return vertex_sizing_2d(r, o).sizing; }
std::vector<double> sizing_of(const Estimate3dResult& r, const SizeOptions& o) { return vertex_sizing_3d(r, o).sizing; }
const std::vector<std::array<std::uint32_t, 3>>& cells_of(const Estimate2dResult& r) { return r.triangles; }
const std::vector<std::array<std::uint32_t, 4>>& cells_of(const Estimate3dResult& r) { return r.tetrahedra; }
Found find_cells(const Estimate2dResult& r, const Point3& x) { return find_triangle(r, x); }
Found find_cells(const Estimate3dResult& r, const Point3& x) { return find_tetrahedron(r, x); }
std::pair<double, double> interpolated(const Estimate2dResult& r, const std::vector<double>& h, std::size_t t,
                                       const Point3& x) {
  return interpolated_2d(r, h, t, x);
}
std::pair<double, double> interpolated(const Estimate3dResult& r, const std::vector<double>& h, std::size_t t,
                                       const Point3& x) {
  return interpolated_3d(r, h, t, x);
}
/// Is v on the circumcircle (circumsphere) of the cell's corners?
bool on_circumsphere(const std::vector<Point3>& p, const std::array<std::uint32_t, 3>& c, std::uint32_t v) {
  return CGAL::side_of_oriented_circle(p2(p[c[0]]), p2(p[c[1]]), p2(p[c[2]]), p2(p[v])) == CGAL::ON_ORIENTED_BOUNDARY;
}
bool on_circumsphere(const std::vector<Point3>& p, const std::array<std::uint32_t, 4>& c, std::uint32_t v) {
  return CGAL::side_of_oriented_sphere(p3(p[c[0]]), p3(p[c[1]]), p3(p[c[2]]), p3(p[c[3]]), p3(p[v])) ==
         CGAL::ON_ORIENTED_BOUNDARY;
}

/// Samples `count` points around the mesh and `count` inside its cells, and checks h at
/// each: the rule outside the result's cells, the interpolation in the one holding it.
template <class Result>
Sampled check_points(const Result& r, int dimension, const SizeOptions& o, std::size_t count, std::uint32_t seed) {
  const SizingField f = field_of(r, o);
  const std::vector<double> h = sizing_of(r, o);
  const std::vector<Point3> p = points_of(r);
  const auto& cells = cells_of(r);
  Sampled s;
  std::vector<Point3> xs = random_points(p, dimension, count, 0.25, seed);
  for (const Point3& x : points_in_cells(p, cells, count, seed)) xs.push_back(x);
  for (const Point3& x : xs) {
    const double got = f.h(x.x, x.y, x.z);
    const Found found = find_cells(r, x);
    if (!found.inside) {
      ++s.outside;
      const double want = rule(p, h, o.gradation, x);
      EXPECT_NEAR(got, want, 1e-14 * want) << std::setprecision(17) << "at " << x.x << " " << x.y << " " << x.z;
      continue;
    }
    // Any of the cells holding it (the thinnest ones' weights may be 0 / 0 in doubles).
    double want = kNaN;
    bool matched = false;
    for (std::size_t t : found.cells) {
      const auto [value, tolerance] = interpolated(r, h, t, x);
      if (std::isfinite(value) && std::isfinite(tolerance)) want = value;
      matched = matched || std::abs(got - value) <= tolerance;
    }
    if (matched) {
      ++s.inside;
      continue;
    }
    // Every cell holding x flat in doubles (no weights to compare with), or x in a
    // co-circular (co-spherical) cavity, the only place where the Delaunay mesh is not
    // unique and the field's own may have split it otherwise: h between the corners' values.
    std::vector<std::uint32_t> corners;
    if (std::isnan(want)) {
      for (std::size_t t : found.cells) corners.insert(corners.end(), cells[t].begin(), cells[t].end());
      ++s.flat;
    } else {
      corners = cocircular_cavity(cells, found.cells.front(), [&](const auto& c, std::uint32_t v) {
        return on_circumsphere(p, c, v);
      });
      EXPECT_GT(corners.size(), cells[0].size()) << std::setprecision(17) << "at " << x.x << " " << x.y << " "
                                                 << x.z << ": " << got << ", interpolation " << want;
      ++s.cocircular;
    }
    double lo = kInf, hi = 0;
    for (std::uint32_t v : corners) {
      lo = std::min(lo, h[v]);
      hi = std::max(hi, h[v]);
    }
    EXPECT_GE(got, lo * (1 - 1e-15));
    EXPECT_LE(got, hi * (1 + 1e-15));
  }
  return s;
}

TEST(SizingField, AtEveryVertexTheFilesSizeExactly2d) {
  for (const Estimate2dResult& r : all_2d()) {
    for (const SizeOptions& o : knob_sets(vertex_sizing_2d(r).sizing)) {
      const std::vector<double> want = vertex_sizing_2d(r, o).sizing;
      const SizingField f = SizingField::from_2d(r, o);
      EXPECT_EQ(f.dimension(), 2);
      EXPECT_EQ(f.gradation(), o.gradation);
      EXPECT_EQ(f.vertex_sizing(), want);
      for (std::size_t v = 0; v < r.vertices.size(); ++v) {
        ASSERT_EQ(f.h(r.vertices[v].p.x, r.vertices[v].p.y), want[v]) << "vertex " << v;
        // z is ignored in 2D.
        ASSERT_EQ(f.h(r.vertices[v].p.x, r.vertices[v].p.y, 5.0), want[v]) << "vertex " << v;
      }
    }
  }
}

TEST(SizingField, AtEveryVertexTheFilesSizeExactly3d) {
  for (const Estimate3dResult& r : all_3d()) {
    for (const SizeOptions& o : knob_sets(vertex_sizing_3d(r).sizing)) {
      const std::vector<double> want = vertex_sizing_3d(r, o).sizing;
      const SizingField f = SizingField::from_3d(r, o);
      EXPECT_EQ(f.dimension(), 3);
      EXPECT_EQ(f.vertex_sizing(), want);
      for (std::size_t v = 0; v < r.vertices.size(); ++v) {
        const Point3& q = r.vertices[v].p;
        ASSERT_EQ(f.h(q.x, q.y, q.z), want[v]) << "vertex " << v;
      }
    }
  }
}

// The knobs do what sizing.h says at the vertices: hmin and hmax bound h, and a larger
// scale never lowers it.
TEST(SizingField, KnobsBoundTheField) {
  const Estimate2dResult& r = all_2d().front();
  const double m = median(vertex_sizing_2d(r).sizing);
  const SizingField clamped = SizingField::from_2d(r, {.hmin = 0.5 * m, .hmax = 1.5 * m});
  const SizingField plain = SizingField::from_2d(r);
  const SizingField coarse = SizingField::from_2d(r, {.size_scale = 1.0});
  std::size_t raised = 0, lowered = 0;
  for (const Point3& x : random_points(points_of(r), 2, 500, 0.1, 7)) {
    const double h = clamped.h(x.x, x.y);
    const double h0 = plain.h(x.x, x.y);
    EXPECT_LE(coarse.h(x.x, x.y), 2 * h0 * (1 + 1e-15));
    EXPECT_GE(coarse.h(x.x, x.y), h0 * (1 - 1e-15));
    EXPECT_GE(h, 0.5 * m * (1 - 1e-15));
    if (find_triangle(r, x).inside) {
      EXPECT_LE(h, 1.5 * m * (1 + 1e-15));
    }
    raised += h > h0;
    lowered += h < h0;
  }
  EXPECT_GT(raised, 0u);
  EXPECT_GT(lowered, 0u);
}

/// check_points over every result, with two of its knob sets; the counts summed and
/// printed.
template <class Result>
Sampled check_all(const std::vector<Result>& results, int dimension, std::size_t count) {
  Sampled total;
  std::uint32_t seed = 1;
  for (const Result& r : results) {
    EXPECT_FALSE(cells_of(r).empty());
    const std::vector<SizeOptions> knobs = knob_sets(sizing_of(r, {}));
    for (std::size_t k = 0; k < knobs.size(); k += 2) {
      const Sampled s = check_points(r, dimension, knobs[k], count, seed++);
      total.inside += s.inside;
      total.cocircular += s.cocircular;
      total.outside += s.outside;
      total.flat += s.flat;
    }
  }
  std::printf("%dD points: %zu interpolated as in the result's own cell, %zu in a co-circular (co-spherical) "
              "cavity, %zu in a cell flat in doubles, %zu outside\n",
              dimension, total.inside, total.cocircular, total.flat, total.outside);
  EXPECT_LT((total.cocircular + total.flat) * 10, total.inside);
  return total;
}

TEST(SizingField, InsideTheMeshTheInterpolationOutsideTheRule2d) {
  const Sampled total = check_all(all_2d(), 2, 150);
  EXPECT_GT(total.inside, 3000u);
  EXPECT_GT(total.outside, 1500u);
}

TEST(SizingField, InsideTheMeshTheInterpolationOutsideTheRule3d) {
  const Sampled total = check_all(all_3d(), 3, 100);
  EXPECT_GT(total.inside, 1200u);
  EXPECT_GT(total.outside, 1000u);
}

// Far away the rule's squared distances overflow: h is still g times the distance, about.
TEST(SizingField, FarPointsFollowTheRule) {
  const Estimate3dResult& r = all_3d().front();
  const SizingField f = SizingField::from_3d(r);
  for (double far : {1e3, 1e100, 1e200, 1e300}) {
    const double h = f.h(far, -far, 0.5 * far);
    EXPECT_TRUE(std::isfinite(h)) << far;
    EXPECT_NEAR(h / (kDefaultGradation * far * 1.5), 1.0, 1e-2) << far;
  }
  EXPECT_NEAR(f.h(1e308, 1e308, 1e308) / (kDefaultGradation * std::sqrt(3.0) * 1e308), 1.0, 1e-9);
  // 2D ignores z outside the mesh too (the rule measures distances in the plane).
  const SizingField f2 = SizingField::from_2d(all_2d().front());
  for (const Point3& x : random_points(f2.vertices(), 2, 50, 2.0, 61)) {
    EXPECT_EQ(f2.h(x.x, x.y, 5.0), f2.h(x.x, x.y));
    if (!find_triangle(all_2d().front(), x).inside) {
      const double want = rule(f2.vertices(), f2.vertex_sizing(), kDefaultGradation, x);
      EXPECT_NEAR(f2.h(x.x, x.y, 5.0), want, 1e-14 * want);
    }
  }
  // g |x| that is not a double.
  EXPECT_EQ(SizingField::from_vertices(3, {{0, 0, 0}}, {1}, 3).h(1e308, 1e308, 1e308), kInf);
}

template <class Field>
std::vector<double> singles(const Field& f, const std::vector<double>& xyz) {
  const std::size_t d = static_cast<std::size_t>(f.dimension());
  std::vector<double> out;
  for (std::size_t i = 0; i < xyz.size(); i += d) out.push_back(f.h(xyz[i], xyz[i + 1], d == 3 ? xyz[i + 2] : 0));
  return out;
}

/// Query points: vertices, random points in and around the mesh, non-finite ones.
std::vector<double> queries(const std::vector<Point3>& p, int dimension, std::size_t count, std::uint32_t seed) {
  std::vector<double> xyz;
  auto add = [&](const Point3& x) {
    xyz.push_back(x.x);
    xyz.push_back(x.y);
    if (dimension == 3) xyz.push_back(x.z);
  };
  for (std::size_t v = 0; v < p.size(); v += 3) add(p[v]);
  for (const Point3& x : random_points(p, dimension, count, 0.3, seed)) add(x);
  add({kNaN, 0, 0});
  add({0, kInf, 0});
  return xyz;
}

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  }
  return true;
}

TEST(SizingField, BatchIsTheSingleCalls) {
  for (const Estimate2dResult& r : all_2d()) {
    const SizingField f = SizingField::from_2d(r, {.size_scale = 0.7, .gradation = 0.3});
    const std::vector<double> xyz = queries(points_of(r), 2, 300, 11);
    std::vector<double> out(xyz.size() / 2);
    f.h(xyz, out);
    EXPECT_TRUE(same(out, singles(f, xyz)));
    std::vector<double> none;
    f.h(std::span<const double>(), std::span<double>(none));  // no points: nothing
  }
  for (const Estimate3dResult& r : all_3d()) {
    const SizingField f = SizingField::from_3d(r, {.hmin = 1e-3});
    const std::vector<double> xyz = queries(points_of(r), 3, 300, 12);
    std::vector<double> out(xyz.size() / 3);
    f.h(xyz, out);
    EXPECT_TRUE(same(out, singles(f, xyz)));
  }
}

// Eight threads start together on a field never queried (the first queries race the lazy
// build), each querying every point, in its own order, by batch or by single calls.
template <class Field>
void check_threads(const Field& fresh, const Field& reference, const std::vector<double>& xyz) {
  const std::size_t d = static_cast<std::size_t>(reference.dimension());
  const std::size_t n = xyz.size() / d;
  std::vector<double> want(n);
  reference.h(xyz, want);
  constexpr int kThreads = 8;
  std::vector<std::vector<double>> got(kThreads, std::vector<double>(n));
  std::latch start(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      start.arrive_and_wait();
      if (t % 2 == 0) {
        fresh.h(xyz, got[t]);
        return;
      }
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = t % 4 == 1 ? k : n - 1 - k;
        got[t][i] = fresh.h(xyz[i * d], xyz[i * d + 1], d == 3 ? xyz[i * d + 2] : 0);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_TRUE(same(got[t], want)) << "thread " << t;
}

TEST(SizingField, ThreadsRacingTheFirstQueryGetOneThreadsValues) {
  for (std::size_t k = 0; k < 3; ++k) {
    const Estimate2dResult& r = all_2d()[k * 4];
    const std::vector<double> xyz = queries(points_of(r), 2, 2000, 21 + k);
    for (int round = 0; round < 3; ++round) {
      check_threads(SizingField::from_2d(r), SizingField::from_2d(r), xyz);
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const Estimate3dResult& r = all_3d()[k * 2];
    const std::vector<double> xyz = queries(points_of(r), 3, 2000, 31 + k);
    for (int round = 0; round < 3; ++round) {
      check_threads(SizingField::from_3d(r), SizingField::from_3d(r), xyz);
    }
  }
}

TEST(SizingField, FromVerticesIsFromTheResult) {
  const Estimate2dResult& r2 = all_2d()[2];
  const SizeOptions o{.size_scale = 0.3, .gradation = 0.8};
  const SizingField a = SizingField::from_2d(r2, o);
  // 2D ignores z: give it something.
  std::vector<Point3> p = points_of(r2);
  for (Point3& q : p) q.z = 3;
  const SizingField b = SizingField::from_vertices(2, p, vertex_sizing_2d(r2, o).sizing, o.gradation);
  const std::vector<double> xyz2 = queries(points_of(r2), 2, 300, 41);
  EXPECT_TRUE(same(singles(a, xyz2), singles(b, xyz2)));
  for (const Point3& q : b.vertices()) EXPECT_EQ(q.z, 0);

  const Estimate3dResult& r3 = all_3d()[1];
  const SizingField c = SizingField::from_3d(r3, o);
  const SizingField d = SizingField::from_vertices(3, points_of(r3), vertex_sizing_3d(r3, o).sizing, o.gradation);
  const std::vector<double> xyz3 = queries(points_of(r3), 3, 300, 42);
  EXPECT_TRUE(same(singles(c, xyz3), singles(d, xyz3)));
}

TEST(SizingField, HandMadeSimplices) {
  // One triangle: weights (1/2, 1/4, 1/4) at (1/4, 1/4); outside, the rule.
  const SizingField t = SizingField::from_vertices(2, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {1, 2, 3}, 0.5);
  EXPECT_EQ(t.h(0.25, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(t.h(0.1, 0.6), 0.3 * 1 + 0.1 * 2 + 0.6 * 3);
  EXPECT_EQ(t.h(0.5, 0), 1.5);  // on an edge
  EXPECT_EQ(t.h(-1, 0), 1.5);
  EXPECT_DOUBLE_EQ(t.h(0, 3), 1 + 0.5 * 3);  // from vertex 0: 2.5 < 3 + 0.5 * 2
  // On the hull edge from (1, 0) to (0, 1), h is linear along it.
  EXPECT_DOUBLE_EQ(t.h(0.5, 0.5), 2.5);
  // One tetrahedron: weights (0.4, 0.1, 0.2, 0.3) at (0.1, 0.2, 0.3).
  const SizingField s =
      SizingField::from_vertices(3, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {1, 2, 3, 4}, 0.5);
  EXPECT_DOUBLE_EQ(s.h(0.1, 0.2, 0.3), 2.4);
  EXPECT_DOUBLE_EQ(s.h(0, 0.5, 0.5), 3.5);  // on a hull facet's edge
  EXPECT_DOUBLE_EQ(s.h(0.2, 0.2, 0.6), 0.2 * 2 + 0.2 * 3 + 0.6 * 4);  // on the slanted hull facet
  EXPECT_DOUBLE_EQ(s.h(0, 0, -2), 2);
}

// Degenerate vertex sets: no triangle (2D) or tetrahedron (3D). The mesh is the vertices'
// own of lower dimension: exact at the vertices, linear on its edges (triangles), the rule
// off it; finite everywhere.
TEST(SizingField, DegenerateVertexSets) {
  // One vertex.
  const SizingField one2 = SizingField::from_vertices(2, {{1, 2, 0}}, {0.25}, 0.5);
  EXPECT_EQ(one2.h(1, 2), 0.25);
  EXPECT_DOUBLE_EQ(one2.h(4, 6), 0.25 + 0.5 * 5);
  const SizingField one3 = SizingField::from_vertices(3, {{1, 2, 3}}, {0.25}, 2);
  EXPECT_EQ(one3.h(1, 2, 3), 0.25);
  EXPECT_DOUBLE_EQ(one3.h(1, 2, 5), 4.25);
  // Zero sizes are allowed.
  EXPECT_DOUBLE_EQ(SizingField::from_vertices(3, {{0, 0, 0}}, {0}, 1).h(0, 3, 4), 5);
  // Duplicate vertices (the first one's h is at the point).
  const SizingField twice = SizingField::from_vertices(2, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}, {1, 1, 2}, 1);
  EXPECT_EQ(twice.h(0, 0), 1);
  EXPECT_DOUBLE_EQ(twice.h(0.5, 0), 1.5);
  EXPECT_DOUBLE_EQ(twice.h(0, 1), 2);

  // Collinear vertices, hand-made (h need not be g-Lipschitz here: the vertex keeps its own).
  for (int dimension : {2, 3}) {
    const SizingField three =
        SizingField::from_vertices(dimension, {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}}, {1, 3, 1}, 0.5);
    EXPECT_EQ(three.h(1, 1, 0), 3);
    EXPECT_DOUBLE_EQ(three.h(0.5, 0.5, 0), 2);  // on the line
    EXPECT_DOUBLE_EQ(three.h(0.5, 0.6, 0), 1 + 0.5 * std::hypot(0.5, 0.6));
    EXPECT_DOUBLE_EQ(three.h(3, 3, 0), 1 + 0.5 * std::sqrt(2.0));
  }
  // Collinear 2D vertices from a PLC of one segment.
  Plc2 segment;
  segment.points = {{0, 0}, {1, 0.5}};
  segment.segments = {{PointId{0}, PointId{1}}};
  const Estimate2dResult line = run_2d(segment);
  const std::vector<double> h = vertex_sizing_2d(line).sizing;
  const SizingField f = SizingField::from_2d(line);
  for (std::size_t v = 0; v < line.vertices.size(); ++v) {
    EXPECT_EQ(f.h(line.vertices[v].p.x, line.vertices[v].p.y), h[v]);
  }
  const std::vector<Point3> p = points_of(line);
  for (const Point3& x : random_points(p, 2, 200, 0.5, 51)) {
    const double got = f.h(x.x, x.y);
    EXPECT_TRUE(std::isfinite(got));
    EXPECT_NEAR(got, rule(p, h, kDefaultGradation, x), 1e-14 * got);
  }

  // Coplanar 3D vertices: one square face.
  testing::Plc3Builder b;
  b.face({b.point(0, 0, 1), b.point(1, 0, 1), b.point(1, 1, 1), b.point(0, 1, 1)});
  const Estimate3dResult flat = run_3d(b.finish());
  const std::vector<double> h3 = vertex_sizing_3d(flat).sizing;
  const SizingField g = SizingField::from_3d(flat);
  for (std::size_t v = 0; v < flat.vertices.size(); ++v) {
    const Point3& q = flat.vertices[v].p;
    EXPECT_EQ(g.h(q.x, q.y, q.z), h3[v]);
  }
  const std::vector<Point3> p3s = points_of(flat);
  const auto [lo, hi] = std::minmax_element(h3.begin(), h3.end());
  std::size_t in_plane = 0;
  for (Point3 x : random_points(p3s, 3, 200, 0.5, 52)) {
    x.z = 1;
    const double got = g.h(x.x, x.y, x.z);
    EXPECT_TRUE(std::isfinite(got));
    if (x.x >= 0 && x.x <= 1 && x.y >= 0 && x.y <= 1) {
      // In the square: interpolated in a triangle of its vertices.
      EXPECT_GE(got, *lo * (1 - 1e-15));
      EXPECT_LE(got, *hi * (1 + 1e-15));
      ++in_plane;
    } else {
      EXPECT_NEAR(got, rule(p3s, h3, kDefaultGradation, x), 1e-14 * got);
    }
    for (double z : {1.3, -4.0}) {
      x.z = z;
      const double off = g.h(x.x, x.y, x.z);
      EXPECT_NEAR(off, rule(p3s, h3, kDefaultGradation, x), 1e-14 * off);
    }
  }
  EXPECT_GT(in_plane, 50u);
  // Four coplanar vertices off the axes' planes carrying a linear h = 1 + x/2 + y: any
  // triangulation interpolates it exactly.
  const SizingField tilted =
      SizingField::from_vertices(3, {{0, 0, 0}, {2, 0, 2}, {0, 2, 0}, {2, 2, 2}}, {1, 2, 3, 4}, 0.5);
  EXPECT_DOUBLE_EQ(tilted.h(1, 1, 1), 2.5);   // the centre: both diagonals give 2.5
  EXPECT_DOUBLE_EQ(tilted.h(1, 0, 1), 1.5);   // on an edge
  EXPECT_DOUBLE_EQ(tilted.h(1, 0.5, 1), 2);   // inside
  EXPECT_DOUBLE_EQ(tilted.h(0, 0, 1), 1 + 0.5 * 1);  // off the plane: the rule
}

TEST(SizingField, NonFiniteQueriesGiveNaN) {
  const SizingField f2 = SizingField::from_2d(all_2d().front());
  const SizingField f3 = SizingField::from_3d(all_3d().front());
  for (double bad : {kNaN, kInf, -kInf}) {
    EXPECT_TRUE(std::isnan(f2.h(bad, 0.5)));
    EXPECT_TRUE(std::isnan(f2.h(0.5, bad)));
    EXPECT_TRUE(std::isnan(f3.h(bad, 0.5, 0.5)));
    EXPECT_TRUE(std::isnan(f3.h(0.5, bad, 0.5)));
    EXPECT_TRUE(std::isnan(f3.h(0.5, 0.5, bad)));
    EXPECT_TRUE(std::isfinite(f2.h(0.5, 0.5, bad)));  // 2D ignores z
  }
  const SizingField one = SizingField::from_vertices(3, {{0, 0, 0}}, {1}, 1);
  EXPECT_TRUE(std::isnan(one.h(kNaN, 0, 0)));
}

TEST(SizingField, BadArgumentsAreErrors) {
  using V = std::vector<Point3>;
  using H = std::vector<double>;
  EXPECT_THROW(SizingField::from_vertices(1, V{{0, 0, 0}}, H{1}, 0.5), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(2, V{}, H{}, 0.5), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(2, V{{0, 0, 0}}, H{1, 2}, 0.5), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(2, V{{0, 0, 0}}, H{1}, 0), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(2, V{{0, 0, 0}}, H{1}, kNaN), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(3, V{{0, 0, kNaN}}, H{1}, 0.5), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(2, V{{kInf, 0, 0}}, H{1}, 0.5), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(2, V{{0, 0, 0}}, H{-1}, 0.5), std::invalid_argument);
  EXPECT_THROW(SizingField::from_vertices(2, V{{0, 0, 0}}, H{kNaN}, 0.5), std::invalid_argument);
  EXPECT_NO_THROW(SizingField::from_vertices(2, V{{0, 0, kNaN}}, H{1}, 0.5));  // 2D ignores z

  const Estimate2dResult& r = all_2d().front();
  for (const SizeOptions& o : {SizeOptions{.size_scale = 0}, SizeOptions{.hmin = -1}, SizeOptions{.hmin = 2, .hmax = 1},
                               SizeOptions{.gradation = kInf}}) {
    try {
      (void)SizingField::from_2d(r, o);
      ADD_FAILURE() << "accepted " << size_options_error(o);
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), "delfs::SizingField: " + size_options_error(o));
    }
    EXPECT_THROW(SizingField::from_3d(all_3d().front(), o), std::invalid_argument);
  }
  EXPECT_THROW(SizingField::from_2d(Estimate2dResult{}), std::invalid_argument);
  EXPECT_THROW(SizingField::from_3d(Estimate3dResult{}), std::invalid_argument);

  const SizingField f = SizingField::from_2d(r);
  std::vector<double> xyz = {0, 0, 1};
  std::vector<double> out(1);
  EXPECT_THROW(f.h(xyz, out), std::invalid_argument);
}

TEST(SizingField, MovedFromIsAnError) {
  SizingField a = SizingField::from_vertices(2, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {1, 2, 3}, 0.5);
  SizingField b = std::move(a);
  EXPECT_EQ(b.h(0.25, 0.25), 1.75);
  EXPECT_THROW((void)a.h(0.25, 0.25), std::logic_error);
  EXPECT_THROW((void)a.dimension(), std::logic_error);
  EXPECT_THROW((void)a.gradation(), std::logic_error);
  EXPECT_THROW((void)a.vertices(), std::logic_error);
  EXPECT_THROW((void)a.vertex_sizing(), std::logic_error);
  std::vector<double> xy = {0.25, 0.25};
  std::vector<double> out(1);
  EXPECT_THROW(a.h(xy, out), std::logic_error);
  // Assigned again, it works; the moved-from one after move-assignment too is an error.
  a = SizingField::from_vertices(3, {{0, 0, 0}}, {1}, 1);
  EXPECT_EQ(a.h(0, 0, 2), 3);
  SizingField c = SizingField::from_vertices(3, {{0, 0, 0}}, {2}, 1);
  c = std::move(a);
  EXPECT_EQ(c.h(0, 0, 2), 3);
  EXPECT_THROW((void)a.h(0, 0, 0), std::logic_error);
}

}  // namespace
}  // namespace delfs
