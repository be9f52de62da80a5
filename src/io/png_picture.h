// SPDX-License-Identifier: GPL-3.0-or-later
/// \file png_picture.h
/// Private: the pieces of write_png_picture (picture.h) that the tests examine on their own:
/// the view and how the scene maps onto the picture's pixels, which spots the view shows,
/// and where the spot numbers go.
///
/// The picture is orthographic. A view is three orthonormal directions: screen x runs along
/// `right`, screen y (up on the screen) along `up`, and `toward` points from the scene to
/// the camera (depth grows toward the camera). 2D scenes are seen from +z with x right.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "delfs/picture.h"

namespace delfs {

struct PictureView {
  Point3 right{1, 0, 0};
  Point3 up{0, 1, 0};
  Point3 toward{0, 0, 1};
};

/// The view looking back along `toward` (any non-zero vector, normalized here) with z up
/// on the screen, or y up when `toward` is within about 8 degrees of the z axis.
PictureView picture_view_toward(Point3 toward);

/// The view used when a 3D scene has no spots: isometric, from (1, -1, 1), z up.
PictureView isometric_picture_view();

/// Whether each spot's location is in sight from `view`: no triangle of the scene lies in
/// front of it along the view direction (a triangle through the location, or nearer to it
/// than a millionth of the scene's size along the view, does not hide it). An exact ray
/// test against every triangle; spots with a non-finite location are not in sight.
/// `count` spots from the first (all when larger).
std::vector<bool> picture_spots_in_sight(const PictureScene& scene, const PictureView& view,
                                         std::size_t count);

/// The view of a 3D scene chosen to show spot 1: among about 60 directions around the
/// scene (the axes, the diagonals and a spiral over the sphere; fewer on very large
/// scenes), one from which spot 1 is in sight, and among those the best by the share of the
/// top five spots in sight, an oblique view (three sides of a box), the surface filling the
/// picture, and from above rather than below. The isometric view when there are no spots;
/// +z for a 2D scene.
PictureView choose_picture_view(const PictureScene& scene);

/// How the scene lands on the picture: pixel (x right, y down) of a model point.
struct PictureFrame {
  PictureView view;
  Point3 centre;       ///< model point drawn at (origin_x, origin_y)
  double scale = 1;    ///< pixels per model unit
  double unit = 1;     ///< the scene's half size (model units), and pixels per that:
  double pixels = 1;   ///< the drawing is computed on coordinates divided by `unit`
  double origin_x = 0, origin_y = 0;
  /// The box of the picture the surface is drawn in (pixels).
  int left = 0, top = 0, width = 0, height = 0;
  double pixel_x(const Point3& p) const;
  double pixel_y(const Point3& p) const;
};

/// The frame write_png_picture draws `scene` in with `options` (the view of
/// choose_picture_view, fitted to the drawing box).
PictureFrame picture_frame(const PictureScene& scene, const PngOptions& options);

/// The enlarged view of spot 1 that write_png_picture draws over a corner of the surface's
/// box when spot 1 is small in the picture (six of its widths around it, or its extent when
/// it has no width, span a third of the inset or less): the same view 3 or more times
/// closer, spot 1 at the inset's centre, the inset where it covers the least of the
/// drawing, never over spot 1. nullopt when not drawn (no spot 1, a small picture).
std::optional<PictureFrame> picture_inset(const PictureScene& scene, const PngOptions& options);

/// A label's box: top-left corner and size, pixels.
struct LabelBox {
  double x = 0, y = 0, width = 0, height = 0;
};

/// True when two boxes share interior.
bool labels_overlap(const LabelBox& a, const LabelBox& b);

/// Places one label of size sizes[i] (width, height) near each anchors[i] (pixels), in
/// order (the first gets the best place): the nearest free place on rings around its
/// anchor, inside the picture (picture_width x picture_height), overlapping no label
/// placed before and, where possible, no anchor's marker (a disc of `marker_radius`).
/// Labels never overlap each other while the rings (out to about 40 label heights) have
/// room.
std::vector<LabelBox> place_labels(const std::vector<Point2>& anchors, const std::vector<Point2>& sizes,
                                   double picture_width, double picture_height, double marker_radius);

}  // namespace delfs
