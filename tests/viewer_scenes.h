// SPDX-License-Identifier: GPL-3.0-or-later
// Small hand-made scenes of the viewer's tests (viewer_test.cpp: the page's data;
// viewer_pages.cpp and tests/viewer/test_browser.py: the page in a headless browser).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "delfs/picture.h"

namespace delfs::viewer_test {

/// Adds the unit square [x0, x0 + 1] x [0, 1] (2D) as two triangles, every vertex valued
/// `value`, its four sides as edges.
inline void add_square(PictureScene& s, double x0, double value) {
  const auto first = static_cast<std::uint32_t>(s.vertices.size());
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) {
    s.vertices.push_back({x0 + x, y, 0});
    s.values.push_back(value);
  }
  s.triangles.push_back({first, first + 1, first + 2});
  s.triangles.push_back({first, first + 2, first + 3});
  for (std::uint32_t k = 0; k < 4; ++k) s.edges.push_back({first + k, first + (k + 1) % 4});
}

/// 2D: three unit squares in a row, valued 0.01, 0.1 and 1: on the log scale from 0.01 to
/// 1 they are thin_colour(0), thin_colour(0.5) and thin_colour(1), uniform, unlit.
inline PictureScene three_squares_2d() {
  PictureScene s;
  s.dimension = 2;
  s.title = "three squares";
  s.value_name = "estimated lfs";
  add_square(s, 0.0, 0.01);
  add_square(s, 1.25, 0.1);
  add_square(s, 2.5, 1.0);
  s.lone_points.push_back(0);
  s.spots.push_back({1, {0.5, 0.5, 0}, {0.4, 0.5, 0}, {0.6, 0.5, 0}, 0.01, "the first square, width 0.01"});
  return s;
}

/// 3D: the cube [0, 1]^3 shifted by `offset` along every axis, twelve triangles (faces
/// numbered 1..6), values from 0.02 at the origin corner to 2 at the far one, its twelve
/// edges, two spots; a title and sentences that try to break out of the page.
inline PictureScene cube_3d(double offset = 0) {
  PictureScene s;
  s.dimension = 3;
  s.title = "cube \"quoted\" </script><script>window.broken=1</script> & <!-- 'x'";
  s.value_name = "estimated lfs";
  for (int i = 0; i < 8; ++i) {
    const double x = i & 1, y = (i >> 1) & 1, z = (i >> 2) & 1;
    s.vertices.push_back({offset + x, offset + y, offset + z});
    s.values.push_back(0.02 * std::pow(100.0, (x + y + z) / 3));
  }
  // Each face as two triangles: corners by bit pattern (x = bit 0, y = bit 1, z = bit 2).
  const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                     {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    const auto* q = quads[f];
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
    s.triangle_face.push_back(f + 1);
    s.triangle_face.push_back(f + 1);
  }
  for (std::uint32_t a = 0; a < 8; ++a) {
    for (std::uint32_t bit = 1; bit < 8; bit <<= 1) {
      if (!(a & bit)) s.edges.push_back({a, a | bit});
    }
  }
  s.spots.push_back({1, {offset, offset, offset}, {offset, offset, offset}, {offset + 0.1, offset, offset},
                     0.02, "at the corner \"0\" </script> <b>bold?</b>"});
  s.spots.push_back({2, {offset + 1, offset + 1, offset + 1}, {offset + 1, offset + 1, offset + 1},
                     {offset + 1, offset + 1, offset + 1}, 2, "the far corner & more"});
  return s;
}

/// One triangle whose vertices have no usable value but one: NaN, -1 and 0.5.
inline PictureScene one_triangle_3d() {
  PictureScene s;
  s.dimension = 3;
  s.title = "one triangle";
  s.value_name = "estimated lfs";
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5}};
  s.values = {std::numeric_limits<double>::quiet_NaN(), -1, 0.5};
  s.triangles = {{0, 1, 2}};
  s.triangle_face = {7};
  return s;
}

inline PictureScene empty_scene() {
  PictureScene s;
  s.title = "empty";
  s.value_name = "estimated lfs";
  return s;
}

}  // namespace delfs::viewer_test
