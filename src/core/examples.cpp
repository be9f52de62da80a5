// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's examples (Rand and Walkington, Sections 5 and 6), rebuilt from their
// descriptions. The paper shows pictures and gives no coordinates, so each PLC below is
// our design; these are the coordinates and the reasons for them.
//
// three-squares (Section 5, Figures 4-15): "one large square which is slightly below two
//   coplanar, disjoint squares".
//     large square  [0, 4] x [0, 4]     at z = 0
//     small squares [0.5, 1.9] x [1, 3] and [2.1, 3.5] x [1, 3]   at z = 0.1
//   12 points, 12 segments, 3 faces. The gap between the small squares (0.2) is the
//   smallest distance between disjoint segments, so it is realized in Step 1b; the height
//   (0.1) separates the faces but no two segments that close, so it is realized only in
//   Step 2b, as the paper says of its Figures 7 and 15.
//
// pyramid (Example 1, Figures 22-24): a square pyramid.
//     base [0, 1]^2 at z = 0, apex (0.5, 0.5, 0.7)
//   5 points, 8 segments, 5 faces (the base and four triangles).
//
// wheel (Example 2, Figures 25-27): "a wheel of 20 faces which lies slightly above a
//   disjoint square"; the spokes are rectangles, Figure 27 shows one with "the center of
//   the wheel at the bottom while the disjoint square is to the left", and the paper adds
//   that "the algorithm still terminates even in the presence of acute angles in the
//   input".
//     square [-1, 1]^2 at z = 0
//     axis   (0, 0, g) to (0, 0, g + h), with g = 0.08 and h = 0.8
//     spoke k (k = 0..19): the rectangle with corners (0, 0, g), (0, 0, g + h),
//            (r cos t, r sin t, g + h), (r cos t, r sin t, g), t = k * 18 degrees,
//            r = 0.8 (kWheelGap, kWheelHeight, kWheelRadius below)
//   So the wheel is centred above the square with its axis vertical; each spoke stands in a
//   vertical half-plane through the axis, its inner edge is the axis (the centre of the
//   wheel, at the bottom when the spoke is drawn with its radial direction up) and the
//   square lies below it along the axis (to the left in that drawing). Adjacent spokes
//   meet along the axis at 18-degree dihedral angles: the acute input angles. The spokes are
//   placed with exact quarter turns, so spokes k and k + 10 lie exactly in one plane.
//   42 + 4 = 46 points, 61 + 4 = 65 segments, 21 faces.
//   Table 1 (72, 202, 518, 2051, 11351 vertices after Steps 0, 1a, 1b, 2a, 2b) fits this
//   wheel's combinatorics but not its point count. Step 1a splits every segment once near
//   each end, so 202 - 72 = 130 says 65 segments: exactly the shared-axis wheel plus the
//   square (20 spokes with 3 edges of their own, and the axis). Step 2a splits each of the
//   65 + (518 - 72) = 511 subsegments into fourths, and 3 * 511 = 2051 - 518 agrees again.
//   The other 72 - 46 = 26 points then lie on no segment; we take them to belong to the
//   paper's implementation (a bounding lattice of its Delaunay tetrahedralization, say)
//   and do not model them. So this wheel gives 46 and 176 = 46 + 2 * 65 after Steps 0 and
//   1a whatever its sizes, and Table 1's later counts minus 26 (492, 2025, 11325) are what
//   Steps 1b, 2a and 2b can be compared with. The sizes are ours: square spokes
//   (h = r = 0.8), because thin ones refine far more in Step 1b than Table 1 shows
//   (h = 0.2 gave 745 after Step 1b), and a gap g = 0.08, 4% of the square's side. When
//   they were chosen, delfs gave 46, 176, 504, 2073, 10319 after the five steps.
//
// nonconvex (Example 3, Figures 28-29): "a PLC containing two non-convex faces".
//     face A, at z = 0: the U with outline [0, 3] x [0, 2] minus the notch [1, 2] x [1, 2]
//            (open towards +y); its bar [1, 2] x [0, 1] joins the two arms
//     face B, at x = 1.5: an arch (an upside-down U) with outline [-0.4, 1.4] in y by
//            [-0.5, 0.5] in z, minus the notch [-0.2, 1.2] x [-0.5, 0.3]
//   The two faces interlock like links of a chain without touching: A's bar runs through
//   B's notch and B's legs pass one through A's notch, one outside A beyond its edge
//   y = 0. Each leg is 0.2 from the nearest edge of A (y = 1 and y = 0), B's notch top is
//   0.3 above A's bar, and the sides of A's notch are 0.5 from B's plane.
//   16 points, 16 segments, 2 faces.
#include "delfs/examples.h"

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

namespace delfs {
namespace {

constexpr double kWheelGap = 0.08;     // height of the wheel above the square (4% of 2)
constexpr double kWheelHeight = 0.8;   // extent of a spoke along the axis
constexpr double kWheelRadius = 0.8;   // extent of a spoke from the axis
constexpr int kWheelSpokes = 20;

// Builds a Plc3 face by face from 0-based point ids.
class Builder {
 public:
  std::uint32_t point(double x, double y, double z) {
    plc_.points.push_back({x, y, z});
    return static_cast<std::uint32_t>(plc_.points.size() - 1);
  }
  void face(std::initializer_list<std::uint32_t> corners) {
    face(std::vector<std::uint32_t>(corners));
  }
  void face(const std::vector<std::uint32_t>& corners) {
    Polygon3 polygon;
    for (std::uint32_t c : corners) polygon.corners.push_back(PointId{c});
    Face3 face;
    face.polygons.push_back(std::move(polygon));
    plc_.faces.push_back(std::move(face));
  }
  Plc3 finish() {
    build_topology(plc_);
    return std::move(plc_);
  }

 private:
  Plc3 plc_;
};

// An axis-parallel rectangle [x0, x1] x [y0, y1] at height z, counter-clockwise from above.
void horizontal_rectangle(Builder& b, double x0, double x1, double y0, double y1, double z) {
  const std::uint32_t p0 = b.point(x0, y0, z), p1 = b.point(x1, y0, z), p2 = b.point(x1, y1, z),
                      p3 = b.point(x0, y1, z);
  b.face({p0, p1, p2, p3});
}

Plc3 three_squares() {
  Builder b;
  horizontal_rectangle(b, 0, 4, 0, 4, 0);
  horizontal_rectangle(b, 0.5, 1.9, 1, 3, 0.1);
  horizontal_rectangle(b, 2.1, 3.5, 1, 3, 0.1);
  return b.finish();
}

Plc3 pyramid() {
  Builder b;
  const std::uint32_t p0 = b.point(0, 0, 0), p1 = b.point(1, 0, 0), p2 = b.point(1, 1, 0),
                      p3 = b.point(0, 1, 0), apex = b.point(0.5, 0.5, 0.7);
  b.face({p0, p3, p2, p1});  // the base, facing down (outward)
  b.face({p0, p1, apex});
  b.face({p1, p2, apex});
  b.face({p2, p3, apex});
  b.face({p3, p0, apex});
  return b.finish();
}

Plc3 wheel() {
  Builder b;
  horizontal_rectangle(b, -1, 1, -1, 1, 0);
  const double bottom = kWheelGap, top = kWheelGap + kWheelHeight;
  const std::uint32_t axis_bottom = b.point(0, 0, bottom), axis_top = b.point(0, 0, top);
  // Outer corners of spoke k. Only the first quarter comes from cos and sin; the others
  // are it turned by exact quarter turns, (x, y) -> (-y, x), so that the wheel's symmetry
  // is exact: opposite spokes are exactly coplanar, and spoke 5 is exactly on the y axis.
  constexpr int kQuarter = kWheelSpokes / 4;
  double cx[kWheelSpokes], cy[kWheelSpokes];
  for (int k = 0; k < kQuarter; ++k) {
    const double t = 2 * std::numbers::pi * k / kWheelSpokes;
    cx[k] = kWheelRadius * std::cos(t);
    cy[k] = kWheelRadius * std::sin(t);
  }
  for (int k = kQuarter; k < kWheelSpokes; ++k) {
    cx[k] = 0.0 - cy[k - kQuarter];  // not -y, which would write 0 as -0
    cy[k] = cx[k - kQuarter];
  }
  for (int k = 0; k < kWheelSpokes; ++k) {
    const std::uint32_t outer_top = b.point(cx[k], cy[k], top);
    const std::uint32_t outer_bottom = b.point(cx[k], cy[k], bottom);
    b.face({axis_bottom, axis_top, outer_top, outer_bottom});
  }
  return b.finish();
}

Plc3 nonconvex() {
  Builder b;
  // Face A: the U in z = 0, open towards +y.
  const std::vector<std::uint32_t> u = {
      b.point(0, 0, 0), b.point(3, 0, 0), b.point(3, 2, 0), b.point(2, 2, 0),
      b.point(2, 1, 0), b.point(1, 1, 0), b.point(1, 2, 0), b.point(0, 2, 0)};
  b.face(u);
  // Face B: the arch in x = 1.5, open towards -z, straddling A's bar.
  constexpr double x = 1.5;
  const std::vector<std::uint32_t> arch = {
      b.point(x, -0.4, -0.5), b.point(x, -0.2, -0.5), b.point(x, -0.2, 0.3), b.point(x, 1.2, 0.3),
      b.point(x, 1.2, -0.5),  b.point(x, 1.4, -0.5),  b.point(x, 1.4, 0.5),  b.point(x, -0.4, 0.5)};
  b.face(arch);
  return b.finish();
}

}  // namespace

std::vector<std::string> paper_example_names() {
  return {"three-squares", "pyramid", "wheel", "nonconvex"};
}

std::optional<Plc3> paper_example(const std::string& name) {
  if (name == "three-squares") return three_squares();
  if (name == "pyramid") return pyramid();
  if (name == "wheel") return wheel();
  if (name == "nonconvex") return nonconvex();
  return std::nullopt;
}

}  // namespace delfs
