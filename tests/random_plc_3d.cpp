// SPDX-License-Identifier: GPL-3.0-or-later
#include "random_plc_3d.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>

#include "delfs/validate.h"

namespace delfs::testing {

const char* family_name(Family3d f) {
  switch (f) {
    case Family3d::kDihedral: return "dihedral";
    case Family3d::kParallel: return "parallel";
    case Family3d::kNonConvex: return "non-convex";
    case Family3d::kHoles: return "holes";
    case Family3d::kFreeSegments: return "free-segments";
  }
  return "?";
}

std::uint32_t Plc3Builder::point(double x, double y, double z) {
  plc.points.push_back({x, y, z});
  return static_cast<std::uint32_t>(plc.points.size() - 1);
}

void Plc3Builder::face(std::initializer_list<std::uint32_t> corners) {
  Face3 f;
  Polygon3 poly;
  for (std::uint32_t c : corners) poly.corners.push_back(PointId{c});
  f.polygons.push_back(poly);
  plc.faces.push_back(f);
}

void Plc3Builder::segment(std::uint32_t a, std::uint32_t b) {
  plc.segments.push_back(Segment{PointId{a}, PointId{b}});
}

Plc3 Plc3Builder::finish() {
  build_topology(plc);
  return plc;
}

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Plc3 dihedral(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Plc3Builder b;
  // Two quads sharing the edge (0,0,0)-(L,0,0) at a dihedral angle of 1 to 60 degrees.
  // Log-uniform in [1, 60] degrees: a quarter of the draws are under 3 degrees. Step 2b
  // refines the faces towards the shared edge about as 1/theta^2 (docs/algorithm.md, "Cost on small dihedral angles"), so
  // the faces of the sharpest wedges are kept short to bound the suite's time.
  const double theta = std::pow(60.0, u(rng)) * kDegree;
  const double size = theta < 5 * kDegree ? 0.25 : 1.0;
  const double len = size * (0.5 + u(rng)), w1 = size * (0.3 + u(rng)), w2 = size * (0.3 + u(rng));
  const auto p0 = b.point(0, 0, 0), p1 = b.point(len, 0, 0);
  const auto a2 = b.point(len, w1, 0), a3 = b.point(0, w1, 0);
  const auto b2 = b.point(len, w2 * std::cos(theta), w2 * std::sin(theta));
  const auto b3 = b.point(0, w2 * std::cos(theta), w2 * std::sin(theta));
  b.face({p0, p1, a2, a3});
  b.face({p0, p1, b2, b3});
  if (u(rng) < 0.5) {
    // A third face at the shared edge's end, standing up: a corner where three meet.
    const auto c2 = b.point(len, -w1 * 0.5, 0.4), c3 = b.point(len, -w1, 0);
    b.face({p1, c2, c3});
  }
  return b.finish();
}

Plc3 parallel(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Plc3Builder b;
  const double gap = std::pow(10.0, -1.0 - 2.0 * u(rng));  // 1e-1 .. 1e-3
  // Step 2b resolves the gap over the whole overlap, with about (overlap / gap)^2
  // triangles: the upper square's side is kept under 100 gaps to bound the suite's time.
  const double dx = 0.5 * u(rng), dy = 0.5 * u(rng);
  const double s = std::min(0.3 + 0.7 * u(rng), 100 * gap * (0.5 + 0.5 * u(rng)));
  const auto a0 = b.point(0, 0, 0), a1 = b.point(1, 0, 0), a2 = b.point(1, 1, 0), a3 = b.point(0, 1, 0);
  b.face({a0, a1, a2, a3});
  const auto c0 = b.point(dx, dy, gap), c1 = b.point(dx + s, dy, gap);
  const auto c2 = b.point(dx + s, dy + s, gap), c3 = b.point(dx, dy + s, gap);
  if (u(rng) < 0.5) {
    b.face({c0, c1, c2, c3});
  } else {
    b.face({c0, c1, c2});
    b.face({c0, c2, c3});  // two triangles sharing a diagonal (an STL-like square)
  }
  return b.finish();
}

Plc3 non_convex(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Plc3Builder b;
  // An L-shaped hexagon in z = 0.
  const double t = 0.2 + 0.6 * u(rng);
  const auto p0 = b.point(0, 0, 0), p1 = b.point(2, 0, 0), p2 = b.point(2, t, 0);
  const auto p3 = b.point(t, t, 0), p4 = b.point(t, 2, 0), p5 = b.point(0, 2, 0);
  b.face({p0, p1, p2, p3, p4, p5});
  const double gap = std::pow(10.0, -1.0 - 2.0 * u(rng));
  if (u(rng) < 0.5) {
    // A square standing in the notch, close to both inner walls.
    const double x = t + gap, y = t + gap, s = 0.5 + 0.5 * u(rng);
    const auto q0 = b.point(x, y, 0.0), q1 = b.point(x + s, y, 0.0);
    const auto q2 = b.point(x + s, y, s), q3 = b.point(x, y, s);
    b.face({q0, q1, q2, q3});
  } else {
    // A segment above the arm, gap away.
    const auto q0 = b.point(0.5, 0.3 * t, gap), q1 = b.point(1.8, 0.7 * t, gap);
    b.segment(q0, q1);
  }
  return b.finish();
}

Plc3 holes(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Plc3Builder b;
  const double h0 = 1 + 0.5 * u(rng) - 0.25, h1 = 2 + 0.5 * u(rng) - 0.25;
  const auto o0 = b.point(0, 0, 0), o1 = b.point(3, 0, 0), o2 = b.point(3, 3, 0), o3 = b.point(0, 3, 0);
  const auto i0 = b.point(h0, h0, 0), i1 = b.point(h1, h0, 0), i2 = b.point(h1, h1, 0), i3 = b.point(h0, h1, 0);
  Face3 f;
  f.polygons.push_back(Polygon3{{PointId{o0}, PointId{o1}, PointId{o2}, PointId{o3}}, 0});
  f.polygons.push_back(Polygon3{{PointId{i0}, PointId{i1}, PointId{i2}, PointId{i3}}, 0});
  f.holes.push_back({(h0 + h1) / 2, (h0 + h1) / 2, 0});
  b.plc.faces.push_back(f);
  // A segment through the hole, close to one of its walls.
  const double gap = std::pow(10.0, -1.0 - 2.0 * u(rng));
  const double x = h0 + gap, y = (h0 + h1) / 2;
  b.segment(b.point(x, y, -0.5 - u(rng)), b.point(x + 0.1 * u(rng), y, 0.5 + u(rng)));
  return b.finish();
}

Plc3 free_segments(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Plc3Builder b;
  const auto a0 = b.point(0, 0, 0), a1 = b.point(1, 0, 0), a2 = b.point(1, 1, 0), a3 = b.point(0, 1, 0);
  const auto s0 = b.point(0.2, 0.3, 0), s1 = b.point(0.6 + 0.3 * u(rng), 0.4, 0);
  const auto fp = b.point(0.3 + 0.4 * u(rng), 0.7, 0);
  Face3 f;
  f.polygons.push_back(Polygon3{{PointId{a0}, PointId{a1}, PointId{a2}, PointId{a3}}, 0});
  f.polygons.push_back(Polygon3{{PointId{s0}, PointId{s1}}, 0});  // a free segment in the face
  f.polygons.push_back(Polygon3{{PointId{fp}}, 0});               // a free point in the face
  b.plc.faces.push_back(f);
  const double gap = std::pow(10.0, -1.0 - 2.0 * u(rng));
  // A free segment above the face, a gap away, and a free point above it.
  b.segment(b.point(0.1, 0.1 + 0.8 * u(rng), gap), b.point(0.9, 0.1 + 0.8 * u(rng), gap + 0.2 * u(rng)));
  b.point(u(rng), u(rng), 0.05 + 0.3 * u(rng));
  return b.finish();
}

}  // namespace

Plc3 random_plc_3d(Family3d family, std::uint32_t seed) {
  std::mt19937 rng(seed * 2246822519u + 17u * static_cast<std::uint32_t>(family));
  for (int attempt = 0; attempt < 100; ++attempt) {
    Plc3 plc;
    switch (family) {
      case Family3d::kDihedral: plc = dihedral(rng); break;
      case Family3d::kParallel: plc = parallel(rng); break;
      case Family3d::kNonConvex: plc = non_convex(rng); break;
      case Family3d::kHoles: plc = holes(rng); break;
      case Family3d::kFreeSegments: plc = free_segments(rng); break;
    }
    plc.source = std::string(family_name(family)) + "#" + std::to_string(seed);
    if (!validate(plc)) return plc;
  }
  return Plc3{};
}

Plc3 transformed(const Plc3& plc, double scale, double theta, const Point3& t) {
  Plc3 out = plc;
  const double n = std::sqrt(14.0);
  const double kx = 1 / n, ky = 2 / n, kz = 3 / n;  // unit axis (1, 2, 3)
  const double c = std::cos(theta), s = std::sin(theta);
  auto rotate = [&](const Point3& p) {
    // Rodrigues: p cos + (k x p) sin + k (k . p)(1 - cos).
    const double kp = kx * p.x + ky * p.y + kz * p.z;
    return Point3{p.x * c + (ky * p.z - kz * p.y) * s + kx * kp * (1 - c),
                  p.y * c + (kz * p.x - kx * p.z) * s + ky * kp * (1 - c),
                  p.z * c + (kx * p.y - ky * p.x) * s + kz * kp * (1 - c)};
  };
  for (Point3& p : out.points) {
    const Point3 r = theta == 0 ? p : rotate(p);
    p = {scale * r.x + t.x, scale * r.y + t.y, scale * r.z + t.z};
  }
  for (Face3& f : out.faces) {
    for (Point3& h : f.holes) {
      const Point3 r = theta == 0 ? h : rotate(h);
      h = {scale * r.x + t.x, scale * r.y + t.y, scale * r.z + t.z};
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Families in general position.

const char* tilted_family_name(TiltedFamily f) {
  switch (f) {
    case TiltedFamily::kRectangles: return "tilted-rectangles";
    case TiltedFamily::kL: return "tilted-L";
    case TiltedFamily::kU: return "tilted-U";
    case TiltedFamily::kStar: return "tilted-star";
    case TiltedFamily::kSlit: return "tilted-slit";
    case TiltedFamily::kHoled: return "tilted-holed";
    case TiltedFamily::kBook: return "tilted-book";
  }
  return "?";
}

bool has_free_segments(TiltedFamily f) { return f == TiltedFamily::kL || f == TiltedFamily::kHoled; }

namespace {

void polygon_face(Plc3Builder& b, const std::vector<std::array<double, 2>>& corners, double z = 0) {
  Face3 f;
  Polygon3 poly;
  for (const auto& c : corners) poly.corners.push_back(PointId{b.point(c[0], c[1], z)});
  f.polygons.push_back(poly);
  b.plc.faces.push_back(f);
}

Plc3 tilted_shape(TiltedFamily family, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Plc3Builder b;
  switch (family) {
    case TiltedFamily::kRectangles: {
      const double w = 0.6 + 0.6 * u(rng), h = 0.5 + 0.5 * u(rng), gap = 0.05 + 0.25 * u(rng);
      polygon_face(b, {{0, 0}, {w, 0}, {w, h}, {0, h}});
      const double dx = 0.3 * u(rng), dy = 0.3 * u(rng), s = 0.3 + 0.4 * u(rng);
      polygon_face(b, {{dx, dy}, {dx + s, dy}, {dx + s, dy + 0.8 * s}, {dx, dy + 0.8 * s}}, gap);
      break;
    }
    case TiltedFamily::kL: {
      const double t = 0.3 + 0.5 * u(rng);
      polygon_face(b, {{0, 0}, {2, 0}, {2, t}, {t, t}, {t, 2}, {0, 2}});
      const double gap = 0.05 + 0.15 * u(rng);
      b.segment(b.point(0.5, 0.3 * t, gap), b.point(1.8, 0.7 * t, gap + 0.1 * u(rng)));
      break;
    }
    case TiltedFamily::kU: {
      const double t = 0.4 + 1.0 * u(rng), wall = 0.6 + 0.5 * u(rng);
      polygon_face(b, {{0, 0}, {3, 0}, {3, 2}, {3 - wall, 2}, {3 - wall, t}, {wall, t}, {wall, 2}, {0, 2}});
      b.point(1.5, 0.5 * (t + 2), 0.1 + 0.3 * u(rng));
      break;
    }
    case TiltedFamily::kStar: {
      const int k = 5 + static_cast<int>(3 * u(rng));
      const double r = 0.4 + 0.3 * u(rng), phase = u(rng);
      std::vector<std::array<double, 2>> corners;
      for (int i = 0; i < 2 * k; ++i) {
        const double a = phase + i * std::numbers::pi / k, radius = i % 2 == 0 ? 1.0 : r;
        corners.push_back({radius * std::cos(a), radius * std::sin(a)});
      }
      polygon_face(b, corners);
      b.point(0.1 * u(rng), 0.1 * u(rng), 0.2 + 0.3 * u(rng));
      break;
    }
    case TiltedFamily::kSlit: {
      const double w = 0.02 + 0.06 * u(rng), depth = 0.3 + 0.4 * u(rng), x = 0.3 + 0.4 * u(rng);
      polygon_face(b, {{0, 0}, {1, 0}, {1, 1}, {x + w, 1}, {x + w, 1 - depth}, {x - w, 1 - depth},
                       {x - w, 1}, {0, 1}});
      break;
    }
    case TiltedFamily::kHoled: {
      const double h0 = 0.75 + 0.5 * u(rng), h1 = 1.75 + 0.5 * u(rng);
      Face3 f;
      Polygon3 outer, inner;
      for (const auto& c : std::vector<std::array<double, 2>>{{0, 0}, {3, 0}, {3, 3}, {0, 3}})
        outer.corners.push_back(PointId{b.point(c[0], c[1], 0)});
      for (const auto& c : std::vector<std::array<double, 2>>{{h0, h0}, {h1, h0}, {h1, h1}, {h0, h1}})
        inner.corners.push_back(PointId{b.point(c[0], c[1], 0)});
      f.polygons = {outer, inner};
      f.holes.push_back({(h0 + h1) / 2, (h0 + h1) / 2, 0});
      b.plc.faces.push_back(f);
      const double gap = 0.05 + 0.1 * u(rng), x = h0 + gap, y = (h0 + h1) / 2;
      b.segment(b.point(x, y, -0.5 - u(rng)), b.point(x + 0.1 * u(rng), y, 0.5 + u(rng)));
      break;
    }
    case TiltedFamily::kBook: {
      const int pages = 3 + static_cast<int>(2 * u(rng));
      const double step = (6 + 9 * u(rng)) * kDegree, len = 0.5 + 0.3 * u(rng);
      const auto p0 = b.point(0, 0, 0), p1 = b.point(len, 0, 0);
      for (int i = 0; i < pages; ++i) {
        const double a = i * step, w = 0.3 + 0.2 * u(rng);
        const auto q2 = b.point(len, w * std::cos(a), w * std::sin(a));
        const auto q3 = b.point(0, w * std::cos(a), w * std::sin(a));
        b.face({p0, p1, q2, q3});
      }
      break;
    }
  }
  return b.finish();
}

}  // namespace

Plc3 random_tilted_plc_3d(TiltedFamily family, std::uint32_t seed) {
  std::mt19937 rng(seed * 2654435761u + 101u * static_cast<std::uint32_t>(family));
  Plc3 plc;
  for (int attempt = 0; attempt < 100; ++attempt) {
    plc = tilted_shape(family, rng);
    if (!validate(plc, ValidateOptions{0})) break;  // exactly planar before the rotation
  }
  static constexpr int kDigits[] = {17, 12, 9};
  const int digits = kDigits[seed % 3];
  Plc3 out = decimal(randomly_rotated(plc, rng()), digits);
  out.source = std::string(tilted_family_name(family)) + "#" + std::to_string(seed) + " (" +
               std::to_string(digits) + " digits)";
  return out;
}

Plc3 rotated(const Plc3& plc, const Point3& axis, double theta, const Point3& shift) {
  Plc3 out = plc;
  const double n = std::sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z);
  const double kx = axis.x / n, ky = axis.y / n, kz = axis.z / n;
  const double c = std::cos(theta), s = std::sin(theta);
  auto turn = [&](const Point3& p) {
    // Rodrigues: p cos + (k x p) sin + k (k . p)(1 - cos), then the shift.
    const double kp = kx * p.x + ky * p.y + kz * p.z;
    return Point3{p.x * c + (ky * p.z - kz * p.y) * s + kx * kp * (1 - c) + shift.x,
                  p.y * c + (kz * p.x - kx * p.z) * s + ky * kp * (1 - c) + shift.y,
                  p.z * c + (kx * p.y - ky * p.x) * s + kz * kp * (1 - c) + shift.z};
  };
  for (Point3& p : out.points) p = turn(p);
  for (Face3& f : out.faces) {
    for (Point3& h : f.holes) h = turn(h);
  }
  return out;
}

Plc3 randomly_rotated(const Plc3& plc, std::uint32_t rng_seed) {
  std::mt19937 rng(rng_seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double z = 2 * u(rng) - 1, phi = 2 * std::numbers::pi * u(rng);
  const double r = std::sqrt(1 - z * z);
  // 3..87 degrees past a random multiple of 90.
  const double theta = (90.0 * std::floor(4 * u(rng)) + 3 + 84 * u(rng)) * kDegree;
  const Point3 shift{4 * u(rng) - 2, 4 * u(rng) - 2, 4 * u(rng) - 2};
  return rotated(plc, {r * std::cos(phi), r * std::sin(phi), z}, theta, shift);
}

Plc3 decimal(const Plc3& plc, int digits) {
  Plc3 out = plc;
  auto round = [&](double& v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
    v = std::strtod(buffer, nullptr);
  };
  for (Point3& p : out.points) round(p.x), round(p.y), round(p.z);
  for (Face3& f : out.faces) {
    for (Point3& h : f.holes) round(h.x), round(h.y), round(h.z);
  }
  return out;
}

std::string poly_text(const Plc3& plc, int digits) {
  std::string out;
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%zu 3 0 0\n", plc.points.size());
  out += buffer;
  for (std::size_t i = 0; i < plc.points.size(); ++i) {
    const Point3& p = plc.points[i];
    std::snprintf(buffer, sizeof buffer, "%zu %.*g %.*g %.*g\n", i, digits, p.x, digits, p.y,
                  digits, p.z);
    out += buffer;
  }
  std::snprintf(buffer, sizeof buffer, "%zu 0\n", plc.faces.size());
  out += buffer;
  for (const Face3& f : plc.faces) {
    std::snprintf(buffer, sizeof buffer, "%zu %zu\n", f.polygons.size(), f.holes.size());
    out += buffer;
    for (const Polygon3& polygon : f.polygons) {
      out += std::to_string(polygon.corners.size());
      for (PointId c : polygon.corners) out += " " + std::to_string(c.value);
      out += "\n";
    }
    for (std::size_t h = 0; h < f.holes.size(); ++h) {
      std::snprintf(buffer, sizeof buffer, "%zu %.*g %.*g %.*g\n", h, digits, f.holes[h].x,
                    digits, f.holes[h].y, digits, f.holes[h].z);
      out += buffer;
    }
  }
  out += "0\n0\n";
  return out;
}

}  // namespace delfs::testing
