// SPDX-License-Identifier: GPL-3.0-or-later
/// \file error.h
/// Typed errors for bad input, and a small Result<T>.
/// Bad input is the user's, not a bug: every reader and validator returns an Error
/// carrying a kind, the file, the line and the offending ids, and a message that is
/// one complete sentence (without the "file:line:" prefix, which `format_error` adds).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "delfs/ids.h"

namespace delfs {

enum class PlcError {
  // Reading.
  kCannotOpen,           ///< file missing or unreadable
  kEmptyFile,            ///< no records at all
  kSyntax,               ///< a field is not a number / unexpected token
  kTruncated,            ///< the file ends before the counts in its header say
  kBadCount,             ///< a count is negative or absurd (over the reader's budget)
  kBadDimension,         ///< dimension field is not the expected 2 (or 3)
  kUnsupportedFormat,    ///< extension or header not recognised
  kTrailingData,         ///< records left over after the declared counts
  // Geometry shared by 2D and 3D.
  kNonFiniteCoordinate,  ///< NaN or infinity
  kCoordinateOutOfRange, ///< a non-zero coordinate too large or too small for the arithmetic (1e-50 to 1e50)
  kDuplicatePoint,       ///< two input points at the same place
  kIndexOutOfRange,      ///< a record refers to a point id that does not exist
  kRepeatedId,           ///< two records carry the same id
  kZeroLengthSegment,    ///< both ends of a segment are the same point
  kDuplicateSegment,     ///< two segments with the same two ends
  kSegmentsCross,        ///< two segments meet other than at a shared end
  kSegmentsOverlap,      ///< two collinear segments share more than a point
  kPointOnSegment,       ///< an input point lies inside a segment it is not an end of
  kNoPoints,             ///< nothing to estimate (fewer than two input points)
  kAcuteInputAngle,      ///< Algorithm 1 (Ruppert) refuses input angles under 90 degrees
  // 3D only.
  kFaceTooFewCorners,    ///< a polygon with fewer than three corners where a polygon is required
  kFaceNotPlanar,        ///< the corners of a face do not lie in one plane
  kFaceZeroArea,         ///< all corners collinear, or a polygon of zero area
  kFaceSelfIntersecting, ///< a face's boundary crosses itself
  kFaceHoleOutside,      ///< a face's hole point is not inside the face
  kDuplicateFace,        ///< two faces with the same corners
  kSegmentCrossesFace,   ///< a segment meets a face other than in the face's own features
  kFacesIntersect,       ///< two faces meet other than along shared segments and points
  kPointInFace,          ///< an input point lies inside a face it is not part of
  kOpenSurface,          ///< --strict, sizing files for a volume mesher, and an OFF or STL surface that does not close a volume
  // Using a run (algorithm4.h, refinement_2d.h).
  kRunReleased,          ///< finish() or finish_and_release() on a run whose mesh is gone (released, moved from)
  kBadOption,            ///< options that cannot go together (hmax below hmin; --sizing triangle for a 3D input)
};

/// Short stable name of an error kind ("segments-cross"), used in tests and JSON.
const char* error_kind_name(PlcError kind);

struct Error {
  PlcError kind = PlcError::kSyntax;
  std::string file;               ///< as given by the user; empty for in-memory input
  std::size_t line = 0;           ///< 1-based line of the offending record; 0 if none
  std::vector<std::int64_t> ids;  ///< offending ids in the file's own numbering
  std::string message;            ///< one sentence, e.g. "segments 3 and 7 cross at (0.5, 0.2)."
};

/// "FILE:LINE: MESSAGE" (or "FILE: MESSAGE" when there is no line).
std::string format_error(const Error& error);

/// A value or an Error. Minimal on purpose (std::expected is C++23).
template <class T>
class Result {
 public:
  Result(T value) : state_(std::move(value)) {}          // NOLINT: implicit by design
  Result(Error error) : state_(std::move(error)) {}      // NOLINT: implicit by design
  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<0>(state_); }
  const T& value() const { return std::get<0>(state_); }
  T& operator*() { return value(); }
  const T& operator*() const { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const Error& error() const { return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

}  // namespace delfs
