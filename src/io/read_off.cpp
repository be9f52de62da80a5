// SPDX-License-Identifier: GPL-3.0-or-later
// The OFF format (Geomview): a header keyword, "nv nf ne", nv vertices, nf faces
// "n i1 ... in", vertices numbered from 0. The COFF/NOFF/CNOFF variants add colours or
// normals after each vertex's coordinates, and faces may carry a colour after their
// corners; those fields are read past. Each face becomes one input face with one polygon.
// Unless Read3Options::strict, exact duplicate vertices are merged into their first copy
// with a warning, as TetGen does for the OFF files it reads.
#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <string>

#include "delfs/io.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

using io_detail::TextScanner;

bool is_off_keyword(std::string_view field) {
  constexpr std::array<std::string_view, 4> kKeywords = {"off", "coff", "noff", "cnoff"};
  const std::string lower = io_detail::to_lower(field);
  for (std::string_view keyword : kKeywords) {
    if (lower == keyword) return true;
  }
  return false;
}

}  // namespace

Result<Plc3> parse_off(std::string_view text, const std::string& source,
                       const Read3Options& options) {
  return io_detail::catch_read_failure([&]() -> Result<Plc3> {
    TextScanner in(text, source, options.limits);
    Plc3 plc;
    plc.source = source;
    plc.first_id = 0;
    if (!in.next()) io_detail::fail_empty(in);
    if (!is_off_keyword(in.field(0))) {
      in.fail_here(PlcError::kUnsupportedFormat,
                   fmt::format("the file begins with {}, not with OFF, COFF, NOFF or CNOFF",
                               io_detail::quote_field(in.field(0))));
    }
    // The counts may follow the keyword on its line or stand on the next record.
    std::size_t first = 1;
    if (in.size() == 1) {
      in.next_section("vertex and face counts");
      first = 0;
    } else if (io_detail::to_lower(in.field(1)) == "binary") {
      in.fail_here(PlcError::kUnsupportedFormat, "binary OFF files are not supported");
    }
    const std::size_t header_line = in.line();
    const std::size_t vertices = in.record_count(first, "vertices");
    const std::size_t faces = in.record_count(first + 1, "faces");
    in.integer_or(first + 2, 0, [] { return std::string("the number of edges"); });

    plc.points.reserve(vertices);
    plc.point_lines.reserve(vertices);
    for (std::size_t i = 0; i < vertices; ++i) {
      in.next_of(i, vertices, "vertices", header_line);
      if (in.size() < 3) {
        in.fail_here(PlcError::kSyntax,
                     fmt::format("vertex {} has {}, expected 3", i,
                                 io_detail::counted(in.size(), "coordinate")),
                     {static_cast<std::int64_t>(i)});
      }
      const double x = in.real(0, [&] { return fmt::format("the x coordinate of vertex {}", i); });
      const double y = in.real(1, [&] { return fmt::format("the y coordinate of vertex {}", i); });
      const double z = in.real(2, [&] { return fmt::format("the z coordinate of vertex {}", i); });
      plc.points.push_back({x, y, z});
      plc.point_lines.push_back(in.line());
    }

    plc.faces.reserve(faces);
    for (std::size_t f = 0; f < faces; ++f) {
      in.next_of(f, faces, "faces", header_line);
      Face3 face;
      face.line = in.line();
      face.polygons.push_back(io_detail::read_corner_list(
          in, 0, 3, plc.points.size(), 0, [&] { return fmt::format("face {}", f); },
          static_cast<std::int64_t>(f), "vertex", "vertices"));
      plc.faces.push_back(std::move(face));
    }
    in.expect_end("faces");
    // As in the TetGen reader: an exact duplicate vertex is merged into its first copy.
    if (!options.strict) io_detail::merge_duplicate_points(plc, source);
    build_topology(plc);
    return plc;
  });
}

Result<Plc3> read_off(const std::string& path, const Read3Options& options) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_off(*text, path, options);
}

}  // namespace delfs
