// SPDX-License-Identifier: GPL-3.0-or-later
// The wall clock every phase is timed with (steps, reading, writing), in one place.
#pragma once

#include <chrono>

namespace delfs {

using Clock = std::chrono::steady_clock;

/// Seconds from `start` to now.
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace delfs
