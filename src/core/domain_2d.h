// SPDX-License-Identifier: GPL-3.0-or-later
/// \file domain_2d.h
/// The region of the plane that Triangle meshes for a .poly with -p (and no -c): the
/// faces of the plane cut out by the input segments, minus the unbounded face (reachable
/// from outside without crossing a segment) and minus every face holding a hole point.
/// Used by the gmsh .geo writer (sizing_files.cpp) so that gmsh meshes that region, not a
/// rectangle around it.
///
/// Precondition: a valid PLC (validate_2d): segments meet only at shared ends and no input
/// point lies inside a segment. Every decision is an exact orientation predicate.
#pragma once

#include <cstddef>
#include <vector>

#include "delfs/ids.h"
#include "delfs/plc.h"

namespace delfs {

/// A simple closed loop of input segments: segments[i] joins corners[i] and
/// corners[(i + 1) % size]; counter-clockwise for an outer boundary, clockwise for a hole.
struct DomainLoop2d {
  std::vector<PointId> corners;
  std::vector<SegmentId> segments;
};

/// One face of the domain: an open connected region bounded by input segments. Two faces
/// that touch across a segment stay two faces (gmsh shares the line between them).
struct DomainFace2d {
  DomainLoop2d outer;               ///< counter-clockwise
  std::vector<DomainLoop2d> holes;  ///< clockwise; may touch the outer loop or each other at a point
  std::vector<SegmentId> embedded;  ///< segments with this face on both sides (dangling)
  std::vector<PointId> points;      ///< input points on no segment, inside this face
};

struct Domain2d {
  std::vector<DomainFace2d> faces;  ///< in the order of the smallest segment id on their walks
};

/// The domain of `plc` as Triangle's -p defines it. Empty `faces` when the segments bound
/// no region (or every bounded region holds a hole point).
Domain2d domain_2d(const Plc2& plc);

}  // namespace delfs
