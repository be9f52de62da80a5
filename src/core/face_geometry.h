// SPDX-License-Identifier: GPL-3.0-or-later
/// \file face_geometry.h
/// A face's own plane coordinates, and its triangulation into the triangles that lie in
/// the face (non-convex outlines, holes, hole points, free points and segments inside).
/// Shared by validation, the oracle and Algorithm 4's per-face meshes.
#pragma once

#include <array>
#include <vector>

#include "delfs/plc.h"

namespace delfs {

/// How a face's points map to 2D: drop the coordinate axis along which the face's
/// (Newell) normal is largest. This projection is exact (no arithmetic on coordinates),
/// so exact 2D predicates on projected points decide exactly what they decide in the
/// face's plane, for points in that plane. `flipped` records whether the projection
/// reverses orientation relative to the face normal.
struct FaceFrame {
  int drop_axis = 2;      ///< 0, 1 or 2: the coordinate that is dropped
  bool flipped = false;
  Point3 normal;          ///< Newell normal of the first polygon (not normalised)
};

/// The frame of face `f` of `plc` (topology built).
FaceFrame face_frame(const Plc3& plc, FaceId f);

/// The 2D coordinates of p in frame `frame` (the two coordinates kept, in axis order).
Point2 project(const FaceFrame& frame, const Point3& p);

/// The plane a face lives in (docs/ALGORITHMS.md §7): for faces whose corners are planar
/// only up to rounding, the plane through the centroid of the face's distinct points with
/// the (unit) Newell normal of its polygon of largest Newell vector; for an exactly planar
/// face that is its own plane. `deviation` is the largest distance of one of the face's
/// points from that plane divided by `size` (the diagonal of the bounding box of its
/// points), and exactly 0 when the points are exactly coplanar (exact predicate), so that
/// exactly planar faces keep exact arithmetic everywhere. Distances are in double.
struct FacePlane {
  Point3 origin;          ///< centroid of the face's points
  Point3 normal;          ///< unit normal (0 vector when the points are collinear)
  double size = 0;        ///< diagonal of the bounding box of the face's points
  double deviation = 0;   ///< max distance / size; 0 when exactly coplanar
  bool exact = true;      ///< every point is exactly on the plane of three corners
  PointId worst{0};       ///< the point farthest from the plane (meaningful if !exact)
  bool has_plane = false; ///< false when the points are collinear (fewer than 3)
};

/// The plane of face f (topology built, ids in range, coordinates finite).
FacePlane face_plane(const Plc3& plc, FaceId f);
/// The same for a face not (yet) in `plc.faces`; `face.points` must be filled.
FacePlane face_plane(const Plc3& plc, const Face3& face);

/// Unsigned distance of q from the plane (double).
double plane_distance(const FacePlane& plane, const Point3& q);

/// The triangles of face f: a constrained Delaunay triangulation (in the face frame) of
/// the face's points with its segments as constraints, keeping the triangles inside the
/// face, as TetGen does for facets: a triangle is outside when it can be reached from the
/// unbounded region, or from the triangle holding one of the face's hole points, without
/// crossing a constraint; every other triangle is inside (so a polygon nested in another
/// without a hole point is part of the face, and a free segment inside does not cut it). Corner ids
/// are input PointIds; no new points are created (valid PLCs only). Triangles are
/// counter-clockwise in the frame. Deterministic.
std::vector<std::array<PointId, 3>> triangulate_face(const Plc3& plc, FaceId f);

}  // namespace delfs
