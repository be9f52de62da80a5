// SPDX-License-Identifier: GPL-3.0-or-later
// The front door (load.h): read, merge coplanar faces, validate. The readers build the 3D
// topology themselves, and merge_coplanar_faces rebuilds it, so a PLC returned here meets
// validate()'s and estimate_3d()'s precondition.
#include "delfs/load.h"

#include <cstdint>

#include <fmt/format.h>

#include "core/clock.h"
#include "core/validate_common.h"
#include "delfs/validate.h"
#include "io/text_scanner.h"

namespace delfs {
namespace {

using validate_detail::point_text;

/// A surface format: OFF or STL, whose faces are a model's triangulated surface (docs/formats.md,
/// "Input formats"), by the path's extension as read_plc3 tells them.
bool is_surface_file(const std::string& path) {
  const std::string extension = io_detail::lower_extension(path);
  return extension == ".off" || extension == ".stl";
}

Read3Options reader_options_3d(const ReadOptions& options) {
  Read3Options read;
  read.limits = options.limits;
  read.stl_weld_tolerance = options.stl_weld_tolerance;
  read.strict = options.strict;
  return read;
}

}  // namespace

Result<Plc2> load_plc2(const std::string& path, const ReadOptions& options, LoadTimes* times) {
  auto t = Clock::now();
  Read2Options read;
  read.limits = options.limits;
  read.strict = options.strict;
  Result<Plc2> plc = read_plc2(path, read);
  if (!plc) return plc;
  if (times) times->seconds_read = seconds_since(t);
  t = Clock::now();
  if (auto e = validate(*plc)) return *e;
  if (times) times->seconds_validate = seconds_since(t);
  return plc;
}

Result<Plc3> load_plc3(const std::string& path, const ReadOptions& options, LoadTimes* times) {
  auto t = Clock::now();
  Result<Plc3> plc = read_plc3(path, reader_options_3d(options));
  if (!plc) return plc;
  // Merging and validation use the same planarity tolerance (docs/ALGORITHMS.md §7).
  const ValidateOptions validate_options{options.planarity_tolerance};
  if (options.merge_coplanar) merge_coplanar_faces(*plc, validate_options);
  if (times) times->seconds_read = seconds_since(t);
  t = Clock::now();
  if (auto e = validate(*plc, validate_options)) return *e;
  if (times) times->seconds_validate = seconds_since(t);
  const std::vector<SegmentId> open = open_surface_edges(*plc);
  if (!open.empty()) {
    plc->warnings.push_back({open_surface_sentence(*plc, open) +
                                 "; a volume mesher given its sizing files (--sizing) meshes the "
                                 "box around it as well, and --strict refuses to write them.",
                             0, {}});
  }
  return plc;
}

std::vector<SegmentId> open_surface_edges(const Plc3& plc) {
  std::vector<SegmentId> open;
  if (!is_surface_file(plc.source)) return open;
  std::vector<std::uint8_t> faces_at(plc.segments.size(), 0);
  for (const Face3& f : plc.faces) {
    for (SegmentId s : f.segments) {
      if (faces_at[s.value] < 2) ++faces_at[s.value];
    }
  }
  for (std::size_t s = 0; s < faces_at.size(); ++s) {
    if (faces_at[s] < 2) open.push_back(SegmentId{static_cast<std::uint32_t>(s)});
  }
  return open;
}

std::string open_surface_sentence(const Plc3& plc, const std::vector<SegmentId>& open) {
  const Segment& first = plc.segments.at(open.at(0).value);
  return fmt::format(
      "the surface does not close a volume: {} of its {} edges lie on one face only, the first "
      "from {} to {}",
      open.size(), plc.segments.size(), point_text(plc.points[first.a.value]),
      point_text(plc.points[first.b.value]));
}

std::optional<Error> open_surface_error(const Plc3& plc) {
  const std::vector<SegmentId> open = open_surface_edges(plc);
  if (open.empty()) return std::nullopt;
  const Segment& first = plc.segments[open[0].value];
  return Error{PlcError::kOpenSurface, plc.source, 0,
               {static_cast<std::int64_t>(first.a.value) + plc.first_id,
                static_cast<std::int64_t>(first.b.value) + plc.first_id},
               open_surface_sentence(plc, open) +
                   "; --strict refuses to write sizing files for a volume mesher of it."};
}

Result<AnyPlc> load_plc(const std::string& path, const ReadOptions& options, LoadTimes* times) {
  Result<InputDimension> dim = detect_dimension(path);
  if (!dim) return dim.error();
  if (*dim == InputDimension::k3) {
    Result<Plc3> plc = load_plc3(path, options, times);
    if (!plc) return plc.error();
    return AnyPlc(std::move(*plc));
  }
  Result<Plc2> plc = load_plc2(path, options, times);
  if (!plc) return plc.error();
  return AnyPlc(std::move(*plc));
}

}  // namespace delfs
