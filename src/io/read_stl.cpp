// SPDX-License-Identifier: GPL-3.0-or-later
// STL, ASCII and binary. STL lists each triangle with its own three coordinates, so the
// reader welds equal (or, with a tolerance, nearby) vertices into shared input points;
// without welding no two triangles would share a segment.
#include <fmt/format.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/predicates.h"
#include "delfs/io.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

using io_detail::TextScanner;

constexpr std::size_t kBinaryHeader = 84;    // 80-byte comment and a 32-bit triangle count
constexpr std::size_t kBinaryTriangle = 50;  // normal, 3 corners (12 floats), 16-bit attribute

struct Key3 {
  std::array<std::uint64_t, 3> v;
  bool operator==(const Key3&) const = default;
};
struct Key3Hash {
  std::size_t operator()(const Key3& key) const noexcept {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (std::uint64_t x : key.v) {
      h ^= x + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

// Turns STL's per-triangle corners into shared points. Exactly equal coordinates are
// always one point (-0 and +0 are equal). With a positive tolerance, a corner within the
// tolerance of an existing point becomes that point; when several are that close the
// earliest wins, so the result does not depend on hash order. Only points that started
// a new input point are candidates, so a chain of close corners does not drift.
class Welder {
 public:
  Welder(Plc3& plc, double tolerance)
      : plc_(plc), tolerance_(std::isfinite(tolerance) && tolerance > 0 ? tolerance : 0) {
    // Cells twice the tolerance wide: two points within the tolerance then lie in the
    // same or adjacent cells even after the division rounds.
    cell_ = 2 * tolerance_;
    if (!std::isfinite(cell_)) cell_ = std::numeric_limits<double>::max();
  }

  PointId add(const Point3& p, std::size_t line) {
    const Key3 exact{{bits(p.x), bits(p.y), bits(p.z)}};
    if (auto it = exact_.find(exact); it != exact_.end()) return it->second;

    const bool use_grid =
        tolerance_ > 0 && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    const Key3 cell = use_grid ? cell_of(p) : Key3{};
    if (use_grid) {
      if (auto near = nearest_earliest(p, cell)) {
        exact_.emplace(exact, *near);
        return *near;
      }
    }
    const PointId id{static_cast<std::uint32_t>(plc_.points.size())};
    plc_.points.push_back(p);
    plc_.point_lines.push_back(line);
    exact_.emplace(exact, id);
    if (use_grid) grid_[cell].push_back(id);
    return id;
  }

 private:
  static std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x == 0 ? 0.0 : x); }

  std::int64_t cell_coordinate(double x) const {
    // Far outside the int64 range, cells merge at the ends; the exact distance test
    // below still decides every weld, so this only costs speed on absurd input.
    constexpr double kLimit = 4.0e18;
    const double c = std::floor(x / cell_);
    if (!(c > -kLimit)) return static_cast<std::int64_t>(-kLimit);
    if (!(c < kLimit)) return static_cast<std::int64_t>(kLimit);
    return static_cast<std::int64_t>(c);
  }

  Key3 cell_of(const Point3& p) const {
    return Key3{{static_cast<std::uint64_t>(cell_coordinate(p.x)),
                 static_cast<std::uint64_t>(cell_coordinate(p.y)),
                 static_cast<std::uint64_t>(cell_coordinate(p.z))}};
  }

  std::optional<PointId> nearest_earliest(const Point3& p, const Key3& cell) const {
    std::optional<PointId> best;
    const CPoint3 q = to_cgal(p);
    const CPoint3 origin(0, 0, 0);
    const CPoint3 reach(tolerance_, 0, 0);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const Key3 neighbour{{cell.v[0] + static_cast<std::uint64_t>(dx),
                                cell.v[1] + static_cast<std::uint64_t>(dy),
                                cell.v[2] + static_cast<std::uint64_t>(dz)}};
          const auto it = grid_.find(neighbour);
          if (it == grid_.end()) continue;
          for (PointId id : it->second) {
            if (best && *best < id) continue;
            // |q - p| <= tolerance, decided exactly.
            const CPoint3 candidate = to_cgal(plc_.points[id.value]);
            if (compare_length_to_scaled(q, candidate, 1.0, origin, reach) != CGAL::POSITIVE) {
              best = id;
            }
          }
        }
      }
    }
    return best;
  }

  Plc3& plc_;
  double tolerance_ = 0;
  double cell_ = 0;
  std::unordered_map<Key3, PointId, Key3Hash> exact_;
  std::unordered_map<Key3, std::vector<PointId>, Key3Hash> grid_;
};

// Adds triangle `t` with corners welded; a triangle left with fewer than three distinct
// corners has no area, and no later step could recover which corner was meant.
void add_triangle(Plc3& plc, const std::array<PointId, 3>& corners, std::size_t t, std::size_t line,
                  const std::string& source) {
  const std::size_t distinct =
      1 + (corners[1] != corners[0]) + (corners[2] != corners[0] && corners[2] != corners[1]);
  if (distinct < 3) {
    Error error;
    error.kind = PlcError::kFaceZeroArea;
    error.file = source;
    error.line = line;
    error.ids = {static_cast<std::int64_t>(t)};
    error.message = fmt::format("triangle {} has only {} distinct {} after welding.", t, distinct,
                                distinct == 1 ? "corner" : "corners");
    throw io_detail::ReadFailure{std::move(error)};
  }
  Face3 face;
  face.line = line;
  Polygon3 polygon;
  polygon.corners.assign(corners.begin(), corners.end());
  polygon.line = line;
  face.polygons.push_back(std::move(polygon));
  plc.faces.push_back(std::move(face));
}

Error make_error(PlcError kind, const std::string& source, std::string message) {
  Error error;
  error.kind = kind;
  error.file = source;
  error.message = std::move(message);
  // One sentence, as for the text readers (TextScanner::fail).
  if (!error.message.empty() && error.message.back() != '.') error.message += '.';
  return error;
}

std::uint32_t little_endian_32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

float little_endian_float(const char* p) { return std::bit_cast<float>(little_endian_32(p)); }

Result<Plc3> parse_binary(std::string_view bytes, const std::string& source,
                          const Read3Options& options, std::size_t triangles) {
  if (triangles == 0) {
    return make_error(PlcError::kEmptyFile, source, "the binary STL file holds no triangles");
  }
  if (triangles > options.limits.max_records) {
    return make_error(PlcError::kBadCount, source,
                      fmt::format("the binary STL file holds {} triangles, more than the "
                                  "limit of {}",
                                  triangles, options.limits.max_records));
  }
  return io_detail::catch_read_failure([&]() -> Result<Plc3> {
    Plc3 plc;
    plc.source = source;
    plc.first_id = 0;
    plc.faces.reserve(triangles);
    Welder welder(plc, options.stl_weld_tolerance);
    for (std::size_t t = 0; t < triangles; ++t) {
      // Skip the normal: it is derived data, and often wrong or zero.
      const char* record = bytes.data() + kBinaryHeader + t * kBinaryTriangle + 12;
      std::array<PointId, 3> corners;
      for (std::size_t k = 0; k < 3; ++k) {
        const char* v = record + 12 * k;
        const Point3 p{little_endian_float(v), little_endian_float(v + 4),
                       little_endian_float(v + 8)};
        corners[k] = welder.add(p, 0);
      }
      add_triangle(plc, corners, t, 0, source);
    }
    build_topology(plc);
    return plc;
  });
}

// Walks the fields of the scanner's records as one stream of tokens, since ASCII STL
// keywords and numbers are not tied to lines.
class Tokens {
 public:
  explicit Tokens(TextScanner& in) : in_(in) {}

  bool next() {
    if (++index_ < in_.size()) return true;
    if (!in_.next()) return false;
    index_ = 0;
    return true;
  }
  // Move past the rest of the current line (the solid's name).
  void skip_line() { index_ = in_.size(); }
  std::string_view token() const { return in_.field(index_); }
  std::size_t line() const { return in_.line(); }
  bool is(std::string_view keyword) const { return io_detail::to_lower(token()) == keyword; }

  void expect(std::string_view keyword, std::size_t t) {
    if (!next()) {
      in_.fail(PlcError::kTruncated, in_.lines_read(),
               fmt::format("file ends inside triangle {}, before '{}'", t, keyword), {count(t)});
    }
    if (!is(keyword)) {
      in_.fail_here(PlcError::kSyntax,
                    fmt::format("expected '{}' in triangle {}, found {}", keyword, t,
                                io_detail::quote_field(token())),
                    {count(t)});
    }
  }

  template <class What>
  double number(std::size_t t, const What& what) {
    if (!next()) {
      in_.fail(PlcError::kTruncated, in_.lines_read(),
               fmt::format("file ends inside triangle {}, before {}", t, what()), {count(t)});
    }
    return in_.real(index_, what);
  }

 private:
  static std::int64_t count(std::size_t t) { return static_cast<std::int64_t>(t); }

  TextScanner& in_;
  std::size_t index_ = 0;
};

Result<Plc3> parse_ascii(std::string_view text, const std::string& source,
                         const Read3Options& options) {
  return io_detail::catch_read_failure([&]() -> Result<Plc3> {
    TextScanner in(text, source, options.limits);
    Tokens tokens(in);
    Plc3 plc;
    plc.source = source;
    plc.first_id = 0;
    Welder welder(plc, options.stl_weld_tolerance);
    if (!in.next()) io_detail::fail_empty(in);
    if (!tokens.is("solid")) {
      in.fail_here(PlcError::kSyntax,
                   fmt::format("expected 'solid' at the start of an ASCII STL file, found {}",
                               io_detail::quote_field(tokens.token())));
    }
    tokens.skip_line();
    const char* kAxes[] = {"x", "y", "z"};
    std::size_t t = 0;
    while (true) {
      if (!tokens.next()) {
        in.fail(PlcError::kTruncated, in.lines_read(), "file ends before 'endsolid'");
      }
      if (tokens.is("endsolid")) {
        tokens.skip_line();
        if (!tokens.next()) break;
        // Some writers concatenate several solids in one file.
        if (tokens.is("solid")) {
          tokens.skip_line();
          continue;
        }
        in.fail_here(PlcError::kTrailingData,
                     fmt::format("found {} after 'endsolid', which should end the file",
                                 io_detail::quote_field(tokens.token())));
      }
      if (!tokens.is("facet")) {
        in.fail_here(PlcError::kSyntax, fmt::format("expected 'facet' or 'endsolid', found {}",
                                                    io_detail::quote_field(tokens.token())));
      }
      if (t >= options.limits.max_records) {
        in.fail_here(PlcError::kBadCount,
                     fmt::format("the file holds more than {} triangles, the limit",
                                 options.limits.max_records));
      }
      const std::size_t facet_line = tokens.line();
      tokens.expect("normal", t);
      for (int k = 0; k < 3; ++k) {
        tokens.number(t, [&] {
          return fmt::format("the {} component of the normal of triangle {}", kAxes[k], t);
        });
      }
      tokens.expect("outer", t);
      tokens.expect("loop", t);
      std::array<PointId, 3> corners;
      std::size_t listed = 0;
      while (true) {
        if (!tokens.next()) {
          in.fail(PlcError::kTruncated, in.lines_read(),
                  fmt::format("file ends inside triangle {}, before 'endloop'", t),
                  {static_cast<std::int64_t>(t)});
        }
        if (!tokens.is("vertex")) break;
        if (listed == 3) {
          in.fail_here(PlcError::kSyntax, fmt::format("triangle {} has more than 3 vertices", t),
                       {static_cast<std::int64_t>(t)});
        }
        const std::size_t vertex_line = tokens.line();
        double xyz[3];
        for (int k = 0; k < 3; ++k) {
          xyz[k] = tokens.number(t, [&] {
            return fmt::format("the {} coordinate of vertex {} of triangle {}", kAxes[k],
                               listed + 1, t);
          });
        }
        corners[listed++] = welder.add({xyz[0], xyz[1], xyz[2]}, vertex_line);
      }
      if (!tokens.is("endloop")) {
        in.fail_here(PlcError::kSyntax,
                     fmt::format("expected 'vertex' or 'endloop' in triangle {}, found {}", t,
                                 io_detail::quote_field(tokens.token())),
                     {static_cast<std::int64_t>(t)});
      }
      if (listed < 3) {
        in.fail_here(PlcError::kSyntax,
                     fmt::format("triangle {} has {}, expected 3", t,
                                 io_detail::counted(listed, "vertex", "vertices")),
                     {static_cast<std::int64_t>(t)});
      }
      tokens.expect("endfacet", t);
      add_triangle(plc, corners, t, facet_line, source);
      ++t;
    }
    if (plc.faces.empty()) {
      in.fail(PlcError::kEmptyFile, 0, "the ASCII STL file holds no triangles");
    }
    build_topology(plc);
    return plc;
  });
}

bool starts_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() &&
         (bytes[i] == ' ' || bytes[i] == '\t' || bytes[i] == '\r' || bytes[i] == '\n')) {
    ++i;
  }
  return io_detail::to_lower(bytes.substr(i, 5)) == "solid";
}

}  // namespace

Result<Plc3> parse_stl(std::string_view bytes, const std::string& source,
                       const Read3Options& options) {
  // Binary files often begin with "solid" too, so the size decides: a binary file is
  // exactly its header plus 50 bytes per triangle of the count it declares.
  std::uint64_t declared = 0;
  std::uint64_t binary_size = 0;
  if (bytes.size() >= kBinaryHeader) {
    declared = little_endian_32(bytes.data() + 80);
    binary_size = kBinaryHeader + kBinaryTriangle * declared;
    if (binary_size == bytes.size()) {
      return parse_binary(bytes, source, options, static_cast<std::size_t>(declared));
    }
  }
  if (bytes.empty()) return make_error(PlcError::kEmptyFile, source, "the file is empty");
  // Text has no NUL bytes; a binary file almost always does (small counts, zero floats).
  const bool looks_binary = bytes.find('\0') != std::string_view::npos;
  if (!looks_binary && starts_with_solid(bytes)) return parse_ascii(bytes, source, options);
  if (looks_binary && bytes.size() >= kBinaryHeader) {
    return make_error(
        bytes.size() < binary_size ? PlcError::kTruncated : PlcError::kTrailingData, source,
        fmt::format("the binary STL header declares {} triangles, which take {} bytes, but "
                    "the file has {} bytes",
                    declared, binary_size, bytes.size()));
  }
  return make_error(PlcError::kUnsupportedFormat, source,
                    "the file is neither ASCII STL (beginning with 'solid') nor binary STL "
                    "(84 bytes plus 50 per triangle)");
}

Result<Plc3> read_stl(const std::string& path, const Read3Options& options) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_stl(*text, path, options);
}

}  // namespace delfs
