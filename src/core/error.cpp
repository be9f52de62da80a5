// SPDX-License-Identifier: GPL-3.0-or-later
#include "delfs/error.h"

namespace delfs {

const char* error_kind_name(PlcError kind) {
  switch (kind) {
    case PlcError::kCannotOpen: return "cannot-open";
    case PlcError::kEmptyFile: return "empty-file";
    case PlcError::kSyntax: return "syntax";
    case PlcError::kTruncated: return "truncated";
    case PlcError::kBadCount: return "bad-count";
    case PlcError::kBadDimension: return "bad-dimension";
    case PlcError::kUnsupportedFormat: return "unsupported-format";
    case PlcError::kTrailingData: return "trailing-data";
    case PlcError::kNonFiniteCoordinate: return "non-finite-coordinate";
    case PlcError::kCoordinateOutOfRange: return "coordinate-out-of-range";
    case PlcError::kDuplicatePoint: return "duplicate-point";
    case PlcError::kIndexOutOfRange: return "index-out-of-range";
    case PlcError::kRepeatedId: return "repeated-id";
    case PlcError::kZeroLengthSegment: return "zero-length-segment";
    case PlcError::kDuplicateSegment: return "duplicate-segment";
    case PlcError::kSegmentsCross: return "segments-cross";
    case PlcError::kSegmentsOverlap: return "segments-overlap";
    case PlcError::kPointOnSegment: return "point-on-segment";
    case PlcError::kNoPoints: return "no-points";
    case PlcError::kAcuteInputAngle: return "acute-input-angle";
    case PlcError::kFaceTooFewCorners: return "face-too-few-corners";
    case PlcError::kFaceNotPlanar: return "face-not-planar";
    case PlcError::kFaceZeroArea: return "face-zero-area";
    case PlcError::kFaceSelfIntersecting: return "face-self-intersecting";
    case PlcError::kFaceHoleOutside: return "face-hole-outside";
    case PlcError::kDuplicateFace: return "duplicate-face";
    case PlcError::kSegmentCrossesFace: return "segment-crosses-face";
    case PlcError::kFacesIntersect: return "faces-intersect";
    case PlcError::kPointInFace: return "point-in-face";
    case PlcError::kOpenSurface: return "open-surface";
    case PlcError::kBadOption: return "bad-option";
    case PlcError::kRunReleased: return "run-released";
  }
  return "unknown";
}

std::string format_error(const Error& error) {
  std::string out;
  if (!error.file.empty()) {
    out += error.file;
    if (error.line > 0) out += ":" + std::to_string(error.line);
    out += ": ";
  } else if (error.line > 0) {
    out += "line " + std::to_string(error.line) + ": ";
  }
  out += error.message;
  return out;
}

}  // namespace delfs
