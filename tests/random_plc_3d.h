// SPDX-License-Identifier: GPL-3.0-or-later
/// \file random_plc_3d.h
/// Seeded random 3D PLCs for Algorithm 4's property tests. Each generator returns a
/// valid PLC (validate() passes; invalid draws are redrawn), deterministic for a seed.
#pragma once

#include <cstdint>

#include "delfs/plc.h"

namespace delfs::testing {

enum class Family3d {
  kDihedral,      ///< two faces sharing an edge at dihedral angles down to 1 degree
  kParallel,      ///< parallel faces from 1e-1 down to 1e-3 apart, offset
  kNonConvex,     ///< an L- or U-shaped face, with a face or segment nearby
  kHoles,         ///< a face with a square hole (hole point) and a segment through the hole
  kFreeSegments,  ///< a face with free segments and free points near it and inside it
};
const char* family_name(Family3d f);

Plc3 random_plc_3d(Family3d family, std::uint32_t seed);

/// A copy transformed by x -> s R x + t, R a rotation by `theta` about the axis (1, 2, 3).
Plc3 transformed(const Plc3& plc, double scale, double theta, const Point3& t);

/// Helpers to build PLCs by hand: faces from corner lists; topology is built by `finish`.
struct Plc3Builder {
  Plc3 plc;
  std::uint32_t point(double x, double y, double z);
  /// A face with one polygon.
  void face(std::initializer_list<std::uint32_t> corners);
  /// A free segment.
  void segment(std::uint32_t a, std::uint32_t b);
  Plc3 finish();
};

}  // namespace delfs::testing
