// SPDX-License-Identifier: GPL-3.0-or-later
/// \file random_plc.h
/// Seeded random 2D PLCs for property tests. Every generator returns a valid PLC
/// (checked with validate(); invalid draws are redrawn), deterministic for a seed.
#pragma once

#include <cstdint>
#include <string>

#include "delfs/plc.h"

namespace delfs::testing {

enum class Family2d {
  kFan,            ///< segments from one apex at angles down to 1 degree, plus free points
  kNearlyTouching, ///< pairs of segments with gaps from 1e-1 down to 1e-4 of the size
  kFreePoints,     ///< many free points and a few segments
  kGrid,           ///< a co-circular square grid of points, some grid edges as segments
  kRandomSegments, ///< non-crossing random segments (rejection with exact predicates)
  kRectilinear,    ///< axis-parallel segments only (non-acute: for Algorithm 1)
};
const char* family_name(Family2d f);

Plc2 random_plc_2d(Family2d family, std::uint32_t seed);

/// A copy transformed by x -> s R(theta) x + t (in double; the result is re-validated by
/// the caller if needed).
Plc2 transformed(const Plc2& plc, double scale, double theta_radians, double tx, double ty);

}  // namespace delfs::testing
