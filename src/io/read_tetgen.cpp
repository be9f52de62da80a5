// SPDX-License-Identifier: GPL-3.0-or-later
// TetGen's .poly, .smesh and .node formats (TetGen manual, section 5.2).
// As in TetGen's own reader: nodes are numbered by position from the first node's
// number (0 or 1), later node numbers are not read (L.smesh repeats them); node
// attributes and markers are skipped (a PLC has no use for them); a missing facet marker
// is 0; fields after a record's last used field are ignored; the volume-hole and region
// parts may be absent. TetGen's habits that the manual's letter does not allow are read
// as TetGen reads them, each with a warning, unless Read3Options::strict: a corner list
// that continues on the next lines, a facet of only 1- and 2-corner polygons (free points
// and segments), records after the declared regions, exact duplicate points.
#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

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

// Part 1, or the .node beside the file when part 1 declares no points. Returns the file
// the points came from.
std::string read_part1(TextScanner& in, Plc3& plc, std::string_view node_text,
                       const std::string& node_source, bool strict) {
  read_nodes(in, plc);
  if (!plc.points.empty() || (node_text.empty() && node_source.empty())) return in.source();
  TextScanner nodes(node_text, node_source, in.limits());
  nodes.set_warnings(&plc.warnings, strict);
  if (!nodes.next()) io_detail::fail_empty(nodes);
  read_nodes(nodes, plc);
  nodes.expect_end("points");
  return node_source;
}

// Corner lists that ran over several lines, for one warning after the facets.
struct WrappedList {
  std::string owner;
  std::size_t n = 0, listed = 0, first_line = 0, last_line = 0;
  std::int64_t owner_id = 0;
};

void warn_wrapped(const TextScanner& in, const std::vector<WrappedList>& wrapped) {
  if (wrapped.empty()) return;
  const WrappedList& w = wrapped.front();
  const char* how = "as TetGen reads corner lists that continue on the next lines";
  if (wrapped.size() == 1) {
    in.accept(PlcError::kSyntax, w.first_line,
              fmt::format("{} declares {} corners but lists only {} on line {}", w.owner, w.n,
                          w.listed, w.first_line),
              fmt::format("the rest were read from the lines after it, up to line {}, {}",
                          w.last_line, how),
              {w.owner_id});
    return;
  }
  constexpr std::size_t kShown = 5;
  std::string which;
  for (std::size_t k = 0; k < wrapped.size() && k < kShown; ++k) {
    which += fmt::format("{}{} (lines {} to {})", k == 0 ? "" : ", ", wrapped[k].owner,
                         wrapped[k].first_line, wrapped[k].last_line);
  }
  if (wrapped.size() > kShown) which += fmt::format(" and {} more", wrapped.size() - kShown);
  in.accept(PlcError::kSyntax, w.first_line,
            fmt::format("{} corner lists run over several lines: {}", wrapped.size(), which),
            fmt::format("each was read as one list, {}", how), {w.owner_id});
}

// The corner list "n c1 ... cn" of a polygon (.poly) or facet (.smesh), starting at field 0
// of the current record. TetGen fetches the next line when a line ends before n corners
// (its load_poly), so long lists may be wrapped; so does this, with a warning (strict:
// today's "declares n corners but lists only k"). Returns the polygon; `after` is the field
// after the last corner in the record where the list ended.
template <class Owner>
Polygon3 read_corners(TextScanner& in, const Plc3& plc, const Owner& owner, std::int64_t owner_id,
                      std::size_t& after, std::vector<WrappedList>& wrapped) {
  const std::size_t n = in.item_count(0, [&] { return "corners of " + owner(); });
  if (n == 0) in.fail_here(PlcError::kFaceTooFewCorners, owner() + " has no corners", {owner_id});
  Polygon3 polygon;
  polygon.line = in.line();
  const std::size_t on_first_line = in.size() - 1;
  if (on_first_line >= n) {
    polygon.corners.reserve(n);
  } else if (in.strict()) {
    in.fail_here(PlcError::kSyntax,
                 fmt::format("{} declares {} corners but lists only {}", owner(), n,
                             on_first_line),
                 {owner_id});
  }
  std::size_t field = 1;
  while (polygon.corners.size() < n) {
    if (field >= in.size()) {
      const bool first_line = in.line() == polygon.line;
      if (!in.next()) {
        // Nothing to continue with: the list is short, as before continuation was read.
        if (first_line) {
          in.fail(PlcError::kSyntax, polygon.line,
                  fmt::format("{} declares {} corners but lists only {}", owner(), n,
                              polygon.corners.size()),
                  {owner_id});
        }
        in.fail(PlcError::kTruncated, in.lines_read(),
                fmt::format("file ends after {} of the {} corners of {} declared on line {}",
                            polygon.corners.size(), n, owner(), polygon.line),
                {owner_id});
      }
      field = 0;
      continue;
    }
    polygon.corners.push_back(
        io_detail::point_reference(in, field++, plc.points.size(), plc.first_id, owner, owner_id));
  }
  if (in.line() != polygon.line) {
    wrapped.push_back({owner(), n, on_first_line, polygon.line, in.line(), owner_id});
  }
  after = field;
  return polygon;
}

// Facets whose polygons all have fewer than 3 corners: TetGen's way to give free segments
// (2 corners) and free points (1 corner). Unless strict they become segments of the PLC
// that are on no face, and points on nothing; the facet itself is dropped.
struct FreeFacets {
  std::vector<std::pair<std::int64_t, std::size_t>> facets;  // (facet id in the file, line)
  std::size_t segments = 0, points = 0, holes = 0;
  bool renumbered = false;  // a later facet was kept, so its number moved down
};

// True when the facet was taken apart into free segments and points.
bool take_free_facet(Face3& face, std::int64_t fid, Plc3& plc, FreeFacets& free, bool strict) {
  for (const Polygon3& polygon : face.polygons) {
    if (polygon.corners.size() >= 3) return false;
  }
  if (strict) return false;  // validation refuses it, as before
  for (const Polygon3& polygon : face.polygons) {
    if (polygon.corners.size() == 2) {
      Segment segment;
      segment.a = polygon.corners[0];
      segment.b = polygon.corners[1];
      segment.marker = face.marker;
      segment.line = polygon.line;
      plc.segments.push_back(segment);
      ++free.segments;
    } else {
      ++free.points;
    }
  }
  free.holes += face.holes.size();
  free.facets.emplace_back(fid, face.line);
  return true;
}

std::string counted_things(std::size_t n, const char* one, const char* many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

void warn_free_facets(const TextScanner& in, const FreeFacets& free) {
  if (free.facets.empty()) return;
  constexpr std::size_t kShown = 5;
  std::string which;
  for (std::size_t k = 0; k < free.facets.size() && k < kShown; ++k) {
    which += fmt::format("{}facet {} (line {})", k == 0 ? "" : ", ", free.facets[k].first,
                         free.facets[k].second);
  }
  if (free.facets.size() > kShown) which += fmt::format(" and {} more", free.facets.size() - kShown);
  std::string what =
      free.facets.size() == 1
          ? fmt::format("{} has no polygon with three or more corners", which)
          : fmt::format("{} facets have no polygon with three or more corners: {}",
                        free.facets.size(), which);
  std::string done = free.facets.size() == 1 ? "it was read as " : "they were read as ";
  if (free.segments > 0) done += counted_things(free.segments, "free segment", "free segments");
  if (free.segments > 0 && free.points > 0) done += " and ";
  if (free.points > 0) done += counted_things(free.points, "free point", "free points");
  done += " (on no face), as TetGen reads such facets";
  if (free.holes > 0) {
    done += fmt::format(", their {} ignored", counted_things(free.holes, "hole point", "hole points"));
  }
  if (free.renumbered) done += ", and later facets are renumbered to close the gap in messages";
  in.accept(PlcError::kFaceTooFewCorners, free.facets.front().second, what, done);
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
  FreeFacets free;
  std::vector<WrappedList> wrapped;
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
      std::size_t after = 0;
      face.polygons.push_back(read_corners(
          in, plc, [&] { return fmt::format("polygon {} of facet {}", p + 1, fid); }, fid, after,
          wrapped));
    }
    face.holes.reserve(holes);
    for (std::size_t h = 0; h < holes; ++h) {
      in.next_of(h, holes, holes_of, facet_line);
      const std::int64_t hid = static_cast<std::int64_t>(h) + plc.first_id;
      face.holes.push_back(read_location(in, fmt::format("hole {} of facet {}", hid, fid), fid));
    }
    if (take_free_facet(face, fid, plc, free, in.strict())) continue;
    if (!free.facets.empty()) free.renumbered = true;
    plc.faces.push_back(std::move(face));
  }
  warn_wrapped(in, wrapped);
  warn_free_facets(in, free);
}

// Part 2 of a .smesh: one polygon per facet, "n c1 ... cn [marker]".
void read_smesh_facets(TextScanner& in, Plc3& plc) {
  in.next_section("facet section");
  const std::size_t header_line = in.line();
  const std::size_t count = in.record_count(0, "facets");
  const bool markers = in.flag_or_zero(1, "the facet boundary marker flag");
  plc.faces.reserve(count);
  FreeFacets free;
  std::vector<WrappedList> wrapped;
  for (std::size_t f = 0; f < count; ++f) {
    in.next_of(f, count, "facets", header_line);
    const std::int64_t fid = static_cast<std::int64_t>(f) + plc.first_id;
    Face3 face;
    face.line = in.line();
    std::size_t after = 0;
    face.polygons.push_back(read_corners(
        in, plc, [&] { return fmt::format("facet {}", fid); }, fid, after, wrapped));
    if (markers) {
      face.marker = static_cast<int>(in.integer_or(
          after, 0, [&] { return fmt::format("the boundary marker of facet {}", fid); }));
    }
    if (take_free_facet(face, fid, plc, free, in.strict())) continue;
    if (!free.facets.empty()) free.renumbered = true;
    plc.faces.push_back(std::move(face));
  }
  warn_wrapped(in, wrapped);
  warn_free_facets(in, free);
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
  if (in.strict()) {
    in.expect_end("region section");
    return;
  }
  // TetGen reads as many regions as its count says and closes the file.
  if (!in.next()) return;
  const std::size_t first_line = in.line();
  std::size_t extra = 1;
  std::size_t last_line = first_line;
  while (in.next()) {
    ++extra;
    last_line = in.line();
  }
  in.accept(PlcError::kTrailingData, first_line,
            fmt::format("{} {} the {} declared on line {}{}", counted_things(extra, "record", "records"),
                        extra == 1 ? "follows" : "follow",
                        counted_things(regions, "region", "regions"), region_line,
                        extra == 1 ? std::string()
                                   : fmt::format(" (lines {} to {})", first_line, last_line)),
            extra == 1 ? "it was ignored, as TetGen reads only the regions its count declares"
                       : "they were ignored, as TetGen reads only the regions its count declares");
}

enum class FacetStyle { kPoly, kSmesh };

Result<Plc3> parse_tetgen(std::string_view text, const std::string& source,
                          std::string_view node_text, const std::string& node_source,
                          const Read3Options& options, FacetStyle style) {
  return io_detail::catch_read_failure([&]() -> Result<Plc3> {
    TextScanner in(text, source, options.limits);
    Plc3 plc;
    plc.source = source;
    in.set_warnings(&plc.warnings, options.strict);
    if (!in.next()) io_detail::fail_empty(in);
    const std::string points_file = read_part1(in, plc, node_text, node_source, options.strict);
    if (style == FacetStyle::kPoly) {
      read_poly_facets(in, plc);
    } else {
      read_smesh_facets(in, plc);
    }
    read_holes_and_regions(in, plc);
    // TetGen skips a vertex coincident with an earlier one and uses that one in facets.
    if (!options.strict) io_detail::merge_duplicate_points(plc, points_file);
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
    in.set_warnings(&plc.warnings, options.strict);
    if (!in.next()) fail_empty(in);
    read_nodes(in, plc);
    in.expect_end("points");
    if (!options.strict) merge_duplicate_points(plc, path);
    build_topology(plc);
    return plc;
  });
}

}  // namespace io_detail
}  // namespace delfs
