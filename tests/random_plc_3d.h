// SPDX-License-Identifier: GPL-3.0-or-later
/// \file random_plc_3d.h
/// Seeded random 3D PLCs for Algorithm 4's property tests. Each generator returns a
/// valid PLC (validate() passes; invalid draws are redrawn), deterministic for a seed.
#pragma once

#include <cstdint>
#include <string>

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

/// Families in general position (issue 10, docs/formats.md, "Faces that are planar up to
/// rounding"): shapes built exactly planar, then the whole PLC turned by a random rotation
/// (random axis, angle at least 3 degrees from any multiple of 90), shifted, and every
/// coordinate written in decimal (17, 12 or 9 significant digits, by seed) and read back,
/// as a user's file would be. Faces with four or more corners are then planar only up to
/// rounding. Not filtered by validation after the rotation: the tests assert acceptance.
enum class TiltedFamily {
  kRectangles,  ///< a rectangle and a parallel one 0.05 to 0.3 above it, offset
  kL,           ///< an L-shaped face with a free segment above an arm
  kU,           ///< a U-shaped face with a free point above the notch
  kStar,        ///< a star polygon (10 to 14 corners) with a free point above it
  kSlit,        ///< a square with a slit 0.02 to 0.08 wide cut into it
  kHoled,       ///< a square with a square hole (hole point), a segment through the hole
  kBook,        ///< 3 or 4 quads sharing one edge, 6 to 15 degrees apart
};
const char* tilted_family_name(TiltedFamily f);
inline constexpr TiltedFamily kTiltedFamilies[] = {
    TiltedFamily::kRectangles, TiltedFamily::kL,     TiltedFamily::kU,   TiltedFamily::kStar,
    TiltedFamily::kSlit,       TiltedFamily::kHoled, TiltedFamily::kBook};
/// Does the family have free segments (which a TetGen .poly cannot hold outside a facet)?
bool has_free_segments(TiltedFamily f);
Plc3 random_tilted_plc_3d(TiltedFamily family, std::uint32_t seed);

/// A copy turned by angle `theta` about `axis` (any nonzero vector), then shifted.
Plc3 rotated(const Plc3& plc, const Point3& axis, double theta, const Point3& shift = {});
/// A random rotation for `rng_seed`: axis uniform on the sphere, angle at least 3 degrees
/// from every multiple of 90 degrees.
Plc3 randomly_rotated(const Plc3& plc, std::uint32_t rng_seed);
/// Every coordinate (points and hole points) printed with `digits` significant digits
/// ("%.*g") and read back with strtod, as a file written with that precision would be.
Plc3 decimal(const Plc3& plc, int digits);
/// TetGen .poly text of a PLC without free segments: nodes with `digits` significant
/// digits, every face a facet with its polygons and hole points, no holes or regions.
std::string poly_text(const Plc3& plc, int digits);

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
