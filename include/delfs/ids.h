// SPDX-License-Identifier: GPL-3.0-or-later
/// \file ids.h
/// Typed ids, so that a face id cannot be passed where a segment id is meant.
/// Ids are 0-based positions in the PLC's vectors. Files may number from 0 or 1;
/// the PLC remembers the base (`first_id`) so messages and outputs use the file's numbers.
#pragma once

#include <compare>
#include <cstdint>
#include <functional>

namespace delfs {

#define DELFS_DEFINE_ID(Name)                                                  \
  struct Name {                                                                \
    std::uint32_t value = 0;                                                   \
    constexpr auto operator<=>(const Name&) const = default;                  \
  };

DELFS_DEFINE_ID(PointId)
DELFS_DEFINE_ID(SegmentId)
DELFS_DEFINE_ID(FaceId)

#undef DELFS_DEFINE_ID

}  // namespace delfs

template <>
struct std::hash<delfs::PointId> {
  std::size_t operator()(delfs::PointId id) const noexcept { return id.value; }
};
template <>
struct std::hash<delfs::SegmentId> {
  std::size_t operator()(delfs::SegmentId id) const noexcept { return id.value; }
};
template <>
struct std::hash<delfs::FaceId> {
  std::size_t operator()(delfs::FaceId id) const noexcept { return id.value; }
};
