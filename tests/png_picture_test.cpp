// SPDX-License-Identifier: GPL-3.0-or-later
// NAME.png, the picture coloured by the estimate (picture.h, src/io/png_picture.cpp): the
// pictures are decoded with cairo and their pixels examined. DELFS_PICTURE_DIR in the
// environment keeps every picture drawn here, as NAME.png in that folder, to look at.
#include <cairo.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "delfs/picture.h"
#include "io/colour_map.h"
#include "io/png_picture.h"

using namespace delfs;

namespace {

struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;
  Rgb at(double x, double y) const {
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    if (i < 0 || j < 0 || i >= width || j >= height) return {0, 0, 0};
    return pixels[static_cast<std::size_t>(j) * static_cast<std::size_t>(width) + static_cast<std::size_t>(i)];
  }
};

struct PngReader {
  const std::string* bytes;
  std::size_t pos = 0;
};

cairo_status_t read_png_bytes(void* closure, unsigned char* data, unsigned int length) {
  auto* r = static_cast<PngReader*>(closure);
  if (r->pos + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
  std::copy_n(r->bytes->data() + r->pos, length, data);
  r->pos += length;
  return CAIRO_STATUS_SUCCESS;
}

/// The PNG decoded by cairo; width 0 when it is not a valid PNG.
Image decode(const std::string& png) {
  PngReader reader{&png};
  cairo_surface_t* s = cairo_image_surface_create_from_png_stream(read_png_bytes, &reader);
  Image image;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    image.width = cairo_image_surface_get_width(s);
    image.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < image.height; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
      for (int x = 0; x < image.width; ++x) {
        const std::uint32_t p = row[x];
        image.pixels.push_back({static_cast<std::uint8_t>(p >> 16), static_cast<std::uint8_t>(p >> 8),
                                static_cast<std::uint8_t>(p)});
      }
    }
  }
  cairo_surface_destroy(s);
  return image;
}

std::string render(const PictureScene& scene, const std::string& name, const PngOptions& options = {}) {
  StringOutputStream out;
  write_png_picture(out, scene, options);
  std::string png = out.take();
  if (const char* dir = std::getenv("DELFS_PICTURE_DIR")) {
    std::ofstream(std::string(dir) + "/" + name + ".png", std::ios::binary) << png;
  }
  return png;
}

int distance(const Rgb& a, const Rgb& b) {
  int d = 0;
  for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int{a[k]} - int{b[k]}));
  return d;
}

bool is_reddish(const Rgb& c) { return c[0] > c[2] + 40; }
bool is_bluish(const Rgb& c) { return c[2] > c[0] + 40; }
bool is_dark(const Rgb& c) { return c[0] < 70 && c[1] < 70 && c[2] < 70; }

const Rgb kWhite = {255, 255, 255};

/// Adds the square [x0, x0 + side] x [y0, y0 + side] at height z, as two triangles (3D)
/// with `value` at its corners, and its sides as edges.
void add_square(PictureScene& s, double x0, double y0, double z, double side, double value) {
  const auto base = static_cast<std::uint32_t>(s.vertices.size());
  s.vertices.insert(s.vertices.end(), {{x0, y0, z}, {x0 + side, y0, z}, {x0 + side, y0 + side, z}, {x0, y0 + side, z}});
  s.values.insert(s.values.end(), 4, value);
  s.triangles.push_back({base, base + 1, base + 2});
  s.triangles.push_back({base, base + 2, base + 3});
  for (std::uint32_t k = 0; k < 4; ++k) s.edges.push_back({base + k, base + (k + 1) % 4});
}

/// Two parallel squares one above the other: [0, 4]^2 at z = 0 and at z = 1.
PictureScene two_squares(double lower_value, double upper_value, bool upper_first) {
  PictureScene s;
  s.title = "two squares";
  s.value_name = "estimated lfs";
  if (upper_first) {
    add_square(s, 0, 0, 1, 4, upper_value);
    add_square(s, 0, 0, 0, 4, lower_value);
  } else {
    add_square(s, 0, 0, 0, 4, lower_value);
    add_square(s, 0, 0, 1, 4, upper_value);
  }
  return s;
}

/// 2D: the square [0, 10]^2 with the triangular hole (3, 3), (7, 3), (5, 7), triangulated,
/// every input edge drawn; `values` per vertex (outer corners A B C D, then hole P Q R).
PictureScene square_with_hole(std::vector<double> values = {1, 2, 4, 8, 0.5, 0.5, 0.5}) {
  PictureScene s;
  s.dimension = 2;
  s.title = "square with a hole";
  s.value_name = "estimated lfs";
  s.vertices = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {3, 3, 0}, {7, 3, 0}, {5, 7, 0}};
  s.values = std::move(values);
  enum : std::uint32_t { A, B, C, D, P, Q, R };
  s.triangles = {{A, B, Q}, {A, Q, P}, {B, C, Q}, {Q, C, R}, {C, D, R}, {D, A, P}, {D, P, R}};
  s.edges = {{A, B}, {B, C}, {C, D}, {D, A}, {P, Q}, {Q, R}, {R, P}};
  return s;
}

/// 2D: the square [0, 10]^2 fanned around `centre`, values 1 to 4 at its corners and 0.01
/// at the centre.
PictureScene fan_square(const Point3& centre) {
  PictureScene s;
  s.dimension = 2;
  s.title = "fan";
  s.value_name = "estimated lfs";
  s.vertices = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, centre};
  s.values = {1, 2, 3, 4, 0.01};
  s.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  return s;
}

}  // namespace

TEST(PngPicture, FrontSquareHidesTheBackOne) {
  // Without spots the view is isometric, from (1, -1, 1): the square at z = 1 is in front.
  for (bool upper_first : {false, true}) {
    for (bool upper_thin : {false, true}) {
      const PictureScene scene = two_squares(upper_thin ? 100 : 1, upper_thin ? 1 : 100, upper_first);
      const PictureFrame frame = picture_frame(scene, {});
      ASSERT_GT(frame.view.toward.z, 0.5);
      const Image image = decode(render(scene, "two-squares"));
      ASSERT_EQ(image.width, 1200);
      // The centre of the lower square is behind the upper one: the upper square's colour.
      const Point3 behind{2, 2, 0};
      const Rgb c = image.at(frame.pixel_x(behind), frame.pixel_y(behind));
      EXPECT_TRUE(upper_thin ? is_reddish(c) : is_bluish(c))
          << "upper first " << upper_first << ", upper thin " << upper_thin << ": " << int{c[0]} << " "
          << int{c[1]} << " " << int{c[2]};
    }
  }
}

TEST(PngPicture, SpotBehindTheSurfaceIsOutOfSightAndDrawnHollow) {
  PictureScene scene = two_squares(1, 100, false);
  scene.spots.push_back({1, {2, 2, 0}, {2, 2, 0}, {2, 2, 0}, 1, "between face 1 and face 2, width 1"});
  // From above the upper square hides it; from below it is in sight.
  EXPECT_FALSE(picture_spots_in_sight(scene, isometric_picture_view(), 1)[0]);
  EXPECT_TRUE(picture_spots_in_sight(scene, picture_view_toward({0.3, -0.2, -1}), 1)[0]);
  // The chooser shows it (from below, or from the side between the squares).
  const PictureView chosen = choose_picture_view(scene);
  EXPECT_TRUE(picture_spots_in_sight(scene, chosen, 1)[0]);
  // A spot on the upper square, seen from above: in sight, drawn solid at its place.
  scene.spots[0].location = {2, 2, 1};
  ASSERT_TRUE(picture_spots_in_sight(scene, isometric_picture_view(), 1)[0]);
}

TEST(PngPicture, SpotMarkersAtTheirPlaces) {
  // 2D: every spot is in sight; the marker is a dark disc at the projected location.
  PictureScene scene = square_with_hole();
  const Image plain = decode(render(scene, "hole-no-spots"));
  scene.spots.push_back({1, {1.5, 8, 0}, {1.5, 8, 0}, {1.5, 8, 0}, 0.5, "between point 1 and segment 3, width 0.5"});
  scene.spots.push_back({2, {8.5, 1.5, 0}, {8.5, 1.5, 0}, {8.5, 1.5, 0}, 0.7, "between point 2 and segment 4, width 0.7"});
  const PictureFrame frame = picture_frame(scene, {});
  const Image image = decode(render(scene, "hole-spots"));
  for (const PictureSpot& spot : scene.spots) {
    const double x = frame.pixel_x(spot.location), y = frame.pixel_y(spot.location);
    ASSERT_GT(x, frame.left);
    ASSERT_LT(x, frame.left + frame.width);
    for (auto [dx, dy] : {std::pair{4, 0}, {-4, 0}, {0, 4}, {0, -4}}) {
      EXPECT_TRUE(is_dark(image.at(x + dx, y + dy))) << "spot " << spot.rank << " at " << x + dx << " " << y + dy;
    }
  }
  // Without spots the same places show the colours: the picture is in the same frame.
  const PictureFrame plain_frame = picture_frame(square_with_hole(), {});
  const Point3 p = scene.spots[0].location;
  EXPECT_FALSE(is_dark(plain.at(plain_frame.pixel_x(p) + 4, plain_frame.pixel_y(p))));
}

TEST(PngPicture, HiddenSpotMarkerIsHollow) {
  // A closed cube [0, 4]^3: spot 1 on its top face, spot 2 at its centre (in sight from
  // nowhere).
  PictureScene scene;
  scene.title = "cube";
  scene.value_name = "estimated lfs";
  const std::uint32_t n = 5;
  auto grid = [&](int axis, double level) {
    const auto base = static_cast<std::uint32_t>(scene.vertices.size());
    for (std::uint32_t j = 0; j < n; ++j) {
      for (std::uint32_t i = 0; i < n; ++i) {
        const double u = i, v = j;
        scene.vertices.push_back(axis == 0 ? Point3{level, u, v} : axis == 1 ? Point3{u, level, v} : Point3{u, v, level});
        scene.values.push_back(1 + u + v);
      }
    }
    for (std::uint32_t j = 0; j + 1 < n; ++j) {
      for (std::uint32_t i = 0; i + 1 < n; ++i) {
        const std::uint32_t a = base + j * n + i;
        scene.triangles.push_back({a, a + 1, a + n + 1});
        scene.triangles.push_back({a, a + n + 1, a + n});
      }
    }
  };
  for (int axis = 0; axis < 3; ++axis) {
    grid(axis, 0);
    grid(axis, 4);
  }
  scene.spots.push_back({1, {1, 1, 4}, {1, 1, 4}, {1, 1, 4}, 1, "on top"});
  scene.spots.push_back({2, {2, 2, 2}, {2, 2, 2}, {2, 2, 2}, 2, "inside"});
  const PictureFrame frame = picture_frame(scene, {});
  const std::vector<bool> seen = picture_spots_in_sight(scene, frame.view, 2);
  ASSERT_TRUE(seen[0]);
  EXPECT_GT(frame.view.toward.z, 0);
  EXPECT_FALSE(seen[1]);
  const Image image = decode(render(scene, "cube"));
  // The hollow marker's middle shows the surface, where a solid one is dark.
  const Point3 hidden = scene.spots[1].location;
  EXPECT_FALSE(is_dark(image.at(frame.pixel_x(hidden) + 3, frame.pixel_y(hidden))));
  EXPECT_TRUE(is_dark(image.at(frame.pixel_x(hidden) + 6, frame.pixel_y(hidden))) ||
              is_dark(image.at(frame.pixel_x(hidden) - 6, frame.pixel_y(hidden))) ||
              is_dark(image.at(frame.pixel_x(hidden), frame.pixel_y(hidden) + 6)) ||
              is_dark(image.at(frame.pixel_x(hidden), frame.pixel_y(hidden) - 6)));
  const Point3 shown = scene.spots[0].location;
  EXPECT_TRUE(is_dark(image.at(frame.pixel_x(shown) + 4, frame.pixel_y(shown))));
}

TEST(PngPicture, ColourBarAndThinnestVertex) {
  // 2D (no shading): a square fanned around its centre, thinnest at the centre.
  const PictureScene scene = fan_square({5, 5, 0});
  const Image image = decode(render(scene, "fan"));
  const PictureFrame frame = picture_frame(scene, {});
  // The colour bar (right of the surface's box) holds both ends of the map, exactly.
  bool thin = false, thick = false;
  for (int y = 0; y < image.height; ++y) {
    for (int x = frame.left + frame.width; x < image.width; ++x) {
      thin = thin || image.at(x, y) == thin_colour(0);
      thick = thick || image.at(x, y) == thin_colour(1);
    }
  }
  EXPECT_TRUE(thin);
  EXPECT_TRUE(thick);
  // At the thinnest vertex: the thin end's colour; at the thickest corner (inside): blue.
  const Point3 centre{5, 5, 0};
  EXPECT_LE(distance(image.at(frame.pixel_x(centre), frame.pixel_y(centre)), thin_colour(0)), 12);
  const Point3 corner{0.05, 9.95, 0};
  EXPECT_LE(distance(image.at(frame.pixel_x(corner), frame.pixel_y(corner)), thin_colour(1)), 12);
}

TEST(PngPicture, HoleStaysBackground) {
  const PictureScene scene = square_with_hole();
  const Image image = decode(render(scene, "square-with-hole"));
  const PictureFrame frame = picture_frame(scene, {});
  const Point3 in_hole{5, 13.0 / 3, 0};
  EXPECT_EQ(image.at(frame.pixel_x(in_hole), frame.pixel_y(in_hole)), kWhite);
  const Point3 in_domain{1, 5, 0};
  const Rgb c = image.at(frame.pixel_x(in_domain), frame.pixel_y(in_domain));
  EXPECT_GT(distance(c, kWhite), 20);
  // The input edges are drawn black on top: the middle of the hole's lower side.
  const Point3 on_edge{5, 3, 0};
  EXPECT_TRUE(is_dark(image.at(frame.pixel_x(on_edge), frame.pixel_y(on_edge))));
  // The domain fills the box with square pixels: 10 model units across the same pixels both ways.
  EXPECT_NEAR(frame.pixel_x({10, 0, 0}) - frame.pixel_x({0, 0, 0}), frame.pixel_y({0, 0, 0}) - frame.pixel_y({0, 10, 0}),
              1e-9);
}

TEST(PngPicture, VerticesWithoutValueAreGrey) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // The triangle D P R (corners 3, 4, 6) has a vertex without a value (P: NaN).
  const PictureScene scene = square_with_hole({1, 2, 4, 8, nan, 0.5, 0.5});
  const Image image = decode(render(scene, "grey"));
  const PictureFrame frame = picture_frame(scene, {});
  const Point3 in_dpr{(0 + 3 + 5) / 3.0, (10 + 3 + 7) / 3.0, 0};
  EXPECT_EQ(image.at(frame.pixel_x(in_dpr), frame.pixel_y(in_dpr)), (Rgb{150, 150, 150}));
  // The others are coloured.
  const Point3 in_abq{(0 + 10 + 7) / 3.0, 1, 0};
  EXPECT_GT(distance(image.at(frame.pixel_x(in_abq), frame.pixel_y(in_abq)), Rgb{150, 150, 150}), 20);
}

TEST(PngPicture, LabelsDoNotOverlap) {
  for (int cluster : {0, 1, 2}) {
    std::vector<Point2> anchors, sizes;
    for (int k = 0; k < 10; ++k) {
      // All at one point; along a short line; on a ring of 5 pixels.
      const Point2 a = cluster == 0   ? Point2{300, 200}
                       : cluster == 1 ? Point2{300 + 3.0 * k, 200}
                                      : Point2{300 + 5 * std::cos(k), 200 + 5 * std::sin(k)};
      anchors.push_back(a);
      sizes.push_back({k == 9 ? 26.0 : 17.0, 16});
    }
    // One near a corner of the picture.
    anchors.push_back({2, 2});
    sizes.push_back({26, 16});
    const std::vector<LabelBox> boxes = place_labels(anchors, sizes, 640, 480, 6);
    ASSERT_EQ(boxes.size(), anchors.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      EXPECT_GE(boxes[i].x, 0);
      EXPECT_GE(boxes[i].y, 0);
      EXPECT_LE(boxes[i].x + boxes[i].width, 640);
      EXPECT_LE(boxes[i].y + boxes[i].height, 480);
      EXPECT_EQ(boxes[i].width, sizes[i].x);
      // Near its anchor.
      EXPECT_LT(std::hypot(boxes[i].x + boxes[i].width / 2 - anchors[i].x, boxes[i].y + boxes[i].height / 2 - anchors[i].y),
                120);
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_FALSE(labels_overlap(boxes[i], boxes[j])) << "cluster " << cluster << ": labels " << i << " and " << j;
      }
    }
  }
  // A lone label keeps off its marker.
  const std::vector<LabelBox> one = place_labels({{100, 100}}, {{20, 16}}, 640, 480, 6);
  EXPECT_FALSE(labels_overlap(one[0], {94, 94, 12, 12}));
}

TEST(PngPicture, ViewChooserLooksIntoTheHole) {
  // A square tube along x, closed at x = 0, open at x = 10: its inside at (5, 0, 0.5) is in
  // sight only from within about 6 degrees of +x (the spot is in the hole of a box).
  PictureScene scene;
  scene.title = "tube";
  scene.value_name = "estimated lfs";
  const double y[2] = {-0.5, 0.5}, z[2] = {0, 1};
  auto vertex = [&](double x, double yy, double zz) {
    scene.vertices.push_back({x, yy, zz});
    scene.values.push_back(0.5 + x / 10);
    return static_cast<std::uint32_t>(scene.vertices.size() - 1);
  };
  auto quad = [&](Point3 a, Point3 b, Point3 c, Point3 d) {
    // Split into strips along x so that the walls have many triangles.
    const std::uint32_t ia = vertex(a.x, a.y, a.z), ib = vertex(b.x, b.y, b.z), ic = vertex(c.x, c.y, c.z),
                        id = vertex(d.x, d.y, d.z);
    scene.triangles.push_back({ia, ib, ic});
    scene.triangles.push_back({ia, ic, id});
  };
  for (int k = 0; k < 10; ++k) {
    const double x0 = k, x1 = k + 1;
    quad({x0, y[0], z[0]}, {x1, y[0], z[0]}, {x1, y[1], z[0]}, {x0, y[1], z[0]});  // bottom
    quad({x0, y[0], z[1]}, {x1, y[0], z[1]}, {x1, y[1], z[1]}, {x0, y[1], z[1]});  // top
    quad({x0, y[0], z[0]}, {x1, y[0], z[0]}, {x1, y[0], z[1]}, {x0, y[0], z[1]});  // side y = -0.5
    quad({x0, y[1], z[0]}, {x1, y[1], z[0]}, {x1, y[1], z[1]}, {x0, y[1], z[1]});  // side y = 0.5
  }
  quad({0, y[0], z[0]}, {0, y[1], z[0]}, {0, y[1], z[1]}, {0, y[0], z[1]});  // the closed end
  scene.spots.push_back({1, {5, 0, 0.5}, {5, 0, 0.5}, {5, 0, 0.5}, 0.5, "inside the tube"});
  EXPECT_FALSE(picture_spots_in_sight(scene, isometric_picture_view(), 1)[0]);
  EXPECT_FALSE(picture_spots_in_sight(scene, picture_view_toward({-1, 0, 0}), 1)[0]);
  EXPECT_FALSE(picture_spots_in_sight(scene, picture_view_toward({1, 0, 0.3}), 1)[0]);
  const PictureView chosen = choose_picture_view(scene);
  EXPECT_TRUE(picture_spots_in_sight(scene, chosen, 1)[0]);
  EXPECT_GT(chosen.toward.x, std::cos(6 * std::acos(-1.0) / 180));
  // Drawn solid there.
  const PictureFrame frame = picture_frame(scene, {});
  const Image image = decode(render(scene, "tube"));
  EXPECT_TRUE(is_dark(image.at(frame.pixel_x(scene.spots[0].location) + 4, frame.pixel_y(scene.spots[0].location))));
}

TEST(PngPicture, DegenerateScenesGiveValidPictures) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<std::pair<std::string, PictureScene>> scenes;
  scenes.push_back({"empty", PictureScene{}});
  {
    PictureScene s;
    s.vertices = {{0, 0, 0}, {1, 0, 0}};
    s.values = {1, 1};
    s.edges = {{0, 1}};
    s.spots.push_back({1, {0.5, 0, 0}, {0, 0, 0}, {1, 0, 0}, 1, "a segment alone"});
    scenes.push_back({"no-triangles", s});
  }
  {
    PictureScene s = two_squares(3, 3, false);
    scenes.push_back({"all-equal", s});
  }
  {
    PictureScene s = two_squares(1, 2, false);
    s.values = {0, -1, nan, inf, 0, 0, 0, 0};
    scenes.push_back({"no-values", s});
  }
  {
    PictureScene s = two_squares(1, 2, false);
    s.values[0] = nan;
    s.values[5] = -2;
    s.values[6] = inf;
    scenes.push_back({"some-values", s});
  }
  {
    PictureScene s;  // collinear triangles
    s.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
    s.values = {1, 2, 3, 4};
    s.triangles = {{0, 1, 2}, {1, 2, 3}};
    s.spots.push_back({1, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}, 1, "on a line"});
    scenes.push_back({"collinear-3d", s});
    s.dimension = 2;
    for (Point3& p : s.vertices) p.z = 0;
    scenes.push_back({"collinear-2d", s});
  }
  {
    PictureScene s;  // one point
    s.vertices = {{5, 5, 5}, {5, 5, 5}, {5, 5, 5}};
    s.values = {1, 1, 1};
    s.triangles = {{0, 1, 2}};
    s.lone_points = {0};
    s.spots.push_back({1, {5, 5, 5}, {5, 5, 5}, {5, 5, 5}, 1, "here"});
    scenes.push_back({"one-point", s});
  }
  {
    PictureScene s = two_squares(1e-3, 2e-3, false);  // huge coordinates, small part
    for (Point3& p : s.vertices) p = {p.x * 1e-3 + 1e15, p.y * 1e-3 - 1e15, p.z * 1e-3 + 3e14};
    s.spots.push_back({1, s.vertices[0], s.vertices[0], s.vertices[0], 1e-3, "far away"});
    scenes.push_back({"far", s});
  }
  {
    PictureScene s = two_squares(1, 2, false);  // huge extent
    for (Point3& p : s.vertices) p = {p.x * 1e300, p.y * -4e300, p.z * 1e299};
    s.spots.push_back({1, {1e300, 1e300, 1e300}, {}, {}, 1e300, "huge"});
    scenes.push_back({"huge", s});
  }
  {
    PictureScene s = two_squares(1, 2, false);  // broken vertices, indices, spots
    s.vertices[1] = {nan, 0, 0};
    s.vertices[6] = {0, inf, 0};
    s.triangles.push_back({0, 2, 99});
    s.edges.push_back({7, 1000});
    s.lone_points = {55};
    s.values.resize(3);
    s.spots.push_back({1, {nan, 0, 0}, {}, {}, nan, std::string("bad \xff\xfe utf-8 \xe2\x82")});
    s.spots.push_back({2, {1e200, 0, 0}, {}, {}, 1, "off the picture"});
    s.title = "\xc3\x28 invalid";
    scenes.push_back({"broken", s});
  }
  {
    PictureScene s = square_with_hole();  // many spots at one place, long sentences
    for (int k = 1; k <= 12; ++k) {
      s.spots.push_back({k, {5, 3, 0}, {3, 3, 0}, {7, 3, 0}, 0.5, std::string(400, 'w') + " and more"});
    }
    scenes.push_back({"crowded", s});
  }
  {
    PictureScene s = two_squares(1, 2, false);  // a spot of almost no width: the inset's bound
    s.spots.push_back({1, {2, 2, 1}, {2, 2, 1}, {2, 2, 1}, 1e-300, "no width"});
    const std::optional<PictureFrame> inset = picture_inset(s, {});
    EXPECT_TRUE(inset.has_value());
    if (inset) {
      EXPECT_LE(inset->scale, 1e6 * picture_frame(s, {}).scale * (1 + 1e-9));
    }
    scenes.push_back({"no-width", s});
  }
  for (const PngOptions options : {PngOptions{}, PngOptions{64, 64}, PngOptions{1500, 300}, PngOptions{97, 613}}) {
    for (const auto& [name, scene] : scenes) {
      const Image image = decode(render(scene, fmt::format("degenerate-{}-{}x{}", name, options.width, options.height), options));
      EXPECT_EQ(image.width, options.width) << name;
      EXPECT_EQ(image.height, options.height) << name;
    }
  }
  StringOutputStream out;
  EXPECT_THROW(write_png_picture(out, square_with_hole(), {0, 100}), std::invalid_argument);
  EXPECT_THROW(write_png_picture(out, square_with_hole(), {100000, 100}), std::invalid_argument);
}

TEST(PngPicture, AllEqualValuesAreTheMapsMiddle) {
  const PictureScene scene = square_with_hole({2, 2, 2, 2, 2, 2, 2});
  const Image image = decode(render(scene, "equal"));
  const PictureFrame frame = picture_frame(scene, {});
  const Point3 p{1, 5, 0};
  EXPECT_LE(distance(image.at(frame.pixel_x(p), frame.pixel_y(p)), thin_colour(0.5)), 2);
}

TEST(PngPicture, SmallSpotIsEnlargedInAnInset) {
  // 2D: a 10 x 10 square fanned around (7, 7), where a spot 0.01 wide is.
  PictureScene scene = fan_square({7, 7, 0});
  scene.edges = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  scene.spots.push_back({1, {7, 7, 0}, {7, 7, 0}, {7, 7, 0}, 0.01, "a pin hole"});
  const std::optional<PictureFrame> inset = picture_inset(scene, {});
  ASSERT_TRUE(inset.has_value());
  const PictureFrame frame = picture_frame(scene, {});
  // Spot 1 at the inset's centre, 3 or more times closer, and not under the inset.
  const Point3 spot = scene.spots[0].location;
  EXPECT_NEAR(inset->pixel_x(spot), inset->left + inset->width / 2.0, 1e-6);
  EXPECT_NEAR(inset->pixel_y(spot), inset->top + inset->height / 2.0, 1e-6);
  EXPECT_GE(inset->scale, 3 * frame.scale);
  const double x = frame.pixel_x(spot), y = frame.pixel_y(spot);
  EXPECT_FALSE(x > inset->left && x < inset->left + inset->width && y > inset->top && y < inset->top + inset->height);
  const Image image = decode(render(scene, "inset"));
  // The marker in both; beside it in the inset, the thin end's colour (six widths across
  // the inset's half: the point 0.002 away is near the thinnest vertex).
  EXPECT_TRUE(is_dark(image.at(x + 4, y)));
  EXPECT_TRUE(is_dark(image.at(inset->pixel_x(spot) + 4, inset->pixel_y(spot))));
  const Point3 near{7.02, 6.98, 0};
  EXPECT_TRUE(is_reddish(image.at(inset->pixel_x(near), inset->pixel_y(near))));
  // A spot wide in the picture gets no inset.
  scene.spots[0].width = 2;
  EXPECT_FALSE(picture_inset(scene, {}).has_value());
}

TEST(PngPicture, StoppedStreamStopsTheWriter) {
  // The PNG's bytes go through OutputStream::write: a stop flag set ends the writer with
  // OutputStopped, as for every other output.
  std::atomic<bool> stop{true};
  StringOutputStream out;
  out.stop_when(&stop);
  EXPECT_THROW(write_png_picture(out, square_with_hole()), OutputStopped);
  EXPECT_TRUE(out.failed());
}
