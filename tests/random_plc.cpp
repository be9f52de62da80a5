// SPDX-License-Identifier: GPL-3.0-or-later
#include "random_plc.h"

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <utility>

#include "core/predicates.h"
#include "delfs/validate.h"

namespace delfs::testing {

const char* family_name(Family2d f) {
  switch (f) {
    case Family2d::kFan: return "fan";
    case Family2d::kNearlyTouching: return "nearly-touching";
    case Family2d::kFreePoints: return "free-points";
    case Family2d::kGrid: return "grid";
    case Family2d::kRandomSegments: return "random-segments";
    case Family2d::kRectilinear: return "rectilinear";
  }
  return "?";
}

namespace {

struct Builder {
  Plc2 plc;
  std::uint32_t add_point(double x, double y) {
    plc.points.push_back({x, y});
    return static_cast<std::uint32_t>(plc.points.size() - 1);
  }
  void add_segment(std::uint32_t a, std::uint32_t b) {
    plc.segments.push_back(Segment{PointId{a}, PointId{b}, 0, 0});
  }
};

// Does segment pq cross or touch any existing segment other than at a shared end, or pass
// through an existing point? Exact predicates; the generator's rejection test.
bool conflicts(const Plc2& plc, std::uint32_t p, std::uint32_t q) {
  const Kernel::Segment_2 s(to_cgal(plc.points[p]), to_cgal(plc.points[q]));
  for (const Segment& t : plc.segments) {
    const bool shares = t.a.value == p || t.a.value == q || t.b.value == p || t.b.value == q;
    const Kernel::Segment_2 u(to_cgal(plc.points[t.a.value]), to_cgal(plc.points[t.b.value]));
    if (!shares && CGAL::do_intersect(s, u)) return true;
    if (shares && CGAL::collinear(s.source(), s.target(), u.source()) &&
        CGAL::collinear(s.source(), s.target(), u.target())) {
      return true;  // collinear overlap through the shared end
    }
  }
  for (std::uint32_t i = 0; i < plc.points.size(); ++i) {
    if (i == p || i == q) continue;
    if (s.has_on(to_cgal(plc.points[i]))) return true;
  }
  return false;
}

Plc2 fan(std::mt19937& rng) {
  Builder b;
  std::uniform_real_distribution<double> u(0, 1);
  const double apex_x = u(rng), apex_y = u(rng);
  const std::uint32_t apex = b.add_point(apex_x, apex_y);
  const int k = 2 + static_cast<int>(u(rng) * 6);
  double angle = u(rng) * 2 * std::numbers::pi;
  for (int i = 0; i < k; ++i) {
    // Angles between consecutive fan segments from 1 to about 40 degrees.
    const double gap_deg = 1.0 + 39.0 * std::pow(u(rng), 3);
    angle += gap_deg * std::numbers::pi / 180.0;
    const double len = 0.2 + u(rng);
    const std::uint32_t e = b.add_point(apex_x + len * std::cos(angle), apex_y + len * std::sin(angle));
    if (!conflicts(b.plc, apex, e)) b.add_segment(apex, e);
  }
  const int free_points = static_cast<int>(u(rng) * 5);
  for (int i = 0; i < free_points; ++i) b.add_point(apex_x + 2 * u(rng) - 1, apex_y + 2 * u(rng) - 1);
  return b.plc;
}

Plc2 nearly_touching(std::mt19937& rng) {
  Builder b;
  std::uniform_real_distribution<double> u(0, 1);
  const int pairs = 1 + static_cast<int>(u(rng) * 3);
  for (int i = 0; i < pairs; ++i) {
    const double gap = std::pow(10.0, -1.0 - 3.0 * u(rng));  // 1e-1 .. 1e-4
    const double ox = 3.0 * i, oy = u(rng);
    if (u(rng) < 0.5) {
      // Parallel, overlapping in x, gap apart.
      const std::uint32_t a = b.add_point(ox, oy), c = b.add_point(ox + 1, oy);
      const std::uint32_t d = b.add_point(ox + 0.3 + 0.4 * u(rng), oy + gap);
      const std::uint32_t e = b.add_point(ox + 1.5, oy + gap);
      b.add_segment(a, c);
      b.add_segment(d, e);
    } else {
      // T: an end of one segment a gap away from the interior of another.
      const std::uint32_t a = b.add_point(ox, oy), c = b.add_point(ox + 1, oy);
      const std::uint32_t d = b.add_point(ox + 0.2 + 0.6 * u(rng), oy + gap);
      const std::uint32_t e = b.add_point(ox + 0.5 * u(rng) + 0.2, oy + 1);
      b.add_segment(a, c);
      b.add_segment(d, e);
    }
  }
  return b.plc;
}

Plc2 free_points(std::mt19937& rng) {
  Builder b;
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 10 + static_cast<int>(u(rng) * 40);
  for (int i = 0; i < n; ++i) b.add_point(u(rng), u(rng));
  for (int i = 0; i < 4; ++i) {
    const std::uint32_t p = static_cast<std::uint32_t>(u(rng) * n), q = static_cast<std::uint32_t>(u(rng) * n);
    if (p != q && !conflicts(b.plc, p, q)) {
      bool dup = false;
      for (const Segment& s : b.plc.segments) {
        dup = dup || (s.a.value == p && s.b.value == q) || (s.a.value == q && s.b.value == p);
      }
      if (!dup) b.add_segment(p, q);
    }
  }
  return b.plc;
}

Plc2 grid(std::mt19937& rng, bool rectilinear_only) {
  Builder b;
  std::uniform_real_distribution<double> u(0, 1);
  const int k = 3 + static_cast<int>(u(rng) * 5);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) b.add_point(i, j);
  }
  auto id = [k](int i, int j) { return static_cast<std::uint32_t>(i * k + j); };
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      if (i + 1 < k && u(rng) < 0.3) b.add_segment(id(i, j), id(i + 1, j));
      if (j + 1 < k && u(rng) < 0.3) b.add_segment(id(i, j), id(i, j + 1));
      if (!rectilinear_only && i + 1 < k && j + 1 < k && u(rng) < 0.15 &&
          !conflicts(b.plc, id(i, j), id(i + 1, j + 1))) {
        b.add_segment(id(i, j), id(i + 1, j + 1));
      }
    }
  }
  return b.plc;
}

Plc2 random_segments(std::mt19937& rng) {
  Builder b;
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 5 + static_cast<int>(u(rng) * 20);
  for (int tries = 0; tries < 10 * n && static_cast<int>(b.plc.segments.size()) < n; ++tries) {
    const double x = u(rng), y = u(rng), len = 0.05 + 0.4 * u(rng), th = u(rng) * 2 * std::numbers::pi;
    Plc2 trial = b.plc;
    const std::uint32_t p = static_cast<std::uint32_t>(trial.points.size());
    trial.points.push_back({x, y});
    trial.points.push_back({x + len * std::cos(th), y + len * std::sin(th)});
    if (conflicts(trial, p, p + 1)) continue;
    trial.segments.push_back(Segment{PointId{p}, PointId{p + 1}, 0, 0});
    if (!validate(trial)) b.plc = std::move(trial);
  }
  return b.plc;
}

Plc2 rectilinear(std::mt19937& rng) {
  // Axis-parallel boxes, side by side with gaps down to 1e-3, some with a box nested
  // inside close to a wall, and free points: all angles are 90 or 180 degrees.
  Builder b;
  std::uniform_real_distribution<double> u(0, 1);
  auto box = [&](double x0, double y0, double w, double h) {
    const std::uint32_t a = b.add_point(x0, y0), c = b.add_point(x0 + w, y0);
    const std::uint32_t d = b.add_point(x0 + w, y0 + h), e = b.add_point(x0, y0 + h);
    b.add_segment(a, c);
    b.add_segment(c, d);
    b.add_segment(d, e);
    b.add_segment(e, a);
  };
  const int boxes = 1 + static_cast<int>(u(rng) * 3);
  double x = 0;
  for (int i = 0; i < boxes; ++i) {
    const double w = 0.2 + u(rng), h = 0.05 + u(rng), y0 = 0.5 * u(rng);
    box(x, y0, w, h);
    if (u(rng) < 0.5) {
      const double gap = std::pow(10.0, -1.0 - 2.0 * u(rng));  // to the left wall
      box(x + gap, y0 + 0.25 * h, 0.5 * w, 0.5 * h);
    }
    x += w + std::pow(10.0, -3.0 * u(rng));  // gap to the next box: 1e-3 .. 1
  }
  const int free_points = static_cast<int>(u(rng) * 4);
  for (int i = 0; i < free_points; ++i) b.add_point(x * u(rng), -0.2 - u(rng));
  return b.plc;
}

}  // namespace

Plc2 random_plc_2d(Family2d family, std::uint32_t seed) {
  std::mt19937 rng(seed * 2654435761u + static_cast<std::uint32_t>(family));
  for (int attempt = 0; attempt < 100; ++attempt) {
    Plc2 plc;
    switch (family) {
      case Family2d::kFan: plc = fan(rng); break;
      case Family2d::kNearlyTouching: plc = nearly_touching(rng); break;
      case Family2d::kFreePoints: plc = free_points(rng); break;
      case Family2d::kGrid: plc = grid(rng, false); break;
      case Family2d::kRandomSegments: plc = random_segments(rng); break;
      case Family2d::kRectilinear: plc = rectilinear(rng); break;
    }
    plc.source = std::string(family_name(family)) + "#" + std::to_string(seed);
    if (plc.points.size() >= 2 && !validate(plc)) return plc;
  }
  return Plc2{};
}

Plc2 transformed(const Plc2& plc, double scale, double theta, double tx, double ty) {
  Plc2 out = plc;
  const double c = std::cos(theta), s = std::sin(theta);
  for (Point2& p : out.points) {
    const double x = p.x, y = p.y;
    p = {scale * (c * x - s * y) + tx, scale * (s * x + c * y) + ty};
  }
  return out;
}

}  // namespace delfs::testing
