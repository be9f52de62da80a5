// SPDX-License-Identifier: GPL-3.0-or-later
#include "random_plc_3d.h"

#include <algorithm>
#include <cmath>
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
  // refines the faces towards the shared edge about as 1/theta^2 (README, "Cost"), so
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

}  // namespace delfs::testing
