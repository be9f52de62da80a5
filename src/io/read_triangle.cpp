// SPDX-License-Identifier: GPL-3.0-or-later
// Triangle's .poly and .node formats (https://www.cs.cmu.edu/~quake/triangle.poly.html).
// The readers follow Triangle's own reader where the format leaves room: missing header
// fields default (dimension 2, no attributes, no markers), a missing boundary marker on
// a record is 0, extra fields after a record's last used field are ignored, and the
// regions section may be absent. Where Triangle accepts what the format's letter does not
// (a marker flag of 2, exact duplicate points) they accept it too, with a warning, unless
// Read2Options::strict. They are stricter where Triangle would silently misread: point
// numbers must run consecutively from the first (0 or 1), every declared attribute must be
// present, and nothing may follow the last section.
#include <fmt/format.h>

#include <cstdint>
#include <string>

#include "delfs/io.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

using io_detail::TextScanner;

// The point header is the current record; reads it and the points after it into `plc`.
void read_points(TextScanner& in, Plc2& plc) {
  const std::size_t header_line = in.line();
  // The dimension first: a 3D file's counts mean something else.
  const std::int64_t dimension = in.integer_or(1, 2, [] { return std::string("the dimension"); });
  if (dimension != 2) {
    in.fail_here(
        PlcError::kBadDimension,
        fmt::format("the point header gives dimension {}, but a Triangle file is 2D", dimension));
  }
  const std::size_t count = in.record_count(0, "points");
  const std::size_t attributes = in.size() > 2 ? in.item_count(2, "point attributes") : 0;
  const bool markers = in.flag_or_zero(3, "the point boundary marker flag");

  plc.points.reserve(count);
  plc.point_lines.reserve(count);
  if (attributes > 0) plc.point_attributes.reserve(count);
  if (markers) plc.point_markers.reserve(count);

  for (std::size_t i = 0; i < count; ++i) {
    in.next_of(i, count, "points", header_line);
    const std::int64_t expected = static_cast<std::int64_t>(i) + plc.first_id;
    const std::int64_t id = in.integer(0, [&] {
      return i == 0 ? std::string("the number of the first point")
                    : fmt::format("the number of point {}", expected);
    });
    if (i == 0) {
      if (id != 0 && id != 1) {
        in.fail_here(PlcError::kSyntax,
                     fmt::format("the first point is numbered {}, but point numbers must "
                                 "start at 0 or 1",
                                 id),
                     {id});
      }
      plc.first_id = static_cast<int>(id);
    } else if (id != expected) {
      if (id >= plc.first_id && id < expected) {
        const std::size_t first_line = plc.point_lines[static_cast<std::size_t>(id - plc.first_id)];
        in.fail_here(PlcError::kRepeatedId,
                     fmt::format("point {} is numbered again, after its first record on line {}",
                                 id, first_line),
                     {id});
      }
      in.fail_here(PlcError::kSyntax,
                   fmt::format("the point after point {} is numbered {}, but point numbers "
                               "must be consecutive",
                               expected - 1, id),
                   {id});
    }
    if (in.size() < 3) {
      in.fail_here(PlcError::kSyntax,
                   fmt::format("point {} has {}, expected 2", id,
                               io_detail::counted(in.size() - 1, "coordinate")),
                   {id});
    }
    const double x = in.real(1, [&] { return fmt::format("the x coordinate of point {}", id); });
    const double y = in.real(2, [&] { return fmt::format("the y coordinate of point {}", id); });
    plc.points.push_back({x, y});
    plc.point_lines.push_back(in.line());

    if (attributes > 0) {
      if (in.size() < 3 + attributes) {
        in.fail_here(PlcError::kSyntax,
                     fmt::format("point {} has {} of the {} attributes declared on line {}", id,
                                 in.size() - 3, attributes, header_line),
                     {id});
      }
      std::vector<double> values(attributes);
      for (std::size_t j = 0; j < attributes; ++j) {
        values[j] =
            in.real(3 + j, [&] { return fmt::format("attribute {} of point {}", j + 1, id); });
      }
      plc.point_attributes.push_back(std::move(values));
    }
    if (markers) {
      plc.point_markers.push_back(static_cast<int>(in.integer_or(
          3 + attributes, 0, [&] { return fmt::format("the boundary marker of point {}", id); })));
    }
  }
}

// Reads the segment section, whose header is the next record.
void read_segments(TextScanner& in, Plc2& plc) {
  in.next_section("segment section");
  const std::size_t header_line = in.line();
  plc.segment_section_line = header_line;
  const std::size_t count = in.record_count(0, "segments");
  const bool markers = in.flag_or_zero(1, "the segment boundary marker flag");
  plc.segments.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    in.next_of(i, count, "segments", header_line);
    // Triangle ignores segment numbers; messages use the position, like the validator.
    const std::int64_t id = static_cast<std::int64_t>(i) + plc.first_id;
    in.integer(0, [&] { return fmt::format("the number of segment {}", id); });
    if (in.size() < 3) {
      in.fail_here(PlcError::kSyntax,
                   fmt::format("segment {} has {}, expected 2", id,
                               io_detail::counted(in.size() - 1, "endpoint")),
                   {id});
    }
    Segment segment;
    segment.a = io_detail::point_reference(
        in, 1, plc.points.size(), plc.first_id, [&] { return fmt::format("segment {}", id); }, id);
    segment.b = io_detail::point_reference(
        in, 2, plc.points.size(), plc.first_id, [&] { return fmt::format("segment {}", id); }, id);
    if (markers) {
      segment.marker = static_cast<int>(in.integer_or(
          3, 0, [&] { return fmt::format("the boundary marker of segment {}", id); }));
    }
    segment.line = in.line();
    plc.segments.push_back(segment);
  }
}

// A hole or region record: "id x y ...". Returns the point.
Point2 read_located_record(TextScanner& in, std::string_view kind, std::int64_t id) {
  if (in.size() < 3) {
    in.fail_here(PlcError::kSyntax,
                 fmt::format("{} {} has {}, expected 2", kind, id,
                             io_detail::counted(in.size() - 1, "coordinate")),
                 {id});
  }
  in.integer(0, [&] { return fmt::format("the number of {} {}", kind, id); });
  const double x = in.real(1, [&] { return fmt::format("the x coordinate of {} {}", kind, id); });
  const double y = in.real(2, [&] { return fmt::format("the y coordinate of {} {}", kind, id); });
  return {x, y};
}

// Holes are required after the segments (Triangle stops at the end of the file without
// them); regions are optional; nothing may follow.
void read_holes_and_regions(TextScanner& in, Plc2& plc) {
  in.next_section("hole section");
  const std::size_t hole_line = in.line();
  const std::size_t holes = in.record_count(0, "holes");
  plc.holes.reserve(holes);
  for (std::size_t i = 0; i < holes; ++i) {
    in.next_of(i, holes, "holes", hole_line);
    plc.holes.push_back(
        read_located_record(in, "hole", static_cast<std::int64_t>(i) + plc.first_id));
  }
  if (!in.next()) return;
  const std::size_t region_line = in.line();
  const std::size_t regions = in.record_count(0, "regions");
  plc.regions.reserve(regions);
  for (std::size_t i = 0; i < regions; ++i) {
    in.next_of(i, regions, "regions", region_line);
    const std::int64_t id = static_cast<std::int64_t>(i) + plc.first_id;
    Region2 region;
    region.p = read_located_record(in, "region", id);
    region.attribute =
        in.real_or(3, 0.0, [&] { return fmt::format("the attribute of region {}", id); });
    region.max_area =
        in.real_or(4, -1.0, [&] { return fmt::format("the maximum area of region {}", id); });
    plc.regions.push_back(region);
  }
  in.expect_end("region section");
}

// Read the points of a .poly, from the .node beside it when the .poly declares none.
// Returns the file the points came from.
std::string read_poly_points(TextScanner& in, Plc2& plc, std::string_view node_text,
                             const std::string& node_source, bool strict) {
  read_points(in, plc);
  if (!plc.points.empty() || (node_text.empty() && node_source.empty())) return in.source();
  TextScanner nodes(node_text, node_source, in.limits());
  nodes.set_warnings(&plc.warnings, strict);
  if (!nodes.next()) io_detail::fail_empty(nodes);
  read_points(nodes, plc);
  nodes.expect_end("points");
  return node_source;
}

}  // namespace

Result<Plc2> parse_triangle_node(std::string_view text, const std::string& source,
                                 const Read2Options& options) {
  return io_detail::catch_read_failure([&]() -> Result<Plc2> {
    TextScanner in(text, source, options.limits);
    Plc2 plc;
    plc.source = source;
    in.set_warnings(&plc.warnings, options.strict);
    if (!in.next()) io_detail::fail_empty(in);
    read_points(in, plc);
    in.expect_end("points");
    if (!options.strict) io_detail::merge_duplicate_points(plc, source);
    return plc;
  });
}

Result<Plc2> parse_triangle_node(std::string_view text, const std::string& source,
                                 const ReadLimits& limits) {
  return parse_triangle_node(text, source, Read2Options{limits});
}

Result<Plc2> parse_triangle_poly(std::string_view text, const std::string& source,
                                 std::string_view node_text, const std::string& node_source,
                                 const Read2Options& options) {
  return io_detail::catch_read_failure([&]() -> Result<Plc2> {
    TextScanner in(text, source, options.limits);
    Plc2 plc;
    plc.source = source;
    in.set_warnings(&plc.warnings, options.strict);
    if (!in.next()) io_detail::fail_empty(in);
    const std::string points_file =
        read_poly_points(in, plc, node_text, node_source, options.strict);
    read_segments(in, plc);
    read_holes_and_regions(in, plc);
    // Triangle drops an exact duplicate vertex and inserts segments at the vertex already
    // there; the same here, before validation (which would refuse the pair).
    if (!options.strict) io_detail::merge_duplicate_points(plc, points_file);
    return plc;
  });
}

Result<Plc2> parse_triangle_poly(std::string_view text, const std::string& source,
                                 std::string_view node_text, const std::string& node_source,
                                 const ReadLimits& limits) {
  return parse_triangle_poly(text, source, node_text, node_source, Read2Options{limits});
}

Result<Plc2> read_triangle_node(const std::string& path, const Read2Options& options) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_triangle_node(*text, path, options);
}

Result<Plc2> read_triangle_node(const std::string& path, const ReadLimits& limits) {
  return read_triangle_node(path, Read2Options{limits});
}

Result<Plc2> read_triangle_poly(const std::string& path, const ReadLimits& limits) {
  return read_triangle_poly(path, Read2Options{limits});
}

Result<Plc2> read_triangle_poly(const std::string& path, const Read2Options& options) {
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
  return parse_triangle_poly(*text, path, node_text, node_path, options);
}

}  // namespace delfs
