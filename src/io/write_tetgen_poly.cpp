// SPDX-License-Identifier: GPL-3.0-or-later
// A 3D PLC as TetGen .poly text (write.h): how `delfs example` writes the paper's examples,
// and how tests and benchmarks write the PLCs they build.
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

}  // namespace

std::string tetgen_poly_text(const Plc3& plc, const std::string& title) {
  std::string out;
  // The title, one comment line per line of it.
  std::size_t start = 0;
  while (start <= title.size()) {
    const std::size_t end = std::min(title.find('\n', start), title.size());
    const std::string line = title.substr(start, end - start);
    out += line.empty() ? "#\n" : "# " + line + "\n";
    start = end + 1;
  }
  // A .poly holds segments only as polygon edges of facets; a segment that lies in no face
  // cannot be written, so it is named in a comment rather than dropped silently.
  std::vector<bool> in_face(plc.segments.size(), false);
  for (const Face3& face : plc.faces) {
    for (SegmentId s : face.segments) in_face[s.value] = true;
  }
  for (std::size_t s = 0; s < plc.segments.size(); ++s) {
    if (in_face[s]) continue;
    out += "# segment " + std::to_string(s + 1) + " (points " +
           std::to_string(plc.segments[s].a.value + 1) + " and " +
           std::to_string(plc.segments[s].b.value + 1) +
           ") lies in no face; TetGen .poly cannot hold it\n";
  }

  out += "# part 1: points (1-based)\n";
  out += std::to_string(plc.points.size()) + " 3 0 0\n";
  for (std::size_t i = 0; i < plc.points.size(); ++i) {
    out += point_text(i + 1, plc.points[i]) + "\n";
  }

  bool markers = false;
  for (const Face3& face : plc.faces) markers = markers || face.marker != 0;
  out += "# part 2: facets\n";
  out += std::to_string(plc.faces.size()) + (markers ? " 1\n" : " 0\n");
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
      for (PointId c : polygon.corners) out += " " + std::to_string(c.value + 1);
      out += "\n";
    }
    for (std::size_t h = 0; h < face.holes.size(); ++h) {
      out += point_text(h + 1, face.holes[h]) + "\n";
    }
  }

  out += "# part 3: volume holes\n";
  out += std::to_string(plc.volume_holes.size()) + "\n";
  for (std::size_t h = 0; h < plc.volume_holes.size(); ++h) {
    out += point_text(h + 1, plc.volume_holes[h]) + "\n";
  }
  // Regions keep only their location here; TetGen's attribute and volume bound fields are
  // written as 0 and -1 (no bound).
  out += "# part 4: regions\n";
  out += std::to_string(plc.regions.size()) + "\n";
  for (std::size_t r = 0; r < plc.regions.size(); ++r) {
    out += point_text(r + 1, plc.regions[r]) + " 0 -1\n";
  }
  return out;
}

}  // namespace delfs
