// SPDX-License-Identifier: GPL-3.0-or-later
/// \file plc.h
/// Piecewise linear complexes (PLCs): input points, input segments and (3D) input faces.
/// Ids are 0-based positions in the vectors below; `first_id` is the numbering base of
/// the file the PLC came from (0 or 1), so that `id.value + first_id` is the user's id.
/// `*_lines` vectors hold the 1-based line of each record in its file (empty or 0 when
/// the PLC was built in memory); validators use them for messages.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "delfs/ids.h"

namespace delfs {

/// Something a reader accepted that the format's letter or delfs's defaults would refuse,
/// and what it did about it (Triangle's and TetGen's reading habits: docs/formats.md, "What delfs
/// accepts that Triangle and TetGen accept"). `message` is one sentence naming the ids and
/// what was done, without the "file:line:" prefix; `file` is empty when it is the PLC's
/// `source` (a companion NAME.node names itself).
struct InputWarning {
  std::string message;
  std::size_t line = 0;  ///< 1-based line the warning is about; 0 if none
  std::string file;      ///< empty: the PLC's `source`
};

struct Point2 {
  double x = 0, y = 0;
};
struct Point3 {
  double x = 0, y = 0, z = 0;
};

/// An input segment between two distinct input points.
struct Segment {
  PointId a, b;
  int marker = 0;         ///< boundary marker from the file (0 if none)
  std::size_t line = 0;   ///< line of the record that defined it
};

/// Triangle's regional attribute / area constraint record (read, kept, not used).
struct Region2 {
  Point2 p;
  double attribute = 0;
  double max_area = -1;
};

/// A 2D PLC, as read from Triangle's .poly (or .node) format.
struct Plc2 {
  std::string source;                 ///< file name for messages; empty if built in memory
  int first_id = 0;                   ///< numbering base of the file (0 or 1)
  std::vector<Point2> points;
  std::vector<std::size_t> point_lines;
  std::vector<std::vector<double>> point_attributes;  ///< per point; empty if none
  std::vector<int> point_markers;                     ///< per point; empty if none
  std::vector<Segment> segments;
  std::vector<Point2> holes;          ///< read, kept, not used by the estimator
  std::vector<Region2> regions;       ///< read, kept, not used by the estimator
  std::size_t segment_section_line = 0;  ///< line of the segment header (0 for a .node)
  std::vector<InputWarning> warnings;  ///< what the reader accepted and did, in file order
};

/// One closed polygon of a face, as a cyclic list of corners. TetGen facets may also
/// hold 2-corner "polygons" (a free segment inside the facet) and 1-corner ones (a free
/// point); `corners.size()` says which.
struct Polygon3 {
  std::vector<PointId> corners;
  std::size_t line = 0;
};

/// A planar input face: one or more polygons (outer boundaries, hole boundaries, internal
/// segments and points) and hole points that mark regions of the plane not in the face,
/// as in TetGen's facets. The face is the union of the bounded regions of the plane cut
/// out by its polygon edges, minus the regions holding a hole point.
struct Face3 {
  std::vector<Polygon3> polygons;
  std::vector<Point3> holes;
  int marker = 0;
  std::size_t line = 0;
  // Filled by `build_topology`:
  std::vector<SegmentId> segments;    ///< every input segment of the face (edges of its polygons)
  std::vector<PointId> points;        ///< every input point of the face, sorted, unique
};

/// A 3D PLC, as read from TetGen .poly/.smesh, OFF or STL.
struct Plc3 {
  std::string source;
  int first_id = 0;
  std::vector<Point3> points;
  std::vector<std::size_t> point_lines;
  std::vector<Segment> segments;      ///< unique edges of all face polygons, plus free segments
  std::vector<Face3> faces;
  std::vector<Point3> volume_holes;   ///< read, kept, not used
  std::vector<Point3> regions;        ///< read, kept, not used
  std::vector<InputWarning> warnings; ///< what the reader accepted and did, in file order
};

/// Derive `Plc3::segments` from the faces' polygon edges (and 2-corner polygons), each
/// unique edge once, in order of first appearance, and fill each face's `segments` and
/// `points`. Segments already in `plc.segments` (free segments from the file) are kept
/// first and reused when a polygon edge repeats them. Degenerate edges (a == b) are
/// kept so that validation can report them.
void build_topology(Plc3& plc);

}  // namespace delfs
