// SPDX-License-Identifier: GPL-3.0-or-later
/// \file colour_map.h
/// The colours of the thin-spot pictures and the viewer (picture.h): Moreland's "cool to
/// warm" diverging map (ParaView's default, matplotlib's coolwarm), read so that thin is
/// warm. On a log scale: the smallest value drawn is red, the largest blue.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace delfs {

using Rgb = std::array<std::uint8_t, 3>;

/// The map's nine control colours, from thin (0) to thick (1), spaced evenly.
inline constexpr std::array<Rgb, 9> kThinColours = {{
    {180, 4, 38},
    {222, 96, 77},
    {244, 154, 123},
    {245, 196, 173},
    {221, 221, 221},
    {184, 208, 249},
    {141, 176, 254},
    {98, 130, 234},
    {59, 76, 192},
}};

/// The colour at t in [0, 1] (0: thinnest), linear between the control colours; t outside
/// [0, 1] is clamped, NaN is taken as 0.
inline Rgb thin_colour(double t) {
  if (!(t > 0)) return kThinColours.front();
  if (t >= 1) return kThinColours.back();
  const double x = t * static_cast<double>(kThinColours.size() - 1);
  const auto i = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(i);
  Rgb c{};
  for (std::size_t k = 0; k < 3; ++k) {
    c[k] = static_cast<std::uint8_t>(std::lround(kThinColours[i][k] * (1 - f) + kThinColours[i + 1][k] * f));
  }
  return c;
}

/// Where `value` falls on the log scale from `lo` to `hi` (0 < lo <= hi): 0 at lo, 1 at hi;
/// 0 when lo == hi.
inline double log_scale_position(double value, double lo, double hi) {
  if (!(hi > lo)) return 0;
  return std::clamp(std::log(value / lo) / std::log(hi / lo), 0.0, 1.0);
}

}  // namespace delfs
