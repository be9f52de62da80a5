// SPDX-License-Identifier: GPL-3.0-or-later
// Input segments of a 3D PLC from its faces: every polygon edge is an input segment
// (docs/ALGORITHMS.md §1), and an edge shared by several polygons or faces is one segment.
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "delfs/plc.h"

namespace delfs {
namespace {

// The unordered pair {a, b} as one 64-bit key.
std::uint64_t edge_key(PointId a, PointId b) {
  const std::uint32_t lo = std::min(a.value, b.value);
  const std::uint32_t hi = std::max(a.value, b.value);
  return (static_cast<std::uint64_t>(hi) << 32) | lo;
}

}  // namespace

void build_topology(Plc3& plc) {
  // Segments from the file (or from an earlier call) come first and keep their ids, so
  // calling this again after editing faces leaves existing segment ids stable.
  std::size_t edge_estimate = plc.segments.size();
  for (const Face3& face : plc.faces) {
    for (const Polygon3& polygon : face.polygons) edge_estimate += polygon.corners.size();
  }
  std::unordered_map<std::uint64_t, SegmentId> index;
  index.reserve(edge_estimate);
  for (std::size_t i = 0; i < plc.segments.size(); ++i) {
    index.emplace(edge_key(plc.segments[i].a, plc.segments[i].b),
                  SegmentId{static_cast<std::uint32_t>(i)});
  }

  // last_face[s] == f + 1 when segment s is already listed in face f, so each face lists
  // its segments once without a per-face set.
  std::vector<std::size_t> last_face(plc.segments.size(), 0);

  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    Face3& face = plc.faces[f];
    face.segments.clear();
    face.points.clear();
    const auto add_edge = [&](PointId a, PointId b, std::size_t line) {
      const auto [it, inserted] =
          index.emplace(edge_key(a, b), SegmentId{static_cast<std::uint32_t>(plc.segments.size())});
      if (inserted) {
        Segment segment;
        segment.a = a;
        segment.b = b;
        segment.line = line;
        plc.segments.push_back(segment);
        last_face.push_back(0);
      }
      const SegmentId id = it->second;
      if (last_face[id.value] != f + 1) {
        last_face[id.value] = f + 1;
        face.segments.push_back(id);
      }
    };
    for (const Polygon3& polygon : face.polygons) {
      const std::vector<PointId>& corners = polygon.corners;
      face.points.insert(face.points.end(), corners.begin(), corners.end());
      if (corners.size() == 2) {
        // A 2-corner polygon is a free segment inside the facet, not a closed loop.
        add_edge(corners[0], corners[1], polygon.line);
      } else if (corners.size() >= 3) {
        for (std::size_t k = 0; k < corners.size(); ++k) {
          add_edge(corners[k], corners[(k + 1) % corners.size()], polygon.line);
        }
      }
    }
    std::sort(face.points.begin(), face.points.end());
    face.points.erase(std::unique(face.points.begin(), face.points.end()), face.points.end());
  }
}

}  // namespace delfs
