// SPDX-License-Identifier: GPL-3.0-or-later
/// \file picture.h
/// What the thin-spot pictures (NAME.png) and the viewer (NAME.html) draw: the result's
/// surface (3D: the face meshes; 2D: the Delaunay triangles inside the domain) coloured by
/// the estimated lfs at its vertices, the input drawn on top, and the thin spots of the
/// report (report.h, ranked by lfs) numbered as `delfs report` numbers them
/// (README, "Where is it thin").
///
/// A scene is built from a run in memory (build_picture_scene_2d/3d) and drawn by
/// write_png_picture and write_html_viewer (delfs::io).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "delfs/estimate_2d.h"
#include "delfs/estimate_3d.h"
#include "delfs/output_stream.h"
#include "delfs/plc.h"
#include "delfs/report.h"

namespace delfs {

/// One thin spot as drawn: a number and a mark.
struct PictureSpot {
  int rank = 0;          ///< 1-based, as in `delfs report`
  Point3 location;       ///< the point attaining lfs on the spot's thinnest item (z = 0 in 2D)
  Point3 extent_lo;      ///< the box of the points attaining lfs on the spot's items
  Point3 extent_hi;
  double width = 0;      ///< lfs there (model units)
  std::string sentence;  ///< "between face 12 and face 40, width 0.05, over 3 along x"
};

/// A surface coloured by one positive value per vertex.
struct PictureScene {
  int dimension = 3;                ///< 2: z = 0 everywhere, seen from +z
  std::string title;                ///< the input's file name, e.g. "joint.off"
  std::string value_name;           ///< what the colours mean, e.g. "estimated lfs"
  std::vector<Point3> vertices;
  std::vector<double> values;       ///< one per vertex, > 0 and finite on every drawn vertex
  /// Triangles over `vertices`. 3D: every face triangle of the result (the surface, both
  /// sides of an internal face included); 2D: the Delaunay triangles inside the domain.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// 3D: the input face of each triangle (file numbering, i.e. FaceId + first_id); 2D: empty.
  std::vector<std::int64_t> triangle_face;
  /// The input segments as drawn on top: one entry per subsegment (its two vertices).
  std::vector<std::array<std::uint32_t, 2>> edges;
  /// Input points on no segment (2D), drawn as dots.
  std::vector<std::uint32_t> lone_points;
  std::vector<PictureSpot> spots;   ///< rank order; may be empty
};

/// How many spots the pictures number (the report's default --top).
inline constexpr std::size_t kPictureSpots = 10;

/// The scene of a complete or partial 2D run: `spacing` is s(v) (VertexSizing::spacing);
/// the value is the estimated lfs E = s (2D). Spots: find_thin_spots_2d ranked by lfs.
PictureScene build_picture_scene_2d(const Plc2& plc, const Estimate2dResult& r,
                                    const std::vector<double>& spacing, const std::string& title);

/// The scene of a 3D run: value E = estimate_factor_3d(r) * s(v); triangles are
/// r.face_triangles. Spots: find_thin_spots_3d ranked by lfs.
PictureScene build_picture_scene_3d(const Plc3& plc, const Estimate3dResult& r,
                                    const std::vector<double>& spacing, const std::string& title);

// --- delfs::io ---

/// Options of the PNG picture.
struct PngOptions {
  int width = 1200;   ///< pixels
  int height = 900;
};

/// NAME.png: the scene's surface with hidden surfaces removed, coloured on a log scale,
/// with a colour bar, the spots numbered, and (3D) a view chosen to show spot 1.
void write_png_picture(OutputStream& out, const PictureScene& scene, const PngOptions& options = {});

/// NAME.html: one self-contained page (three.js inlined) that shows the scene in a browser,
/// offline: rotate, zoom, the value under the pointer, toggles for the edges, the face
/// mesh and the spots.
void write_html_viewer(OutputStream& out, const PictureScene& scene);

}  // namespace delfs
