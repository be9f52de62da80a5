// SPDX-License-Identifier: GPL-3.0-or-later
// TetGen's .poly, .smesh and .node formats (TetGen manual, section 5.2).
// As in TetGen's own reader: nodes are numbered by position from the first node's
// number (0 or 1), later node numbers are not read (L.smesh repeats them); node
// attributes and markers are skipped (a PLC has no use for them); a missing facet marker
// is 0; fields after a record's last used field are ignored; the volume-hole and region
// parts may be absent. Nothing may follow the last part.
#include <fmt/format.h>

#include <cstdint>
#include <string>

#include "delfs/io.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

using io_detail::TextScanner;

// The node header is the current record; reads it and the nodes after it into `plc`.
void read_nodes(TextScanner& in, Plc3& plc) {
  const std::size_t header_line = in.line();
  // The dimension first: a 2D file's counts mean something else.
  const std::int64_t dimension = in.integer_or(1, 3, [] { return std::string("the dimension"); });
  if (dimension != 3) {
    in.fail_here(
        PlcError::kBadDimension,
        fmt::format("the node header gives dimension {}, but a TetGen file is 3D", dimension));
  }
  const std::size_t count = in.record_count(0, "points");
  if (in.size() > 2) in.item_count(2, "point attributes");
  in.flag_or_zero(3, "the point boundary marker flag");

  plc.points.reserve(count);
  plc.point_lines.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    in.next_of(i, count, "points", header_line);
    if (i == 0) {
      const std::int64_t first =
          in.integer(0, [] { return std::string("the number of the first point"); });
      if (first != 0 && first != 1) {
        in.fail_here(PlcError::kSyntax,
                     fmt::format("the first point is numbered {}, but point numbers must "
                                 "start at 0 or 1",
                                 first),
                     {first});
      }
      plc.first_id = static_cast<int>(first);
    }
    const std::int64_t id = static_cast<std::int64_t>(i) + plc.first_id;
    if (in.size() < 4) {
      in.fail_here(PlcError::kSyntax,
                   fmt::format("point {} has {}, expected 3", id,
                               io_detail::counted(in.size() - 1, "coordinate")),
                   {id});
    }
    const double x = in.real(1, [&] { return fmt::format("the x coordinate of point {}", id); });
    const double y = in.real(2, [&] { return fmt::format("the y coordinate of point {}", id); });
    const double z = in.real(3, [&] { return fmt::format("the z coordinate of point {}", id); });
    plc.points.push_back({x, y, z});
    plc.point_lines.push_back(in.line());
  }
}

// Part 1, or the .node beside the file when part 1 declares no points.
void read_part1(TextScanner& in, Plc3& plc, std::string_view node_text,
                const std::string& node_source) {
  read_nodes(in, plc);
  if (!plc.points.empty() || (node_text.empty() && node_source.empty())) return;
  TextScanner nodes(node_text, node_source, in.limits());
  if (!nodes.next()) io_detail::fail_empty(nodes);
  read_nodes(nodes, plc);
  nodes.expect_end("points");
}

// A record "id x y z ..." naming a location (hole or region).
Point3 read_location(const TextScanner& in, const std::string& name, std::int64_t id) {
  if (in.size() < 4) {
    in.fail_here(
        PlcError::kSyntax,
        fmt::format("{} has {}, expected 3", name, io_detail::counted(in.size() - 1, "coordinate")),
        {id});
  }
  in.integer(0, [&] { return "the number of " + name; });
  const double x = in.real(1, [&] { return "the x coordinate of " + name; });
  const double y = in.real(2, [&] { return "the y coordinate of " + name; });
  const double z = in.real(3, [&] { return "the z coordinate of " + name; });
  return {x, y, z};
}

// Part 2 of a .poly: facets made of polygons and hole points.
void read_poly_facets(TextScanner& in, Plc3& plc) {
  in.next_section("facet section");
  const std::size_t header_line = in.line();
  const std::size_t count = in.record_count(0, "facets");
  const bool markers = in.flag_or_zero(1, "the facet boundary marker flag");
  plc.faces.reserve(count);
  for (std::size_t f = 0; f < count; ++f) {
    in.next_of(f, count, "facets", header_line);
    const std::int64_t fid = static_cast<std::int64_t>(f) + plc.first_id;
    const std::size_t facet_line = in.line();
    const std::string polygons_of = fmt::format("polygons of facet {}", fid);
    const std::string holes_of = fmt::format("holes of facet {}", fid);
    const std::size_t polygons = in.record_count(0, polygons_of);
    if (polygons == 0) {
      in.fail_here(PlcError::kFaceTooFewCorners, fmt::format("facet {} has no polygons", fid),
                   {fid});
    }
    const std::size_t holes = in.size() > 1 ? in.record_count(1, holes_of) : 0;
    Face3 face;
    face.line = facet_line;
    if (markers) {
      face.marker = static_cast<int>(
          in.integer_or(2, 0, [&] { return fmt::format("the boundary marker of facet {}", fid); }));
    }
    face.polygons.reserve(polygons);
    for (std::size_t p = 0; p < polygons; ++p) {
      in.next_of(p, polygons, polygons_of, facet_line);
      // A facet's polygons may have 1 corner (a free point) or 2 (a free segment).
      face.polygons.push_back(io_detail::read_corner_list(
          in, 0, 1, plc.points.size(), plc.first_id,
          [&] { return fmt::format("polygon {} of facet {}", p + 1, fid); }, fid));
    }
    face.holes.reserve(holes);
    for (std::size_t h = 0; h < holes; ++h) {
      in.next_of(h, holes, holes_of, facet_line);
      const std::int64_t hid = static_cast<std::int64_t>(h) + plc.first_id;
      face.holes.push_back(read_location(in, fmt::format("hole {} of facet {}", hid, fid), fid));
    }
    plc.faces.push_back(std::move(face));
  }
}

// Part 2 of a .smesh: one polygon per facet, "n c1 ... cn [marker]".
void read_smesh_facets(TextScanner& in, Plc3& plc) {
  in.next_section("facet section");
  const std::size_t header_line = in.line();
  const std::size_t count = in.record_count(0, "facets");
  const bool markers = in.flag_or_zero(1, "the facet boundary marker flag");
  plc.faces.reserve(count);
  for (std::size_t f = 0; f < count; ++f) {
    in.next_of(f, count, "facets", header_line);
    const std::int64_t fid = static_cast<std::int64_t>(f) + plc.first_id;
    Face3 face;
    face.line = in.line();
    face.polygons.push_back(io_detail::read_corner_list(
        in, 0, 1, plc.points.size(), plc.first_id, [&] { return fmt::format("facet {}", fid); },
        fid));
    if (markers) {
      face.marker =
          static_cast<int>(in.integer_or(1 + face.polygons.front().corners.size(), 0, [&] {
            return fmt::format("the boundary marker of facet {}", fid);
          }));
    }
    plc.faces.push_back(std::move(face));
  }
}

// Parts 3 and 4, both optional in TetGen; nothing may follow.
void read_holes_and_regions(TextScanner& in, Plc3& plc) {
  if (!in.next()) return;
  const std::size_t hole_line = in.line();
  const std::size_t holes = in.record_count(0, "volume holes");
  plc.volume_holes.reserve(holes);
  for (std::size_t i = 0; i < holes; ++i) {
    in.next_of(i, holes, "volume holes", hole_line);
    const std::int64_t id = static_cast<std::int64_t>(i) + plc.first_id;
    plc.volume_holes.push_back(read_location(in, fmt::format("volume hole {}", id), id));
  }
  if (!in.next()) return;
  const std::size_t region_line = in.line();
  const std::size_t regions = in.record_count(0, "regions");
  plc.regions.reserve(regions);
  for (std::size_t i = 0; i < regions; ++i) {
    in.next_of(i, regions, "regions", region_line);
    const std::int64_t id = static_cast<std::int64_t>(i) + plc.first_id;
    plc.regions.push_back(read_location(in, fmt::format("region {}", id), id));
  }
  in.expect_end("region section");
}

enum class FacetStyle { kPoly, kSmesh };

Result<Plc3> parse_tetgen(std::string_view text, const std::string& source,
                          std::string_view node_text, const std::string& node_source,
                          const Read3Options& options, FacetStyle style) {
  return io_detail::catch_read_failure([&]() -> Result<Plc3> {
    TextScanner in(text, source, options.limits);
    Plc3 plc;
    plc.source = source;
    if (!in.next()) io_detail::fail_empty(in);
    read_part1(in, plc, node_text, node_source);
    if (style == FacetStyle::kPoly) {
      read_poly_facets(in, plc);
    } else {
      read_smesh_facets(in, plc);
    }
    read_holes_and_regions(in, plc);
    build_topology(plc);
    return plc;
  });
}

Result<Plc3> read_tetgen(const std::string& path, const Read3Options& options, FacetStyle style) {
  auto text = read_file(path);
  if (!text) return text.error();
  std::string node_text;
  std::string node_path;
  if (io_detail::first_record_integer(*text) == 0) {
    node_path = io_detail::companion_path(path, ".node");
    auto node = io_detail::read_companion(node_path, path);
    if (!node) return node.error();
    node_text = std::move(*node);
  }
  return parse_tetgen(*text, path, node_text, node_path, options, style);
}

}  // namespace

Result<Plc3> parse_tetgen_poly(std::string_view text, const std::string& source,
                               std::string_view node_text, const std::string& node_source,
                               const Read3Options& options) {
  return parse_tetgen(text, source, node_text, node_source, options, FacetStyle::kPoly);
}

Result<Plc3> parse_tetgen_smesh(std::string_view text, const std::string& source,
                                const Read3Options& options) {
  return parse_tetgen(text, source, {}, {}, options, FacetStyle::kSmesh);
}

Result<Plc3> read_tetgen_poly(const std::string& path, const Read3Options& options) {
  return read_tetgen(path, options, FacetStyle::kPoly);
}

Result<Plc3> read_tetgen_smesh(const std::string& path, const Read3Options& options) {
  return read_tetgen(path, options, FacetStyle::kSmesh);
}

namespace io_detail {

Result<Plc3> read_tetgen_node(const std::string& path, const Read3Options& options) {
  auto text = read_file(path);
  if (!text) return text.error();
  return catch_read_failure([&]() -> Result<Plc3> {
    TextScanner in(*text, path, options.limits);
    Plc3 plc;
    plc.source = path;
    if (!in.next()) fail_empty(in);
    read_nodes(in, plc);
    in.expect_end("points");
    build_topology(plc);
    return plc;
  });
}

}  // namespace io_detail
}  // namespace delfs
