// SPDX-License-Identifier: GPL-3.0-or-later
// A PLC as text (write.h): 3D as TetGen .poly, how `delfs example` writes the paper's
// examples and tests and benchmarks write the PLCs they build; 2D as Triangle .poly, how
// Python saves a PLC built from arrays.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "delfs/write.h"

namespace delfs {
namespace {

std::string real_text(double v) {
  // 17 significant digits: every double reads back as itself.
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string point_text(std::size_t id, const Point3& p) {
  return std::to_string(id) + " " + real_text(p.x) + " " + real_text(p.y) + " " + real_text(p.z);
}

/// The title, one comment line per line of it.
std::string title_comment(const std::string& title) {
  std::string out;
  std::size_t start = 0;
  while (start <= title.size()) {
    const std::size_t end = std::min(title.find('\n', start), title.size());
    const std::string line = title.substr(start, end - start);
    out += line.empty() ? "#\n" : "# " + line + "\n";
    start = end + 1;
  }
  return out;
}

}  // namespace

std::string triangle_poly_text(const Plc2& plc, const std::string& title) {
  std::string out = title_comment(title);
  const std::size_t base = plc.first_id == 1 ? 1 : 0;
  const std::size_t attributes = plc.point_attributes.empty() ? 0 : plc.point_attributes[0].size();
  const bool point_markers = !plc.point_markers.empty();
  out += std::to_string(plc.points.size()) + " 2 " + std::to_string(attributes) + " " +
         (point_markers ? "1" : "0") + "\n";
  for (std::size_t i = 0; i < plc.points.size(); ++i) {
    out += std::to_string(i + base) + " " + real_text(plc.points[i].x) + " " +
           real_text(plc.points[i].y);
    if (attributes > 0) {
      for (double a : plc.point_attributes[i]) out += " " + real_text(a);
    }
    if (point_markers) out += " " + std::to_string(plc.point_markers[i]);
    out += "\n";
  }
  bool segment_markers = false;
  for (const Segment& s : plc.segments) segment_markers = segment_markers || s.marker != 0;
  out += std::to_string(plc.segments.size()) + (segment_markers ? " 1\n" : " 0\n");
  for (std::size_t i = 0; i < plc.segments.size(); ++i) {
    const Segment& s = plc.segments[i];
    out += std::to_string(i + base) + " " + std::to_string(s.a.value + base) + " " +
           std::to_string(s.b.value + base);
    if (segment_markers) out += " " + std::to_string(s.marker);
    out += "\n";
  }
  out += std::to_string(plc.holes.size()) + "\n";
  for (std::size_t i = 0; i < plc.holes.size(); ++i) {
    out += std::to_string(i + base) + " " + real_text(plc.holes[i].x) + " " +
           real_text(plc.holes[i].y) + "\n";
  }
  out += std::to_string(plc.regions.size()) + "\n";
  for (std::size_t i = 0; i < plc.regions.size(); ++i) {
    const Region2& g = plc.regions[i];
    out += std::to_string(i + base) + " " + real_text(g.p.x) + " " + real_text(g.p.y) + " " +
           real_text(g.attribute) + " " + real_text(g.max_area) + "\n";
  }
  return out;
}

std::string tetgen_poly_text(const Plc3& plc, const std::string& title, int first_id) {
  std::string out = title_comment(title);
  const std::size_t base = first_id == 0 ? 0 : 1;
  // A segment on no face is written as TetGen writes one: a facet of one polygon with two
  // corners, after the faces (so the faces keep their numbers). Readers take such a facet
  // apart into a free segment (read_tetgen.cpp), with a warning.
  std::vector<bool> in_face(plc.segments.size(), false);
  for (const Face3& face : plc.faces) {
    for (SegmentId s : face.segments) in_face[s.value] = true;
  }
  std::vector<std::size_t> free_segments;
  for (std::size_t s = 0; s < plc.segments.size(); ++s) {
    if (!in_face[s]) free_segments.push_back(s);
  }
  if (!free_segments.empty()) {
    out += "# the last " + std::to_string(free_segments.size()) +
           " facets are segments on no face (two corners)\n";
  }

  out += std::string("# part 1: points (") + (base == 0 ? "0" : "1") + "-based)\n";
  out += std::to_string(plc.points.size()) + " 3 0 0\n";
  for (std::size_t i = 0; i < plc.points.size(); ++i) {
    out += point_text(i + base, plc.points[i]) + "\n";
  }

  bool markers = false;
  for (const Face3& face : plc.faces) markers = markers || face.marker != 0;
  out += "# part 2: facets\n";
  for (std::size_t s : free_segments) markers = markers || plc.segments[s].marker != 0;
  out += std::to_string(plc.faces.size() + free_segments.size()) + (markers ? " 1\n" : " 0\n");
  for (const Face3& face : plc.faces) {
    out += std::to_string(face.polygons.size());
    if (markers) {
      out += " " + std::to_string(face.holes.size()) + " " + std::to_string(face.marker);
    } else if (!face.holes.empty()) {
      out += " " + std::to_string(face.holes.size());
    }
    out += "\n";
    for (const Polygon3& polygon : face.polygons) {
      out += std::to_string(polygon.corners.size());
      for (PointId c : polygon.corners) out += " " + std::to_string(c.value + base);
      out += "\n";
    }
    for (std::size_t h = 0; h < face.holes.size(); ++h) {
      out += point_text(h + base, face.holes[h]) + "\n";
    }
  }

  for (std::size_t s : free_segments) {
    out += markers ? "1 0 " + std::to_string(plc.segments[s].marker) + "\n" : "1\n";
    out += "2 " + std::to_string(plc.segments[s].a.value + base) + " " +
           std::to_string(plc.segments[s].b.value + base) + "\n";
  }
  out += "# part 3: volume holes\n";
  out += std::to_string(plc.volume_holes.size()) + "\n";
  for (std::size_t h = 0; h < plc.volume_holes.size(); ++h) {
    out += point_text(h + base, plc.volume_holes[h]) + "\n";
  }
  // Regions keep only their location here; TetGen's attribute and volume bound fields are
  // written as 0 and -1 (no bound).
  out += "# part 4: regions\n";
  out += std::to_string(plc.regions.size()) + "\n";
  for (std::size_t r = 0; r < plc.regions.size(); ++r) {
    out += point_text(r + base, plc.regions[r]) + " 0 -1\n";
  }
  return out;
}

}  // namespace delfs
