// SPDX-License-Identifier: GPL-3.0-or-later
/// \file clock.h
/// The clock of every timing in the library (step records, budgets, the read, validate and
/// write phases): steady, in seconds.
#pragma once

#include <chrono>

namespace delfs {

using Clock = std::chrono::steady_clock;

/// Seconds from `t` to now.
inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

}  // namespace delfs
