// SPDX-License-Identifier: GPL-3.0-or-later
// NAME.png (picture.h): the scene's surface coloured by the estimate on a log scale, hidden
// surfaces removed per pixel, with a colour bar, the thin spots numbered and a legend.
//
// The surface is drawn by a small z-buffer rasterizer of our own into the pixels of a cairo
// image surface (cairo has no depth test): every triangle is scan-converted at twice the
// picture's resolution in each direction, the nearest one wins each sample, and the samples
// are averaged down, which gives smooth edges. Colours are interpolated in log space (the
// colour map's position, log_scale_position, is linear across a triangle), times a
// two-sided Lambert term (faces have no consistent orientation). The input edges are
// walked sample by sample and darken the samples where they are not behind the surface.
// Cairo then draws the overlays (text, markers, the colour bar's frame and ticks,
// antialiased) and encodes the PNG.
//
// Everything is computed on the scene normalized into [-1, 1]^3 (its box's centre moved to
// 0, divided by half its largest side), so that huge or tiny coordinates draw the same.

#include "io/png_picture.h"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/colour_map.h"

namespace delfs {

namespace {

double dot(const Point3& a, const Point3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Point3 minus(const Point3& a, const Point3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Point3 cross(const Point3& a, const Point3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Point3 times(const Point3& a, double k) { return {a.x * k, a.y * k, a.z * k}; }
double norm(const Point3& a) { return std::sqrt(dot(a, a)); }
Point3 unit_vector(const Point3& a) {
  const double n = norm(a);
  return n > 0 ? times(a, 1 / n) : Point3{0, 0, 1};
}
bool is_finite(const Point3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }
bool is_value(double v) { return std::isfinite(v) && v > 0; }

// How many of the top spots the view chooser tries to show.
constexpr std::size_t kViewSpots = 5;
// Legend lines (the top spots).
constexpr std::size_t kLegendSpots = 5;
// A triangle hides a spot only when it is nearer than this along the view (normalized
// units: a millionth of the scene's half size), so the triangles through it do not.
constexpr double kSightTolerance = 1e-6;
// Picture sides accepted (pixels).
constexpr int kMinSide = 64, kMaxSide = 4096;
const Rgb kNoValueGrey = {150, 150, 150};
const Rgb kBackground = {255, 255, 255};

/// The scene normalized: q = (p - centre) / unit for every vertex with finite coordinates.
struct Normalized {
  Point3 centre;
  double unit = 1;
  std::vector<Point3> q;
  std::vector<char> ok;     // finite coordinates
  std::vector<char> used;   // drawn: on a triangle, an edge or a lone point
  std::vector<std::uint32_t> triangles;  // indices of the drawable triangles
  std::vector<std::uint32_t> edges;      // indices of the drawable edges
  Point3 normalized(const Point3& p) const { return times(minus(p, centre), 1 / unit); }
};

Normalized normalize_scene(const PictureScene& scene) {
  Normalized n;
  const std::size_t count = scene.vertices.size();
  n.ok.assign(count, 0);
  n.used.assign(count, 0);
  for (std::size_t i = 0; i < count; ++i) n.ok[i] = is_finite(scene.vertices[i]) ? 1 : 0;
  auto good = [&](std::uint32_t v) { return v < count && n.ok[v]; };
  for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
    const auto& tri = scene.triangles[t];
    if (!good(tri[0]) || !good(tri[1]) || !good(tri[2])) continue;
    n.triangles.push_back(static_cast<std::uint32_t>(t));
    for (std::uint32_t v : tri) n.used[v] = 1;
  }
  for (std::size_t e = 0; e < scene.edges.size(); ++e) {
    const auto& edge = scene.edges[e];
    if (!good(edge[0]) || !good(edge[1])) continue;
    n.edges.push_back(static_cast<std::uint32_t>(e));
    n.used[edge[0]] = n.used[edge[1]] = 1;
  }
  for (std::uint32_t v : scene.lone_points) {
    if (good(v)) n.used[v] = 1;
  }
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-lo[0], -lo[0], -lo[0]};
  bool any = false;
  for (std::size_t i = 0; i < count; ++i) {
    if (!n.used[i]) continue;
    const Point3& p = scene.vertices[i];
    const double c[3] = {p.x, p.y, p.z};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
    any = true;
  }
  if (any) {
    // Halves first: lo + hi may overflow.
    n.centre = {lo[0] / 2 + hi[0] / 2, lo[1] / 2 + hi[1] / 2, lo[2] / 2 + hi[2] / 2};
    double half = 0;
    for (int k = 0; k < 3; ++k) half = std::max(half, hi[k] / 2 - lo[k] / 2);
    n.unit = half > 0 && std::isfinite(half) ? half : 1;
  }
  n.q.assign(count, Point3{});
  for (std::size_t i = 0; i < count; ++i) {
    if (n.ok[i]) n.q[i] = n.normalized(scene.vertices[i]);
  }
  return n;
}

PictureView view_toward(Point3 toward) {
  PictureView v;
  v.toward = unit_vector(toward);
  // z up on the screen, unless looking (nearly) along z: then y up.
  Point3 up = std::abs(v.toward.z) < 0.99 ? Point3{0, 0, 1} : Point3{0, 1, 0};
  v.up = unit_vector(minus(up, times(v.toward, dot(up, v.toward))));
  v.right = cross(v.up, v.toward);
  return v;
}

PictureView top_view() { return PictureView{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; }

/// The vertices seen from a view: screen coordinates (normalized units) and depth.
struct Projected {
  std::vector<float> x, y, z;
  double min_x = 0, max_x = 0, min_y = 0, max_y = 0;  // box of the used vertices
  bool any = false;
};

Projected project(const Normalized& n, const PictureView& v) {
  Projected p;
  const std::size_t count = n.q.size();
  p.x.resize(count);
  p.y.resize(count);
  p.z.resize(count);
  double lx = std::numeric_limits<double>::infinity(), hx = -lx, ly = lx, hy = -lx;
  for (std::size_t i = 0; i < count; ++i) {
    const Point3& q = n.q[i];
    const double x = dot(q, v.right), y = dot(q, v.up);
    p.x[i] = static_cast<float>(x);
    p.y[i] = static_cast<float>(y);
    p.z[i] = static_cast<float>(dot(q, v.toward));
    if (n.used[i]) {
      lx = std::min(lx, x);
      hx = std::max(hx, x);
      ly = std::min(ly, y);
      hy = std::max(hy, y);
      p.any = true;
    }
  }
  if (p.any) {
    p.min_x = lx;
    p.max_x = hx;
    p.min_y = ly;
    p.max_y = hy;
  }
  return p;
}

/// Which of the first `count` spots no triangle hides (picture_spots_in_sight).
std::vector<bool> spots_in_sight(const PictureScene& scene, const Normalized& n, const PictureView& v,
                                 const Projected& p, std::size_t count) {
  count = std::min(count, scene.spots.size());
  std::vector<bool> seen(count, false);
  struct Open {
    std::size_t k;
    double x, y, z;
  };
  std::vector<Open> open;
  for (std::size_t k = 0; k < count; ++k) {
    if (!is_finite(scene.spots[k].location)) continue;
    const Point3 q = n.normalized(scene.spots[k].location);
    if (!is_finite(q)) continue;
    seen[k] = true;
    open.push_back({k, dot(q, v.right), dot(q, v.up), dot(q, v.toward)});
  }
  // The float box test is a coarse filter (margin for float rounding); the decision is
  // taken in doubles from the normalized coordinates.
  constexpr float kMargin = 1e-5f;
  for (std::uint32_t t : n.triangles) {
    if (open.empty()) break;
    const auto& tri = scene.triangles[t];
    const float x0 = p.x[tri[0]], x1 = p.x[tri[1]], x2 = p.x[tri[2]];
    const float y0 = p.y[tri[0]], y1 = p.y[tri[1]], y2 = p.y[tri[2]];
    const float lx = std::min({x0, x1, x2}) - kMargin, hx = std::max({x0, x1, x2}) + kMargin;
    const float ly = std::min({y0, y1, y2}) - kMargin, hy = std::max({y0, y1, y2}) + kMargin;
    for (std::size_t i = 0; i < open.size();) {
      const Open& s = open[i];
      bool hidden = false;
      if (s.x >= lx && s.x <= hx && s.y >= ly && s.y <= hy) {
        const Point3 &a = n.q[tri[0]], &b = n.q[tri[1]], &c = n.q[tri[2]];
        const double ax = dot(a, v.right), ay = dot(a, v.up), az = dot(a, v.toward);
        const double bx = dot(b, v.right), by = dot(b, v.up), bz = dot(b, v.toward);
        const double cx = dot(c, v.right), cy = dot(c, v.up), cz = dot(c, v.toward);
        const double d = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
        if (d != 0) {
          const double w1 = ((s.x - ax) * (cy - ay) - (cx - ax) * (s.y - ay)) / d;
          const double w2 = ((bx - ax) * (s.y - ay) - (s.x - ax) * (by - ay)) / d;
          const double w0 = 1 - w1 - w2;
          if (w0 >= 0 && w1 >= 0 && w2 >= 0) {
            hidden = w0 * az + w1 * bz + w2 * cz > s.z + kSightTolerance;
          }
        }
      }
      if (hidden) {
        seen[s.k] = false;
        open[i] = open.back();
        open.pop_back();
      } else {
        ++i;
      }
    }
  }
  return seen;
}

/// The directions the view chooser tries: the axes, the diagonals, and a Fibonacci spiral
/// over the sphere, fewer on large scenes (each costs a pass over the triangles).
std::vector<Point3> candidate_directions(std::size_t triangles) {
  std::vector<Point3> d;
  for (int k = 0; k < 3; ++k) {
    for (double s : {1.0, -1.0}) {
      Point3 a{0, 0, 0};
      (k == 0 ? a.x : k == 1 ? a.y : a.z) = s;
      d.push_back(a);
    }
  }
  for (double x : {1.0, -1.0}) {
    for (double y : {1.0, -1.0}) {
      for (double z : {1.0, -1.0}) d.push_back(unit_vector({x, y, z}));
    }
  }
  constexpr double kWork = 6e7;  // triangle visits for the spiral
  const std::size_t spiral =
      std::clamp<std::size_t>(static_cast<std::size_t>(kWork / (static_cast<double>(triangles) + 1)), 10, 48);
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (std::size_t i = 0; i < spiral; ++i) {
    const double z = 1 - (2 * static_cast<double>(i) + 1) / static_cast<double>(spiral);
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const double a = golden * static_cast<double>(i);
    d.push_back({r * std::cos(a), r * std::sin(a), z});
  }
  return d;
}

// The shape of the surface's drawing box, for the chooser's "fills the picture" term.
constexpr double kBoxAspect = 1.35;

double fill_of(const Projected& p) {
  const double w = p.max_x - p.min_x, h = p.max_y - p.min_y;
  if (!(w > 0) || !(h > 0)) return 0;
  const double s = std::min(kBoxAspect / w, 1 / h);
  return w * h * s * s / kBoxAspect;
}

PictureView choose_view(const PictureScene& scene, const Normalized& n) {
  if (scene.dimension == 2) return top_view();
  if (scene.spots.empty()) return view_toward({1, -1, 1});
  const std::size_t top = std::min(kViewSpots, scene.spots.size());
  PictureView best = view_toward({1, -1, 1});
  double best_score = -std::numeric_limits<double>::infinity();
  for (const Point3& d : candidate_directions(n.triangles.size())) {
    const PictureView v = view_toward(d);
    const Projected p = project(n, v);
    const std::vector<bool> seen = spots_in_sight(scene, n, v, p, top);
    double in_sight = 0;
    for (bool s : seen) in_sight += s ? 1 : 0;
    const double oblique = 1 - std::max({std::abs(v.toward.x), std::abs(v.toward.y), std::abs(v.toward.z)});
    // Spot 1 in sight above all; then, weighed together: the share of the top five in
    // sight (0.2 each), an oblique view that shows three sides of a box (up to 0.63), the
    // picture filled (up to 0.5), from above rather than below (+-0.3). Oblique outweighs
    // one more spot in sight: the inset shows spot 1 close up anyway.
    const double score = (seen[0] ? 8.0 : 0.0) + in_sight / static_cast<double>(top) + 0.5 * fill_of(p) +
                         0.3 * v.toward.z + 1.5 * oblique;
    if (score > best_score) {
      best_score = score;
      best = v;
    }
  }
  return best;
}

/// Where the parts of the picture go.
struct Layout {
  int width = 0, height = 0;            // the picture
  int left = 0, top = 0, box_width = 0, box_height = 0;  // the surface's box
  int bar_x = 0, bar_y = 0, bar_width = 0, bar_height = 0;
  int legend_y = 0;                     // first legend line's baseline
  bool roomy = true;                    // false: a tiny picture, overlays over the surface
};

Layout layout_for(const PictureScene& scene, const PngOptions& options) {
  Layout l;
  l.width = options.width;
  l.height = options.height;
  const std::size_t legend = std::min(kLegendSpots, scene.spots.size());
  const int title = 48;
  const int right = 160;
  const int axes_left = scene.dimension == 2 ? 70 : 12;
  const int axes_bottom = scene.dimension == 2 ? 40 : 12;
  const int legend_height = legend > 0 ? 12 + 18 * static_cast<int>(legend) : 0;
  l.roomy = l.width >= 360 && l.height >= 280;
  if (l.roomy) {
    l.left = axes_left;
    l.top = title;
    l.box_width = l.width - axes_left - right;
    l.box_height = l.height - title - axes_bottom - legend_height;
    if (l.box_height < 100) l.roomy = false;
  }
  if (!l.roomy) {
    l.left = 0;
    l.top = 0;
    l.box_width = l.width;
    l.box_height = l.height;
  }
  l.bar_width = std::max(8, std::min(22, l.width / 40));
  l.bar_x = l.roomy ? l.width - right + 44 : l.width - l.bar_width - 4;
  l.bar_y = l.roomy ? l.top + 44 : 4;
  l.bar_height = std::max(8, (l.roomy ? l.top + l.box_height - 40 : l.height - 4) - l.bar_y);
  l.legend_y = l.top + l.box_height + axes_bottom + 18;
  return l;
}

PictureFrame frame_for(const Normalized& n, const PictureView& v, const Projected& p, const Layout& l) {
  PictureFrame f;
  f.view = v;
  f.centre = n.centre;
  f.left = l.left;
  f.top = l.top;
  f.width = l.box_width;
  f.height = l.box_height;
  double w = p.any ? p.max_x - p.min_x : 0, h = p.any ? p.max_y - p.min_y : 0;
  const double cx = p.any ? (p.min_x + p.max_x) / 2 : 0, cy = p.any ? (p.min_y + p.max_y) / 2 : 0;
  // 4% of margin on the tighter side; a point or a line segment gets a scale from the box.
  double s;
  if (w > 0 && h > 0) {
    s = std::min(l.box_width / w, l.box_height / h);
  } else if (w > 0 || h > 0) {
    s = std::min(l.box_width, l.box_height) / std::max(w, h);
  } else {
    s = std::min(l.box_width, l.box_height) / 2.0;
  }
  s *= 0.92;
  f.unit = n.unit;
  f.pixels = s;
  f.scale = s / n.unit;
  f.origin_x = l.left + l.box_width / 2.0 - cx * s;
  f.origin_y = l.top + l.box_height / 2.0 + cy * s;
  return f;
}

// --- the surface in pixels ---

/// The supersampled buffers of the surface's box.
struct Samples {
  int factor = 2;
  int width = 0, height = 0;
  std::vector<float> depth;  // toward the camera (normalized units); -inf: background
  std::vector<float> position;  // colour map position, < 0: no value (grey)
  std::vector<float> shade;
  std::vector<std::uint8_t> edge;
};

/// The colour map positions of the vertices (NaN: no value), and the scale's ends.
struct Scale {
  bool any = false;   // some value to colour by
  bool equal = false; // all values the same: the scale is widened around it
  double lo = 1, hi = 1;
  bool grey = false;  // some drawn triangle has no value
  std::vector<float> position;
};

Scale scale_for(const PictureScene& scene, const Normalized& n) {
  Scale s;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  const std::size_t count = std::min(scene.values.size(), scene.vertices.size());
  for (std::size_t i = 0; i < count; ++i) {
    if (!n.used[i] || !is_value(scene.values[i])) continue;
    lo = std::min(lo, scene.values[i]);
    hi = std::max(hi, scene.values[i]);
  }
  s.any = hi > 0;
  if (s.any) {
    s.equal = !(hi > lo * (1 + 1e-9));
    // All equal: the one value in the middle of a scale from half to twice it.
    s.lo = s.equal ? lo / 2 : lo;
    s.hi = s.equal ? lo * 2 : hi;
    if (!(s.hi > s.lo) || !std::isfinite(std::log(s.hi / s.lo))) {
      s.lo = lo;
      s.hi = hi;
      s.equal = true;
    }
  }
  s.position.assign(scene.vertices.size(), std::numeric_limits<float>::quiet_NaN());
  for (std::size_t i = 0; i < count; ++i) {
    if (s.any && is_value(scene.values[i])) {
      s.position[i] = static_cast<float>(s.equal && !(s.hi > s.lo) ? 0.5 : log_scale_position(scene.values[i], s.lo, s.hi));
    }
  }
  return s;
}

/// Scan-converts the triangles into the samples: `sx`, `sy` are the vertices' sample
/// coordinates, `sz` their depth toward the camera.
void rasterize_triangles(Samples& b, const PictureScene& scene, const Normalized& n, const PictureFrame& f,
                         const std::vector<float>& sx, const std::vector<float>& sy, const std::vector<float>& sz,
                         Scale& scale) {
  // Light from near the camera (a little above and left of it), both sides lit.
  const PictureView& v = f.view;
  const Point3 light = unit_vector({v.toward.x + 0.35 * v.up.x - 0.25 * v.right.x,
                                    v.toward.y + 0.35 * v.up.y - 0.25 * v.right.y,
                                    v.toward.z + 0.35 * v.up.z - 0.25 * v.right.z});
  const bool flat = scene.dimension == 2;
  for (std::uint32_t t : n.triangles) {
    auto tri = scene.triangles[t];
    double x0 = sx[tri[0]], y0 = sy[tri[0]], x1 = sx[tri[1]], y1 = sy[tri[1]], x2 = sx[tri[2]], y2 = sy[tri[2]];
    double area = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
    if (!(std::abs(area) > 1e-9)) continue;  // seen edge-on, or of no area
    if (area < 0) {
      std::swap(tri[1], tri[2]);
      std::swap(x1, x2);
      std::swap(y1, y2);
      area = -area;
    }
    const double lx = std::min({x0, x1, x2}), hx = std::max({x0, x1, x2});
    const double ly = std::min({y0, y1, y2}), hy = std::max({y0, y1, y2});
    // Samples at pixel centres (i + 0.5): those inside the box.
    const int i0 = std::max(0, static_cast<int>(std::ceil(std::clamp(lx - 0.5, -1.0, b.width + 1.0))));
    const int i1 = std::min(b.width - 1, static_cast<int>(std::floor(std::clamp(hx - 0.5, -1.0, b.width + 1.0))));
    const int j0 = std::max(0, static_cast<int>(std::ceil(std::clamp(ly - 0.5, -1.0, b.height + 1.0))));
    const int j1 = std::min(b.height - 1, static_cast<int>(std::floor(std::clamp(hy - 0.5, -1.0, b.height + 1.0))));
    if (i0 > i1 || j0 > j1) continue;
    const double z0 = sz[tri[0]], z1 = sz[tri[1]], z2 = sz[tri[2]];
    const float c0 = scale.position[tri[0]], c1 = scale.position[tri[1]], c2 = scale.position[tri[2]];
    const bool grey = std::isnan(c0) || std::isnan(c1) || std::isnan(c2);
    if (grey) scale.grey = true;
    float shade = 1;
    if (!flat) {
      const Point3 normal = unit_vector(cross(minus(n.q[tri[1]], n.q[tri[0]]), minus(n.q[tri[2]], n.q[tri[0]])));
      shade = static_cast<float>(0.45 + 0.55 * std::abs(dot(normal, light)));
    }
    const double inv = 1 / area;
    // Edge functions: w0 for the edge opposite vertex 0, and so on; w0 + w1 + w2 = area.
    const double a0 = -(y2 - y1), a1 = -(y0 - y2), a2 = -(y1 - y0);
    for (int j = j0; j <= j1; ++j) {
      const double py = j + 0.5, px = i0 + 0.5;
      double w0 = (x2 - x1) * (py - y1) - (y2 - y1) * (px - x1);
      double w1 = (x0 - x2) * (py - y2) - (y0 - y2) * (px - x2);
      double w2 = (x1 - x0) * (py - y0) - (y1 - y0) * (px - x0);
      std::size_t idx = static_cast<std::size_t>(j) * static_cast<std::size_t>(b.width) + static_cast<std::size_t>(i0);
      for (int i = i0; i <= i1; ++i, ++idx, w0 += a0, w1 += a1, w2 += a2) {
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = static_cast<float>((w0 * z0 + w1 * z1 + w2 * z2) * inv);
        if (!(z > b.depth[idx])) continue;
        b.depth[idx] = z;
        b.position[idx] = grey ? -1.0f : static_cast<float>((w0 * c0 + w1 * c1 + w2 * c2) * inv);
        b.shade[idx] = shade;
      }
    }
  }
}

/// Marks the samples of the input edges not behind the surface (3D).
void rasterize_edges(Samples& b, const PictureScene& scene, const Normalized& n, const std::vector<float>& sx,
                     const std::vector<float>& sy, const std::vector<float>& sz, double samples_per_unit) {
  // An edge lies on the surface: its depth matches the surface's up to the change of depth
  // across a few samples; nearer than that behind a face, it is hidden.
  const float tolerance = static_cast<float>(3.0 / samples_per_unit);
  const int limit = 4 * (b.width + b.height);
  // Real edges are short and few cross the picture; a budget of steps keeps a scene of
  // millions of long edges from taking minutes (the edges past it are not drawn).
  std::int64_t budget = std::int64_t{64} * 1000 * 1000;
  for (std::uint32_t e : n.edges) {
    if (budget <= 0) break;
    const auto& edge = scene.edges[e];
    const double x0 = sx[edge[0]], y0 = sy[edge[0]], x1 = sx[edge[1]], y1 = sy[edge[1]];
    const double z0 = sz[edge[0]], z1 = sz[edge[1]];
    if (std::max(x0, x1) < 0 || std::min(x0, x1) > b.width || std::max(y0, y1) < 0 || std::min(y0, y1) > b.height) {
      continue;
    }
    const int steps = std::min(limit, static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
    budget -= steps + 1;
    for (int k = 0; k <= steps; ++k) {
      const double f = steps > 0 ? static_cast<double>(k) / steps : 0;
      const double x = x0 + f * (x1 - x0), y = y0 + f * (y1 - y0);
      if (x < 0 || y < 0 || x >= b.width || y >= b.height) continue;
      const std::size_t idx = static_cast<std::size_t>(y) * static_cast<std::size_t>(b.width) + static_cast<std::size_t>(x);
      const float z = static_cast<float>(z0 + f * (z1 - z0));
      if (z >= b.depth[idx] - tolerance) b.edge[idx] = 1;
    }
  }
}

/// Averages the samples down into the frame's box of `pixels` (cairo RGB24).
void resolve(const Samples& b, unsigned char* pixels, int stride, const PictureFrame& l) {
  const int f = b.factor;
  for (int py = 0; py < l.height; ++py) {
    auto* row = reinterpret_cast<std::uint32_t*>(pixels + static_cast<std::size_t>(l.top + py) * static_cast<std::size_t>(stride));
    for (int px = 0; px < l.width; ++px) {
      double acc[3] = {0, 0, 0};
      for (int dy = 0; dy < f; ++dy) {
        for (int dx = 0; dx < f; ++dx) {
          const std::size_t idx = static_cast<std::size_t>(py * f + dy) * static_cast<std::size_t>(b.width) +
                                  static_cast<std::size_t>(px * f + dx);
          double c[3];
          if (b.depth[idx] == -std::numeric_limits<float>::infinity()) {
            for (int k = 0; k < 3; ++k) c[k] = kBackground[k];
          } else {
            const Rgb rgb = b.position[idx] < 0 ? kNoValueGrey : thin_colour(b.position[idx]);
            for (int k = 0; k < 3; ++k) c[k] = rgb[k] * b.shade[idx];
          }
          if (b.edge[idx]) {
            for (double& ck : c) ck *= 0.15;
          }
          for (int k = 0; k < 3; ++k) acc[k] += c[k];
        }
      }
      const double inv = 1.0 / (f * f);
      const auto r = static_cast<std::uint32_t>(std::lround(acc[0] * inv));
      const auto g = static_cast<std::uint32_t>(std::lround(acc[1] * inv));
      const auto bl = static_cast<std::uint32_t>(std::lround(acc[2] * inv));
      row[l.left + px] = 0xff000000u | (r << 16) | (g << 8) | bl;
    }
  }
}

/// Draws the surface into the frame's box of `pixels`, supersampled (2 x 2 per pixel,
/// 1 x 1 on very large pictures); depths are measured from `depth_origin` (normalized).
void draw_surface(unsigned char* pixels, int stride, const PictureFrame& frame, double depth_origin,
                  const PictureScene& scene, const Normalized& n, Scale& scale) {
  Samples samples;
  samples.factor = static_cast<long>(frame.width) * frame.height > 4'000'000 ? 1 : 2;
  samples.width = frame.width * samples.factor;
  samples.height = frame.height * samples.factor;
  const std::size_t sample_count = static_cast<std::size_t>(samples.width) * static_cast<std::size_t>(samples.height);
  samples.depth.assign(sample_count, -std::numeric_limits<float>::infinity());
  samples.position.assign(sample_count, 0);
  samples.shade.assign(sample_count, 1);
  samples.edge.assign(sample_count, 0);
  // Sample coordinates of the vertices, and their depth from the depth of the box's centre
  // (in doubles, then rounded: an inset enlarged many times keeps its precision).
  const double samples_per_unit = frame.pixels * samples.factor;  // per normalized unit
  const double cx = (frame.left + frame.width / 2.0 - frame.origin_x) / frame.pixels;
  const double cy = (frame.origin_y - frame.top - frame.height / 2.0) / frame.pixels;
  std::vector<float> sx(n.q.size()), sy(n.q.size()), sz(n.q.size());
  for (std::size_t i = 0; i < n.q.size(); ++i) {
    sx[i] = static_cast<float>(samples.width / 2.0 + (dot(n.q[i], frame.view.right) - cx) * samples_per_unit);
    sy[i] = static_cast<float>(samples.height / 2.0 - (dot(n.q[i], frame.view.up) - cy) * samples_per_unit);
    sz[i] = static_cast<float>(dot(n.q[i], frame.view.toward) - depth_origin);
  }
  rasterize_triangles(samples, scene, n, frame, sx, sy, sz, scale);
  if (scene.dimension != 2) rasterize_edges(samples, scene, n, sx, sy, sz, samples_per_unit);
  resolve(samples, pixels, stride, frame);
}

/// picture_inset (png_picture.h): a square, 0.4 of the surface box's smaller side.
std::optional<PictureFrame> inset_for(const PictureScene& scene, const Normalized& n, const PictureFrame& main,
                                      const Projected& p, const Layout& l) {
  if (!l.roomy || scene.spots.empty() || std::min(l.box_width, l.box_height) < 240) return std::nullopt;
  const PictureSpot& spot = scene.spots.front();
  if (!is_finite(spot.location)) return std::nullopt;
  const Point3 q = n.normalized(spot.location);
  if (!is_finite(q) || std::max({std::abs(q.x), std::abs(q.y), std::abs(q.z)}) > 2) return std::nullopt;
  // A few widths around the spot: the gap and its two sides show; else its extent.
  double radius = 0;  // normalized units
  if (std::isfinite(spot.width) && spot.width > 0) {
    radius = std::min(2.0, 6 * spot.width / n.unit);
  } else {
    const Point3 lo = n.normalized(spot.extent_lo), hi = n.normalized(spot.extent_hi);
    if (is_finite(lo) && is_finite(hi)) radius = std::min(2.0, norm(minus(hi, lo)) / 2);
  }
  if (!(radius > 0)) radius = 0.02;
  int side = static_cast<int>(0.4 * std::min(l.box_width, l.box_height));
  const double sx = main.pixel_x(spot.location), sy = main.pixel_y(spot.location);
  // Where the inset covers the least of the drawing (its box in pixels), then nearest
  // the spot; never over the spot itself.
  const double dx0 = main.origin_x + p.min_x * main.pixels, dx1 = main.origin_x + p.max_x * main.pixels;
  const double dy0 = main.origin_y - p.max_y * main.pixels, dy1 = main.origin_y - p.min_y * main.pixels;
  // A smaller inset that fits in the room above or below a wide drawing.
  const int room = static_cast<int>(std::max(dy0 - 10 - (l.top + 8), l.top + l.box_height - 8 - (dy1 + (scene.dimension == 2 ? 32 : 10))));
  if (room >= 180 && room < side) side = room;
  // At most a million times closer (a bound for spots of no width at all).
  const double zoom = std::min(1e6, 0.45 * side / (radius * main.pixels));
  if (!(zoom >= 3)) return std::nullopt;
  PictureFrame f = main;
  double best = std::numeric_limits<double>::infinity();
  // Rows: the box's top, middle and bottom, and just above and below the drawing (past
  // the 2D axes) where there is room; columns: the box's left, middle and right.
  const int lowest = l.top + 8, highest = l.top + l.box_height - side - 8;
  std::vector<int> rows = {lowest, (lowest + highest) / 2, highest};
  const int above = static_cast<int>(dy0) - side - 10, below = static_cast<int>(dy1) + (scene.dimension == 2 ? 32 : 10);
  if (above >= lowest && above <= highest) rows.push_back(above);
  if (below >= lowest && below <= highest) rows.push_back(below);
  for (int h = 0; h <= 2; ++h) {
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (h == 1 && r == 1) continue;  // not in the middle
      // 3D: not over the axes and the scale bar, in the lower left corner.
      if (scene.dimension != 2 && h == 0 && rows[r] + side > l.top + l.box_height - 60) continue;
      const int left = l.left + 8 + (l.box_width - side - 16) * h / 2;
      const int top = rows[r];
      if (sx > left - 24 && sx < left + side + 24 && sy > top - 24 && sy < top + side + 24) continue;
      const double ox = std::max(0.0, std::min<double>(left + side, dx1) - std::max<double>(left, dx0));
      const double oy = std::max(0.0, std::min<double>(top + side, dy1) - std::max<double>(top, dy0));
      const double cost = ox * oy / (static_cast<double>(side) * side) * 4 +
                          std::hypot(left + side / 2.0 - sx, top + side / 2.0 - sy) / (l.box_width + l.box_height);
      if (cost < best) {
        best = cost;
        f.left = left;
        f.top = top;
      }
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  f.width = f.height = side;
  f.pixels = main.pixels * zoom;
  f.scale = f.pixels / n.unit;
  f.origin_x = f.left + side / 2.0 - dot(q, main.view.right) * f.pixels;
  f.origin_y = f.top + side / 2.0 + dot(q, main.view.up) * f.pixels;
  return f;
}

/// The colour bar's colours, straight into the pixels (so the ends are exactly the map's).
void paint_bar(unsigned char* pixels, int stride, const Layout& l) {
  for (int j = 0; j < l.bar_height; ++j) {
    const double t = l.bar_height > 1 ? 1 - static_cast<double>(j) / (l.bar_height - 1) : 0;
    const Rgb c = thin_colour(t);
    const int y = l.bar_y + j;
    if (y < 0 || y >= l.height) continue;
    auto* row = reinterpret_cast<std::uint32_t*>(pixels + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride));
    for (int i = 0; i < l.bar_width; ++i) {
      const int x = l.bar_x + i;
      if (x >= 0 && x < l.width) row[x] = 0xff000000u | (std::uint32_t{c[0]} << 16) | (std::uint32_t{c[1]} << 8) | c[2];
    }
  }
}

// --- text and overlays (cairo) ---

/// `text` with every byte that is not part of valid UTF-8 replaced by '?' (cairo refuses
/// invalid UTF-8 and then draws nothing more).
std::string valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool ok = len > 0 && i + len <= text.size() && (c >= 0x20 || c == '\t');
    for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (ok) {
      out.append(text.substr(i, len));
      i += len;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

double text_width(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

/// `text` cut (at a character boundary) with an ellipsis so that it fits `width` pixels.
std::string fit_text(cairo_t* cr, const std::string& text, double width) {
  if (text_width(cr, text) <= width) return text;
  std::size_t lo = 0, hi = text.size();
  while (lo < hi) {
    std::size_t mid = (lo + hi + 1) / 2;
    while (mid > 0 && (static_cast<unsigned char>(text[mid]) & 0xc0) == 0x80) --mid;
    if (mid <= lo) break;
    if (text_width(cr, text.substr(0, mid) + "\u2026") <= width) {
      lo = mid;
    } else {
      hi = mid - 1;
      while (hi > lo && (static_cast<unsigned char>(text[hi]) & 0xc0) == 0x80) --hi;
    }
  }
  return text.substr(0, lo) + "\u2026";
}

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void set_colour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0); }

void show_text(cairo_t* cr, double x, double y, const std::string& text) {
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, text.c_str());
}

/// 1234567 as "1,234,567".
std::string count_text(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

/// A number as a tick label: 6 significant digits at most, no trailing zeros.
std::string tick_text(double v) {
  if (std::abs(v) < 1e-300) return "0";
  return fmt::format("{:.6g}", v);
}

/// Nice numbers at an even step between lo and hi, about `count` of them.
std::vector<double> linear_ticks(double lo, double hi, int count) {
  if (!(hi > lo) || !std::isfinite(hi - lo)) return {lo};
  const double raw = (hi - lo) / std::max(1, count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / mag;
  const double step = (r < 1.5 ? 1 : r < 3 ? 2 : r < 7 ? 5 : 10) * mag;
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step); k * step <= hi + step * 1e-9 && ticks.size() < 40; ++k) {
    ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
  }
  return ticks;
}

/// Nice numbers (1, 2, 5 times a power of ten) between lo and hi on a log scale; the ends
/// themselves when fewer than two fall inside.
std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(hi > lo) || !(lo > 0)) return {lo};
  const double decades = std::log10(hi / lo);
  if (decades >= 0.7) {
    std::vector<double> mantissas = decades > 3 ? std::vector<double>{1} : decades > 1.5 ? std::vector<double>{1, 3}
                                                                                          : std::vector<double>{1, 2, 5};
    const int every = std::max(1, static_cast<int>(std::ceil(decades / 8)));
    for (int k = static_cast<int>(std::floor(std::log10(lo))); k <= static_cast<int>(std::ceil(std::log10(hi))); ++k) {
      if (((k % every) + every) % every != 0) continue;
      for (double m : mantissas) {
        const double v = m * std::pow(10.0, k);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
      }
    }
  } else {
    // Less than a decade: an even step.
    for (double v : linear_ticks(lo, hi, 4)) {
      if (v > 0) ticks.push_back(v);
    }
  }
  if (ticks.size() < 2) ticks = {lo, hi};
  return ticks;
}

void draw_colour_bar(cairo_t* cr, const Layout& l, const PictureScene& scene, const Scale& scale) {
  cairo_set_line_width(cr, 1);
  set_colour(cr, {60, 60, 60});
  cairo_rectangle(cr, l.bar_x - 0.5, l.bar_y - 0.5, l.bar_width + 1, l.bar_height + 1);
  cairo_stroke(cr);
  if (!l.roomy) return;
  const double centre = l.bar_x + l.bar_width / 2.0;
  set_font(cr, 12, true);
  set_colour(cr, {0, 0, 0});
  const std::string name = fit_text(cr, valid_utf8(scene.value_name.empty() ? "value" : scene.value_name), l.width - l.bar_x + 30.0);
  show_text(cr, std::min(centre - text_width(cr, name) / 2, l.width - 6 - text_width(cr, name)), l.bar_y - 24, name);
  set_font(cr, 11, false);
  const std::string thick = "thick";
  show_text(cr, centre - text_width(cr, thick) / 2, l.bar_y - 7, thick);
  set_font(cr, 12, true);
  set_colour(cr, thin_colour(0));
  const std::string thin = "thin";
  show_text(cr, centre - text_width(cr, thin) / 2, l.bar_y + l.bar_height + 16, thin);
  set_font(cr, 11, false);
  set_colour(cr, {0, 0, 0});
  if (scale.any) {
    // The scale's ends (the smallest and largest value drawn), then nice numbers where
    // they leave room.
    std::vector<std::pair<double, std::string>> labels;
    if (scale.equal) {
      labels.push_back({scale.lo * 2, tick_text(scale.lo * 2)});
    } else {
      labels.push_back({scale.lo, fmt::format("{:.3g}", scale.lo)});
      labels.push_back({scale.hi, fmt::format("{:.3g}", scale.hi)});
      for (double v : log_ticks(scale.lo, scale.hi)) labels.push_back({v, tick_text(v)});
    }
    std::vector<double> taken;
    for (const auto& [v, text] : labels) {
      const double y = l.bar_y + (l.bar_height - 1) * (1 - log_scale_position(v, scale.lo, scale.hi)) + 0.5;
      bool room = true;
      for (double t : taken) room = room && std::abs(t - y) >= 14;
      if (!room) continue;
      taken.push_back(y);
      cairo_move_to(cr, l.bar_x + l.bar_width, y);
      cairo_line_to(cr, l.bar_x + l.bar_width + 5, y);
      cairo_stroke(cr);
      show_text(cr, l.bar_x + l.bar_width + 8, y + 4, text);
    }
    if (scale.equal) show_text(cr, l.bar_x - 30, l.bar_y + l.bar_height + 32, "all equal");
  } else {
    show_text(cr, l.bar_x - 30, l.bar_y + l.bar_height + 32, "no values");
  }
  if (scale.grey) {
    set_colour(cr, kNoValueGrey);
    cairo_rectangle(cr, l.bar_x - 30, l.bar_y + l.bar_height + 40, 12, 12);
    cairo_fill(cr);
    set_colour(cr, {0, 0, 0});
    show_text(cr, l.bar_x - 14, l.bar_y + l.bar_height + 50, "no value");
  }
}

/// A bar of a nice length in model units, at most `max_length` pixels long, its left end
/// at (x, y) (lengths across the view: the picture is orthographic).
void draw_scale_bar(cairo_t* cr, double x, double y, double pixels_per_unit, double max_length) {
  if (!(pixels_per_unit > 0) || !std::isfinite(pixels_per_unit)) return;
  const double most = max_length / pixels_per_unit;
  const double mag = std::pow(10.0, std::floor(std::log10(most)));
  double length = mag;
  for (double m : {2.0, 5.0}) {
    if (m * mag <= most) length = m * mag;
  }
  const double px = length * pixels_per_unit;
  if (!std::isfinite(px) || px < 4) return;
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, x, y - 4);
  cairo_line_to(cr, x, y);
  cairo_line_to(cr, x + px, y);
  cairo_line_to(cr, x + px, y - 4);
  cairo_stroke(cr);
  set_font(cr, 11, false);
  const std::string text = tick_text(length);
  show_text(cr, x + px / 2 - text_width(cr, text) / 2, y - 6, text);
}

/// x, y and z as arrows as the view shows them (3D), in the box's lower left corner.
void draw_axes_triad(cairo_t* cr, const Layout& l, const PictureView& v) {
  const double ox = l.left + 36, oy = l.top + l.box_height - 30, len = 24;
  const char* names[3] = {"x", "y", "z"};
  const Point3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  set_font(cr, 11, false);
  cairo_set_line_width(cr, 1.5);
  for (int k = 0; k < 3; ++k) {
    const double dx = dot(axes[k], v.right) * len, dy = -dot(axes[k], v.up) * len;
    set_colour(cr, {40, 40, 40});
    cairo_move_to(cr, ox, oy);
    cairo_line_to(cr, ox + dx, oy + dy);
    cairo_stroke(cr);
    show_text(cr, ox + dx * 1.3 - 3, oy + dy * 1.3 + 4, names[k]);
  }
}

/// 2D: the input edges and lone points (antialiased lines on top of the colours), and
/// ticks in model units along x (below) and y (left).
void draw_2d_input(cairo_t* cr, const PictureScene& scene, const Normalized& n, const PictureFrame& f,
                   double line_width) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, line_width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  // A refined input has a million subsegments: cairo's stroker takes minutes and gigabytes
  // on one path of them. Consecutive edges that continue each other in a straight line
  // (the subsegments of one input segment, within a tenth of a pixel) are drawn as one
  // line, lines wholly outside the frame (an inset) are left out, and the path is stroked
  // every kBatch lines.
  constexpr std::size_t kBatch = 4096;
  const double x0 = f.left - line_width, x1 = f.left + f.width + line_width;
  const double y0 = f.top - line_width, y1 = f.top + f.height + line_width;
  std::size_t in_path = 0;
  auto emit = [&](double ax, double ay, double bx, double by) {
    if (std::max(ax, bx) < x0 || std::min(ax, bx) > x1 || std::max(ay, by) < y0 || std::min(ay, by) > y1) return;
    cairo_move_to(cr, ax, ay);
    cairo_line_to(cr, bx, by);
    if (++in_path == kBatch) {
      cairo_stroke(cr);
      in_path = 0;
    }
  };
  bool open = false;
  std::uint32_t last = 0;
  double sx = 0, sy = 0, ex = 0, ey = 0;  // the open line, in pixels
  for (std::uint32_t e : n.edges) {
    const auto& edge = scene.edges[e];
    const Point3 &a = scene.vertices[edge[0]], &b = scene.vertices[edge[1]];
    const double ax = f.pixel_x(a), ay = f.pixel_y(a), bx = f.pixel_x(b), by = f.pixel_y(b);
    if (open && edge[0] == last) {
      // Does b lie on the open line's continuation, within a tenth of a pixel?
      const double dx = ex - sx, dy = ey - sy, len = std::hypot(dx, dy);
      const double off = len > 0 ? std::abs(dx * (by - sy) - dy * (bx - sx)) / len : std::hypot(bx - sx, by - sy);
      const bool ahead = dx * (bx - ex) + dy * (by - ey) >= 0;
      if (off <= 0.1 && ahead) {
        ex = bx;
        ey = by;
        last = edge[1];
        continue;
      }
    }
    if (open) emit(sx, sy, ex, ey);
    open = true;
    sx = ax;
    sy = ay;
    ex = bx;
    ey = by;
    last = edge[1];
  }
  if (open) emit(sx, sy, ex, ey);
  if (in_path > 0) cairo_stroke(cr);
  for (std::uint32_t v : scene.lone_points) {
    if (v >= n.ok.size() || !n.ok[v]) continue;
    const Point3& p = scene.vertices[v];
    cairo_arc(cr, f.pixel_x(p), f.pixel_y(p), 2 * line_width, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
  }
}

void draw_2d_ticks(cairo_t* cr, const Normalized& n, const Projected& p, const PictureFrame& f) {
  if (!p.any) return;
  const double x0 = n.centre.x + p.min_x * n.unit, x1 = n.centre.x + p.max_x * n.unit;
  const double y0 = n.centre.y + p.min_y * n.unit, y1 = n.centre.y + p.max_y * n.unit;
  // Beside the drawing: below its lowest point, left of its leftmost.
  const double axis_y = f.pixel_y({n.centre.x, y0, 0}) + 8, axis_x = f.pixel_x({x0, n.centre.y, 0}) - 8;
  set_font(cr, 11, false);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  auto px = [&](double x) { return f.pixel_x({x, n.centre.y, 0}); };
  auto py = [&](double y) { return f.pixel_y({n.centre.x, y, 0}); };
  cairo_move_to(cr, px(x0), axis_y + 0.5);
  cairo_line_to(cr, px(x1), axis_y + 0.5);
  cairo_move_to(cr, axis_x + 0.5, py(y0));
  cairo_line_to(cr, axis_x + 0.5, py(y1));
  cairo_stroke(cr);
  const int x_count = std::max(2, static_cast<int>((px(x1) - px(x0)) / 90));
  for (double x : linear_ticks(x0, x1, x_count)) {
    const double X = std::round(px(x)) + 0.5;
    cairo_move_to(cr, X, axis_y);
    cairo_line_to(cr, X, axis_y + 5);
    cairo_stroke(cr);
    const std::string t = tick_text(x);
    show_text(cr, X - text_width(cr, t) / 2, axis_y + 18, t);
  }
  const int y_count = std::max(2, static_cast<int>((py(y0) - py(y1)) / 60));
  for (double y : linear_ticks(y0, y1, y_count)) {
    const double Y = std::round(py(y)) + 0.5;
    cairo_move_to(cr, axis_x, Y);
    cairo_line_to(cr, axis_x - 5, Y);
    cairo_stroke(cr);
    const std::string t = tick_text(y);
    show_text(cr, std::max(2.0, axis_x - 8 - text_width(cr, t)), Y + 4, t);
  }
}

constexpr double kMarkerRadius = 6;

/// The spots' markers and numbers: markers of the spots that fall inside `bounds`
/// (pixels), labels placed apart inside `label_bounds`.
void draw_spots(cairo_t* cr, const PictureScene& scene, const PictureFrame& f, const LabelBox& bounds,
                const LabelBox& label_bounds, const std::vector<bool>& in_sight) {
  const std::size_t count = std::min(kPictureSpots, scene.spots.size());
  if (scene.dimension == 2) {
    // 2D: the extent of each spot of the legend ("over 0.6 along x"), a dashed box around
    // the points attaining lfs on its items, when it is more than a few pixels.
    const double dash[] = {5, 3};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.2);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    for (std::size_t k = 0; k < std::min(kLegendSpots, count); ++k) {
      const PictureSpot& s = scene.spots[k];
      if (!is_finite(s.extent_lo) || !is_finite(s.extent_hi)) continue;
      const double x0 = f.pixel_x(s.extent_lo), x1 = f.pixel_x(s.extent_hi);
      const double y0 = f.pixel_y(s.extent_hi), y1 = f.pixel_y(s.extent_lo);
      if (!(std::max(x1 - x0, y1 - y0) > 8) || !(x1 - x0 < 1e5 && y1 - y0 < 1e5)) continue;
      cairo_rectangle(cr, x0 - 3, y0 - 3, x1 - x0 + 6, y1 - y0 + 6);
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0);
  }
  std::vector<Point2> anchors, sizes;
  std::vector<std::string> texts;
  std::vector<std::size_t> which;
  set_font(cr, 12, true);
  for (std::size_t k = 0; k < count; ++k) {
    const PictureSpot& s = scene.spots[k];
    if (!is_finite(s.location)) continue;
    const double x = f.pixel_x(s.location), y = f.pixel_y(s.location);
    if (!(x >= bounds.x && x <= bounds.x + bounds.width && y >= bounds.y && y <= bounds.y + bounds.height)) continue;
    anchors.push_back({x, y});
    texts.push_back(std::to_string(s.rank));
    sizes.push_back({text_width(cr, texts.back()) + 8, 16});
    which.push_back(k);
  }
  // Markers, the last ranks first so that spot 1 is on top.
  for (std::size_t i = anchors.size(); i-- > 0;) {
    const double x = anchors[i].x, y = anchors[i].y;
    cairo_new_path(cr);
    cairo_arc(cr, x, y, kMarkerRadius, 0, 2 * std::numbers::pi);
    if (in_sight[which[i]]) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_set_line_width(cr, 2);
      cairo_stroke(cr);
      cairo_arc(cr, x, y, 2, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    } else {
      // Behind the surface: hollow and dashed.
      const double dash[] = {3, 2.5};
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_set_line_width(cr, 3.5);
      cairo_stroke_preserve(cr);
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1.8);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
  }
  std::vector<Point2> shifted = anchors;
  for (Point2& a : shifted) a = {a.x - label_bounds.x, a.y - label_bounds.y};
  const std::vector<LabelBox> boxes = place_labels(shifted, sizes, label_bounds.width, label_bounds.height, kMarkerRadius);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const LabelBox b{boxes[i].x + label_bounds.x, boxes[i].y + label_bounds.y, boxes[i].width, boxes[i].height};
    // A leader line when the label is off its marker.
    const double cx = std::clamp(anchors[i].x, b.x, b.x + b.width), cy = std::clamp(anchors[i].y, b.y, b.y + b.height);
    const double gap = std::hypot(cx - anchors[i].x, cy - anchors[i].y);
    if (gap > kMarkerRadius + 1) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1);
      const double ux = (cx - anchors[i].x) / gap, uy = (cy - anchors[i].y) / gap;
      cairo_move_to(cr, anchors[i].x + ux * kMarkerRadius, anchors[i].y + uy * kMarkerRadius);
      cairo_line_to(cr, cx, cy);
      cairo_stroke(cr);
    }
    cairo_rectangle(cr, b.x + 0.5, b.y + 0.5, b.width - 1, b.height - 1);
    cairo_set_source_rgb(cr, 1, 1, 0.85);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1);
    cairo_stroke(cr);
    show_text(cr, b.x + 4, b.y + 12.5, texts[i]);
  }
}

/// On the main picture: the square the inset enlarges, and a line to the inset.
void draw_inset_region(cairo_t* cr, const PictureFrame& main, const PictureFrame& inset) {
  const double zoom = inset.pixels / main.pixels;
  const double half = inset.width / 2.0 / zoom;
  // The inset's centre, in the main picture.
  const double cx = main.origin_x + (inset.left + inset.width / 2.0 - inset.origin_x) / zoom;
  const double cy = main.origin_y + (inset.top + inset.height / 2.0 - inset.origin_y) / zoom;
  cairo_set_line_width(cr, 1.2);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_rectangle(cr, cx - half, cy - half, 2 * half, 2 * half);
  cairo_stroke(cr);
  const double ix = std::clamp(cx, static_cast<double>(inset.left), static_cast<double>(inset.left + inset.width));
  const double iy = std::clamp(cy, static_cast<double>(inset.top), static_cast<double>(inset.top + inset.height));
  const double ux = std::clamp(ix, cx - half, cx + half), uy = std::clamp(iy, cy - half, cy + half);
  const double dash[] = {4, 3};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, ux, uy);
  cairo_line_to(cr, ix, iy);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

/// The inset's overlays: the input (2D), the spots inside it, its frame and caption.
void draw_inset(cairo_t* cr, const PictureScene& scene, const Normalized& n, const PictureFrame& inset,
                const PictureFrame& main, const std::vector<bool>& in_sight) {
  const LabelBox box{static_cast<double>(inset.left), static_cast<double>(inset.top),
                     static_cast<double>(inset.width), static_cast<double>(inset.height)};
  cairo_save(cr);
  cairo_rectangle(cr, box.x, box.y, box.width, box.height);
  cairo_clip(cr);
  if (scene.dimension == 2) draw_2d_input(cr, scene, n, inset, 2);
  draw_spots(cr, scene, inset, box, box, in_sight);
  // A white strip under the scale bar, so that it reads on any colour.
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, box.x, box.y + box.height - 26, box.width * 0.4 + 16, 26);
  cairo_fill(cr);
  draw_scale_bar(cr, box.x + 8, box.y + box.height - 6, inset.scale, box.width * 0.4);
  set_font(cr, 11, false);
  const std::string caption = fmt::format("spot {} enlarged {:.3g} times", scene.spots.front().rank,
                                          inset.pixels / main.pixels);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, box.x, box.y, text_width(cr, caption) + 10, 17);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  show_text(cr, box.x + 5, box.y + 12.5, caption);
  cairo_restore(cr);
  cairo_set_line_width(cr, 2);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_rectangle(cr, box.x - 1, box.y - 1, box.width + 2, box.height + 2);
  cairo_stroke(cr);
}

/// The report's sentence without its ", width W" (the legend says the width first):
/// "between face 1 and face 2, width 0.1 near (0, 0, 0)" reads "between face 1 and face 2
/// near (0, 0, 0)".
std::string without_width(const std::string& sentence) {
  const std::string key = ", width ";
  const std::size_t at = sentence.find(key);
  if (at == std::string::npos) return sentence;
  std::size_t end = at + key.size();
  while (end < sentence.size() && sentence[end] != ' ' && sentence[end] != ',') ++end;
  const std::string number = sentence.substr(at + key.size(), end - at - key.size());
  char* stop = nullptr;
  std::strtod(number.c_str(), &stop);
  if (number.empty() || stop != number.c_str() + number.size()) return sentence;
  return sentence.substr(0, at) + sentence.substr(end);
}

void draw_legend(cairo_t* cr, const PictureScene& scene, const Layout& l, const std::vector<bool>& in_sight) {
  if (!l.roomy) return;
  const std::size_t count = std::min(kLegendSpots, scene.spots.size());
  set_font(cr, 12, false);
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (std::size_t k = 0; k < count; ++k) {
    const PictureSpot& s = scene.spots[k];
    const double y = l.legend_y + 18.0 * static_cast<double>(k);
    set_font(cr, 12, true);
    const std::string head = fmt::format("{}: width {:.3g}", s.rank, s.width);
    show_text(cr, 12, y, head);
    const double x = 12 + text_width(cr, head);
    set_font(cr, 12, false);
    const std::string rest = fmt::format("{} \u2014 {}", k < in_sight.size() && !in_sight[k] ? " (behind the surface here)" : "",
                                         without_width(valid_utf8(s.sentence)));
    show_text(cr, x, y, fit_text(cr, rest, l.width - 12 - x));
  }
}

void draw_texts(cairo_t* cr, const PictureScene& scene, const Normalized& n, const Layout& l, const Scale& scale,
                const PictureView& v) {
  if (!l.roomy) return;
  set_font(cr, 17, true);
  cairo_set_source_rgb(cr, 0, 0, 0);
  show_text(cr, 12, 24, fit_text(cr, valid_utf8(scene.title.empty() ? "delfs" : scene.title), l.width - 24.0));
  set_font(cr, 11, false);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  std::string sub = fmt::format("{} coloured by {} (log scale), {} triangle{}", scene.dimension == 2 ? "domain" : "surface",
                                valid_utf8(scene.value_name.empty() ? "value" : scene.value_name), count_text(scene.triangles.size()),
                                scene.triangles.size() == 1 ? "" : "s");
  if (scene.dimension != 2) {
    sub += fmt::format("; seen from ({:.2f}, {:.2f}, {:.2f}), orthographic", v.toward.x + 0.0, v.toward.y + 0.0,
                       v.toward.z + 0.0);
  }
  show_text(cr, 12, 40, fit_text(cr, sub, l.width - 24.0));
  set_font(cr, 14, false);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  std::string note;
  if (n.triangles.empty()) {
    note = "no surface to draw: the scene has no triangles";
  } else if (!scale.any) {
    note = "no positive finite value to colour by: drawn grey";
  }
  if (!note.empty()) {
    note = fit_text(cr, note, l.box_width - 10.0);
    show_text(cr, l.left + l.box_width / 2.0 - text_width(cr, note) / 2, l.top + 20.0, note);
  }
}

struct PngSink {
  OutputStream* out;
  std::exception_ptr error;
};

cairo_status_t write_png_bytes(void* closure, const unsigned char* data, unsigned int length) {
  auto* sink = static_cast<PngSink*>(closure);
  try {
    sink->out->write(std::string_view(reinterpret_cast<const char*>(data), length));
  } catch (...) {
    sink->error = std::current_exception();
    return CAIRO_STATUS_WRITE_ERROR;
  }
  return CAIRO_STATUS_SUCCESS;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

}  // namespace

// --- the private header's functions ---

PictureView picture_view_toward(Point3 toward) { return view_toward(toward); }

PictureView isometric_picture_view() { return view_toward({1, -1, 1}); }

std::vector<bool> picture_spots_in_sight(const PictureScene& scene, const PictureView& view, std::size_t count) {
  const Normalized n = normalize_scene(scene);
  return spots_in_sight(scene, n, view, project(n, view), count);
}

PictureView choose_picture_view(const PictureScene& scene) { return choose_view(scene, normalize_scene(scene)); }

// Through normalized coordinates, which neither overflow nor lose the small differences.
double PictureFrame::pixel_x(const Point3& p) const {
  return origin_x + dot(minus(times(p, 1 / unit), times(centre, 1 / unit)), view.right) * pixels;
}
double PictureFrame::pixel_y(const Point3& p) const {
  return origin_y - dot(minus(times(p, 1 / unit), times(centre, 1 / unit)), view.up) * pixels;
}

PictureFrame picture_frame(const PictureScene& scene, const PngOptions& options) {
  const Normalized n = normalize_scene(scene);
  const PictureView v = choose_view(scene, n);
  return frame_for(n, v, project(n, v), layout_for(scene, options));
}

std::optional<PictureFrame> picture_inset(const PictureScene& scene, const PngOptions& options) {
  const Normalized n = normalize_scene(scene);
  const PictureView v = choose_view(scene, n);
  const Projected p = project(n, v);
  const Layout l = layout_for(scene, options);
  return inset_for(scene, n, frame_for(n, v, p, l), p, l);
}

bool labels_overlap(const LabelBox& a, const LabelBox& b) {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

std::vector<LabelBox> place_labels(const std::vector<Point2>& anchors, const std::vector<Point2>& sizes,
                                   double picture_width, double picture_height, double marker_radius) {
  std::vector<LabelBox> placed;
  std::vector<LabelBox> markers;
  for (const Point2& a : anchors) {
    markers.push_back({a.x - marker_radius, a.y - marker_radius, 2 * marker_radius, 2 * marker_radius});
  }
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    const double w = i < sizes.size() ? sizes[i].x : 20, h = i < sizes.size() ? sizes[i].y : 16;
    // Anchors off the picture: the label goes to the nearest place inside.
    const double ax = std::clamp(anchors[i].x, 0.0, picture_width), ay = std::clamp(anchors[i].y, 0.0, picture_height);
    const double step = std::max(6.0, 0.6 * std::min(w, h));
    LabelBox best{}, fallback{};
    bool found = false, have_fallback = false;
    double fallback_overlap = std::numeric_limits<double>::infinity();
    for (int ring = 0; ring < 60 && !found; ++ring) {
      const double radius = marker_radius + 0.5 * std::max(w, h) + 2 + ring * step;
      const int angles = 8 + 4 * ring;
      for (int k = 0; k < angles && !found; ++k) {
        // Up and to the right first, then around.
        const double a = std::numbers::pi / 4 + 2 * std::numbers::pi * k / angles;
        const LabelBox box{ax + radius * std::cos(a) - w / 2, ay - radius * std::sin(a) - h / 2, w, h};
        if (box.x < 0 || box.y < 0 || box.x + w > picture_width || box.y + h > picture_height) continue;
        double overlap = 0;
        for (const LabelBox& p : placed) {
          if (labels_overlap(box, p)) {
            overlap += (std::min(box.x + w, p.x + p.width) - std::max(box.x, p.x)) *
                       (std::min(box.y + h, p.y + p.height) - std::max(box.y, p.y));
          }
        }
        if (overlap > 0) {
          if (overlap < fallback_overlap) {
            fallback_overlap = overlap;
            fallback = box;
            have_fallback = true;
          }
          continue;
        }
        bool on_marker = false;
        for (const LabelBox& m : markers) on_marker = on_marker || labels_overlap(box, m);
        if (!on_marker) {
          best = box;
          found = true;
        } else if (fallback_overlap > 0) {
          fallback_overlap = 0;
          fallback = box;
          have_fallback = true;
        }
      }
    }
    if (!found) best = have_fallback ? fallback : LabelBox{std::clamp(ax - w / 2, 0.0, std::max(0.0, picture_width - w)),
                                                           std::clamp(ay - h / 2, 0.0, std::max(0.0, picture_height - h)), w, h};
    placed.push_back(best);
  }
  return placed;
}

// --- the writer ---

void write_png_picture(OutputStream& out, const PictureScene& scene, const PngOptions& options) {
  if (options.width < kMinSide || options.width > kMaxSide || options.height < kMinSide || options.height > kMaxSide) {
    throw std::invalid_argument(fmt::format("the picture is {} x {} pixels, and each side must be {} to {} pixels.",
                                            options.width, options.height, kMinSide, kMaxSide));
  }
  const Normalized n = normalize_scene(scene);
  const PictureView view = choose_view(scene, n);
  const Projected projected = project(n, view);
  const Layout layout = layout_for(scene, options);
  const PictureFrame frame = frame_for(n, view, projected, layout);
  Scale scale = scale_for(scene, n);
  const std::vector<bool> in_sight =
      scene.dimension == 2 ? std::vector<bool>(scene.spots.size(), true)
                           : spots_in_sight(scene, n, view, projected, scene.spots.size());

  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("cannot make a {} x {} picture: {}.", layout.width, layout.height,
                                         cairo_status_to_string(cairo_surface_status(surface.get()))));
  }
  {
    std::unique_ptr<cairo_t, ContextDeleter> cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
  }
  cairo_surface_flush(surface.get());
  unsigned char* pixels = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());

  draw_surface(pixels, stride, frame, 0, scene, n, scale);
  const std::optional<PictureFrame> inset = inset_for(scene, n, frame, projected, layout);
  if (inset) {
    const double depth = dot(n.normalized(scene.spots.front().location), view.toward);
    draw_surface(pixels, stride, *inset, depth, scene, n, scale);
  }
  paint_bar(pixels, stride, layout);
  cairo_surface_mark_dirty(surface.get());

  {
    std::unique_ptr<cairo_t, ContextDeleter> owner(cairo_create(surface.get()));
    cairo_t* cr = owner.get();
    if (inset) {
      // The main picture's overlays stay off the inset.
      cairo_save(cr);
      cairo_rectangle(cr, 0, 0, layout.width, layout.height);
      cairo_rectangle(cr, inset->left, inset->top, inset->width, inset->height);
      cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
      cairo_clip(cr);
      cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
    }
    if (scene.dimension == 2) {
      draw_2d_input(cr, scene, n, frame, 1.4);
      if (layout.roomy) draw_2d_ticks(cr, n, projected, frame);
    } else if (layout.roomy) {
      draw_axes_triad(cr, layout, view);
      draw_scale_bar(cr, layout.left + 80, layout.top + layout.box_height - 12, frame.scale, 120);
    }
    if (inset) draw_inset_region(cr, frame, *inset);
    // Labels within the surface's box (off the colour bar and the legend), a little
    // beyond it above and on the sides.
    const LabelBox whole{0, 0, static_cast<double>(layout.width), static_cast<double>(layout.height)};
    const LabelBox labels = layout.roomy ? LabelBox{std::max(0.0, layout.left - 8.0), layout.top - 4.0,
                                                    layout.box_width + 16.0, layout.box_height + 4.0}
                                         : whole;
    draw_spots(cr, scene, frame, whole, labels, in_sight);
    if (inset) {
      cairo_restore(cr);
      draw_inset(cr, scene, n, *inset, frame, in_sight);
    }
    draw_colour_bar(cr, layout, scene, scale);
    draw_legend(cr, scene, layout, in_sight);
    draw_texts(cr, scene, n, layout, scale, view);
  }
  cairo_surface_flush(surface.get());
  PngSink sink{&out, nullptr};
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface.get(), write_png_bytes, &sink);
  if (sink.error) std::rethrow_exception(sink.error);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(fmt::format("cannot encode the picture: {}.", cairo_status_to_string(status)));
  }
}

}  // namespace delfs
