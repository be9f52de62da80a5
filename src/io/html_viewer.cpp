// SPDX-License-Identifier: GPL-3.0-or-later
// NAME.html (picture.h, write_html_viewer): the viewer's page (src/io/viewer/, three.js,
// put together at build time: viewer_page.h) with the scene filled in.
//
// The scene is one JSON object in <script id="delfs-scene" type="application/json">:
//   format "delfs-viewer-scene", version 1, title, value_name, dimension,
//   centre [x, y, z], scale       positions are float32 of (p - centre) / scale
//   value_scale                   values are float32 of value / value_scale
//   value_range [lo, hi] | null   over the vertices with a positive finite value
//   colours                       colour_map.h's kThinColours, thin first
//   no_value_colour               for a vertex without a positive finite value
//   counts {vertices, triangles, edges, lone_points}
//   spots [{rank, location, extent_lo, extent_hi, width, sentence}]  (model units)
//   positions, values, triangles, triangle_faces, edges, lone_points: base64 of
//     little-endian Float32Array (3 per vertex), Float32Array (1 per vertex),
//     Uint32Array (3 per triangle), Int32Array (1 per triangle, 3D; empty in 2D),
//     Uint32Array (2 per edge), Uint32Array (1 per lone point).
// A closed surface has about half as many vertices as triangles: some 24 bytes per
// triangle, 32 once in base64.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/assert.h"
#include "delfs/picture.h"
#include "io/colour_map.h"
#include "io/viewer_page.h"

namespace delfs {
namespace {

/// The grey of a vertex without an estimate: darker than the map's middle (221, 221, 221),
/// so that "no value" is not read as "middling".
constexpr Rgb kNoValueColour = {128, 128, 128};

/// Writes `bytes` as base64 (RFC 4648, with padding), in pieces.
void write_base64(OutputStream& out, const unsigned char* bytes, std::size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  constexpr std::size_t kPiece = 3 * 16384;
  text.reserve(kPiece / 3 * 4);
  for (std::size_t begin = 0; begin < size; begin += kPiece) {
    const std::size_t end = std::min(size, begin + kPiece);
    text.clear();
    std::size_t i = begin;
    for (; i + 3 <= end; i += 3) {
      const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
      text += kAlphabet[(n >> 18) & 63];
      text += kAlphabet[(n >> 12) & 63];
      text += kAlphabet[(n >> 6) & 63];
      text += kAlphabet[n & 63];
    }
    if (i < end) {  // the last one or two bytes (only in the last piece: kPiece is 3 k)
      const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) | (i + 1 < end ? std::uint32_t{bytes[i + 1]} << 8 : 0);
      text += kAlphabet[(n >> 18) & 63];
      text += kAlphabet[(n >> 12) & 63];
      text += i + 1 < end ? kAlphabet[(n >> 6) & 63] : '=';
      text += '=';
    }
    out.write(text);
  }
}

/// Numbers as little-endian bytes, as typed arrays read them on every browser's machine.
template <class T>
std::vector<unsigned char> little_endian(const std::vector<T>& numbers) {
  static_assert(sizeof(T) == 4);
  std::vector<unsigned char> bytes(numbers.size() * 4);
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    const auto n = std::bit_cast<std::uint32_t>(numbers[i]);
    for (int k = 0; k < 4; ++k) bytes[4 * i + k] = static_cast<unsigned char>(n >> (8 * k));
  }
  return bytes;
}

/// `"key":"BASE64"` for an array of 4-byte numbers.
template <class T>
void write_array(OutputStream& out, std::string_view key, const std::vector<T>& numbers) {
  out.write(",\"");
  out.write(key);
  out.write("\":\"");
  const std::vector<unsigned char> bytes = little_endian(numbers);
  write_base64(out, bytes.data(), bytes.size());
  out.write("\"");
}

/// JSON text that is safe inside <script>: every '<', '>' and '&' (they can only be in
/// strings) written as a \u escape, so no "</script>" or "<!--" can end the element.
std::string script_safe(const std::string& json) {
  std::string safe;
  safe.reserve(json.size());
  for (const char c : json) {
    if (c == '<') safe += "\\u003c";
    else if (c == '>') safe += "\\u003e";
    else if (c == '&') safe += "\\u0026";
    else safe += c;
  }
  return safe;
}

/// Text for HTML (the <title>).
std::string html_escaped(std::string_view text) {
  std::string safe;
  for (const char c : text) {
    if (c == '<') safe += "&lt;";
    else if (c == '>') safe += "&gt;";
    else if (c == '&') safe += "&amp;";
    else if (c == '"') safe += "&quot;";
    else safe += c;
  }
  return safe;
}

/// A power of two at least |x| (1 for 0 or a value that is not finite), so that dividing
/// by it loses no bits.
double power_of_two_above(double x) {
  if (!(std::isfinite(x) && x > 0)) return 1;
  const double p = std::ldexp(1.0, std::ilogb(x));
  return p >= x ? p : 2 * p;
}

nlohmann::json point_json(const Point3& p) { return nlohmann::json::array({p.x, p.y, p.z}); }

}  // namespace

void write_html_viewer(OutputStream& out, const PictureScene& scene) {
  const std::size_t n = scene.vertices.size();

  // The box of the finite vertices: its centre is taken off before the coordinates become
  // float32 (a part placed far from the origin keeps its detail), and they are divided by a
  // power of two above its half-size (a part of any size is drawn in numbers near 1).
  Point3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
  Point3 hi{-lo.x, -lo.y, -lo.z};
  for (const Point3& p : scene.vertices) {
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) continue;
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  Point3 centre{0, 0, 0};
  double half = 0;
  if (lo.x <= hi.x) {
    // Halves first: hi + lo may overflow where hi / 2 + lo / 2 does not.
    centre = {hi.x / 2 + lo.x / 2, hi.y / 2 + lo.y / 2, hi.z / 2 + lo.z / 2};
    half = std::max({hi.x / 2 - lo.x / 2, hi.y / 2 - lo.y / 2, hi.z / 2 - lo.z / 2});
  }
  const double scale = power_of_two_above(half);

  // The value range over the vertices that have a value; the values as float32 of
  // value / value_scale. One too small for a float32 after that (a range wider than 1e38)
  // becomes the smallest float32 rather than 0, so it still counts as a value.
  double value_lo = std::numeric_limits<double>::infinity();
  double value_hi = 0;
  for (std::size_t v = 0; v < n && v < scene.values.size(); ++v) {
    const double x = scene.values[v];
    if (x > 0 && std::isfinite(x)) {
      value_lo = std::min(value_lo, x);
      value_hi = std::max(value_hi, x);
    }
  }
  const bool has_values = value_hi > 0;
  const double value_scale = has_values ? power_of_two_above(value_hi) : 1;

  std::vector<float> positions(3 * n);
  std::vector<float> values(n, std::numeric_limits<float>::quiet_NaN());
  for (std::size_t v = 0; v < n; ++v) {
    const Point3& p = scene.vertices[v];
    positions[3 * v] = static_cast<float>((p.x - centre.x) / scale);
    positions[3 * v + 1] = static_cast<float>((p.y - centre.y) / scale);
    positions[3 * v + 2] = static_cast<float>((p.z - centre.z) / scale);
    if (v < scene.values.size()) {
      const double x = scene.values[v];
      if (x > 0 && std::isfinite(x)) {
        values[v] = std::max(static_cast<float>(x / value_scale), std::numeric_limits<float>::denorm_min());
      } else {
        values[v] = std::isnan(x) ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(std::min(x, 0.0));
      }
    }
  }

  // Indices out of range would make the page draw garbage: the scene's builder must not
  // make them, and the page is not the place to find out; they are dropped whole here.
  const auto in_range = [n](std::uint32_t i) { return i < n; };
  std::vector<std::uint32_t> triangles;
  std::vector<std::int32_t> faces;
  triangles.reserve(3 * scene.triangles.size());
  for (std::size_t t = 0; t < scene.triangles.size(); ++t) {
    const auto& tri = scene.triangles[t];
    if (!std::all_of(tri.begin(), tri.end(), in_range)) continue;
    triangles.insert(triangles.end(), tri.begin(), tri.end());
    if (scene.dimension == 3) {
      const std::int64_t face = t < scene.triangle_face.size() ? scene.triangle_face[t] : -1;
      const bool fits = face >= std::numeric_limits<std::int32_t>::min() && face <= std::numeric_limits<std::int32_t>::max();
      faces.push_back(fits ? static_cast<std::int32_t>(face) : -1);
    }
  }
  std::vector<std::uint32_t> edges;
  edges.reserve(2 * scene.edges.size());
  for (const auto& e : scene.edges) {
    if (in_range(e[0]) && in_range(e[1])) edges.insert(edges.end(), e.begin(), e.end());
  }
  std::vector<std::uint32_t> lone_points;
  std::copy_if(scene.lone_points.begin(), scene.lone_points.end(), std::back_inserter(lone_points), in_range);

  nlohmann::json meta;
  meta["format"] = "delfs-viewer-scene";
  meta["version"] = 1;
  meta["title"] = scene.title;
  meta["value_name"] = scene.value_name.empty() ? std::string("estimated lfs") : scene.value_name;
  meta["dimension"] = scene.dimension == 2 ? 2 : 3;
  meta["centre"] = point_json(centre);
  meta["scale"] = scale;
  meta["value_scale"] = value_scale;
  meta["value_range"] = has_values ? nlohmann::json::array({value_lo, value_hi}) : nlohmann::json();
  nlohmann::json colours = nlohmann::json::array();
  for (const Rgb& c : kThinColours) colours.push_back({c[0], c[1], c[2]});
  meta["colours"] = colours;
  meta["no_value_colour"] = {kNoValueColour[0], kNoValueColour[1], kNoValueColour[2]};
  meta["counts"] = {{"vertices", n},
                    {"triangles", triangles.size() / 3},
                    {"edges", edges.size() / 2},
                    {"lone_points", lone_points.size()}};
  nlohmann::json spots = nlohmann::json::array();
  for (const PictureSpot& s : scene.spots) {
    spots.push_back({{"rank", s.rank},
                     {"location", point_json(s.location)},
                     {"extent_lo", point_json(s.extent_lo)},
                     {"extent_hi", point_json(s.extent_hi)},
                     {"width", s.width},
                     {"sentence", s.sentence}});
  }
  meta["spots"] = spots;
  // Invalid UTF-8 in a file name or sentence becomes U+FFFD instead of an exception.
  std::string meta_text = meta.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  meta_text.pop_back();  // the closing '}': the arrays follow

  const std::string& page = viewer_page();
  constexpr std::string_view kTitleMark = "<!--delfs:title-->";
  constexpr std::string_view kSceneMark = "<!--delfs:scene-->";
  const std::size_t title_at = page.find(kTitleMark);
  const std::size_t scene_at = page.find(kSceneMark);
  // The template has both marks, the title's first (cmake/embed_viewer.cmake builds it).
  DELFS_ASSERT(title_at != std::string::npos && scene_at != std::string::npos && title_at < scene_at);
  const std::string_view text(page);
  out.write(text.substr(0, title_at));
  // The title as the JSON has it (invalid UTF-8 replaced), escaped for HTML.
  const std::string title = nlohmann::json::parse(
      nlohmann::json(scene.title).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)).get<std::string>();
  out.write(html_escaped(title));
  out.write(text.substr(title_at + kTitleMark.size(), scene_at - title_at - kTitleMark.size()));
  out.write("<script id=\"delfs-scene\" type=\"application/json\">");
  out.write(script_safe(meta_text));
  write_array(out, "positions", positions);
  write_array(out, "values", values);
  write_array(out, "triangles", triangles);
  write_array(out, "triangle_faces", faces);
  write_array(out, "edges", edges);
  write_array(out, "lone_points", lone_points);
  out.write("}</script>");
  out.write(text.substr(scene_at + kSceneMark.size()));
}

}  // namespace delfs
