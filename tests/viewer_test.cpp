// SPDX-License-Identifier: GPL-3.0-or-later
// The viewer's page (write_html_viewer, picture.h): the scene it embeds decodes back to the
// scene written (base64 of little-endian typed arrays, coordinates centred and scaled), its
// strings cannot end the page's script early, and it is self-contained. The page drawn in a
// browser is tests/viewer/test_browser.py's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "delfs/output_stream.h"
#include "delfs/picture.h"
#include "io/colour_map.h"
#include "viewer_scenes.h"

namespace delfs {
namespace {

std::string page_of(const PictureScene& scene) {
  StringOutputStream out;
  write_html_viewer(out, scene);
  return out.take();
}

constexpr std::string_view kSceneOpen = "<script id=\"delfs-scene\" type=\"application/json\">";

/// The text of the page's scene element.
std::string scene_text(const std::string& page) {
  const std::size_t begin = page.find(kSceneOpen);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t from = begin + kSceneOpen.size();
  const std::size_t end = page.find("</script>", from);
  EXPECT_NE(end, std::string::npos);
  return page.substr(from, end - from);
}

/// RFC 4648 base64, written here again so that the test does not trust the writer's.
std::vector<unsigned char> decode_base64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  EXPECT_EQ(text.size() % 4, 0u);
  std::vector<unsigned char> bytes;
  for (std::size_t i = 0; i + 4 <= text.size(); i += 4) {
    std::uint32_t n = 0;
    int pad = 0;
    for (int k = 0; k < 4; ++k) {
      const char c = text[i + k];
      std::uint32_t d = 0;
      if (c == '=') {
        ++pad;
      } else {
        const std::size_t at = alphabet.find(c);
        EXPECT_NE(at, std::string::npos) << "not base64: " << c;
        d = static_cast<std::uint32_t>(at);
      }
      n = (n << 6) | d;
    }
    bytes.push_back(static_cast<unsigned char>(n >> 16));
    if (pad < 2) bytes.push_back(static_cast<unsigned char>(n >> 8));
    if (pad < 1) bytes.push_back(static_cast<unsigned char>(n));
  }
  return bytes;
}

/// A little-endian array of 4-byte numbers.
template <class T>
std::vector<T> decode_array(const nlohmann::json& scene, const char* key) {
  const std::vector<unsigned char> bytes = decode_base64(scene.at(key).get<std::string>());
  EXPECT_EQ(bytes.size() % 4, 0u) << key;
  std::vector<T> numbers(bytes.size() / 4);
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    std::uint32_t n = 0;
    for (int k = 3; k >= 0; --k) n = (n << 8) | bytes[4 * i + k];
    std::memcpy(&numbers[i], &n, 4);
  }
  return numbers;
}

nlohmann::json decoded_scene(const PictureScene& scene) {
  return nlohmann::json::parse(scene_text(page_of(scene)));
}

/// Checks every array of the page against the scene it was written from.
void expect_same_scene(const PictureScene& scene) {
  const nlohmann::json j = decoded_scene(scene);
  EXPECT_EQ(j.at("format"), "delfs-viewer-scene");
  EXPECT_EQ(j.at("dimension"), scene.dimension);
  EXPECT_EQ(j.at("title").get<std::string>(), scene.title);
  const double scale = j.at("scale");
  const std::array<double, 3> centre = j.at("centre");
  const auto positions = decode_array<float>(j, "positions");
  ASSERT_EQ(positions.size(), 3 * scene.vertices.size());
  // float32 of (p - centre) / scale, |.| <= 1: within 2^-24 of scale.
  for (std::size_t v = 0; v < scene.vertices.size(); ++v) {
    const Point3& p = scene.vertices[v];
    const double back[3] = {positions[3 * v] * scale + centre[0], positions[3 * v + 1] * scale + centre[1],
                            positions[3 * v + 2] * scale + centre[2]};
    EXPECT_NEAR(back[0], p.x, scale * 1e-7) << v;
    EXPECT_NEAR(back[1], p.y, scale * 1e-7) << v;
    EXPECT_NEAR(back[2], p.z, scale * 1e-7) << v;
    EXPECT_LE(std::abs(positions[3 * v]), 1.0f);
  }
  const double value_scale = j.at("value_scale");
  const auto values = decode_array<float>(j, "values");
  ASSERT_EQ(values.size(), scene.vertices.size());
  for (std::size_t v = 0; v < values.size(); ++v) {
    const double x = scene.values[v];
    if (x > 0 && std::isfinite(x)) {
      EXPECT_NEAR(values[v] * value_scale, x, x * 1e-7) << v;
    } else {
      EXPECT_FALSE(values[v] > 0) << v << ": a vertex without a value must not read as one";
    }
  }
  const auto triangles = decode_array<std::uint32_t>(j, "triangles");
  ASSERT_EQ(triangles.size(), 3 * scene.triangles.size());
  for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(triangles[3 * t + k], scene.triangles[t][k]);
  }
  const auto faces = decode_array<std::int32_t>(j, "triangle_faces");
  ASSERT_EQ(faces.size(), scene.triangle_face.size());
  for (std::size_t t = 0; t < faces.size(); ++t) EXPECT_EQ(faces[t], scene.triangle_face[t]);
  const auto edges = decode_array<std::uint32_t>(j, "edges");
  ASSERT_EQ(edges.size(), 2 * scene.edges.size());
  for (std::size_t e = 0; e < scene.edges.size(); ++e) {
    EXPECT_EQ(edges[2 * e], scene.edges[e][0]);
    EXPECT_EQ(edges[2 * e + 1], scene.edges[e][1]);
  }
  const auto lone = decode_array<std::uint32_t>(j, "lone_points");
  EXPECT_EQ(lone, scene.lone_points);
  ASSERT_EQ(j.at("spots").size(), scene.spots.size());
  for (std::size_t s = 0; s < scene.spots.size(); ++s) {
    const nlohmann::json& spot = j.at("spots")[s];
    EXPECT_EQ(spot.at("rank"), scene.spots[s].rank);
    EXPECT_EQ(spot.at("sentence").get<std::string>(), scene.spots[s].sentence);
    EXPECT_EQ(spot.at("width").get<double>(), scene.spots[s].width);
    EXPECT_EQ(spot.at("location")[0].get<double>(), scene.spots[s].location.x);
  }
}

TEST(HtmlViewer, CubeDecodesBack) { expect_same_scene(viewer_test::cube_3d()); }
TEST(HtmlViewer, SquaresDecodeBack) { expect_same_scene(viewer_test::three_squares_2d()); }
TEST(HtmlViewer, OneTriangleWithoutValuesDecodesBack) { expect_same_scene(viewer_test::one_triangle_3d()); }
TEST(HtmlViewer, EmptySceneDecodesBack) { expect_same_scene(viewer_test::empty_scene()); }

// A part 10^9 from the origin keeps its unit-sized detail: the centre goes before float32.
TEST(HtmlViewer, FarCubeKeepsItsDetail) {
  const PictureScene far = viewer_test::cube_3d(1e9);
  expect_same_scene(far);
  const nlohmann::json j = decoded_scene(far);
  EXPECT_EQ(j.at("centre")[0].get<double>(), 1e9 + 0.5);
  EXPECT_LE(j.at("scale").get<double>(), 1.0);
}

// Values over more than float32's range: the smallest still counts as a value, and the
// range is the doubles' one.
TEST(HtmlViewer, ValuesBeyondFloatRangeStayPositive) {
  PictureScene s = viewer_test::one_triangle_3d();
  s.values = {1e-300, 1e300, 1};
  const nlohmann::json j = decoded_scene(s);
  const auto values = decode_array<float>(j, "values");
  for (const float v : values) EXPECT_GT(v, 0.0f);
  EXPECT_EQ(j.at("value_range")[0].get<double>(), 1e-300);
  EXPECT_EQ(j.at("value_range")[1].get<double>(), 1e300);
}

TEST(HtmlViewer, RangeAndColoursAreColourMapsOnes) {
  const nlohmann::json j = decoded_scene(viewer_test::three_squares_2d());
  EXPECT_EQ(j.at("value_range")[0].get<double>(), 0.01);
  EXPECT_EQ(j.at("value_range")[1].get<double>(), 1.0);
  ASSERT_EQ(j.at("colours").size(), kThinColours.size());
  for (std::size_t i = 0; i < kThinColours.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(j.at("colours")[i][k].get<int>(), kThinColours[i][k]);
  }
  // No vertex with a value: no range (the page then says so instead of a colour bar).
  PictureScene none = viewer_test::one_triangle_3d();
  none.values = {0, -1, std::numeric_limits<double>::quiet_NaN()};
  EXPECT_TRUE(decoded_scene(none).at("value_range").is_null());
}

// Strings with quotes, "</script>" and "<!--" stay inside their JSON strings: the page has
// exactly the script elements of the template plus the scene's, and the title element
// holds the title escaped.
TEST(HtmlViewer, StringsCannotEndThePageScript) {
  const PictureScene cube = viewer_test::cube_3d();
  const std::string page = page_of(cube);
  const std::string text = scene_text(page);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(text.find('>'), std::string::npos);
  EXPECT_EQ(page.find("<script>window.broken"), std::string::npos);
  EXPECT_NE(page.find("<title>cube &quot;quoted&quot; &lt;/script&gt;&lt;script&gt;window.broken=1"
                      "&lt;/script&gt; &amp; &lt;!-- 'x'</title>"),
            std::string::npos);
  std::size_t opened = 0, closed = 0;
  for (std::size_t at = page.find("<script"); at != std::string::npos; at = page.find("<script", at + 1)) ++opened;
  for (std::size_t at = page.find("</script>"); at != std::string::npos; at = page.find("</script>", at + 1)) ++closed;
  EXPECT_EQ(opened, closed);
  EXPECT_EQ(opened, 5u);  // error reporting, three.js, OrbitControls, the scene, viewer.js
}

// One file that needs no network: three.js inside with its licence, nothing loaded from
// elsewhere.
TEST(HtmlViewer, PageIsSelfContained) {
  const std::string page = page_of(viewer_test::cube_3d());
  EXPECT_NE(page.find("REVISION=\"111\""), std::string::npos);
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
  EXPECT_NE(page.find("Permission is hereby granted, free of charge"), std::string::npos);
  EXPECT_EQ(page.find("<!--delfs:"), std::string::npos);
  EXPECT_EQ(page.find("@DELFS_"), std::string::npos);
  for (const char* load : {"src=\"http", "href=\"http", "src='http", "@import", "<link"}) {
    EXPECT_EQ(page.find(load), std::string::npos) << load;
  }
}

// Indices out of range are dropped whole (with their face), not drawn as garbage.
TEST(HtmlViewer, DropsTrianglesWithIndicesOutOfRange) {
  PictureScene s = viewer_test::cube_3d();
  s.triangles.push_back({0, 1, 99});
  s.triangle_face.push_back(42);
  s.edges.push_back({3, 100});
  const nlohmann::json j = decoded_scene(s);
  EXPECT_EQ(decode_array<std::uint32_t>(j, "triangles").size(), 3 * 12u);
  const auto faces = decode_array<std::int32_t>(j, "triangle_faces");
  ASSERT_EQ(faces.size(), 12u);
  EXPECT_EQ(faces.back(), 6);
  EXPECT_EQ(decode_array<std::uint32_t>(j, "edges").size(), 2 * 12u);
}

}  // namespace
}  // namespace delfs

namespace delfs {
namespace {

// A file name that is not UTF-8 still gives a page (U+FFFD in its place), not an exception.
TEST(HtmlViewer, TitleThatIsNotUtf8IsReplaced) {
  PictureScene s = viewer_test::one_triangle_3d();
  s.title = "part\xff.off";
  const std::string page = page_of(s);
  EXPECT_NE(page.find("<title>part\xef\xbf\xbd.off</title>"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(scene_text(page)).at("title").get<std::string>(), "part\xef\xbf\xbd.off");
}

}  // namespace
}  // namespace delfs
